"""The LaTeX of common units without pint equals pint's, and a Markdown report imports no pint."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys

import pytest

from brainspec.errors import UnitError
from brainspec.symbolic import units
from brainspec.symbolic.unit_symbols import PREFIXES, SYMBOLS, common_unit_latex

TOKENS = [prefix + symbol for prefix in PREFIXES for symbol in SYMBOLS]


def _forms(token: str) -> list[str]:
    return [token, f"{token}2", f"{token}3", f"per_{token}", f"per_{token}2", f"{token}**2",
            f"1/{token}", f"1/{token}**3"]  # fmt: skip


def test_every_single_symbol_form_is_pints_latex():
    forms = [form for token in TOKENS for form in _forms(token)]
    assert all(common_unit_latex(form) is not None for form in forms)
    assert {form: common_unit_latex(form) for form in forms} == {
        form: units._pint_latex(form) for form in forms
    }


def test_every_quotient_of_two_symbols_is_pints_latex():
    """All 12,544 ``a_per_b`` of the symbols with prefixes, and every fifth as ``a/b``; ``a``
    over itself is left to pint (which cancels it to ``1``)."""
    pairs = list(itertools.product(TOKENS, TOKENS))
    texts = [f"{a}_per_{b}" for a, b in pairs] + [f"{a}/{b}" for a, b in pairs[::5]]
    fast = {text: common_unit_latex(text) for text in texts}
    left = {text for text, latex in fast.items() if latex is None}
    assert left == {f"{a}_per_{a}" for a in TOKENS} | {f"{a}/{b}" for a, b in pairs[::5] if a == b}
    differ = [text for text in texts if text not in left and fast[text] != units._pint_latex(text)]
    assert not differ


@pytest.mark.parametrize(
    "text",
    ["mV*ms", "1/(mV*ms)", "meter", "millisecond", "furlong", "m_per_s_per_s", "s**-1", "s0",
     "ms_per_ms2", "kg_m", "Ms_per_Ms", "mper_s", "m/s/s", " per_s"],
)  # fmt: skip
def test_other_units_are_left_to_pint(text):
    assert common_unit_latex(text) is None


def test_unit_latex_still_reads_and_rejects_what_pint_does():
    assert units.unit_latex("1/(mV*ms)") == r"\frac{1}{\left(\mathrm{ms} \cdot \mathrm{mV}\right)}"
    assert units.unit_latex(" mV_per_ms ") == r"\frac{\mathrm{mV}}{\mathrm{ms}}"
    assert units.unit_latex("m_per_m") == "1"
    with pytest.raises(UnitError, match="unknown unit 'mVz'"):
        units.unit_latex("mVz")


SPRING_REPORT = r"""
import json, sys
from brainspec import Dynamics
spring = Dynamics(name="SpringMass",
    state_variables={"x": {"unit": "m", "equation": {"rhs": "v"}, "initial_value": 2.0},
                     "v": {"unit": "m_per_s", "equation": {"rhs": "-(k/m) * x"}}},
    parameters={"k": {"unit": "N_per_m", "value": 0.0001}, "m": {"unit": "kg", "value": 1.0}})
text = spring.render("markdown")
fraction = "\\frac{\\mathrm{N}}{\\mathrm{m}}"
print(json.dumps({"pint": "pint" in sys.modules, "units": fraction in text}))
"""


def test_the_springs_markdown_report_imports_no_pint():
    done = subprocess.run([sys.executable, "-c", SPRING_REPORT], capture_output=True, text=True,
                          check=True)  # fmt: skip
    assert json.loads(done.stdout.strip().splitlines()[-1]) == {"pint": False, "units": True}
