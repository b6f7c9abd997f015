"""The memory budget: how much one allocation driven by user input may take.

Everything whose size a user controls (traces, delay histories, sweep domains, archives read from
disk) is estimated *before* it is allocated and checked here. The budget is
``$BRAINSPEC_MEMORY_LIMIT`` (bytes, or with a unit: ``512MB``, ``4 GiB``, ``1e9``; or a share of
the machine's memory: ``25%``), else half of the machine's physical memory (or of the container's
memory limit, when that is smaller). Beyond it, :func:`check_memory` raises a :class:`SpecError`
that says how much would be needed, for what, and what to change.

Estimates count what the code really allocates (8 bytes per float64 number, plus the copies it
makes), in exact integers, so that a product of huge sizes never overflows; see
:func:`array_bytes` and :func:`dimensions` for the usual pieces of a message.

Examples
--------
>>> import os
>>> os.environ["BRAINSPEC_MEMORY_LIMIT"] = "1 MiB"
>>> memory_limit()
1048576
>>> check_memory(1000, "the trace")
>>> try:
...     check_memory(8 * 10**9, "the trace", fix="keep reductions instead of traces")
... except ValueError as err:
...     print(err)
the trace would need 8.0 GB, more than the memory budget of 1.0 MB
  hint: keep reductions instead of traces, or raise $BRAINSPEC_MEMORY_LIMIT (now 1 MiB)
>>> del os.environ["BRAINSPEC_MEMORY_LIMIT"]
"""

from __future__ import annotations

import functools
import math
import os
import re
from pathlib import Path

from brainspec.errors import SpecError

__all__ = [
    "ENVIRONMENT",
    "array_bytes",
    "check_memory",
    "dimensions",
    "format_bytes",
    "memory_limit",
]

#: the environment variable that sets the budget
ENVIRONMENT = "BRAINSPEC_MEMORY_LIMIT"

#: the share of physical memory used when the environment does not say
DEFAULT_FRACTION = 0.5

_UNITS = {
    "": 1, "b": 1, "kb": 10**3, "mb": 10**6, "gb": 10**9, "tb": 10**12, "pb": 10**15,
    "kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40, "pib": 2**50,
    "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40,
}  # fmt: skip

_SIZE = re.compile(r"((?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)\s*([A-Za-z%]*)")

#: cgroup files that hold a container's memory limit (v2, then v1)
_CGROUP_LIMITS = (
    "/sys/fs/cgroup/memory.max",
    "/sys/fs/cgroup/memory/memory.limit_in_bytes",
)


@functools.lru_cache(maxsize=1)
def _physical_memory() -> int:
    """The machine's memory, or the container's limit when that is smaller (read once)."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        total = 8 * 2**30
    for name in _CGROUP_LIMITS:
        try:
            text = Path(name).read_text().strip()
        except OSError:
            continue
        if text.isdigit() and 0 < int(text) < total:  # "max" or a huge number: no limit
            total = int(text)
        break
    return total


def memory_limit() -> int:
    """The budget in bytes (see the module docstring).

    >>> import os
    >>> os.environ["BRAINSPEC_MEMORY_LIMIT"] = "1.5e9"
    >>> memory_limit()
    1500000000
    >>> os.environ["BRAINSPEC_MEMORY_LIMIT"] = "lots"
    >>> memory_limit()
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: $BRAINSPEC_MEMORY_LIMIT = 'lots' is not a size
      hint: write bytes or a size with a unit (8GB, 512 MiB, 1e9), or a share of memory (25%)
    >>> del os.environ["BRAINSPEC_MEMORY_LIMIT"]
    """
    text = os.environ.get(ENVIRONMENT, "").strip()
    if not text:
        return int(_physical_memory() * DEFAULT_FRACTION)
    match = _SIZE.fullmatch(text)
    unit = match.group(2).lower() if match is not None else ""
    if match is None or (unit not in _UNITS and unit != "%"):
        raise SpecError(
            f"${ENVIRONMENT} = {text!r} is not a size",
            hint="write bytes or a size with a unit (8GB, 512 MiB, 1e9), or a share of memory (25%)",
        )
    number = float(match.group(1))
    if unit == "%":
        return int(_physical_memory() * number / 100)
    if not math.isfinite(number):
        raise SpecError(f"${ENVIRONMENT} = {text!r} is not a finite size")
    return int(number * _UNITS[unit])


def format_bytes(n: float) -> str:
    """``n`` bytes in readable decimal units.

    >>> format_bytes(3.2e9), format_bytes(512), format_bytes(8 * 10**30), format_bytes(float("inf"))
    ('3.2 GB', '512 B', '8.0e+30 B', 'an unbounded amount')
    """
    if not math.isfinite(n):
        return "an unbounded amount"
    if n >= 1e21:
        return f"{float(n):.1e} B"
    for unit, size in (
        ("EB", 1e18), ("PB", 1e15), ("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3),
    ):  # fmt: skip
        if n >= size:
            return f"{n / size:.1f} {unit}"
    return f"{int(n)} B"


def array_bytes(shape, itemsize: int = 8) -> int:
    """The bytes of an array of ``shape`` (exact, however large: Python integers).

    >>> array_bytes((10**9, 2, 76, 1))
    1216000000000
    """
    return math.prod(int(s) for s in shape) * int(itemsize)


def dimensions(*sizes: tuple[int, str]) -> str:
    """``(count, noun)`` pairs as ``"900 rows x 2 state variables"`` (plural where needed).

    >>> dimensions((900, "row"), (1, "state variable"), (76, "node"))
    '900 rows x 1 state variable x 76 nodes'
    """
    return " x ".join(f"{count} {noun}{'' if count == 1 else 's'}" for count, noun in sizes)


def check_memory(nbytes: float, what: str, fix: str | None = None) -> None:
    """Raise a :class:`SpecError` when ``nbytes`` (for ``what``) exceed :func:`memory_limit`.

    ``fix`` says what the user could change (stream reductions, a store, fewer steps...).
    """
    limit = memory_limit()
    if nbytes <= limit:
        return
    setting = os.environ.get(ENVIRONMENT, "").strip() or f"unset: {format_bytes(limit)}"
    hint = f"raise ${ENVIRONMENT} (now {setting})"
    raise SpecError(
        f"{what} would need {format_bytes(nbytes)}, more than the memory budget of "
        f"{format_bytes(limit)}",
        hint=f"{fix}, or {hint}" if fix else hint,
    )
