"""Canonical text (and LaTeX) for sympy expressions, in the grammar of the equation parser.

:func:`to_text` prints what :func:`sympy.sstr` prints, spelled so that
:func:`~brainspec.symbolic.parse.parse_expression` reads it back to the same expression:
``Abs`` is ``abs``, ``Piecewise`` is ``where(cond, a, b)`` (``piecewise(c1, v1, ..., default)``
for more pieces, with an even number of arguments when there is no ``True`` branch), ``Mod`` is
``mod(a, b)``, ``E`` is ``exp(1)``, floats print as Python's shortest ``repr`` and integers with
more than 100 digits as sums of ``d*10**k`` (the parser refuses longer literals).

Examples
--------
>>> import sympy
>>> x = sympy.Symbol("x")
>>> to_text(sympy.Piecewise((x, x > 0), (0, True)))
'where(x > 0, x, 0)'
"""

from __future__ import annotations

import keyword
import math

import sympy
from sympy.core.function import AppliedUndef
from sympy.logic.boolalg import BooleanFalse, BooleanTrue
from sympy.printing.conventions import split_super_sub
from sympy.printing.latex import (
    LatexPrinter,
    greek_letters_set,
    other_symbols,
    tex_greek_dictionary,
)
from sympy.printing.str import StrPrinter

from brainspec.symbolic.parse import FUNCTIONS, MAX_INT_DIGITS

__all__ = ["to_latex", "to_text"]

#: sympy function class name -> name in the equation grammar.
_NAMES = {
    "Abs": "abs",
    "Heaviside": "heaviside",
    "asin": "arcsin",
    "acos": "arccos",
    "atan": "arctan",
    "atan2": "arctan2",
    "ceiling": "ceil",
    "Mod": "mod",
}
_FUNCTIONS = {name: name for name in FUNCTIONS} | _NAMES
_ALLOWED = (
    sympy.Symbol,
    sympy.Rational,
    sympy.Float,
    sympy.Add,
    sympy.Mul,
    sympy.Pow,
    sympy.Piecewise,
    sympy.core.relational.Relational,
    sympy.And,
    sympy.Or,
    sympy.Not,
    sympy.ITE,
    BooleanTrue,
    BooleanFalse,
    sympy.Min,
    sympy.Max,
    AppliedUndef,
    type(sympy.pi),
    type(sympy.E),
    sympy.functions.elementary.piecewise.ExprCondPair,
)
_CHUNK = MAX_INT_DIGITS - 1


def to_text(expr: sympy.Basic) -> str:
    """Return the canonical equation text of `expr`; it parses back to `expr`.

    Parameters
    ----------
    expr
        An expression or condition, as made by
        :func:`~brainspec.symbolic.parse.parse_expression`.

    Returns
    -------
    str
        sympy's canonical form (that of :func:`sympy.sstr`) in the equation grammar.

    Raises
    ------
    ValueError
        If `expr` holds something the grammar cannot write (e.g. ``oo``, ``I``, ``Derivative``).

    Examples
    --------
    >>> from brainspec.symbolic import parse_expression
    >>> to_text(parse_expression("-(k/m) * x - (c/m) * v + g_eff"))
    'g_eff - c*v/m - k*x/m'
    >>> to_text(parse_expression("abs(x) + 0.1 if x > 0 and y == 1 else atan(x)"))
    'where((y == 1) and (x > 0), 0.1 + abs(x), arctan(x))'
    """
    _check_printable(expr)
    try:
        return _TextPrinter({"order": "none"}).doprint(expr)
    except RecursionError:
        raise ValueError("expression is nested too deeply to print") from None


def to_latex(expr: sympy.Basic) -> str:
    r"""Return LaTeX for `expr`, as :func:`sympy.latex` writes it.

    Model functions print as ``\operatorname{name}``; ``g_eff`` prints as ``g_{eff}`` and a name
    with a trailing underscore (``lambda_``) without it.

    Examples
    --------
    >>> from brainspec.symbolic import parse_expression
    >>> to_latex(parse_expression("-(k/m) * x + g_eff"))
    'g_{eff} - \\frac{k x}{m}'
    >>> to_latex(parse_expression("sigmoid(v) * lambda_", functions={"sigmoid": 1}))
    '\\lambda \\operatorname{sigmoid}\\left(v\\right)'
    """
    return _LatexPrinter({"order": "none"}).doprint(expr)


def _word(word: str) -> str:
    """A part of a name in LaTeX: a Greek letter's command (``tau`` -> ``\\tau``, ``Gamma`` ->
    ``\\Gamma``), else the word as written."""
    if word in tex_greek_dictionary:
        return tex_greek_dictionary[word]
    if word.lower() in greek_letters_set or word in other_symbols:
        return "\\" + word
    return word


def _check_printable(expr: sympy.Basic) -> None:
    for sub in sympy.preorder_traversal(expr):
        if isinstance(sub, (sympy.Symbol, AppliedUndef)):
            name = sub.name if isinstance(sub, sympy.Symbol) else sub.func.__name__
            if not name.isidentifier() or keyword.iskeyword(name):
                raise ValueError(f"cannot write the name {name!r} as equation text")
        elif not isinstance(sub, _ALLOWED) and not (
            isinstance(sub, sympy.Function) and type(sub).__name__ in _FUNCTIONS
        ):
            raise ValueError(f"cannot write {type(sub).__name__} as equation text: {sub}")


