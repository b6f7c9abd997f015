"""Networks from matrices, and the arrays an engine needs from a network.

:func:`from_matrices` checks numpy arrays (or nested lists) and returns a
:class:`brainspec.schema.Network`; :func:`delays_in_steps` and :func:`edges` turn a network back
into arrays (integer delays, the nonzero edges sorted by target) for the simulation engine.

The convention is TVB's: ``weights[i, j]`` is the weight of the edge *from* node ``j`` *to*
node ``i``, so row ``i`` lists the inputs of node ``i``.

Examples
--------
>>> net = from_matrices([[0, 2], [1, 0]], lengths=[[0, 30], [30, 0]], labels=["a", "b"])
>>> net.number_of_nodes, net.labels
(2, ['a', 'b'])
>>> delays_in_steps(net, dt=1.0).tolist()
[[0, 10], [10, 0]]
>>> e = edges(net)
>>> e.targets.tolist(), e.sources.tolist(), e.weights.tolist()
([0, 1], [1, 0], [2.0, 1.0])
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from brainspec.errors import SpecError

if TYPE_CHECKING:
    from brainspec.schema.network import Network

__all__ = ["Edges", "delays_in_steps", "distances", "edges", "from_matrices"]


def _at(origin: str | None) -> str:
    """The prefix that names where an input came from, e.g. ``"w.csv: "``."""
    return f"{origin}: " if origin else ""


def _real_array(name: str, value: Any, origin: str | None = None) -> np.ndarray:
    """``value`` as a float array; complex numbers, dates and records are refused, not cast
    (a cast would drop the imaginary part or turn dates into day counts)."""
    try:
        array = np.asarray(value)
        if array.dtype.kind not in "cmMV":
            return array.astype(float)
    except (TypeError, ValueError) as err:
        raise SpecError(
            f"{_at(origin)}{name} must be a matrix of numbers; could not read it as one ({err})",
            hint="give a 2-d numpy array or a list of equally long lists of numbers",
        ) from None
    raise SpecError(
        f"{_at(origin)}{name} holds {array.dtype} values; it must hold real numbers",
        hint="convert it explicitly first, e.g. np.abs(x) or x.real for complex numbers",
    )


def _matrix(name: str, value: Any, *, square: bool = True, origin: str | None = None) -> np.ndarray:
    """``value`` as a 2-d float array, or a SpecError naming ``name`` (read from ``origin``)
    and the shape.

    >>> _matrix("weights", [[0, 1j], [1, 0]], origin="w.npz")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: w.npz: weights holds complex128 values; it must hold real numbers
      hint: convert it explicitly first, e.g. np.abs(x) or x.real for complex numbers
    """
    array = _real_array(name, value, origin)
    at = _at(origin)
    if array.ndim != 2:
        raise SpecError(
            f"{at}{name} must be a 2-d matrix; got an array of shape {array.shape}",
            hint="give one row per node",
        )
    if square and array.shape[0] != array.shape[1]:
        rows, cols = array.shape
        raise SpecError(
            f"{at}{name} must be a square n x n matrix; got {rows} x {cols} (shape {array.shape})",
            hint="weights[i, j] is the edge from node j to node i: one row and column per node",
        )
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        i, j = (int(k) for k in bad[0])
        raise SpecError(
            f"{at}{name}[{i}][{j}] is {array[i, j]}; every entry must be finite "
            f"({len(bad)} non-finite entr{'y' if len(bad) == 1 else 'ies'} in all)",
            hint="replace missing values (NaN) by 0 for 'no connection'",
        )
    return array


def _labels(labels: Sequence[Any] | None, n: int, origin: str | None = None) -> list[str] | None:
    if labels is None:
        return None
    at = _at(origin)
    if isinstance(labels, str):
        raise SpecError(f"{at}labels must be a sequence of strings, one per node; got one string")
    out = [str(label).strip() for label in np.asarray(labels, dtype=object).ravel().tolist()]
    if len(out) != n:
        raise SpecError(
            f"{at}labels has {len(out)} entries but the weights are {n} x {n}",
            hint="give one label per node, in the order of the matrix rows",
        )
    if any(not label for label in out):
        raise SpecError(f"{at}labels[{[not x for x in out].index(True)}] is empty")
    twice = [label for label, count in Counter(out).items() if count > 1]
    if twice:
        raise SpecError(
            f"{at}labels must be unique; repeated: {', '.join(map(repr, twice[:5]))}",
            hint="make each node label unique, e.g. add a hemisphere prefix",
        )
    return out


def distances(centres: Any, *, periodic: Sequence[float] | None = None) -> np.ndarray:
    """The Euclidean distance matrix between node positions.

    Parameters
    ----------
    centres
        ``n x d`` positions (e.g. ``n x 3`` in mm).
    periodic
        Optional box size per dimension: distances then use the nearest periodic image
        (a flat torus), and a box size of 0 means "not periodic in that dimension".

    Returns
    -------
    numpy.ndarray
        ``n x n``, symmetric, zero on the diagonal.

    Examples
    --------
    >>> distances([[0, 0, 0], [3, 4, 0]]).tolist()
    [[0.0, 5.0], [5.0, 0.0]]
    >>> distances([[0.0], [9.0]], periodic=[10.0]).tolist()
    [[0.0, 1.0], [1.0, 0.0]]
    """
    points = _matrix("centres", centres, square=False)
    diff = points[:, None, :] - points[None, :, :]
    if periodic is not None:
        box = np.asarray(periodic, dtype=float)
        wrap = box > 0
        diff[..., wrap] -= box[wrap] * np.rint(diff[..., wrap] / box[wrap])
    return np.sqrt((diff**2).sum(axis=-1))


def _lengths_matrix(lengths: Any, shape: tuple[int, int], origin: str | None) -> np.ndarray:
    """Dense tract lengths of the weights' ``shape``, every one finite and non-negative."""
    at = _at(origin)
    ell = _matrix("lengths", lengths, origin=origin)
    if ell.shape != shape:
        raise SpecError(
            f"{at}lengths has shape {ell.shape} but weights has shape {shape}",
            hint="give one tract length per weight (same n x n shape)",
        )
    negative = np.argwhere(ell < 0)
    if negative.size:
        i, j = (int(k) for k in negative[0])
        raise SpecError(
            f"{at}lengths[{i}][{j}] is negative ({ell[i, j]}); tract lengths are >= 0 "
            f"({len(negative)} negative entr{'y' if len(negative) == 1 else 'ies'} in all)"
        )
    return ell


