"""TVB's couplings and connectivities as brainspec specifications, and back.

- a coupling (:func:`coupling_from_tvb`): the database coupling of the class's name with the
  instance's parameters (``Coupling.from_db``; TVB's names, one value each). TVB 2.x's
  ``Kuramoto.post`` divides by ``gx.shape[0]``, the number of coupling variables (not of
  nodes), so TVB's Kuramoto becomes ``a*gx`` with ``a`` divided by the number of coupling
  variables; ``PreSigmoidal`` converts with its static threshold (``dynamic=False``) only;
- a connectivity (:func:`network_from_tvb`): ``weights`` (``weights[i][j]`` is the edge from
  ``j`` to ``i`` in both), ``tract_lengths`` as ``lengths``, ``region_labels``, ``centres``
  and ``speed`` as the conduction speed (mm/ms; TVB's ``Simulator.conduction_speed`` does not
  set the delays, ``Connectivity.speed`` does). Delays are rounded to steps as TVB does.

The ``*_to_tvb`` functions go the other way, refusing expressions of one's own and networks
in other units than mm and ms with a :class:`~brainspec.SpecError`.

Examples
--------
>>> from brainspec.schema import Coupling
>>> coupling_to_tvb(Coupling.from_db("Scaling", {"a": 0.5})).a
array([0.5])
"""

from __future__ import annotations

import warnings

import numpy as np

from brainspec.errors import SpecError, did_you_mean
from brainspec.interop.tvb import _configured, tvb_module

__all__ = ["coupling_from_tvb", "coupling_to_tvb", "network_from_tvb", "network_to_tvb"]


# -- couplings -------------------------------------------------------------------------------
def coupling_from_tvb(coupling, coupling_variables: int = 1):
    """The database coupling of a TVB coupling instance, with its parameters.

    ``coupling_variables`` is the model's number of coupling variables, by which TVB 2.x's
    ``Kuramoto`` divides (see the module docstring).

    Raises
    ------
    SpecError
        A class with no database equivalent, a parameter with more than one value, TVB's
        ``PreSigmoidal`` with its dynamic threshold.

    Examples
    --------
    >>> from tvb.simulator import coupling
    >>> c = coupling_from_tvb(coupling.Linear(a=np.array([0.02])))
    >>> c.name, c.parameters["a"].value, c.post_expression
    ('Linear', 0.02, 'a*gx + b')
    >>> coupling_from_tvb(coupling.Kuramoto(a=np.array([2.0])), coupling_variables=2).parameters["a"].value
    1.0
    """
    from brainspec.network.couplings import coupling_from_db, list_couplings

    cls = type(coupling)
    name = cls.__name__
    if name not in list_couplings() or not cls.__module__.startswith("tvb."):
        raise SpecError(
            f"TVB coupling class '{name}' has no equivalent in brainspec"
            + did_you_mean(name, list_couplings()),
            hint="brainspec converts TVB's own couplings (Coupling.list_db() names them); write "
            "a Coupling with its pre_expression and post_expression instead",
        )
    if name == "PreSigmoidal" and bool(getattr(coupling, "dynamic", False)):
        raise SpecError(
            "TVB coupling PreSigmoidal with dynamic=True (a threshold read from the second "
            "coupling variable, and a second, local term) has no equivalent in brainspec",
            hint="use PreSigmoidal(dynamic=False), or write the Coupling's expressions",
        )
    values = {}
    for pname in coupling_from_db(name).parameters:
        arr = np.asarray(getattr(coupling, pname), dtype=float).ravel()
        if arr.size != 1:
            raise SpecError(
                f"TVB coupling {name}: parameter '{pname}' has {arr.size} values; "
                "brainspec's couplings take one"
            )
        values[pname] = float(arr[0])
    out = coupling_from_db(name, values)
    if name == "Kuramoto":
        out.post_expression = "a*gx"
        out.parameters["a"].value = values["a"] / coupling_variables
        out.description = (
            "TVB 2.x's Kuramoto coupling: a / gx.shape[0] * gx, where gx.shape[0] is the number "
            "of coupling variables (here with a divided by it), not of nodes"
        )
    return out


