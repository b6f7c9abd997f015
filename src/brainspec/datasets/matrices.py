"""One array from a file: MATLAB ``.mat``, numpy ``.npy`` or text (CSV, TSV, whitespace).

Nothing is unpickled (``.npy`` with ``allow_pickle=False``) and a ``.mat`` file's variable must
be a numeric array. Errors name the file and what was expected of it.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> np.save(folder / "sc.npy", np.eye(3))
>>> read_array(folder / "sc.npy", "weights").shape
(3, 3)
>>> _ = (folder / "sc.csv").write_text("0,1\\n1,0\\n")
>>> read_array(folder / "sc.csv", "weights").tolist()
[[0.0, 1.0], [1.0, 0.0]]
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from brainspec.errors import SpecError
from brainspec.network.files import read_text
from brainspec.network.tables import read_table

__all__ = ["read_array"]

SUFFIXES = (".mat", ".npy", ".csv", ".tsv", ".txt")


def read_array(path: str | Path, what: str, key: str | None = None) -> np.ndarray:
    """The numbers of the ``what`` file at ``path``; ``key`` names the variable of a ``.mat``
    file that holds several."""
    path = Path(path)
    suffix = path.suffix.lower()
    if not path.exists():
        raise SpecError(f"the {what} file '{path}' does not exist", hint="check the path")
    if suffix == ".mat":
        return _mat(path, what, key)
    if suffix == ".npy":
        try:
            values = np.load(path, allow_pickle=False)
        except ValueError as err:
            raise SpecError(f"cannot read the {what} file '{path}': {err}") from None
    elif suffix in (".csv", ".tsv", ".txt") or path.name.endswith((".gz", ".bz2")):
        values = read_table(read_text(path, what), f"the {what} file '{path}'").values
    else:
        raise SpecError(
            f"the {what} file '{path}' is neither MATLAB, numpy nor text",
            hint=f"give a file ending in one of {', '.join(SUFFIXES)}",
        )
    values = np.asarray(values, dtype=float)
    if not np.isfinite(values).all():
        raise SpecError(f"the {what} file '{path}' holds a value that is not a finite number")
    return values


def _mat(path: Path, what: str, key: str | None) -> np.ndarray:
    from scipy.io import loadmat

    try:
        content = loadmat(path)
    except (ValueError, NotImplementedError, OSError) as err:
        raise SpecError(
            f"cannot read the {what} file '{path}' as a MATLAB file: {err}",
            hint="MATLAB files up to version 7.2 are read (save with -v7)",
        ) from None
    names = [name for name in content if not name.startswith("__")]
    if key is None:
        if len(names) != 1:
            raise SpecError(
                f"the {what} file '{path}' holds {len(names)} variables ({', '.join(names)})",
                hint="name the one to read (key=...)",
            )
        key = names[0]
    if key not in content:
        raise SpecError(f"the {what} file '{path}' has no variable '{key}' ({', '.join(names)})")
    values = content[key]
    if not isinstance(values, np.ndarray) or values.dtype.kind not in "fiub":
        raise SpecError(f"the variable '{key}' of the {what} file '{path}' is not numbers")
    return values.astype(float)
