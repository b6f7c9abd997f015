"""Tests of brainspec.symbolic.parse: the safe equation parser."""

from __future__ import annotations

import os
import sys

import pytest
import sympy

from brainspec import SpecError
from brainspec.symbolic import called_functions, free_names, parse_expression, to_text
from brainspec.symbolic.parse import FUNCTIONS, MAX_DEPTH

x, y, z, k, m, c, v, g_eff = sympy.symbols("x y z k m c v g_eff")
P = parse_expression


def error_of(text: str, **kwargs) -> str:
    with pytest.raises(SpecError) as info:
        parse_expression(text, **kwargs)
    return str(info.value)


# -- the workshop equations ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected", "canonical"),
    [
        ("v", v, "v"),
        ("-(k/m) * x", -k * x / m, "-k*x/m"),
        ("-(k/m) * x - (c/m) * v + g_eff", g_eff - c * v / m - k * x / m, "g_eff - c*v/m - k*x/m"),
    ],
)
def test_workshop_equations(text, expected, canonical):
    known = {"x", "v", "k", "m", "c", "g_eff"}
    expr = P(text, known=known, where="state variable 'v'")
    assert expr == expected
    assert to_text(expr) == canonical
    assert P(canonical, known=known) == expr


# -- numbers ---------------------------------------------------------------------------------------


def test_integer_division_is_exact():
    assert P("1/2") == sympy.Rational(1, 2)
    assert P("x/3") == x * sympy.Rational(1, 3)
    assert P("2**-1") == sympy.Rational(1, 2)
    assert isinstance(P("7"), sympy.Integer)


@pytest.mark.parametrize("literal", ["0.1", "1e-10", "2.5e300", "1.7976931348623157e308", "5e-324"])
def test_float_literals_are_the_exact_double(literal):
    value = P(literal)
    assert isinstance(value, sympy.Float)
    assert float(value) == float(literal)
    assert value._mpf_ == sympy.Float(float(literal))._mpf_


def test_number_forms():
    assert P("1_000 + 0x10") == 1016
    assert P("-x") == -x
    assert P("+x") == x
    assert P("10**99") == sympy.Integer(10) ** 99


# -- names -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name", ["beta", "gamma", "lambda_", "E", "I", "Q", "S", "N", "pi", "zeta"]
)
def test_declared_special_names_are_plain_symbols(name):
    expr = P(f"2*{name}", known={name})
    assert expr == 2 * sympy.Symbol(name)
    assert expr.free_symbols == {sympy.Symbol(name)}


def test_undeclared_pi_is_the_constant():
    assert P("2*pi") == 2 * sympy.pi
    assert P("pi*x", known={"x"}) == sympy.pi * x
    assert P("sin(pi)") == 0


def test_symbols_have_no_assumptions():
    assert P("x") == sympy.Symbol("x")
    assert P("x").is_real is None


def test_unknown_name_suggests_and_points_at_it():
    msg = error_of("-(k/mass) * x", known={"k", "m", "x"}, where="state variable 'v'")
    assert msg.splitlines() == [
        "state variable 'v': unknown name 'mass' (did you mean 'm'?)",
        "    -(k/mass) * x",
        "        ^^^^",
    ]


def test_function_name_used_as_a_value():
    assert "call it as exp(...)" in error_of("exp + 1", known={"x"})


def test_free_names_and_called_functions():
    expr = P("f(x, k) + exp(v) * pi", functions={"f": 2})
    assert free_names(expr) == {"x", "k", "v"}
    assert called_functions(expr) == {"f"}
    assert called_functions(P("exp(x)")) == set()


# -- functions -------------------------------------------------------------------------------------

