"""TVB's coupling functions as :class:`~brainspec.schema.Coupling` specifications.

A coupling computes, for every node ``i``, ``c_i = post(sum_j w_ij pre(x_i, x_j(t - d_ij)))``
(TVB's convention; ``gx`` is the weighted sum). The eight functions of TVB's
``tvb.simulator.coupling`` module are here under TVB's names, with TVB's parameter names,
default values and parameter domains (``Parameter.domain``), as documented in The Virtual
Brain's API reference (https://docs.thevirtualbrain.org/api/tvb.simulator.html, module
``coupling``; Sanz Leon et al. 2013, Front Neuroinform 7:10, doi:10.3389/fninf.2013.00010).
The expressions are written for brainspec's equation grammar (pre | post):

- ``Linear``: ``x_j`` | ``a*gx + b``
- ``Scaling``: ``x_j`` | ``a*gx``
- ``HyperbolicTangent``: ``a*(1 + tanh((b*x_j - midpoint)/sigma))`` | ``gx``
- ``Sigmoidal``: ``x_j`` | ``cmin + (cmax - cmin)/(1 + exp(-a*(gx - midpoint)/sigma))``
- ``SigmoidalJansenRit``: ``cmin + (cmax - cmin)/(1 + exp(r*(midpoint - (y1_j - y2_j))))`` |
  ``a*gx``
- ``PreSigmoidal``: ``H*(Q + tanh(G*(P*x_j - theta)))`` | ``gx``
- ``Difference``: ``x_j - x_i`` | ``a*gx``
- ``Kuramoto``: ``sin(x_j - x_i)`` | ``a/N*gx``

Notes
-----
- **Kuramoto and** ``N``: ``N`` is a reserved name of post-expressions, the number of nodes
  of the network, filled in by the engine (:data:`brainspec.lower.network.NODES`); it is not
  a coupling parameter, so it follows the network. A coupling that declares its own
  parameter ``N`` overrides it. TVB documents ``a / N``, but TVB 2.x's ``Kuramoto.post``
  divides by ``gx.shape[0]``, which in its sparse coupling is the number of coupling
  variables (1 for the Kuramoto model), so a TVB 2.x run in effect uses ``a*gx``; to
  reproduce one, multiply ``a`` by ``N`` (or write ``post_expression="a*gx"``).
- **SigmoidalJansenRit** reads two named states, ``y1_j - y2_j``, the difference of the two
  coupling variables of the Jansen-Rit model (TVB's ``x_j[:, 0] - x_j[:, 1]`` with
  ``cvar = [1, 2]``); it is meant for ``JansenRit`` (``Dynamics.from_db("JansenRit")``),
  whose states are ``y0`` ... ``y5``, and gives one coupling term.
- **PreSigmoidal** is written with TVB's *static* threshold ``theta``
  (``dynamic=False``). TVB's default, ``dynamic=True``, uses the second coupling variable as
  the threshold, ``H*(Q + tanh(G*(P*u_j - v_j)))`` for coupling variables ``u, v``, and
  returns a second, local term; for the first part, write the pre-expression in the named
  states of your model.
- **Sigmoidal**: the exponent is ``-a*(gx - midpoint)/sigma``, so ``a`` and ``sigma``
  enter only through ``a/sigma``.

Examples
--------
>>> list_couplings()[:3]
['Difference', 'HyperbolicTangent', 'Kuramoto']
>>> c = coupling_from_db("Linear", {"a": 0.01})
>>> c.post_expression, c.parameters["a"].value, c.parameters["b"].value
('a*gx + b', 0.01, 0.0)
>>> coupling_from_db("Liner")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown coupling 'Liner' (did you mean 'Linear'?)
  hint: list_couplings() names them: Difference, HyperbolicTangent, Kuramoto, Linear, PreSigmoidal, Scaling, Sigmoidal, SigmoidalJansenRit
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from brainspec.errors import SpecError, did_you_mean

if TYPE_CHECKING:
    from brainspec.schema.network import Coupling

__all__ = ["COUPLINGS", "coupling_from_db", "list_couplings", "register_coupling"]

_DOCS = "https://docs.thevirtualbrain.org/api/tvb.simulator.html (tvb.simulator.coupling)"


def _p(
    value: float,
    description: str,
    lo: float | None = None,
    hi: float | None = None,
    step: float | None = None,
    label: str | None = None,
) -> dict[str, Any]:
    out: dict[str, Any] = {"value": value, "default": value, "description": description}
    if label is not None:
        out["label"] = label
    if lo is not None and hi is not None:
        out["domain"] = {"lo": lo, "hi": hi, **({"step": step} if step else {})}
    return out


_SIGMOID_MIDPOINT = "Midpoint of the linear portion of the sigmoid"

#: name -> the Coupling's fields (TVB's names, defaults and domains)
COUPLINGS: dict[str, dict[str, Any]] = {
    "Linear": {
        "description": "Linear coupling a*gx + b of the weighted sum of the afferent activity.",
        "pre_expression": "x_j",
        "post_expression": "a*gx + b",
        "parameters": {
            "a": _p(
                0.00390625,
                "Rescales the connection strength, keeping the ratios between values",
                0.0,
                1.0,
                0.01,
            ),
            "b": _p(
                0.0,
                "Shifts the base of the connection strength, keeping the absolute "
                "differences between values",
            ),
        },
    },
    "Scaling": {
        "description": "Scaling of the weighted sum of the afferent activity, a*gx.",
        "pre_expression": "x_j",
        "post_expression": "a*gx",
        "parameters": {
            "a": _p(
                0.00390625,
                "Scaling factor: rescales the connection strength, keeping "
                "the ratios between values",
                0.0,
                1.0,
                0.01,
            ),
        },
    },
    "HyperbolicTangent": {
        "description": "Sigmoidal (tanh) function of each afferent signal, applied before "
        "the summation; for a sigmoid after the summation see Sigmoidal.",
        "pre_expression": "a*(1 + tanh((b*x_j - midpoint)/sigma))",
        "post_expression": "gx",
        "parameters": {
            "a": _p(
                1.0,
                "Amplitude of the sigmoid (TVB: minimum of the sigmoid function)",
                -1000.0,
                1000.0,
                10.0,
            ),
            "b": _p(1.0, "Scaling factor for the variable", -1.0, 1.0),
            "midpoint": _p(0.0, _SIGMOID_MIDPOINT, -1000.0, 1000.0, 10.0),
            "sigma": _p(
                1.0,
                "Width (TVB: standard deviation) of the coupling",
                0.01,
                1000.0,
                10.0,
                label="σ",
            ),
        },
    },
    "Sigmoidal": {
        "description": "Sigmoid of the weighted sum, saturating at cmin and cmax. With "
        "a = pi/sqrt(3) and the other defaults it is close to Linear's default over the "
        "linear portion, saturating at -1 and 1 (TVB's note).",
        "pre_expression": "x_j",
        "post_expression": "cmin + (cmax - cmin)/(1 + exp(-a*(gx - midpoint)/sigma))",
        "parameters": {
            "cmin": _p(
                -1.0, "Minimum of the sigmoid function", -1000.0, 1000.0, 10.0, label="c_min"
            ),
            "cmax": _p(
                1.0, "Maximum of the sigmoid function", -1000.0, 1000.0, 10.0, label="c_max"
            ),
            "midpoint": _p(0.0, _SIGMOID_MIDPOINT, -1000.0, 1000.0, 10.0),
            "a": _p(1.0, "Scaling (steepness) of the sigmoid", 0.01, 1000.0, 10.0),
            "sigma": _p(
                230.0,
                "Width (TVB: standard deviation) of the sigmoid",
                0.01,
                1000.0,
                10.0,
                label="σ",
            ),
        },
    },
    "SigmoidalJansenRit": {
        "description": "The Jansen-Rit sigmoid of the afferent pyramidal potential "
        "y1_j - y2_j (the difference of JansenRit's two coupling variables), summed and "
        "scaled by a. Meant for the JansenRit model (states y0..y5).",
        "pre_expression": "cmin + (cmax - cmin)/(1 + exp(r*(midpoint - (y1_j - y2_j))))",
        "post_expression": "a*gx",
        "parameters": {
            "cmin": _p(
                0.0, "Minimum of the sigmoid function", -1000.0, 1000.0, 10.0, label="c_min"
            ),
            "cmax": _p(
                0.005,
                "Maximum of the sigmoid function (TVB: 2 * 0.0025)",
                -1000.0,
                1000.0,
                10.0,
                label="c_max",
            ),
            "midpoint": _p(6.0, _SIGMOID_MIDPOINT, -1000.0, 1000.0, 10.0),
            "r": _p(0.56, "The steepness of the sigmoidal transformation", 0.01, 1000.0, 10.0),
            "a": _p(1.0, "Scaling of the coupling term", 0.01, 1000.0, 10.0),
        },
    },
    "PreSigmoidal": {
        "description": "Sigmoid of each afferent signal before the summation, "
        "H*(Q + tanh(G*(P*x_j - theta))), with TVB's static threshold theta "
        "(TVB's dynamic threshold is not expressible as one pre-expression in x_i/x_j; "
        "see the module notes).",
        "pre_expression": "H*(Q + tanh(G*(P*x_j - theta)))",
        "post_expression": "gx",
        "parameters": {
            "H": _p(0.5, "Global factor", -100.0, 100.0, 1.0),
            "Q": _p(1.0, "Average", -100.0, 100.0, 1.0),
            "G": _p(60.0, "Gain", -1000.0, 1000.0, 1.0),
            "P": _p(1.0, "Excitation-inhibition ratio", -100.0, 100.0, 0.01),
            "theta": _p(0.5, "Threshold", -100.0, 100.0, 0.01, label="θ"),
        },
    },
    "Difference": {
        "description": "Diffusive coupling a * sum_j w_ij (x_j - x_i).",
        "pre_expression": "x_j - x_i",
        "post_expression": "a*gx",
        "parameters": {
            "a": _p(0.1, "Rescales the connection strength", 0.0, 10.0, 0.1),
        },
    },
    "Kuramoto": {
        "description": "Kuramoto coupling (a/N) * sum_j w_ij sin(x_j - x_i); N is the number "
        "of nodes, a reserved name filled in by the engine.",
        "pre_expression": "sin(x_j - x_i)",
        "post_expression": "a/N*gx",
        "parameters": {
            "a": _p(1.0, "Rescales the connection strength", 0.0, 1.0, 0.01),
        },
    },
}


#: name -> the data of a coupling of one's own (:func:`register_coupling`)
_REGISTERED: dict[str, dict[str, Any]] = {}


def register_coupling(coupling: Coupling) -> str:
    """Add a coupling of one's own under its ``name``: :func:`coupling_from_db`,
    ``Coupling.from_db`` and an experiment's ``coupling: <name>`` then find it.

    The coupling's data is copied (editing the object later changes nothing registered).
    Registering the same definition again is a no-op; a name that TVB's functions or another
    definition hold is refused. A specification holds its coupling in full, so a file written
    with it loads anywhere; only a name needs the registration.

    Examples
    --------
    >>> from brainspec.schema import Coupling
    >>> register_coupling(Coupling(name="DocSquared", pre_expression="x_j**2",
    ...                            post_expression="a*gx", parameters={"a": {"value": 0.1}}))
    'DocSquared'
    >>> coupling_from_db("DocSquared", {"a": 0.2}).parameters["a"].value
    0.2
    >>> _ = _REGISTERED.pop("DocSquared")  # leave the registry as it was
    >>> register_coupling(Coupling(name="Linear"))
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: coupling 'Linear' is one of TVB's coupling functions
      hint: give your coupling another name
    """
    name = coupling.name
    if not name:
        raise SpecError("a registered coupling needs a name", hint="set Coupling(name=...)")
    if name in COUPLINGS:
        raise SpecError(
            f"coupling {name!r} is one of TVB's coupling functions",
            hint="give your coupling another name",
        )
    data = coupling.to_data()
    if _REGISTERED.get(name, data) != data:
        raise SpecError(
            f"coupling {name!r} is registered with another definition",
            hint="give the new coupling another name",
        )
    _REGISTERED[name] = data
    return name


def list_couplings() -> list[str]:
    """The sorted names of the coupling functions: TVB's (:data:`COUPLINGS`) and those
    registered with :func:`register_coupling`.

    Examples
    --------
    >>> "Linear" in list_couplings()
    True
    """
    return sorted(COUPLINGS.keys() | _REGISTERED.keys())


def coupling_from_db(name: str, parameters: Mapping[str, float] | None = None) -> Coupling:
    """A fresh :class:`~brainspec.schema.Coupling` of a TVB coupling function.

    Parameters
    ----------
    name
        One of :func:`list_couplings` (TVB's class name, or a registered coupling's).
    parameters
        ``name -> value`` overriding the defaults (the default stays in ``Parameter.default``).

    Raises
    ------
    SpecError
        For an unknown coupling or parameter name (with close names), or a value that is not
        a finite number.

    Examples
    --------
    >>> k = coupling_from_db("Kuramoto", {"a": 0.5})
    >>> k.pre_expression, k.post_expression, k.parameters["a"].default
    ('sin(x_j - x_i)', 'a/N*gx', 1.0)
    >>> coupling_from_db("Scaling", {"b": 1.0})
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: coupling 'Scaling' has no parameter 'b'
      hint: its parameters are: a
    """
    from brainspec.schema.network import Coupling

    if name in _REGISTERED:
        entry = copy.deepcopy(_REGISTERED[name])
    elif name in COUPLINGS:
        entry = copy.deepcopy(COUPLINGS[name])
        entry["name"] = name
        entry["description"] = f"{entry['description']} After TVB's {name} ({_DOCS})."
    else:
        names = list_couplings()
        raise SpecError(
            f"unknown coupling {name!r}{did_you_mean(name, names)}",
            hint="list_couplings() names them: " + ", ".join(names),
        )
    params = entry.setdefault("parameters", {})
    for key, value in (parameters or {}).items():
        if key not in params:
            raise SpecError(
                f"coupling {name!r} has no parameter {key!r}{did_you_mean(key, params)}",
                hint="its parameters are: " + ", ".join(params),
            )
        try:
            number = float(value)
        except (TypeError, ValueError):
            number = math.nan
        if not math.isfinite(number):
            raise SpecError(
                f"coupling {name!r}: parameter {key!r} must be a finite number; got {value!r}"
            )
        params[key]["value"] = number
    return Coupling.model_validate(entry)
