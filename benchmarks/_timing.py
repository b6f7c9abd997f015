"""Shared helpers for the benchmarks: best-of-N wall time of a fresh Python process or a call."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time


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
    from brainspec.lower import program
    from brainspec.symbolic import model

    os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")
    program._PROGRAMS.clear()
    model._PARSED.clear()
    model._SCALAR.clear()
    nb._CACHE.clear()
    llvm._CACHE.clear()
    for name in [m for m in sys.modules if m.startswith("brainspec_numba_")]:
        del sys.modules[name]
