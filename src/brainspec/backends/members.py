"""The host side of compiled drivers over independent members (numba's and llvm's).

A compiled backend provides, per kernel, drivers with one calling convention:

- ``integrate_serial(X, P, C, W, dt, start, count, n_transient, out)`` and ``integrate(...)``
  (the same, in blocks of members on threads) step every member from ``start`` for ``count``
  steps, updating the state ``X`` (n_states, M) in place, with parameters ``P`` (n_parameters,
  M), inputs ``C`` (n_inputs, M) and the chunk's noise increments ``W`` (count, n_noisy, M); the
  state after step ``n >= n_transient`` goes to ``out[n - n_transient]`` (n_states, M);
- ``integrate_stats(X, P, C, W, dt, start, count, n_transient, S, F, G)`` keeps running
  statistics ``S`` (4, n_states, M) of the recorded steps instead, and in ``F``/``G`` the first
  non-finite recorded step and state per member (``-1``: none);
- for networks, ``integrate_network(X, P, C, W, H, dt, start, count, n_transient, out, sources,
  weights, delays, indptr, CP, SP, SW)`` steps every node of every member: ``X`` (n_states,
  N, B), ``P``, ``C`` and ``W`` (count, n_noisy, N, B) likewise per node, ``H`` (B, n_history, N,
  horizon) the ring buffer of the coupling variables (step ``n`` in column ``n % horizon``,
  kept between chunks; a node's recent past is contiguous, so an edge's delayed reads stay in
  the cache from step to step), the edges in CSR form by target (``sources``, ``weights``, ``delays``
  (n_edges, B) in steps, then, when the kernel interpolates its delays, ``fractions`` (n_edges,
  B), ``indptr``), coupling parameters ``CP`` (n, B), stimulus parameters
  ``SP`` (n, B) and weights ``SW`` (n_stimuli, N); ``out`` (rows, n_states, N, B). The coupling
  is computed from the history once per step and held over its stages;
- ``integrate_network_block(...)``, the same arguments for members that share their delays:
  ``X``, ``P``, ``C``, ``W``, ``CP`` and ``SP`` padded to whole blocks of
  :data:`~brainspec.backends.network_loops.NETWORK_BLOCK` members, ``H`` (n_blocks, N, horizon,
  n_history, NETWORK_BLOCK), ``delays`` and ``fractions`` (n_edges,); ``out`` unpadded.

This module runs a :class:`~brainspec.lower.plan.RunPlan` through them chunk by chunk
(:func:`simulate_members`, :func:`member_statistics`, :func:`simulate_network`) and splits
blocks over threads (:func:`run_blocks`).

Examples
--------
>>> seen = []
>>> run_blocks(lambda tag, b0, b1: seen.extend(range(b0, b1)), 3 * 64, "tag", block=64, threads=2)
>>> sorted(seen)
[0, 1, 2]
"""

from __future__ import annotations

import os
import threading

import numpy as np

from brainspec.backends.loops import BLOCK, ENTRY_POINTS, NETWORK_BLOCK, STATISTICS
from brainspec.lower.draws import noise_increments
from brainspec.lower.plan import Recorder, RunPlan, time_chunks

__all__ = [
    "STATISTICS",
    "cache_key",
    "entry_point",
    "member_statistics",
    "run_blocks",
    "simulate",
    "simulate_members",
    "simulate_network",
    "simulate_statistics",
    "worker_threads",
]


_POOL: dict = {}  # threads -> ThreadPoolExecutor, made on first use, dropped in forked children
_POOL_LOCK = threading.Lock()


def _pool(workers: int):
    """The module's thread pool of ``workers`` threads (started as they are needed)."""
    with _POOL_LOCK:
        if workers not in _POOL:
            from concurrent.futures import ThreadPoolExecutor

            for old in _POOL.values():
                old.shutdown(wait=False)
            _POOL.clear()
            _POOL[workers] = ThreadPoolExecutor(workers, thread_name_prefix="brainspec-blocks")
        return _POOL[workers]


os.register_at_fork(after_in_child=_POOL.clear)  # a child has none of the parent's threads


def worker_threads() -> int:
    """Threads for block drivers: ``$BRAINSPEC_NUM_THREADS``, else the CPUs this process may
    use."""
    wanted = os.environ.get("BRAINSPEC_NUM_THREADS")
    if wanted:
        return max(1, int(wanted))
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)  # pragma: no cover - macOS, Windows


