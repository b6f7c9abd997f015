"""Tests of brainspec.symbolic.printing: canonical text that parses back, and LaTeX."""

from __future__ import annotations

import pytest
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brainspec import SpecError
from brainspec.symbolic import parse_expression, to_latex, to_text

x, y, k, m, c, v, g_eff = sympy.symbols("x y k m c v g_eff")


def round_trip(expr, **kwargs):
    text = to_text(expr)
    back = parse_expression(text, allow_relational=True, **kwargs)
    assert back == expr, (text, back, expr)
    assert to_text(back) == text
    return text


@pytest.mark.parametrize(
    ("text", "canonical"),
    [
        ("v", "v"),
        ("-(k/m) * x", "-k*x/m"),
        ("-(k/m) * x - (c/m) * v + g_eff", "g_eff - c*v/m - k*x/m"),
    ],
)
def test_workshop_text(text, canonical):
    assert to_text(parse_expression(text)) == canonical


@pytest.mark.parametrize(
    ("expr", "text"),
    [
        (sympy.Abs(x), "abs(x)"),
        (sympy.Min(x, y), "min(x, y)"),
        (sympy.Max(x, y, 1), "max(1, x, y)"),
        (sympy.Heaviside(x), "heaviside(x)"),
        (sympy.Heaviside(x, 0), "heaviside(x, 0)"),
        (sympy.atan(x), "arctan(x)"),
        (sympy.asin(x), "arcsin(x)"),
        (sympy.acos(x), "arccos(x)"),
        (sympy.atan2(y, x), "arctan2(y, x)"),
        (sympy.ceiling(x), "ceil(x)"),
        (sympy.floor(x), "floor(x)"),
        (sympy.erf(x) + sympy.erfc(y), "erf(x) + erfc(y)"),
        (sympy.sqrt(x), "sqrt(x)"),
        (sympy.exp(x), "exp(x)"),
        (sympy.E, "exp(1)"),
        (sympy.E * x, "exp(1)*x"),
        (sympy.pi * x, "pi*x"),
        (sympy.Mod(x, 2), "mod(x, 2)"),
        (sympy.log(x, 10), "log(x)/log(10)"),
        (sympy.Function("sigmoid")(x, y), "sigmoid(x, y)"),
        (x > 0, "x > 0"),
        (x <= 1, "x <= 1"),
        (sympy.Eq(x, 0), "x == 0"),
        (sympy.Ne(x, 0), "x != 0"),
        (sympy.And(x > 0, y < 1), "(x > 0) and (y < 1)"),
        (sympy.Or(x > 0, y < 1), "(x > 0) or (y < 1)"),
        (sympy.Not(sympy.And(x > 0, y < 1)), "not ((x > 0) and (y < 1))"),
        (sympy.Piecewise((x, x > 0), (0, True)), "where(x > 0, x, 0)"),
        (
            sympy.Piecewise((-1, x < 0), (1, x > 1), (0, True)),
            "piecewise(x < 0, -1, x > 1, 1, 0)",
        ),
        (sympy.Piecewise((-1, x < 0), (1, x > 1)), "piecewise(x < 0, -1, x > 1, 1)"),
        (sympy.ITE(x > 0, y > 0, y < 0), "where(x > 0, y > 0, y < 0)"),
        (sympy.Float(0.1) * x, "0.1*x"),
        (sympy.Float(1e-10) + x, "1e-10 + x"),
        (sympy.Rational(1, 3) * x, "x/3"),
        (x**-2, "x**(-2)"),
    ],
)
def test_names_in_the_grammar(expr, text):
    assert to_text(expr) == text
    assert round_trip(expr, functions={"sigmoid": 2}) == text


def test_declared_pi_and_constant_pi():
    assert round_trip(sympy.Symbol("pi") * x, known={"pi", "x"}) == "pi*x"
    assert round_trip(sympy.pi * x) == "pi*x"


def test_number_times_sum_keeps_its_structure():
    # sympy distributes a number over a sum: Mul(-1, x + y, 1/x) must not print as -(x + y)/x
    cases = ["-((x + y) / x)", "2*((x + y)*y)", "-3/2*((x + y)*y)", "2.5*((x + y)*y)"]
    for text in [*cases, "-1.0*((x + y)/y)", "1.0*((x + y)/y)"]:
        expr = parse_expression(text)
        assert any(arg.is_Add for arg in expr.args)
        round_trip(expr)
    assert round_trip(parse_expression("-((x + y) / x)")) == "-((x + y)/x)"
    assert round_trip(parse_expression("-x*(x + y)")) == "-x*(x + y)"


@given(st.floats(allow_nan=False, allow_infinity=False))
@settings(max_examples=200, deadline=None)
def test_floats_round_trip_exactly(value):
    expr = parse_expression(repr(value))
    back = parse_expression(to_text(expr))
    assert float(back) == value
    assert back == expr


@pytest.mark.parametrize("literal", ["0.1", "1e-10", "1e+20", "2.5e-300", "5e-324", "123456.789"])
def test_float_text_is_short(literal):
    assert to_text(parse_expression(literal)) == repr(float(literal))


@pytest.mark.parametrize(
    "text", ["2**1000", "10**99 * 10**99", "-(3**600)", "1/7**500", "x*2**999"]
)
def test_big_numbers_round_trip_despite_the_literal_limit(text):
    expr = parse_expression(text)
    assert all(len(chunk) <= 100 for chunk in to_text(expr).replace("*", " ").split())
    round_trip(expr)


