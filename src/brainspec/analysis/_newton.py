"""Numerical search for every zero of a vector field in a box (no sympy here).

:func:`search` combines two passes over a grid of ``grid_n`` points per dimension:

1. Newton's method with the exact Jacobian from *every* grid node at once (vectorised over the
   starts, steps limited to the box size, a pseudo-inverse where the Jacobian is singular);
2. every grid cell that *brackets* a zero (each component of the field takes both signs, or
   vanishes, on the cell's corners) is split in ``4**d`` parts, and Newton runs from the centre
   of every part that still brackets one; parts that hold none of the zeros found are split
   again (three levels), and what still brackets after that gets a bounded least-squares solve
   confined to it. So no zero the grid brackets is missed, even two in one cell, while false
   brackets (nullclines passing near each other) vanish on the way.

Every zero is then polished with :func:`scipy.optimize.root` (``hybr``, exact Jacobian). The
caller removes duplicates (:func:`unique`).

Examples
--------
>>> import numpy as np
>>> f = lambda z: np.stack([np.cos(z[0]) - z[1], z[1] - 0.5])
>>> j = lambda z: np.stack([[-np.sin(z[0]), -np.ones_like(z[0])],
...                         [np.zeros_like(z[0]), np.ones_like(z[0])]])
>>> roots = unique(search(f, j, np.array([-2.0, -1.0]), np.array([2.0, 1.0]), 9),
...                np.array([4.0, 2.0]))
>>> np.round(sorted(r[0] for r in roots), 6).tolist()
[-1.047198, 1.047198]
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np

__all__ = ["search", "search_sampled", "unique"]

#: a zero is accepted when every component is below this fraction of its size on the grid
FTOL = 1e-9
#: at most this many bracketing cells are searched per level
MAX_CELLS = 2000
#: how far (in cell sizes) a refined cell's outer corners reach beyond it
EDGE_SLACK = 1e-9
#: most points one refinement evaluates (cells x (sub + 1)**d); fewer splits beyond
MAX_REFINE_POINTS = 2_000_000
#: bracketing cells are split in SPLIT**d parts, LEVELS times
SPLIT, LEVELS = 4, 3


def _scaled_residual(residual, z: np.ndarray, scale: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        F = residual(z)
    out = np.max(np.abs(F) / scale.reshape(-1, *([1] * (F.ndim - 1))), axis=0)
    return np.where(np.isfinite(out), out, np.inf)


def _newton(residual, jacobian, z: np.ndarray, width: np.ndarray, max_iter: int) -> np.ndarray:
    """Vectorised Newton from every column of ``z`` (shape ``(d, N)``); returns the end points."""
    z = z.copy()
    active = np.ones(z.shape[1], dtype=bool)
    for _ in range(max_iter):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        za = z[:, idx]
        with np.errstate(all="ignore"):
            F = residual(za)
            J = np.moveaxis(jacobian(za), -1, 0)  # (N, d, d)
        ok = np.isfinite(F).all(axis=0) & np.isfinite(J).all(axis=(1, 2))
        step = np.zeros_like(za)
        if ok.any():
            rhs = F.T[ok][..., None]
            try:
                step[:, ok] = np.linalg.solve(J[ok], rhs)[..., 0].T
            except np.linalg.LinAlgError:  # some Jacobian is singular: least-norm steps
                step[:, ok] = (np.linalg.pinv(J[ok]) @ rhs)[..., 0].T
        step = np.clip(step, -width[:, None], width[:, None])
        z[:, idx] = za - step
        done = ~ok | (np.max(np.abs(step) / width[:, None], axis=0) < 1e-15)
        active[idx[done]] = False
        z[:, idx[~ok]] = np.nan
    return z


def _bracket_mask(F: np.ndarray, n_batch: int = 0) -> np.ndarray:
    """Which cells of the grid(s) ``F`` ``(d, *batch, n_1, ..., n_d)`` bracket a zero.

    A cell brackets one when every component takes both signs (or vanishes) on its corners.
    """
    d = F.shape[0]
    lead = F.shape[1 : 1 + n_batch]
    cell_shape = tuple(n - 1 for n in F.shape[1 + n_batch :])
    lo = np.full((d, *lead, *cell_shape), np.inf)
    hi = np.full((d, *lead, *cell_shape), -np.inf)
    for corner in itertools.product((0, 1), repeat=len(cell_shape)):
        sl = tuple(slice(c, c + n) for c, n in zip(corner, cell_shape, strict=True))
        vals = F[(slice(None),) * (1 + n_batch) + sl]
        lo = np.fmin(lo, vals)
        hi = np.fmax(hi, vals)
    return np.all((lo <= 0) & (hi >= 0), axis=0)


def _refine(residual, c_lo: np.ndarray, size: np.ndarray, sub: int = 4) -> np.ndarray:
    """Split each cell (lower corners ``(M, d)``, edges ``size``) into ``sub**d`` parts.

    Returns the lower corners ``(K, d)`` of the parts that bracket a zero.
    """
    m, d = c_lo.shape
    # in many dimensions sub**d parts do not fit in memory: split less, or not at all
    sub = min(sub, int((MAX_REFINE_POINTS / max(m, 1)) ** (1.0 / d)) - 1)
    if sub < 2:
        return c_lo
    t = np.linspace(0.0, 1.0, sub + 1)
    # the outer corners a hair beyond the cell: corners built as c_lo + k * size / sub round,
    # and a zero on the cell's edge (or in the rounding gap) must stay bracketed
    t[0], t[-1] = -EDGE_SLACK, 1.0 + EDGE_SLACK
    offsets = np.stack(np.meshgrid(*([t] * d), indexing="ij")) * size.reshape(d, *([1] * d))
    Z = c_lo.T.reshape(d, m, *([1] * d)) + offsets[:, None]
    with np.errstate(all="ignore"):
        mask = _bracket_mask(residual(Z), 1)  # (M, sub, ..., sub)
    where = np.argwhere(mask)
    return c_lo[where[:, 0]] + where[:, 1:] * (size / sub)


def _polish(residual, jacobian, z: np.ndarray, scale: np.ndarray) -> np.ndarray:
    from scipy import optimize

    def fun(v):
        return residual(v[:, None])[:, 0]

    def jac(v):
        return jacobian(v[:, None])[..., 0]

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        sol = optimize.root(fun, z, jac=jac, method="hybr", options={"xtol": 1e-14})
    if np.all(np.isfinite(sol.x)):
        before = _scaled_residual(residual, z[:, None], scale)[0]
        after = _scaled_residual(residual, sol.x[:, None], scale)[0]
        if after <= before:
            return sol.x
    return z


def unique(points, width: np.ndarray, tol: float = 1e-6) -> list[np.ndarray]:
    """``points`` without repeats: two closer than ``tol · width`` in every coordinate are one.

    The first of a group is kept.
    """
    points = list(points)
    if len(points) > 50:  # many starts end on the same few zeros: drop exact repeats first
        arr = np.array(points)
        _, first = np.unique(np.round(arr / (tol * width)), axis=0, return_index=True)
        points = [points[i] for i in np.sort(first)]
    kept: list[np.ndarray] = []
    for p in points:
        if not any(np.all(np.abs(p - q) <= tol * width) for q in kept):
            kept.append(p)
    return kept


def search(residual, jacobian, lo, hi, grid_n: int, *, max_iter: int = 100) -> list[np.ndarray]:
    """Every zero found in the box ``[lo, hi]`` (see the module docstring), possibly repeated.

    ``residual(z)`` maps ``(d, ...)`` arrays to the field ``(d, ...)``; ``jacobian(z)`` to
    ``(d, d, ...)``.
    """
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    d = lo.size
    width = np.where(hi > lo, hi - lo, 1.0)
    axes = [
        np.linspace(a, b, grid_n) if b > a else np.array([a]) for a, b in zip(lo, hi, strict=True)
    ]
    Z = np.stack(np.meshgrid(*axes, indexing="ij"))
    with np.errstate(all="ignore"):
        F = residual(Z)
    finite = np.where(np.isfinite(F), np.abs(F), np.nan).reshape(d, -1)
    scale = np.nanmax(np.where(np.isnan(finite), -np.inf, finite), axis=1)
    scale = np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)
    slack = 1e-9 * width

    def inside(z):
        return np.all((z >= (lo - slack)[:, None]) & (z <= (hi + slack)[:, None]), axis=0)

    def accepted(z):
        return inside(z) & (_scaled_residual(residual, z, scale) <= FTOL)

    ends = _newton(residual, jacobian, Z.reshape(d, -1), width, max_iter)
    found = unique(ends[:, accepted(ends)].T, width, 1e-9)

    if all(len(a) > 1 for a in axes):
        cells = np.argwhere(_bracket_mask(F))
    else:
        cells = np.empty((0, d), dtype=int)
    if len(cells) > MAX_CELLS:
        warnings.warn(
            f"{len(cells)} grid cells bracket an equilibrium; solving in the first {MAX_CELLS} "
            "only (are the equilibria isolated?)",
            RuntimeWarning,
            stacklevel=3,
        )
        cells = cells[:MAX_CELLS]
    size = np.array([(a[1] - a[0]) if len(a) > 1 else 0.0 for a in axes])
    open_lo = np.array([[axes[i][k] for i, k in enumerate(cell)] for cell in cells]).reshape(-1, d)

    def holds_none(corners, edge):
        if not found:
            return np.ones(len(corners), dtype=bool)
        P = np.array(found)[None, :, :]  # (1, n_found, d)
        lo_, hi_ = corners[:, None, :] - slack, corners[:, None, :] + edge + slack
        return ~np.any(np.all((P >= lo_) & (P <= hi_), axis=2), axis=1)

    # Split the bracketing cells, run Newton from the parts that still bracket a zero, and keep
    # splitting the parts that hold none of the zeros found: false brackets vanish on the way.
    for _ in range(LEVELS):
        if not len(open_lo):
            break
        parts = _refine(residual, open_lo, size, SPLIT)
        size = size / SPLIT
        if len(parts) > MAX_CELLS:
            warnings.warn(
                f"{len(parts)} cells bracket an equilibrium; searching the first {MAX_CELLS} "
                "only (are the equilibria isolated?)",
                RuntimeWarning,
                stacklevel=3,
            )
            parts = parts[:MAX_CELLS]
        if len(parts):
            ends = _newton(residual, jacobian, (parts + size / 2).T, width, max_iter)
            found += unique(ends[:, accepted(ends)].T, width, 1e-9)
        open_lo = parts[holds_none(parts, size)]
    if len(open_lo):
        from scipy import optimize

        for cl in open_lo[:MAX_CELLS]:  # what still brackets but holds no zero found: solve in it
            with np.errstate(all="ignore"):
                sol = optimize.least_squares(
                    lambda v: residual(v[:, None])[:, 0] / scale,
                    cl + size / 2,
                    jac=lambda v: jacobian(v[:, None])[..., 0] / scale[:, None],
                    bounds=(cl - slack, cl + size + slack),
                    method="trf",
                    xtol=1e-15,
                    ftol=1e-15,
                    gtol=1e-15,
                    max_nfev=50,
                )
            if accepted(sol.x[:, None])[0]:
                found.append(sol.x)
    polished = [_polish(residual, jacobian, p, scale) for p in unique(found, width, 1e-9)]
    return [p for p in polished if accepted(p[:, None])[0]]


def search_sampled(residual, jacobian, lo, hi, n_starts: int, *, max_iter: int = 100, seed=0):
    """Zeros found by Newton from ``n_starts`` scrambled Sobol points of the box (no grid, so
    no bracketing: for many dimensions, where a grid of even 3 points per axis is too big).

    Returns the polished zeros inside the box, possibly repeated (like :func:`search`).
    """
    from scipy.stats import qmc

    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    d = lo.size
    width = np.where(hi > lo, hi - lo, 1.0)
    unit = qmc.Sobol(d, scramble=True, seed=seed).random(n_starts)
    starts = (lo + unit * (hi - lo)).T
    with np.errstate(all="ignore"):
        F = residual(starts)
    finite = np.where(np.isfinite(F), np.abs(F), -np.inf)
    scale = np.max(finite, axis=1)
    scale = np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)
    slack = 1e-9 * width

    def accepted(z):
        inside = np.all((z >= (lo - slack)[:, None]) & (z <= (hi + slack)[:, None]), axis=0)
        return inside & (_scaled_residual(residual, z, scale) <= FTOL)

    ends = _newton(residual, jacobian, starts, width, max_iter)
    found = unique(ends[:, accepted(ends)].T, width, 1e-9)
    polished = [_polish(residual, jacobian, p, scale) for p in found]
    return [p for p in polished if accepted(p[:, None])[0]]
