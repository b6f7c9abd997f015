"""Periodic orbits born at Hopf points, by orthogonal collocation, continued in the parameter.

The orbit ``x(τ)``, ``τ = t / T`` in ``[0, 1]``, solves ``x' = T f(x, p)``, ``x(0) = x(1)``. The
interval is cut into ``INTERVALS`` equal pieces; on each, ``x`` is the polynomial of degree
``DEGREE`` through its values at ``DEGREE + 1`` equally spaced nodes (shared between
neighbours, and the last with the first: periodicity), and the equation holds at the
``DEGREE`` Gauss–Legendre points (AUTO's discretisation). With the integral phase condition
``∫ <x, x_ref'> dτ = 0`` (``x_ref`` the previous orbit) the unknowns ``(nodes, T, p)`` form a
curve, continued by :mod:`~brainspec.analysis.continuation.arclength` with the exact, sparse
Jacobian. The arclength weighs the nodes by ``1 / (number of nodes)`` (an L2 norm of the orbit)
and the period relative to the period at the Hopf point.

*Floquet multipliers* are the eigenvalues of the monodromy matrix, the product of the
collocation's transfer matrices over the intervals (the linearised collocation equations of
each interval solved for its end value given its start value). The trivial multiplier (1) is
the one whose eigenvector is closest to the flow direction ``f(x(0))``; it is listed first.
Test functions: the parameter component of the tangent (a *fold of cycles*, a multiplier
through +1), ``prod(μ_i + 1)`` (*period doubling*, through -1) and ``prod_{i<j}(μ_i μ_j - 1)``
over the nontrivial multipliers (*torus*: a complex pair through the unit circle; a real pair
with product 1 is not reported). The last two are only evaluated while the multipliers can be
trusted (the trivial one within ``TRIVIAL_TOL`` of 1, none above ``MAX_MULTIPLIER``: near a
homoclinic orbit the product of transfer matrices loses them).

A family starts at a Hopf point ``(x_H, p_H, ω)`` from ``x_H + ε Re(q e^{2πiτ})`` (``q`` the
critical eigenvector) with period ``2π/ω`` (:func:`cycle_family`), or from a periodic orbit
(one a time integration settled on: :func:`orbit_family`, continued in both directions), and
stops at the ends of the parameter interval, when its period grows beyond ``MAX_PERIOD`` times
the period it started with (a homoclinic orbit or a saddle-node on the cycle near: see
:mod:`~brainspec.analysis.continuation.ends`), or when it shrinks back to an equilibrium (a
Hopf point: below half the first amplitude for a family born at a Hopf point, below
``SHRINK`` times the largest amplitude for one started from an orbit).

Examples
--------
>>> float(np.round(collocation_matrices(3)[0].sum(), 12))  # Lagrange weights sum to one per point
3.0
"""

from __future__ import annotations

import copy
import math

import numpy as np
from scipy import sparse

from brainspec.analysis.continuation.arclength import correct, initial_tangent, signed_min, trace
from brainspec.analysis.continuation.result import ORBIT_POINTS

__all__ = ["CycleCurve", "collocation_matrices", "cycle_family", "orbit_family"]

#: mesh intervals and polynomial degree of the collocation
INTERVALS, DEGREE = 40, 4
#: a family stops when its period exceeds MAX_PERIOD times the period at its Hopf point
MAX_PERIOD = 20.0
#: points per interval at which an orbit's extremes are evaluated
FINE = 8
#: multipliers are trusted while the trivial one is within TRIVIAL_TOL of 1 and none exceeds
#: MAX_MULTIPLIER; a located period doubling or torus needs its multiplier(s) within CONFIRM_TOL
TRIVIAL_TOL, MAX_MULTIPLIER, CONFIRM_TOL = 1e-3, 1e8, 1e-4
#: a located fold of cycles needs a nontrivial multiplier within FOLD_TOL of +1
FOLD_TOL = 1e-2
#: the mesh is adapted every ADAPT steps; the error density is floored at FLOOR times its top
ADAPT, FLOOR = 3, 0.05
#: a family started from an orbit has shrunk to an equilibrium below SHRINK times its largest
#: amplitude
SHRINK = 0.02


