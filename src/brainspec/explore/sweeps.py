"""The members of a sweep: which values each member takes, and how members form dimensions.

A ``product`` exploration has one dimension per axis, named after what the axis varies (``m``,
``k``, ``x``...); a ``zip`` exploration has one ``member`` dimension with the axes as coordinates.
``replicates`` above 1 adds a last ``replicate`` dimension: the same values again with other
noise (see ``Exploration.replicates``). Members are numbered in C order over the dimensions.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Exploration, ExplorationAxis
>>> d = Dynamics(state_variables={"x": {"equation": "v"}, "v": {"equation": "-(k/m)*x"}},
...              parameters={"k": {"value": 1.0}, "m": {"value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> e = Exploration(space=[ExplorationAxis(parameter="m", explored_values=[1, 2]),
...                        ExplorationAxis(state_variable="x", explored_values=[0, 1, 2])])
>>> members = members_of(exp, e)
>>> members.dims, members.shape, members.values["m"].tolist()
(('m', 'x'), (2, 3), [1.0, 1.0, 1.0, 2.0, 2.0, 2.0])
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from brainspec.budget import check_memory
from brainspec.errors import SpecError, did_you_mean
from brainspec.symbolic.modes import element, per_mode

__all__ = ["RESERVED_DIMS", "Members", "members_of"]

#: dimension names a sweep axis may not take
RESERVED_DIMS = frozenset({"time", "variable", "node", "mode", "member", "reduction", "replicate"})

#: bytes per value of an axis: the list of its values, their array and their coordinate tuple
AXIS_VALUE_BYTES = 80


@dataclass(frozen=True)
class Members:
    """The members of one exploration (see the module docstring).

    Attributes
    ----------
    dims, shape
        The sweep's dimensions and their sizes (``("member",)`` for zip).
    values
        ``target -> (n_members,)`` value of each member, for every axis.
    kinds
        ``target -> "parameter" | "state_variable" | "integration"``.
    coords
        Coordinates for xarray: a value list per dimension (and per axis along ``member``).
    """

    dims: tuple[str, ...]
    shape: tuple[int, ...]
    values: dict[str, np.ndarray]
    kinds: dict[str, str]
    coords: dict[str, tuple]

    @property
    def size(self) -> int:
        """The number of members."""
        return int(np.prod(self.shape))

    def replicates(self, index) -> np.ndarray:
        """The replicate (0, 1, ...) of the members at ``index``: 0 without replicates."""
        if "replicate" not in self.values:
            return np.zeros(len(np.arange(self.size)[index]), dtype=np.int64)
        return self.values["replicate"][index].astype(np.int64)

    def step_sizes(self, index) -> np.ndarray | None:
        """The integration step of the members at ``index``, or None when no axis sweeps it."""
        if self.kinds.get("step_size") != "integration":
            return None
        return self.values["step_size"][index]

    def parameter_values(self, index) -> dict[str, np.ndarray]:
        """Swept parameter values of the members at ``index`` (a slice or index array)."""
        return {t: v[index] for t, v in self.values.items() if self.kinds[t] == "parameter"}

    def initial_states(self, dynamics, index) -> np.ndarray | None:
        """``(members, n_states)`` initial states at ``index``, or None when none is swept."""
        swept = [t for t in self.values if self.kinds[t] == "state_variable"]
        if not swept:
            return None
        names = per_mode(dynamics.state_variables, dynamics.number_of_modes)
        bases = [element(s)[0] for s in names]
        values = [dynamics.state_variables[s].initial_value for s in bases]
        if any(isinstance(v, list) for v in values):
            raise SpecError(
                "an exploration sweeps an initial value, but some state variables have one "
                "initial value per node",
                hint="give every state variable a single initial_value to sweep initial values",
            )
        base = np.array(values, dtype=float)
        out = np.tile(base, (len(np.arange(self.size)[index]), 1))
        for target in swept:  # every mode of the state starts from the swept value
            columns = [k for k, s in enumerate(bases) if s == target]
            out[:, columns] = self.values[target][index][:, None]
        return out


def _check_size(exploration) -> None:
    """Refuse a sweep whose values would not fit the memory budget, before any is made: each
    axis's values (:data:`AXIS_VALUE_BYTES` each) and, for a product, one float64 per axis per
    member (the grids of :func:`members_of`)."""
    sizes = [axis.size for axis in exploration.axes]
    if exploration.mode == "zip":
        n_members = max(sizes)
        shape = f"{n_members} members, zipped"
    else:
        n_members = math.prod(sizes)
        axes = " x ".join(f"{n} {a.target}" for n, a in zip(sizes, exploration.axes, strict=True))
        shape = f"{axes} = {n_members} members" if len(sizes) > 1 else f"{n_members} members"
    nbytes = sum(sizes) * AXIS_VALUE_BYTES
    if exploration.mode == "product":
        nbytes += n_members * len(sizes) * 8
    check_memory(
        nbytes,
        f"the values of exploration '{exploration.name}' ({shape})",
        fix="fewer values per axis (a smaller n or a larger step of a domain), axes zipped "
        "(mode: zip) rather than multiplied, several smaller explorations",
    )


def members_of(experiment, exploration) -> Members:
    """Resolve an exploration's axes against the experiment and enumerate its members."""
    from brainspec.engine.run import sweepable_parameters

    d = experiment.dynamics
    params, states = sweepable_parameters(experiment), list(d.state_variables)
    _check_size(exploration)
    kinds: dict[str, str] = {}
    axis_values = []
    for axis in exploration.axes:
        target = axis.target
        if axis.parameter is not None and target not in params and target in d.parameters:
            raise SpecError(
                f"exploration '{exploration.name}': parameter '{target}' has one value per mode "
                "(or a matrix of them); an axis varies one number",
                hint="sweep a scalar parameter it is derived from, or the modes' shared ones: "
                + ", ".join(p for p in params if p in d.parameters),
            )
        if axis.parameter is not None and target not in params:
            raise SpecError(
                f"exploration '{exploration.name}': unknown parameter '{target}'"
                f"{did_you_mean(target, params)}",
                hint="an axis sweeps a model parameter, coupling.<name> or stimulus.<name>.<p>: "
                + ", ".join(params),
            )
        if axis.state_variable is not None and target not in states:
            raise SpecError(
                f"exploration '{exploration.name}': unknown state variable '{target}'"
                f"{did_you_mean(target, states)}",
                hint="an axis sweeps the initial value of one of: " + ", ".join(states),
            )
        if axis.integration is not None:
            if exploration.keeps_trace:
                raise SpecError(
                    f"exploration '{exploration.name}': sweeping the integration step gives "
                    "members different time grids",
                    hint="keep reductions (e.g. keep: [final, mean]) instead of the trace",
                )
            if any(v <= 0 for v in axis.values()):
                raise SpecError(f"exploration '{exploration.name}': step sizes must be positive")
        if target in kinds:
            raise SpecError(f"exploration '{exploration.name}': '{target}' is swept twice")
        if target in RESERVED_DIMS:
            raise SpecError(
                f"exploration '{exploration.name}': '{target}' cannot name a dimension",
                hint="rename the parameter",
            )
        kinds[target] = (
            "parameter"
            if axis.parameter is not None
            else ("state_variable" if axis.state_variable is not None else "integration")
        )
        if axis.per_node:
            _check_per_node(experiment, exploration, axis)
        axis_values.append(np.asarray(axis.values(), dtype=float))
    targets = list(kinds)
    if exploration.mode == "zip":
        lengths = {len(v) for v in axis_values}
        if len(lengths) != 1:
            sizes = ", ".join(f"{t}: {len(v)}" for t, v in zip(targets, axis_values, strict=True))
            raise SpecError(
                f"exploration '{exploration.name}': zip needs axes of equal length ({sizes})",
                hint="give every axis the same number of values, or use mode: product",
            )
        values = dict(zip(targets, axis_values, strict=True))
        coords = {"member": tuple(range(lengths.pop()))}
        coords.update({t: tuple(v) for t, v in values.items() if v.ndim == 1})
        zipped = Members(("member",), (len(axis_values[0]),), values, kinds, coords)
        return _replicated(zipped, exploration.replicates)
    grids = np.meshgrid(*axis_values, indexing="ij")
    values = {t: g.ravel() for t, g in zip(targets, grids, strict=True)}
    coords = {t: tuple(v) for t, v in zip(targets, axis_values, strict=True)}
    members = Members(tuple(targets), tuple(len(v) for v in axis_values), values, kinds, coords)
    return _replicated(members, exploration.replicates)


