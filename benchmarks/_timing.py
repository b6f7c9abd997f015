"""Shared helpers for the benchmarks: best-of-N wall time of a fresh Python process or a call.

Importing this module byte-compiles brainspec's own modules, as pip does when it installs a
wheel: the package is installed editable here, and where ``PYTHONDONTWRITEBYTECODE`` is set (as
on the project's machine) every fresh process would otherwise compile brainspec from source
(about 50 ms of ``import brainspec``, more on a first run), which no user's install pays; the
dependencies are compiled when pip installs them.
"""

from __future__ import annotations

import compileall
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import brainspec

compileall.compile_dir(Path(brainspec.__file__).parent, quiet=1)


def fresh_process(code: str, repeat: int = 5) -> float:
    """Best wall time (s) of ``python -c code`` in a fresh interpreter."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        best = min(best, time.perf_counter() - start)
    return best


def best_of(fn, repeat: int = 3) -> float:
    """Best wall time (s) of ``fn()``."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def best_of_pair(ours, baseline, repeat: int = 3) -> tuple[float, float]:
    """Best wall times (s) of ``ours()`` and ``baseline()``, run by turns, so that both see the
    same state of the machine (a shared machine's memory bandwidth drifts by tens of percent
    over a minute)."""
    best_ours = best_baseline = float("inf")
    for _ in range(repeat):
        best_baseline = min(best_baseline, best_of(baseline, repeat=1))
        best_ours = min(best_ours, best_of(ours, repeat=1))
    return best_ours, best_baseline


def report(name: str, ours: float, baseline: float, limit: float | None = None) -> None:
    """Print one line: both times, the ratio, and the target when there is one."""
    ratio = ours / baseline
    target = f" (target <= {limit:g}: {'ok' if ratio <= limit else 'MISSED'})" if limit else ""
    print(
        f"{name}: brainspec {ours * 1e3:.1f} ms, baseline {baseline * 1e3:.1f} ms, ratio {ratio:.2f}{target}"
    )


def cold_caches():
    """Forget every compiled and lowered form, so the next run parses, lowers and compiles.

    The first run in the process also pays its backend's one-off initialisation (numba's is
    about 0.5 s, llvm's a few milliseconds).
    """
    from brainspec.backends import llvm
    from brainspec.backends import numba as nb
    from brainspec.lower import kernel, program
    from brainspec.symbolic import model

    os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")
    program._PROGRAMS.clear()
    kernel._SOURCES.clear()
    model._PARSED.clear()
    model._SCALAR.clear()
    nb._CACHE.clear()
    llvm._CACHE.clear()
    for name in [m for m in sys.modules if m.startswith("brainspec_numba_")]:
        del sys.modules[name]


#: a fresh process's first run: what it imports and sets up is not part of the run (the
#: backend's module, xarray's first array, pint's registry from its warm cache), the parse,
#: lowering and compile are (into an empty kernel cache); the baseline runs before it in the
#: same process, twice (its own warm-up, then the timed run)
_FIRST_RUN = """
import os, sys, time
sys.path.insert(0, {folder!r})
import numpy, xarray
import {module} as bench
os.environ["BRAINSPEC_CACHE_DIR"] = {cache!r}
import brainspec.backends.{library}
from brainspec.symbolic.units import registry
registry()
xarray.DataArray(numpy.zeros(1))
bench.{baseline}()
start = time.perf_counter()
bench.{baseline}()
baseline = time.perf_counter() - start
experiment = bench.{factory}()
start = time.perf_counter()
experiment.run({backend!r})
print(time.perf_counter() - start, baseline)
"""


def first_run(
    module: str, factory: str, backend: str, baseline: str, repeat: int = 3
) -> tuple[float, float]:
    """Best wall times (s) of ``module.factory()``'s first run on ``backend`` in a fresh
    process with empty kernel caches, and of ``module.baseline()`` in the same process before
    it (after a warm-up call of its own, so that both find the process's memory as a second
    run does: a fresh process's first write of hundreds of megabytes costs about 0.1 s more).

    The first run is the parse, lowering, compile and run of a user's first
    ``experiment.run()`` after the imports (not counted, nor is building pint's registry,
    whose parsed definitions a user's cache keeps from any earlier process)."""
    pint_cache = Path(tempfile.mkdtemp(prefix="brainspec-bench-pint-"))
    subprocess.run([sys.executable, "-c", "from brainspec.symbolic.units import registry\n"
                    "registry()"], check=True,
                   env=dict(os.environ, BRAINSPEC_CACHE_DIR=str(pint_cache)))  # fmt: skip
    library = "llvm" if backend == "auto" else backend
    first = reference = float("inf")
    for _ in range(repeat):
        cache = tempfile.mkdtemp(prefix="brainspec-bench-")
        shutil.copytree(pint_cache / "pint", Path(cache) / "pint")
        code = _FIRST_RUN.format(folder=str(Path(__file__).parent), module=module,
                                 cache=cache, library=library, factory=factory,
                                 backend=backend, baseline=baseline)  # fmt: skip
        out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                             text=True).stdout  # fmt: skip
        ours, theirs = map(float, out.split()[-2:])
        first, reference = min(first, ours), min(reference, theirs)
    return first, reference