def collocation_matrices(m: int):
    """``(L, D, z, w)``: Lagrange basis values ``L[c, k]`` and derivatives ``D[c, k]`` of the
    nodes ``k/m`` at the Gauss points ``z`` of ``[0, 1]`` (weights ``w``)."""
    g, w = np.polynomial.legendre.leggauss(m)
    z, w = (g + 1) / 2, w / 2
    return (*basis(np.linspace(0, 1, m + 1), z), z, w)


def basis(nodes: np.ndarray, z: np.ndarray):
    """Lagrange basis of ``nodes`` at ``z``: values ``(len(z), len(nodes))`` and derivatives."""
    P = np.polynomial.polynomial
    L = np.empty((z.size, nodes.size))
    D = np.empty_like(L)
    for k, zk in enumerate(nodes):
        others = np.delete(nodes, k)
        coef = P.polyfromroots(others) / np.prod(zk - others)
        L[:, k] = P.polyval(z, coef)
        D[:, k] = P.polyval(z, P.polyder(coef))
    return L, D


def lagrange(nodes: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The Lagrange basis of ``nodes`` at ``z``, ``(len(z), len(nodes))`` (values only)."""
    diff = z[:, None] - nodes[None, :]
    out = np.empty_like(diff)
    for k in range(nodes.size):
        others = np.arange(nodes.size) != k
        out[:, k] = np.prod(diff[:, others], axis=1) / np.prod(nodes[k] - nodes[others])
    return out


class CycleCurve:
    """The collocation system of periodic orbits in free parameter ``k`` (module docstring)."""

    tests = ("fold_of_cycles", "period_doubling", "torus", "end", "end")
    terminal = frozenset({"end"})
    chord = True

    def __init__(self, system, p, bounds, T0, k: int = 0, N: int | None = None, m=None):
        N, m = N or INTERVALS, m or DEGREE
        self.system, self.k, self.N, self.m = system, k, N, m
        self.p = np.array(p, dtype=float)
        self.lo, self.hi = float(bounds[0]), float(bounds[1])
        self.T0 = float(T0)
        self.n = n = system.dim
        self.L, self.D, _, self.w = collocation_matrices(m)
        self.mesh = np.linspace(0.0, 1.0, N + 1)
        self.h = np.diff(self.mesh)
        self.steps = 0
        self.idx = (np.arange(N)[:, None] * m + np.arange(m + 1)[None, :]) % (N * m)
        self.Lfine = basis(np.linspace(0, 1, m + 1), np.linspace(0, 1, FINE, endpoint=False))[0]
        size = N * m * n
        self.weights = np.concatenate([np.full(size, 1.0 / (N * m)), [1.0 / self.T0**2, 1.0]])
        # the sparsity pattern of the collocation blocks: rows (j, c, a), columns (idx[j, k], b)
        j, c, kk, a, b = np.meshgrid(
            np.arange(N), np.arange(m), np.arange(m + 1), np.arange(n), np.arange(n), indexing="ij"
        )
        self.rows = ((j * m + c) * n + a).ravel()
        self.cols = (self.idx[j, kk] * n + b).ravel()
        self.phase_row = np.zeros(size)
        every = np.arange(size)
        self.all_rows = np.concatenate([self.rows, every, every, np.full(size, size)])
        self.all_cols = np.concatenate(
            [self.cols, np.full(size, size), np.full(size, size + 1), every]
        )
        self.shape = (size + 1, size + 2)
        self.first = None
        self.largest = 0.0
        #: born at a Hopf point (T0 its period), or started from an orbit of period T0
        self.from_hopf = True

    # -- the orbit --------------------------------------------------------------------------
    def params(self, u):
        p = self.p.copy()
        p[self.k] = u[-1]
        return p

    def nodes(self, u) -> np.ndarray:
        """The orbit at the mesh's nodes, ``(N, m + 1, n)`` (the last node of each interval is
        the first of the next)."""
        return u[:-2].reshape(self.N * self.m, self.n)[self.idx]

    def orbit(self, u) -> np.ndarray:
        """The orbit at its ``N m + 1`` nodes (the first repeated at the end), ``(nodes, n)``."""
        Y = u[:-2].reshape(self.N * self.m, self.n)
        return np.vstack([Y, Y[:1]])

    def fine(self, u) -> np.ndarray:
        """The orbit at ``FINE`` points per interval, ``(N FINE, n)``."""
        return np.einsum("ck,jkn->jcn", self.Lfine, self.nodes(u)).reshape(-1, self.n)

    def at_gauss(self, u):
        Yn = self.nodes(u)
        Xc = np.einsum("ck,jkn->jcn", self.L, Yn)
        dX = np.einsum("ck,jkn->jcn", self.D, Yn) / self.h[:, None, None]
        return Xc, dX

    def set_reference(self, u) -> None:
        """Use the orbit of ``u`` as the phase condition's reference."""
        _, dX = self.at_gauss(u)
        weights = (self.h[:, None] * self.w[None, :])[:, :, None] * dX  # (N, m, n)
        coef = np.einsum("ck,jcn->jkn", self.L, weights)  # on the nodes of each interval
        row = np.zeros((self.N * self.m, self.n))
        np.add.at(row, self.idx, coef)
        self.phase_row = row.ravel()

    # -- the curve --------------------------------------------------------------------------
    def residual(self, u):
        Xc, dX = self.at_gauss(u)
        F = self.system.f(Xc.reshape(-1, self.n).T, self.params(u)).T
        R = dX.reshape(-1, self.n) - u[-2] * F
        return np.append(R.ravel(), self.phase_row @ u[:-2])

    def _blocks(self, u):
        """The collocation blocks ``(N, m, m + 1, n, n)`` and the columns of ``T`` and ``p``."""
        Xc, _ = self.at_gauss(u)
        pts, p = Xc.reshape(-1, self.n).T, self.params(u)
        J = np.moveaxis(self.system.jac(pts, p), -1, 0).reshape(self.N, self.m, self.n, self.n)
        T = u[-2]
        eye = np.eye(self.n)
        blocks = (self.D[None, :, :, None, None] / self.h[:, None, None, None, None]) * eye
        blocks = blocks - T * self.L[None, :, :, None, None] * J[:, :, None, :, :]
        dT = -self.system.f(pts, p).T.ravel()
        dp = -T * self.system.dfdp(pts, p)[:, self.k, :].T.ravel()
        return blocks, dT, dp

    def jacobian(self, u):
        blocks, dT, dp = self._blocks(u)
        data = np.concatenate([blocks.ravel(), dT, dp, self.phase_row])
        return sparse.coo_matrix((data, (self.all_rows, self.all_cols)), shape=self.shape)

    def multipliers(self, u) -> np.ndarray:
        """The Floquet multipliers, the trivial one first, then by decreasing modulus."""
        blocks, _, _ = self._blocks(u)
        n, m = self.n, self.m
        A = np.moveaxis(blocks, 3, 2).reshape(self.N, m * n, (m + 1) * n)
        P = np.linalg.solve(A[:, :, n:], -A[:, :, :n])[:, -n:, :]  # interval transfer matrices
        M = np.eye(n)
        for Pj in P:
            M = Pj @ M
        mu, vec = np.linalg.eig(M)
        flow = self.system.f(self.nodes(u)[0, 0], self.params(u))
        align = np.abs(np.conj(vec).T @ flow) / (np.linalg.norm(vec, axis=0) + 1e-300)
        trivial = int(np.argmax(align))
        rest = [i for i in np.argsort(-np.abs(mu)) if i != trivial]
        return mu[[trivial, *rest]].astype(complex)

    def examine(self, u, t):
        mu = self.multipliers(u)
        rest = mu[1:]
        i, j = np.triu_indices(rest.size, 1)
        # multipliers from a product of transfer matrices lose their accuracy when they span
        # too many orders of magnitude (near a homoclinic orbit): then none is tested
        reliable = abs(mu[0] - 1.0) <= TRIVIAL_TOL and np.max(np.abs(mu)) <= MAX_MULTIPLIER
        values = np.array(
            [
                t[-1],
                signed_min(rest + 1.0) if reliable else np.nan,
                signed_min(rest[i] * rest[j] - 1.0) if reliable else np.nan,
                u[-1] - self.lo,
                self.hi - u[-1],
            ]
        )
        X = self.fine(u)
        orbit = self.interpolate(u, np.linspace(0.0, 1.0, ORBIT_POINTS))
        info = {"multipliers": mu, "max": X.max(axis=0), "min": X.min(axis=0), "orbit": orbit}
        return values, info

    def confirm(self, kind, u, t, info):
        rest = info["multipliers"][1:]
        if kind == "fold_of_cycles" and rest.size:
            # a turn of the parameter with no multiplier near +1 is not a fold of cycles (the
            # period growing towards a homoclinic orbit turns it back and forth by rounding)
            if np.min(np.abs(rest - 1.0)) > FOLD_TOL:
                return None
        if kind == "period_doubling":
            real = rest[np.abs(rest.imag) <= 1e-6]
            if not real.size or np.min(np.abs(real + 1.0)) > CONFIRM_TOL:
                return None
        if kind == "torus":
            pairs = rest[np.abs(rest.imag) > 1e-6]
            if not pairs.size or np.min(np.abs(np.abs(pairs) - 1.0)) > CONFIRM_TOL:
                return None
        return kind

    def accept(self, u, t):
        self.steps += 1
        if self.steps % ADAPT == 0:
            u, t = self.adapt(u, t)
            self.set_reference(u)
            return u, t
        self.set_reference(u)
        return None

    def interpolate(self, u, tau: np.ndarray) -> np.ndarray:
        """The orbit of ``u`` (on the current mesh) at the times ``tau``, ``(len(tau), n)``."""
        j = np.clip(np.searchsorted(self.mesh, tau, side="right") - 1, 0, self.N - 1)
        z = (tau - self.mesh[j]) / self.h[j]
        Lz = lagrange(np.linspace(0, 1, self.m + 1), z)
        return np.einsum("pk,pkn->pn", Lz, self.nodes(u)[j])

    def adapt(self, u, t):
        """``(u, t)`` on a new mesh that equidistributes ``|x^(m)|^(1/m)`` (the collocation
        error's density), the old orbit and tangent interpolated onto it."""
        m = self.m
        k = np.arange(m + 1)
        c = np.array([(-1.0) ** (m - i) * math.comb(m, i) for i in k]) * m**m
        rho = np.linalg.norm(np.einsum("k,jkn->jn", c, self.nodes(u)), axis=1) / self.h**m
        rho = np.maximum(rho ** (1.0 / m), FLOOR * rho.max() ** (1.0 / m) + 1e-300)
        cumulative = np.concatenate([[0.0], np.cumsum(rho * self.h)])
        mesh = np.interp(np.linspace(0, cumulative[-1], self.N + 1), cumulative, self.mesh)
        mesh[0], mesh[-1] = 0.0, 1.0
        tau = (mesh[:-1, None] + np.diff(mesh)[:, None] * k[None, :m] / m).ravel()
        new_u = np.concatenate([self.interpolate(u, tau).ravel(), u[-2:]])
        new_t = np.concatenate([self.interpolate(t, tau).ravel(), t[-2:]])
        self.mesh, self.h = mesh, np.diff(mesh)
        return new_u, new_t / np.sqrt(np.sum(self.weights * new_t**2))

    def stop(self, u, t, info):
        if u[-2] > MAX_PERIOD * self.T0:
            where = "at the Hopf point" if self.from_hopf else "of the first orbit"
            return (
                f"the period grew beyond {MAX_PERIOD:g} times the period {where} "
                "(a homoclinic orbit near?)"
            )
        size = float(np.max(info["max"] - info["min"]))
        self.largest = max(self.largest, size)
        if self.first is None:
            self.first = size
        elif self.from_hopf and size < 0.5 * self.first:
            return "the cycles shrank to an equilibrium (another Hopf point)"
        elif not self.from_hopf and size < SHRINK * self.largest:
            return "the cycles shrank to an equilibrium (a Hopf point)"
        return None

    # -- the start --------------------------------------------------------------------------
    def times(self) -> np.ndarray:
        """The normalised times of the distinct nodes."""
        k = np.arange(self.m)[None, :] / self.m
        return (self.mesh[:-1, None] + self.h[:, None] * k).ravel()


