"""Executing an exploration: chunks of members as compiled batches, locally or on a Dask cluster.

Members run in chunks (``exploration.chunk_size``, or as many as fit ``memory_budget`` bytes of
trace); each chunk is one batched run on the chosen backend. With ``client`` (a
``dask.distributed.Client``, any deployment) chunks become tasks and are gathered into the same
result. With ``store`` (a Zarr directory) each finished chunk is written at once under a key
derived from the experiment's hash, so an interrupted sweep resumes where it stopped. A member
that fails (non-finite state, or an error in its chunk) is recorded with the reason; the others
are kept.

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

import logging
import sys
from dataclasses import dataclass, field

import numpy as np

from brainspec.errors import SpecError, did_you_mean
from brainspec.explore.reduce import ChunkSink, kept_shape
from brainspec.explore.sweeps import members_of

__all__ = ["DEFAULT_MEMORY_BUDGET", "ChunkResult", "run_chunk", "run_exploration"]

log = logging.getLogger(__name__)

#: bytes of trace one chunk may hold while it runs
DEFAULT_MEMORY_BUDGET = 256 * 2**20


@dataclass
class ChunkResult:
    """What one chunk of members produced: kept data ``(members, ...)`` and failures."""

    start: int
    stop: int
    data: np.ndarray
    failures: list[dict] = field(default_factory=list)


def _exploration(experiment, name: str):
    if name not in experiment.explorations:
        names = list(experiment.explorations)
        raise SpecError(f"no exploration named '{name}'{did_you_mean(name, names)}")
    experiment.complete()
    return experiment.explorations[name]


def run_chunk(experiment, name: str, start: int, stop: int, backend: str, seed) -> ChunkResult:
    """Run members ``start:stop`` of exploration ``name`` as one batch (one batch per step size
    when the integration step is swept)."""
    exploration = _exploration(experiment, name)
    members = members_of(experiment, exploration)
    everyone = np.arange(start, stop)
    steps = members.step_sizes(everyone)
    if steps is None:
        return _run_batch(experiment, exploration, members, everyone, backend, seed)
    data, failures = None, []
    for dt in dict.fromkeys(steps.tolist()):
        index = everyone[steps == dt]
        same = experiment.model_copy(deep=True)
        same.integration.step_size = dt
        part = _run_batch(same, exploration, members, index, backend, seed)
        if data is None:
            data = np.empty((stop - start, *part.data.shape[1:]))
        data[index - start] = part.data
        failures += part.failures
    failures.sort(key=lambda f: f["member"])
    return ChunkResult(start, stop, data, failures)


def _run_batch(experiment, exploration, members, index, backend, seed) -> ChunkResult:
    """The members at ``index`` (ascending), all with the experiment's step, as one batch."""
    from brainspec.backends.registry import get_backend
    from brainspec.simulate import plan_of

    plan = plan_of(
        experiment,
        initial_states=members.initial_states(experiment.dynamics, index),
        parameter_values=members.parameter_values(index),
        batch=len(index),
    )
    plan.member_seeds = np.asarray(index)
    if plan.sigma is not None:
        plan.seed = seed
    plan.sink = sink = ChunkSink(exploration, plan)
    solver_failures: dict[int, str] = {}
    integ = experiment.integration
    adaptive = integ.method.lower() if integ.is_adaptive else None
    engine = get_backend(backend, plan=plan, adaptive=adaptive)  # a SpecError stops the sweep
    try:
        if adaptive:
            from brainspec.integrators.adaptive import solve_members

            trace, solver_failures = solve_members(plan, engine, integ.rel_tol, integ.abs_tol)
            sink(0, trace)
        elif (
            sink.streams_statistics_only
            and plan.network is None
            and hasattr(engine, "simulate_stats")
        ):
            sink.take_stats(engine.simulate_stats(plan, sink.statistics))  # in the kernel
        else:
            engine.simulate(plan)
    except Exception as err:  # recorded per member, the sweep goes on
        reason = f"{type(err).__name__}: {err}"
        failures = [{"member": int(i), "reason": reason} for i in index]
        shape = kept_shape(exploration, plan)
        return _result(index, np.full((len(index), *shape), np.nan), failures)
    kept = sink.kept()
    states, times = plan.kernel.program.states, plan.times()
    reasons = {
        member: f"state variable '{states[state]}' became non-finite at t = {times[row]:g} "
        f"(node {node})"
        for member, (row, state, node) in sink.first_bad.items()
    }
    reasons |= solver_failures  # an adaptive solver's own words, where it gave up
    for member in reasons:
        kept[member] = np.nan
    failures = [{"member": int(index[m]), "reason": reasons[m]} for m in sorted(reasons)]
    return _result(index, kept, failures)


