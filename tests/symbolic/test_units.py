"""Tests for brainspec.symbolic.units: unit strings, LaTeX, dimension inference and checks."""

from __future__ import annotations

import subprocess
import sys

import pint
import pytest
import sympy
from pint.util import UnitsContainer

from brainspec.errors import SpecError, UnitError
from brainspec.symbolic.units import (
    conversion_factor,
    parse_unit,
    registry,
    unit_latex,
    unit_of,
    unit_text,
)

ureg = registry()
L, T, M = (
    UnitsContainer({"[length]": 1}),
    UnitsContainer({"[time]": 1}),
    UnitsContainer({"[mass]": 1}),
)
DIMLESS = UnitsContainer()
x, v, k, m, c, g_eff, a, q, t = sympy.symbols("x v k m c g_eff a q t")
SPRING = {"x": "m", "v": "m_per_s", "k": "N_per_m", "m": "kg", "c": "kg_per_s", "g_eff": "m_per_s2"}


# --- registry -----------------------------------------------------------------------------------


def test_registry_is_cached_and_not_the_application_registry():
    assert registry() is registry()
    assert isinstance(registry(), pint.UnitRegistry)
    assert pint.get_application_registry().get() is not registry()


def test_importing_does_not_build_the_registry():
    code = (
        "import sys, brainspec, brainspec.symbolic.units as u\n"
        "assert u.registry.cache_info().currsize == 0\n"
        "assert 'pint' not in sys.modules, 'pint imported eagerly'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


# --- parse_unit ---------------------------------------------------------------------------------

NOTEBOOK_UNITS = {
    "m": "meter",
    "m_per_s": "meter / second",
    "N_per_m": "newton / meter",
    "kg_per_s": "kilogram / second",
    "m_per_s2": "meter / second**2",
    "mV": "millivolt",
    "ms": "millisecond",
    "per_ms": "1 / millisecond",
    "Hz": "hertz",
    "dimensionless": "dimensionless",
    "mm_per_ms": "millimeter / millisecond",
    "mV_per_ms": "millivolt / millisecond",
    "nA": "nanoampere",
    "pA": "picoampere",
    "uS": "microsiemens",
    "nS_per_cm2": "nanosiemens / centimeter**2",
    "uF_per_cm2": "microfarad / centimeter**2",
    "per_s": "1 / second",
    "per_mV": "1 / millivolt",
    "1/ms": "1 / millisecond",
    "mV**-1": "1 / millivolt",
    "1": "dimensionless",
    "m/s**2": "meter / second**2",
    "m_per_s_per_s": "meter / second**2",
    "standard_gravity_per_s": "standard_gravity / second",
}


@pytest.mark.parametrize(("text", "expected"), list(NOTEBOOK_UNITS.items()))
def test_parse_unit_gives_the_exact_unit(text, expected):
    unit = parse_unit(text)
    want = ureg.parse_units(expected)
    assert unit == want  # same unit, so same magnitude too (mm/ms is not m/s as a unit)
    assert unit.dimensionality == want.dimensionality
    assert ureg.Quantity(1, unit).to(want).magnitude == pytest.approx(1.0)


def test_magnitudes_where_they_matter():
    assert ureg.Quantity(1, parse_unit("per_ms")).to("1/s").magnitude == pytest.approx(1000.0)
    assert ureg.Quantity(1, parse_unit("mm_per_ms")).to("m/s").magnitude == pytest.approx(1.0)
    assert ureg.Quantity(1, parse_unit("nS_per_cm2")).to("S/m**2").magnitude == pytest.approx(1e-5)
    assert parse_unit("m_per_s2").dimensionality == L / T**2


@pytest.mark.parametrize("text", [None, "", "   "])
def test_no_unit_is_unknown_not_dimensionless(text):
    assert parse_unit(text) is None


def test_dimensionless_is_not_none():
    assert parse_unit("dimensionless").dimensionality == DIMLESS
    assert parse_unit("1").dimensionality == DIMLESS


@pytest.mark.parametrize("text", ["meterz", "m_per_sek2", "per_", "m__per_s", "2 m", "m + s"])
def test_unknown_unit_raises_with_location_and_hint(text):
    with pytest.raises(UnitError) as info:
        parse_unit(text, where="parameter 'k'")
    err = info.value
    assert isinstance(err, SpecError) and isinstance(err, ValueError)
    assert err.message.startswith("parameter 'k': unknown unit ")
    assert repr(text) in err.message
    assert "m_per_s" in err.hint


def test_unknown_unit_suggests_close_names():
    with pytest.raises(UnitError, match=r"did you mean .*'mV_per_ms'"):
        parse_unit("mV_per_mss")
    with pytest.raises(UnitError, match=r"did you mean 'meter'"):
        parse_unit("meterz")


# --- unit_latex ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "latex"),
    [
        ("N_per_m", r"\frac{\mathrm{N}}{\mathrm{m}}"),
        ("m", r"\mathrm{m}"),
        ("m_per_s", r"\frac{\mathrm{m}}{\mathrm{s}}"),
        ("m_per_s2", r"\frac{\mathrm{m}}{\mathrm{s}^{2}}"),
        ("kg_per_s", r"\frac{\mathrm{kg}}{\mathrm{s}}"),
        ("per_ms", r"\frac{1}{\mathrm{ms}}"),
        ("mV", r"\mathrm{mV}"),
        ("uS", r"\mu\mathrm{S}"),
        ("uF_per_cm2", r"\frac{\mu\mathrm{F}}{\mathrm{cm}^{2}}"),
        ("Mohm", r"\mathrm{M\Omega}"),
        ("dimensionless", "1"),
        ("1", "1"),
        (None, ""),
        ("", ""),
    ],
)
def test_unit_latex(text, latex):
    assert unit_latex(text) == latex


