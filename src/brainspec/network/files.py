"""Read the bytes of connectome files safely: within the memory budget, damaged data refused.

Every failure is a :class:`~brainspec.SpecError` that names the file (and the zip entry):
a missing or unreadable file, a damaged or truncated zip or compressed stream, a zip entry
or a decompressed stream larger than the memory budget (:mod:`brainspec.budget`).
"""

from __future__ import annotations

import bz2
import contextlib
import functools
import lzma
import zipfile
import zlib
from collections.abc import Iterator
from pathlib import Path

from brainspec.budget import ENVIRONMENT, check_memory, format_bytes, memory_limit
from brainspec.errors import SpecError
from brainspec.io.yaml import decode_text

__all__ = [
    "BOMB",
    "DAMAGED",
    "DECOMPRESSORS",
    "decompress",
    "open_zip",
    "read_entry",
    "read_text",
    "reading",
]

#: decompressors by file suffix (all streams of a file are read)
DECOMPRESSORS = {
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

#: the hint for damaged data, and for a zip entry larger than the memory budget
DAMAGED = "the file is damaged or truncated: copy or download it again"
BOMB = "check the file (an entry this large may be a zip bomb)"


@contextlib.contextmanager
def reading(what: str) -> Iterator[None]:
    """Turn what damaged data raise while ``what`` is read into a SpecError naming it."""
    try:
        yield
    except SpecError:
        raise
    except _DAMAGED_DATA as err:
        raise SpecError(f"cannot read {what}: {err}", hint=DAMAGED) from None


def decompress(raw: bytes, suffix: str, what: str) -> bytes:
    """``raw`` decompressed (every stream), never more than the memory budget.

    >>> import bz2
    >>> decompress(bz2.compress(b"0 1") + bz2.compress(b"\\n1 0"), ".bz2", "w.txt.bz2")
    b'0 1\\n1 0'
    >>> decompress(bz2.compress(b"0 1")[:-4], ".bz2", "the file 'w.txt.bz2'")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: cannot read the file 'w.txt.bz2': the compressed data end early
      hint: the file is damaged or truncated: copy or download it again
    """
    limit = memory_limit()
    parts, size = [], 0
    while raw:
        decompressor = DECOMPRESSORS[suffix]()
        with reading(what):
            part = decompressor.decompress(raw, max_length=limit - size + 1)
        size += len(part)
        if size > limit:
            raise SpecError(
                f"{what} decompresses to more than the memory budget of {format_bytes(limit)}",
                hint=f"check the file (it may be a compression bomb), or raise ${ENVIRONMENT}",
            )
        if not decompressor.eof:
            raise SpecError(f"cannot read {what}: the compressed data end early", hint=DAMAGED)
        parts.append(part)
        raw = decompressor.unused_data
    return b"".join(parts)


def read_text(path: str | Path, what: str) -> str:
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
    if path.suffix in DECOMPRESSORS:
        raw = decompress(raw, path.suffix, f"the {what} file '{path}'")
    return decode_text(raw, str(path))


def open_zip(path: Path, failure: str, hint: str) -> zipfile.ZipFile:
    """The zip archive at ``path``; ``failure`` starts the message when it cannot be opened."""
    try:
        return zipfile.ZipFile(path)
    except OSError as err:
        raise SpecError(
            f"{failure} '{path}': {err.strerror or err}", hint="check the path to the file"
        ) from None
    except _DAMAGED_DATA as err:
        raise SpecError(f"{failure} '{path}': {err}", hint=hint) from None


def read_entry(archive: zipfile.ZipFile, info: zipfile.ZipInfo, what: str) -> bytes:
    """The bytes of one zip entry: its declared size is checked against the memory budget,
    and never more than one byte beyond that size is read."""
    check_memory(info.file_size, f"reading {what}", fix=BOMB)
    with reading(what), archive.open(info) as entry:
        data = entry.read(info.file_size + 1)
    if len(data) != info.file_size:
        raise SpecError(
            f"cannot read {what}: it holds {len(data)} bytes, but the zip says {info.file_size}",
            hint=DAMAGED,
        )
    return data