TABLE = [
    ("exp(x)", sympy.exp(x)),
    ("log(x)", sympy.log(x)),
    ("log10(x)", sympy.log(x) / sympy.log(10)),
    ("sqrt(x)", sympy.sqrt(x)),
    ("sin(x)", sympy.sin(x)),
    ("cos(x)", sympy.cos(x)),
    ("tan(x)", sympy.tan(x)),
    ("sinh(x)", sympy.sinh(x)),
    ("cosh(x)", sympy.cosh(x)),
    ("tanh(x)", sympy.tanh(x)),
    ("arcsin(x)", sympy.asin(x)),
    ("asin(x)", sympy.asin(x)),
    ("arccos(x)", sympy.acos(x)),
    ("acos(x)", sympy.acos(x)),
    ("arctan(x)", sympy.atan(x)),
    ("atan(x)", sympy.atan(x)),
    ("arctan2(y, x)", sympy.atan2(y, x)),
    ("atan2(y, x)", sympy.atan2(y, x)),
    ("abs(x)", sympy.Abs(x)),
    ("sign(x)", sympy.sign(x)),
    ("heaviside(x)", sympy.Heaviside(x)),
    ("heaviside(x, 0)", sympy.Heaviside(x, 0)),
    ("min(x, y)", sympy.Min(x, y)),
    ("min(x, y, z)", sympy.Min(x, y, z)),
    ("max(x, y)", sympy.Max(x, y)),
    ("floor(x)", sympy.floor(x)),
    ("ceil(x)", sympy.ceiling(x)),
    ("mod(x, 2)", sympy.Mod(x, 2)),
    ("x % 2", sympy.Mod(x, 2)),
    ("x // 2", sympy.floor(x / 2)),
    ("re(x)", sympy.re(x)),
    ("erf(x)", sympy.erf(x)),
    ("erfc(x)", sympy.erfc(x)),
    ("im(x)", sympy.im(x)),
    ("where(x > 0, x, -x)", sympy.Piecewise((x, x > 0), (-x, True))),
    ("piecewise(x > 0, 1, 0)", sympy.Piecewise((1, x > 0), (0, True))),
]


@pytest.mark.parametrize(("text", "expected"), TABLE, ids=[t for t, _ in TABLE])
def test_table_functions(text, expected):
    assert P(text) == expected


def test_every_table_function_is_tested():
    tested = {text.split("(")[0] for text, _ in TABLE}
    assert set(FUNCTIONS) <= tested


def test_functions_evaluate_on_numbers():
    assert P("exp(0) + cos(0) + sqrt(4) + abs(-3) + max(1, 2) + floor(2.5)") == 11
    assert P("7 % 3") == 1
    assert P("exp(1)") == sympy.E


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("sin(x, y)", "function 'sin' takes 1 argument, got 2"),
        ("exp()", "function 'exp' takes 1 argument, got 0"),
        ("arctan2(x)", "function 'arctan2' takes 2 arguments, got 1"),
        ("min(x)", "function 'min' takes at least 2 arguments, got 1"),
        ("heaviside(x, y, z)", "function 'heaviside' takes 1 or 2 arguments, got 3"),
        ("where(x > 0, 1)", "function 'where' takes 3 arguments, got 2"),
        ("piecewise(x > 0)", "function 'piecewise' takes at least 2 arguments, got 1"),
    ],
)
def test_arity_errors(text, expected):
    assert expected in error_of(text)


def test_unknown_function_suggests_close_names():
    msg = error_of("expp(x)", functions={"sigmoid": 1})
    assert "unknown function 'expp' (did you mean 'exp'?)" in msg
    assert "sigmoid" in error_of("sigmod(x)", functions={"sigmoid": 1})
    assert "'k' is not a function" in error_of("k(x)", known={"k", "x"})


def test_user_functions():
    sigmoid = sympy.Function("sigmoid")
    expr = P("sigmoid(v - 1) * 2", functions={"sigmoid": 1})
    assert expr == 2 * sigmoid(v - 1)
    assert isinstance(expr.args[1], sympy.core.function.AppliedUndef)
    assert P("g(x, y)", functions={"g": 2}) == sympy.Function("g")(x, y)
    assert "function 'g' takes 2 arguments, got 1" in error_of("g(x)", functions={"g": 2})
    assert "function 'h' takes 0 arguments, got 1" in error_of("h(x)", functions={"h": 0})


