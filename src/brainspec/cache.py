"""Where brainspec keeps what it builds once and reuses between processes.

The root is ``$BRAINSPEC_CACHE_DIR``, else ``$XDG_CACHE_HOME/brainspec``, else
``~/.cache/brainspec``; each user of it has a folder of its own there (the compiled backends'
``numba/`` and ``llvm/``, pint's parsed unit definitions in ``pint/``).

Examples
--------
>>> import os, tempfile
>>> os.environ["BRAINSPEC_CACHE_DIR"] = root = tempfile.mkdtemp()
>>> cache_dir("llvm") == Path(root) / "llvm"
True
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["cache_dir"]


def cache_dir(name: str) -> Path:
    """The cache folder ``name`` (see the module docstring; not created here)."""
    root = os.environ.get("BRAINSPEC_CACHE_DIR")
    if not root:
        base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
        root = Path(base) / "brainspec"
    return Path(root) / name
