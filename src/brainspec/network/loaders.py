"""Read connectomes from files: TVB zips, CSV/TSV text, NPZ archives and BIDS relmat files.

Every loader returns a :class:`brainspec.schema.Network` through
:func:`~brainspec.network.connectome.from_matrices`, so the same checks apply, and records the
file it read in ``Network.source``. Matrices are ``weights[i, j]`` = edge from ``j`` to ``i``
(TVB's convention); a file written the other way round needs ``.T`` first.

- :func:`from_tvb_zip` reads TVB's connectivity zip (``weights.txt``, ``tract_lengths.txt``,
  ``centres.txt`` with ``label x y z`` per line, optional ``cortical.txt``, ``hemispheres.txt``,
  ``areas.txt``, ``average_orientations.txt``; entries may sit in a folder and be ``.bz2``
  compressed) with :mod:`zipfile`, without TVB. :func:`read_tvb_zip` returns all the arrays.
- :func:`from_csv` reads a matrix per text file, any delimiter (sniffed, or given); a first row
  of names is taken as the labels, and so is a first column of names.
- :func:`from_npz` reads ``weights``, ``lengths`` (or ``tract_lengths``), ``labels`` and
  ``centres`` from one ``.npz``.
- :func:`from_bids` reads a BIDS connectivity (BEP017) ``*_relmat.dense.tsv`` matrix with its
  JSON sidecar.

Text files may be ``.bz2`` or ``.gz`` compressed, and must be UTF-8. A file that cannot be
trusted is refused with a :class:`~brainspec.SpecError` naming it (and the entry, line or
column): damaged or truncated zips and compressed files, cells that are not numbers, rows of
different lengths, NPZ arrays of Python objects (never unpickled). Nothing larger than the
memory budget (:mod:`brainspec.budget`) is decompressed or read: a zip entry's declared size,
an ``.npy`` header's shape and a decompressed stream are checked before they are read in full.

Examples
--------
>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "w.csv"
>>> _ = path.write_text("0,a\\nb,0\\n")
>>> try:
...     from_csv(path)
... except SpecError as err:
...     print(err.message.replace(str(path.parent), "folder"))
folder/w.csv line 1, column 2: 'a' is not a number
"""

from __future__ import annotations

import bz2
import contextlib
import functools
import io
import json
import lzma
import re
import zipfile
import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from brainspec.budget import ENVIRONMENT, array_bytes, check_memory, format_bytes, memory_limit
from brainspec.errors import SpecError
from brainspec.io.yaml import decode_text
from brainspec.network.connectome import distances, from_matrices

if TYPE_CHECKING:
    from brainspec.schema.network import Network

__all__ = ["from_bids", "from_csv", "from_npz", "from_tvb_zip", "read_tvb_zip"]

#: TVB zip entry names (basename prefixes) per array, in order of preference
_TVB_FILES = {
    "weights": ("weights",),
    "tract_lengths": ("tract_lengths", "tract"),
    "centres": ("centres", "centers"),
    "cortical": ("cortical",),
    "hemispheres": ("hemispheres", "hemisphere"),
    "areas": ("areas",),
    "orientations": ("average_orientations", "orientation"),
}

#: the TVB arrays with one row per region (besides the labels)
_PER_REGION = ("centres", "cortical", "hemispheres", "areas", "orientations")

#: decompressors by file suffix (all streams of a file are read)
_DECOMPRESSORS = {
    ".bz2": bz2.BZ2Decompressor,
    ".gz": functools.partial(zlib.decompressobj, wbits=31),
}

#: what zipfile, the decompressors and numpy's .npy header reader raise for damaged data
_DAMAGED_DATA = (
    zipfile.BadZipFile,
    zlib.error,
    lzma.LZMAError,
    EOFError,
    OSError,
    RuntimeError,
    NotImplementedError,
    ValueError,
)

_DAMAGED = "the file is damaged or truncated: copy or download it again"
_BOMB = "check the file (an entry this large may be a zip bomb)"
_NUMBERS = (
    "a matrix file holds numbers, with at most one row of names on top and one column of "
    "names on the left"
)


class _Table(NamedTuple):
    """A text matrix: the numbers, and the names of its columns and of its rows (or None)."""

    values: np.ndarray
    columns: list[str] | None
    rows: list[str] | None


# -- reading bytes -----------------------------------------------------------------------------


