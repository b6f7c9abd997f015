"""The facade: what ``Dynamics``, ``SimulationExperiment``, ``Network`` and ``Coupling`` do
beyond holding data, and how results plot themselves.

The schema (:mod:`brainspec.schema`) is the ground floor: plain, validated data that imports
nothing above itself; results (:mod:`brainspec.results`, the continuation's result) sit below
the plots. Their convenience methods (``Dynamics.fixed_points``,
``SimulationExperiment.run``, ``Network.from_db`` ...) keep their signatures and docstrings there
and call the implementation registered here under ``"Class.method"``
(:func:`brainspec.schema.base.behaviour`). This module is the one place allowed to import
upward: each implementation imports the layer that does the work when it is first called, so
``import brainspec`` stays light. ``import brainspec`` imports this module, so every method
works whichever part of brainspec was imported first.

Examples
--------
>>> from brainspec.schema.base import BEHAVIOUR
>>> {"SimulationExperiment.run", "SimulationExperiment.render", "SimulationExperiment.from_tvb"} <= set(BEHAVIOUR)
True
"""

from __future__ import annotations

from brainspec.schema.base import BEHAVIOUR

__all__: list[str] = []


def _provides(name: str):
    """Register the decorated function as the behaviour ``name`` of the schema."""

    def register(function):
        BEHAVIOUR[name] = function
        return function

    return register


# -- Dynamics: its equations ------------------------------------------------------------------
@_provides("Dynamics.parsed")
def _parsed(dynamics):
    from brainspec.symbolic.model import parse_dynamics

    return parse_dynamics(dynamics)


@_provides("Dynamics.scalar_form")
def _scalar_form(dynamics):
    from brainspec.symbolic.model import parse_scalar

    return parse_scalar(dynamics)


@_provides("Dynamics.check_units")
def _check_units(dynamics):
    from brainspec.symbolic.scale import unit_report

    return unit_report(dynamics)


@_provides("Dynamics.check_run_units")
def _check_run_units(dynamics, units):
    from brainspec.symbolic.scale import check_run_units

    return check_run_units(dynamics, units)


@_provides("SimulationExperiment.time_unit")
def _time_unit(experiment):
    from brainspec.symbolic.run_time import run_time

    return run_time(experiment).unit


# -- rendering and files ---------------------------------------------------------------------
@_provides("Dynamics.render")
@_provides("SimulationExperiment.render")
def _render(spec, format: str):
    from brainspec.render import render

    return render(spec, format)


@_provides("Dynamics.from_yaml")
@_provides("SimulationExperiment.from_yaml")
@_provides("Coupling.from_yaml")
@_provides("Continuation.from_yaml")
def _from_yaml(cls, source, dialect=None):
    from brainspec.io.yaml import load_spec

    return load_spec(cls, source, dialect=dialect)


@_provides("ObservationResult.plot")
def _plot_observation(result, ax=None, **kwargs):
    from brainspec.plot.observations import plot_observation

    return plot_observation(result, ax, **kwargs)


# -- result files ------------------------------------------------------------------------------
@_provides("ExperimentResult.save")
def _save_result(result, path):
    from brainspec.archive import save

    return save(result, path)


@_provides("load_result")
def _load_result(path):
    from brainspec.archive import load

    return load(path)


# -- analysis and plots -------------------------------------------------------------------------
@_provides("Dynamics.jacobian")
def _jacobian(dynamics, at=None, **fixed):
    from brainspec.analysis.fixedpoints import jacobian

    return jacobian(dynamics, at=at, **fixed)


@_provides("Dynamics.fixed_points")
def _fixed_points(dynamics, domain=None, **options):
    from brainspec.analysis.fixedpoints import fixed_points

    return fixed_points(dynamics, domain=domain, **options)


@_provides("Dynamics.nullclines")
def _nullclines(dynamics, x: str, y: str, **options):
    from brainspec.analysis.nullclines import nullclines

    return nullclines(dynamics, x, y, **options)


@_provides("Dynamics.vector_field")
def _vector_field(dynamics, x: str, y: str, **options):
    from brainspec.analysis.nullclines import vector_field

    return vector_field(dynamics, x, y, **options)


@_provides("Dynamics.plot")
def _plot(dynamics, *variables: str, kind: str = "timeseries", **options):
    from brainspec.plot.dynamics import plot_dynamics

    return plot_dynamics(dynamics, *variables, kind=kind, **options)


