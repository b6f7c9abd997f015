"""TVB's models as brainspec specifications, and back (couplings and connectivities:
:mod:`brainspec.interop.tvb_network`; a whole simulator: :mod:`brainspec.interop.tvb_simulator`).

The Virtual Brain (tvb-library) holds a model as an object whose parameters are numpy arrays.
brainspec's database holds TVB's models under TVB's class names with TVB's parameter names
(``tests/models/test_tvb_agreement.py`` compares them with TVB's code), so a TVB model
converts by name, with its values (:func:`dynamics_from_tvb`): the database model of the
class's name, with the instance's parameters (an array of one value is a number, one value per
node a per-node list; the Zerlaut models' ``P_e``, ``P_i`` arrays are the database's numbered
``P_e0`` ...), its ``variables_of_interest`` (the state variables among them; expressions
among TVB's defaults, such as the Epileptor's ``x2 - x1``, are left to observations), its
coupling variables (``cvar``), its ``state_variable_range`` as each state's ``domain`` and its
``state_variable_boundaries`` as ``boundaries`` (clamped, as TVB clamps them).

:func:`dynamics_to_tvb` goes the other way and refuses, with a :class:`~brainspec.SpecError`
naming it, what TVB cannot represent: a model with no TVB class, edited equations, boundaries
other than the class's (TVB's ranges and boundaries are ``Final`` class attributes, one dict
shared by every instance). tvb-library is imported only when called.

Examples
--------
>>> from tvb.simulator import models
>>> d = dynamics_from_tvb(models.Generic2dOscillator(a=np.array([-0.5])))
>>> d.name, d.parameters["a"].value
('Generic2dOscillator', -0.5)
>>> dynamics_to_tvb(d).a
array([-0.5])
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from brainspec.errors import SpecError, did_you_mean

__all__ = ["ARRAY_PARAMETERS", "dynamics_from_tvb", "dynamics_to_tvb", "tvb_module"]

#: TVB parameters held in one array that the database writes as numbered scalars
#: (``P_e`` -> ``P_e0`` ... ``P_e9`` in the Zerlaut models)
ARRAY_PARAMETERS = ("P_e", "P_i")
#: TVB model attributes that are not parameters
_NOT_PARAMETERS = {"state_variable_range", "state_variable_boundaries", "variables_of_interest"}
#: fields of a model that a TVB instance carries; every other field is its structure
_VALUE_KEYS = frozenset(
    {"value", "default", "initial_value", "domain", "boundaries", "description", "label",
     "references", "model_type", "variable_of_interest", "record", "coupling_variable", "unit"}
)  # fmt: skip


def tvb_module(name: str):
    """``tvb.simulator.<name>`` (or ``tvb.datatypes.<name>``), imported with TVB's warnings
    silenced; a SpecError when tvb-library is not installed."""
    import importlib

    package = "tvb.datatypes" if name in ("connectivity", "equations") else "tvb.simulator"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return importlib.import_module(f"{package}.{name}")
    except ImportError as err:
        raise SpecError(
            "converting to or from TVB needs tvb-library, which is not installed",
            hint="pip install tvb-library (brainspec's test extra has it)",
        ) from err


def _configured(obj):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        obj.configure()
    return obj


def _number_or_list(value: Any, what: str) -> float | list[float]:
    """A TVB parameter array as a number (one value) or a list (one per node)."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 2 and arr.shape[1] == 1:  # spatialised by a configured simulator
        arr = arr[:, 0]
    if arr.ndim > 1:
        raise SpecError(f"{what} has shape {arr.shape}; brainspec takes one value or one per node")
    if not np.isfinite(arr).all():
        raise SpecError(f"{what} is not finite ({arr.tolist()})")
    return float(arr[0]) if arr.size == 1 else arr.tolist()


def _same(a: Any, b: Any) -> bool:
    a, b = np.asarray(a, dtype=float).ravel(), np.asarray(b, dtype=float).ravel()
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def _tvb_parameters(cls) -> list[str]:
    from tvb.basic.neotraits.api import NArray

    return [
        name
        for name in cls.declarative_attrs
        if name not in _NOT_PARAMETERS and isinstance(getattr(cls, name, None), NArray)
    ]