def test_unit_latex_unknown_unit_raises():
    with pytest.raises(UnitError):
        unit_latex("furlongz_per_fortnight")


# --- unit_of: dimensions ---------------------------------------------------------------------


def dimension_of(expr, units, **options):
    """The dimensionality :func:`unit_of` finds (``None``: unknown)."""
    unit = unit_of(expr, units, **options).unit
    return None if unit is None else unit.dimensionality


def test_spring_rhs():
    assert dimension_of(-k * x / m, SPRING) == L / T**2
    assert unit_text(unit_of(-k * x / m, SPRING).unit) == "N/kg"


def test_damped_spring_is_consistent():
    assert dimension_of(g_eff - c * v / m - k * x / m, SPRING) == L / T**2


def test_inconsistent_sum_is_reported_with_both_dimensions():
    with pytest.raises(UnitError, match=r"disagree: m/s \('v'\) vs m \('x'\)"):
        dimension_of(v + x, SPRING)


def test_exp_of_a_length_is_reported():
    with pytest.raises(UnitError, match=r"argument of exp .* must be dimensionless.* is in m\n"):
        dimension_of(sympy.exp(x), SPRING)
    assert dimension_of(sympy.exp(-x * k / (m * g_eff)), SPRING) == DIMLESS


def test_unknown_units_are_skipped_not_guessed():
    units = {**SPRING, "q": None}
    assert dimension_of(q, units) is None
    assert dimension_of(x * q, units) is None
    assert dimension_of(x + q, units) is None
    assert dimension_of(x + sympy.Symbol("not_listed"), units) is None
    # a known disagreement is still reported next to an unknown term
    with pytest.raises(UnitError):
        dimension_of(x + v + q, units)
    # exp gives a dimensionless result whatever its (unknown) argument
    assert dimension_of(sympy.exp(q), units) == DIMLESS


def test_numbers_and_constants_are_dimensionless():
    assert dimension_of(sympy.Integer(3), {}) == DIMLESS
    assert dimension_of(2 * sympy.pi * x, SPRING) == L
    assert dimension_of(sympy.E * sympy.Float(0.5), {}) == DIMLESS
    with pytest.raises(UnitError):
        dimension_of(x + 1, SPRING)


def test_powers():
    assert dimension_of(sympy.sqrt(a), {"a": "m**2"}) == L
    assert str(dimension_of(sympy.sqrt(a), {"a": "m**2"})) == "[length]"
    assert dimension_of(x**2, SPRING) == L**2
    assert dimension_of(x**2.0, SPRING) == L**2
    assert dimension_of(1 / x, SPRING) == 1 / L
    assert dimension_of(q**0.37, {"q": "dimensionless"}) == DIMLESS
    with pytest.raises(UnitError):
        dimension_of(x ** sympy.Float(0.3712345), SPRING)
    n = sympy.Symbol("n")
    assert dimension_of(q**n, {"q": "1", "n": "1"}) == DIMLESS
    with pytest.raises(UnitError, match="dimensionless"):
        dimension_of(x**n, {**SPRING, "n": "1"})


def test_piecewise_branches_and_conditions():
    vt = sympy.Symbol("v_th")
    units = {"v": "mV", "v_th": "mV", "t": "ms"}
    volt = parse_unit("mV").dimensionality
    ok = sympy.Piecewise((v - vt, v > vt), (0, True))
    assert dimension_of(ok, units) == volt
    with pytest.raises(UnitError, match="disagree"):
        dimension_of(sympy.Piecewise((v, v > vt), (t, True)), units)
    with pytest.raises(UnitError, match="disagree"):
        dimension_of(sympy.Piecewise((v, v > t), (vt, True)), units)
    both = sympy.Piecewise((v, sympy.And(v > 0, vt < v)), (vt, True))
    assert dimension_of(both, units) == volt


