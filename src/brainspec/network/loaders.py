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
- :func:`~brainspec.network.npz.from_npz` (in :mod:`brainspec.network.npz`) reads ``weights``,
  ``lengths`` (or ``tract_lengths``), ``labels`` and ``centres`` from one ``.npz``.
- :func:`~brainspec.network.bids.from_bids` (in :mod:`brainspec.network.bids`) reads a BIDS
  connectivity (BEP017) ``*_relmat.dense.tsv`` matrix with its JSON sidecar.

This module holds the TVB zip and text loaders; the NPZ and BIDS loaders live in their own
modules (and are imported here too), the safe reading of bytes in
:mod:`brainspec.network.files` and the parsing of text matrices in
:mod:`brainspec.network.tables`.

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

import io
import zipfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from brainspec.errors import SpecError
from brainspec.io.yaml import decode_text
from brainspec.network.connectome import distances, from_matrices
from brainspec.network.files import DECOMPRESSORS, decompress, open_zip, read_entry, read_text
from brainspec.network.tables import data_lines, is_number, node_names, read_table

if TYPE_CHECKING:
    from brainspec.schema.network import Network

__all__ = ["from_csv", "from_tvb_zip", "read_tvb_zip"]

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
    raw = read_entry(archive, archive.getinfo(name), what)
    suffix = Path(name).suffix
    if suffix in DECOMPRESSORS:
        raw = decompress(raw, suffix, what)
    return decode_text(raw, f"{path}:{name}")


def _tvb_centres(text: str, where: str) -> tuple[list[str], np.ndarray]:
    """The labels and ``n x 3`` positions of TVB's ``centres.txt`` (``label x y z`` lines)."""
    labels, xyz = [], []
    for number, line in enumerate(text.splitlines(), 1):
        tokens = line.split()
        if not tokens or tokens[0].startswith("#"):
            continue
        if len(tokens) < 4 or not all(is_number(t) for t in tokens[1:4]):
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
    if not data_lines(text):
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
    archive = open_zip(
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
    path: str | Path,
    conduction_speed: float = 3.0,
    source: str | None = None,
    *,
    sparse: bool | None = None,
) -> Network:
    """A network from a TVB connectivity zip (read with :mod:`zipfile`; TVB is not needed).

    Without ``tract_lengths.txt`` the lengths are the Euclidean distances between the centres,
    as TVB does. ``cortical``/``hemispheres``/``areas`` have no place in a Network; use
    :func:`read_tvb_zip` for them. ``sparse=True`` keeps the connectome as an edge list
    (``Network.edges``).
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
        sparse=sparse,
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
    sparse: bool | None = None,
) -> Network:
    """A network from text matrices (CSV, TSV, whitespace; optionally ``.bz2`` or ``.gz``);
    ``sparse=True`` keeps the connectome as an edge list (``Network.edges``).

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
    weights = read_table(read_text(weights_path, "weights"), where, delimiter)
    names = node_names(weights, where)
    origin = {"weights": where, "labels": where}
    lengths = None
    if lengths_path is not None:
        origin["lengths"] = str(lengths_path)
        text = read_text(lengths_path, "lengths")
        lengths = read_table(text, str(lengths_path), delimiter).values
    if isinstance(labels, (str, Path)):
        origin["labels"] = str(labels)
        labels = [line.strip() for _, line in data_lines(read_text(labels, "labels"))]
    elif labels is not None:
        del origin["labels"]
    if isinstance(centres, (str, Path)):
        origin["centres"] = str(centres)
        centres = read_table(read_text(centres, "centres"), str(centres), delimiter).values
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
        sparse=sparse,
    )
