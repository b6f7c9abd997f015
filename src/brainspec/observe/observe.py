"""Evaluate an experiment's observations on the main integration's trace.

:func:`observe` turns the engine's trace ``(n_records, n_states, n_nodes[, n_batch])`` and its
times into one :class:`ObservationResult` per ``experiment.observations`` entry, whose ``.data`` is
an :class:`xarray.DataArray`. Each kind is computed by the object the registry
(:mod:`brainspec.observe.kinds`) holds under its name; the built-in ones:

- ``raw``, ``subsample``, ``temporal_average``: dims ``(time, node)`` when one variable is
  observed, ``(time, variable, node)`` for several (default: the variables of interest);
- ``bold``: ``(time, node)``, driven by ``expression`` of the states (default: the first variable
  of interest), parameters from ``parameters`` (see :mod:`brainspec.observe.bold`);
- ``functional_connectivity``: ``(node, node_)`` (``(variable, node, node_)`` for a multi-variable
  source) of the observation named by ``source`` (default: the first BOLD observation, else
  the raw variables of interest); ``parameters: {discard: {value: ms}}`` drops an initial period.

The node dim is kept for one node. With several batch members a trailing ``batch`` dim is added.
Times are in the run's ``time_scale`` (ms or s); BOLD converts them to seconds.

Examples
--------
>>> import numpy as np
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema.observation import Observation
>>> exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
>>> exp.observations = {"every_2": Observation(period=2.0)}
>>> times = np.arange(1, 11) * 1.0
>>> out = observe(exp, times[:, None, None, None], times, dt=1.0)
>>> out["every_2"].data.dims, out["every_2"].data.values[:, 0].tolist()
(('time', 'node'), [2.0, 4.0, 6.0, 8.0, 10.0])
"""

from __future__ import annotations

from dataclasses import dataclass

import xarray as xr

from brainspec.observe.context import ObservationContext
from brainspec.observe.stream import ObservationStream
from brainspec.schema.base import behaviour

__all__ = ["ObservationResult", "observe", "results"]


@dataclass
class ObservationResult:
    """One observation: ``name``, ``kind`` and ``data`` (DataArray); ``.plot()`` draws it."""

    name: str
    kind: str
    data: xr.DataArray

    def plot(self, ax=None, **kwargs):
        """Draw it as papers do: a time series one line per node (a panel per variable), FC as
        a labelled matrix in hemisphere order, FCD with its histogram, a spectrum in Hz
        (:func:`brainspec.plot.observations.plot_observation`); the Figure."""
        return behaviour("ObservationResult.plot")(self, ax=ax, **kwargs)


def observe(experiment, trace, times, dt: float, *, states=None):
    """Evaluate every ``experiment.observations`` entry; ``name -> ObservationResult``.

    Parameters
    ----------
    experiment
        The :class:`~brainspec.schema.SimulationExperiment` (observations, network labels,
        variables of interest, time scale).
    trace
        ``(n_records, n_states, n_nodes[, n_batch])`` the states after each step.
    times
        ``(n_records,)`` the time of each row (multiples of ``dt``).
    dt
        The integration step.
    states
        The state names in trace order (default: the lowered program's states).

    Returns
    -------
    dict
        ``name -> ObservationResult``, in the experiment's order. An observation that cannot
        be computed raises (a run keeps the others: see
        :class:`~brainspec.observe.stream.ObservationStream`).
    """
    whole = ObservationContext.of(experiment, trace, times, dt, states)
    stream = ObservationStream(experiment, dt, whole.trace.shape[2], whole.states, strict=True)
    stream(0, whole.trace, whole.times)
    return results(experiment, stream.finish())


def results(experiment, arrays: dict) -> dict:
    """``name -> ObservationResult`` of the DataArrays of a stream's :meth:`finish`."""
    kinds = {name: obs.kind for name, obs in experiment.observations.items()}
    return {name: ObservationResult(name, kinds[name], data) for name, data in arrays.items()}