@contextlib.contextmanager
def _reading(what: str) -> Iterator[None]:
    """Turn what damaged data raise while ``what`` is read into a SpecError naming it."""
    try:
        yield
    except SpecError:
        raise
    except _DAMAGED_DATA as err:
        raise SpecError(f"cannot read {what}: {err}", hint=_DAMAGED) from None


def _decompress(raw: bytes, suffix: str, what: str) -> bytes:
    """``raw`` decompressed (every stream), never more than the memory budget.

    >>> import bz2
    >>> _decompress(bz2.compress(b"0 1") + bz2.compress(b"\\n1 0"), ".bz2", "w.txt.bz2")
    b'0 1\\n1 0'
    >>> _decompress(bz2.compress(b"0 1")[:-4], ".bz2", "the file 'w.txt.bz2'")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: cannot read the file 'w.txt.bz2': the compressed data end early
      hint: the file is damaged or truncated: copy or download it again
    """
    limit = memory_limit()
    parts, size = [], 0
    while raw:
        decompressor = _DECOMPRESSORS[suffix]()
        with _reading(what):
            part = decompressor.decompress(raw, max_length=limit - size + 1)
        size += len(part)
        if size > limit:
            raise SpecError(
                f"{what} decompresses to more than the memory budget of {format_bytes(limit)}",
                hint=f"check the file (it may be a compression bomb), or raise ${ENVIRONMENT}",
            )
        if not decompressor.eof:
            raise SpecError(f"cannot read {what}: the compressed data end early", hint=_DAMAGED)
        parts.append(part)
        raw = decompressor.unused_data
    return b"".join(parts)


def _read_text(path: str | Path, what: str) -> str:
    """The UTF-8 text of the ``what`` file (decompressed for ``.bz2`` and ``.gz``)."""
    path = Path(path)
    try:
        check_memory(path.stat().st_size, f"reading the {what} file '{path}'")
        raw = path.read_bytes()
    except OSError as err:
        raise SpecError(
            f"cannot read the {what} file '{path}': {err.strerror or err}",
            hint="check the path, and that you may read the file",
        ) from None
    if path.suffix in _DECOMPRESSORS:
        raw = _decompress(raw, path.suffix, f"the {what} file '{path}'")
    return decode_text(raw, str(path))


def _open_zip(path: Path, failure: str, hint: str) -> zipfile.ZipFile:
    """The zip archive at ``path``; ``failure`` starts the message when it cannot be opened."""
    try:
        return zipfile.ZipFile(path)
    except OSError as err:
        raise SpecError(
            f"{failure} '{path}': {err.strerror or err}", hint="check the path to the file"
        ) from None
    except _DAMAGED_DATA as err:
        raise SpecError(f"{failure} '{path}': {err}", hint=hint) from None


def _read_entry(archive: zipfile.ZipFile, info: zipfile.ZipInfo, what: str) -> bytes:
    """The bytes of one zip entry: its declared size is checked against the memory budget,
    and never more than one byte beyond that size is read."""
    check_memory(info.file_size, f"reading {what}", fix=_BOMB)
    with _reading(what), archive.open(info) as entry:
        data = entry.read(info.file_size + 1)
    if len(data) != info.file_size:
        raise SpecError(
            f"cannot read {what}: it holds {len(data)} bytes, but the zip says {info.file_size}",
            hint=_DAMAGED,
        )
    return data


# -- text tables -------------------------------------------------------------------------------


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _sniff(line: str) -> str | None:
    for delimiter in ("\t", ",", ";", "|"):
        if delimiter in line:
            return delimiter
    return None  # whitespace


def _data_lines(text: str) -> list[tuple[int, str]]:
    """``(line number, line)`` of the lines that are neither blank nor ``#`` comments."""
    return [
        (number, line)
        for number, line in enumerate(text.splitlines(), 1)
        if line.strip() and not line.lstrip().startswith("#")
    ]


def _cells(line: str, delimiter: str | None) -> list[str]:
    parts = line.split(delimiter) if delimiter else line.split()
    return [c.strip().strip('"').strip("'") for c in parts]


def _check_widths(rows: list[tuple[int, list[str]]], where: str) -> None:
    first, width = rows[0][0], len(rows[0][1])
    for number, cells in rows:
        if len(cells) != width:
            raise SpecError(
                f"{where}: rows have different numbers of values "
                f"(line {number} has {len(cells)}, line {first} has {width})",
                hint="every row needs one value per column; check the delimiter",
            )


