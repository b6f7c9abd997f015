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

__all__ = ["ObservationResult", "observe", "results"]


@dataclass
class ObservationResult:
    """One observation: ``name``, ``kind`` and ``data`` (DataArray); ``.plot()`` draws it."""

    name: str
    kind: str
    data: xr.DataArray

    def plot(self, ax=None, **kwargs):
        """Time series: one line per node (a panel per variable); FC: a heatmap. The Figure."""
        import matplotlib.pyplot as plt

        data = self.data
        if "node_" in data.dims:
            matrix = data
            extra = [d for d in data.dims if d not in ("node", "node_")]
            if extra:
                matrix = data.isel({d: 0 for d in extra})
            if ax is None:
                fig, ax = plt.subplots(figsize=(5.2, 4.4), layout="constrained")
            fig = ax.figure
            image = ax.imshow(
                matrix.transpose("node", "node_").values,
                **({"vmin": -1.0, "vmax": 1.0, "cmap": "RdBu_r"} | kwargs),
            )
            fig.colorbar(image, ax=ax, label="correlation")
            labels = [str(v) for v in data.coords["node"].values]
            if len(labels) <= 20:
                ax.set_xticks(range(len(labels)), labels, rotation=90)
                ax.set_yticks(range(len(labels)), labels)
            ax.set_title(self.name)
            return fig
        panels = list(data.coords["variable"].values) if "variable" in data.dims else [None]
        if ax is None:
            fig, axes = plt.subplots(
                len(panels), 1, sharex=True, squeeze=False, layout="constrained",
                figsize=(6.4, 1.9 * len(panels) + 0.8),
            )  # fmt: skip
            axes = list(axes[:, 0])
        else:
            axes = [ax] * len(panels)
        for axis, name in zip(axes, panels, strict=True):
            series = data if name is None else data.sel(variable=name)
            values = series.transpose("time", ...).values.reshape(series.sizes["time"], -1)
            lines = axis.plot(data.coords["time"].values, values, **({"lw": 1.2} | kwargs))
            if "node" in series.dims and len(lines) == series.sizes["node"] <= 10:
                for line, label in zip(lines, series.coords["node"].values, strict=True):
                    line.set_label(str(label))
                axis.legend(fontsize="small", loc="upper right")
            axis.set_ylabel(str(name) if name is not None else data.attrs.get("label", self.name))
        unit = data.coords["time"].attrs.get("units", "")
        axes[-1].set_xlabel(f"time [{unit}]" if unit else "time")
        axes[0].set_title(self.name)
        return axes[0].figure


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