def _check_per_node(experiment, exploration, axis) -> None:
    """An axis with a value per node: a model parameter, a zip's axis, one value per node."""
    name, n_nodes = axis.target, experiment.network.number_of_nodes
    if name not in experiment.dynamics.parameters:
        raise SpecError(
            f"exploration '{exploration.name}': '{name}' has values per node, but only a model "
            "parameter takes one value per node",
            hint="give coupling, stimulus and speed axes one number per member",
        )
    if exploration.mode != "zip":
        raise SpecError(
            f"exploration '{exploration.name}': the axis '{name}' has values per node, which "
            "a product cannot grid",
            hint="use mode: zip (each member's list of node values is one point)",
        )
    if len(axis.explored_values[0]) != n_nodes:
        raise SpecError(
            f"exploration '{exploration.name}': '{name}' has {len(axis.explored_values[0])} "
            f"values per member but the network has {n_nodes} nodes",
            hint="give one value per node",
        )


def _replicated(members: Members, replicates: int) -> Members:
    """``members`` with a last ``replicate`` dimension of ``replicates`` (none for 1)."""
    if replicates == 1:
        return members
    values = {t: np.repeat(v, replicates, axis=0) for t, v in members.values.items()}
    values["replicate"] = np.tile(np.arange(replicates, dtype=float), members.size)
    coords = {**members.coords, "replicate": tuple(range(replicates))}
    if members.dims == ("member",):  # a zip's axes stay coordinates of its member dim
        coords = {"member": members.coords["member"], "replicate": coords["replicate"]}
        coords |= {t: members.coords[t] for t in members.values if t in members.coords}
    kinds = {**members.kinds, "replicate": "replicate"}
    return Members((*members.dims, "replicate"), (*members.shape, replicates), values, kinds,
                   coords)  # fmt: skip
