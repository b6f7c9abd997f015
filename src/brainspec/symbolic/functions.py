"""The built-in functions of the equation grammar: name, number of arguments, sympy builder.

Each builder takes ``evaluate`` as sympy's classes do; the parser passes ``False`` where
sympy's automatic simplification would be slow (:mod:`brainspec.symbolic.limits`).
"""

from __future__ import annotations

from collections.abc import Callable

import sympy

__all__ = ["FUNCTIONS"]


def _power(base: sympy.Expr, exponent: sympy.Expr, evaluate: bool = True) -> sympy.Expr:
    """``base**exponent``; ``(b**2)**(1/2)`` stays as it is: sympy takes ~30 ms to find that."""
    slow = not exponent.is_Integer and any(
        f.is_Pow and not (f.exp.is_Rational and abs(f.exp) < 1) for f in sympy.Mul.make_args(base)
    )
    return sympy.Pow(base, exponent, evaluate=evaluate and not slow)


def _mod(a: sympy.Expr, b: sympy.Expr, evaluate: bool = True) -> sympy.Expr:
    if b == 0:
        raise ZeroDivisionError("modulo by zero")
    return sympy.Mod(a, b, evaluate=a.is_Number and b.is_Number)


def _piecewise(*args: sympy.Basic, evaluate: bool = True) -> sympy.Basic:
    pairs = [(args[i + 1], args[i]) for i in range(0, len(args) - 1, 2)]
    pairs += [(args[-1], True)] if len(args) % 2 else []
    return sympy.Piecewise(*pairs, evaluate=evaluate)


_SAME = "exp log sin cos tan sinh cosh tanh asin acos atan atan2 sign floor re im erf erfc"
_SAME = _SAME.split()
_RENAMED = {"arcsin": "asin", "arccos": "acos", "arctan": "atan", "arctan2": "atan2"}
_RENAMED |= {"abs": "Abs", "ceil": "ceiling", "heaviside": "Heaviside", "min": "Min", "max": "Max"}
_ARITY = {
    "atan2": (2, 2),
    "arctan2": (2, 2),
    "heaviside": (1, 2),
    "min": (2, None),
    "max": (2, None),
}

#: Built-in functions: name -> (fewest arguments, most or None, sympy builder).
FUNCTIONS: dict[str, tuple[int, int | None, Callable[..., sympy.Basic]]] = {
    name: (*_ARITY.get(name, (1, 1)), getattr(sympy, _RENAMED.get(name, name)))
    for name in [*_SAME, *_RENAMED]
} | {
    "log10": (1, 1, lambda x, evaluate=True: sympy.log(x, evaluate=evaluate) / sympy.log(10)),
    "mod": (2, 2, _mod),
    "sqrt": (1, 1, lambda x, evaluate=True: _power(x, sympy.S.Half, evaluate)),
    "where": (3, 3, lambda c, a, b, evaluate=True: _piecewise(c, a, b, evaluate=evaluate)),
    "piecewise": (2, None, _piecewise),
}