def _dense_connectome(weights, lengths, zero_diagonal: bool, where) -> tuple[int, dict]:
    """``(n, {"weights": ..., "lengths": ...})`` as nested lists, checked (a ``scipy.sparse``
    matrix made dense)."""
    from brainspec.network.sparse import is_sparse

    weights, lengths = (m.toarray() if is_sparse(m) else m for m in (weights, lengths))
    w = _matrix("weights", weights, origin=where.get("weights"))
    n = w.shape[0]
    if n == 0:
        at = _at(where.get("weights"))
        raise SpecError(f"{at}weights is empty (0 x 0); a network needs at least one node")
    if zero_diagonal:
        w = w.copy()
        np.fill_diagonal(w, 0.0)
    lengths_list = None
    if lengths is not None:
        lengths_list = _lengths_matrix(lengths, w.shape, where.get("lengths")).tolist()
    return n, {"weights": w.tolist(), "lengths": lengths_list}


def from_matrices(
    weights: Any,
    lengths: Any = None,
    labels: Sequence[Any] | None = None,
    centres: Any = None,
    conduction_speed: float = 3.0,
    source: str | None = None,
    *,
    zero_diagonal: bool = False,
    origin: Mapping[str, str] | None = None,
    sparse: bool | None = None,
) -> Network:
    """A :class:`~brainspec.schema.Network` from a weight matrix and optional extras.

    Parameters
    ----------
    weights
        ``n x n`` connection strengths; ``weights[i, j]`` is the edge from ``j`` to ``i``.
        A ``scipy.sparse`` matrix (any format) stays sparse: the network holds its edges
        (:class:`~brainspec.schema.EdgeList`), never an ``n x n`` array.
    lengths
        ``n x n`` tract lengths in mm (non-negative), dense or ``scipy.sparse`` (for a sparse
        network only the lengths at its edges are kept); ``None`` gives no delays.
    labels
        ``n`` unique node labels (default ``node_0``, ``node_1``, ...).
    centres
        ``n x 3`` node positions in mm.
    conduction_speed
        In mm/ms; delays are ``lengths / conduction_speed``.
    source
        Where the data come from: dataset, citation, licence.
    zero_diagonal
        Drop self-connections (set the diagonal of ``weights`` to 0).
    origin
        Where each input came from, e.g. ``{"weights": "w.csv"}``: a message about an input
        starts with it (the loaders name their files so).
    sparse
        Whether the network holds an edge list (``Network.edges``) instead of dense matrices;
        default: when ``weights`` or ``lengths`` is a ``scipy.sparse`` matrix.

    Returns
    -------
    Network

    Raises
    ------
    SpecError
        A matrix that is not square, has a non-finite entry or the wrong shape, negative
        lengths, labels of the wrong length or repeated, centres that are not ``n x 3``.

    Examples
    --------
    >>> import numpy as np
    >>> net = from_matrices(np.ones((3, 3)), zero_diagonal=True, source="toy")
    >>> net.weights[0], net.source
    ([0.0, 1.0, 1.0], 'toy')
    >>> import scipy.sparse as sp
    >>> from_matrices(sp.csr_array(np.array([[0.0, 2.0], [0.0, 0.0]]))).edges.to_data()
    {'sources': [1], 'targets': [0], 'weights': [2.0]}
    >>> from_matrices([[0, 1, 2], [1, 0, 2]])
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: weights must be a square n x n matrix; got 2 x 3 (shape (2, 3))
      hint: weights[i, j] is the edge from node j to node i: one row and column per node
    >>> from_matrices([[0, 1], [1, 0]], labels=["a"])
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: labels has 1 entries but the weights are 2 x 2
      hint: give one label per node, in the order of the matrix rows
    >>> from_matrices([[0, 1], [1, 0]], lengths=[[0, -1], [1, 0]], origin={"lengths": "l.csv"})
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: l.csv: lengths[0][1] is negative (-1.0); tract lengths are >= 0 (1 negative entry in all)
    """
    from brainspec.schema.dynamics import Parameter
    from brainspec.schema.network import Network, Node

    where = dict(origin or {})
    if sparse is None:
        from brainspec.network.sparse import is_sparse

        sparse = is_sparse(weights) or is_sparse(lengths)
    if sparse:
        from brainspec.network.sparse import edge_columns

        n, columns = edge_columns(weights, lengths, zero_diagonal=zero_diagonal, origin=where)
        connectome = {"edges": columns}
    else:
        n, connectome = _dense_connectome(weights, lengths, zero_diagonal, where)
    centres_list = None
    if centres is not None:
        c = _matrix("centres", centres, square=False, origin=where.get("centres"))
        if c.shape != (n, 3):
            raise SpecError(
                f"{_at(where.get('centres'))}centres has shape {c.shape} but must be {n} x 3 "
                "(one x, y, z per node)",
            )
        centres_list = c.tolist()
    names = _labels(labels, n, where.get("labels"))
    try:
        speed = float(conduction_speed)
    except (TypeError, ValueError):
        speed = math.nan
    if not (math.isfinite(speed) and speed > 0):
        raise SpecError(
            f"conduction_speed must be a positive number (mm/ms); got {conduction_speed!r}"
        )
    nodes = [Node(id=i, label=names[i] if names else f"node_{i}") for i in range(n)]
    speed_param = Parameter(
        name="conduction_speed",
        label="v",
        value=speed,
        unit="mm_per_ms",
        description="Axonal conduction speed; delays are lengths / conduction_speed",
    )
    return Network(
        parameters={"conduction_speed": speed_param},
        nodes=nodes,
        number_of_nodes=n,
        **connectome,
        centres=centres_list,
        source=source,
    )


