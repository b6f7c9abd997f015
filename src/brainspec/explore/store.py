"""Streaming an exploration into a Zarr store, so an interrupted sweep resumes where it stopped.

Layout: ``<store>/<key>/<exploration>/``, where ``<key>`` hashes the experiment's specification
with every exploration's ``chunk_size`` left out (a run setting: it changes no number). A changed
specification has another key, so it never reads stale members. The group holds, member by
member (members first):

``data``
    the kept numbers, ``NaN`` until written; Zarr-chunked by the chunk size the store was
    created with (a later run may use another chunk size).
``reason``
    why a member failed (it diverged: its numbers are ``NaN``), ``""`` for a member that did not.
``done``
    whether the member's numbers (and reason) are written.
``observations/<name>``
    the experiment's observation ``name`` of every member (array ``values``, members first;
    its dims, coordinates and attrs in the group's attrs), made when the first chunk that has
    it is written; ``NaN`` for members not done. The group ``observations`` notes in its attrs
    why an observation could not be computed for which members.

and attrs ``format``, ``n_members``, ``chunk_size`` (the Zarr chunking) and ``seed`` (the noise
seed, so that a resumed sweep draws the same noise).

Completion is tracked per member, so a store resumed with another chunk size neither recomputes a
finished member nor loses one. A member that diverged is a result: it is written, marked done and
reported with its reason. A chunk that was *lost* (its task raised or its worker died past its
retries, or its run raised in a local sweep) has no numbers: it is never written, so a later run
with the same store computes it. Writes are ordered data, then reasons, then done flags (each
Zarr write replaces its files atomically); a crash between them leaves the members not done, and
the next run computes and overwrites them.

One process writes a store at a time: :meth:`ChunkStore.open` takes a lock file next to the store
(``<store>.lock``, naming the host and process), and a second process that opens the same store
gets a :class:`~brainspec.SpecError` saying who holds it. A lock left behind by a process that
died on the same host is taken over; one from another host must be deleted by hand once its
process is known to be gone.

Examples
--------
>>> import tempfile, numpy as np
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.explore.chunks import ChunkResult
>>> from brainspec.schema import Exploration, ExplorationAxis
>>> d = Dynamics(state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
...              parameters={"a": {"value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.explorations["e"] = Exploration(space=ExplorationAxis(parameter="a", explored_values=[1]))
>>> path = tempfile.mkdtemp() + "/s.zarr"
>>> with ChunkStore.open(path, exp, "e", n_members=4, chunk_size=2, shape=(1,)) as store:
...     store.write(ChunkResult(1, 3, np.array([[1.0], [np.nan]]),
...                             [{"member": 2, "reason": "diverged", "lost": False}]))
...     data, failures, done = store.read()
>>> data[:, 0].tolist(), done.tolist(), failures
([nan, 1.0, nan, nan], [False, True, True, False], [{'member': 2, 'reason': 'diverged', 'lost': False}])
>>> with ChunkStore.open(path, exp, "e", n_members=4, chunk_size=3, shape=(1,)) as store:
...     store.pending().tolist(), store.chunk_size  # another chunk size: the same members
([0, 3], 2)
"""

from __future__ import annotations

import json
import logging
import os
import socket
from pathlib import Path

import numpy as np

from brainspec.errors import SpecError

__all__ = ["FORMAT", "ChunkStore", "store_key"]

log = logging.getLogger(__name__)

#: the layout version written in each group's attrs
FORMAT = 2


def store_key(experiment, name: str) -> str:
    """The group of exploration ``name`` in a store: the hash of the specification without the
    explorations' chunk sizes, then the name.

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> from brainspec.schema import Exploration, ExplorationAxis
    >>> exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
    >>> exp.explorations["e"] = Exploration(
    ...     space=ExplorationAxis(state_variable="x", explored_values=[1, 2]), chunk_size=1)
    >>> key = store_key(exp, "e")
    >>> exp.explorations["e"].chunk_size = 2
    >>> store_key(exp, "e") == key, key.endswith("/e")
    (True, True)
    """
    from brainspec.results import spec_hash

    same = experiment.model_copy(deep=True)
    for exploration in same.explorations.values():
        exploration.chunk_size = None
    return f"{spec_hash(same)}/{name}"


