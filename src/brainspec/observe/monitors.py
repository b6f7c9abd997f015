"""Sampling monitors: pure functions on recorded traces.

Every function takes a trace whose first axis is time, e.g. ``(time, variable, node[, batch])``,
and the time of each row (``times``, in the run's time unit, ms by default), and returns
``(times, values)`` with the other axes untouched.

- :func:`raw`: every row, unchanged.
- :func:`subsample`: the rows at ``t = k * period`` exactly (``period`` must be a whole number
  of steps ``dt``).
- :func:`temporal_average`: the mean over each window ``(k - 1) * period < t <= k * period``
  (``period / dt`` rows); incomplete windows at either end are dropped. The average is stamped at
  the window's centre ``(k - 1/2) * period``, as TVB's ``TemporalAverage`` monitor does
  (``time = (step - istep / 2) * dt``); ``stamp="end"`` stamps it at ``k * period`` instead.

Windows and samples are aligned to multiples of ``period`` in absolute time, so a transient that
is not a whole number of periods shifts nothing.

Examples
--------
>>> import numpy as np
>>> times = np.arange(1, 9) * 0.5                # dt = 0.5: 0.5, 1.0, ..., 4.0
>>> trace = times[:, None, None] * np.ones((1, 1, 2))
>>> t, x = subsample(trace, times, period=1.0, dt=0.5)
>>> t.tolist(), x[:, 0, 0].tolist()
([1.0, 2.0, 3.0, 4.0], [1.0, 2.0, 3.0, 4.0])
>>> t, x = temporal_average(trace, times, period=2.0, dt=0.5)
>>> t.tolist(), x[:, 0, 1].tolist()
([1.0, 3.0], [1.25, 3.25])
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from brainspec.errors import SpecError

__all__ = [
    "complete_windows",
    "period_steps",
    "raw",
    "sample_rows",
    "subsample",
    "temporal_average",
]


def period_steps(period: float, dt: float, what: str = "period") -> int:
    """``period / dt`` as a whole number of steps, or a :class:`SpecError`.

    Examples
    --------
    >>> period_steps(2.0, 0.5)
    4
    >>> try:
    ...     period_steps(1.0, 0.3)
    ... except ValueError as err:
    ...     print(err.args[0].splitlines()[0])
    period (1) is not a whole number of steps of 0.3
    """
    if not (period > 0 and dt > 0):
        raise SpecError(f"{what} ({period:g}) and the step ({dt:g}) must be positive")
    n = round(period / dt)
    if n < 1 or abs(n * dt - period) > 1e-9 * max(1.0, abs(period)):
        raise SpecError(
            f"{what} ({period:g}) is not a whole number of steps of {dt:g}",
            hint=f"use a {what} that is a multiple of the step, e.g. {max(n, 1) * dt:g}",
        )
    return n


def _steps(times: np.ndarray, dt: float) -> np.ndarray:
    """The step number of each time (times are whole multiples of dt)."""
    return np.rint(np.asarray(times, dtype=float) / dt).astype(np.int64)


def _check(trace: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    trace = np.asarray(trace)
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or trace.shape[:1] != times.shape:
        raise SpecError(
            f"the trace has {trace.shape[0] if trace.ndim else 0} rows but {times.size} times"
        )
    return trace, times


def sample_rows(times: np.ndarray, period: float, dt: float) -> np.ndarray:
    """Indices of the rows at ``t = k * period`` (``period`` a multiple of ``dt``).

    Examples
    --------
    >>> sample_rows(np.arange(1, 11) * 0.1, 0.3, 0.1).tolist()
    [2, 5, 8]
    """
    m = period_steps(period, dt)
    return np.flatnonzero(_steps(times, dt) % m == 0)


def raw(trace: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every recorded row: ``(times, trace)`` unchanged (checked for agreeing lengths).

    Examples
    --------
    >>> t, x = raw(np.zeros((3, 1, 1)), np.array([1.0, 2.0, 3.0]))
    >>> t.tolist(), x.shape
    ([1.0, 2.0, 3.0], (3, 1, 1))
    """
    return _check(trace, times)[::-1]


