"""Running a whole experiment: its integration, then its observations, explorations,
continuations and optimisations, gathered in one :class:`~brainspec.results.ExperimentResult`.

This is what ``SimulationExperiment.run`` does. It sits above the layers it composes (the engine,
:mod:`brainspec.observe`, :mod:`brainspec.explore`, :mod:`brainspec.analysis.continuation`,
:mod:`brainspec.results`), none of which imports it.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> exp = SimulationExperiment(dynamics=Dynamics(
...     state_variables={"x": {"equation": "-x", "initial_value": 1.0}}))
>>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
>>> result = run_experiment(exp, "numpy")
>>> result.integration.data.shape, result.explorations
((10, 1), {})
"""

from __future__ import annotations

import logging

from brainspec.engine.run import run_integration
from brainspec.results import ExperimentResult, IntegrationResult
from brainspec.schema.base import reading
from brainspec.symbolic.scale import check_run_units

__all__ = ["run_experiment"]

log = logging.getLogger(__name__)


def run_experiment(
    experiment,
    backend: str = "auto",
    *,
    keep_nonfinite: bool = False,
    client=None,
    store=None,
    progress: bool | None = None,
    units: str = "error",
) -> ExperimentResult:
    """Run the main integration of ``experiment``, then each observation, exploration,
    continuation and optimisation (each optimisation's ``best_result`` is a run of its best
    values, with the fit's noise).

    The model's units are checked first (:func:`~brainspec.symbolic.scale.check_run_units`):
    a term whose dimensions cannot match is a :class:`~brainspec.errors.UnitError`, or with
    ``units="warn"`` a warning, with ``units="off"`` nothing. ``client`` (a ``dask.distributed.Client``) runs the explorations' chunks on a cluster;
    ``store`` (a Zarr path) streams them to disk and resumes an interrupted sweep.
    """
    check_run_units(experiment.dynamics, units)
    if experiment.optimizations:  # a misnamed free parameter is refused before any run
        from brainspec.optimize.fit import check, run_order

        for optimization in run_order(experiment):
            check(experiment, optimization)
    streams = []  # the observations, fed every state as the run makes its rows

    def observe(plan):
        from brainspec.observe.stream import ObservationStream

        states, times = plan.kernel.program.states, plan.times()
        stream = ObservationStream(experiment, plan.dt, plan.batch_shape[0], states)
        streams.append(stream)
        return lambda first, rows: stream(first, rows, times[first : first + len(rows)])

    with reading():  # the run reads the specification: serialise it once
        trace, plan, name = run_integration(
            experiment, backend, keep_nonfinite=keep_nonfinite, progress=progress,
            observe=observe if experiment.observations else None,
        )  # fmt: skip
        integration = IntegrationResult.from_trace(experiment, plan, trace, backend=name)
    observations, failed = {}, {}
    if streams:
        from brainspec.observe.observe import results

        stream = streams[0]
        observations, failed = results(experiment, stream.finish()), stream.failures
    explorations = {}
    if experiment.explorations:
        from brainspec.explore.execute import run_exploration

        for exploration in experiment.explorations:
            log.info("running exploration %s", exploration)
            explorations[exploration] = run_exploration(
                experiment, exploration, backend=backend, client=client, store=store,
                progress=progress, seed=plan.seed,
            )  # fmt: skip
    continuations = {}
    if experiment.continuations:
        from brainspec.analysis.continuation import run_continuation

        for continuation in experiment.continuations:
            continuations[continuation] = run_continuation(experiment, continuation)
    optimizations = {}
    if experiment.optimizations:
        from brainspec.optimize.fit import run_optimization, run_order

        for optimization in run_order(experiment):  # each after the one it starts from
            log.info("running optimization %s", optimization)
            fit = run_optimization(
                experiment, optimization, backend=backend, client=client, progress=progress,
                seed=plan.seed, previous=optimizations,
            )  # fmt: skip
            fit.best_result = run_experiment(
                fit.best_experiment, backend, client=client, progress=progress, units="off"
            )
            optimizations[optimization] = fit
    return ExperimentResult(
        experiment=experiment,
        integration=integration,
        explorations=explorations,
        observations=observations,
        observation_failures=failed,
        continuations=continuations,
        optimizations=optimizations,
    )