class ChunkStore:
    """One exploration's members in a Zarr group (see the module docstring).

    Open it with :meth:`open`, as a context manager: leaving the ``with`` block releases the
    lock.
    """

    def __init__(self, group, lock: Path | None = None):
        self.group = group
        self.lock = lock

    # -- opening, locking -----------------------------------------------------------------------
    @classmethod
    def open(
        cls, path, experiment, name: str, n_members: int, chunk_size: int, shape: tuple
    ) -> ChunkStore:
        """Lock the store at ``path`` and open (or create) the group of ``experiment``'s
        exploration ``name``: ``n_members`` members of kept data of ``shape`` each."""
        import zarr

        path = Path(path)
        shape = tuple(int(n) for n in shape)
        lock = _acquire(path)
        try:
            try:
                root = zarr.open_group(str(path), mode="a")
            except Exception as err:
                raise SpecError(
                    f"store {path}: cannot be opened as a Zarr store ({type(err).__name__}: {err})",
                    hint="name a new directory, or a store an earlier sweep wrote",
                ) from err
            key = store_key(experiment, name)
            group = root[key] if key in root else None
            if group is not None and ("format" in group.attrs or "chunk_size" in group.attrs):
                _check(group, path, key, n_members, shape)
            else:  # new, or a creation that stopped before its attrs were written
                group = _create(root, key, n_members, chunk_size, shape)
        except BaseException:
            _release(lock)
            raise
        return cls(group, lock)

    def close(self) -> None:
        """Release the lock (the data is already on disk)."""
        if self.lock is not None:
            _release(self.lock)
            self.lock = None

    def __enter__(self) -> ChunkStore:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- what is stored ------------------------------------------------------------------------
    @property
    def chunk_size(self) -> int:
        """The members per Zarr chunk of ``data`` (the chunk size the store was created with)."""
        return int(self.group.attrs["chunk_size"])

    @property
    def n_members(self) -> int:
        """The number of members."""
        return int(self.group.attrs["n_members"])

    @property
    def seed(self):
        """The noise seed the sweep runs with (kept so a resumed sweep draws the same noise)."""
        return self.group.attrs.get("seed")

    @seed.setter
    def seed(self, value) -> None:
        self.group.attrs["seed"] = None if value is None else int(value)

    def done(self, member: int) -> bool:
        """Whether member ``member``'s numbers are stored."""
        return bool(self.group["done"][member])

    def pending(self) -> np.ndarray:
        """The members (ascending) whose numbers are not stored yet."""
        return np.flatnonzero(~self.group["done"][:])

    def write(self, result) -> None:
        """Store a finished chunk (a :class:`~brainspec.explore.chunks.ChunkResult`): its data,
        then its members' reasons, then their done flags. A lost chunk has no numbers and is
        refused."""
        if getattr(result, "lost", None) is not None:
            raise ValueError(f"members {result.start}:{result.stop} were lost: nothing to store")
        data = self.group["data"]
        if tuple(result.data.shape) != (result.stop - result.start, *data.shape[1:]):
            raise SpecError(
                f"store: members {result.start}:{result.stop} have data of shape "
                f"{tuple(result.data.shape)}, the store holds {data.shape[1:]} per member",
                hint="use a new store for this exploration",
            )
        reasons = np.full(result.stop - result.start, "", dtype=object)
        for failure in result.failures:
            reasons[failure["member"] - result.start] = failure["reason"]
        data[result.start : result.stop] = result.data
        self._write_observations(result)
        self.group["reason"][result.start : result.stop] = reasons.astype(str)
        self.group["done"][result.start : result.stop] = True

    def _write_observations(self, result) -> None:
        """Each observation of the chunk into ``observations/<name>`` (made on first use)."""
        observations = getattr(result, "observations", {})
        failed = getattr(result, "observation_failures", {})
        if not observations and not failed:
            return
        group = self.group.require_group("observations")
        for name, array in observations.items():
            inner = [d for d in array.dims if d != "batch"]
            values = array.transpose("batch", *inner).values
            if name not in group:
                _create_observation(group, name, array, inner, self.n_members, self.chunk_size)
            stored = group[name]["values"]
            if tuple(stored.shape[1:]) != values.shape[1:]:
                raise SpecError(
                    f"store: observation '{name}' of members {result.start}:{result.stop} has "
                    f"shape {values.shape[1:]}, the store holds {tuple(stored.shape[1:])}",
                    hint="use a new store for this exploration",
                )
            stored[result.start : result.stop] = values
        if failed:
            notes = dict(group.attrs.get("failures", {}))
            for name, reason in failed.items():
                notes[name] = "; ".join(
                    filter(
                        None, [notes.get(name), f"members {result.start}:{result.stop}: {reason}"]
                    )
                )
            group.attrs["failures"] = notes

    def read_observations(self) -> tuple[dict, dict]:
        """``(name -> DataArray with the members on a last batch dim, name -> reason)`` of
        the stored observations, ``NaN`` for members not done."""
        import xarray as xr

        if "observations" not in self.group:
            return {}, {}
        group = self.group["observations"]
        done = self.group["done"][:]
        arrays = {}
        for name in json.loads(group.attrs.get("names", "[]")):
            meta = json.loads(group[name].attrs["meta"])
            values = group[name]["values"][:]
            values[~done] = np.nan
            coords = {
                key: xr.Variable(c["dims"], np.asarray(c["values"]), attrs=c["attrs"])
                for key, c in meta["coords"].items()
            }
            array = xr.DataArray(values, dims=["batch", *meta["dims"]], coords=coords,
                                 attrs=meta["attrs"], name=name)  # fmt: skip
            arrays[name] = array.transpose(*meta["dims"], "batch")
        return arrays, dict(group.attrs.get("failures", {}))

    def read(self) -> tuple[np.ndarray, list[dict], np.ndarray]:
        """``(data, failures, done)``: every member's data (``NaN`` where not done), the failures
        of the members that are done, and the done flags."""
        done = self.group["done"][:]
        data = self.group["data"][:]
        data[~done] = np.nan  # written, but not marked done: not a result
        reasons = self.group["reason"][:].astype(object)
        failures = [
            {"member": int(m), "reason": str(reasons[m]), "lost": False}
            for m in np.flatnonzero(done & (reasons != ""))
        ]
        return data, failures, done