def test_user_function_wins_over_the_table():
    expr = P("exp(x)", functions={"exp": 1})
    assert expr == sympy.Function("exp")(x)
    assert expr != sympy.exp(x)
    assert called_functions(expr) == {"exp"}
    assert P("where(x)", functions={"where": 1}) == sympy.Function("where")(x)


# -- conditions ------------------------------------------------------------------------------------


def test_conditionals():
    expected = sympy.Piecewise((x, x > 0), (0, True))
    assert P("x if x > 0 else 0") == expected
    assert P("where(x > 0, x, 0)") == expected
    assert P("piecewise(x > 0, x, 0)") == expected
    assert P("piecewise(x < 0, -1, x > 1, 1, 0)") == sympy.Piecewise(
        (-1, x < 0), (1, x > 1), (0, True)
    )
    # without a default the value is undefined where no condition holds
    assert P("piecewise(x < 0, -1, x > 1, 1)") == sympy.Piecewise((-1, x < 0), (1, x > 1))


def test_conditions():
    assert P("where(0 < x < 1, 1, 0)") == sympy.Piecewise((1, sympy.And(x > 0, x < 1)), (0, True))
    both = sympy.Piecewise((1, sympy.And(x >= 0, sympy.Ne(y, 2))), (0, True))
    assert P("where(x >= 0 and y != 2, 1, 0)") == both
    assert P("where(x <= 0 or y == 2, 1, 0)") == sympy.Piecewise(
        (1, sympy.Or(x <= 0, sympy.Eq(y, 2))), (0, True)
    )
    assert P("where(not (x > 0), 1, 0)") == P("where(x <= 0, 1, 0)")
    assert P("where(True, x, y)") == x
    assert P("where(False, x, y)") == y


def test_relational_only_when_allowed():
    assert P("x > 0", allow_relational=True) == sympy.Gt(x, 0)
    a, b, cc = sympy.symbols("a b c")
    assert P("a < b < c", allow_relational=True) == sympy.And(a < b, b < cc)
    assert P("x > 0 and not y == 1", allow_relational=True) == sympy.And(x > 0, sympy.Ne(y, 1))
    assert P("x", allow_relational=True) == x
    assert "a comparison is not a value" in error_of("x > 0")
    assert "a comparison is not a value" in error_of("1 + (x > 0)")
    assert "a condition is not a value" in error_of("x and y")
    assert "a condition is expected here" in error_of("where(x, 1, 0)")


# -- operators -------------------------------------------------------------------------------------


def test_long_sums_and_products_are_not_nesting():
    terms = [f"x{i}" for i in range(2000)]
    assert len(P(" + ".join(terms)).args) == 2000
    assert len(P(" * ".join(terms)).args) == 2000
    assert len(P(" / ".join(terms)).args) == 2000
    assert P(" - ".join(["x"] * 500)) == -498 * x


def test_nesting_limit():
    assert P("(" * 150 + "x" + ")" * 150) == x
    assert P("sin(" * (MAX_DEPTH - 5) + "x" + ")" * (MAX_DEPTH - 5)).has(sympy.sin)
    assert "too deeply nested" in error_of("sin(" * 150 + "x" + ")" * 150)
    assert "too many nested parentheses" in error_of("sin(" * 1000 + "x" + ")" * 1000)
    assert "too deeply nested" in error_of("-" * 5000 + "x")


def test_caret_under_a_syntax_error():
    assert error_of("x +* 2", where="state variable 'x'").splitlines() == [
        "state variable 'x': syntax error: invalid syntax",
        "    x +* 2",
        "       ^",
    ]
    lines = error_of("k * (x + 1").splitlines()
    assert lines[0] == "syntax error: '(' was never closed"
    assert lines[2] == "    " + " " * 4 + "^"
    assert "hint: write 2*x" in error_of("2x")


