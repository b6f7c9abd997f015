"""What is kept of each member: its (subsampled) trace, or reductions of it.

Kept data has the member first: ``(members, rows, states, nodes)`` for a trace and
``(members, reductions, states, nodes)`` for reductions. ``dominant_frequency`` is the frequency
of the largest peak of the spectrum of the mean-removed trace, in Hz when time is in ms or s
(otherwise in cycles per time unit).

Examples
--------
>>> import numpy as np
>>> from types import SimpleNamespace
>>> t = np.arange(1, 1001) * 1.0  # ms
>>> trace = np.sin(2 * np.pi * 0.01 * t)[:, None, None, None]  # 10 Hz
>>> e = SimpleNamespace(reductions=["dominant_frequency", "ptp"], subsample=1, keeps_trace=False)
>>> plan = SimpleNamespace(dt=1.0, time_scale="ms", trace_shape=lambda: trace.shape)
>>> sink = ChunkSink(e, plan)
>>> sink(0, trace[:400]); sink(400, trace[400:])
>>> sink.kept()[0, :, 0, 0].round(3).tolist()
[10.0, 2.0]
"""

from __future__ import annotations

import numpy as np

from brainspec.budget import array_bytes, check_memory, dimensions
from brainspec.symbolic.run_time import RunTime

__all__ = [
    "ChunkSink",
    "check_kept",
    "dominant_frequency",
    "kept_shape",
]

#: what to change when the traces an exploration keeps do not fit the memory budget
KEEP_FIX = (
    "keep=['mean', 'std'] (or other reductions) streams statistics instead of traces, a larger "
    "subsample keeps fewer rows"
)


def dominant_frequency(trace: np.ndarray, dt: float, time_scale: str = "ms") -> np.ndarray:
    """The frequency of the largest spectral peak along axis 0 (DC excluded), in Hz for a
    ``dt`` in ``time_scale``."""
    n = trace.shape[0]
    if n < 2:
        return np.full(trace.shape[1:], np.nan)
    spectrum = np.abs(np.fft.rfft(trace - trace.mean(axis=0), axis=0))
    spectrum[0] = -1.0
    freqs = np.fft.rfftfreq(n, d=dt * RunTime(time_scale).in_seconds())
    return freqs[np.argmax(spectrum, axis=0)]


