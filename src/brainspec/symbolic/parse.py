"""Safe parsing of equation strings into sympy expressions.

The text is read with :func:`ast.parse` and the syntax tree is walked under a whitelist, building
sympy objects directly. Nothing is ever evaluated as Python (no ``eval``, ``exec``, ``sympify``,
``parse_expr``), so an equation cannot run code, import modules or touch files.

Grammar: numbers, names, ``+ - * / **``, ``%`` (``mod``), ``//`` (``floor(a/b)``), unary ``-``
and ``+``, ``a if cond else b`` and calls of :data:`FUNCTIONS` or of the model's functions.
Conditions (in ``where``, ``piecewise`` and ``if``) are comparisons (chained ones become
``And``), ``and``/``or``/``not``, ``True``/``False`` and ``where(c, c1, c2)`` (sympy's ``ITE``).
Every name is a plain :class:`sympy.Symbol`; the one constant is ``pi``, unless declared.

``piecewise(c1, v1, ..., cn, vn, default)``: without the default (an even number of arguments)
the value is undefined where no condition holds (NaN when evaluated). ``mod`` is evaluated only
for two numbers, as sympy's rewriting of ``Mod`` does not round-trip. ``re`` and ``im`` exist
because sympy writes them (``abs(exp(x))`` becomes ``exp(re(x))``).

Limits, so that no text can hang the parser: at most 20,000 characters, 64 levels of nesting
(long ``+`` and ``*`` chains are flat), integer literals of 100 digits and constants of 1000.
sympy's automatic simplification is exponential or slow in places, so comparisons are decided
only between numbers, functions of big arguments (and ``min``/``max`` of more than 4) stay
unevaluated, a condition holds at most 2 conditional values and a constant nests at most 2
functions (``sqrt(2 + log(3))``). Every choice depends only on the arguments, so printing with
:func:`~brainspec.symbolic.printing.to_text` and parsing again gives the same expression.

This module holds the entry points; :mod:`~brainspec.symbolic.walker` builds the sympy objects,
:mod:`~brainspec.symbolic.limits` enforces the limits and :mod:`~brainspec.symbolic.functions`
lists the built-in functions.

Examples
--------
>>> parse_expression("-(k/m) * x")
-k*x/m
>>> parse_expression("where(v > 0, 1, 0)", known={"v"})
Piecewise((1, v > 0), (0, True))
"""

from __future__ import annotations

from collections.abc import Collection, Mapping

import sympy
from sympy.core.function import AppliedUndef

from brainspec.errors import SpecError
from brainspec.symbolic.functions import FUNCTIONS
from brainspec.symbolic.limits import MAX_DEPTH as MAX_DEPTH
from brainspec.symbolic.limits import MAX_INT_DIGITS as MAX_INT_DIGITS
from brainspec.symbolic.limits import _check_depth, _check_result
from brainspec.symbolic.source import EquationSource
from brainspec.symbolic.walker import _is_condition, _Walker

__all__ = ["FUNCTIONS", "called_functions", "free_names", "parse_expression"]


def parse_expression(
    text: str,
    *,
    known: Collection[str] | None = None,
    functions: Mapping[str, int] | None = None,
    where: str = "",
    allow_relational: bool = False,
) -> sympy.Basic:
    """Parse an equation string into a sympy expression, safely.

    Parameters
    ----------
    text
        The equation, e.g. ``"-(k/m) * x"``. Newlines join lines.
    known
        The names the equation may use (any other is an error); ``None`` allows every name.
    functions
        The model's functions, name -> number of arguments. A call gives an unevaluated
        ``sympy.Function(name)(*args)``; these names win over :data:`FUNCTIONS`.
    where
        Where the equation comes from, e.g. ``"state variable 'v'"``, for error messages.
    allow_relational
        Accept a condition (``x > 0``, ``a and b``) as the whole expression.

    Returns
    -------
    sympy.Basic
        The expression (or condition).

    Raises
    ------
    SpecError
        For a syntax error, unknown name or function, forbidden construct, or a constant too
        large to build; the message shows the equation with carets under the culprit.

    Examples
    --------
    >>> parse_expression("exp(-t/tau) * sin(2*pi*f*t)")
    exp(-t/tau)*sin(2*pi*f*t)
    >>> parse_expression("v if v > 0 else 0", known={"v"})
    Piecewise((v, v > 0), (0, True))
    >>> try:
    ...     parse_expression("-(k/mass) * x", known={"k", "m", "x"}, where="state variable 'v'")
    ... except SpecError as err:
    ...     print(err)
    state variable 'v': unknown name 'mass' (did you mean 'm'?)
        -(k/mass) * x
            ^^^^
    """
    source = EquationSource(text, where)
    body = source.parse().body
    _check_depth(body, source)
    walker = _Walker(source, known, functions)
    try:
        is_condition = allow_relational and _is_condition(body)
        result = walker.test(body) if is_condition else walker.value(body)
    except (RecursionError, MemoryError):
        raise SpecError(source.message("equation is too deeply nested")) from None
    _check_result(result, source)
    return result


def free_names(expr: sympy.Basic) -> set[str]:
    """Return the names of the free symbols of `expr`.

    Examples
    --------
    >>> sorted(free_names(parse_expression("-(k/m) * x + f(t)", functions={"f": 1})))
    ['k', 'm', 't', 'x']
    """
    return {s.name for s in expr.free_symbols if isinstance(s, sympy.Symbol)}


def called_functions(expr: sympy.Basic) -> set[str]:
    """Return the names of the model (undefined) functions applied in `expr`.

    Examples
    --------
    >>> called_functions(parse_expression("sigmoid(v) + exp(v)", functions={"sigmoid": 1}))
    {'sigmoid'}
    """
    return {f.func.__name__ for f in expr.atoms(AppliedUndef)}
