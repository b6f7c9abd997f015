"""Specification of the network: nodes, connectome matrices, coupling, stimuli.

Matrices are plain nested lists (``weights[i][j]`` is the weight of the edge from node ``j`` to
node ``i``, TVB's convention), so a network serialises losslessly with the experiment.
Loaders and generators live in :mod:`brainspec.network`.

Examples
--------
>>> net = Network(weights=[[0, 1], [1, 0]], lengths=[[0, 30], [30, 0]])
>>> net.number_of_nodes, [n.label for n in net.nodes]
(2, ['node_0', 'node_1'])
>>> Network(weights=[[0, 1]])
Traceback (most recent call last):
...
brainspec.errors.SpecError: Network: weights must be a square matrix; got 1 x 2
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from brainspec.errors import SpecError
from brainspec.schema.base import QuietDefaults, SpecModel, behaviour
from brainspec.schema.dynamics import Parameter
from brainspec.schema.edges import EdgeList
from brainspec.schema.ontology import Curie, Iri

__all__ = ["Coupling", "Network", "Node", "Stimulus"]

Matrix = list[list[float]]


class Node(SpecModel):
    """A network node (brain region)."""

    id: Annotated[int, Field(ge=0)]
    label: str | None = None
    record: bool = True


def _default_network_parameters() -> dict[str, Parameter]:
    return {
        "conduction_speed": Parameter(
            name="conduction_speed", label="v", value=3.0, unit="mm_per_ms"
        )
    }


def _check_matrix(name: str, matrix: Matrix, n: int, *, non_negative: bool) -> None:
    rows = len(matrix)
    if any(len(row) != rows for row in matrix):
        cols = {len(row) for row in matrix}
        raise SpecError(f"{name} must be a square matrix; got {rows} x {max(cols)}")
    if rows != n:
        raise SpecError(
            f"{name} is {rows} x {rows} but the network has {n} nodes",
            hint="give one row and one column per node",
        )
    values = np.asarray(matrix, dtype=float).reshape(rows, rows)  # checked in C, not per entry
    bad = np.argwhere(~np.isfinite(values) | ((values < 0) if non_negative else False))
    if bad.size:
        i, j = (int(k) for k in bad[0])
        value = values[i, j]
        if not math.isfinite(value):
            raise SpecError(f"{name}[{i}][{j}] is {value}; every entry must be finite")
        raise SpecError(f"{name}[{i}][{j}] is negative ({value}); lengths are >= 0")


class Network(QuietDefaults):
    """The network the dynamics run on; by default one node.

    ``weights`` and ``lengths`` (tract lengths, in ``distance_unit``) are ``n x n``;
    ``centres`` is ``n x 3``. Delays are ``rint(length / conduction_speed / dt)`` steps. Leaving
    out ``number_of_nodes`` takes it from the matrices; labels come from ``nodes``. A sparse
    connectome is ``edges`` (an :class:`EdgeList`) instead of the matrices, never both; it needs
    ``number_of_nodes`` (or ``nodes``, ``centres``). :meth:`weight_matrix` and
    :meth:`length_matrix` give either form as dense arrays; the engine reads
    :func:`brainspec.network.edges`.

    >>> sparse = Network(number_of_nodes=3, edges={"sources": [1], "targets": [0], "weights": [2]})
    >>> sparse.weight_matrix().tolist()
    [[0.0, 2.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]

    ``delays`` says how an edge reads its delayed state: ``"round"`` (TVB's) at ``rint(d)``
    steps back, ``d = length / conduction_speed / dt``; ``"interpolate"`` linearly between the
    steps ``k = floor(d)`` and ``k + 1`` back, ``(1 - f) * x(n - k) + f * x(n - k - 1)`` with
    ``f = d - k``: the same numbers on every backend, continuous in the conduction speed (so it
    has a gradient), and equal to ``"round"`` where ``d`` is a whole number. TVB only rounds.

    >>> Network(weights=[[0, 1], [1, 0]], lengths=[[0, 9], [9, 0]], delays="interpolate").delays
    'interpolate'
    """

    QUIET: ClassVar[tuple[str, ...]] = ("delays",)  # written only when it interpolates

    FIELD_HINTS: ClassVar[dict[str, str]] = {
        "conduction_speed": "the conduction speed is a network parameter, set "
        "parameters={'conduction_speed': {'value': 3.0}} (or "
        "network.parameters['conduction_speed'].value = 3.0)"
    }

    parameters: dict[str, Parameter] = Field(default_factory=_default_network_parameters)
    nodes: list[Node] = Field(default_factory=list)
    number_of_nodes: Annotated[int, Field(ge=1)] | None = None
    distance_unit: str = "mm"
    time_unit: str = "ms"
    delays: Literal["round", "interpolate"] = "round"
    weights: Matrix | None = None
    lengths: Matrix | None = None
    edges: EdgeList | None = None
    centres: list[list[float]] | None = None
    source: str | None = None

    @model_validator(mode="after")
    def _check(self) -> Network:
        for key, param in self.parameters.items():
            if param.name is None:
                param.name = key
        n = self.number_of_nodes
        for given in (self.weights, self.lengths, self.centres, self.nodes or None):
            if n is None and given is not None:
                n = len(given)
        if n is None and self.edges is not None:
            raise SpecError(
                "an edge list (edges) needs number_of_nodes",
                hint="give number_of_nodes (nodes without edges have no entry in the list)",
            )
        n = n or 1
        if self.number_of_nodes is None:
            self.number_of_nodes = n
        if not self.nodes:
            self.nodes = [Node(id=i, label=f"node_{i}") for i in range(n)]
        elif len(self.nodes) != n:
            raise SpecError(
                f"number_of_nodes is {n} but {len(self.nodes)} nodes are listed",
                hint="make them agree, or leave out number_of_nodes",
            )
        if self.edges is not None:
            self._check_edges(n)
        if self.weights is not None:
            _check_matrix("weights", self.weights, n, non_negative=False)
        if self.lengths is not None:
            _check_matrix("lengths", self.lengths, n, non_negative=True)
            if self.weights is None:
                raise SpecError("lengths are given without weights", hint="give weights too")
        if self.centres is not None and (
            len(self.centres) != n or any(len(c) != 3 for c in self.centres)
        ):
            raise SpecError(f"centres must be {n} x 3 (one x, y, z per node)")
        speed = self.parameters.get("conduction_speed")
        if speed is not None and not (isinstance(speed.value, float) and speed.value > 0):
            raise SpecError("conduction_speed must be one positive number")
        return self

    def _check_edges(self, n: int) -> None:
        if self.weights is not None or self.lengths is not None:
            raise SpecError(
                "the network has both matrices (weights, lengths) and an edge list (edges)",
                hint="give one form: dense weights/lengths, or edges for a sparse network",
            )
        self.edges.check_nodes(n)

    @property
    def has_weights(self) -> bool:
        """Whether the network has a connectome (dense ``weights`` or ``edges``)."""
        return self.weights is not None or self.edges is not None

    @property
    def has_lengths(self) -> bool:
        """Whether the network has tract lengths (dense ``lengths`` or ``edges.lengths``)."""
        return self.lengths is not None or (
            self.edges is not None and self.edges.lengths is not None
        )

    def weight_matrix(self) -> np.ndarray | None:
        """The weights as a dense ``n x n`` array (``[i, j]``: edge ``j -> i``) of either form;
        None without weights. For small uses: a sparse network is ``n^2`` numbers here.

        >>> Network(weights=[[0, 1], [2, 0]]).weight_matrix().tolist()
        [[0.0, 1.0], [2.0, 0.0]]
        """
        return self._matrix(self.weights, "weights")

    def length_matrix(self) -> np.ndarray | None:
        """The tract lengths as a dense ``n x n`` array of either form (0 where no edge is
        listed); None without lengths.

        >>> edges = {"sources": [1], "targets": [0], "weights": [2], "lengths": [9]}
        >>> Network(number_of_nodes=2, edges=edges).length_matrix().tolist()
        [[0.0, 9.0], [0.0, 0.0]]
        """
        return self._matrix(self.lengths, "lengths")

    def _matrix(self, dense: Matrix | None, name: str) -> np.ndarray | None:
        if dense is not None:
            return np.asarray(dense, dtype=float)
        if self.edges is None or getattr(self.edges, name) is None:
            return None
        n = self.number_of_nodes
        sources, targets, weights, lengths = self.edges.arrays()
        out = np.zeros((n, n))
        out[targets, sources] = weights if name == "weights" else lengths
        return out

    @property
    def labels(self) -> list[str]:
        """The node labels."""
        return [n.label or str(n.id) for n in self.nodes]

    @classmethod
    def from_matrices(
        cls,
        weights,
        lengths=None,
        labels=None,
        centres=None,
        conduction_speed: float = 3.0,
        source: str | None = None,
    ) -> Network:
        """A network from an n x n weight matrix (``weights[i][j]``: edge j -> i); see
        :func:`brainspec.network.from_matrices`.

        Examples
        --------
        >>> Network.from_matrices([[0, 1], [1, 0]], labels=["a", "b"]).labels
        ['a', 'b']
        """
        return behaviour("Network.from_matrices")(
            weights, lengths, labels, centres, conduction_speed, source
        )

    @classmethod
    def list_db(cls) -> list[str]:
        """Names of the connectomes available here (see :data:`brainspec.network.DATASETS`)."""
        return behaviour("Network.list_db")()

    @classmethod
    def from_db(cls, name: str, conduction_speed: float = 3.0) -> Network:
        """A fresh copy of a named connectome, e.g. ``"connectivity_76"`` (needs tvb-data)."""
        return behaviour("Network.from_db")(name, conduction_speed)

    @classmethod
    def from_tvb(cls, connectivity) -> Network:
        """A network of a TVB ``Connectivity``: weights, tract lengths, labels, centres and
        speed (see :func:`brainspec.interop.tvb_network.network_from_tvb`).

        Examples
        --------
        >>> import numpy as np
        >>> from tvb.datatypes.connectivity import Connectivity
        >>> c = Connectivity(weights=np.array([[0.0, 1.0], [2.0, 0.0]]), speed=np.array([2.0]),
        ...                  tract_lengths=np.array([[0.0, 6.0], [6.0, 0.0]]))
        >>> net = Network.from_tvb(c)
        >>> net.weights, net.conduction_speed
        ([[0.0, 1.0], [2.0, 0.0]], 2.0)
        """
        return behaviour("Network.from_tvb")(connectivity)

    def to_tvb(self):
        """A configured TVB ``Connectivity`` of this network (mm and ms).

        Examples
        --------
        >>> Network(weights=[[0, 1], [1, 0]], lengths=[[0, 9], [9, 0]]).to_tvb().delays
        array([[0., 3.],
               [3., 0.]])
        """
        return behaviour("Network.to_tvb")(self)

    @property
    def conduction_speed(self) -> float:
        """The conduction speed (``distance_unit`` per ``time_unit``; 3 mm/ms by default)."""
        speed = self.parameters.get("conduction_speed")
        return 3.0 if speed is None else float(speed.value)


class Coupling(SpecModel):
    """How nodes couple (TVB's convention): ``c_i = post(sum_j w_ij pre(x_i, x_j(t - d_ij)))``.

    ``pre_expression`` uses ``x_i`` and ``x_j`` (then each coupling variable of the model gives
    one coupling term) or ``<state>_i`` / ``<state>_j`` of named state variables (then there is
    one term, e.g. ``sigm(y1_j - y2_j)``). ``post_expression`` uses ``gx``, the weighted sum.
    Each term's value is bound to one of the model's coupling inputs: ``targets`` names them
    (default: the first coupling inputs, in order).

    Examples
    --------
    >>> Coupling(name="Linear", post_expression="a*gx + b",
    ...          parameters={"a": {"value": 0.1}, "b": {"value": 0.0}}).pre_expression
    'x_j'
    """

    name: str | None = None
    description: str | None = None
    pre_expression: str = "x_j"
    post_expression: str = "gx"
    parameters: dict[str, Parameter] = Field(default_factory=dict)
    targets: list[str] | None = None
    iri: Iri | None = None
    label: str | None = None
    definition: str | None = None
    grounding: list[Curie] = Field(default_factory=list)
    #: fields of TVB-O's dialect that mean nothing here, by their dotted path, kept
    extensions: dict[str, Any] = Field(default_factory=dict)

    @classmethod
    def from_yaml(cls, source: str | Path, dialect: str | None = None) -> Coupling:
        """Load a coupling from YAML text or a ``.yaml`` file; TVB-O's coupling files
        (``pre_expression: {rhs: ...}``, ``delayed``, ...) are read as they are
        (:mod:`brainspec.io.tvbo_files`; ``dialect="tvbo"`` forces it).

        Examples
        --------
        >>> Coupling.from_yaml("name: L\\npost_expression: {rhs: a*gx}\\nparameters: {a: {value: 0.1}}\\n").post_expression
        'a*gx'
        """
        return behaviour("Coupling.from_yaml")(cls, source, dialect)

    @classmethod
    def list_db(cls) -> list[str]:
        """TVB's coupling functions (Difference, HyperbolicTangent, ..., SigmoidalJansenRit) and
        those registered with :func:`brainspec.network.register_coupling`.

        Examples
        --------
        >>> len(Coupling.list_db())
        8
        """
        return behaviour("Coupling.list_db")()

    @classmethod
    def from_db(cls, name: str, parameters: dict[str, float] | None = None) -> Coupling:
        """A fresh TVB (or registered) coupling with its defaults, ``parameters`` overriding them.

        Examples
        --------
        >>> Coupling.from_db("Linear", parameters={"a": 0.1}).parameters["a"].value
        0.1
        """
        return behaviour("Coupling.from_db")(name, parameters)

    @classmethod
    def from_tvb(cls, coupling, coupling_variables: int = 1) -> Coupling:
        """The coupling of a TVB coupling instance, with its parameters (see
        :func:`brainspec.interop.tvb_network.coupling_from_tvb`; ``coupling_variables``: the model's
        number of them, by which TVB 2.x's Kuramoto divides).

        Examples
        --------
        >>> import numpy as np
        >>> from tvb.simulator.coupling import Linear
        >>> Coupling.from_tvb(Linear(a=np.array([0.02]))).parameters["a"].value
        0.02
        """
        return behaviour("Coupling.from_tvb")(coupling, coupling_variables)

    def to_tvb(self, number_of_nodes: int | None = None, coupling_variables: int = 1):
        """The TVB coupling instance of this coupling of TVB's (a SpecError for expressions
        of one's own; Kuramoto's ``a/N*gx`` needs ``number_of_nodes``).

        Examples
        --------
        >>> Coupling.from_db("Linear", parameters={"a": 0.1}).to_tvb().a
        array([0.1])
        """
        return behaviour("Coupling.to_tvb")(self, number_of_nodes, coupling_variables)

    @model_validator(mode="after")
    def _names(self) -> Coupling:
        for key, param in self.parameters.items():
            if param.name is None:
                param.name = key
        return self


class Stimulus(SpecModel):
    """A time-dependent input added to a coupling input on chosen nodes.

    ``expression`` is a function of time ``t`` and the stimulus' own ``parameters``; ``nodes``
    lists the stimulated node indices (default: all), ``weights`` scales it per listed node.

    Examples
    --------
    >>> Stimulus(target="c_glob", expression="amp*where(t > onset, 1, 0)",
    ...          parameters={"amp": {"value": 1.0}, "onset": {"value": 100.0}}, nodes=[0]).nodes
    [0]
    """

    name: str | None = None
    target: str
    expression: str
    parameters: dict[str, Parameter] = Field(default_factory=dict)
    nodes: list[Annotated[int, Field(ge=0)]] | None = None
    weights: list[float] | None = None

    @model_validator(mode="after")
    def _check(self) -> Stimulus:
        for key, param in self.parameters.items():
            if param.name is None:
                param.name = key
        if self.weights is not None and (
            self.nodes is None or len(self.weights) != len(self.nodes)
        ):
            raise SpecError("stimulus weights need nodes, one weight per listed node")
        return self
