"""The first Lyapunov coefficient of a Hopf point: super- or subcritical.

At a Hopf point ``x0`` with ``A = F_x(x0)``, ``A q = iω q`` and ``A^T p = -iω p``,

    l1 = 1/(2ω) Re[ <p, C(q, q, q̄)> - 2 <p, B(q, A^-1 B(q, q̄))>
                    + <p, B(q̄, (2iω I - A)^-1 B(q, q))> ]

(Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer 2004: the
projection method of section 10.2 for ``n`` dimensions; eq. (3.20) is its planar form), with
``<a, b> = conj(a) · b``, ``B`` and ``C`` the second and third derivatives of the field as
multilinear forms, ``B_i(u, v) = Σ ∂²F_i/∂x_j∂x_k u_j v_k`` and ``C`` likewise.

*Normalisation*: ``<p, q> = 1`` and ``<q, q> = 1/2``, so that the centre manifold is
``x = x0 + z q + z̄ q̄ = x0 + 2 Re(z q)`` with ``|z|`` the (root-mean-square) amplitude of the
orbit; the normal form ``dz/dt = (μ + iω) z + c |z|² z`` written in ``z = x + i y`` then has
``l1 = Re(c) / ω`` exactly. Kuznetsov normalises ``<q, q> = 1``, which gives twice this value;
the sign, which is what decides, is the same: ``l1 < 0`` is a *supercritical* Hopf point
(stable cycles born on the side where the equilibrium is unstable), ``l1 > 0``
*subcritical* (unstable cycles around the stable equilibrium).

The derivatives are exact for one node: sympy differentiates the node's field (derived
parameters inlined) into the directional derivatives ``B(u, v)`` and ``C(u, v, w)``, printed
for numpy like the field itself. For a coupled network they are central differences of the
exact Jacobian (``B``: one difference, error ``O(h²)``; ``C``: a second difference).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.analysis.continuation.system import build_system
>>> from brainspec.schema import Continuation, Range
>>> d = Dynamics(state_variables={  # dz/dt = (mu + 2i) z - |z|^2 z: l1 = -1/2
...     "x": {"equation": "mu*x - 2*y - x*(x**2 + y**2)"},
...     "y": {"equation": "2*x + mu*y - y*(x**2 + y**2)"}}, parameters={"mu": {"value": 0.0}})
>>> spec = Continuation(free_parameters={"mu": Range(lo=-1, hi=1)})
>>> s = build_system(SimulationExperiment(dynamics=d), spec)
>>> round(first_lyapunov(s, np.zeros(2), np.array([0.0])), 12) + 0.0
-0.5
>>> criticality(-0.5)
'supercritical'
"""

from __future__ import annotations

import itertools

import numpy as np
import sympy

from brainspec.analysis.continuation.system import Compiled
from brainspec.lower.derivatives import jacobian

__all__ = ["criticality", "first_lyapunov", "multilinear"]

#: relative steps of the central differences (networks): second and third derivatives
H2, H3 = 1e-6, 2e-6
#: |l1| below DEGENERATE times the size of its terms is a degenerate (Bautin) point
DEGENERATE = 1e-9

_FORMS: dict = {}


def _forms(symbolic):
    """``(B, C)`` compiled for one node: args ``(*x, *params, *inputs, *u, *v[, *w])``."""
    key, rhs, xs, ps, us = symbolic
    if key not in _FORMS:
        if len(_FORMS) >= 16:
            _FORMS.pop(next(iter(_FORMS)))
        n = len(xs)
        u = sympy.symbols(f"_du0:{n}")
        v = sympy.symbols(f"_dv0:{n}")
        w = sympy.symbols(f"_dw0:{n}")
        first = jacobian(rhs, xs) * sympy.Matrix(u)
        second = jacobian(list(first), xs) * sympy.Matrix(v)
        third = jacobian(list(second), xs) * sympy.Matrix(w)
        base = (*xs, *ps, *us)
        _FORMS[key] = (
            Compiled((*base, *u, *v), list(second)),
            Compiled((*base, *u, *v, *w), list(third)),
        )
    return _FORMS[key]


def _split(vectors):
    """Every choice of real or imaginary part of each vector, with its complex factor."""
    for choice in itertools.product((0, 1), repeat=len(vectors)):
        factor = 1j ** sum(choice)
        yield (
            factor,
            [np.imag(a) if c else np.real(a) for a, c in zip(vectors, choice, strict=True)],
        )


