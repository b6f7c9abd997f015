"""A specification written in TVB-O's YAML dialect, so a file can go back to TVB-O's users.

The inverse of :mod:`brainspec.io.tvbo`: expressions in sympy's spelling (``Piecewise``,
``Abs``, ``mode_dot``), a function's ``arguments`` as a mapping, each equation with its ``lhs``
and ``latex: false``, and the fields kept from a TVB-O file (``extensions``) written back at their
places. ``render("tvbo")`` then ``from_yaml`` gives the same specification.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(name="Rect", iri="tvbo:Rect",
...              state_variables={"x": {"equation": "where(x > 0, -x, 1)"}})
>>> print(to_tvbo(d))
name: Rect
iri: tvbo:Rect
state_variables:
  x:
    equation:
      lhs: Derivative(x, t)
      rhs: Piecewise((-x, x > 0), (1, True))
      latex: false
    coupling_variable: false
    initial_value: 0.0
<BLANKLINE>
>>> Dynamics.from_yaml(to_tvbo(d)).state_variables["x"].equation.rhs
'piecewise(x > 0, -x, 1)'
"""

from __future__ import annotations

import warnings
from typing import Any

from brainspec.io.tvbo_expressions import to_tvbo as expression_to_tvbo
from brainspec.schema.dynamics import NAMED_FIELDS

__all__ = ["coupling_tvbo_data", "dynamics_tvbo_data", "experiment_tvbo_data", "to_tvbo"]

#: brainspec's defaults that TVB-O's files leave out
_DEFAULTS = {
    None: {"number_of_modes": 1, "autonomous": True},
    "state_variables": {
        "record": True,
        "variable_of_interest": True,
        "equation_type": "differential",
        "equation_order": 1,
    },
    "derived_variables": {"record": False},
}


def _put(data: dict, path: str, value: Any) -> None:
    """Set a kept field back at its dotted path."""
    keys = path.split(".")
    node = data
    for key in keys[:-1]:
        node = node.setdefault(key, {})
        if not isinstance(node, dict):
            return
    node[keys[-1]] = value


def dynamics_tvbo_data(d) -> dict[str, Any]:
    """The plain data of a model in TVB-O's dialect."""
    data = d.to_data()
    extensions = data.pop("extensions", {})
    for key, default in _DEFAULTS[None].items():
        if data.get(key) == default:
            del data[key]
    for section in NAMED_FIELDS:
        for name, entry in data.get(section, {}).items():
            entry.pop("name", None)
            for key, default in _DEFAULTS.get(section, {}).items():
                if entry.get(key) == default:
                    del entry[key]
            equation = entry.get("equation")
            if isinstance(equation, dict):
                equation["rhs"] = expression_to_tvbo(equation["rhs"])
            if section == "functions":
                entry["arguments"] = {a: {} for a in entry.get("arguments", [])}
            data[section][name] = entry
    for section in ("coupling_inputs",):
        for name in list(data.get(section, {})):
            if not data[section][name]:
                data[section][name] = {}
    for path, value in extensions.items():
        _put(data, path, value)
    first = [k for k in ("name", "iri", "label", "model_type") if k in data]
    return {k: data[k] for k in [*first, *(k for k in data if k not in first)]}


def coupling_tvbo_data(c) -> dict[str, Any]:
    """The plain data of a coupling in TVB-O's dialect (expressions as ``{rhs: ...}``)."""
    data = c.to_data()
    extensions = data.pop("extensions", {})
    for key in ("pre_expression", "post_expression"):
        if key in data:
            data[key] = {"rhs": expression_to_tvbo(data[key])}
    for entry in data.get("parameters", {}).values():
        entry.pop("name", None)
    for path, value in extensions.items():
        _put(data, path, value)
    return data


_INTEGRATION = (
    "method", "step_size", "duration", "transient_time", "noise", "abs_tol", "rel_tol",
    "time_scale", "delayed", "seed", "initial_conditions",
)  # fmt: skip


def experiment_tvbo_data(exp) -> dict[str, Any]:
    """The plain data of an experiment in TVB-O's dialect: the model, the coupling nested in
    the network, continuations with ``free_parameters`` as a list, kept sections in place.
    A network with ``delays: interpolate`` is written so, with a warning: TVB rounds delays."""
    if exp.network.delays != "round":
        warnings.warn(
            f"network.delays is '{exp.network.delays}': TVB-O's simulations on TVB round every "
            f"delay to whole steps (the file keeps delays: {exp.network.delays} for brainspec)",
            UserWarning,
            stacklevel=2,
        )
    data = exp.to_data()
    extensions = data.pop("extensions", {})
    data.pop("model", None)
    data["dynamics"] = dynamics_tvbo_data(exp.dynamics)
    data["integration"] = {k: v for k, v in data["integration"].items() if k in _INTEGRATION}
    if exp.coupling is not None:
        data.pop("coupling", None)
        network = data.setdefault("network", {})
        network["coupling"] = {exp.coupling.name or "coupling": coupling_tvbo_data(exp.coupling)}
    for continuation in data.get("continuations", {}).values():
        free = continuation.get("free_parameters", {})
        continuation["free_parameters"] = [{"name": n, "domain": r} for n, r in free.items()]
    for path, value in extensions.items():
        _put(data, path, value)
    return data


def to_tvbo(spec) -> str:
    """The YAML text of a Dynamics, a Coupling or a SimulationExperiment in TVB-O's dialect."""
    from brainspec.render.yaml import dump_yaml
    from brainspec.schema import Coupling, Dynamics

    if isinstance(spec, Dynamics):
        return dump_yaml(dynamics_tvbo_data(spec))
    if isinstance(spec, Coupling):
        return dump_yaml(coupling_tvbo_data(spec))
    return dump_yaml(experiment_tvbo_data(spec))