# -- models ----------------------------------------------------------------------------------
def dynamics_from_tvb(model):
    """The database model of a TVB model instance, with the instance's values.

    Parameters
    ----------
    model
        An instance of a class of ``tvb.simulator.models`` (configured or not).

    Returns
    -------
    Dynamics
        A fresh copy of ``Dynamics.from_db(type(model).__name__)`` with the instance's
        parameters, variables of interest, coupling variables, ranges (``domain``) and
        boundaries.

    Raises
    ------
    SpecError
        A class with no database equivalent, a parameter the database model does not have set
        away from TVB's default, a variable of interest that is an expression of its own, a
        number of modes the database model does not have.

    Examples
    --------
    >>> from tvb.simulator import models
    >>> d = dynamics_from_tvb(models.ReducedWongWang(w=np.array([0.9])))
    >>> d.parameters["w"].value, d.state_variables["S"].boundaries.hi
    (0.9, 1.0)
    >>> dynamics_from_tvb(models.JansenRit(mu=np.array([0.1, 0.2]))).parameters["mu"].value
    [0.1, 0.2]
    """
    from brainspec.models import list_models, load_model

    cls = type(model)
    name = cls.__name__
    if name not in list_models() or not cls.__module__.startswith("tvb."):
        raise SpecError(
            f"TVB model class '{name}' has no equivalent in brainspec's database"
            + did_you_mean(name, list_models()),
            hint="brainspec converts TVB's own model classes (Dynamics.list_db() names them); "
            "write the model as a Dynamics instead",
        )
    d = load_model(name)
    default = cls()
    where = f"TVB model {name}"
    n_modes = int(getattr(model, "number_of_modes", 1))
    if n_modes != d.number_of_modes:
        raise SpecError(
            f"{where} has {n_modes} modes but the database model has {d.number_of_modes}",
            hint="use the model's own number of modes",
        )
    for pname in _tvb_parameters(cls):
        value = getattr(model, pname, None)
        if value is None:
            continue
        if pname in d.parameters:
            d.parameters[pname].value = _number_or_list(value, f"{where}: parameter '{pname}'")
        elif pname in ARRAY_PARAMETERS and f"{pname}0" in d.parameters:
            values = np.asarray(value, dtype=float).ravel()
            for i, v in enumerate(values):
                if f"{pname}{i}" not in d.parameters:
                    raise SpecError(f"{where}: parameter '{pname}' has {values.size} values")
                d.parameters[f"{pname}{i}"].value = float(v)
        elif not _same(value, getattr(default, pname)):
            raise SpecError(
                f"{where}: parameter '{pname}' (set to {np.asarray(value).tolist()}) has no "
                f"equivalent in the database model, which keeps TVB's default",
                hint=f"leave {pname} at its default",
            )
    states = list(d.state_variables)
    voi = [str(v) for v in model.variables_of_interest]
    defaults = {str(v) for v in default.variables_of_interest}
    expressions = [v for v in voi if v not in states and v not in defaults]
    if expressions:
        raise SpecError(
            f"{where}: variables of interest {expressions} are not state variables",
            hint="name state variables, or observe an expression with an Observation",
        )
    if any(v in states for v in voi):
        for s, sv in d.state_variables.items():
            sv.variable_of_interest = s in voi
    cvar = [int(i) for i in np.asarray(model.cvar).ravel()]
    if cvar != sorted(cvar) or any(not 0 <= i < len(states) for i in cvar):
        raise SpecError(f"{where}: coupling variables {cvar} must be state indices in order")
    for i, sv in enumerate(d.state_variables.values()):
        sv.coupling_variable = i in cvar
    _ranges_from_tvb(d, model, where)
    return d


def _ranges_from_tvb(d, model, where: str) -> None:
    from brainspec.schema.parts import Range, StateVariable

    ranges = getattr(model, "state_variable_range", None) or {}
    for s, (lo, hi) in ranges.items():
        if s in d.state_variables:
            old = d.state_variables[s].domain
            keep = {} if old is None else {"enforce": old.enforce}
            d.state_variables[s].domain = Range(lo=float(lo), hi=float(hi), **keep)
    bounds = getattr(model, "state_variable_boundaries", None) or {}
    for s, pair in bounds.items():
        if s not in d.state_variables:
            continue
        lo, hi = _interval(pair)
        if "boundaries" in StateVariable.model_fields:
            d.state_variables[s].boundaries = Range(lo=lo, hi=hi)
        else:  # an older schema: a clamped domain
            d.state_variables[s].domain = Range(lo=lo, hi=hi, enforce="clamp")


def _structure(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _structure(v) for k, v in data.items() if k not in _VALUE_KEYS}
    if isinstance(data, list):
        return [_structure(v) for v in data]
    return data