def _result(index, data: np.ndarray, failures: list[dict]) -> ChunkResult:
    return ChunkResult(int(index[0]), int(index[-1]) + 1, data, failures)


def _run_chunk_task(experiment_yaml: str, name: str, start: int, stop: int, backend: str, seed):
    """A Dask task: rebuild the experiment from YAML (cheap to send), run one chunk."""
    from brainspec.schema import SimulationExperiment

    experiment = SimulationExperiment.from_yaml(experiment_yaml)
    return run_chunk(experiment, name, start, stop, backend, seed)


def _chunk_size(exploration, experiment, memory_budget: int) -> int:
    """Members per chunk: what fits the budget of kept rows (reductions need only a few)."""
    if exploration.chunk_size is not None:
        return exploration.chunk_size
    integ = experiment.integration
    rows = max(1, round(integ.duration / integ.step_size))
    if exploration.reductions and "dominant_frequency" not in exploration.reductions:
        rows = len(exploration.reductions) + 8  # running statistics
    elif not exploration.reductions:
        rows = -(-rows // exploration.subsample)
    per_member = rows * len(experiment.dynamics.state_variables) * 8
    per_member *= experiment.network.number_of_nodes
    return max(1, memory_budget // per_member)


def _progress(total: int, enabled: bool | None, name: str):
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=f"exploration {name}", unit="chunk")


def run_exploration(
    experiment,
    name: str,
    *,
    backend: str = "auto",
    client=None,
    store=None,
    progress: bool | None = None,
    memory_budget: int = DEFAULT_MEMORY_BUDGET,
):
    """Run exploration ``name`` of ``experiment``; returns an ExplorationResult."""
    from brainspec.explore.store import ChunkStore
    from brainspec.results import ExplorationResult
    from brainspec.simulate import noise_seed

    exploration = _exploration(experiment, name)
    members = members_of(experiment, exploration)
    size = _chunk_size(exploration, experiment, memory_budget)
    chunks = [(s, min(s + size, members.size)) for s in range(0, members.size, size)]
    sink = ChunkStore.open(store, experiment, name, members.size, size) if store else None
    seed = sink.seed if sink is not None and sink.seed is not None else noise_seed(experiment)
    if sink is not None:
        sink.seed = seed
    todo = [c for i, c in enumerate(chunks) if sink is None or not sink.done(i)]
    bar = _progress(len(chunks), progress, name)
    if bar is not None:
        bar.update(len(chunks) - len(todo))
    results: list[ChunkResult] = []

    def finished(result: ChunkResult) -> None:
        if sink is not None:
            sink.write(result)
        else:
            results.append(result)
        if bar is not None:
            bar.update(1)

    if client is None:
        for start, stop in todo:
            finished(run_chunk(experiment, name, start, stop, backend, seed))
    else:
        _run_on_cluster(client, experiment, name, todo, backend, seed, finished)
    if bar is not None:
        bar.close()
    if sink is not None:
        data, failures = sink.read()
    else:
        results.sort(key=lambda r: r.start)
        data = np.concatenate([r.data for r in results]) if results else None
        failures = [f for r in results for f in r.failures]
    log.info("exploration %s: %d members, %d failed", name, members.size, len(failures))
    return ExplorationResult.assemble(experiment, exploration, members, data, failures)


def _run_on_cluster(client, experiment, name, todo, backend, seed, finished) -> None:
    """Submit each chunk as a task; record a chunk whose task fails as failed members."""
    from distributed import as_completed

    text = experiment.render("yaml")
    futures = {
        client.submit(_run_chunk_task, text, name, start, stop, backend, seed, pure=False): (
            start,
            stop,
        )
        for start, stop in todo
    }
    exploration = experiment.explorations[name]
    for future in as_completed(futures):
        start, stop = futures[future]
        try:
            finished(future.result())
        except Exception as err:  # a lost worker fails its members only
            from brainspec.simulate import plan_of

            shape = kept_shape(exploration, plan_of(experiment, batch=1))
            reason = f"task failed: {type(err).__name__}: {err}"
            finished(
                ChunkResult(
                    start,
                    stop,
                    np.full((stop - start, *shape), np.nan),
                    [{"member": i, "reason": reason} for i in range(start, stop)],
                )
            )