def _numbers(rows: list[tuple[int, list[str]]], where: str) -> np.ndarray:
    """The cells as floats; the first cell that is not a number is named by line and column."""
    values = []
    for number, cells in rows:
        try:
            values.append([float(c) for c in cells])
        except ValueError:
            column, cell = next((k, c) for k, c in enumerate(cells, 1) if not _is_number(c))
            empty = " (an empty cell)" if not cell else ""
            raise SpecError(
                f"{where} line {number}, column {column}: {cell!r} is not a number{empty}",
                hint=_NUMBERS,
            ) from None
    return np.asarray(values, dtype=float)


def _read_table(text: str, where: str, delimiter: str | None = None) -> _Table:
    """Parse a text matrix, with the names of a header row and of a first column if it has them.

    A row is a header only when none of its cells is a number, and the first column holds names
    only when no row starts with a number: a row or column that mixes names and numbers (such as
    ``0,a``) is an error, never half a header.
    """
    lines = _data_lines(text)
    if not lines:
        raise SpecError(f"{where}: no data (the file is empty)")
    delim = delimiter if delimiter is not None else _sniff(lines[-1][1])
    rows = [(number, _cells(line, delim)) for number, line in lines]
    header = None
    if not any(_is_number(c) for c in rows[0][1]):
        header = rows.pop(0)[1]
    if not rows:
        raise SpecError(f"{where}: a header row but no numbers")
    row_names = None
    if all(cells and not _is_number(cells[0]) for _, cells in rows):
        row_names = [cells[0] for _, cells in rows]
        rows = [(number, cells[1:]) for number, cells in rows]
    _check_widths(rows, where)
    values = _numbers(rows, where)
    if header is not None and row_names is not None and len(header) == values.shape[1] + 1:
        header = header[1:]  # the corner cell above the row names
    if header is not None and len(header) != values.shape[1]:
        raise SpecError(
            f"{where}: the header row has {len(header)} names for {values.shape[1]} columns"
        )
    return _Table(values, header, row_names)


def _node_names(table: _Table, where: str) -> list[str] | None:
    """The node labels of a square matrix's table: its column names or its row names, which
    must then agree (the nodes must come in the same order along both axes)."""
    columns, rows = table.columns, table.rows
    if columns is None or rows is None or len(columns) != len(rows):
        return columns if columns is not None else rows  # not square: from_matrices says so
    k = next((k for k, (c, r) in enumerate(zip(columns, rows, strict=True)) if c != r), None)
    if k is not None:
        raise SpecError(
            f"{where}: the row names and the column names differ (name {k + 1}: row "
            f"{rows[k]!r}, column {columns[k]!r})",
            hint="weights[i, j] pairs row i with column j: list the nodes in the same order "
            "along both axes",
        )
    return columns


# -- TVB ---------------------------------------------------------------------------------------


def _zip_entry(archive: zipfile.ZipFile, prefixes: tuple[str, ...]) -> str | None:
    names = [n for n in archive.namelist() if not n.endswith("/") and not n.startswith("__MACOSX")]
    for prefix in prefixes:
        for name in names:
            if name.rsplit("/", 1)[-1].lower().startswith(prefix):
                return name
    return None


def _tvb_text(archive: zipfile.ZipFile, name: str, path: Path) -> str:
    what = f"the TVB connectivity zip '{path}', entry '{name}'"
    raw = _read_entry(archive, archive.getinfo(name), what)
    suffix = Path(name).suffix
    if suffix in _DECOMPRESSORS:
        raw = _decompress(raw, suffix, what)
    return decode_text(raw, f"{path}:{name}")


def _tvb_centres(text: str, where: str) -> tuple[list[str], np.ndarray]:
    """The labels and ``n x 3`` positions of TVB's ``centres.txt`` (``label x y z`` lines)."""
    labels, xyz = [], []
    for number, line in enumerate(text.splitlines(), 1):
        tokens = line.split()
        if not tokens or tokens[0].startswith("#"):
            continue
        if len(tokens) < 4 or not all(_is_number(t) for t in tokens[1:4]):
            raise SpecError(f"{where} line {number}: expected 'label x y z'")
        labels.append(tokens[0])
        xyz.append([float(t) for t in tokens[1:4]])
    if not labels:
        raise SpecError(f"{where}: no data (the entry is empty)")
    centres = np.asarray(xyz, dtype=float)
    _check_finite(centres, where)
    return labels, centres