def test_min_max_abs_sign_heaviside():
    units = {"v": "mV", "t": "ms"}
    volt = parse_unit("mV").dimensionality
    assert dimension_of(sympy.Max(v, 0), units) == volt
    with pytest.raises(UnitError):
        dimension_of(sympy.Min(v, t), units)
    assert dimension_of(sympy.Abs(v), units) == volt
    assert dimension_of(sympy.floor(t), units) == T
    assert dimension_of(sympy.sign(v), units) == DIMLESS
    assert dimension_of(v * sympy.Heaviside(v), units) == volt


def test_other_elementary_functions_need_dimensionless_arguments():
    for fn in (sympy.log, sympy.sin, sympy.cos, sympy.tanh, sympy.atan):
        assert dimension_of(fn(x / a), {"x": "m", "a": "mm"}) == DIMLESS
        with pytest.raises(UnitError):
            dimension_of(fn(x), SPRING)


def test_user_functions_have_the_unit_of_their_body():
    f, u = sympy.Function("f"), sympy.Symbol("u")
    assert dimension_of(f(x), SPRING) is None  # a function without a body: unknown
    functions = {"f": ((u,), u / sympy.Symbol("tau"))}
    units = {**SPRING, "tau": "s"}
    assert dimension_of(f(x) + v, units, functions=functions) == L / T
    with pytest.raises(UnitError):
        dimension_of(f(x) + x, units, functions=functions)


def test_a_call_whose_body_needs_a_conversion_is_replaced_by_the_converted_body():
    f, u = sympy.Function("f"), sympy.Symbol("u")
    functions = {"f": ((u,), sympy.exp(u / sympy.Symbol("v0")))}
    units = {"x": "mV", "v0": "V"}
    scaled = unit_of(f(x), units, functions=functions)
    v0 = sympy.Symbol("v0")
    assert float(scaled.expr.subs({x: 20.0, v0: 0.02})) == pytest.approx(float(sympy.E))
    assert scaled.conversions and scaled.conversions[0].startswith("in f: ")
    assert unit_of(f(x), {"x": "V", "v0": "V"}, functions=functions).expr == f(x)


def test_derivative():
    assert dimension_of(sympy.Derivative(x, t), {**SPRING, "t": "s"}) == L / T


# --- unit_of: scales ----------------------------------------------------------------------------


def test_conversion_factor_is_exactly_one_for_equal_scales():
    assert conversion_factor(parse_unit("s"), parse_unit("ms")) == 1000.0
    assert conversion_factor(parse_unit("kHz") * parse_unit("ms"), ureg.dimensionless) == 1.0
    assert conversion_factor(parse_unit("nA") / parse_unit("pC"), parse_unit("kHz")) == 1.0
    with pytest.raises(UnitError, match="mV cannot be converted to ms"):
        conversion_factor(parse_unit("mV"), parse_unit("ms"))


def test_terms_of_another_scale_are_converted_to_the_target():
    tau, w = sympy.symbols("tau w")
    units = {"v": "mV", "tau": "s", "w": "mV/ms"}
    scaled = unit_of(w - v / tau, units, target="mV/ms")
    assert scaled.expr.subs({v: 2.0, tau: 0.001, w: 0.5}) == pytest.approx(0.5 - 2.0)
    assert len(scaled.conversions) == 1 and "from mV/s to mV/ms (x 0.001)" in scaled.conversions[0]
    assert unit_text(scaled.unit) == "mV/ms"


def test_consistent_expressions_are_the_same_objects():
    expr = g_eff - c * v / m - k * x / m
    scaled = unit_of(expr, SPRING, target="m/s**2")
    assert scaled.expr is expr and scaled.conversions == ()


def test_without_a_target_terms_take_the_first_terms_unit():
    units = {"a": "ms", "b": "s"}
    aa, bb = sympy.symbols("a b")
    scaled = unit_of(aa + bb, units)
    assert scaled.expr.subs({aa: 1.0, bb: 1.0}) == pytest.approx(1001.0)
    assert unit_text(scaled.unit) == "ms"


def test_function_arguments_are_converted_to_dimensionless():
    tau = sympy.Symbol("tau")
    scaled = unit_of(sympy.exp(-t / tau), {"t": "ms", "tau": "s"})
    assert float(scaled.expr.subs({t: 1000.0, tau: 1.0})) == pytest.approx(float(sympy.exp(-1)))


def test_comparisons_and_branches_are_converted():
    vt = sympy.Symbol("v_th")
    units = {"v": "mV", "v_th": "V"}
    scaled = unit_of(sympy.Piecewise((v, v > vt), (0, True)), units)
    assert scaled.expr.subs({v: 30.0, vt: 0.02}) == 30.0  # 30 mV > 20 mV
    assert scaled.expr.subs({v: 10.0, vt: 0.02}) == 0
