"""Results: labelled xarray data with units and provenance, plots, saving and loading.

``result.integration.data`` is an :class:`xarray.DataArray` with dims ``(time, variable)`` for one
node, ``(time, variable, node)`` for several; its attrs carry the brainspec version, backend,
method, dt, seed, a hash of the specification and the units of each variable (as JSON).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> d = Dynamics(state_variables={"x": {"equation": "-x/tau", "initial_value": 1.0, "unit": "m"}},
...              parameters={"tau": {"value": 1.0, "unit": "s"}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.5, 1.0
>>> res = exp.run("numpy")
>>> res.integration.data.dims, res.integration.data.attrs["backend"]
(('time', 'variable'), 'numpy')
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from brainspec._version import __version__
from brainspec.schema.base import behaviour, data_of
from brainspec.symbolic.modes import element

__all__ = [
    "EXPERIMENT_HASH",
    "ExperimentResult",
    "ExplorationResult",
    "IntegrationResult",
    "OptimizationResult",
    "load_result",
    "spec_hash",
]


#: the attribute of a saved result that holds the :func:`spec_hash` of its ``experiment_yaml``
EXPERIMENT_HASH = "experiment_hash"


def spec_hash(experiment) -> str:
    """A short hash of the experiment's specification (identifies what produced a result)."""
    text = json.dumps(data_of(experiment), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _member_coords(members) -> dict[str, Any]:
    """The coordinates of an exploration's member dims (pandas Indexes: see
    _time_coordinate); a zip exploration's axes are coordinates of its one ``member`` dim."""
    coords: dict[str, Any] = {}
    for name, values in members.coords.items():
        if (name in members.dims and name != "member") or members.dims[0] != "member":
            coords[name] = pd.Index(list(values), name=name)
        else:  # the member dim of a zip, and its axes along it
            coords[name] = ("member", pd.Index(list(values)))
    return coords


def _label_states(experiment, plan, values: np.ndarray, leading: list[str]):
    """Dims and coordinates of ``values`` ``(*leading, n_states, n_nodes)``: the states become
    ``variable`` (and ``mode`` for a model with modes, last), a single node loses its dim.
    ``n_states`` are the plan's recorded states (``plan.recorded``). ``values`` comes back as
    a view, not a copy.

    Returns ``(values, dims, coords, variable names)``.
    """
    states = list(plan.kernel.program.states)
    recorded = getattr(plan, "recorded", None)
    if recorded is not None:
        states = [states[i] for i in recorded]
    modes = experiment.dynamics.number_of_modes
    dims = [*leading, "variable", "node"]
    coords: dict[str, Any] = {}
    if modes > 1:  # the scalar form is mode-major: xi[0], xi[1], ..., eta[0], ...
        states = list(dict.fromkeys(element(s)[0] for s in states))
        *lead, _, n_nodes = values.shape
        values = values.reshape(*lead, len(states), modes, n_nodes).swapaxes(-1, -2)
        dims.append("mode")
        coords["mode"] = pd.Index(range(modes), name="mode")
    coords["variable"] = pd.Index(states, name="variable")
    if values.shape[len(leading) + 1] == 1:
        values = values[(slice(None),) * (len(leading) + 1) + (0,)]  # a view (take copies)
        dims.remove("node")
    else:
        labels = [n.label or str(n.id) for n in experiment.network.nodes]
        coords["node"] = pd.Index(labels, name="node")
    return values, tuple(dims), coords, states


def _time_coordinate(times: np.ndarray, units: str) -> xr.IndexVariable:
    """The ``time`` coordinate. Given as a pandas Index, so that xarray does not import every
    duck-array library it knows (pint, sparse, cupy) to check the values on a first run."""
    return xr.IndexVariable("time", pd.Index(times, name="time"), attrs={"units": units})


@dataclass
class IntegrationResult:
    """The main time integration: ``.data`` (DataArray) and ``.plot()``."""

    data: xr.DataArray

    @classmethod
    def from_trace(cls, experiment, plan, trace: np.ndarray, *, backend: str) -> IntegrationResult:
        """Label a backend's ``(n_records, n_states, n_nodes, 1)`` trace."""
        d = experiment.dynamics
        time = _time_coordinate(plan.times(), plan.time_scale)
        values, dims, coords, states = _label_states(experiment, plan, trace[..., 0], ["time"])
        coords["time"] = time
        noise = experiment.integration.noise
        attrs = {
            "brainspec_version": __version__,
            "backend": backend,
            "method": plan.kernel.method,
            "dt": plan.dt,
            "seed": -1 if plan.seed is None else int(plan.seed),
            "noise": plan.kernel.noise if noise is not None else "none",
            "spec_hash": spec_hash(experiment),
            "model": d.name,
            "units": json.dumps({s: d.state_variables[s].unit for s in states}),
        }
        if getattr(plan, "random_start", None) is not None:  # the drawn state at t = 0
            x0 = plan.x0 if plan.recorded is None else plan.x0[list(plan.recorded)]
            start, *_ = _label_states(experiment, plan, x0[None, ..., 0], ["time"])
            attrs["initial_state"] = json.dumps(np.asarray(start[0]).tolist())
        return cls(xr.DataArray(values, dims=dims, coords=coords, attrs=attrs, name=d.name))

    @property
    def initial_state(self) -> xr.DataArray | None:
        """The state the run started from at t = 0 when it was drawn
        (``integration.initial_conditions: random``), labelled like one row of :attr:`data`;
        None when the run started from the initial values. Kept in saved files (an attribute).

        >>> from brainspec import Dynamics, SimulationExperiment
        >>> d = Dynamics(state_variables={"x": {"equation": "-x", "domain": {"lo": 0, "hi": 1}}})
        >>> exp = SimulationExperiment(dynamics=d)
        >>> exp.integration.step_size, exp.integration.duration = 0.5, 1.0
        >>> exp.integration.initial_conditions, exp.integration.seed = "random", 1
        >>> start = exp.run("numpy").integration.initial_state
        >>> start.dims, bool(0 <= float(start.sel(variable="x")) <= 1)
        (('variable',), True)
        """
        text = self.data.attrs.get("initial_state")
        if text is None:
            return None
        row = self.data.isel(time=0, drop=True)
        return xr.DataArray(
            np.asarray(json.loads(text), dtype=float), dims=row.dims, coords=row.coords,
            name="initial_state",
        )  # fmt: skip

    @property
    def units(self) -> dict[str, str | None]:
        """The unit of each variable."""
        return json.loads(self.data.attrs.get("units", "{}"))

    def plot(self, **kwargs):
        """One panel per variable against time, labelled with names and units; returns the Figure
        (:func:`brainspec.plot.timeseries.plot_integration`)."""
        return behaviour("IntegrationResult.plot")(self, **kwargs)


@dataclass
class ExplorationResult:
    """One exploration's result: ``.data`` with one dimension per axis, and ``.failures``.

    ``data`` has dims ``(*axes, time, variable[, node])`` when traces are kept and
    ``(*axes, reduction, variable[, node])`` for reductions; a zip exploration has one ``member``
    dimension with the axes as coordinates. ``failures`` lists ``{"member", "reason"}`` dicts.
    """

    name: str
    data: xr.DataArray
    failures: list[dict] = field(default_factory=list)
    observations: dict[str, xr.DataArray] = field(default_factory=dict)
    observation_failures: dict[str, str] = field(default_factory=dict)

    @classmethod
    def assemble(
        cls, experiment, exploration, members, data, failures, plan, seed=None
    ) -> ExplorationResult:
        """Label the members' kept data ``(n_members, rows, states, nodes)``; ``plan`` is the
        :class:`~brainspec.lower.plan.RunPlan` of one member (its states and recorded times),
        ``seed`` the noise seed the members drew with."""
        data = data.reshape(*members.shape, *data.shape[1:])
        coords = _member_coords(members)
        if not exploration.keeps_trace:
            inner, inner_coord = (
                "reduction",
                pd.Index(list(exploration.reductions), name="reduction"),
            )
        else:
            inner = "time"
            times = plan.times()[exploration.subsample - 1 :: exploration.subsample]
            inner_coord = _time_coordinate(times, plan.time_scale)
        data, dims, labels, states = _label_states(experiment, plan, data, [*members.dims, inner])
        coords |= labels
        coords[inner] = inner_coord
        d = experiment.dynamics
        attrs = {
            "brainspec_version": __version__,
            "exploration": exploration.name,
            "mode": exploration.mode,
            "keep": json.dumps(exploration.keep),
            "noise": exploration.noise,
            "seed": -1 if seed is None else int(seed),
            "failed_members": len(failures),
            "spec_hash": spec_hash(experiment),
            "units": json.dumps({s: d.state_variables[s].unit for s in states}),
        }
        array = xr.DataArray(data, dims=dims, coords=coords, attrs=attrs, name=exploration.name)
        return cls(exploration.name, array, list(failures))

    @property
    def units(self) -> dict[str, str | None]:
        """The unit of each variable."""
        return json.loads(self.data.attrs.get("units", "{}"))

    def add_observations(self, members, arrays: dict, failures: dict) -> None:
        """Hold the members' observations (``name -> DataArray`` with the members on a last
        ``batch`` dim) with the exploration's axes as their first dims, and ``name ->
        reason`` for those that could not be computed."""
        coords = _member_coords(members)
        for name, array in arrays.items():
            inner = [d for d in array.dims if d != "batch"]
            values = array.transpose("batch", *inner).values
            values = values.reshape(*members.shape, *values.shape[1:])
            inner_coords = {k: v for k, v in array.coords.items() if "batch" not in v.dims}
            labelled = xr.DataArray(
                values, dims=[*members.dims, *inner], coords={**coords, **inner_coords},
                attrs={**array.attrs, "exploration": self.name}, name=name,
            )  # fmt: skip
            self.observations[name] = labelled
        self.observation_failures.update(failures)

    def plot(self, overlay: bool = False, **kwargs):
        """Every member on shared axes (``overlay=True``), a grid, or a heatmap of a reduction
        (:func:`brainspec.plot.exploration.plot_exploration`)."""
        return behaviour("ExplorationResult.plot")(self, overlay=overlay, **kwargs)


@dataclass
class OptimizationResult:
    """One optimisation's result: the ``best`` values found, their ``loss``, the ``history``.

    ``history`` is an :class:`xarray.Dataset` over ``step`` (one per generation): ``loss`` (the
    generation's best), ``best_loss`` (the best so far), ``target_loss`` (``step, target``: of
    the generation's best member), ``population_loss`` (``step, member``), ``mean`` (``step,
    parameter``: the search distribution's mean, in the parameters' own values), ``sigma``
    (its step size in the search space) and ``wall_time`` (seconds since the start).
    ``targets`` holds the data each target was compared with, ``best_experiment`` the
    experiment with the best values (without its optimisations) and ``best_result`` its
    :class:`ExperimentResult`, with the observations (filled when the experiment runs it).
    """

    name: str
    best: dict[str, float]
    loss: float
    history: xr.Dataset
    targets: dict[str, np.ndarray] = field(default_factory=dict)
    best_experiment: Any = None
    best_result: Any = None

    def plot(self, **kwargs):
        """The loss curve, and each target's data beside the best fit's observation
        (:func:`brainspec.plot.optimization.plot_optimization`)."""
        return behaviour("OptimizationResult.plot")(self, **kwargs)


@dataclass
class ExperimentResult:
    """Everything an experiment run produced: ``.integration``, ``.observations``, ``.explorations``
    (``.continuations``, ``.optimizations``).

    ``observation_failures`` names each observation that could not be computed, with the
    reason and what to change; the integration and the other observations are still here.
    """

    experiment: Any
    integration: IntegrationResult
    explorations: dict[str, Any] = field(default_factory=dict)
    observations: dict[str, Any] = field(default_factory=dict)
    continuations: dict[str, Any] = field(default_factory=dict)
    observation_failures: dict[str, str] = field(default_factory=dict)
    optimizations: dict[str, Any] = field(default_factory=dict)

    def save(self, path: str | Path) -> Path:
        """Write the whole result to NetCDF (or Zarr, for a ``.zarr`` path): the integration,
        every observation, exploration (with its members' observations and failures) and
        continuation, with the experiment's YAML inside (``attrs``, holding the noise seed the
        run drew when it set none) and the :func:`spec_hash` of that YAML's experiment, which
        :func:`load_result` checks to notice a specification edited after the run. The layout
        of the file: :mod:`brainspec.archive`.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> from brainspec import Dynamics, SimulationExperiment
        >>> d = Dynamics(state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
        >>> exp = SimulationExperiment(dynamics=d)
        >>> exp.integration.step_size, exp.integration.duration = 0.5, 1.0
        >>> path = exp.run("numpy").save(pathlib.Path(tempfile.mkdtemp()) / "r.nc")
        >>> float(load_result(path).integration.data[-1, 0]) == float(exp.run("numpy").integration.data[-1, 0])
        True
        """
        return behaviour("ExperimentResult.save")(self, path)


def load_result(path: str | Path) -> ExperimentResult:
    """Read a result written by :meth:`ExperimentResult.save`; ``.experiment`` can be re-run.

    Every part of the result comes back (:mod:`brainspec.archive`); files that hold only the
    integration, as earlier versions wrote them, are read too.

    Raises
    ------
    SpecError
        When the file is missing, damaged or not a brainspec result, when the specification
        inside is invalid, or when it was edited after the save (its :func:`spec_hash` is no
        longer the one recorded then; a check against edits, not a signature).
    """
    return behaviour("load_result")(path)