def _check_finite(values: np.ndarray, where: str) -> None:
    """Every entry of a TVB array is finite; the first that is not is named by row and column.

    >>> _check_finite(np.array([[0.0, 1.0], [np.nan, 0.0]]), "c.zip:weights.txt")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: c.zip:weights.txt row 2, column 1: nan; every entry must be finite (1 non-finite in all)
      hint: write 0 for a missing weight or length (no connection)
    """
    bad = np.argwhere(~np.isfinite(values))
    if bad.size:
        index = tuple(int(k) for k in bad[0])
        column = f", column {index[1] + 1}" if len(index) > 1 else ""
        raise SpecError(
            f"{where} row {index[0] + 1}{column}: {values[index]}; every entry must be finite "
            f"({len(bad)} non-finite in all)",
            hint="write 0 for a missing weight or length (no connection)",
        )


def _tvb_numbers(text: str, where: str, key: str) -> np.ndarray:
    """A TVB array (a matrix for weights, lengths and orientations, else one value per line);
    ``cortical`` and ``hemispheres`` must hold 0 or 1 and become bool arrays."""
    if not _data_lines(text):
        raise SpecError(f"{where}: no data (the entry is empty)")
    ndmin = 2 if key in ("weights", "tract_lengths", "orientations") else 1
    try:
        values = np.loadtxt(io.StringIO(text), dtype=float, ndmin=ndmin)
    except ValueError as err:
        raise SpecError(
            f"{where}: not a table of numbers ({str(err).split(';')[0]})",
            hint="one row per line, numbers separated by spaces",
        ) from None
    _check_finite(values, where)
    if key not in ("cortical", "hemispheres"):
        return values
    if not np.isin(values, (0, 1)).all():
        raise SpecError(
            f"{where}: expected 0 or 1 per region, got {values[~np.isin(values, (0, 1))][0]}"
        )
    return values.astype(bool)


def _check_regions(out: dict[str, Any], origin: dict[str, str]) -> None:
    """Every per-region array of a TVB zip has one row per row of the weights."""
    n = len(out["weights"])
    for key in _PER_REGION:
        if key in out and len(out[key]) != n:
            raise SpecError(
                f"{origin[key]}: {len(out[key])} rows for the {n} regions of {origin['weights']}",
                hint="one row per region, in the order of the rows of the weights",
            )


def _read_tvb(path: Path) -> tuple[dict[str, Any], dict[str, str]]:
    """The arrays of a TVB connectivity zip, and the ``path:entry`` each was read from."""
    archive = _open_zip(
        path,
        "cannot open the TVB connectivity zip",
        hint="a TVB connectivity zip holds weights.txt, tract_lengths.txt and centres.txt; "
        "the file may be damaged: copy or download it again",
    )
    out: dict[str, Any] = {}
    origin: dict[str, str] = {}
    with archive:
        for key, prefixes in _TVB_FILES.items():
            name = _zip_entry(archive, prefixes)
            if name is None:
                continue
            text = _tvb_text(archive, name, path)
            origin[key] = where = f"{path}:{name}"
            if key == "centres":
                out["labels"], out["centres"] = _tvb_centres(text, where)
            else:
                out[key] = _tvb_numbers(text, where, key)
    if "weights" not in out:
        raise SpecError(
            f"'{path}' has no weights file",
            hint="a TVB connectivity zip holds weights.txt, tract_lengths.txt and centres.txt",
        )
    _check_regions(out, origin)
    out.setdefault("tract_lengths", None)
    return out, origin


def read_tvb_zip(path: str | Path) -> dict[str, Any]:
    """Every array in a TVB connectivity zip, by TVB's names.

    Returns
    -------
    dict
        ``weights``, ``tract_lengths`` (``None`` if absent), ``centres`` (``n x 3``), ``labels``
        (list of str) and, where present, ``cortical`` and ``hemispheres`` (bool arrays; TVB's
        ``hemispheres`` is True for the right hemisphere), ``areas``, ``orientations``.

    Raises
    ------
    SpecError
        A file that is not a zip or is damaged, without weights, with an entry that is not a
        table of finite numbers, or with a per-region entry whose rows do not match the weights.
    """
    return _read_tvb(Path(path))[0]


