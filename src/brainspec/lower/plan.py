"""The run plan: everything a backend needs to integrate, as arrays (no specification objects).

A :class:`RunPlan` is built from an experiment by :func:`brainspec.engine.run.make_plan`. Layout
conventions shared by every backend:

- ``x0``: ``(n_states, n_nodes, n_batch)`` initial state;
- ``params``: ``(n_parameters, n_nodes, n_batch)``, model parameters then derived parameters;
- ``inputs``: ``(n_inputs, n_nodes, n_batch)`` coupling inputs held constant (no network);
- ``sigma``: ``(n_noisy, n_nodes, n_batch)`` noise intensities of the noisy states;
- the result trace: ``(n_records, n_states, n_nodes, n_batch)``, the state after each step past
  the transient, so its times are ``(n_transient + 1) * dt, ..., n_steps * dt``.

Noise increments come from :func:`brainspec.lower.draws.noise_increments`, so every backend
sees the same numbers.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from brainspec.budget import array_bytes, check_memory, dimensions
from brainspec.lower.draws import ColouredNoise, MemberStreams, RandomStart
from brainspec.lower.kernel import KernelSpec

__all__ = [
    "CHUNK_ELEMENTS",
    "TRACE_FIX",
    "NetworkArrays",
    "Recorder",
    "RunPlan",
    "check_trace",
    "time_chunks",
]

#: about how many numbers one chunk of noise or trace holds (bounds memory per chunk)
CHUNK_ELEMENTS = 2**22

#: what to change when a run's trace does not fit the memory budget
TRACE_FIX = (
    "fewer recorded steps: a shorter duration, a larger step_size or a longer transient_time "
    "(integrated but not recorded)"
)


@dataclass
class NetworkArrays:
    """A network's runtime data: edges sorted by target (CSR), delays, coupling values.

    ``targets``, ``sources`` and ``weights`` list the nonzero edges ``j -> i`` and ``delays``
    ``(n_edges, n_batch)`` their delays in steps (per member: conduction speed may be swept);
    ``indptr`` (``n_nodes + 1``) delimits each target's edges. The history keeps
    ``horizon = max delay + 1`` steps of the coupling variables. ``coupling_params`` is
    ``(n_coupling_parameters, n_batch)``; ``stimulus_params`` one ``(n, n_batch)`` array per
    stimulus and ``stimulus_weights`` ``(n_stimuli, n_nodes)``.

    ``fractions`` ``(n_edges, n_batch)`` (``Network(delays="interpolate")``; None: rounded
    delays) are the fractional parts ``f`` of the delays ``d = k + f`` (``k`` in ``delays``):
    an edge reads ``(1 - f) * H[n - k] + f * H[n - k - 1]``, so the history keeps one more
    step, ``horizon = max delay + 2``.
    """

    n_nodes: int
    targets: np.ndarray
    sources: np.ndarray
    weights: np.ndarray
    delays: np.ndarray
    indptr: np.ndarray
    coupling_params: np.ndarray
    stimulus_params: list[np.ndarray]
    stimulus_weights: np.ndarray
    fractions: np.ndarray | None = None

    @property
    def horizon(self) -> int:
        """Rows of history needed: the longest delay plus one (plus two with ``fractions``)."""
        extra = 1 if self.fractions is None else 2
        return int(self.delays.max()) + extra if self.delays.size else 1


@dataclass
class RunPlan:
    """Arrays and sizes for one batched integration (see the module docstring).

    ``recorded`` are the indices of the states the trace keeps (``StateVariable.record``; None:
    every state); ``trace_out`` is where the :class:`Recorder` writes them, a
    ``recorded_shape()`` array (e.g. an exploration's result buffer), made by the Recorder when
    None. ``sink`` receives every chunk's rows of all states as they are made.
    """

    kernel: KernelSpec
    x0: np.ndarray
    params: np.ndarray
    inputs: np.ndarray
    dt: float
    n_steps: int
    n_transient: int = 0
    sigma: np.ndarray | None = None
    seed: int | None = None
    member_seeds: np.ndarray | None = None
    replicates: np.ndarray | None = None
    common_noise: bool = False
    noise_substeps: int = 1
    ntau: float = 0.0
    random_start: RandomStart | None = None
    history: np.ndarray | None = None
    time_scale: str = "ms"
    network: NetworkArrays | None = None
    progress: Any = None
    sink: Any = None
    recorded: tuple[int, ...] | None = None
    trace_out: np.ndarray | None = None

    @property
    def n_records(self) -> int:
        """Number of recorded rows."""
        return self.n_steps - self.n_transient

    @property
    def batch_shape(self) -> tuple[int, int]:
        """``(n_nodes, n_batch)``."""
        return self.x0.shape[1:]

    def times(self) -> np.ndarray:
        """The time of each recorded row."""
        return (np.arange(self.n_transient, self.n_steps) + 1) * self.dt

    def rng(self) -> np.random.Generator | MemberStreams | ColouredNoise:
        """A fresh generator for this plan's noise (always the same stream for a seed).

        With ``ntau > 0`` the draws are wrapped in a :class:`ColouredNoise` that carries TVB's
        coloured sequence from chunk to chunk (:func:`noise_increments` asks it for them).

        With ``member_seeds`` (explorations) the batch members draw through
        :class:`MemberStreams`: with ``common_noise`` every member the draws of a single run
        with ``seed`` (summed over ``noise_substeps`` steps of a finer grid), otherwise each
        its own stream seeded by ``(seed, member index)``; either way a member's noise does not
        depend on how members are chunked.
        """
        if self.member_seeds is None:
            draws = np.random.default_rng(self.seed)
        else:
            draws = MemberStreams(
                self.seed, self.member_seeds, common=self.common_noise,
                substeps=self.noise_substeps, replicates=self.replicates,
            )  # fmt: skip
        if self.ntau > 0 and self.sigma is not None:
            return ColouredNoise(draws, self.ntau, self.dt, self.sigma.shape)
        return draws

    def draw_initial(self) -> None:
        """Draw ``x0`` (and a delayed network's ``history``) anew with :attr:`random_start`, by
        this plan's seed and members (nothing to do without a random start). Called by
        :func:`~brainspec.engine.run.make_plan`, and again once an exploration has set the
        members' seeds."""
        if self.random_start is not None:
            self.x0, self.history = self.random_start.draw(self)

    def trace_shape(self) -> tuple[int, ...]:
        """``(n_records, n_states, n_nodes, n_batch)``."""
        return (self.n_records, self.x0.shape[0], *self.batch_shape)

    def recorded_shape(self) -> tuple[int, ...]:
        """``(n_records, n_recorded, n_nodes, n_batch)``: the trace of the :attr:`recorded`
        states only."""
        n_states = self.x0.shape[0] if self.recorded is None else len(self.recorded)
        return (self.n_records, n_states, *self.batch_shape)

    def chunk_steps(self) -> int:
        """Steps per chunk so that a chunk of trace or noise stays near CHUNK_ELEMENTS numbers
        (and, with a progress bar, so that the bar moves about every 2% of the run)."""
        per_step = max(1, self.x0.size)
        size = min(self.n_steps, CHUNK_ELEMENTS // per_step)
        if self.progress is not None:
            size = min(size, max(1000, -(-self.n_steps // 50)))
        return int(max(1, size))


def check_trace(
    plan: RunPlan,
    *,
    per_number: int = 8,
    per_row: int = 0,
    what: str = "the trace of the run",
    fix: str = TRACE_FIX,
    shape: tuple[int, ...] | None = None,
) -> None:
    """Refuse (:class:`~brainspec.errors.SpecError`) a trace of ``shape`` (default
    ``plan.trace_shape()``) that would not fit the memory budget (:mod:`brainspec.budget`),
    before it is allocated.

    ``per_number`` bytes are counted per recorded number (8: the float64 trace; more where the
    caller also makes copies of it) and ``per_row`` per row (8 for an array of times). A batch of
    several members also suggests fewer members per chunk.

    Examples
    --------
    >>> import os
    >>> from types import SimpleNamespace
    >>> plan = SimpleNamespace(trace_shape=lambda: (10**9, 2, 76, 1))
    >>> os.environ["BRAINSPEC_MEMORY_LIMIT"] = "8 GB"
    >>> check_trace(plan)
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: the trace of the run (1000000000 rows x 2 state variables x 76 nodes) would need 1.2 TB, more than the memory budget of 8.0 GB
      hint: fewer recorded steps: a shorter duration, a larger step_size or a longer transient_time (integrated but not recorded), or raise $BRAINSPEC_MEMORY_LIMIT (now 8 GB)
    >>> del os.environ["BRAINSPEC_MEMORY_LIMIT"]
    """
    shape = plan.trace_shape() if shape is None else shape
    nbytes = array_bytes(shape, per_number) + int(shape[0]) * per_row
    rows, n_states, n_nodes, batch = shape
    sizes = [(rows, "row"), (n_states, "state variable"), (n_nodes, "node")]
    if batch > 1:
        sizes.append((batch, "member"))
        fix = f"{fix}, fewer members per chunk (the exploration's chunk_size)"
    check_memory(nbytes, f"{what} ({dimensions(*sizes)})", fix)


def time_chunks(plan: RunPlan) -> Iterator[tuple[int, int]]:
    """``(first_step, n_steps)`` of each chunk of the run; moves ``plan.progress`` (a tqdm bar)
    as each chunk is done."""
    size = plan.chunk_steps()
    for start in range(0, plan.n_steps, size):
        count = min(size, plan.n_steps - start)
        yield start, count
        if plan.progress is not None:
            plan.progress.update(count)


class Recorder:
    """Where a backend writes the recorded rows, chunk by chunk.

    The rows of the :attr:`~RunPlan.recorded` states go into one trace array (:attr:`trace`:
    ``plan.trace_out``, or one the Recorder makes when there is no ``plan.sink``). When every
    state is recorded the backend writes straight into it (:meth:`rows` hands out views of
    it); otherwise it writes a chunk of all states, and :meth:`done` hands that to the sink
    (observations read every state) before the recorded states are copied into the trace. With
    a sink and no ``trace_out`` (explorations that keep reductions) only one chunk is ever in
    memory. The chunk of all states is one array written again for every chunk unless the
    sink may hold on to the rows it is given (its ``holds_rows``, True when it does not say).

    Examples
    --------
    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> plan = SimpleNamespace(n_transient=2, sink=None, trace_shape=lambda: (3, 2, 1, 1),
    ...                        recorded=(1,), trace_out=None)
    >>> rec = Recorder(plan)
    >>> skip, rows = rec.rows(0, 4)  # steps 0..3: steps 0, 1 are the transient
    >>> skip, rows.shape
    (2, (2, 2, 1, 1))
    >>> rows[...] = [[[[1.0]], [[2.0]]], [[[3.0]], [[4.0]]]]
    >>> rec.done(0, skip, rows)
    >>> rec.trace.shape, rec.trace[:2, :, 0, 0].tolist()
    ((3, 1, 1, 1), [[2.0], [4.0]])
    """

    def __init__(self, plan: RunPlan):
        self.plan = plan
        self.shape = plan.trace_shape()
        self.keep = getattr(plan, "recorded", None)
        if self.keep is not None and len(self.keep) == self.shape[1]:
            self.keep = None if tuple(self.keep) == tuple(range(self.shape[1])) else self.keep
        trace = getattr(plan, "trace_out", None)
        if trace is None and plan.sink is None:
            n_kept = self.shape[1] if self.keep is None else len(self.keep)
            kept = (self.shape[0], n_kept, *self.shape[2:])
            check_trace(plan, shape=kept)
            trace = np.empty(kept)
        self.trace = trace
        self.direct = trace is not None and self.keep is None and trace.flags.c_contiguous
        # one chunk of rows, written again and again, unless the sink may hold on to them
        self.reuse = plan.sink is None or not getattr(plan.sink, "holds_rows", True)
        self.scratch = None

    def rows(self, start: int, count: int) -> tuple[int, np.ndarray]:
        """``(skip, rows)``: the chunk's first ``skip`` steps are transient; ``rows`` receives
        the state after each later step of the chunk (C-contiguous, every state)."""
        skip = min(count, max(0, self.plan.n_transient - start))
        first = start + skip - self.plan.n_transient
        if self.direct:
            return skip, self.trace[first : first + count - skip]
        if not self.reuse:
            return skip, np.empty((count - skip, *self.shape[1:]))
        if self.scratch is None or len(self.scratch) < count - skip:
            self.scratch = np.empty((count, *self.shape[1:]))
        return skip, self.scratch[: count - skip]

    def done(self, start: int, skip: int, rows: np.ndarray) -> None:
        """Hand a finished chunk's rows to the sink, then keep its recorded states."""
        if not len(rows):
            return
        first = start + skip - self.plan.n_transient
        if self.plan.sink is not None:
            self.plan.sink(first, rows)
        if self.trace is None or self.direct:
            return
        target = self.trace[first : first + len(rows)]
        if self.keep is None:
            target[...] = rows
            return
        for j, s in enumerate(self.keep):  # state by state: no temporary copy of the chunk
            target[:, j] = rows[:, s]
