"""Where compiled backends keep their kernels between processes, and how they write them.

The root is :func:`brainspec.cache.cache_dir`'s (``$BRAINSPEC_CACHE_DIR``, else
``$XDG_CACHE_HOME/brainspec``, else ``~/.cache/brainspec``); each backend has a folder of its
own in it (``numba/``, ``llvm/``). Files are written once and atomically (a temporary file
renamed), so processes sharing a cache (Dask workers) never read half a file.

What is read back is checked before it is used: machine code is *sealed* (:func:`seal`: a magic
line, its length and its SHA-256 in front of it), and a file whose seal does not match (truncated
by a full disk, damaged, written by something else) is deleted with a warning and built again
(:func:`read_sealed`), never handed to a loader that could abort the interpreter.

Examples
--------
>>> import os, tempfile
>>> from brainspec.cache import cache_dir
>>> os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp()
>>> path = cache_dir("llvm") / "demo.o"
>>> write_sealed(path, b"object code")
>>> read_sealed(path)
b'object code'
>>> _ = path.write_bytes(path.read_bytes()[:-3])  # truncated
>>> import warnings
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     read_sealed(path), path.exists()
(None, False)
>>> print(caught[0].message)  # doctest: +ELLIPSIS
the cache file .../llvm/demo.o is damaged (it holds 8 bytes, its seal says 11); deleted, it is built again
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
import warnings
from pathlib import Path

__all__ = [
    "MAGIC",
    "DamagedCacheFile",
    "read_sealed",
    "seal",
    "unseal",
    "write_once",
    "write_sealed",
]

#: the first bytes of a sealed file (the format's version is its last digit)
MAGIC = b"brainspec sealed cache 1\n"
_DIGEST = 32  # SHA-256
_LENGTH = 8


class DamagedCacheFile(ValueError):
    """A cache file whose seal does not match its contents."""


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


def seal(data: bytes) -> bytes:
    """``data`` behind a seal: :data:`MAGIC`, its length (8 bytes) and its SHA-256.

    >>> unseal(seal(b"abc"))
    b'abc'
    """
    length = len(data).to_bytes(_LENGTH, "little")
    return MAGIC + length + hashlib.sha256(data).digest() + data


def unseal(raw: bytes, where: str = "the cache file") -> bytes:
    """The data of a sealed ``raw``; a :class:`DamagedCacheFile` (naming ``where``) when the
    seal is missing or does not match.

    >>> unseal(b"not sealed", "x.o")
    Traceback (most recent call last):
    ...
    brainspec.backends.diskcache.DamagedCacheFile: x.o is damaged (it is not a sealed brainspec cache file)
    """
    head = len(MAGIC) + _LENGTH + _DIGEST
    if not raw.startswith(MAGIC) or len(raw) < head:
        raise DamagedCacheFile(f"{where} is damaged (it is not a sealed brainspec cache file)")
    length = int.from_bytes(raw[len(MAGIC) : len(MAGIC) + _LENGTH], "little")
    data = raw[head:]
    if len(data) != length:
        raise DamagedCacheFile(
            f"{where} is damaged (it holds {len(data)} bytes, its seal says {length})"
        )
    if hashlib.sha256(data).digest() != raw[head - _DIGEST : head]:
        raise DamagedCacheFile(f"{where} is damaged (its checksum does not match)")
    return data


def write_sealed(path: Path, data: bytes) -> None:
    """Write ``data`` sealed (:func:`seal`) to ``path``, once and atomically (:func:`write_once`)."""
    write_once(path, seal(data))


def read_sealed(path: Path) -> bytes | None:
    """The data :func:`write_sealed` wrote to ``path``; ``None`` when there is none to use: the
    file is missing or unreadable, or damaged (then it is deleted, with a warning, so that the
    caller builds it again and writes it anew)."""
    try:
        raw = path.read_bytes()
    except OSError:
        return None
    try:
        return unseal(raw, f"the cache file {path}")
    except DamagedCacheFile as err:
        with contextlib.suppress(OSError):
            path.unlink()
        warnings.warn(f"{err}; deleted, it is built again", RuntimeWarning, stacklevel=2)
        return None