def subsample(
    trace: np.ndarray, times: np.ndarray, period: float, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """The rows at ``t = k * period`` exactly; ``period`` must be a multiple of ``dt``.

    Parameters
    ----------
    trace
        ``(time, ...)`` recorded values.
    times
        ``(time,)`` the time of each row, whole multiples of ``dt``.
    period, dt
        The sampling period and the integration step (same unit as ``times``).

    Returns
    -------
    times, values
        The sampled times and rows.

    Examples
    --------
    >>> t, x = subsample(np.arange(6.0)[:, None], np.arange(1, 7) * 1.0, period=3.0, dt=1.0)
    >>> t.tolist(), x[:, 0].tolist()
    ([3.0, 6.0], [2.0, 5.0])
    """
    trace, times = _check(trace, times)
    rows = sample_rows(times, period, dt)
    return times[rows], trace[rows]


def complete_windows(times, values, dt: float, steps: int, waiting=None):
    """``(times, values, waiting)``: the rows of ``waiting`` (the rows left from the previous
    piece) and this piece up to the end of the last whole window of ``steps`` steps (windows end
    at multiples of ``steps * dt``), and the rows after it, which wait for the next piece.

    Examples
    --------
    >>> t, v, rest = complete_windows(np.arange(1.0, 6.0), np.arange(5.0), 1.0, 2)
    >>> t.tolist(), rest[0].tolist()
    ([1.0, 2.0, 3.0, 4.0], [5.0])
    """
    if waiting is not None:
        times = np.concatenate([waiting[0], times])
        values = np.concatenate([waiting[1], values])
    ends = np.flatnonzero(_steps(times, dt) % steps == 0)
    cut = int(ends[-1]) + 1 if ends.size else 0
    return times[:cut], values[:cut], (times[cut:], values[cut:])


def temporal_average(
    trace: np.ndarray,
    times: np.ndarray,
    period: float,
    dt: float,
    *,
    stamp: Literal["centre", "end"] = "centre",
) -> tuple[np.ndarray, np.ndarray]:
    """The mean over each window ``(k - 1) * period < t <= k * period`` of ``period / dt`` rows.

    Only complete windows are kept. Each mean is stamped at the window's centre
    ``(k - 1/2) * period`` (TVB's ``TemporalAverage`` convention), or at its end ``k * period``
    with ``stamp="end"``.

    Examples
    --------
    >>> t, x = temporal_average(np.arange(1.0, 7.0), np.arange(1, 7) * 1.0, period=2.0, dt=1.0)
    >>> t.tolist(), x.tolist()
    ([1.0, 3.0, 5.0], [1.5, 3.5, 5.5])
    >>> temporal_average(np.arange(1.0, 7.0), np.arange(1, 7) * 1.0, 2.0, 1.0, stamp="end")[0]
    array([2., 4., 6.])
    """
    if stamp not in ("centre", "end"):
        raise SpecError(f"stamp must be 'centre' or 'end', not {stamp!r}")
    trace, times = _check(trace, times)
    m = period_steps(period, dt)
    steps = _steps(times, dt)
    if steps.size and np.any(np.diff(steps) != 1):
        raise SpecError("temporal_average needs one row per step (times dt, 2 dt, ...)")
    # the first row that opens a window: step = k*m + 1
    first = int((-(steps[0] - 1)) % m) if steps.size else 0
    n_windows = (trace.shape[0] - first) // m
    body = trace[first : first + n_windows * m]
    means = body.reshape(n_windows, m, *trace.shape[1:]).mean(axis=1)
    ends = (steps[first + m - 1 :: m][:n_windows]).astype(float) * dt
    stamps = ends - (0.5 * m * dt if stamp == "centre" else 0.0)
    return stamps, means
