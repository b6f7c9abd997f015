"""The compiled backends' disk caches: damaged files are rebuilt, unwritable folders are no error.

Each run is a fresh process (what reads a disk cache), on a cache folder of the test's own
(``$BRAINSPEC_CACHE_DIR``). Reproduction 4 of the trust issue: a damaged llvm object file
aborted every later run (``LLVM ERROR``, rc 134) and was never replaced.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

COMPILED = ("numba", "llvm")

RUN = """
import json, sys, warnings
{before}
from brainspec import Dynamics, SimulationExperiment
d = Dynamics(
    state_variables={{"x": {{"equation": "-a*x + sin(y)", "initial_value": 1.0}},
                     "y": {{"equation": "x - y", "initial_value": 0.0}}}},
    parameters={{"a": {{"value": 0.5}}}},
)
exp = SimulationExperiment(dynamics=d)
exp.integration.step_size, exp.integration.duration = 0.01, 2.0
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    final = exp.run(sys.argv[1]).integration.data.values[-1].ravel().tolist()
print(json.dumps({{"final": final, "warnings": [str(w.message) for w in caught]}}))
"""


def run(backend: str, cache: Path, before: str = "") -> dict:
    """Run the model on ``backend`` in a new process with the cache folder ``cache``."""
    env = {**os.environ, "BRAINSPEC_CACHE_DIR": str(cache)}
    done = subprocess.run(
        [sys.executable, "-c", RUN.format(before=before), backend],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def cache_files(backend: str, cache: Path) -> list[Path]:
    """The compiled code on disk: llvm's object files, numba's index and data files."""
    pattern = "*.o" if backend == "llvm" else "__pycache__/brainspec_numba_*.nb[ic]"
    return sorted((cache / backend).glob(pattern))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The final state, computed on numpy."""
    return run("numpy", tmp_path_factory.mktemp("numpy"))["final"]


def damage_truncate(data: bytes) -> bytes:
    return data[: len(data) // 2]


def damage_flip(data: bytes) -> bytes:
    middle = len(data) // 2
    return data[:middle] + bytes([data[middle] ^ 0xFF]) + data[middle + 1 :]


def damage_garbage(data: bytes) -> bytes:
    return b"\x7fELF" + os.urandom(len(data))


def damage_empty(data: bytes) -> bytes:
    return b""


@pytest.mark.parametrize("backend", COMPILED)
@pytest.mark.parametrize(
    "damage", [damage_truncate, damage_flip, damage_garbage, damage_empty], ids=lambda f: f.__name__
)
def test_a_damaged_cache_file_is_rebuilt_with_a_warning(backend, damage, tmp_path, reference):
    first = run(backend, tmp_path)
    assert first["final"] == pytest.approx(reference, rel=1e-12)
    files = cache_files(backend, tmp_path)
    assert files, "nothing was cached"
    for path in files:
        path.write_bytes(damage(path.read_bytes()))
    damaged = run(backend, tmp_path)
    assert damaged["final"] == first["final"]
    if backend == "llvm" or damage is not damage_flip:
        # a flipped byte of numba's (unsealed) index can still be a valid pickle: no warning then
        assert any("compiled again" in w or "built again" in w for w in damaged["warnings"])
    again = run(backend, tmp_path)  # the rebuilt files load cleanly
    assert again["final"] == first["final"]
    assert not [w for w in again["warnings"] if "again" in w]


@pytest.mark.parametrize("backend", COMPILED)
def test_an_unwritable_cache_folder_compiles_in_memory(backend, tmp_path, reference):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    result = run(backend, blocker / "cache")  # a folder under a file: cannot be created
    assert result["final"] == pytest.approx(reference, rel=1e-12)
    assert blocker.read_text() == "not a folder"


def test_numba_without_any_place_to_cache_compiles_in_memory(tmp_path, reference):
    """A read-only ``$HOME`` and a read-only install: numba finds no cache locator at all,
    neither for brainspec's own functions nor for generated modules."""
    nowhere = "from numba.core import caching; caching.CacheImpl._locator_classes = []"
    result = run("numba", tmp_path, before=nowhere)
    assert result["final"] == pytest.approx(reference, rel=1e-12)


@pytest.mark.parametrize("backend", COMPILED)
def test_two_processes_compiling_the_same_kernel_at_once(backend, tmp_path, reference):
    env = {**os.environ, "BRAINSPEC_CACHE_DIR": str(tmp_path)}
    command = [sys.executable, "-c", RUN.format(before=""), backend]
    running = [
        subprocess.Popen(
            command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
        )
        for _ in range(3)
    ]
    outputs = [p.communicate(timeout=600) for p in running]
    for process, (out, err) in zip(running, outputs, strict=True):
        assert process.returncode == 0, err[-3000:]
        result = json.loads(out.strip().splitlines()[-1])
        assert result["final"] == pytest.approx(reference, rel=1e-12)
        assert not [w for w in result["warnings"] if "again" in w]
    later = run(backend, tmp_path)
    assert later["final"] == pytest.approx(reference, rel=1e-12)
    assert not later["warnings"]
    assert not list((tmp_path / backend).rglob("*.tmp*"))  # no temporary file left behind