def test_caret_in_a_multiline_equation():
    text = "-(k/m) * x\n  - (c/mass) * v\n"
    lines = error_of(text, known={"k", "m", "x", "c", "v"}, where="eq").splitlines()
    assert lines[0] == "eq (line 2): unknown name 'mass' (did you mean 'm'?)"
    assert lines[1] == "      - (c/mass) * v"
    assert lines[2] == "    " + " " * 7 + "^^^^"
    assert P("-(k/m) * x\n  - (c/m) * v\n") == -k * x / m - c * v / m


def test_caret_counts_characters_not_bytes():
    lines = error_of("α + β2 + γ", known={"α", "β", "γ"}).splitlines()
    assert lines[2] == "    " + " " * 4 + "^^"


def test_operator_hints():
    assert "hint: use ** for powers" in error_of("x ^ 2")
    assert "hint: use 'and' to combine conditions" in error_of("x & y")
    assert "hint: write exp(...)" in error_of("np.exp(x)")


# -- hostile input ---------------------------------------------------------------------------------

HOSTILE = [
    "__import__('os').system('echo hi')",
    "__import__('antigravity')",
    "__import__('this')",
    "().__class__.__bases__[0].__subclasses__()",
    "x.__class__",
    "open('/etc/passwd')",
    "open('/tmp/brainspec_hostile_probe', 'w')",
    "eval('1')",
    "exec('x=1')",
    "compile('1', 'f', 'eval')",
    "getattr(x, 'y')",
    "globals()",
    "breakpoint()",
    "lambda: 1",
    "[x for x in y]",
    "{x for x in y}",
    "(x for x in y)",
    "x.real",
    "x[0]",
    "x[1:2]",
    "'abc'",
    "b'abc'",
    "f'{x}'",
    "2**10**10",
    "10**10**10",
    "9**9**9**9",
    "(-9)**9**9",
    "2.0**1e10",
    "exp(log(2)*10**20)",
    "exp(10**50)",
    "floor(exp(2000)*exp(2000))",
    "sqrt(2)**(10**6)",
    "(x:=1)",
    "1j",
    "x + 2j",
    "x ^ 2",
    "x @ y",
    "x & y",
    "x | y",
    "~x",
    "x << 2",
    "*x",
    "sin(*x)",
    "exp(x=1)",
    "f(**x)",
    "x" * 100_000,
    "(" * 10_000 + "x" + ")" * 10_000,
    "(" * 5_000 + "x" + ")" * 5_000,
    "-" * 100_000 + "1",
    "not " * 3000 + "x",
    "1" * 101,
    "0x" + "f" * 200,
    "1e309",
    "-1e400 + x",
    "1e308 * 10",
    "True + x",
    "None",
    "...",
    "{1: 2}",
    "{1}",
    "(1, 2)",
    "[1, 2]",
    "x, y",
    "1/0",
    "x/(y - y)",
    "log(0)",
    "sqrt(-1)",
    "x if y else z",
    "x is y",
    "x in y",
    "x = 1",
    "x; y",
    "import os",
    "x # comment",
    "x\0",
    "",
    "   ",
    "await x",
    "(yield x)",
]


