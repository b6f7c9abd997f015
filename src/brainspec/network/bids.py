"""Read connectomes from BIDS connectivity (BEP017) ``*_relmat.dense.tsv`` files.

The matrix is a tab-separated text table (:mod:`brainspec.network.tables`); its JSON sidecar
gives node labels (through ``NodeFiles``) and the source text, and a sibling ``meas-`` file
that names a length gives the lengths.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from brainspec.errors import SpecError
from brainspec.network.connectome import from_matrices
from brainspec.network.files import read_text
from brainspec.network.tables import node_names, read_table

if TYPE_CHECKING:
    from brainspec.schema.network import Network

__all__ = ["from_bids"]


def _bids_sidecar(path: Path) -> tuple[dict, Path | None]:
    stem = re.sub(r"(\.dense)?\.tsv(\.gz)?$", "", path.name)
    for name in (f"{stem}.json", f"{stem}.dense.json"):
        candidate = path.with_name(name)
        if not candidate.is_file():
            continue
        text = read_text(candidate, "sidecar")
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
        labels = _node_file_labels(read_text(candidate, "node"), str(candidate))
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
    sparse: bool | None = None,
) -> Network:
    """A network from a BIDS connectivity (BEP017) ``*_relmat.dense.tsv`` and its sidecar
    (``sparse=True``: the connectome kept as an edge list, ``Network.edges``).

    The TSV is an ``n x n`` tab-separated matrix; a header row of names gives the labels.
    The JSON sidecar (``<stem>_relmat.json``, or ``<stem>_relmat.dense.json``) is optional; its
    ``NodeFiles`` (a TSV with a ``label`` or ``name`` column) give labels when the matrix has no
    header, and its ``RelationshipMeasure``, ``Description``, ``Sources`` and ``License`` go
    into ``source``. Without ``lengths_path``, a sibling file whose ``meas-`` entity names a
    length (``meas-tractLength``, ``meas-length``, ...) is used for the lengths.
    """
    path = Path(path)
    table = read_table(read_text(path, "relmat"), str(path), "\t")
    names = node_names(table, str(path))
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
        text = read_text(lengths_path, "lengths")
        lengths = read_table(text, str(lengths_path), "\t").values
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
        sparse=sparse,
    )
