"""Sparse connectomes: ``scipy.sparse`` matrices (or dense ones) to the edge list of a Network.

:func:`edge_columns` keeps a sparse matrix sparse: the edges are read from its CSR form, the
lengths only at those edges, so nothing of size ``n x n`` is allocated. :func:`sparse_npz`
reads the arrays of a ``scipy.sparse.save_npz`` file back into a matrix without unpickling.

Examples
--------
>>> import scipy.sparse as sp
>>> w = sp.csr_array(([2.0, 1.0], ([0, 2], [1, 0])), shape=(3, 3))
>>> n, columns = edge_columns(w, sp.csr_array(([7.0, 8.0], ([0, 2], [1, 0])), shape=(3, 3)))
>>> n, columns
(3, {'sources': [1, 0], 'targets': [0, 2], 'weights': [2.0, 1.0], 'lengths': [7.0, 8.0]})
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from brainspec.errors import SpecError
from brainspec.network.connectome import _at, _lengths_matrix, _matrix, _real_array

__all__ = ["edge_columns", "is_sparse", "sparse_npz"]

#: the arrays of a ``scipy.sparse.save_npz`` file, by its ``format`` entry
_SAVED = {"csr": ("data", "indices", "indptr"), "csc": ("data", "indices", "indptr")}
_SAVED["coo"] = ("data", "row", "col")


def is_sparse(value: Any) -> bool:
    """Whether ``value`` is a ``scipy.sparse`` matrix or array (scipy is not imported for a
    value that is not one).

    >>> import numpy as np, scipy.sparse as sp
    >>> is_sparse(sp.coo_matrix(np.eye(2))), is_sparse(np.eye(2))
    (True, False)
    """
    return type(value).__module__.startswith("scipy.sparse") and hasattr(value, "tocsr")


def _position(matrix, k: int) -> tuple[int, int]:
    """The row and column of the ``k``-th stored entry of a CSR array."""
    return int(np.searchsorted(matrix.indptr, k, side="right") - 1), int(matrix.indices[k])


def _sparse_csr(name: str, value: Any, origin: str | None):
    """``value`` as a square CSR array of finite reals with its duplicates summed (a copy)."""
    import scipy.sparse as sp

    at = _at(origin)
    if value.ndim != 2 or value.shape[0] != value.shape[1]:
        raise SpecError(
            f"{at}{name} must be a square n x n matrix; got shape {value.shape}",
            hint="weights[i, j] is the edge from node j to node i: one row and column per node",
        )
    _real_array(name, np.empty(0, value.dtype), origin)  # refuses complex numbers, dates, ...
    matrix = sp.csr_array(value, dtype=float, copy=True)
    matrix.sum_duplicates()  # also sorts each row's columns
    bad = np.flatnonzero(~np.isfinite(matrix.data))
    if bad.size:
        i, j = _position(matrix, bad[0])
        raise SpecError(
            f"{at}{name}[{i}][{j}] is {matrix.data[bad[0]]}; every entry must be finite "
            f"({bad.size} non-finite stored entr{'y' if bad.size == 1 else 'ies'} in all)",
            hint="leave a missing connection out of the sparse matrix instead of a NaN",
        )
    return matrix


def _lengths_at(lengths: Any, targets, sources, n: int, origin: str | None) -> np.ndarray:
    """The tract lengths at the edges ``(targets[k], sources[k])`` (0 where not stored)."""
    if not is_sparse(lengths):
        return _lengths_matrix(lengths, (n, n), origin)[targets, sources]
    at = _at(origin)
    matrix = _sparse_csr("lengths", lengths, origin)
    if matrix.shape != (n, n):
        raise SpecError(
            f"{at}lengths has shape {matrix.shape} but weights has shape {(n, n)}",
            hint="give one tract length per weight (same n x n shape)",
        )
    negative = np.flatnonzero(matrix.data < 0)
    if negative.size:
        i, j = _position(matrix, negative[0])
        raise SpecError(
            f"{at}lengths[{i}][{j}] is negative ({matrix[i, j]}); tract lengths are >= 0 "
            f"({len(negative)} negative entr{'y' if len(negative) == 1 else 'ies'} in all)"
        )
    return np.asarray(matrix[targets, sources], dtype=float).ravel()


def edge_columns(
    weights: Any,
    lengths: Any = None,
    *,
    zero_diagonal: bool = False,
    origin: Mapping[str, str] | None = None,
) -> tuple[int, dict[str, list]]:
    """``(n, columns)``: the number of nodes and the :class:`~brainspec.schema.EdgeList`
    columns of a weight matrix (``scipy.sparse`` or dense, ``[i, j]``: edge ``j -> i``), in
    CSR order, without its zero weights; ``lengths`` (sparse or dense) are read at the edges.

    >>> edge_columns([[0, 3], [0, 0]], zero_diagonal=True)
    (2, {'sources': [1], 'targets': [0], 'weights': [3.0]})
    """
    where = dict(origin or {})
    at = _at(where.get("weights"))
    if is_sparse(weights):
        w = _sparse_csr("weights", weights, where.get("weights"))
    else:
        import scipy.sparse as sp

        w = sp.csr_array(_matrix("weights", weights, origin=where.get("weights")))
    n = w.shape[0]
    if n == 0:
        raise SpecError(f"{at}weights is empty (0 x 0); a network needs at least one node")
    w.eliminate_zeros()
    targets = np.repeat(np.arange(n, dtype=np.int64), np.diff(w.indptr))
    sources, values = w.indices.astype(np.int64), w.data
    if zero_diagonal:
        keep = targets != sources
        targets, sources, values = targets[keep], sources[keep], values[keep]
    columns = {"sources": sources.tolist(), "targets": targets.tolist(), "weights": values.tolist()}
    if lengths is not None:
        columns["lengths"] = _lengths_at(
            lengths, targets, sources, n, where.get("lengths")
        ).tolist()
    return n, columns


def sparse_npz(arrays: Mapping[str, np.ndarray], where: str):
    """The matrix of a ``scipy.sparse.save_npz`` file from its arrays (``format``, ``shape``,
    ``data`` and ``indices``/``indptr`` or ``row``/``col``), or None when they are not one.

    >>> import numpy as np
    >>> m = sparse_npz({"format": np.asarray(b"coo"), "shape": np.array([2, 2]),
    ...                 "data": np.array([1.0]), "row": np.array([0]), "col": np.array([1])}, "w")
    >>> m.toarray().tolist()
    [[0.0, 1.0], [0.0, 0.0]]
    """
    if "format" not in arrays or "shape" not in arrays:
        return None
    import scipy.sparse as sp

    kind = arrays["format"].item()
    kind = kind.decode("ascii", "replace") if isinstance(kind, bytes) else str(kind)
    if kind not in _SAVED or any(key not in arrays for key in _SAVED[kind]):
        raise SpecError(
            f"{where}: a scipy.sparse file of format {kind!r} is not read",
            hint="save the matrix in CSR, CSC or COO form with scipy.sparse.save_npz",
        )
    shape = tuple(int(k) for k in np.asarray(arrays["shape"]).ravel())
    data, first, second = (arrays[key] for key in _SAVED[kind])
    try:
        if kind == "coo":
            return sp.coo_array((data, (first, second)), shape=shape)
        build = sp.csr_array if kind == "csr" else sp.csc_array
        return build((data, first, second), shape=shape)
    except (ValueError, TypeError) as err:
        raise SpecError(
            f"{where}: not a valid scipy.sparse {kind} matrix ({err})",
            hint="the file is damaged or truncated: copy or download it again",
        ) from None