def delays_in_steps(network: Network, dt: float) -> np.ndarray:
    """The delays of a network in integration steps: ``rint(lengths / conduction_speed / dt)``.

    Parameters
    ----------
    network
        The network (lengths in its ``distance_unit``, speed per its ``time_unit``).
    dt
        The integration step, in the network's ``time_unit`` (ms).

    Returns
    -------
    numpy.ndarray
        ``n x n`` integers (``int64``); all zeros when the network has no lengths.

    Examples
    --------
    >>> net = from_matrices([[0, 1], [1, 0]], lengths=[[0, 10], [10, 0]], conduction_speed=2.0)
    >>> delays_in_steps(net, 0.1).tolist()
    [[0, 50], [50, 0]]
    """
    try:
        step = float(dt)
    except (TypeError, ValueError):
        step = math.nan
    if not (math.isfinite(step) and step > 0):
        raise SpecError(f"dt must be a positive number; got {dt!r}")
    n = network.number_of_nodes or 1
    lengths = network.length_matrix()
    if lengths is None:
        return np.zeros((n, n), dtype=np.int64)
    return np.rint(lengths / network.conduction_speed / step).astype(np.int64)


class Edges(NamedTuple):
    """The nonzero-weight edges of a network, sorted by target then source (CSR order).

    ``targets[k]`` receives from ``sources[k]`` with weight ``weights[k]`` over a tract of
    ``lengths[k]`` (0 without lengths).
    """

    targets: np.ndarray
    sources: np.ndarray
    weights: np.ndarray
    lengths: np.ndarray

    def indptr(self, n: int) -> np.ndarray:
        """CSR row pointers: edges into node ``i`` are ``indptr[i]:indptr[i + 1]``.

        Examples
        --------
        >>> edges(from_matrices([[0, 1], [0, 0]])).indptr(2).tolist()
        [0, 1, 1]
        """
        counts = np.bincount(self.targets, minlength=n)
        return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def edges(network: Network) -> Edges:
    """The nonzero weights of ``network`` as flat arrays (targets, sources, weights, lengths),
    from its dense matrices or its edge list (``Network.edges``, in time and memory
    proportional to the edges), in the same order for both.

    Examples
    --------
    >>> net = from_matrices([[0, 0, 5], [1, 0, 0], [0, 2, 0]], lengths=np.full((3, 3), 7.0))
    >>> targets, sources, weights, lengths = edges(net)
    >>> targets.tolist(), sources.tolist(), weights.tolist(), lengths.tolist()
    ([0, 1, 2], [2, 0, 1], [5.0, 1.0, 2.0], [7.0, 7.0, 7.0])
    """
    n = network.number_of_nodes or 1
    if network.edges is not None:  # the edge list: no n x n array on the way
        sources, targets, weights, lengths = network.edges.arrays()
        keep = np.flatnonzero(weights)
        keep = keep[np.lexsort((sources[keep], targets[keep]))]
        ell = lengths[keep] if lengths.size else np.zeros(keep.size)
        return Edges(targets[keep], sources[keep], weights[keep], ell)
    if network.weights is None:
        empty = np.zeros(0)
        return Edges(empty.astype(np.int64), empty.astype(np.int64), empty, empty)
    w = np.asarray(network.weights, dtype=float).reshape(n, n)
    targets, sources = np.nonzero(w)  # row-major: sorted by target, then source
    ell = (
        np.asarray(network.lengths, dtype=float)[targets, sources]
        if network.lengths is not None
        else np.zeros(len(targets))
    )
    return Edges(targets.astype(np.int64), sources.astype(np.int64), w[targets, sources], ell)