class ChunkSink:
    """Receives a chunk of members' recorded rows as the backend makes them (``plan.sink``).

    It keeps every ``subsample``-th row of the recorded states (``plan.recorded``) in
    :attr:`trace` ``(rows, recorded states, nodes, members)``, which is ``out`` when given (a
    slice of the exploration's result buffer), or running statistics (final, mean, std, min,
    max, ptp; Chan's pairwise update for mean and variance), so a run of many members holds one
    time chunk in memory; only ``dominant_frequency`` needs the whole trace. It hands every
    chunk of all states to ``observations`` (an
    :class:`~brainspec.observe.stream.ObservationStream`) when the experiment observes
    something, and notes, per member, where a state first became non-finite.

    With ``subsample`` 1, :meth:`record_into` lets the plan's
    :class:`~brainspec.lower.plan.Recorder` write the kept rows into :attr:`trace` itself, so
    that each row is written once.
    """

    @property
    def statistics(self) -> tuple[str, ...]:
        """The running statistics the reductions need (see ``numba.simulate_stats``)."""
        needs = {"mean": {"mean"}, "std": {"mean", "m2"}, "min": {"min"}, "max": {"max"}}
        needs["ptp"] = {"min", "max"}
        wanted = set().union(*(needs.get(r, set()) for r in self.reductions))
        return tuple(s for s in ("mean", "m2", "min", "max") if s in wanted)

    @property
    def streams_statistics_only(self) -> bool:
        """True when only running statistics are needed (no trace kept, nothing observed)."""
        return bool(self.reductions) and self.trace is None and self.observations is None

    def __init__(self, exploration, plan, observations=None, out=None):
        rows, n_states, n_nodes, members = plan.trace_shape()
        self.reductions = list(exploration.reductions)
        self.subsample = exploration.subsample
        self.plan = plan
        recorded = getattr(plan, "recorded", None)
        self.recorded = list(range(n_states)) if recorded is None else list(recorded)
        tail = (n_states, n_nodes, members)
        self.trace = None
        self.keeps_trace = exploration.keeps_trace
        self.by_recorder = False
        if self.keeps_trace:
            n_rows = len(range(self.subsample - 1, rows, self.subsample))
            shape = (n_rows, len(self.recorded), n_nodes, members)
            if out is None:
                fix = f"{KEEP_FIX}, a smaller chunk_size"
                self._check(shape, 8, "the traces a chunk keeps", fix)
                out = np.empty(shape)
            self.trace = out
        elif "dominant_frequency" in self.reductions:
            self._check(
                (rows, *tail),
                24,  # the trace, then its mean-removed copy and its spectrum (rfft)
                "the traces dominant_frequency needs in a chunk",
                "fewer steps (a shorter duration or a larger step_size), a smaller chunk_size, "
                "reductions without dominant_frequency (they stream)",
            )
            self.trace = np.empty((rows, *tail))
        self.n = 0
        self.mean, self.m2 = np.zeros(tail), np.zeros(tail)
        self.low, self.high = np.full(tail, np.inf), np.full(tail, -np.inf)
        self.final = np.full(tail, np.nan)
        self.first_bad: dict[int, tuple[int, int, int]] = {}
        self.observations = observations
        self.holds_rows = observations is not None  # an observation may keep its pieces

    @staticmethod
    def _check(shape, per_number: int, what: str, fix: str) -> None:
        rows, n_states, n_nodes, members = shape
        sizes = dimensions(
            (rows, "row"), (n_states, "state variable"), (n_nodes, "node"), (members, "member")
        )
        check_memory(array_bytes(shape, per_number), f"{what} ({sizes})", fix)

    def __call__(self, first: int, rows: np.ndarray) -> None:
        self._check_finite(first, rows)
        if self.observations is not None:
            self.observations(first, rows)
        if self.keeps_trace:
            if not self.by_recorder:
                self._keep_rows(first, rows)
            return
        if self.trace is not None:
            self.trace[first : first + len(rows)] = rows
        wanted = set(self.reductions)
        with np.errstate(all="ignore"):
            n_b = len(rows)
            if wanted & {"mean", "std"}:
                mean_b = rows.mean(axis=0)
                total = self.n + n_b
                delta = mean_b - self.mean
                self.mean += delta * (n_b / total)
                if "std" in wanted:
                    m2_b = ((rows - mean_b) ** 2).sum(axis=0)
                    self.m2 += m2_b + delta**2 * (self.n * n_b / total)
            self.n += n_b
            if wanted & {"min", "ptp"}:
                np.minimum(self.low, rows.min(axis=0), out=self.low)
            if wanted & {"max", "ptp"}:
                np.maximum(self.high, rows.max(axis=0), out=self.high)
        self.final = rows[-1].copy()  # the rows' array may be written again

    def record_into(self, plan) -> None:
        """With every row kept (``subsample`` 1), have ``plan``'s Recorder write the recorded
        states straight into :attr:`trace` (``plan.trace_out``) instead of this sink copying
        them."""
        if self.keeps_trace and self.subsample == 1:
            plan.trace_out, self.by_recorder = self.trace, True

    def _keep_rows(self, first: int, rows: np.ndarray) -> None:
        """Copy every ``subsample``-th row of the recorded states into :attr:`trace`."""
        k = self.subsample
        offset = (k - 1 - first) % k  # the first row of the piece that is kept
        kept = rows[offset::k]
        at = (first + offset) // k
        target = self.trace[at : at + len(kept)]
        if len(self.recorded) == rows.shape[1]:
            target[...] = kept
            return
        for j, state in enumerate(self.recorded):  # state by state: no temporary copy
            target[:, j] = kept[:, state]

    def take_stats(self, stats: dict) -> None:
        """Use statistics a backend kept in its kernel (see ``numba.simulate_stats``)."""
        self.n = self.plan.n_records
        self.mean, self.m2 = stats["mean"], stats["m2"]
        self.low, self.high, self.final = stats["min"], stats["max"], stats["final"]
        nodes = ~np.isfinite(self.final).all(axis=0)  # (nodes, members)
        for member in np.flatnonzero(stats["bad_row"].reshape(-1) >= 0):
            node, b = np.unravel_index(member, stats["bad_row"].shape)
            if b not in self.first_bad:
                row = int(stats["bad_row"][node, b])
                bad_nodes = np.flatnonzero(nodes[:, b])
                self.first_bad[int(b)] = (
                    row,
                    int(stats["bad_state"][node, b]),
                    int(bad_nodes[0]) if bad_nodes.size else int(node),
                )

    def _check_finite(self, first: int, rows: np.ndarray) -> None:
        if np.isfinite(rows.sum()):  # one pass; a non-finite value makes the sum non-finite
            return
        bad = ~np.isfinite(rows)
        if not bad.any():
            return
        for member in np.flatnonzero(bad.any(axis=(0, 1, 2))):
            if member not in self.first_bad:
                r, s, node = (int(v[0]) for v in np.nonzero(bad[..., member]))
                self.first_bad[int(member)] = (first + r, s, node)

    def kept(self) -> np.ndarray:
        """Kept data, members first: ``(members, rows | reductions, states, nodes)``."""
        if self.keeps_trace:
            return np.moveaxis(self.trace, 3, 0)  # a view: the rows stay where they were written
        with np.errstate(all="ignore"):
            values = {
                "final": self.final,
                "mean": self.mean,
                "std": np.sqrt(self.m2 / max(self.n, 1)),
                "min": self.low,
                "max": self.high,
                "ptp": self.high - self.low,
            }
            if self.trace is not None:
                values["dominant_frequency"] = dominant_frequency(
                    self.trace, self.plan.dt, self.plan.time_scale
                )
        n_states = len(self.recorded)
        if not self.reductions:  # keep=[]: the observations only
            return np.empty((self.final.shape[-1], 0, n_states, self.final.shape[1]))
        kept = np.stack([values[r][self.recorded] for r in self.reductions])
        return np.moveaxis(kept, 3, 0)