def multilinear(system, x, p, *vectors) -> np.ndarray:
    """``B(u, v)`` (two vectors) or ``C(u, v, w)`` (three) of the field at ``(x, p)``; complex
    vectors by multilinearity (see the module docstring).

    >>> class Square:  # f(x) = x**2 componentwise: B(u, v) = 2 u v
    ...     symbolic, n_nodes, coupling = None, 1, None
    ...     jac = staticmethod(lambda x, p: np.diag(2 * x))
    >>> multilinear(Square(), np.array([1.0, 2.0]), None, np.array([1j, 1]), np.ones(2)).round(8)
    array([0.+2.j, 2.+0.j])
    """
    x = np.asarray(x, dtype=float)
    out = np.zeros(x.size, dtype=complex)
    exact = system.symbolic is not None and system.n_nodes == 1 and system.coupling is None
    for factor, parts in _split(vectors):
        if not any(np.any(v) for v in parts):
            continue
        value = _exact(system, x, p, parts) if exact else _differences(system, x, p, parts)
        out += factor * value
    return out


def _exact(system, x, p, parts) -> np.ndarray:
    B, C = _forms(system.symbolic)
    X, P, _, _, _ = system._args(x[:, None], p)
    U = np.zeros((system.n_inputs, 1, 1))
    vecs = [np.asarray(v, dtype=float).reshape(-1, 1, 1) for v in parts]
    form = B if len(parts) == 2 else C
    return form((1, 1), *X, *P, *U, *[row for v in vecs for row in v]).reshape(-1)


def _differences(system, x, p, parts) -> np.ndarray:
    scale = 1.0 + np.max(np.abs(x))
    u, rest = parts[0], parts[1:]
    if len(rest) == 1:
        h = H2 * scale / max(np.max(np.abs(u)), 1e-300)
        return (system.jac(x + h * u, p) - system.jac(x - h * u, p)) @ rest[0] / (2 * h)
    v, w = rest
    hu = H3 * scale / max(np.max(np.abs(u)), 1e-300)
    hv = H3 * scale / max(np.max(np.abs(v)), 1e-300)
    J = [
        system.jac(x + a * hu * u + b * hv * v, p) for a, b in ((1, 1), (1, -1), (-1, 1), (-1, -1))
    ]
    return (J[0] - J[1] - J[2] + J[3]) @ w / (4 * hu * hv)


def _critical(A):
    """``(ω, q, p)``: the critical pair's frequency and eigenvectors, ``<p, q> = 1``,
    ``<q, q> = 1/2``."""
    lam, vec = np.linalg.eig(A)
    i = int(np.argmin(np.where(lam.imag > 0, np.abs(lam.real), np.inf)))
    omega = float(lam[i].imag)
    q = vec[:, i] / (np.sqrt(2.0) * np.linalg.norm(vec[:, i]))
    mu, left = np.linalg.eig(A.T)
    j = int(np.argmin(np.abs(mu - (-1j * omega))))
    p = left[:, j]
    p = p / np.conj(np.vdot(p, q))  # <p, q> = conj(p) . q = 1
    return omega, q, p


def first_lyapunov(system, x, p, terms: bool = False):
    """The first Lyapunov coefficient ``l1`` at the Hopf point ``(x, p)`` (module docstring);
    with ``terms``, ``(l1, size)`` where ``size`` is the sum of the magnitudes of its three
    terms (for :func:`criticality`)."""
    x = np.asarray(x, dtype=float)
    A = system.jac(x, p)
    omega, q, pv = _critical(A)
    qb = np.conj(q)
    n = x.size
    t1 = np.vdot(pv, multilinear(system, x, p, q, q, qb))
    h11 = np.linalg.solve(A, multilinear(system, x, p, q, qb))
    t2 = -2 * np.vdot(pv, multilinear(system, x, p, q, h11))
    h20 = np.linalg.solve(2j * omega * np.eye(n) - A, multilinear(system, x, p, q, q))
    t3 = np.vdot(pv, multilinear(system, x, p, qb, h20))
    l1 = float(np.real(t1 + t2 + t3) / (2 * omega))
    if terms:
        return l1, float((abs(t1) + abs(t2) + abs(t3)) / (2 * omega))
    return l1


def criticality(l1: float, size: float | None = None) -> str:
    """``"supercritical"`` (``l1 < 0``), ``"subcritical"`` (``l1 > 0``) or ``"degenerate"``
    (``l1`` zero to rounding: below ``DEGENERATE`` times ``size``, the size of its terms).

    >>> criticality(0.25), criticality(1e-15, size=1.0)
    ('subcritical', 'degenerate')
    """
    if not np.isfinite(l1) or abs(l1) <= DEGENERATE * (size if size is not None else 0.0):
        return "degenerate"
    return "supercritical" if l1 < 0 else "subcritical"
