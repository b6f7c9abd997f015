"""Read connectomes from NPZ archives (``numpy.savez``), without unpickling anything.

Each ``.npy`` entry is read from its header and bytes: arrays of Python objects are refused,
and an array whose header declares more than its entry holds is never allocated.
"""

from __future__ import annotations

import zipfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from brainspec.budget import array_bytes, check_memory, format_bytes
from brainspec.errors import SpecError
from brainspec.io.yaml import decode_text
from brainspec.network.connectome import from_matrices
from brainspec.network.files import BOMB, DAMAGED, open_zip, reading
from brainspec.network.sparse import is_sparse, sparse_npz

if TYPE_CHECKING:
    from brainspec.schema.network import Network

__all__ = ["from_npz"]


def _npy_header(entry, what: str) -> tuple[tuple[int, ...], bool, np.dtype]:
    """``(shape, fortran_order, dtype)`` from the header of an ``.npy`` stream."""
    readers = {
        (1, 0): np.lib.format.read_array_header_1_0,
        (2, 0): np.lib.format.read_array_header_2_0,
    }
    version = np.lib.format.read_magic(entry)
    if version not in readers:
        raise SpecError(
            f"cannot read {what}: .npy format version {version[0]}.{version[1]} is not read",
            hint="save it again with numpy.savez",
        )
    return readers[version](entry)


def _npy_entry(archive: zipfile.ZipFile, info: zipfile.ZipInfo, what: str) -> np.ndarray:
    """One array of an NPZ archive, read from its header and bytes: arrays of Python objects
    (pickles) are refused, and an array larger than its entry is never allocated."""
    check_memory(info.file_size, f"reading {what}", fix=BOMB)
    with reading(what), archive.open(info) as entry:
        shape, fortran, dtype = _npy_header(entry, what)
        if dtype.hasobject:
            raise SpecError(
                f"cannot read {what}: it holds Python objects (pickled data), which are not loaded",
                hint="save numbers and strings only, e.g. labels=np.asarray(names, dtype=str)",
            )
        nbytes = array_bytes(shape, dtype.itemsize)
        if nbytes > info.file_size:
            raise SpecError(
                f"cannot read {what}: its header declares {shape} x {dtype} "
                f"({format_bytes(nbytes)}), more than the entry holds "
                f"({format_bytes(info.file_size)})",
                hint=DAMAGED,
            )
        data = entry.read(nbytes)
        if len(data) != nbytes:
            raise SpecError(f"cannot read {what}: the array data end early", hint=DAMAGED)
        return np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")


def _npz_arrays(path: Path) -> dict[str, np.ndarray]:
    """The arrays of an ``.npz`` archive by name."""
    archive = open_zip(
        path,
        "cannot read the NPZ file",
        hint="it is not an NPZ archive, or a damaged one: write it with "
        "numpy.savez(path, weights=..., lengths=...)",
    )
    with archive:
        return {
            info.filename[: -len(".npy")]: _npy_entry(
                archive, info, f"the NPZ file '{path}', array '{info.filename[: -len('.npy')]}'"
            )
            for info in archive.infolist()
            if info.filename.endswith(".npy")
        }


def _text_item(item: Any, where: str) -> str:
    return decode_text(item, where) if isinstance(item, bytes) else str(item)


def _npz_labels(array: np.ndarray, where: str) -> list[str]:
    if array.ndim != 1:
        raise SpecError(
            f"{where}: labels must be a 1-d array of names, one per node; got shape {array.shape}",
            hint="save them as labels=np.asarray(names, dtype=str)",
        )
    return [_text_item(item, where) for item in array.tolist()]


def _npz_source(array: np.ndarray, where: str) -> str:
    if array.ndim != 0 or array.dtype.kind not in "US":
        raise SpecError(
            f"{where}: source must be one string; got {array.dtype} values of shape {array.shape}",
            hint="save it as source=np.asarray('where the data come from, licence')",
        )
    return _text_item(array.item(), where)


def _sparse_or_arrays(path: Path) -> dict[str, Any]:
    """The arrays of an ``.npz``; a ``scipy.sparse.save_npz`` file is ``{"weights": matrix}``."""
    arrays = _npz_arrays(path)
    matrix = sparse_npz(arrays, f"the NPZ file '{path}'")
    return arrays if matrix is None else {"weights": matrix}


def from_npz(
    path: str | Path,
    conduction_speed: float = 3.0,
    source: str | None = None,
    *,
    lengths_path: str | Path | None = None,
    sparse: bool | None = None,
) -> Network:
    """A network from an ``.npz`` with ``weights`` and optional ``lengths`` (or
    ``tract_lengths``), ``labels`` (or ``region_labels``) and ``centres``; a ``source`` entry,
    if any, is used as the source text. Only numeric and string arrays are read (no pickles).

    A file written by ``scipy.sparse.save_npz`` is read as the weights and stays sparse (the
    network holds its edges); ``lengths_path`` names a second file with the lengths (another
    ``save_npz`` file, or an ``.npz`` with ``lengths``). ``sparse=True`` keeps dense weights as
    an edge list too (see :func:`~brainspec.network.connectome.from_matrices`).

    Examples
    --------
    >>> import pathlib, tempfile, numpy as np, scipy.sparse as sp
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> sp.save_npz(folder / "w.npz", sp.csr_array(np.array([[0.0, 2.0], [1.0, 0.0]])))
    >>> from_npz(folder / "w.npz").edges.weights
    [2.0, 1.0]
    """
    path = Path(path)
    arrays = _sparse_or_arrays(path)
    if lengths_path is not None:
        more = _sparse_or_arrays(Path(lengths_path))
        found = next((k for k in ("weights", "lengths", "tract_lengths") if k in more), None)
        if found is None or (found == "weights" and not is_sparse(more[found])):
            raise SpecError(
                f"'{lengths_path}' has no 'lengths' array and is no scipy.sparse file",
                hint="write it with scipy.sparse.save_npz, or numpy.savez(path, lengths=...)",
            )
        arrays["lengths"] = more[found]
    if "weights" not in arrays:
        raise SpecError(
            f"'{path}' has no 'weights' array (it has: {', '.join(sorted(arrays)) or 'nothing'})",
            hint="write it with numpy.savez(path, weights=..., lengths=...)",
        )

    def first(*names: str) -> str | None:
        return next((k for k in names if k in arrays), None)

    def where(key: str | None) -> str:
        return f"{path}:{key}" if key else ""

    lengths, labels, centres = (
        first("lengths", "tract_lengths"),
        first("labels", "region_labels"),
        first("centres", "centers"),
    )
    text = first("source")
    if lengths_path is not None:
        lengths, where_lengths = "lengths", str(lengths_path)
    else:
        where_lengths = where(lengths)
    return from_matrices(
        arrays["weights"],
        lengths=None if lengths is None else arrays[lengths],
        labels=None if labels is None else _npz_labels(arrays[labels], where(labels)),
        centres=None if centres is None else arrays[centres],
        conduction_speed=conduction_speed,
        source=source
        or (_npz_source(arrays[text], where(text)) if text else f"NPZ file '{path.name}'"),
        origin={
            "weights": where("weights"),
            "lengths": where_lengths,
            "labels": where(labels),
            "centres": where(centres),
        },
        sparse=sparse,
    )