@pytest.mark.parametrize(
    "expr",
    [sympy.oo, sympy.zoo, sympy.nan, sympy.I * x, sympy.Derivative(sympy.Function("f")(x), x)],
)
def test_unwritable_expressions_raise(expr):
    with pytest.raises(ValueError, match="cannot write"):
        to_text(expr)


@pytest.mark.parametrize("name", ["x y", "lambda", "1x", "a.b"])
def test_names_that_are_not_identifiers_raise(name):
    with pytest.raises(ValueError, match="cannot write the name"):
        to_text(sympy.Symbol(name) + 1)
    with pytest.raises(ValueError, match="cannot write the name"):
        to_text(sympy.Function(name)(x))


def test_latex():
    assert to_latex(parse_expression("-(k/m) * x - (c/m) * v + g_eff")) == (
        r"g_{eff} - \frac{c v}{m} - \frac{k x}{m}"
    )
    sigmoid = parse_expression("my_fn(v) ** 2", functions={"my_fn": 1})
    assert to_latex(sigmoid) == r"\operatorname{my\_fn}\left(v\right)^{2}"
    assert to_latex(sympy.Symbol("lambda_") * sympy.Symbol("beta")) == r"\beta \lambda"
    assert to_latex(sympy.pi * x) == r"\pi x"


# -- round trips of random expressions -------------------------------------------------------------

NAMES = ["x", "y", "k", "m", "g_eff", "beta", "gamma", "E", "I", "S", "N", "Q"]
KNOWN = frozenset(NAMES)
USER = {"f": 1, "g": 2, "exp": 1}  # a model function named like a table function wins
UNARY = "exp log log10 sqrt sin cos tan tanh sinh cosh arcsin asin arccos acos arctan atan abs"
UNARY = [*UNARY.split(), "sign", "heaviside", "floor", "ceil", "re", "im", "erf", "erfc", "f"]
BINARY = ["arctan2", "atan2", "heaviside", "mod", "min", "max", "g"]


def _grow(children):
    compare = st.tuples(children, st.sampled_from(["<", "<=", ">", ">=", "==", "!="]), children)
    cond = compare.map(lambda t: f"({t[0]} {t[1]} {t[2]})")
    cond = st.one_of(
        cond,
        st.tuples(cond, cond).map(lambda t: f"({t[0]} and {t[1]})"),
        st.tuples(cond, cond).map(lambda t: f"({t[0]} or {t[1]})"),
        cond.map(lambda t: f"(not {t})"),
        st.tuples(children, children, children).map(lambda t: f"({t[0]} < {t[1]} <= {t[2]})"),
    )
    binop = st.tuples(children, st.sampled_from(["+", "-", "*", "/", "%", "//"]), children)
    exponents = st.sampled_from(["2", "3", "(-1)", "0.5", "(1/3)", "x", "(-2)"])
    return st.one_of(
        binop.map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(children, exponents).map(lambda t: f"({t[0]})**{t[1]}"),
        children.map(lambda t: f"(-{t})"),
        st.tuples(st.sampled_from(UNARY), children).map(lambda t: f"{t[0]}({t[1]})"),
        st.tuples(st.sampled_from(BINARY), children, children).map(
            lambda t: f"{t[0]}({t[1]}, {t[2]})"
        ),
        st.tuples(children, children, children).map(lambda t: f"max({', '.join(t)})"),
        st.tuples(cond, children, children).map(lambda t: f"where({', '.join(t)})"),
        st.tuples(children, cond, children).map(lambda t: f"({t[0]} if {t[1]} else {t[2]})"),
        st.tuples(cond, children, cond, children, children).map(
            lambda t: f"piecewise({', '.join(t)})"
        ),
        st.tuples(cond, children, cond, children).map(lambda t: f"piecewise({', '.join(t)})"),
    )


LEAVES = st.one_of(
    st.sampled_from([*NAMES, "pi"]),
    st.integers(min_value=0, max_value=12).map(str),
    st.sampled_from(["1.0", "(-1.0)", "0.5", "(-2)", "(1/2)"]),
    st.floats(min_value=-1e6, max_value=1e6, allow_nan=False).map(lambda f: f"({f!r})"),
    st.floats(min_value=1e-12, max_value=1e-3).map(repr),
)
EXPRESSIONS = st.recursive(LEAVES, _grow, max_leaves=10)


@given(EXPRESSIONS)
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_random_expressions_round_trip(text):
    try:
        expr = parse_expression(text, known=KNOWN, functions=USER)
    except SpecError:  # e.g. a division by zero or a complex constant: nothing to print
        return
    printed = to_text(expr)
    back = parse_expression(printed, known=KNOWN, functions=USER)
    assert back == expr, (text, printed)
    assert to_text(back) == printed  # idempotent


@pytest.mark.parametrize(
    ("name", "latex"),
    [
        ("local_coupling", "local_{coupling}"),  # not \mathcal{lo}_{coupling}
        ("vocal", "vocal"),
        ("tau_bar", r"\tau_{bar}"),
        ("what", "what"),
        ("xdot", "xdot"),
        ("Gamma_E", r"\Gamma_{E}"),
        ("alpha1", r"\alpha_{1}"),
        ("lambda_", r"\lambda"),
    ],
)
def test_latex_names_keep_their_letters(name, latex):
    import sympy

    from brainspec.symbolic.printing import to_latex

    assert to_latex(sympy.Symbol(name)) == latex


def test_no_database_model_renders_an_accent_it_does_not_mean():
    from brainspec import Dynamics

    for name in Dynamics.list_db():
        text = Dynamics.from_db(name).render("latex")
        assert "\\mathcal" not in text and "\\mathscr" not in text, name
