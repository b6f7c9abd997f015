"""Removable singularities of rate functions, rewritten so that their gradients are finite.

Abbott and Chance's transfer function of the Wong-Wang models, ``(a x - b) / (1 - exp(-d (a x
- b)))``, is ``0/0`` at ``a x = b`` (its limit is ``1/d``); evaluated as written, its derivative
there is NaN, and near it loses every digit. :func:`smooth_program` rewrites every such quotient
``R / (1 - exp(-y))`` with ``y = c R`` (and ``R / (exp(y) - 1)``) of a lowered program as
``R/y * rate(y)``, ``rate(u) = u / (1 - exp(-u))``, a function smooth everywhere that
:func:`rate` evaluates safely: its series ``1 + u/2 + u**2/12`` near 0, ``u / -expm1(-u)``
elsewhere, the latter fed only arguments it is safe at (the "double where": away from 0, and
above -300, where ``exp(-u)`` would overflow), so that neither value nor gradient is ever
NaN. The rewritten program is
the differentiable path's only: the backends' kernels are left as they are.

Examples
--------
>>> import sympy
>>> from brainspec.backends.jax import x64
>>> r, d = sympy.symbols("r d")
>>> smooth_expression(r / (1 - sympy.exp(-d * r)))
rate_(d*r)/d
>>> import jax
>>> with x64():
...     float(rate(0.0)), float(jax.grad(rate)(0.0))
(1.0, 0.5)
"""

from __future__ import annotations

import dataclasses

import sympy

__all__ = ["RATE", "rate", "smooth_expression", "smooth_program"]

#: the name of the rate function in rewritten expressions (printed as ``u_rate_``)
RATE = "rate_"

#: below this |u| the series of rate(u) is exact to rounding (its next term is u**4/720)
_SERIES = 1e-4


def rate(u):
    """``u / (1 - exp(-u))`` (its limit 1 at 0), with a finite value and gradient everywhere:
    its series near 0, and below ``u = -300`` (where it is below 1e-127) its value there."""
    import jax.numpy as jnp

    small = jnp.abs(u) < _SERIES
    safe = jnp.where(small, 1.0, jnp.maximum(u, -300.0))
    return jnp.where(small, 1.0 + u * (0.5 + u / 12.0), safe / -jnp.expm1(-safe))


def _quotient(factor: sympy.Expr):
    """``(sign, y)`` when ``factor`` is ``1/(1 - exp(-y))`` (sign 1) or ``1/(exp(y) - 1)``
    (``1/(exp(-y') - 1)`` is ``-1/(1 - exp(-y'))``: sign -1), else None."""
    if not (factor.is_Pow and factor.exp == -1 and factor.base.is_Add):
        return None
    terms = factor.base.args
    if len(terms) != 2 or (sympy.S.One not in terms and sympy.S.NegativeOne not in terms):
        return None
    other = terms[1] if terms[0] in (sympy.S.One, sympy.S.NegativeOne) else terms[0]
    one = sympy.S.One if sympy.S.One in terms else sympy.S.NegativeOne
    if one == 1 and other.could_extract_minus_sign() and isinstance(-other, sympy.exp):
        return 1, -(-other).args[0]  # 1 - exp(E): y = -E
    if one == -1 and isinstance(other, sympy.exp):
        return -1, -other.args[0]  # exp(E) - 1 = -(1 - exp(E))
    return None


def _rewrite(mul: sympy.Mul):
    factors = list(mul.args)
    for i, factor in enumerate(factors):
        found = _quotient(factor)
        if found is None:
            continue
        sign, y = found
        rest = sympy.Mul(*(factors[:i] + factors[i + 1 :]))
        q = sympy.cancel(rest / y)
        if not rest.free_symbols or q.has(*rest.free_symbols):
            continue  # rest is not proportional to y: a pole, or nothing removable
        return sign * q * sympy.Function(RATE)(y)
    return None


def smooth_expression(expr: sympy.Expr) -> sympy.Expr:
    """``expr`` with every ``R / (1 - exp(-c R))`` (or ``R / (exp(c R) - 1)``) written with
    :data:`RATE` (see the module docstring)."""

    def query(e):
        return isinstance(e, sympy.Mul) and _rewrite(e) is not None

    return expr.replace(query, _rewrite)


def smooth_program(program):
    """``program`` (a :class:`~brainspec.lower.program.Program`) with its assignments,
    derivatives and noise expressions through :func:`smooth_expression`; the same program
    when nothing is rewritten."""
    assignments = tuple((s, smooth_expression(e)) for s, e in program.assignments)
    derivatives = tuple(smooth_expression(e) for e in program.derivatives)
    noise = None if program.noise is None else tuple(smooth_expression(e) for e in program.noise)
    if (assignments, derivatives, noise) == (
        program.assignments, program.derivatives, program.noise,
    ):  # fmt: skip
        return program
    return dataclasses.replace(
        program, assignments=assignments, derivatives=derivatives, noise=noise
    )