def from_tvb_zip(
    path: str | Path, conduction_speed: float = 3.0, source: str | None = None
) -> Network:
    """A network from a TVB connectivity zip (read with :mod:`zipfile`; TVB is not needed).

    Without ``tract_lengths.txt`` the lengths are the Euclidean distances between the centres,
    as TVB does. ``cortical``/``hemispheres``/``areas`` have no place in a Network; use
    :func:`read_tvb_zip` for them.
    """
    data, origin = _read_tvb(Path(path))
    lengths = data["tract_lengths"]
    note = ""
    if lengths is None and "centres" in data:
        lengths, note = distances(data["centres"]), "; lengths: Euclidean distances of the centres"
    return from_matrices(
        data["weights"],
        lengths=lengths,
        labels=data.get("labels"),
        centres=data.get("centres"),
        conduction_speed=conduction_speed,
        source=source or f"TVB connectivity zip '{Path(path).name}'{note}",
        origin={
            "weights": origin["weights"],
            "lengths": origin.get("tract_lengths", origin.get("centres", "")),
            "labels": origin.get("centres", ""),
            "centres": origin.get("centres", ""),
        },
    )


# -- text --------------------------------------------------------------------------------------


def from_csv(
    weights_path: str | Path,
    lengths_path: str | Path | None = None,
    labels: Any = None,
    *,
    centres: Any = None,
    delimiter: str | None = None,
    conduction_speed: float = 3.0,
    source: str | None = None,
) -> Network:
    """A network from text matrices (CSV, TSV, whitespace; optionally ``.bz2`` or ``.gz``).

    Parameters
    ----------
    weights_path, lengths_path
        One ``n x n`` matrix per file; lines starting with ``#`` are comments. A first row of
        names and a first column of names are the labels (both: they must agree).
    labels
        The node labels, or the path of a text file with one label per line; default: the
        weights file's header row (or first column) of names, if it has one.
    centres
        ``n x 3`` positions, or the path of a text file with ``x y z`` (or ``label x y z``) rows.
    delimiter
        Default: sniffed from the data (tab, comma, semicolon, bar, else whitespace).
    """
    where = str(weights_path)
    weights = _read_table(_read_text(weights_path, "weights"), where, delimiter)
    names = _node_names(weights, where)
    origin = {"weights": where, "labels": where}
    lengths = None
    if lengths_path is not None:
        origin["lengths"] = str(lengths_path)
        text = _read_text(lengths_path, "lengths")
        lengths = _read_table(text, str(lengths_path), delimiter).values
    if isinstance(labels, (str, Path)):
        origin["labels"] = str(labels)
        labels = [line.strip() for _, line in _data_lines(_read_text(labels, "labels"))]
    elif labels is not None:
        del origin["labels"]
    if isinstance(centres, (str, Path)):
        origin["centres"] = str(centres)
        centres = _read_table(_read_text(centres, "centres"), str(centres), delimiter).values
    return from_matrices(
        weights.values,
        lengths=lengths,
        labels=labels if labels is not None else names,
        centres=centres,
        conduction_speed=conduction_speed,
        source=source
        or f"text matrices '{Path(weights_path).name}'"
        + (f" and '{Path(lengths_path).name}'" if lengths_path is not None else ""),
        origin=origin,
    )


# -- NPZ ---------------------------------------------------------------------------------------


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
    check_memory(info.file_size, f"reading {what}", fix=_BOMB)
    with _reading(what), archive.open(info) as entry:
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
                hint=_DAMAGED,
            )
        data = entry.read(nbytes)
        if len(data) != nbytes:
            raise SpecError(f"cannot read {what}: the array data end early", hint=_DAMAGED)
        return np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")


def _npz_arrays(path: Path) -> dict[str, np.ndarray]:
    """The arrays of an ``.npz`` archive by name."""
    archive = _open_zip(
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


def from_npz(path: str | Path, conduction_speed: float = 3.0, source: str | None = None) -> Network:
    """A network from an ``.npz`` with ``weights`` and optional ``lengths`` (or
    ``tract_lengths``), ``labels`` (or ``region_labels``) and ``centres``; a ``source`` entry,
    if any, is used as the source text. Only numeric and string arrays are read (no pickles).
    """
    path = Path(path)
    arrays = _npz_arrays(path)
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
            "lengths": where(lengths),
            "labels": where(labels),
            "centres": where(centres),
        },
    )


# -- BIDS --------------------------------------------------------------------------------------


def _bids_sidecar(path: Path) -> tuple[dict, Path | None]:
    stem = re.sub(r"(\.dense)?\.tsv(\.gz)?$", "", path.name)
    for name in (f"{stem}.json", f"{stem}.dense.json"):
        candidate = path.with_name(name)
        if not candidate.is_file():
            continue
        text = _read_text(candidate, "sidecar")
        try:
            sidecar = json.loads(text)
        except (ValueError, RecursionError) as err:
            raise SpecError(f"the sidecar '{candidate}' is not valid JSON: {err}") from None
        if not isinstance(sidecar, dict):
            raise SpecError(
                f"the sidecar '{candidate}' must hold a JSON object ({{...}}); "
                f"got {type(sidecar).__name__}"
            )
        return sidecar, candidate
    return {}, None


