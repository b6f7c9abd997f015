"""What every observation reads: the trace, its times and the names that label it.

:meth:`ObservationContext.of` checks an engine trace ``(n_records, n_states, n_nodes[,
n_batch])`` against the experiment and gathers the state names, the variables of interest, the
node labels and the time scale; :meth:`~ObservationContext.pick` selects variables (a variable
of a model with modes stands for all its modes) and :meth:`~ObservationContext.label` wraps
values as a :class:`xarray.DataArray` with the time and node coordinates.

Examples
--------
>>> import numpy as np
>>> from brainspec import Dynamics, SimulationExperiment
>>> exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
>>> ctx = ObservationContext.of(exp, np.ones((3, 1, 1)), np.arange(1.0, 4.0), dt=1.0)
>>> ctx.states, ctx.interest, ctx.labels, ctx.scale
(['x'], ['x'], ['node_0'], 'ms')
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from brainspec.errors import SpecError, did_you_mean
from brainspec.symbolic.modes import element

__all__ = ["TIME_IN_SECONDS", "ObservationContext"]

#: seconds per unit of the run's time scale
TIME_IN_SECONDS = {"ms": 1e-3, "s": 1.0}


@dataclass
class ObservationContext:
    """A checked trace ``(time, state, node, batch)`` with its times and labels."""

    trace: np.ndarray
    times: np.ndarray
    dt: float
    states: list
    interest: list
    labels: list
    scale: str
    dynamics: Any = None

    @classmethod
    def of(cls, experiment, trace, times, dt: float, states=None) -> ObservationContext:
        """The context of ``trace`` (3 or 4 dims) from a run of ``experiment``."""
        trace = np.asarray(trace, dtype=float)
        if trace.ndim == 3:
            trace = trace[..., None]
        if trace.ndim != 4:
            raise SpecError(
                f"observe needs a (time, state, node[, batch]) trace, not {trace.shape}"
            )
        if states is None:
            from brainspec.lower.program import program_of

            states = program_of(experiment).states
        states = list(states)
        if trace.shape[1] != len(states):
            raise SpecError(
                f"the trace has {trace.shape[1]} states but the model has {len(states)}"
            )
        d = experiment.dynamics
        sv = d.state_variables
        base = {s: element(s)[0] for s in states}  # a model with modes: xi[0] -> xi
        interest = [s for s in states if base[s] in sv and sv[base[s]].variable_of_interest]
        labels = list(experiment.network.labels)
        if len(labels) != trace.shape[2]:
            labels = [str(i) for i in range(trace.shape[2])]
        scale = experiment.integration.time_scale
        if scale not in TIME_IN_SECONDS:
            raise SpecError(f"observations need time_scale 'ms' or 's', not '{scale}'")
        times = np.asarray(times, dtype=float)
        return cls(trace, times, dt, states, interest or states, labels, scale, d)

    def pick(self, name: str, variables) -> tuple[list[str], np.ndarray]:
        """The state names and ``(time, variable, node, batch)`` values of ``variables``."""
        expanded = []
        for var in variables:  # a state of a model with modes: all its modes (xi[0], xi[1] ...)
            modes = [s for s in self.states if element(s)[0] == var and s != var]
            expanded += modes if var not in self.states and modes else [var]
        index = []
        for var in expanded:
            if var not in self.states:
                raise SpecError(
                    f"observation '{name}': unknown variable '{var}'"
                    f"{did_you_mean(var, self.states)}",
                    hint=f"the state variables are {', '.join(self.states)}",
                )
            index.append(self.states.index(var))
        return expanded, self.trace[:, index]

    def label(self, name, values, dims, times, attrs) -> xr.DataArray:
        """Wrap ``(time, [variable,] node, batch)`` values, dropping a batch of one."""
        if values.shape[-1] == 1:
            values = values[..., 0]
        else:
            dims = [*dims, "batch"]
        coords = {
            "time": xr.IndexVariable("time", times, attrs={"units": self.scale}),
            "node": self.labels,
        }
        return xr.DataArray(values, dims=dims, coords=coords, attrs=attrs, name=name)