def coupling_to_tvb(coupling, number_of_nodes: int | None = None, coupling_variables: int = 1):
    """A TVB coupling instance (configured) for a database coupling with its values.

    A ``Kuramoto`` coupling written ``a/N*gx`` (the database's) needs ``number_of_nodes``;
    ``a*gx`` (what :func:`coupling_from_tvb` gives) does not.

    Raises
    ------
    SpecError
        A coupling TVB has no class for, or whose expressions or targets are not the
        database's.

    Examples
    --------
    >>> from brainspec.schema import Coupling
    >>> coupling_to_tvb(Coupling.from_db("Difference", {"a": 0.2})).a
    array([0.2])
    >>> coupling_to_tvb(Coupling.from_db("Kuramoto", {"a": 1.0}), number_of_nodes=4).a
    array([0.25])
    """
    from brainspec.network.couplings import coupling_from_db, list_couplings

    module = tvb_module("coupling")
    name = coupling.name
    cls = getattr(module, name or "", None)
    if cls is None or name not in list_couplings():
        raise SpecError(
            f"coupling '{name}' has no TVB class",
            hint="TVB represents its own couplings (Coupling.from_db(<TVB class name>))",
        )
    db = coupling_from_db(name)
    a_scale = 1.0
    post = coupling.post_expression.replace(" ", "")
    if name == "Kuramoto" and post == "a*gx":
        a_scale = float(coupling_variables)
    elif name == "Kuramoto" and post == "a/N*gx":
        if number_of_nodes is None:
            raise SpecError(
                "coupling Kuramoto 'a/N*gx': TVB's Kuramoto divides by the number of coupling "
                "variables, so TVB needs a scaled by the number of nodes N",
                hint="convert the whole experiment (SimulationExperiment.to_tvb), which knows N",
            )
        a_scale = float(coupling_variables) / number_of_nodes
    elif post != db.post_expression.replace(" ", ""):
        raise SpecError(
            f"coupling '{name}': post_expression '{coupling.post_expression}' is not TVB's "
            f"'{db.post_expression}'",
            hint="TVB represents its couplings with other values, not other expressions",
        )
    if coupling.pre_expression.replace(" ", "") != db.pre_expression.replace(" ", ""):
        raise SpecError(
            f"coupling '{name}': pre_expression '{coupling.pre_expression}' is not TVB's "
            f"'{db.pre_expression}'"
        )
    if coupling.targets is not None:
        raise SpecError(
            f"coupling '{name}': targets {coupling.targets}; TVB feeds the coupling terms to "
            "the model's inputs in order",
            hint="leave targets unset",
        )
    kwargs = {}
    for pname, p in coupling.parameters.items():
        if pname not in db.parameters:
            raise SpecError(f"coupling '{name}': TVB's {name} has no parameter '{pname}'")
        value = float(p.value) * (a_scale if pname == "a" else 1.0)
        kwargs[pname] = np.array([value])
    if name == "PreSigmoidal":
        kwargs["dynamic"] = False
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _configured(cls(**kwargs))


# -- connectivity ----------------------------------------------------------------------------
def network_from_tvb(connectivity, conduction_speed: float | None = None):
    """A :class:`~brainspec.schema.Network` of a TVB ``Connectivity``: weights, tract lengths,
    region labels, centres and the conduction speed (``connectivity.speed``, or
    ``conduction_speed`` when given).

    Raises
    ------
    SpecError
        Speeds that differ between tracts (brainspec has one conduction speed), or matrices
        brainspec refuses (not square, not finite, negative lengths).

    Examples
    --------
    >>> from tvb.datatypes import connectivity
    >>> c = connectivity.Connectivity(weights=np.array([[0, 1.0], [2.0, 0]]),
    ...     tract_lengths=np.array([[0, 6.0], [6.0, 0]]), speed=np.array([2.0]),
    ...     region_labels=np.array(["a", "b"]), centres=np.zeros((2, 3)))
    >>> net = network_from_tvb(c)
    >>> net.weights, net.conduction_speed, net.labels
    ([[0.0, 1.0], [2.0, 0.0]], 2.0, ['a', 'b'])
    """
    from brainspec.network import from_matrices

    weights = np.asarray(connectivity.weights, dtype=float)
    n = weights.shape[0]
    lengths = getattr(connectivity, "tract_lengths", None)
    lengths = None if lengths is None else np.asarray(lengths, dtype=float)
    if conduction_speed is None:
        speed = getattr(connectivity, "speed", None)
        speeds = np.unique(np.asarray([3.0] if speed is None else speed, dtype=float))
        if speeds.size != 1:
            raise SpecError(
                f"TVB connectivity has {speeds.size} different conduction speeds; brainspec "
                "has one",
                hint="give one speed, or fold the speeds into tract_lengths",
            )
        conduction_speed = float(speeds[0])
    labels = getattr(connectivity, "region_labels", None)
    labels = None if labels is None or len(labels) != n else [str(x) for x in labels]
    centres = getattr(connectivity, "centres", None)
    if centres is not None and np.shape(centres) != (n, 3):
        centres = None
    return from_matrices(
        weights,
        lengths,
        labels,
        centres,
        conduction_speed,
        source="converted from a TVB Connectivity",
    )


def network_to_tvb(network):
    """A TVB ``Connectivity`` (configured) of a network: weights, tract lengths (zeros when
    there are none), labels, centres (zeros when there are none) and speed.

    Raises
    ------
    SpecError
        A network in units other than mm and ms (TVB's).

    Warns
    -----
    UserWarning
        A network whose delays interpolate (``delays="interpolate"``): TVB rounds them.

    Examples
    --------
    >>> from brainspec.schema import Network
    >>> net = Network(weights=[[0, 1], [1, 0]], lengths=[[0, 9], [9, 0]])
    >>> conn = network_to_tvb(net)
    >>> conn.tract_lengths.tolist(), conn.speed.tolist()
    ([[0.0, 9.0], [9.0, 0.0]], [3.0])
    """
    if network.distance_unit != "mm" or network.time_unit != "ms":
        raise SpecError(
            f"network in {network.distance_unit} and {network.time_unit}: TVB's connectivities "
            "are in mm and ms",
            hint="convert the lengths to mm and the speed to mm/ms",
        )
    if network.delays != "round":
        warnings.warn(
            f"network.delays is '{network.delays}' but TVB rounds every delay to whole steps: "
            "a TVB simulation of this connectivity reads its delays as delays='round' does",
            UserWarning,
            stacklevel=2,
        )
    module = tvb_module("connectivity")
    n = network.number_of_nodes
    weights, lengths = network.weight_matrix(), network.length_matrix()  # dense for TVB
    weights = np.zeros((n, n)) if weights is None else weights
    lengths = np.zeros((n, n)) if lengths is None else lengths
    centres = np.zeros((n, 3)) if network.centres is None else np.asarray(network.centres, float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        conn = module.Connectivity(
            weights=weights,
            tract_lengths=lengths,
            region_labels=np.array(network.labels),
            centres=centres,
            speed=np.array([network.conduction_speed]),
        )
    return _configured(conn)
