"""Evaluate an experiment's observations on the main integration's trace.

:func:`observe` turns the engine's trace ``(n_records, n_states, n_nodes[, n_batch])`` and its
times into one :class:`ObservationResult` per ``experiment.observations`` entry, whose ``.data`` is
an :class:`xarray.DataArray`:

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

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from brainspec.errors import SpecError, did_you_mean
from brainspec.observe.bold import bold_signal
from brainspec.observe.fc import functional_connectivity
from brainspec.observe.monitors import raw, subsample, temporal_average
from brainspec.symbolic.modes import element

__all__ = ["ObservationResult", "evaluate_expression", "observe"]

_TIME_IN_SECONDS = {"ms": 1e-3, "s": 1.0}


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


def evaluate_expression(
    text: str, trace: np.ndarray, states, *, where: str = "", dynamics=None
) -> np.ndarray:
    """Evaluate ``text`` (an expression of the states) on ``trace`` ``(time, state, ...)``.

    Returns an array ``(time, ...)``. Unknown names raise :class:`SpecError`. For a model with
    modes (``dynamics`` given, ``states`` its scalar form), ``text`` is written in the model's
    names and must give one value per node, e.g. ``mode_sum(xi)``.

    Examples
    --------
    >>> tr = np.arange(6.0).reshape(3, 2, 1)
    >>> evaluate_expression("y1 - 2*y2", tr, ["y1", "y2"])[:, 0].tolist()
    [-2.0, -4.0, -6.0]
    """
    import sympy

    from brainspec.backends.numpy import namespace
    from brainspec.lower.kernel import KernelPrinter
    from brainspec.symbolic.parse import parse_expression

    states = list(states)
    if dynamics is not None and dynamics.number_of_modes > 1:
        expr = _mode_free(text, dynamics, where)
    else:
        expr = parse_expression(text, known=set(states), where=where)
    printer = KernelPrinter()
    scope = namespace()
    for i, name in enumerate(states):
        scope[printer.doprint(sympy.Symbol(name))] = trace[:, i]
    value = eval(printer.doprint(expr), scope)  # code printed from a parsed, checked expression
    return np.broadcast_to(np.asarray(value, dtype=float), trace[:, 0].shape).copy()


def _mode_free(text: str, dynamics, where: str):
    """``text`` in a model's names, expanded to its scalar form; it must not vary by mode."""
    from brainspec.symbolic.modes import MODE_FUNCTIONS, mode_expressions
    from brainspec.symbolic.parse import parse_expression

    known = set(dynamics.state_variables)
    expr = parse_expression(text, known=known, functions=MODE_FUNCTIONS, where=where)
    per_mode = mode_expressions(dynamics, expr, where)
    if any(e != per_mode[0] for e in per_mode):
        first = next(iter(dynamics.state_variables))
        raise SpecError(
            f"{where}: '{text}' has one value per mode, but the signal needs one per node",
            hint=f"sum or weight the modes, e.g. mode_sum({first})",
        )
    return per_mode[0]


def _values(param) -> Any:
    value = param.value
    return np.asarray(value, dtype=float)[:, None] if isinstance(value, list) else float(value)


def _order(observations: dict) -> list[str]:
    """Names in dependency order: every FC after its source."""
    names = list(observations)
    first = [n for n in names if observations[n].kind != "functional_connectivity"]
    for name in names:
        obs = observations[name]
        if obs.kind != "functional_connectivity":
            continue
        if obs.source is not None:
            if obs.source not in observations:
                others = [n for n in names if n != name]
                raise SpecError(
                    f"observation '{name}': unknown source '{obs.source}'"
                    f"{did_you_mean(obs.source, others)}",
                    hint=f"source names another observation ({', '.join(others) or 'none'})",
                )
            if observations[obs.source].kind == "functional_connectivity":
                raise SpecError(
                    f"observation '{name}': source '{obs.source}' is itself a "
                    "functional connectivity; name a time series"
                )
    return first + [n for n in names if n not in first]


