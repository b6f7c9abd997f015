"""Derivatives of a model's expressions, as every consumer takes them.

The Jacobian of a vector field is taken with real symbols, so that ``d|x|/dx = sign(x)`` (not
sympy's complex form), and with ``DiracDelta`` (the derivative of a step: ``heaviside``,
``where``) taken as 0, its value almost everywhere. The adaptive integrators (LSODA's exact
Jacobian), the phase-plane analysis and the continuation all use :func:`jacobian`.

Examples
--------
>>> import sympy
>>> x, y = sympy.symbols("x y")
>>> jacobian([-abs(x) * x + sympy.Heaviside(x - y)], [x, y])
Matrix([[-x*sign(x) - Abs(x), 0]])
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy

__all__ = ["jacobian"]


def jacobian(exprs: Sequence[sympy.Expr], symbols: Sequence[sympy.Symbol]) -> sympy.Matrix:
    """``d exprs_i / d symbols_j`` (a ``len(exprs) x len(symbols)`` matrix), almost everywhere
    (see the module docstring); the result is in the symbols given."""
    matrix = sympy.Matrix(list(exprs))
    free = matrix.free_symbols | set(symbols)
    real = {s: sympy.Symbol(s.name, real=True) for s in free if not s.is_real}
    back = {r: s for s, r in real.items()}
    wrt = [real.get(s, s) for s in symbols]
    out = matrix.xreplace(real).jacobian(wrt).xreplace(back)
    return out.replace(sympy.DiracDelta, lambda *args: sympy.S.Zero)
