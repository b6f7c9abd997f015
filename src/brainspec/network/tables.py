"""Parse text matrices: numbers with an optional header row and first column of names.

Lines that are blank or start with ``#`` are skipped; the delimiter is given or sniffed (tab,
comma, semicolon, bar, else whitespace). A cell that is not a number, rows of different
lengths and a header that does not fit the columns are refused with a
:class:`~brainspec.SpecError` naming the file, line and column.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from brainspec.errors import SpecError

__all__ = ["Table", "data_lines", "is_number", "node_names", "read_table"]

_NUMBERS = (
    "a matrix file holds numbers, with at most one row of names on top and one column of "
    "names on the left"
)


class Table(NamedTuple):
    """A text matrix: the numbers, and the names of its columns and of its rows (or None)."""

    values: np.ndarray
    columns: list[str] | None
    rows: list[str] | None


def is_number(text: str) -> bool:
    """Whether ``text`` reads as a number (what :func:`float` accepts)."""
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


def data_lines(text: str) -> list[tuple[int, str]]:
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
            column, cell = next((k, c) for k, c in enumerate(cells, 1) if not is_number(c))
            empty = " (an empty cell)" if not cell else ""
            raise SpecError(
                f"{where} line {number}, column {column}: {cell!r} is not a number{empty}",
                hint=_NUMBERS,
            ) from None
    return np.asarray(values, dtype=float)


def read_table(text: str, where: str, delimiter: str | None = None) -> Table:
    """Parse a text matrix, with the names of a header row and of a first column if it has them.

    A row is a header only when none of its cells is a number, and the first column holds names
    only when no row starts with a number: a row or column that mixes names and numbers (such as
    ``0,a``) is an error, never half a header.
    """
    lines = data_lines(text)
    if not lines:
        raise SpecError(f"{where}: no data (the file is empty)")
    delim = delimiter if delimiter is not None else _sniff(lines[-1][1])
    rows = [(number, _cells(line, delim)) for number, line in lines]
    header = None
    if not any(is_number(c) for c in rows[0][1]):
        header = rows.pop(0)[1]
    if not rows:
        raise SpecError(f"{where}: a header row but no numbers")
    row_names = None
    if all(cells and not is_number(cells[0]) for _, cells in rows):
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
    return Table(values, header, row_names)


def node_names(table: Table, where: str) -> list[str] | None:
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