def cycle_family(system, hopf_x, hopf_p, bounds, opts, k: int = 0, **mesh):
    """``(curve, points, reason)``: the cycles born at the Hopf point ``(hopf_x, hopf_p)``
    (``hopf_p``: every free parameter's value), or None when no first cycle converges."""
    J = system.jac(hopf_x, hopf_p)
    lam, vec = np.linalg.eig(J)
    i = int(np.argmin(np.where(lam.imag > 0, np.abs(lam.real), np.inf)))
    omega, q = float(lam[i].imag), vec[:, i]
    # rotate q so that its real and imaginary parts are orthogonal, Re q the larger
    a, b = q.real, q.imag
    theta = 0.5 * np.arctan2(-2 * a @ b, a @ a - b @ b)
    q = q * np.exp(1j * theta)
    if np.linalg.norm(q.real) < np.linalg.norm(q.imag):
        q = q * 1j
    T0 = 2 * np.pi / omega
    curve = CycleCurve(system, hopf_p, bounds, T0, k, **mesh)
    tau = curve.times()
    phi = np.outer(np.cos(2 * np.pi * tau), q.real) - np.outer(np.sin(2 * np.pi * tau), q.imag)
    base = np.concatenate([np.tile(hopf_x, tau.size), [T0, hopf_p[k]]])
    direction = np.concatenate([phi.ravel(), [0.0, 0.0]])
    direction /= np.sqrt(np.sum(curve.weights * direction**2))
    curve.set_reference(base + direction)
    h, first = opts.ds, None
    while h >= opts.ds_min and first is None:
        first, _, _ = correct(curve, base + h * direction, direction)
        h *= 0.5
    if first is None:
        return None
    curve.set_reference(first)
    t0 = initial_tangent(curve, first, direction)
    result = trace(curve, first, t0, opts, +1)
    return curve, result.points, result.reason


