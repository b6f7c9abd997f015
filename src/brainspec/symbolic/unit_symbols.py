r"""LaTeX of the unit strings model files write most, without pint.

Importing pint and building its registry takes about 0.1 s of a fresh process (0.25 s where
dask is installed: pint imports ``dask.base``), which a Markdown report or a plot label would
otherwise pay for ``m_per_s``. :func:`common_unit_latex` formats a single SI unit symbol with a
prefix (``mV``, ``uF``, ``kHz``, ``Mohm``), with an integer power, or one over another in
either spelling (``mV_per_ms``, ``per_ms``, ``uF_per_cm2``, ``mV/ms``, ``1/ms**2``) exactly as
:func:`brainspec.symbolic.units.unit_latex` prints it with pint (the tests hold the two equal
for every symbol and prefix here); anything else (products, names such as ``meter``, units not
listed, a unit over itself) gives ``None``, and pint reads it.

Examples
--------
>>> print(common_unit_latex("uF_per_cm2"))
\frac{\mu\mathrm{F}}{\mathrm{cm}^{2}}
>>> print(common_unit_latex("1/ms**2"))
\frac{1}{\mathrm{ms}^{2}}
>>> common_unit_latex("mV*ms") is None, common_unit_latex("meter") is None
(True, True)
"""

from __future__ import annotations

import functools
import re

__all__ = ["PREFIXES", "SYMBOLS", "common_unit_latex"]

#: SI unit symbols and their LaTeX, as pint abbreviates them (``M`` is molar, mol per litre)
SYMBOLS = {
    "m": "m", "s": "s", "g": "g", "N": "N", "V": "V", "A": "A", "S": "S", "F": "F", "C": "C",
    "Hz": "Hz", "mol": "mol", "M": "M", "rad": "rad", "ohm": r"\Omega",
}  # fmt: skip
#: SI prefixes (micro is written ``u``)
PREFIXES = ("", "M", "k", "c", "m", "u", "n", "p")

_TOKEN = "(" + "|".join(map(re.escape, PREFIXES)) + ")(" + "|".join(map(re.escape, SYMBOLS)) + ")"
#: ``TOKEN``, ``TOKEN_per_TOKEN`` or ``per_TOKEN``, a token's power as trailing digits
_UNDERSCORE = re.compile(rf"(?:{_TOKEN}([1-9]\d*)?)?(?:(?:^|_)per_{_TOKEN}([1-9]\d*)?)?")
#: ``TOKEN``, ``TOKEN/TOKEN`` or ``1/TOKEN``, a token's power as ``**n``
_PINT = re.compile(rf"(?:{_TOKEN}(?:\*\*([1-9]\d*))?|1)(?:/{_TOKEN}(?:\*\*([1-9]\d*))?)?")


def _symbol(prefix: str, symbol: str, power: str | None) -> str:
    name = SYMBOLS[symbol]  # as pint prints it: micro before the roman symbol, others in it
    latex = rf"\mu\mathrm{{{name}}}" if prefix == "u" else rf"\mathrm{{{prefix}{name}}}"
    return latex + (f"^{{{power}}}" if power and power != "1" else "")


@functools.lru_cache(maxsize=256)
def common_unit_latex(text: str) -> str | None:
    """The LaTeX of ``text`` when it is one of the common forms above, else ``None``."""
    if text in ("1", "dimensionless"):
        return "1"
    match = _UNDERSCORE.fullmatch(text) or _PINT.fullmatch(text)
    if not text or match is None:
        return None
    top_prefix, top_symbol, top_power, prefix, symbol, power = match.groups()
    if (top_prefix, top_symbol) == (prefix, symbol) and symbol is not None:
        return None  # a unit over itself: pint cancels it
    top = _symbol(top_prefix, top_symbol, top_power) if top_symbol else "1"
    if symbol is None:
        return top
    return f"\\frac{{{top}}}{{{_symbol(prefix, symbol, power)}}}"