def _create(root, key: str, n_members: int, chunk_size: int, shape: tuple):
    """The group's arrays, then its attrs (a group without ``format`` was never finished)."""
    group = root.require_group(key)
    chunk = max(1, min(chunk_size, n_members))
    for name in ("data", "reason", "done"):
        if name in group:  # a creation interrupted before the attrs: start it again
            del group[name]
    group.create_array(
        "data",
        shape=(n_members, *shape),
        chunks=(chunk, *shape),
        dtype="float64",
        fill_value=float("nan"),
    )
    group.create_array("reason", shape=(n_members,), chunks=(chunk,), dtype=str)
    group.create_array("done", shape=(n_members,), chunks=(chunk,), dtype="bool", fill_value=False)
    group.attrs.update(
        {"format": FORMAT, "chunk_size": chunk, "n_members": n_members, "seed": None}
    )
    return group


def _create_observation(group, name: str, array, inner: list, n_members: int, chunk: int):
    """The array of observation ``name`` (members first) and its dims, coords and attrs."""

    def plain(value):
        return value.tolist() if isinstance(value, np.ndarray | np.generic) else str(value)

    coords = {
        key: {"dims": list(c.dims), "values": c.values.tolist(), "attrs": dict(c.attrs)}
        for key, c in array.coords.items()
        if "batch" not in c.dims
    }
    meta = {"dims": inner, "coords": coords, "attrs": dict(array.attrs)}
    sub = group.require_group(name)
    shape = tuple(array.sizes[d] for d in inner)
    sub.create_array("values", shape=(n_members, *shape), chunks=(min(chunk, n_members), *shape),
                     dtype="float64", fill_value=float("nan"))  # fmt: skip
    sub.attrs["meta"] = json.dumps(meta, default=plain)
    names = json.loads(group.attrs.get("names", "[]"))
    group.attrs["names"] = json.dumps([*names, name])


def _check(group, path: Path, key: str, n_members: int, shape: tuple) -> None:
    """Refuse a group that cannot hold this exploration's members."""
    where = f"store {path}: group '{key}'"
    fresh = "delete that group (or the store), or name another store"
    if "format" not in group.attrs:
        raise SpecError(f"{where} was written by an older version of brainspec", hint=fresh)
    if int(group.attrs["format"]) != FORMAT:
        raise SpecError(
            f"{where} has layout {group.attrs['format']}, this brainspec reads {FORMAT}",
            hint=fresh,
        )
    stored = int(group.attrs["n_members"])
    if stored != n_members:
        raise SpecError(
            f"{where} holds {stored} members, the exploration has {n_members}", hint=fresh
        )
    held = tuple(group["data"].shape[1:])
    if held != shape:
        raise SpecError(
            f"{where} holds data of shape {held} per member, the exploration keeps {shape}",
            hint=fresh,
        )


# -- the lock file -------------------------------------------------------------------------------
def _lock_path(path: Path) -> Path:
    return path.with_name(path.name + ".lock")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - someone else's process
        return True
    return True


def _acquire(path: Path) -> Path:
    """Create ``<path>.lock`` (exclusively) naming this host and process."""
    lock = _lock_path(path)
    me = {"host": socket.gethostname(), "pid": os.getpid()}
    lock.parent.mkdir(parents=True, exist_ok=True)
    for _ in range(3):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                holder = json.loads(lock.read_text())
            except FileNotFoundError:
                continue  # released meanwhile
            except (OSError, ValueError):
                holder = {}
            if holder.get("host") == me["host"] and not _alive(int(holder.get("pid", -1))):
                log.warning("store %s: taking over the lock of process %s, which is gone",
                            path, holder.get("pid"))  # fmt: skip
                lock.unlink(missing_ok=True)
                continue
            raise SpecError(
                f"store {path} is being written by process {holder.get('pid', '?')} on host "
                f"{holder.get('host', '?')} (lock file {lock})",
                hint="wait for that run to finish, or name another store; if that process is "
                f"gone, delete {lock}",
            ) from None
        with os.fdopen(fd, "w") as f:
            json.dump(me, f)
        return lock
    raise SpecError(f"store {path}: cannot take the lock file {lock}", hint=f"delete {lock}")


def _release(lock: Path) -> None:
    lock.unlink(missing_ok=True)