def run_blocks(kernel, members: int, *args, block: int, threads: int) -> None:
    """Run ``kernel(*args, b0, b1)`` over all ``ceil(members / block)`` blocks of members.

    The blocks are split into at most ``threads`` contiguous shares; the calling thread runs the
    first and a thread pool the others (the kernels release the GIL). Every share is waited
    for; then the first error raised by any share is raised.
    """
    n_blocks = -(-members // block)
    shares = max(1, min(threads, n_blocks))
    edges = [n_blocks * i // shares for i in range(shares + 1)]
    if shares == 1:
        kernel(*args, 0, n_blocks)
        return
    from concurrent.futures import wait

    pool = _pool(threads - 1)
    futures = [pool.submit(kernel, *args, edges[i], edges[i + 1]) for i in range(1, shares)]
    try:
        kernel(*args, edges[0], edges[1])
    finally:
        wait(futures)  # no thread may still write into the arrays when this returns
    for future in futures:
        future.result()


def entry_point(name: str, driver, threads=worker_threads):
    """The entry point ``name`` (a key of :data:`~brainspec.backends.loops.ENTRY_POINTS`, with
    the calling convention of the module docstring) over the compiled ``driver`` it runs
    (called as :class:`~brainspec.backends.driver_spec.Driver` describes it, members
    ``b0 .. b1 - 1`` last), on at most ``threads()`` threads (asked at each call)."""
    if name not in ENTRY_POINTS:
        raise KeyError(f"{name!r}; the entry points are {list(ENTRY_POINTS)}")
    if name in ("integrate_network", "integrate_network_block"):
        block = 1 if name == "integrate_network" else NETWORK_BLOCK

        def network(X, P, C, W, H, dt, start, count, n_transient, out, *edges):
            run_blocks(driver, out.shape[3], X, P, C, W, H, out, *edges, dt, start, count,
                       n_transient, block=block, threads=threads())  # fmt: skip

        return network
    if name == "integrate_serial":

        def serial(X, P, C, W, dt, start, count, n_transient, out):
            driver(X, P, C, W, out, dt, start, count, n_transient, 0, X.shape[1])

        return serial

    def blocks(X, P, C, W, dt, start, count, n_transient, *out):
        run_blocks(driver, X.shape[1], X, P, C, W, *out, dt, start, count, n_transient,
                   block=BLOCK, threads=threads())  # fmt: skip

    return blocks


def cache_key(kernel, statistics) -> tuple[str, tuple[str, ...]]:
    """The in-memory cache key of ``kernel``'s drivers keeping ``statistics``, and those
    statistics in :data:`STATISTICS`' order (unknown names dropped)."""
    kept = tuple(s for s in STATISTICS if s in statistics)
    return f"{kernel.key}:{','.join(kept)}", kept


def simulate(plan: RunPlan, compile_kernel, serial_below: int) -> np.ndarray:
    """Integrate ``plan`` with a backend's drivers (``compile_kernel(kernel)`` gives them):
    :func:`simulate_network` for networks, else :func:`simulate_members`."""
    functions = compile_kernel(plan.kernel)
    if plan.network is not None:
        return simulate_network(plan, functions)
    return simulate_members(plan, functions, serial_below)


def simulate_statistics(plan: RunPlan, compile_kernel, statistics) -> dict[str, np.ndarray]:
    """:func:`member_statistics` with a backend's ``integrate_stats`` (from
    ``compile_kernel(kernel, statistics)``)."""
    integrate_stats = compile_kernel(plan.kernel, statistics)["integrate_stats"]
    return member_statistics(plan, integrate_stats, statistics)


def _flat(values: np.ndarray, members: int) -> np.ndarray:
    """``(n, n_nodes, n_batch)`` as a C-contiguous float64 ``(n, members)`` array."""
    return np.ascontiguousarray(values, dtype=np.float64).reshape(values.shape[0], members)


def _noise(rng, plan: RunPlan, count: int, members: int) -> np.ndarray:
    """The chunk's noise increments as a C-contiguous ``(count, n_noisy, members)`` array."""
    W = noise_increments(rng, count, plan.sigma, float(plan.dt))
    return np.ascontiguousarray(W, dtype=np.float64).reshape(count, -1, members)


def simulate_members(plan: RunPlan, functions: dict, serial_below: int) -> np.ndarray:
    """Integrate ``plan`` (no network) with the drivers ``functions``; the trace ``(n_records,
    n_states, n_nodes, n_batch)``. Fewer than ``serial_below`` members run
    ``integrate_serial``."""
    n_states = plan.x0.shape[0]
    members = int(np.prod(plan.batch_shape))
    integrate = functions["integrate" if members >= serial_below else "integrate_serial"]
    X = _flat(plan.x0, members).copy()
    P, C = _flat(plan.params, members), _flat(plan.inputs, members)
    recorder = Recorder(plan)
    rng = plan.rng() if plan.sigma is not None else None
    W = np.zeros((0, 0, members))
    dt = float(plan.dt)
    for start, count in time_chunks(plan):
        skip, out = recorder.rows(start, count)
        if rng is not None:
            W = _noise(rng, plan, count, members)
        rows = out.reshape(len(out), n_states, members)  # a view: out is C-contiguous
        integrate(X, P, C, W, dt, int(start), int(count), int(start + skip), rows)
        recorder.done(start, skip, out)
    return recorder.trace


def member_statistics(plan: RunPlan, integrate_stats, statistics) -> dict[str, np.ndarray]:
    """Integrate ``plan`` (no network) keeping only running statistics of the recorded steps,
    in the driver ``integrate_stats``.

    Returns ``mean``, ``m2`` (sum of squared deviations), ``min``, ``max`` and ``final``, each
    ``(n_states, n_nodes, n_batch)``, and ``bad_row`` / ``bad_state`` per member (``-1``: finite).
    Only the ``statistics`` asked for are computed (``m2`` needs ``mean``); the others come back
    as their starting values (0, inf, -inf).
    """
    unknown = set(statistics) - set(STATISTICS)
    if unknown or ("m2" in statistics and "mean" not in statistics):
        raise ValueError(f"statistics must be a subset of {STATISTICS} (m2 with mean)")
    if plan.network is not None:
        raise ValueError("networks keep their statistics through plan.sink")
    n_states = plan.x0.shape[0]
    members = int(np.prod(plan.batch_shape))
    X = _flat(plan.x0, members).copy()
    P, C = _flat(plan.params, members), _flat(plan.inputs, members)
    S = np.zeros((4, n_states, members))
    S[2], S[3] = np.inf, -np.inf
    F, G = np.full(members, -1, dtype=np.int64), np.zeros(members, dtype=np.int64)
    rng = plan.rng() if plan.sigma is not None else None
    W = np.zeros((0, 0, members))
    dt = float(plan.dt)
    for start, count in time_chunks(plan):
        if rng is not None:
            W = _noise(rng, plan, count, members)
        integrate_stats(X, P, C, W, dt, int(start), int(count), int(plan.n_transient), S, F, G)
    shape = (n_states, *plan.batch_shape)
    out = {k: S[i].reshape(shape) for i, k in enumerate(STATISTICS)}
    out["final"] = X.reshape(shape)
    out["bad_row"], out["bad_state"] = F.reshape(plan.batch_shape), G.reshape(plan.batch_shape)
    return out


def _fractions(plan: RunPlan) -> tuple[np.ndarray, ...]:
    """The delays' fractions, the driver's argument after ``delays`` when its kernel
    interpolates (``()`` when it rounds); a plan whose network and kernel disagree is refused."""
    fractions = plan.network.fractions
    if (fractions is not None) != (plan.kernel.delays == "interpolate"):
        raise ValueError(
            f"the plan's kernel reads delays by {plan.kernel.delays!r} but its network "
            + ("has no fractions" if fractions is None else "has fractions")
        )
    return () if fractions is None else (np.ascontiguousarray(fractions, dtype=np.float64),)


#: networks of fewer members run one member at a time: a block of members costs about three
#: single runs where its history outgrows the cache (HCP's 80 regions, 829 steps of delay)
NETWORK_SERIAL_BELOW = NETWORK_BLOCK // 2


def _shared_column(values: np.ndarray | None) -> np.ndarray | None:
    """The column every member shares of ``values`` ``(n_edges, n_batch)``, as a C-contiguous
    ``(n_edges,)`` array; None when members differ (a sweep of the conduction speed)."""
    if values is None or not (values == values[:, :1]).all():
        return None
    return np.ascontiguousarray(values[:, 0])


def _aligned(shape: tuple[int, ...], to: int = 128) -> np.ndarray:
    """An empty C-contiguous float64 array whose data start on a ``to``-byte boundary (a block
    of members' 64 bytes is then one cache line, and a history step's rows a pair of lines)."""
    size = int(np.prod(shape))
    raw = np.empty(size + to // 8)
    skip = (-raw.ctypes.data % to) // 8
    return raw[skip : skip + size].reshape(shape)


def _padded(values: np.ndarray, members: int) -> np.ndarray:
    """``values`` (members last) as an aligned float64 copy with ``members`` members, the last
    one repeated."""
    out = _aligned((*np.shape(values)[:-1], members))
    given = np.shape(values)[-1]
    out[..., :given] = values
    out[..., given:] = np.asarray(values)[..., -1:]
    return out


def simulate_network(plan: RunPlan, functions: dict) -> np.ndarray:
    """Integrate a coupled network (or stimulated nodes) with a backend's drivers
    ``functions``; the trace ``(n_records, n_states, n_nodes, n_batch)``.

    Members that share their delays run ``integrate_network_block``, :data:`NETWORK_BLOCK`
    at a time (padded with copies of the last member), members innermost; fewer than
    :data:`NETWORK_SERIAL_BELOW` members, or members with delays of their own,
    ``integrate_network``, one at a time. The two give the same numbers (bit for bit where the
    model, coupling and stimuli call no ``exp``).
    """
    net = plan.network
    batch = plan.batch_shape[1]
    fractions = _fractions(plan)
    shared = [_shared_column(a) for a in (net.delays, *fractions)]
    if batch < NETWORK_SERIAL_BELOW or any(a is None for a in shared):
        return _network_members(plan, functions["integrate_network"])
    rows = plan.kernel.coupling.history_states if plan.kernel.coupling is not None else ()
    lanes = NETWORK_BLOCK
    members = -(-batch // lanes) * lanes
    X = _padded(plan.x0, members)
    H = _aligned((members // lanes, net.n_nodes, net.horizon, max(len(rows), 1), lanes))
    if plan.history is not None:  # drawn (random initial conditions): (horizon, rows, N, B)
        ring = _padded(plan.history, members).reshape(*plan.history.shape[:3], -1, lanes)
        H[...] = np.transpose(ring, (3, 2, 0, 1, 4))
    elif rows:  # history before 0: the initial state
        initial = X[list(rows)].reshape(len(rows), net.n_nodes, -1, lanes)
        H[...] = np.transpose(initial, (2, 1, 0, 3))[:, :, None]
    SP = np.concatenate([*net.stimulus_params, np.zeros((0, batch))])
    f64 = np.float64
    edges = (
        np.ascontiguousarray(net.sources, dtype=np.int64),
        np.ascontiguousarray(net.weights, dtype=f64),
        *shared,
        np.ascontiguousarray(net.indptr, dtype=np.int64),
        _padded(net.coupling_params, members),
        _padded(SP, members),
        np.ascontiguousarray(net.stimulus_weights, dtype=f64).reshape(-1, net.n_nodes),
    )
    P, C = _padded(plan.params, members), _padded(plan.inputs, members)
    return _record_network(plan, functions["integrate_network_block"], X, P, C, H, edges,
                           lambda W: _padded(W, members))  # fmt: skip


def _record_network(plan: RunPlan, integrate, X, P, C, H, edges, layout) -> np.ndarray:
    """The trace of a network driver ``integrate`` run over the plan's time chunks (it writes
    step ``n`` to ``out[n - start - skip]``); ``layout`` gives a chunk's noise increments
    ``(count, n_noisy, n_nodes, n_batch)`` the members and memory layout the driver reads."""
    recorder = Recorder(plan)
    rng = plan.rng() if plan.sigma is not None else None
    W = layout(np.zeros((0, 0, plan.network.n_nodes, plan.batch_shape[1])))
    dt = float(plan.dt)
    for start, count in time_chunks(plan):
        skip, out = recorder.rows(start, count)
        if rng is not None:
            W = layout(noise_increments(rng, count, plan.sigma, dt))
        integrate(X, P, C, W, H, dt, int(start), int(count), int(start + skip), out, *edges)
        recorder.done(start, skip, out)
    return recorder.trace


def _network_members(plan: RunPlan, integrate_network) -> np.ndarray:
    """:func:`simulate_network` one member at a time, with the driver ``integrate_network``."""
    net = plan.network
    f64 = np.float64
    X = np.ascontiguousarray(plan.x0, dtype=f64).copy()
    P = np.ascontiguousarray(plan.params, dtype=f64)
    C = np.ascontiguousarray(plan.inputs, dtype=f64)
    rows = plan.kernel.coupling.history_states if plan.kernel.coupling is not None else ()
    batch = plan.batch_shape[1]
    H = np.empty((batch, max(len(rows), 1), net.n_nodes, net.horizon))
    for r, s in enumerate(rows):
        H[:, r, :, :] = plan.x0[s].T[:, :, None]  # history before 0: the initial state
    if plan.history is not None:  # drawn (random initial conditions): (horizon, rows, N, B)
        H[...] = np.transpose(plan.history, (3, 1, 2, 0))
    SP = np.concatenate([*net.stimulus_params, np.zeros((0, batch))])
    SW = np.ascontiguousarray(net.stimulus_weights, dtype=f64).reshape(-1, net.n_nodes)
    edges = (
        np.ascontiguousarray(net.sources, dtype=np.int64),
        np.ascontiguousarray(net.weights, dtype=f64),
        np.ascontiguousarray(net.delays, dtype=np.int64),
        *_fractions(plan),
        np.ascontiguousarray(net.indptr, dtype=np.int64),
        np.ascontiguousarray(net.coupling_params, dtype=f64),
        np.ascontiguousarray(SP, dtype=f64),
        SW,
    )
    return _record_network(plan, integrate_network, X, P, C, H, edges,
                           lambda W: np.ascontiguousarray(W, dtype=f64))  # fmt: skip