def orbit_family(system, orbit, period: float, p, bounds, opts, k: int = 0, **mesh):
    """``(curve, points, reasons, start)``: the family of cycles through a periodic orbit of
    ``period`` at parameters ``p`` (``orbit(tau)``: the states at normalised times ``tau``,
    ``(len(tau), n)``), in both directions of the parameter; ``points`` are ordered along the
    family, ``points[start]`` is the orbit given (corrected onto the collocation), ``reasons``
    say why each end ended. None when the orbit does not converge.

    The orbit is corrected at fixed parameter (Newton on the collocation equations), the mesh
    adapted to it once and the orbit corrected again before the family is traced.
    """
    curve = CycleCurve(system, p, bounds, period, k, **mesh)
    curve.from_hopf = False
    u0 = np.concatenate([np.asarray(orbit(curve.times()), float).ravel(), [period, p[k]]])
    along_p = np.zeros(u0.size)
    along_p[-1] = 1.0  # the correction keeps the parameter
    curve.set_reference(u0)
    first, _, _ = correct(curve, u0, along_p, max_iter=30)
    if first is None:
        return None
    first, _ = curve.adapt(first, along_p)
    curve.set_reference(first)
    first, _, _ = correct(curve, first, along_p, max_iter=30)
    if first is None:
        return None
    curve.set_reference(first)
    t0 = initial_tangent(curve, first, along_p)
    start_curve = copy.deepcopy(curve)
    forward = trace(curve, first, t0, opts, +1)
    backward = trace(start_curve, first, t0, opts, -1)
    points = [*reversed(backward.points), *forward.points[1:]]
    return curve, points, [backward.reason, forward.reason], len(backward.points) - 1