def _integer_text(n: int) -> str:
    """``str(n)``, or for more than 100 digits ``(d1*10**k1 + ... + dn)``."""
    if abs(n) < 10**MAX_INT_DIGITS:
        return str(n)
    terms, rest, power = [], abs(n), 0
    while rest:
        rest, digit = divmod(rest, 10**_CHUNK)
        if digit:
            factor = "" if digit == 1 else f"{digit}*"
            terms.append(f"{factor}10**{power}" if power else str(digit))
        power += _CHUNK
    text = "(" + " + ".join(reversed(terms)) + ")"
    return "-" + text if n < 0 else text


class _TextPrinter(StrPrinter):
    """sympy's StrPrinter, spelling everything in the equation grammar."""

    def _print_Float(self, expr):
        value = float(expr)
        if math.isfinite(value) and sympy.Float(value)._mpf_ == expr._mpf_:
            return repr(value)
        return super()._print_Float(expr)

    def _print_Integer(self, expr):
        return _integer_text(expr.p)

    def _print_Rational(self, expr):
        if expr.q == 1:
            return _integer_text(expr.p)
        return f"{_integer_text(expr.p)}/{_integer_text(expr.q)}"

    def _print_Mul(self, expr):
        # ``c*(a + b)*z`` would re-parse as ``(c*a + c*b)*z``: sympy distributes a number over a
        # sum. Write ``c*((a + b)*z)`` (``-((a + b)*z)``) to keep the product together.
        coeff, rest = expr.as_coeff_Mul()
        if rest.is_Mul and not (coeff.is_Rational and coeff.p == 1):  # a coefficient in front
            text = super()._print_Mul(rest)
            if text.startswith("("):
                minus = coeff is sympy.S.NegativeOne
                return f"-({text})" if minus else f"{self._print(coeff)}*({text})"
        return super()._print_Mul(expr)

    def _print_Exp1(self, expr):
        return "exp(1)"

    def _print_Function(self, expr):
        name = expr.func.__name__
        if not isinstance(expr, AppliedUndef):
            name = _FUNCTIONS[name]
        return f"{name}({self.stringify(expr.args, ', ')})"

    def _print_Heaviside(self, expr):
        args = expr.args[:1] if expr.args[1:] == (sympy.S.Half,) else expr.args
        return f"heaviside({self.stringify(args, ', ')})"

    def _print_Min(self, expr):
        return f"min({self.stringify(expr.args, ', ')})"

    def _print_Max(self, expr):
        return f"max({self.stringify(expr.args, ', ')})"

    def _print_Piecewise(self, expr):
        pieces = expr.args
        if len(pieces) == 2 and pieces[1].cond == sympy.true:
            (a, cond), (b, _) = pieces
            return f"where({self._print(cond)}, {self._print(a)}, {self._print(b)})"
        args = []
        for value, cond in pieces:
            args += [value] if cond == sympy.true else [cond, value]
        return f"piecewise({self.stringify(args, ', ')})"

    def _print_ITE(self, expr):
        return f"where({self.stringify(expr.args, ', ')})"

    def _print_Relational(self, expr):
        op = {"==": "==", "!=": "!="}.get(expr.rel_op, expr.rel_op)
        return f"{self._print(expr.lhs)} {op} {self._print(expr.rhs)}"

    def _print_And(self, expr):
        return " and ".join(f"({self._print(a)})" for a in expr.args)

    def _print_Or(self, expr):
        return " or ".join(f"({self._print(a)})" for a in expr.args)

    def _print_Not(self, expr):
        return f"not ({self._print(expr.args[0])})"


class _LatexPrinter(LatexPrinter):
    """sympy's LatexPrinter with model functions as ``\\operatorname``, and names split into
    base, superscripts and subscripts with Greek letters translated but no accent modifiers
    (sympy reads a name ending in ``cal``, ``hat``, ``bar``, ``dot`` ... as an accent:
    ``local_coupling`` would print as ``\\mathcal{lo}_{coupling}``)."""

    def _split_super_sub(self, name: str):
        if name is None or "{" in name:
            return name, [], []
        base, supers, subs = split_super_sub(name)
        return _word(base), [_word(w) for w in supers], [_word(w) for w in subs]

    def _print_Function(self, expr, exp=None):
        if isinstance(expr, AppliedUndef):
            name = expr.func.__name__.replace("_", r"\_")
            text = rf"\operatorname{{{name}}}\left({', '.join(map(self._print, expr.args))}\right)"
            return text if exp is None else rf"{text}^{{{exp}}}"
        return super()._print_Function(expr, exp)

    def _print_Symbol(self, expr, style="plain"):
        stripped = expr.name.rstrip("_")
        if stripped and stripped != expr.name:
            expr = sympy.Symbol(stripped)
        return super()._print_Symbol(expr, style)
