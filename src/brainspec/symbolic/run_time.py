"""The clock of a run: the unit its time is in, and what the experiment's durations are
multiplied by to be in it.

The model's equations run in the model's time unit
(:func:`~brainspec.symbolic.scale.model_time_unit`, e.g. ms for Jansen-Rit); the experiment gives its durations and step in
``integration.time_scale`` (the model's unit when not given). A model without units runs in
the time scale given, ms by default.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> e = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
>>> e.integration.time_scale = "s"
>>> run_time(e).factor, run_time(e).in_seconds()
(1000.0, 0.001)
"""

from __future__ import annotations

from dataclasses import dataclass

from brainspec.errors import UnitError
from brainspec.symbolic.scale import model_time_unit
from brainspec.symbolic.units import conversion_factor, parse_unit, registry

__all__ = ["RunTime", "run_time"]

#: seconds per unit of the common time units (read without pint)
_SECONDS = {"s": 1.0, "ms": 1e-3}


@dataclass(frozen=True)
class RunTime:
    """The unit a run's time is in (``unit``: the model's time unit, or the experiment's
    ``time_scale`` for a model without units, ms by default) and ``factor``, what the
    experiment's durations and step (given in ``time_scale``) are multiplied by to be in it."""

    unit: str
    factor: float = 1.0

    def in_seconds(self) -> float:
        """How many seconds one unit of the run's time is.

        >>> RunTime("ms").in_seconds(), RunTime("s").in_seconds()
        (0.001, 1.0)
        """
        if self.unit in _SECONDS:
            return _SECONDS[self.unit]
        return float(registry().Quantity(1.0, parse_unit(self.unit)).to("s").magnitude)


def run_time(experiment) -> RunTime:
    """The :class:`RunTime` of an experiment.

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> run_time(SimulationExperiment(dynamics=Dynamics.from_db("SpringMass")))
    RunTime(unit='s', factor=1.0)
    >>> e = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
    >>> e.integration.time_scale = "s"
    >>> run_time(e)  # a duration of 2 (s) is 2000 ms of the model's time
    RunTime(unit='ms', factor=1000.0)
    """
    given = experiment.integration.time_scale
    model = model_time_unit(experiment.dynamics)
    if given is not None:
        unit = parse_unit(given, where="integration.time_scale")
        if unit.dimensionality != parse_unit("s").dimensionality:
            raise UnitError(
                f"integration.time_scale '{given}' is not a unit of time",
                hint="write e.g. 'ms' or 's'",
            )
    if model is None or given is None:
        return RunTime(model or given or "ms")
    return RunTime(model, conversion_factor(parse_unit(given), parse_unit(model)))