@pytest.mark.parametrize("text", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_strings_are_refused_without_side_effects(text, capfd):
    probe = "/tmp/brainspec_hostile_probe"
    if os.path.exists(probe):
        os.remove(probe)
    modules = set(sys.modules)
    with pytest.raises(SpecError):
        parse_expression(text, known={"x", "y", "z"}, functions={"f": 1})
    assert not os.path.exists(probe)
    assert {"antigravity", "this"}.isdisjoint(set(sys.modules) - modules)
    assert capfd.readouterr() == ("", "")


def test_enough_hostile_strings():
    assert len(HOSTILE) >= 40


def test_refusals_say_what_is_forbidden():
    assert "attribute access" in error_of("x.real")
    assert "subscripts" in error_of("x[0]")
    assert "lambda not allowed" in error_of("lambda: 1")
    assert "comprehensions not allowed" in error_of("[x for x in y]")
    assert "strings not allowed" in error_of("'abc'")
    assert "f-strings not allowed" in error_of("f'{x}'")
    assert "complex numbers not allowed" in error_of("1j")
    assert "assignment expressions" in error_of("(x:=1)")
    assert "keyword arguments not allowed" in error_of("exp(x=1)")
    assert "tuples not allowed" in error_of("(1, 2)")
    assert "dicts not allowed" in error_of("{1: 2}")
    assert "True can only be used as a condition" in error_of("True + x")
    assert "constant power too large" in error_of("2**10**10")
    assert "integer literal has more than 100 digits" in error_of("1" * 101)
    assert "overflows to infinity" in error_of("1e309")
    assert "too long" in error_of("x" * 20_001)
    assert "division by zero" in error_of("1/0")
    assert "complex-valued" in error_of("sqrt(-4)")
    assert "infinite or undefined" in error_of("log(0)")


def test_large_but_reasonable_constants_are_fine():
    assert P("2**1000") == sympy.Integer(2) ** 1000
    assert P("1.5**1000") == sympy.Float(1.5**1000)
    assert P("exp(700.0)") == sympy.exp(sympy.Float(700.0))
    assert P("x**100000") == x**100000


@pytest.mark.parametrize(
    ("text", "error"),
    [
        # sympy expands every where/if inside a condition: 2**n pieces
        (
            "where(" + " + ".join(f"(x{i} if x{i} > 0 else 0)" for i in range(30)) + " > 0, 1, 0)",
            "more than 2 conditional values",
        ),
        # sympy simplifies nested constants exponentially slowly
        ("log(" * 40 + "7" + ")" * 40, "constant expression nested too deeply"),
        ("abs(sqrt(asin(5) - 3) - 3)", "constant expression nested too deeply"),
        ("sqrt(" * 25 + "7" + " - 3)" * 25, "constant expression nested too deeply"),
        ("sqrt(" * 40 + "7" + ")" * 40, None),  # sympy flattens this to 7**(1/2**40)
        # slow in sympy when evaluated: built unevaluated, so they are fast
        ("min(" + ", ".join(f"x{i} + {i}" for i in range(1500)) + ")", None),
        ("where(" + " == ".join(f"x{i}" for i in range(1500)) + ", 1, 0)", None),
        ("floor(" + " + ".join(f"x{i}/{i + 2}" for i in range(1500)) + ")", None),
        ("abs(" * 50 + " * ".join(f"(x{i} - y{i})" for i in range(1000)) + ")" * 50, None),
    ],
    ids=[
        "conditions",
        "log",
        "abs-sqrt-asin",
        "sqrt",
        "sqrt-flat",
        "min",
        "eq-chain",
        "floor",
        "abs",
    ],
)
def test_pathological_inputs_finish(text, error):
    """Each finishes (an exponential blow-up in sympy would take hours and stop the suite)."""
    if error is None:
        to_text(P(text))
    else:
        assert error in error_of(text)


def test_constants_still_simplify():
    assert P("sin(pi) + sqrt(2)**2 + log(exp(2))") == 4
    assert P("sqrt(2 + log(3))") == sympy.sqrt(2 + sympy.log(3))
    assert P("where(2 > 1, x, y)") == x
    assert P("min(3, 1, 2)") == 1
    assert P("where(x == x, 1, 0)") == sympy.Piecewise(
        (1, sympy.Eq(x, x, evaluate=False)), (0, True)
    )


def test_non_string_is_refused():
    with pytest.raises(SpecError, match="must be a string"):
        parse_expression(3)
