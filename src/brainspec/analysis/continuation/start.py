"""Where a time integration settles: an equilibrium or a periodic orbit, with its period.

:func:`settle` integrates the field (LSODA with the exact Jacobian, tight tolerances) and
looks at the second half of the run. It has settled on an *equilibrium* when every state
varies by less than ``STILL`` (relative) there. Otherwise the state with the largest range is
cut at the middle of its range: the upward crossings (each located by Brent's method on the
dense output) are Poincaré sections. The orbit has settled on a *cycle* when, for the
smallest ``m`` of 1 to ``MAX_LAG`` (an orbit may cross the level ``m`` times per period), the
states at the last crossings ``K``, ``K - m`` and ``K - 2m`` agree to ``SETTLED`` of the
orbit's size and the two periods ``t_K - t_{K-m}`` and ``t_{K-m} - t_{K-2m}`` agree to
``SETTLED``; its period is the last of them. Anything else (a transient still decaying,
a torus, chaos) has not settled.

Examples
--------
>>> class Circle:  # r' = r(1 - r^2), theta' = 2: the unit circle, period pi
...     dim = 2
...     def f(self, x, p):
...         r2 = x[0] ** 2 + x[1] ** 2
...         return np.array([x[0] * (1 - r2) - 2 * x[1], x[1] * (1 - r2) + 2 * x[0]])
...     def jac(self, x, p):
...         a, b = x
...         return np.array([[1 - 3 * a * a - b * b, -2 * a * b - 2],
...                          [-2 * a * b + 2, 1 - a * a - 3 * b * b]])
>>> s = settle(Circle(), np.array([0.5, 0.0]), None, 60.0)
>>> s.kind, round(s.period, 8), np.round(np.hypot(*s.orbit(np.array([0.0, 0.3])).T), 6).tolist()
('cycle', 3.14159265, [1.0, 1.0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize
from scipy.integrate import solve_ivp

__all__ = ["Settled", "settle"]

#: every state varying by less than STILL (relative to 1 + |x|) over the second half: at rest
STILL = 1e-7
#: crossings' states and periods agree to SETTLED (relative): settled on a cycle (Newton
#: on the collocation equations then closes the orbit exactly)
SETTLED = 1e-2
#: at most this many crossings of the level per period
MAX_LAG = 4
#: samples of the second half of the run
SAMPLES = 20000


@dataclass
class Settled:
    """What a time integration settled on.

    ``kind`` is ``"equilibrium"`` (``x``: the last state), ``"cycle"`` (``x``: the state at a
    crossing, ``period`` and ``orbit(tau)``: the states at normalised times ``tau`` in
    ``[0, 1]`` after it, ``(len(tau), n)``) or ``"unsettled"``.
    """

    kind: str
    x: np.ndarray
    period: float | None = None
    orbit: object = None


class _Orbit:
    """The states at normalised times ``tau`` of one period from ``t0``."""

    def __init__(self, dense, t0: float, period: float):
        self.dense, self.t0, self.period = dense, float(t0), float(period)

    def __call__(self, tau) -> np.ndarray:
        return self.dense(self.t0 + self.period * np.asarray(tau, dtype=float)).T


def settle(system, x0: np.ndarray, p, duration: float) -> Settled:
    """Integrate ``system`` from ``x0`` at parameters ``p`` for ``duration`` (module
    docstring)."""
    with np.errstate(all="ignore"):
        sol = solve_ivp(
            lambda t, x: system.f(x, p),
            (0.0, float(duration)),
            np.asarray(x0, dtype=float),
            method="LSODA",
            jac=lambda t, x: system.jac(x, p),
            rtol=1e-10,
            atol=1e-12,
            dense_output=True,
        )
    end = sol.y[:, -1]
    if not sol.success or not np.all(np.isfinite(end)):
        return Settled("unsettled", end)
    t = np.linspace(0.5 * duration, duration, SAMPLES)
    X = sol.sol(t)
    spread = X.max(axis=1) - X.min(axis=1)
    if np.all(spread <= STILL * (1.0 + np.abs(X).max(axis=1))):
        return Settled("equilibrium", end)
    k = int(np.argmax(spread))
    level = 0.5 * (X[k].max() + X[k].min())
    up = np.flatnonzero((X[k, :-1] < level) & (X[k, 1:] >= level))
    times = []
    for i in up:
        g = lambda s: sol.sol(s)[k] - level  # noqa: E731
        times.append(optimize.brentq(g, t[i], t[i + 1], xtol=1e-14 * duration, rtol=1e-15))
    times = np.array(times)
    states = sol.sol(times).T if times.size else np.empty((0, end.size))
    size = np.linalg.norm(spread)
    K = times.size - 1
    for m in range(1, MAX_LAG + 1):
        if K - 2 * m < 0:
            break
        a, b, c = states[K], states[K - m], states[K - 2 * m]
        T1, T2 = times[K] - times[K - m], times[K - m] - times[K - 2 * m]
        if (
            np.linalg.norm(a - b) <= SETTLED * size
            and np.linalg.norm(b - c) <= SETTLED * size
            and abs(T1 - T2) <= SETTLED * T1
        ):
            return Settled("cycle", b, float(T1), _Orbit(sol.sol, times[K - m], T1))
    return Settled("unsettled", end)
