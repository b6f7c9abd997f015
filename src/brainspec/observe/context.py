"""What every observation reads: the trace, its times and the names that label it.

:meth:`ObservationContext.of` checks an engine trace ``(n_records, n_states, n_nodes[,
n_batch])`` against the experiment and gathers the state names, the variables of interest, the
node labels and the time scale (:meth:`~ObservationContext.of_run` the same without a trace, for
a run observed piece by piece, and :meth:`~ObservationContext.with_rows` one piece);
:meth:`~ObservationContext.pick` selects variables (a variable of a model with modes stands
for all its modes) and :meth:`~ObservationContext.label` wraps values as a
:class:`xarray.DataArray` with the time and node coordinates.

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

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from brainspec.errors import SpecError, did_you_mean
from brainspec.symbolic.modes import element
from brainspec.symbolic.run_time import RunTime, run_time

__all__ = ["ObservationContext", "Streamed", "computed_once"]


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
    keep_batch: bool = False

    @property
    def in_seconds(self) -> float:
        """Seconds per unit of the run's time (``scale``): 0.001 for ms."""
        return RunTime(self.scale).in_seconds()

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
        context = cls.of_run(experiment, dt, states, trace.shape[2])
        if trace.shape[1] != len(context.states):
            raise SpecError(
                f"the trace has {trace.shape[1]} states but the model has {len(context.states)}"
            )
        return context.with_rows(trace, times)

    @classmethod
    def of_run(
        cls, experiment, dt: float, states=None, n_nodes: int = 1, *, keep_batch: bool = False
    ) -> ObservationContext:
        """The context of a run of ``experiment`` on ``n_nodes`` nodes, without rows yet;
        ``keep_batch`` keeps a ``batch`` dim of one member (an exploration's chunk)."""
        if states is None:
            from brainspec.lower.program import program_of

            states = program_of(experiment).states
        states = list(states)
        d = experiment.dynamics
        sv = d.state_variables
        base = {s: element(s)[0] for s in states}  # a model with modes: xi[0] -> xi
        interest = [s for s in states if base[s] in sv and sv[base[s]].variable_of_interest]
        labels = list(experiment.network.labels)
        if len(labels) != n_nodes:
            labels = [str(i) for i in range(n_nodes)]
        scale = run_time(experiment).unit
        empty = np.empty((0, len(states), n_nodes, 1))
        return cls(empty, np.empty(0), dt, states, interest or states, labels, scale, d,
                   keep_batch)  # fmt: skip

    def with_rows(self, trace, times) -> ObservationContext:
        """This context for ``trace`` ``(time, state, node, batch)`` at ``times``."""
        times = np.asarray(times, dtype=float)
        return dataclasses.replace(self, trace=trace, times=times)

    def indices(self, name: str, variables) -> tuple[list[str], list[int]]:
        """The state names ``variables`` stand for and their rows in the trace."""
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
        return expanded, index

    def pick(self, name: str, variables) -> tuple[list[str], np.ndarray]:
        """The state names and ``(time, variable, node, batch)`` values of ``variables``."""
        expanded, index = self.indices(name, variables)
        return expanded, self.trace[:, index]

    def drive(self, observation, where: str):
        """``(text, function)``: the signal an observation of regions reads, its
        ``expression`` or the first variable of interest (summed over the modes of a model with
        modes: one value per node), compiled once (see
        :func:`~brainspec.observe.expressions.expression_function`)."""
        from brainspec.observe.expressions import expression_function

        text = observation.expression or self.interest[0]
        d = self.dynamics
        if d is not None and d.number_of_modes > 1 and not observation.expression:
            text = f"mode_sum({element(self.interest[0])[0]})"
        return text, expression_function(text, self.states, where=where, dynamics=d)

    def label(self, name, values, dims, times, attrs) -> xr.DataArray:
        """Wrap ``(time, [variable,] node, batch)`` values, dropping a batch of one unless
        ``keep_batch``."""
        if values.shape[-1] == 1 and not self.keep_batch:
            values = values[..., 0]
        else:
            dims = [*dims, "batch"]
        coords = {
            "time": xr.IndexVariable("time", times, attrs={"units": self.scale}),
            "node": self.labels,
        }
        return xr.DataArray(values, dims=dims, coords=coords, attrs=attrs, name=name)


def computed_once(stream, context):
    """A kind's stream fed the whole trace at once: what ``compute`` of a streamed kind is."""
    stream.feed(context)
    return stream.result()


class Streamed:
    """The base of kinds read from the states piece by piece: ``compute`` is the ``stream``
    (which a subclass defines) fed the whole trace at once."""

    derived = False
    needs_period = True

    def compute(self, context, name, observation, source=None):
        return computed_once(self.stream(context, name, observation), context)