def dynamics_to_tvb(dynamics, ranges_matter: bool = False):
    """A TVB model instance (configured) for a database model of TVB's, with its values.

    TVB's classes fix ``state_variable_range`` and ``state_variable_boundaries`` (``Final``
    attributes, one dict shared by every instance), so the model's ``boundaries`` must be
    TVB's, and with ``ranges_matter`` (random initial conditions, drawn within them) its
    domains must be TVB's ranges; otherwise the domains (plots, fixed points) do not matter
    to a run and are not compared.

    Raises
    ------
    SpecError
        A model TVB has no class for, equations that differ from the database model of its
        name, a parameter TVB's class does not have set away from the database's value,
        boundaries (or ranges that matter) other than TVB's.

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> d = Dynamics.from_db("Generic2dOscillator")
    >>> d.parameters["a"].value = -0.5
    >>> dynamics_to_tvb(d).a
    array([-0.5])
    >>> dynamics_to_tvb(Dynamics(name="Decay", state_variables={"x": {"equation": "-x"}}))
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: model 'Decay' has no TVB class
      hint: TVB represents its own models, Dynamics.from_db(<TVB class name>)
    """
    from brainspec.models import list_models, load_model

    models = tvb_module("models")
    name = dynamics.name
    cls = getattr(models, name, None)
    if cls is None or name not in list_models() or not isinstance(cls, type):
        raise SpecError(
            f"model '{name}' has no TVB class",
            hint="TVB represents its own models, Dynamics.from_db(<TVB class name>)",
        )
    db = load_model(name)
    if _structure(dynamics.to_data()) != _structure(db.to_data()):
        raise SpecError(
            f"model '{name}': its equations differ from the database model, and TVB's class "
            f"{name} has only the database's",
            hint="TVB represents a database model with other values, not other equations",
        )
    model = cls()
    arrays: dict[str, list[float]] = {}
    for pname, p in dynamics.parameters.items():
        base = pname.rstrip("0123456789")
        if base in ARRAY_PARAMETERS and not hasattr(cls, pname):
            arrays.setdefault(base, []).append(float(p.value))
        elif hasattr(cls, pname) and getattr(model, pname, None) is not None:
            setattr(model, pname, _tvb_array(p.value, getattr(model, pname), name, pname))
        elif p.value != db.parameters[pname].value:
            raise SpecError(
                f"model '{name}': parameter '{pname}' is not a parameter of TVB's {name}",
                hint=f"leave it at {db.parameters[pname].value}",
            )
    for base, values in arrays.items():
        setattr(model, base, np.array(values))
    flags = [s for s, sv in dynamics.state_variables.items() if sv.variable_of_interest]
    if flags != [s for s, sv in db.state_variables.items() if sv.variable_of_interest]:
        model.variables_of_interest = flags
    cvar = [i for i, sv in enumerate(dynamics.state_variables.values()) if sv.coupling_variable]
    model.cvar = np.array(cvar, dtype=np.int32)
    _check_ranges(dynamics, model, ranges_matter)
    return _configured(model)


def _tvb_array(value, current, model: str, pname: str) -> np.ndarray:
    """``value`` as an array of the dtype of TVB's attribute (bool and int parameters too)."""
    ours = np.atleast_1d(np.asarray(value, dtype=float))
    dtype = np.asarray(current).dtype
    theirs = ours.astype(dtype)
    if not np.array_equal(theirs.astype(float), ours):
        raise SpecError(
            f"model '{model}': parameter '{pname}' = {value}, but TVB's is of type {dtype}",
            hint=f"give {pname} a value TVB's {dtype} holds",
        )
    return theirs


def _interval(pair) -> tuple[float, float]:
    big = np.finfo("double").max
    lo, hi = (None if b is None else float(b) for b in pair)
    lo = -math.inf if lo is None or lo <= -big else lo
    hi = math.inf if hi is None or hi >= big else hi
    return lo, hi


def _check_ranges(dynamics, model, ranges_matter: bool) -> None:
    name = dynamics.name
    theirs = {s: _interval(b) for s, b in (model.state_variable_boundaries or {}).items()}
    ours = {}
    for s, sv in dynamics.state_variables.items():
        interval = getattr(sv, "boundaries", None)
        if interval is None and sv.domain is not None and sv.domain.enforce == "clamp":
            interval = sv.domain
        if interval is not None and (interval.lo, interval.hi) != (-math.inf, math.inf):
            ours[s] = (float(interval.lo), float(interval.hi))
    if ours != theirs:
        raise SpecError(
            f"model '{name}': boundaries {ours or 'none'}, but TVB's {name} fixes "
            f"state_variable_boundaries to {theirs or 'none'} (a Final attribute of the class)",
            hint="keep the database model's boundaries to convert to TVB",
        )
    if not ranges_matter:
        return
    for s, sv in dynamics.state_variables.items():
        lo, hi = (float(v) for v in model.state_variable_range[s])
        if sv.domain is None or (sv.domain.lo, sv.domain.hi) != (lo, hi):
            raise SpecError(
                f"model '{name}': random initial conditions are drawn within each domain, and "
                f"TVB's {name} fixes the range of '{s}' to [{lo:g}, {hi:g}]",
                hint=f"set the domain of '{s}' to lo={lo:g}, hi={hi:g}",
            )
