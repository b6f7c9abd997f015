"""Executing an exploration: chunks of members as compiled batches, locally or on a Dask cluster.

Members run in chunks (``exploration.chunk_size``, or as many as fit ``memory_budget`` bytes of
trace); each chunk is one batched run on the chosen backend. With ``client`` (a
``dask.distributed.Client``, any deployment) chunks become tasks and are gathered into the same
result; without a chunk size they hold at most half of a worker's share of the members, so
that every worker is busy. With ``store`` (a Zarr directory, :mod:`brainspec.explore.store`) each finished chunk is
written at once, member by member, under a key derived from the experiment's hash, so an
interrupted sweep resumes where it stopped, with any chunk size.

Two kinds of failure are kept apart, both listed in the result's ``failures`` as ``{"member",
"reason", "lost"}``:

- a member that *failed* (its state became non-finite, or an adaptive solver gave up) is a
  result: its numbers are ``NaN``, the reason says where it went wrong, a store keeps it as done
  and a resumed sweep does not run it again (``"lost": False``);
- a chunk that was *lost* (its Dask task raised or its worker died, past :data:`TASK_RETRIES`
  and Dask's ``distributed.scheduler.allowed-failures``; in a local sweep, its run raised) has
  no numbers. Its members come back as ``NaN`` with ``"lost": True`` and a reason that says so; a
  store does not mark them done, so running again with the same store computes only them.

A :class:`~brainspec.SpecError` (a mistake in the specification, the same for every chunk)
stops the sweep instead. Results never depend on the chunk size, the worker or the thread
count: every member draws the noise of the single run with the sweep's seed (common random
numbers, ``Exploration.noise="common"``) or its own stream seeded by the seed and the member's
index (``"independent"``), and ``backend="auto"`` is resolved once for the whole sweep.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Exploration, ExplorationAxis
>>> d = Dynamics(state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
...              parameters={"a": {"value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
>>> exp.explorations["decay"] = Exploration(
...     space=ExplorationAxis(parameter="a", explored_values=[0.5, 1.0]), keep=["final"])
>>> res = run_exploration(exp, "decay", backend="numpy")
>>> res.data.dims, res.data.shape
(('a', 'reduction', 'variable'), (2, 1, 1))
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import sys

import numpy as np

from brainspec.errors import SpecError, did_you_mean
from brainspec.explore.chunks import (
    ChunkResult,
    chunks,
    gather,
    gathered_observations,
    lost,
    merged_observations,
)
from brainspec.explore.reduce import ChunkSink, check_kept, kept_shape
from brainspec.explore.sweeps import members_of

__all__ = ["DEFAULT_MEMORY_BUDGET", "TASK_RETRIES", "run_chunk", "run_exploration"]

log = logging.getLogger(__name__)

#: bytes of trace one chunk may hold while it runs
DEFAULT_MEMORY_BUDGET = 256 * 2**20

#: edge reads (steps x (edges + nodes) per member) of one chunk of a network sweep: a few
#: seconds on a core of the compiled backends
NETWORK_CHUNK_READS = 4e9

#: state updates (steps x states x nodes per member) of one chunk of a sweep without a
#: coupled network: a few seconds on a core of the compiled backends (a Jansen-Rit member
#: updates about 3e8 states a second)
CHUNK_UPDATES = 1e9

#: times Dask runs a chunk's task again after it raised, before its members count as lost (a
#: worker that dies is retried by Dask itself, ``distributed.scheduler.allowed-failures`` times)
TASK_RETRIES = 1


def _exploration(experiment, name: str):
    """Exploration ``name`` with its ``keep`` resolved (see ``Exploration.resolved``)."""
    if name not in experiment.explorations:
        names = list(experiment.explorations)
        raise SpecError(f"no exploration named '{name}'{did_you_mean(name, names)}")
    experiment.complete()
    return experiment.explorations[name].resolved(observed=bool(experiment.observations))


def run_chunk(
    experiment, name: str, start: int, stop: int, backend: str, seed, out=None
) -> ChunkResult:
    """Run members ``start:stop`` of exploration ``name`` as one batch (one batch per step size
    when the integration step is swept).

    ``out`` (explorations that keep traces) is where the members' kept rows go: a ``(rows,
    recorded states, nodes, stop - start)`` slice of the exploration's result buffer, which the
    chunk's data then is a view of.

    Members that go non-finite (or that an adaptive solver gives up on) are failures of the
    result; an error of the run itself is raised (its caller records the chunk as lost).

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> from brainspec.schema import Exploration, ExplorationAxis
    >>> d = Dynamics(state_variables={"x": {"equation": "a*x**2", "initial_value": 1.0}},
    ...              parameters={"a": {"value": 1.0}})
    >>> exp = SimulationExperiment(dynamics=d)
    >>> exp.integration.step_size, exp.integration.duration = 0.01, 2.0
    >>> exp.explorations["a"] = Exploration(
    ...     space=ExplorationAxis(parameter="a", explored_values=[-1.0, 0.0, 2.0]), keep=["final"])
    >>> chunk = run_chunk(exp, "a", 1, 3, "numpy", None)
    >>> chunk.data[:, 0, 0, 0].tolist(), [f["member"] for f in chunk.failures]
    ([1.0, nan], [2])
    """
    exploration = _exploration(experiment, name)
    members = members_of(experiment, exploration)
    everyone = np.arange(start, stop)
    steps = members.step_sizes(everyone)
    if steps is None:
        return _run_batch(experiment, exploration, members, everyone, backend, seed, out=out)
    data, failures, observed = None, [], []
    finest = min(members.step_sizes(np.arange(members.size)))
    for dt in dict.fromkeys(steps.tolist()):
        index = everyone[steps == dt]
        same = experiment.model_copy(deep=True)
        same.integration.step_size = dt
        substeps = _noise_substeps(dt, finest) if exploration.noise == "common" else 1
        part = _run_batch(same, exploration, members, index, backend, seed, substeps)
        if data is None:
            data = np.empty((stop - start, *part.data.shape[1:]))
        data[index - start] = part.data
        failures += part.failures
        observed.append((index, part))
    failures.sort(key=lambda f: f["member"])
    observations, reasons = merged_observations(observed)
    if out is not None:
        np.moveaxis(out, -1, 0)[...] = data
        data = np.moveaxis(out, -1, 0)
    return ChunkResult(start, stop, data, failures, None, observations, reasons)


def _noise_substeps(dt: float, finest: float) -> int:
    """How many steps of the finest step ``dt`` holds: a common Brownian path is drawn on the
    finest grid, so every swept step must be a whole multiple of it."""
    k = round(dt / finest)
    if k < 1 or abs(k * finest - dt) > 1e-9 * dt:
        raise SpecError(
            f"with common noise, step size {dt:g} must be a whole multiple of the smallest "
            f"swept step size {finest:g} (members share one Brownian path drawn on it)",
            hint="sweep step sizes that are multiples of the smallest, or set "
            "Exploration(noise='independent')",
        )
    return k


def _run_batch(
    experiment, exploration, members, index, backend, seed, noise_substeps: int = 1, out=None
) -> ChunkResult:
    """The members at ``index`` (ascending), all with the experiment's step, as one batch
    (their kept traces written into ``out`` when given: see :func:`run_chunk`)."""
    from brainspec.backends.registry import get_backend
    from brainspec.engine.run import plan_of, recorded_states

    values = members.parameter_values(index)
    for tuner in exploration.tuners:  # e.g. FIC: each member's weights at its parameters
        values |= tuner.tune(experiment, values, backend=backend)
    plan = plan_of(
        experiment,
        initial_states=members.initial_states(experiment.dynamics, index),
        parameter_values=values,
        batch=len(index),
    )
    plan.member_seeds = np.asarray(index)
    plan.replicates = members.replicates(index)
    plan.common_noise = exploration.noise == "common"
    plan.noise_substeps = noise_substeps
    plan.recorded = recorded_states(experiment.dynamics, plan.kernel.program.states)
    if plan.sigma is not None or plan.random_start is not None:
        plan.seed = seed
        plan.draw_initial()  # random initial conditions, by the members' streams
    stream = None
    if experiment.observations:
        from brainspec.observe.stream import ObservationStream

        stream = ObservationStream(
            experiment, plan.dt, plan.batch_shape[0], plan.kernel.program.states,
            transient_steps=plan.n_transient, keep_batch=True,
        )  # fmt: skip
    plan.sink = sink = ChunkSink(exploration, plan, stream, out)
    solver_failures: dict[int, str] = {}
    integ = experiment.integration
    adaptive = integ.method.lower() if integ.is_adaptive else None
    engine = get_backend(backend, plan=plan, adaptive=adaptive)  # a SpecError stops the sweep
    # an error of the run is raised: the chunk is lost (run_exploration records it so)
    if adaptive:
        from brainspec.engine.adaptive import solve_members

        trace, solver_failures = solve_members(plan, engine, integ.rel_tol, integ.abs_tol)
        sink(0, trace)
    elif (
        sink.streams_statistics_only and plan.network is None and hasattr(engine, "simulate_stats")
    ):
        sink.take_stats(engine.simulate_stats(plan, sink.statistics))  # in the kernel
    else:
        sink.record_into(plan)  # each kept row written once, by the backend's Recorder
        engine.simulate(plan)
    kept = sink.kept()
    states, times = plan.kernel.program.states, plan.times()
    reasons = {
        member: f"state variable '{states[state]}' became non-finite at t = {times[row]:g} "
        f"(node {node})"
        for member, (row, state, node) in sink.first_bad.items()
    }
    reasons |= solver_failures  # an adaptive solver's own words, where it gave up
    observations = stream.finish() if stream is not None else {}
    for member in reasons:
        kept[member] = np.nan
        for array in observations.values():
            array[{"batch": member}] = np.nan
    failures = [
        {"member": int(index[m]), "reason": reasons[m], "lost": False} for m in sorted(reasons)
    ]
    lost_observations = dict(stream.failures) if stream is not None else {}
    for name, array in observations.items():  # NaN where the member's own trace was finite
        finite = np.isfinite(array.values).reshape(-1, array.sizes["batch"]).all(axis=0)
        odd = [int(index[m]) for m in np.flatnonzero(~finite) if m not in reasons]
        if odd:
            lost_observations[name] = (
                f"observation '{name}' is not finite for members {odd}, whose states are "
                "(a BOLD drive too negative or too large?)"
            )
    return ChunkResult(int(index[0]), int(index[-1]) + 1, kept, failures, None, observations,
                       lost_observations)  # fmt: skip


def _run_chunk_task(experiment_yaml: str, name: str, start: int, stop: int, backend: str, seed):
    """A Dask task: rebuild the experiment from YAML (cheap to send), run one chunk."""
    from brainspec.schema import SimulationExperiment

    experiment = SimulationExperiment.from_yaml(experiment_yaml)
    return run_chunk(experiment, name, start, stop, backend, seed)


def _chunk_size(
    exploration, experiment, memory_budget: int, in_buffer: bool = False, backend="llvm"
) -> int:
    """Members per chunk: as many as fit ``memory_budget`` bytes (and never more than the
    memory budget of :mod:`brainspec.budget`) of what a member holds while its chunk runs: its
    kept rows (a few running statistics for reductions; none ``in_buffer``, where a local sweep
    writes its kept traces into the result's buffer), its whole trace where that is held
    (``dominant_frequency``, adaptive solvers, raw observations) and, in a network with delays,
    its delay history and delays. A coupled network's chunk holds whole blocks of members for
    the local threads (:data:`~brainspec.backends.network_loops.NETWORK_BLOCK` each), and no
    more than a few seconds' work (:data:`NETWORK_CHUNK_READS`), so that the progress bar moves;
    so does any other sweep's (blocks of :data:`~brainspec.backends.loops.BLOCK` members,
    :data:`CHUNK_UPDATES`). On jax (``backend``: a name or a backend object) a chunk is one
    traced call, its members side by side on the device, and each new chunk size compiles
    again: there only memory cuts, the memory limit of :mod:`brainspec.budget` and half the
    device's (a GPU's), not ``memory_budget``."""
    if exploration.chunk_size is not None:
        return exploration.chunk_size
    from brainspec.budget import memory_limit
    from brainspec.engine.network import history_numbers
    from brainspec.lower.network import lower_coupling
    from brainspec.network.connectome import edges
    from brainspec.symbolic.modes import per_mode

    integ, net, d = experiment.integration, experiment.network, experiment.dynamics
    swept = [a.values() for a in exploration.axes if a.integration == "step_size"]
    dt = min(min(v) for v in swept) if swept else integ.step_size  # the most rows
    steps = max(1, round(integ.duration / dt))
    whole = integ.is_adaptive or "dominant_frequency" in exploration.reductions
    whole = whole or any(_holds_rows(o.kind) for o in experiment.observations.values())
    rows = steps if whole else 0
    if not exploration.keeps_trace:
        rows += len(exploration.reductions) + 8  # running statistics
    elif not in_buffer:
        rows += -(-steps // exploration.subsample)
    n_nodes = net.number_of_nodes
    n_states = len(per_mode(d.state_variables, d.number_of_modes))
    numbers = rows * n_states * n_nodes
    lengths = edges(net).lengths
    if experiment.coupling is not None and net.has_lengths and lengths.size:
        swept = [a.values() for a in exploration.axes if a.target == "network.conduction_speed"]
        speed = min(min(v) for v in swept) if swept else net.conduction_speed  # the most delay
        if speed > 0:
            n_history = max(len(lower_coupling(experiment).history_states), 1)
            numbers += history_numbers(
                lengths, speed, dt, n_history, n_nodes, interpolate=net.delays == "interpolate"
            )[1]
    name = backend if isinstance(backend, str) else getattr(backend, "NAME", "")
    on_jax = str(name).lower() == "jax"
    if on_jax:
        from brainspec.backends.jax import device_memory

        memory_budget = device_memory() or memory_limit()
    size = int(max(1, min(memory_budget, memory_limit()) // (max(numbers, 1) * 8)))
    if on_jax:
        return size
    from brainspec.backends.loops import BLOCK, NETWORK_BLOCK
    from brainspec.backends.members import worker_threads

    # a block of members for every local thread, more while a chunk stays short (its
    # members' work under a few seconds) so that the progress bar moves
    if experiment.coupling is None or not lengths.size:
        blocks, work = BLOCK * worker_threads(), CHUNK_UPDATES / (steps * n_states * n_nodes)
    else:
        blocks = NETWORK_BLOCK * worker_threads()
        work = NETWORK_CHUNK_READS / (steps * (lengths.size + n_nodes))
    return min(size, max(blocks, int(work) // blocks * blocks))


def _busy_workers(client, n_members: int) -> int:
    """Members per chunk on a cluster: at most a half of each worker's share, so that every
    worker is busy (and the progress bar moves) rather than one holding every member. A store
    keeps its chunk size from run to run, so it is not cut this way."""
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    return max(1, -(-n_members // (2 * workers)))


def _holds_rows(kind: str) -> bool:
    """Whether an observation of ``kind`` holds every row of its members: a raw one, or one
    of a kind without a stream (computed on the whole trace)."""
    from brainspec.observe.kinds import kind_of

    found = kind_of(kind)
    return kind == "raw" or not (found.derived or hasattr(found, "stream"))


def _progress(total: int, enabled: bool | None, name: str):
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=f"exploration {name}", unit="member")


def run_exploration(
    experiment,
    name: str,
    *,
    backend: str = "auto",
    client=None,
    store=None,
    progress: bool | None = None,
    memory_budget: int = DEFAULT_MEMORY_BUDGET,
    seed: int | None = None,
):
    """Run exploration ``name`` of ``experiment``; returns an ExplorationResult.

    ``seed`` is the noise seed when the experiment sets none (the seed its single run drew,
    so that common noise is that run's noise); without either a seed is drawn.
    """
    from brainspec.engine.noise import noise_seed
    from brainspec.engine.run import plan_of, recorded_states
    from brainspec.explore.store import ChunkStore
    from brainspec.results import ExplorationResult

    exploration = _exploration(experiment, name)
    members = members_of(experiment, exploration)
    plan = plan_of(experiment, batch=1)
    plan.recorded = recorded_states(experiment.dynamics, plan.kernel.program.states)
    shape = kept_shape(exploration, plan)
    buffer = None  # kept traces: every member's rows, written once, members last like a batch's
    if store is None:  # a store holds the members' data on disk
        traces = exploration.keeps_trace
        check_kept(exploration, shape, members.size, copies=1 if traces else 2)
        buffer = np.empty((*shape, members.size)) if traces else None
    backend = _one_backend(experiment, plan, members.size, backend)
    in_buffer = buffer is not None and client is None
    size = _chunk_size(exploration, experiment, memory_budget, in_buffer, backend)
    if client is not None and store is None and exploration.chunk_size is None:
        size = min(size, _busy_workers(client, members.size))
    sink = ChunkStore.open(store, experiment, name, members.size, size, shape) if store else None
    with sink if sink is not None else contextlib.nullcontext():
        integ = experiment.integration
        given = integ.seed if integ.noise is None or integ.noise.seed is None else integ.noise.seed
        if integ.noise is None and integ.initial_conditions != "random":
            seed = None
        elif given is not None or seed is None:
            seed = noise_seed(experiment)
        if sink is None:
            pending = np.arange(members.size)
        else:
            if sink.seed is None:
                sink.seed = seed
            seed, pending = sink.seed, sink.pending()
        todo = chunks(pending, size)
        log.info("exploration %s: %d of %d members to run, in %d chunks of up to %d",
                 name, pending.size, members.size, len(todo), size)  # fmt: skip
        bar = _progress(members.size, progress, name)
        if bar is not None:
            bar.update(members.size - pending.size)
        kept = _run_chunks(experiment, name, todo, backend, seed, client, sink, shape, bar, buffer)
        if bar is not None:
            bar.close()
        if buffer is None:
            data, failures = gather(kept, sink, shape)
        else:  # the chunks wrote into the buffer: its view, members first, is the data
            data = np.moveaxis(buffer, -1, 0)
            failures = [f for r in sorted(kept, key=lambda r: r.start) for f in r.failures]
        if sink is None:
            observations, observation_failures = gathered_observations(kept)
        else:  # every member's observations are in the store (NaN for those not done)
            observations, observation_failures = sink.read_observations()
    lost = sum(bool(f["lost"]) for f in failures)
    log.info("exploration %s: %d members, %d failed, %d lost",
             name, members.size, len(failures) - lost, lost)  # fmt: skip
    if lost:
        again = "run again with the same store" if sink else "run again (with a store"
        log.warning("exploration %s: %d members were lost (see the failures); %s%s", name,
                    lost, again, " to compute only them" if sink else ", to rerun only them)")  # fmt: skip
    result = ExplorationResult.assemble(
        experiment, exploration, members, data, failures, plan, seed=seed
    )
    result.add_observations(members, observations, observation_failures)
    return result


def _one_backend(experiment, plan, n_members: int, backend: str) -> str:
    """``backend``, with ``"auto"`` chosen once by the whole sweep's work (``plan``: one
    member's), so that every chunk runs on the same backend whatever its size."""
    if backend is not None and (not isinstance(backend, str) or backend.lower() != "auto"):
        return backend
    from brainspec.backends.registry import get_backend

    integ = experiment.integration
    if integ.is_adaptive:
        return get_backend("auto", adaptive=integ.method.lower()).NAME
    every = np.broadcast_to(plan.x0, (*plan.x0.shape[:-1], max(1, n_members)))  # no copy
    return get_backend("auto", plan=dataclasses.replace(plan, x0=every)).NAME


def _run_chunks(experiment, name, chunks, backend, seed, client, sink, shape, bar, buffer=None):
    """Run ``chunks`` here or on ``client``'s cluster. A chunk that ran goes into the store
    ``sink`` at once; returns the chunks kept in memory: every chunk without a store, the lost
    ones with one (a lost chunk is never written). With ``buffer`` (kept traces, ``(*shape,
    members)``) a local chunk writes its members' rows into it as it runs; a chunk from the
    cluster, or a lost one, is copied in."""
    kept: list[ChunkResult] = []

    def finished(result: ChunkResult) -> None:
        if buffer is not None:
            target = np.moveaxis(buffer[..., result.start : result.stop], -1, 0)
            if not np.may_share_memory(target, result.data):
                target[...] = result.data
            result.data = target
        if result.lost is not None:
            log.warning("exploration %s: members %d:%d lost: %s",
                        name, result.start, result.stop, result.lost)  # fmt: skip
        if sink is not None and result.lost is None:
            sink.write(result)
        else:
            kept.append(result)
        if bar is not None:
            bar.update(result.stop - result.start)

    if client is not None:
        _run_on_cluster(client, experiment, name, chunks, backend, seed, finished, shape, sink)
        return kept
    for start, stop in chunks:
        out = buffer[..., start:stop] if buffer is not None else None
        try:
            result = run_chunk(experiment, name, start, stop, backend, seed, out)
        except SpecError:
            raise  # the same mistake in every chunk: stop the sweep
        except Exception as err:
            log.debug("exploration %s: the run of members %d:%d raised", name, start, stop,
                      exc_info=True)  # fmt: skip
            result = lost(start, stop, shape, f"{type(err).__name__}: {err}", sink is not None)
        finished(result)
    return kept


def _run_on_cluster(client, experiment, name, todo, backend, seed, finished, shape, sink) -> None:
    """Submit each chunk as a task (rerun :data:`TASK_RETRIES` times after it raised); a chunk
    whose task fails past its retries (or whose worker died past Dask's allowed failures) is
    lost; a :class:`SpecError` stops the sweep, cancelling the tasks still to run."""
    from distributed import as_completed

    text = experiment.render("yaml")
    futures = {
        client.submit(
            _run_chunk_task, text, name, start, stop, backend, seed,
            pure=False, retries=TASK_RETRIES,
        ): (start, stop)
        for start, stop in todo
    }  # fmt: skip
    try:
        for future in as_completed(futures):
            start, stop = futures[future]
            try:
                result = future.result()
            except SpecError:
                raise
            except Exception as err:  # the task's own error, or KilledWorker
                why = f"{type(err).__name__}: {err}"
                result = lost(start, stop, shape, why, sink is not None)
            finished(result)
            future.release()
    except BaseException:
        client.cancel(list(futures))
        raise