@_provides("IntegrationResult.plot")
def _plot_integration(result, **options):
    from brainspec.plot.timeseries import plot_integration

    return plot_integration(result, **options)


@_provides("ExplorationResult.plot")
def _plot_exploration(result, overlay: bool = False, **options):
    from brainspec.plot.exploration import plot_exploration

    return plot_exploration(result, overlay=overlay, **options)


@_provides("ContinuationResult.plot")
def _plot_continuation(result, variable=None, ax=None, **options):
    from brainspec.plot.continuation import plot_result

    return plot_result(result, variable, ax=ax, **options)


@_provides("OptimizationResult.plot")
def _plot_optimization(result, **options):
    from brainspec.plot.optimization import plot_optimization

    return plot_optimization(result, **options)


@_provides("FIC.tune")
def _tune_fic(spec, experiment, parameter_values=None, *, backend="auto"):
    from brainspec.optimize.fic import fic_values

    return fic_values(experiment, parameter_values, spec, backend=backend)


# -- running ------------------------------------------------------------------------------------
@_provides("SimulationExperiment.run")
def _run(experiment, backend: str = "auto", **options):
    from brainspec.runner import run_experiment

    return run_experiment(experiment, backend, **options)


@_provides("SimulationExperiment.estimate")
def _estimate(experiment, backend: str = "auto"):
    from brainspec.explore.estimate import estimate

    return estimate(experiment, backend)


# -- observations ----------------------------------------------------------------------------
@_provides("Observation.kind")
def _observation_kind(kind):
    from brainspec.observe.kinds import kind_of

    return kind_of(kind)


# -- databases: models, connectomes, couplings ----------------------------------------------------
@_provides("Dynamics.list_db")
def _list_models(model_type=None):
    from brainspec.models import list_models

    return list_models(model_type)


@_provides("Dynamics.from_db")
def _load_model(name: str):
    from brainspec.models import load_model

    return load_model(name)


@_provides("Dynamics.db_overview")
def _overview():
    from brainspec.models import overview

    return overview()


@_provides("Network.from_matrices")
def _from_matrices(weights, lengths, labels, centres, conduction_speed, source):
    from brainspec.network import from_matrices

    return from_matrices(weights, lengths, labels, centres, conduction_speed, source)


@_provides("Network.list_db")
def _list_connectomes():
    from brainspec.network import list_db

    return list_db()


@_provides("Network.from_db")
def _load_connectome(name: str, conduction_speed: float):
    from brainspec.network import from_db

    return from_db(name, conduction_speed)


@_provides("Coupling.list_db")
def _list_couplings():
    from brainspec.network.couplings import list_couplings

    return list_couplings()


@_provides("Coupling.from_db")
def _load_coupling(name: str, parameters):
    from brainspec.network.couplings import coupling_from_db

    return coupling_from_db(name, parameters)


# -- The Virtual Brain: its objects in and out ---------------------------------------------------
@_provides("Dynamics.from_tvb")
def _dynamics_from_tvb(model):
    from brainspec.interop import dynamics_from_tvb

    return dynamics_from_tvb(model)


@_provides("Dynamics.to_tvb")
def _dynamics_to_tvb(dynamics):
    from brainspec.interop import dynamics_to_tvb

    return dynamics_to_tvb(dynamics)


@_provides("Coupling.from_tvb")
def _coupling_from_tvb(coupling, coupling_variables):
    from brainspec.interop import coupling_from_tvb

    return coupling_from_tvb(coupling, coupling_variables)


@_provides("Coupling.to_tvb")
def _coupling_to_tvb(coupling, number_of_nodes, coupling_variables):
    from brainspec.interop import coupling_to_tvb

    return coupling_to_tvb(coupling, number_of_nodes, coupling_variables)


@_provides("Network.from_tvb")
def _network_from_tvb(connectivity):
    from brainspec.interop import network_from_tvb

    return network_from_tvb(connectivity)


@_provides("Network.to_tvb")
def _network_to_tvb(network):
    from brainspec.interop import network_to_tvb

    return network_to_tvb(network)


@_provides("SimulationExperiment.from_tvb")
def _experiment_from_tvb(simulator):
    from brainspec.interop import experiment_from_tvb

    return experiment_from_tvb(simulator)


@_provides("SimulationExperiment.to_tvb")
def _experiment_to_tvb(experiment):
    from brainspec.interop import experiment_to_tvb

    return experiment_to_tvb(experiment)