def observe(experiment, trace: np.ndarray, times: np.ndarray, dt: float, *, states=None):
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
        ``name -> ObservationResult``, in the experiment's order.
    """
    experiment.complete()
    trace = np.asarray(trace, dtype=float)
    if trace.ndim == 3:
        trace = trace[..., None]
    if trace.ndim != 4:
        raise SpecError(f"observe needs a (time, state, node[, batch]) trace, not {trace.shape}")
    times = np.asarray(times, dtype=float)
    if states is None:
        from brainspec.lower.program import program_of

        states = program_of(experiment).states
    states = list(states)
    if trace.shape[1] != len(states):
        raise SpecError(f"the trace has {trace.shape[1]} states but the model has {len(states)}")
    d = experiment.dynamics
    sv = d.state_variables
    base = {s: element(s)[0] for s in states}  # a model with modes: xi[0] -> xi
    interest = [s for s in states if base[s] in sv and sv[base[s]].variable_of_interest]
    interest = interest or states
    labels = list(experiment.network.labels)
    if len(labels) != trace.shape[2]:
        labels = [str(i) for i in range(trace.shape[2])]
    scale = experiment.integration.time_scale
    if scale not in _TIME_IN_SECONDS:
        raise SpecError(f"observations need time_scale 'ms' or 's', not '{scale}'")
    observations = experiment.observations
    bolds = [n for n, o in observations.items() if o.kind == "bold"]
    ctx = _Context(trace, times, dt, states, interest, labels, scale, d)
    done: dict[str, ObservationResult] = {}
    for name in _order(observations):
        obs = observations[name]
        if obs.kind == "functional_connectivity":
            source = obs.source or (bolds[0] if bolds else None)
            series = done[source].data if source else ctx.series(name, "raw", None, interest)
            data = _fc(name, obs, series, source)
        elif obs.kind == "bold":
            data = ctx.bold(name, obs)
        else:
            data = ctx.series(name, obs.kind, obs.period, obs.variables or interest)
        done[name] = ObservationResult(name, obs.kind, data)
    return {name: done[name] for name in observations}


def _fc(name, obs, series, source) -> xr.DataArray:
    params = dict(obs.parameters)
    discard = params.pop("discard", None)
    if params:
        unknown = next(iter(params))
        raise SpecError(
            f"observation '{name}': unknown parameter '{unknown}'"
            f"{did_you_mean(unknown, ['discard'])}",
            hint="a functional connectivity takes only 'discard' (time to drop at the start)",
        )
    data = functional_connectivity(series, discard=0.0 if discard is None else discard.value)
    data.attrs.update(kind="functional_connectivity", source=source or "raw")
    data.name = name
    return data


@dataclass
class _Context:
    trace: np.ndarray
    times: np.ndarray
    dt: float
    states: list
    interest: list
    labels: list
    scale: str
    dynamics: Any = None

    def _label(self, name, values, dims, times, attrs) -> xr.DataArray:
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

    def series(self, name, kind, period, variables) -> xr.DataArray:
        expanded = []
        for var in variables:  # a state of a model with modes: all its modes (xi[0], xi[1] ...)
            modes = [s for s in self.states if element(s)[0] == var and s != var]
            expanded += modes if var not in self.states and modes else [var]
        variables = expanded
        index = []
        for var in variables:
            if var not in self.states:
                raise SpecError(
                    f"observation '{name}': unknown variable '{var}'"
                    f"{did_you_mean(var, self.states)}",
                    hint=f"the state variables are {', '.join(self.states)}",
                )
            index.append(self.states.index(var))
        picked = self.trace[:, index]
        if kind == "raw":
            times, values = raw(picked, self.times)
        elif kind == "subsample":
            times, values = subsample(picked, self.times, period, self.dt)
        else:
            times, values = temporal_average(picked, self.times, period, self.dt)
        attrs = {"kind": kind, "period": -1.0 if period is None else float(period)}
        if len(variables) == 1:
            attrs["variable"] = variables[0]
            return self._label(name, values[:, 0], ["time", "node"], times, attrs)
        array = self._label(name, values, ["time", "variable", "node"], times, attrs)
        return array.assign_coords(variable=list(variables))

    def bold(self, name, obs) -> xr.DataArray:
        text = obs.expression or self.interest[0]
        d = self.dynamics
        if d is not None and d.number_of_modes > 1 and not obs.expression:
            text = f"mode_sum({element(self.interest[0])[0]})"  # one drive per node
        z = evaluate_expression(
            text, self.trace, self.states, where=f"observation '{name}'", dynamics=d
        )
        params = {key: _values(p) for key, p in obs.parameters.items()}
        to_ms = _TIME_IN_SECONDS[self.scale] * 1e3
        try:
            times, values = bold_signal(
                z, self.dt * to_ms, obs.period * to_ms, times=self.times * to_ms, **params
            )
        except SpecError as err:
            raise SpecError(f"observation '{name}': {err.message}", hint=err.hint) from None
        attrs = {
            "kind": "bold",
            "period": float(obs.period),
            "expression": text,
            "units": "" if "V0" in params else "%",
            "parameters": json.dumps({k: np.asarray(v).tolist() for k, v in params.items()}),
        }
        return self._label(name, values, ["time", "node"], times / to_ms, attrs)
