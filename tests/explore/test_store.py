"""Resumable Zarr stores: lost chunks are rerun, failed members are results, chunk sizes and
thread counts change no number.

Lost chunks are made real with a test-only backend: the numpy backend's ``simulate``, wrapped so
that it raises (as a crashing kernel or a dying worker would) on the members it is told to break,
and counts the members it ran (``plan.member_seeds``: the members of the batch). On a real
``distributed.LocalCluster`` the error makes the Dask task itself fail, attempt after attempt.
"""

from __future__ import annotations

import json
import logging
import os
import socket
import subprocess
import sys

import numpy as np
import pytest
from distributed import WorkerPlugin

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.explore import execute
from brainspec.explore.store import ChunkStore, store_key
from brainspec.schema import Exploration, ExplorationAxis, Noise, Range


def noisy(n=6, chunk_size=None, seed=5, keep="trace", duration=1.0):
    """An Ornstein-Uhlenbeck sweep over ``tau``: each member draws its own noise."""
    d = Dynamics(
        name="OU",
        state_variables={"x": {"equation": "-x/tau", "initial_value": 0.5}},
        parameters={"tau": {"value": 1.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, duration
    exp.integration.noise = Noise(intensity=0.5, seed=seed)
    exp.explorations["tau"] = Exploration(
        space=ExplorationAxis(parameter="tau", domain=Range(lo=0.5, hi=3.0, n=n)),
        chunk_size=chunk_size,
        keep=keep,
    )
    return exp


def sweep(exp, backend="numpy", **options):
    """Run exploration ``tau`` alone (not the main integration)."""
    return execute.run_exploration(exp, "tau", backend=backend, **options)


class Flaky:
    """The numpy backend, which raises ``error`` for a batch holding a ``broken`` member."""

    def __init__(self, real):
        self.real = real
        self.broken: set[int] = set()
        self.error: type[BaseException] = RuntimeError
        self.ran: list[int] = []  # every member of every batch it was asked to run

    def __call__(self, plan):
        members = [] if plan.member_seeds is None else plan.member_seeds.tolist()
        self.ran += members
        if self.broken & set(members):
            raise self.error(f"kernel crashed on members {members}")
        return self.real(plan)


@pytest.fixture
def flaky(monkeypatch):
    from brainspec.backends import numpy as numpy_backend

    backend = Flaky(numpy_backend.simulate)
    monkeypatch.setattr(numpy_backend, "simulate", backend)
    return backend


@pytest.fixture
def client():
    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client


def kept_shape(values) -> tuple[int, ...]:
    """What a store holds per member, ``(rows, states, nodes)``, for a result's data of one node
    (the result drops the node axis)."""
    return (*values.shape[1:], 1)


def lost_members(result) -> list[int]:
    return [f["member"] for f in result.failures if f["lost"]]


# -- lost chunks --------------------------------------------------------------------------------
def test_a_task_lost_past_its_retries_is_rerun_on_resume_and_only_it(tmp_path, flaky, client):
    reference = sweep(noisy(chunk_size=2)).data
    store = tmp_path / "sweep.zarr"
    flaky.broken, flaky.ran = {3}, []  # the task of members 2:4 fails on every attempt
    first = sweep(noisy(chunk_size=2), client=client, store=store)
    assert flaky.ran.count(3) == 1 + execute.TASK_RETRIES  # Dask retried it, then gave up
    assert lost_members(first) == [2, 3]
    reason = first.failures[0]["reason"]
    assert "RuntimeError: kernel crashed on members [2, 3]" in reason
    assert "running again with the same store computes them" in reason
    values = first.data.values
    assert np.isnan(values[2:4]).all()
    np.testing.assert_array_equal(np.delete(values, [2, 3], 0), np.delete(reference, [2, 3], 0))
    with ChunkStore.open(store, noisy(chunk_size=2), "tau", 6, 2, kept_shape(values)) as stored:
        assert stored.pending().tolist() == [2, 3]  # not marked done

    flaky.broken, flaky.ran = set(), []
    resumed = sweep(noisy(chunk_size=2), client=client, store=store)
    assert flaky.ran == [2, 3]  # only the lost members ran again
    assert resumed.failures == []
    np.testing.assert_array_equal(resumed.data.values, reference.values)
    flaky.ran = []
    again = sweep(noisy(chunk_size=2), client=client, store=store)
    assert flaky.ran == []  # a complete store runs nothing
    np.testing.assert_array_equal(again.data.values, reference.values)


def test_a_chunk_that_raises_in_a_local_run_is_lost_and_resumed(tmp_path, flaky, caplog):
    reference = sweep(noisy(chunk_size=2)).data.values
    flaky.broken = {4}
    without = sweep(noisy(chunk_size=2))  # no store: recorded as failed members
    assert lost_members(without) == [4, 5]
    assert "run again to compute them" in without.failures[0]["reason"]
    store = tmp_path / "sweep.zarr"
    with caplog.at_level(logging.WARNING, logger="brainspec.explore.execute"):
        first = sweep(noisy(chunk_size=2), store=store)
    assert lost_members(first) == [4, 5]
    assert "2 members were lost" in caplog.text
    flaky.broken, flaky.ran = set(), []
    with caplog.at_level(logging.INFO, logger="brainspec.explore.execute"):
        resumed = sweep(noisy(chunk_size=2), store=store)
    assert flaky.ran == [4, 5]
    assert "2 of 6 members to run" in caplog.text
    np.testing.assert_array_equal(resumed.data.values, reference)


def test_a_spec_error_in_a_task_stops_the_sweep(tmp_path, flaky, client):
    flaky.broken, flaky.error = {0}, SpecError
    with pytest.raises(SpecError, match="kernel crashed"):
        sweep(noisy(chunk_size=2), client=client, store=tmp_path / "s.zarr")
    with pytest.raises(SpecError, match="kernel crashed"):
        sweep(noisy(chunk_size=2))


# -- failed members -----------------------------------------------------------------------------
def growth(chunk_size=2):
    """``x' = a x**2`` from 1: ``a = 2`` blows up at t = 0.5."""
    d = Dynamics(
        name="Growth",
        state_variables={"x": {"equation": "a*x**2", "initial_value": 1.0}},
        parameters={"a": {"value": 0.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 2.0
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=[-1.0, 0.0, 2.0, 0.5]),
        chunk_size=chunk_size,
    )
    return exp


def test_a_diverging_member_is_a_result_stored_and_not_rerun(tmp_path, flaky):
    store = tmp_path / "growth.zarr"
    first = execute.run_exploration(growth(), "a", backend="numpy", store=store)
    [failure] = first.failures
    assert failure["member"] == 2 and failure["lost"] is False
    assert "became non-finite" in failure["reason"]
    assert np.isnan(first.data.sel(a=2.0).values).all()
    flaky.ran = []
    again = execute.run_exploration(growth(chunk_size=3), "a", backend="numpy", store=store)
    assert flaky.ran == []  # the diverged member is done: nothing to rerun
    assert again.failures == first.failures
    np.testing.assert_array_equal(again.data.values, first.data.values)


# -- chunk sizes --------------------------------------------------------------------------------
def test_resuming_with_another_chunk_size_neither_recomputes_nor_loses(tmp_path, flaky):
    reference = sweep(noisy(n=10, chunk_size=4)).data.values
    store = tmp_path / "sweep.zarr"
    flaky.broken = {5}  # members 4:8 are lost
    first = sweep(noisy(n=10, chunk_size=4), store=store)
    assert lost_members(first) == [4, 5, 6, 7]
    flaky.broken, flaky.ran = set(), []
    resumed = sweep(noisy(n=10, chunk_size=3), store=store)
    assert sorted(flaky.ran) == [4, 5, 6, 7]
    np.testing.assert_array_equal(resumed.data.values, reference)
    # interrupted for good (Ctrl-C) after the first chunk of 3, resumed by chunks of 4
    other = tmp_path / "other.zarr"
    flaky.broken, flaky.error, flaky.ran = {3}, KeyboardInterrupt, []
    with pytest.raises(KeyboardInterrupt):
        sweep(noisy(n=10, chunk_size=3), store=other)
    flaky.broken, flaky.ran = set(), []
    resumed = sweep(noisy(n=10, chunk_size=4), store=other)
    assert flaky.ran == list(range(3, 10))
    np.testing.assert_array_equal(resumed.data.values, reference)
    with ChunkStore.open(other, noisy(n=10), "tau", 10, 5, kept_shape(resumed.data)) as stored:
        assert stored.chunk_size == 3  # the Zarr chunking stays as first created


def test_written_data_not_marked_done_is_computed_again(tmp_path, flaky):
    """A crash after writing a chunk's numbers but before its done flags loses nothing."""
    reference = sweep(noisy(chunk_size=2)).data.values
    store = tmp_path / "sweep.zarr"
    exp = noisy(chunk_size=2)
    with ChunkStore.open(store, exp, "tau", 6, 2, kept_shape(reference)) as stored:
        stored.group["data"][0:2] = 7.0  # written, never flagged
    flaky.ran = []
    resumed = sweep(exp, store=store)
    assert flaky.ran == list(range(6))
    np.testing.assert_array_equal(resumed.data.values, reference)


@pytest.mark.parametrize("keep", ["trace", ["final", "mean", "std"]])
@pytest.mark.parametrize("backend", ["numba", "llvm"])
def test_numbers_do_not_depend_on_chunk_size_or_threads(backend, keep, monkeypatch, tmp_path):
    import numba

    n = 130  # three blocks of 64 members: the threads share them; chunks of 1 run serially
    results = []
    for threads in (1, 2):
        monkeypatch.setenv("BRAINSPEC_NUM_THREADS", str(threads))
        monkeypatch.setattr(numba.config, "NUMBA_NUM_THREADS", threads)
        for chunk_size in (1, 3, n):
            exp = noisy(n=n, chunk_size=chunk_size, keep=keep, duration=0.3)
            results.append(sweep(exp, backend).data.values)
    stored = sweep(noisy(n=n, chunk_size=7, keep=keep, duration=0.3), backend, store=tmp_path / "s")
    results.append(stored.data.values)
    for other in results[1:]:
        np.testing.assert_array_equal(other, results[0])
    assert np.isfinite(results[0]).all()
    assert np.unique(results[0][:, -1]).size == n  # noise and tau differ from member to member


def test_auto_picks_one_backend_for_every_chunk(monkeypatch):
    picked = []
    real = execute.run_chunk
    monkeypatch.setattr(execute, "run_chunk", lambda *a: picked.append(a[4]) or real(*a))
    # 130 members of 100 steps: beyond SMALL_JOB as a whole, a single chunk of 1 is not
    sweep(noisy(n=130, chunk_size=1, duration=1.0), "auto")
    assert len(set(picked)) == 1 and picked[0] != "auto"


# -- the store's own errors ---------------------------------------------------------------------
def test_a_store_holding_another_shape_is_refused(tmp_path):
    exp = noisy()
    path = tmp_path / "s.zarr"
    ChunkStore.open(path, exp, "tau", 6, 2, shape=(3, 1, 1)).close()
    with pytest.raises(SpecError, match=r"holds data of shape \(3, 1, 1\) per member") as err:
        sweep(noisy(), store=path)
    assert "delete that group" in str(err.value)


def test_store_errors_a_user_can_cause(tmp_path):
    exp = noisy()
    path = tmp_path / "s.zarr"
    with ChunkStore.open(path, exp, "tau", 6, 2, shape=(100, 1, 1)) as stored:
        stored.group.attrs["n_members"] = 7  # as if written for another sweep
    with pytest.raises(SpecError, match="holds 7 members, the exploration has 6"):
        sweep(noisy(), store=path)
    import zarr

    old = zarr.open_group(str(tmp_path / "old.zarr"), mode="a").require_group(store_key(exp, "tau"))
    old.attrs.update({"chunk_size": 2, "n_members": 6, "failures": "[]"})  # the first layout
    with pytest.raises(SpecError, match="written by an older version of brainspec"):
        sweep(noisy(), store=tmp_path / "old.zarr")
    (tmp_path / "file").write_text("not a store")
    with pytest.raises(SpecError, match="cannot be opened as a Zarr store"):
        sweep(noisy(), store=tmp_path / "file")


def test_one_writer_at_a_time_and_stale_locks_are_taken_over(tmp_path):
    path = tmp_path / "s.zarr"
    lock = tmp_path / "s.zarr.lock"
    host = socket.gethostname()
    lock.write_text(json.dumps({"host": host, "pid": os.getppid()}))  # a live process
    with pytest.raises(SpecError, match=f"being written by process {os.getppid()}") as err:
        sweep(noisy(), store=path)
    assert f"delete {lock}" in str(err.value)
    lock.write_text(json.dumps({"host": "elsewhere", "pid": 1}))
    with pytest.raises(SpecError, match="on host elsewhere"):
        sweep(noisy(), store=path)
    gone = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)  # fmt: skip
    lock.write_text(json.dumps({"host": host, "pid": int(gone.stdout)}))
    result = sweep(noisy(), store=path)  # the lock of a process that is gone is taken over
    assert result.failures == [] and not lock.exists()
    with ChunkStore.open(path, noisy(), "tau", 6, 2, kept_shape(result.data)):
        with pytest.raises(SpecError, match=f"being written by process {os.getpid()}"):
            sweep(noisy(), store=path)
    assert not lock.exists()


# -- a worker process killed in the middle of a task ---------------------------------------------
class CrashWorkerOn(WorkerPlugin):
    """A Dask worker plugin: the numpy backend's ``simulate`` kills its worker process
    (``os._exit``) on a batch holding ``member``, while the file ``flag`` exists."""

    name = "crash-worker-on"

    def __init__(self, flag: str, member: int):
        self.flag, self.member = flag, member

    def setup(self, worker) -> None:
        from brainspec.backends import numpy as numpy_backend

        real, flag, member = numpy_backend.simulate, self.flag, self.member

        def simulate(plan):
            members = [] if plan.member_seeds is None else plan.member_seeds.tolist()
            if member in members and os.path.exists(flag):
                os._exit(1)  # the process dies mid-task, as a worker killed for its memory
            return real(plan)

        numpy_backend.simulate = simulate


def test_a_killed_worker_past_its_retries_loses_its_chunk_and_resume_completes_it(tmp_path, caplog):
    import cloudpickle
    import dask
    from distributed import Client, LocalCluster

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the plugin, in the workers
    reference = sweep(noisy(chunk_size=2)).data.values
    flag, store = tmp_path / "crash", tmp_path / "sweep.zarr"
    flag.touch()
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 1}),
        LocalCluster(
            n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        client.register_plugin(CrashWorkerOn(str(flag), member=3))
        first = sweep(noisy(chunk_size=2), client=client, store=store)
        # the chunk of member 3 is lost; so may be a chunk queued on the same worker when it
        # died (Dask counts the death against every task the worker held)
        lost = lost_members(first)
        assert {2, 3} <= set(lost) and len(lost) % 2 == 0
        assert "KilledWorker" in first.failures[0]["reason"]
        np.testing.assert_array_equal(
            np.delete(first.data.values, lost, 0), np.delete(reference, lost, 0)
        )
        flag.unlink()  # the cause is gone: resume on the same cluster
        with caplog.at_level(logging.INFO, logger="brainspec.explore.execute"):
            resumed = sweep(noisy(chunk_size=2), client=client, store=store)
    assert f"{len(lost)} of 6 members to run" in caplog.text  # the lost ones, and only them
    assert resumed.failures == []
    np.testing.assert_array_equal(resumed.data.values, reference)
