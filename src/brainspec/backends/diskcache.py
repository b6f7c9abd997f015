"""Where compiled backends keep their kernels between processes, and how they write them.

The root is ``$BRAINSPEC_CACHE_DIR``, else ``$XDG_CACHE_HOME/brainspec``, else
``~/.cache/brainspec``; each backend has a folder of its own in it (``numba/``, ``llvm/``). Files
are written once and atomically (a temporary file renamed), so processes sharing a cache (Dask
workers) never read half a file.

Examples
--------
>>> import os, tempfile
>>> os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp()
>>> path = backend_dir("llvm") / "demo.o"
>>> write_once(path, b"object code")
>>> path.read_bytes()
b'object code'
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["backend_dir", "write_once"]


def backend_dir(backend: str) -> Path:
    """The cache folder of ``backend`` (see the module docstring; not created here)."""
    root = os.environ.get("BRAINSPEC_CACHE_DIR")
    if not root:
        base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
        root = Path(base) / "brainspec"
    return Path(root) / backend


def write_once(path: Path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` unless it holds it already, atomically (temp file + rename).

    A file that already holds ``data`` is left alone (numba stamps its cache by the module
    file's modification time). Raises ``OSError`` where the folder cannot be written.
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    with contextlib.suppress(OSError):
        if path.read_bytes() == raw:
            return
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}-", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
