"""Chunks of an exploration's members: what one returns and how they are put together.

:class:`ChunkResult` is what a chunk of members produced (its kept data, its members'
observations, its failures) or why it produced nothing (:func:`lost`); :func:`chunks` cuts the
pending members into runs; :func:`gather` and :func:`gathered_observations` put the chunks
back together in member order (a lost chunk's members as NaN); :func:`merged_observations`
joins the parts of a chunk run at several step sizes.

Examples
--------
>>> chunks(np.array([0, 1, 2, 3, 4, 6, 7]), 3)
[(0, 3), (3, 5), (6, 8)]
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "ChunkResult",
    "chunks",
    "gather",
    "gathered_observations",
    "lost",
    "merged_observations",
]


@dataclass
class ChunkResult:
    """What one chunk of members ``start:stop`` produced: kept data ``(members, ...)``, the
    experiment's observations of its members (``name -> DataArray`` with a last ``batch`` dim;
    ``observation_failures``: ``name -> reason`` for those that could not be computed) and
    failures; ``lost`` says why a chunk has no numbers at all (``None`` when it ran).

    Examples
    --------
    >>> import numpy as np
    >>> ChunkResult(0, 2, np.zeros((2, 1))).lost is None
    True
    """

    start: int
    stop: int
    data: np.ndarray
    failures: list[dict] = field(default_factory=list)
    lost: str | None = None
    observations: dict = field(default_factory=dict)
    observation_failures: dict = field(default_factory=dict)


def lost(start: int, stop: int, shape: tuple, why: str, stored: bool) -> ChunkResult:
    """Members ``start:stop`` as a chunk that has no numbers, with a reason that says so."""
    again = (
        "running again with the same store computes them"
        if stored
        else "run again to compute them (with a store, a rerun computes only lost members)"
    )
    reason = f"lost: the run of members {start}:{stop} failed ({why}); {again}"
    failures = [{"member": m, "reason": reason, "lost": True} for m in range(start, stop)]
    return ChunkResult(start, stop, np.full((stop - start, *shape), np.nan), failures, why)


def merged_observations(parts: list[tuple[np.ndarray, ChunkResult]]):
    """The observations of a chunk's parts (its members at each step size: ``(member
    indices, result)``), in member order."""
    import xarray as xr

    reasons = {k: v for _, part in parts for k, v in part.observation_failures.items()}
    names = [n for n in parts[0][1].observations if n not in reasons] if parts else []
    order = np.argsort(np.concatenate([index for index, _ in parts]))
    merged = {}
    for name in names:
        try:
            joined = xr.concat([p.observations[name] for _, p in parts], dim="batch")
        except ValueError as err:
            reasons[name] = f"observation '{name}': members with other step sizes differ ({err})"
            continue
        merged[name] = joined.isel(batch=order)
    return merged, reasons


def chunks(pending: np.ndarray, size: int) -> list[tuple[int, int]]:
    """``(start, stop)`` of each run of consecutive ``pending`` members (ascending), cut where
    a chunk of ``size`` members from member 0 on would end (see the module's example)."""
    if not pending.size:
        return []
    cuts = np.flatnonzero((np.diff(pending) != 1) | (pending[1:] % size == 0)) + 1
    return [(int(run[0]), int(run[-1]) + 1) for run in np.split(pending, cuts)]


def gather(kept: list[ChunkResult], sink, shape) -> tuple[np.ndarray, list[dict]]:
    """Every member's data and the failures, from the chunks in memory or from the store."""
    if sink is None:
        kept.sort(key=lambda r: r.start)
        data = np.concatenate([r.data for r in kept]) if kept else np.empty((0, *shape))
        return data, [f for r in kept for f in r.failures]
    data, failures, done = sink.read()
    lost = [f for r in kept for f in r.failures]
    known = {f["member"] for f in failures + lost}
    failures += lost + [
        {"member": int(m), "reason": "not in the store (its run did not finish)", "lost": True}
        for m in np.flatnonzero(~done)
        if m not in known
    ]
    return data, sorted(failures, key=lambda f: f["member"])


def gathered_observations(kept: list[ChunkResult]) -> tuple[dict, dict]:
    """Every member's observations (``name -> DataArray``, members on the last ``batch``
    dim) and ``name -> reason`` for those that failed, from the chunks in member order: a
    chunk that was lost, or where an observation failed, gives its members NaN."""
    import xarray as xr

    chunks = sorted(kept, key=lambda r: r.start)
    names = list(
        dict.fromkeys(n for r in chunks for n in [*r.observations, *r.observation_failures])
    )
    arrays, reasons = {}, {}
    for name in names:
        template = next((r.observations[name] for r in chunks if name in r.observations), None)
        why = [f"members {r.start}:{r.stop}: {r.observation_failures[name]}"
               for r in chunks if name in r.observation_failures]  # fmt: skip
        if why:
            reasons[name] = "; ".join(why)
        if template is None:
            continue
        parts = []
        for r in chunks:
            part = r.observations.get(name)
            if part is None:
                gap = template.isel(batch=[0] * (r.stop - r.start))
                part = xr.full_like(gap, np.nan)
            parts.append(part)
        arrays[name] = xr.concat(parts, dim="batch") if len(parts) > 1 else parts[0]
    return arrays, reasons
