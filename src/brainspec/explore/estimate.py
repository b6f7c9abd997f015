"""What an experiment will cost before it runs: steps, members, memory and seconds.

:func:`estimate` (``SimulationExperiment.estimate``, ``brainspec run --dry-run``) looks at the
experiment's single run and each exploration (a job each) and says, for each and in all:

- ``steps``: the steps one member integrates (its transient included); in all, the steps of
  every member of every job;
- ``members``: 1 for the single run, the exploration's members (replicates included);
- ``memory_bytes``: what the job holds at its peak, counted as :mod:`brainspec.budget` counts
  it: the kept data (the recorded states' trace and its times, or an exploration's kept
  traces or reductions, :func:`~brainspec.explore.reduce.check_kept`'s copies), and for the
  members running together (one chunk) the delay history (:func:`~brainspec.engine.run.
  history_numbers`, held by the plan's network arrays), one time chunk of noise and, unless
  the backend writes the kept rows in place, one time chunk of every state;
- ``seconds``: from two short calibration runs (a few hundred steps, then twice as many) of
  one chunk of members on the backend the run would pick (``"auto"`` decided as ``run()``
  decides it), fitted as a fixed cost per chunk plus a cost per step and scaled by the job's
  steps and chunks (the cost per step grows with members x nodes within the chunk). What the
  first calibration call takes beyond the others (compiling the kernel, a backend's first-use
  initialisation) is ``compile_seconds``, apart: a run after the estimate does not pay it again.

Continuations and optimisations are not estimated; a sweep of the step size counts its
members' mean number of steps.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Exploration, ExplorationAxis
>>> d = Dynamics(state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
...              parameters={"a": {"value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 100.0
>>> exp.explorations["a"] = Exploration(
...     space=ExplorationAxis(parameter="a", explored_values=[0.5, 1.0, 2.0]), keep="trace")
>>> cost = estimate(exp, "numpy")
>>> cost.steps, cost.members, cost.integration.steps, cost.explorations["a"].members
(4000, 4, 1000, 3)
>>> cost.explorations["a"].memory_bytes == 3 * 1000 * 8 + 1000 * 8  # traces, their times
True
>>> cost.seconds > 0
True
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from brainspec.budget import array_bytes, format_bytes

__all__ = ["CALIBRATION_SECONDS", "CALIBRATION_STEPS", "Estimate", "JobEstimate", "estimate"]

#: the steps of the first calibration run (the second runs twice as many)
CALIBRATION_STEPS = 200

#: the calibration runs grow until the longer one takes this long (seconds)
CALIBRATION_SECONDS = 0.05


@dataclass
class JobEstimate:
    """The cost of one job (the single run, or one exploration): see the module docstring."""

    name: str
    steps: int
    members: int
    memory_bytes: int
    seconds: float
    compile_seconds: float
    backend: str
    chunks: int = 1

    def __str__(self) -> str:
        plural = "s" if self.members != 1 else ""
        chunks = f" in {self.chunks} chunks" if self.chunks > 1 else ""
        return (
            f"{self.name}: {self.steps} steps x {self.members} member{plural}{chunks}, "
            f"{format_bytes(self.memory_bytes)}, about {_seconds(self.seconds)} on "
            f"{self.backend} (compiling: {_seconds(self.compile_seconds)})"
        )


@dataclass
class Estimate:
    """The cost of a whole experiment: ``integration`` and ``explorations`` (name ->
    :class:`JobEstimate`), and in all ``steps`` (of every member), ``members``,
    ``memory_bytes`` (the jobs' results are all kept: their sum), ``seconds`` and
    ``compile_seconds``."""

    integration: JobEstimate
    explorations: dict[str, JobEstimate] = field(default_factory=dict)

    @property
    def jobs(self) -> list[JobEstimate]:
        """The single run, then each exploration."""
        return [self.integration, *self.explorations.values()]

    @property
    def steps(self) -> int:
        return sum(job.steps * job.members for job in self.jobs)

    @property
    def members(self) -> int:
        return sum(job.members for job in self.jobs)

    @property
    def memory_bytes(self) -> int:
        return sum(job.memory_bytes for job in self.jobs)

    @property
    def seconds(self) -> float:
        return sum(job.seconds for job in self.jobs)

    @property
    def compile_seconds(self) -> float:
        return sum(job.compile_seconds for job in self.jobs)

    def __str__(self) -> str:
        lines = [str(job) for job in self.jobs]
        lines.append(
            f"in all: {self.steps} member-steps, {self.members} member"
            f"{'s' if self.members != 1 else ''}, "
            f"{format_bytes(self.memory_bytes)}, about {_seconds(self.seconds)} "
            f"(+ {_seconds(self.compile_seconds)} compiling)"
        )
        return "\n".join(lines)


def _seconds(seconds: float) -> str:
    if seconds >= 3600:
        return f"{seconds / 3600:.1f} h"
    if seconds >= 60:
        return f"{seconds / 60:.1f} min"
    return f"{seconds:.3g} s"


def estimate(experiment, backend: str = "auto") -> Estimate:
    """The :class:`Estimate` of running ``experiment`` on ``backend`` (see the module
    docstring); it runs a few hundred steps of each job to time them."""
    experiment.complete()
    jobs = {name: _exploration_job(experiment, name, backend) for name in experiment.explorations}
    return Estimate(_integration_job(experiment, backend), jobs)


def _working_bytes(plan, in_place: bool) -> int:
    """What a batch holds while it runs besides its kept data: the delay history (and the
    delays), one time chunk of noise and, unless its rows are written ``in_place``, one time
    chunk of every state (the Recorder's)."""
    steps = plan.chunk_steps()
    nodes, batch = plan.batch_shape
    nbytes = 0 if in_place else array_bytes((steps, *plan.trace_shape()[1:]))
    if plan.sigma is not None:
        nbytes += array_bytes((steps, *plan.sigma.shape))
    net = plan.network
    if net is not None and net.delays.size:
        coupling = plan.kernel.coupling
        rows = max(len(coupling.history_states), 1) if coupling is not None else 1
        nbytes += array_bytes((net.horizon, rows, nodes, batch)) + net.delays.nbytes
        if getattr(net, "fractions", None) is not None:
            nbytes += net.fractions.nbytes
    return nbytes


def _shortened(experiment, steps: int):
    """A copy of ``experiment`` that integrates ``steps`` steps (no transient)."""
    short = experiment.model_copy(deep=True)
    short.integration.transient_time = 0.0
    short.integration.duration = steps * short.integration.step_size
    return short


def _calibrate(experiment, run, steps: int) -> tuple[float, float, float]:
    """``(fixed seconds, seconds per step, compile seconds)`` of ``run(short)``, ``short`` the
    experiment shortened to n steps: a first call that compiles, then calls of a few hundred
    and twice as many steps, timed, longer until the longer takes :data:`CALIBRATION_SECONDS` (never
    more steps than the job's); each timing is the best of three."""
    n = max(1, min(CALIBRATION_STEPS, steps // 2 or 1))
    start = time.perf_counter()
    run(_shortened(experiment, n))
    first = time.perf_counter() - start
    while True:
        short = _timed(run, _shortened(experiment, n))
        long_ = _timed(run, _shortened(experiment, 2 * n))
        if long_ >= CALIBRATION_SECONDS or 4 * n > steps:
            break
        n *= 2
    per_step = max(long_ - short, 0.0) / n
    fixed = max(short - per_step * n, 0.0)
    return fixed, per_step, max(first - short, 0.0)


def _timed(run, experiment) -> float:
    best = math.inf
    for _ in range(3):
        start = time.perf_counter()
        run(experiment)
        best = min(best, time.perf_counter() - start)
    return best


def _integration_job(experiment, backend: str) -> JobEstimate:
    from brainspec.backends.registry import get_backend
    from brainspec.engine.run import plan_of, recorded_states, run_integration
    from brainspec.results import IntegrationResult

    plan = plan_of(experiment)
    plan.recorded = recorded_states(experiment.dynamics, plan.kernel.program.states)
    integ = experiment.integration
    if integ.is_adaptive:
        name = get_backend(backend, adaptive=integ.method.lower()).NAME
    else:
        name = get_backend(backend, plan=plan).NAME
    kept = array_bytes(plan.recorded_shape()) + plan.n_records * 8  # the trace and its times
    memory = kept + _working_bytes(plan, in_place=plan.recorded is None)

    def run(short) -> None:
        observe = _observer(short) if short.observations else None
        trace, plan, _ = run_integration(short, name, keep_nonfinite=True, observe=observe)
        IntegrationResult.from_trace(short, plan, trace, backend=name)  # labelling: a fixed cost

    fixed, per_step, compiling = _calibrate(experiment, run, plan.n_steps)
    seconds = fixed + per_step * plan.n_steps
    return JobEstimate("integration", plan.n_steps, 1, memory, seconds, compiling, name)


def _observer(experiment):
    """What run_integration hands its rows to: the experiment's observations."""
    from brainspec.observe.stream import ObservationStream

    def observe(plan):
        return ObservationStream(
            experiment, plan.dt, plan.batch_shape[0], plan.kernel.program.states
        )

    return observe


def _exploration_job(experiment, name: str, backend: str) -> JobEstimate:
    from brainspec.engine.noise import noise_seed
    from brainspec.engine.run import plan_of, recorded_states
    from brainspec.explore.execute import (
        DEFAULT_MEMORY_BUDGET,
        _chunk_size,
        _exploration,
        _one_backend,
        run_chunk,
    )
    from brainspec.explore.reduce import kept_shape
    from brainspec.explore.sweeps import members_of

    exploration = _exploration(experiment, name)
    members = members_of(experiment, exploration)
    one = plan_of(experiment, batch=1)
    one.recorded = recorded_states(experiment.dynamics, one.kernel.program.states)
    shape = kept_shape(exploration, one)
    traces = exploration.keeps_trace  # written into the result's buffer (a local sweep)
    chosen = _one_backend(experiment, one, members.size, backend)
    size = _chunk_size(exploration, experiment, DEFAULT_MEMORY_BUDGET, traces, chosen)
    size = min(size, members.size)
    chunks = -(-members.size // size)
    index = np.arange(size)
    chunk = plan_of(
        experiment,
        initial_states=members.initial_states(experiment.dynamics, index),
        parameter_values=members.parameter_values(index),
        batch=size,
    )
    chunk.recorded = one.recorded
    kept = array_bytes((members.size, *shape), 8 if traces else 16)  # as check_kept counts
    if traces:
        kept += shape[0] * 8  # the kept rows' times
    in_place = traces and exploration.subsample == 1 and chunks == 1 and one.recorded is None
    memory = kept + _working_bytes(chunk, in_place)
    steps = members.step_sizes(np.arange(members.size))
    n_steps = one.n_steps
    if steps is not None:  # a swept step: the members' mean number of steps
        duration = experiment.integration.duration
        n_steps = round(float(np.mean([duration / dt for dt in steps])))
    seed = noise_seed(experiment)

    def run(short) -> None:
        run_chunk(short, name, 0, size, chosen, seed)

    fixed, per_step, compiling = _calibrate(experiment, run, n_steps)
    seconds = chunks * fixed + per_step * n_steps * members.size / size
    return JobEstimate(
        f"exploration {name}", n_steps, members.size, memory, seconds, compiling, chosen, chunks
    )