def _node_file_labels(text: str, where: str) -> list[str] | None:
    """The labels of a BIDS node TSV: its ``label`` (or ``name``, ``node_label``, ``region``)
    column, or None without one."""
    rows = [(n, line.split("\t")) for n, line in enumerate(text.splitlines(), 1) if line.strip()]
    header = [h.strip().lower() for h in rows[0][1]] if rows else []
    column = next((c for c in ("label", "name", "node_label", "region") if c in header), None)
    if column is None:
        return None
    k = header.index(column)
    for number, cells in rows[1:]:
        if len(cells) <= k:
            raise SpecError(f"{where} line {number}: no {column} (column {k + 1})")
    return [cells[k].strip() for _, cells in rows[1:]]


def _bids_node_labels(sidecar: dict, folder: Path, where: str) -> tuple[list[str] | None, str]:
    """The labels from the sidecar's ``NodeFiles``, and the file they come from."""
    files = sidecar.get("NodeFiles")
    files = [files] if isinstance(files, str) else files or []
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        raise SpecError(
            f"{where}: NodeFiles must be a file name or a list of file names; got {files!r:.60}"
        )
    for entry in files:
        candidate = folder / entry
        if candidate.suffix != ".tsv" or not candidate.is_file():
            continue
        labels = _node_file_labels(_read_text(candidate, "node"), str(candidate))
        if labels is not None:
            return labels, str(candidate)
    return None, where


def from_bids(
    path: str | Path,
    lengths_path: str | Path | None = None,
    labels: Any = None,
    *,
    conduction_speed: float = 3.0,
    source: str | None = None,
) -> Network:
    """A network from a BIDS connectivity (BEP017) ``*_relmat.dense.tsv`` and its sidecar.

    The TSV is an ``n x n`` tab-separated matrix; a header row of names gives the labels.
    The JSON sidecar (``<stem>_relmat.json``, or ``<stem>_relmat.dense.json``) is optional; its
    ``NodeFiles`` (a TSV with a ``label`` or ``name`` column) give labels when the matrix has no
    header, and its ``RelationshipMeasure``, ``Description``, ``Sources`` and ``License`` go
    into ``source``. Without ``lengths_path``, a sibling file whose ``meas-`` entity names a
    length (``meas-tractLength``, ``meas-length``, ...) is used for the lengths.
    """
    path = Path(path)
    table = _read_table(_read_text(path, "relmat"), str(path), "\t")
    names = _node_names(table, str(path))
    sidecar, sidecar_path = _bids_sidecar(path)
    if lengths_path is None and (match := re.search(r"meas-([A-Za-z0-9]+)", path.name)):
        if "length" not in match.group(1).lower():
            for candidate in sorted(path.parent.glob(path.name.replace(match.group(0), "meas-*"))):
                measure = re.search(r"meas-([A-Za-z0-9]+)", candidate.name).group(1)
                if "length" in measure.lower() and candidate != path:
                    lengths_path = candidate
                    break
    origin = {"weights": str(path), "labels": str(path)}
    lengths = None
    if lengths_path is not None:
        origin["lengths"] = str(lengths_path)
        text = _read_text(lengths_path, "lengths")
        lengths = _read_table(text, str(lengths_path), "\t").values
    if labels is not None:
        del origin["labels"]
    elif names is not None:
        labels = names
    else:
        labels, origin["labels"] = _bids_node_labels(sidecar, path.parent, str(sidecar_path))
    parts = [f"BIDS relmat '{path.name}'"]
    if lengths_path is not None:
        parts.append(f"lengths '{Path(lengths_path).name}'")
    for key in ("RelationshipMeasure", "Description", "Sources", "License"):
        if sidecar.get(key):
            value = sidecar[key]
            parts.append(
                f"{key}: {', '.join(map(str, value)) if isinstance(value, list) else value}"
            )
    if sidecar_path is None:
        parts.append("no JSON sidecar")
    return from_matrices(
        table.values,
        lengths=lengths,
        labels=labels,
        conduction_speed=conduction_speed,
        source=source or "; ".join(parts),
        origin=origin,
    )