def kept_shape(exploration, plan) -> tuple[int, ...]:
    """The shape of one member's kept data (of the recorded states, ``plan.recorded``)."""
    recorded = getattr(plan, "recorded", None)
    n_states = plan.x0.shape[0] if recorded is None else len(recorded)
    n_nodes = plan.x0.shape[1]
    if not exploration.keeps_trace:
        return (len(exploration.reductions), n_states, n_nodes)
    rows = len(range(exploration.subsample - 1, plan.n_records, exploration.subsample))
    return (rows, n_states, n_nodes)


def check_kept(exploration, shape: tuple[int, ...], n_members: int, copies: int = 2) -> None:
    """Refuse an exploration whose kept data (all members, each of :func:`kept_shape`
    ``shape``) would not fit the memory budget, before any member runs:
    ``members x rows | reductions x states x nodes`` float64 numbers,
    ``copies`` times (the chunks' results and the array they are gathered into; 1 for traces,
    which the chunks write into the result's buffer; the labelled result is a view of it).

    Examples
    --------
    >>> import os
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> from brainspec.engine.run import plan_of
    >>> from brainspec.schema import Exploration, ExplorationAxis, Range
    >>> d = Dynamics(state_variables={"x": {"equation": "-a*x"}}, parameters={"a": {"value": 1}})
    >>> exp = SimulationExperiment(dynamics=d)
    >>> exp.explorations["e"] = Exploration(
    ...     name="e", space=ExplorationAxis(parameter="a", domain=Range(lo=0, hi=1, n=1000)))
    >>> os.environ["BRAINSPEC_MEMORY_LIMIT"] = "100 MB"
    >>> e = exp.explorations["e"]
    >>> check_kept(e, kept_shape(e, plan_of(exp, batch=1)), 1000, copies=1)
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: the traces exploration 'e' keeps (1000 members x 81920 rows x 1 state variable x 1 node, gathered from its chunks) would need 655.4 MB, more than the memory budget of 100.0 MB
      hint: keep=['mean', 'std'] (or other reductions) streams statistics instead of traces, a larger subsample keeps fewer rows, run(store='sweep.zarr') writes each chunk to disk, or raise $BRAINSPEC_MEMORY_LIMIT (now 100 MB)
    >>> del os.environ["BRAINSPEC_MEMORY_LIMIT"]
    """
    inner, n_states, n_nodes = shape
    noun = "row" if exploration.keeps_trace else "reduction"
    nbytes = array_bytes((n_members, inner, n_states, n_nodes), 8 * copies)
    sizes = dimensions(
        (n_members, "member"), (inner, noun), (n_states, "state variable"), (n_nodes, "node")
    )
    what = "traces" if exploration.keeps_trace else "reductions"
    fix = KEEP_FIX if exploration.keeps_trace else "fewer members"
    check_memory(
        nbytes,
        f"the {what} exploration '{exploration.name}' keeps ({sizes}, gathered from its chunks)",
        f"{fix}, run(store='sweep.zarr') writes each chunk to disk",
    )
