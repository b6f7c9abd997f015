"""Derivatives of a model's expressions, as every consumer takes them.

The Jacobian of a vector field is taken almost everywhere: with real symbols, so that
``d|x|/dx = sign(x)`` (not sympy's complex form); ``DiracDelta`` (the derivative of a step:
``heaviside``, ``sign``) and the derivatives of ``floor`` and ``ceiling`` taken as 0; and
``mod(a, m)`` differentiated as ``a - m*floor(a/m)`` (sympy leaves it unevaluated). The adaptive integrators (LSODA's exact
Jacobian), the phase-plane analysis and the continuation all use :func:`jacobian`.

Examples
--------
>>> import sympy
>>> x, y = sympy.symbols("x y")
>>> jacobian([-abs(x) * x + sympy.Heaviside(x - y)], [x, y])
Matrix([[-x*sign(x) - Abs(x), 0]])
>>> jacobian([sympy.Mod(2 * y + 1, 3) + sympy.floor(x)], [x, y])
Matrix([[0, 2]])
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy

__all__ = ["jacobian", "switching_functions"]


def jacobian(exprs: Sequence[sympy.Expr], symbols: Sequence[sympy.Symbol]) -> sympy.Matrix:
    """``d exprs_i / d symbols_j`` (a ``len(exprs) x len(symbols)`` matrix), almost everywhere
    (see the module docstring); the result is in the symbols given."""
    matrix = sympy.Matrix(list(exprs))
    free = matrix.free_symbols | set(symbols)
    real = {s: sympy.Symbol(s.name, real=True) for s in free if not s.is_real}
    back = {r: s for s, r in real.items()}
    wrt = [real.get(s, s) for s in symbols]
    smooth = matrix.xreplace(real).replace(sympy.Mod, lambda a, m: a - m * sympy.floor(a / m))
    out = smooth.jacobian(wrt).xreplace(back)
    out = out.replace(sympy.DiracDelta, lambda *args: sympy.S.Zero)
    out = out.replace(_of_a_step, lambda d: sympy.S.Zero)
    return out.replace(lambda e: isinstance(e, sympy.Subs), lambda e: e.doit())


def _of_a_step(expr) -> bool:
    """A derivative of ``floor`` or ``ceiling``: 0 almost everywhere."""
    return isinstance(expr, sympy.Derivative) and isinstance(
        expr.expr, (sympy.floor, sympy.ceiling)
    )


def switching_functions(exprs: Sequence[sympy.Expr]) -> list[sympy.Expr]:
    """Functions that vanish exactly where ``exprs`` are not smooth: the argument of every
    ``heaviside``, ``sign`` and ``abs``, ``lhs - rhs`` of every condition, ``a - b`` of ``min``
    and ``max``, and ``sin(pi*a)`` for ``floor(a)``, ``ceiling(a)`` and ``mod(a, m)`` (``a/m``).
    Away from their zeros the Jacobian of :func:`jacobian` is the field's derivative; on one it
    is the derivative of one side only.

    Examples
    --------
    >>> x, y = sympy.symbols("x y")
    >>> switching_functions([abs(x) + sympy.Heaviside(y - 1), sympy.Max(x, y)])
    [x, y - 1, x - y]
    """
    found: list[sympy.Expr] = []
    for expr in exprs:
        for node in sympy.preorder_traversal(expr):
            found += _switches_of(node)
    return list(dict.fromkeys(found))


def _switches_of(node) -> list[sympy.Expr]:
    if isinstance(node, (sympy.Heaviside, sympy.sign, sympy.Abs)):
        return [node.args[0]]
    if isinstance(node, sympy.core.relational.Relational):
        return [node.lhs - node.rhs]
    if isinstance(node, (sympy.Min, sympy.Max)):
        args = node.args
        return [a - b for i, a in enumerate(args) for b in args[i + 1 :]]
    if isinstance(node, (sympy.floor, sympy.ceiling)):
        return [sympy.sin(sympy.pi * node.args[0])]
    if isinstance(node, sympy.Mod):
        return [sympy.sin(sympy.pi * node.args[0] / node.args[1])]
    return []
