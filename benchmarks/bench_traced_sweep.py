"""Traced sweeps: Jansen-Rit, 1,000 values of mu, 10,000 Heun steps each (dt 0.1 ms), every
member's trace kept (480 MB).

Baseline, in this process: a vectorised numpy Heun of the same arithmetic (all members at once,
a Python loop over steps) that writes its trace into one preallocated array. Targets (issue 18):
brainspec's first run (compile included) at most 0.5 and a repeated run at most 0.15 of the
numpy time, i.e. within about twice the time it takes to write the trace to memory. A first
run is timed in a fresh process (:func:`_timing.first_run`: after the imports, with empty
kernel caches, compile included), so that none pays another backend's set-up, against the
numpy baseline timed in that process before it (after its own warm-up run, which also spares
both the process's first write of 480 MB, about 0.1 s more than later ones); a repeated run
by turns with numpy's (:func:`_timing.best_of_pair`). Also printed: the time of writing the
trace once (``np.empty`` filled row by row), the floor of any run that keeps it.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
from _timing import best_of_pair, cold_caches, first_run, report

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from bench_exploration import DT, MEMBERS, MU, STEPS, jansen_rit_rhs

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis


def numpy_traced_sweep() -> np.ndarray:
    """``(steps, 6, members)``: the state after each step, written once."""
    f = jansen_rit_rhs()
    trace = np.empty((STEPS, 6, MEMBERS))
    y = np.zeros((6, MEMBERS))
    for n in range(STEPS):
        k0 = f(y)
        k1 = f(y + DT * k0)
        y = y + DT * (0.5 * k0 + 0.5 * k1)
        trace[n] = y
    return trace


def write_once() -> None:
    """The floor: a fresh array of the trace's size written row by row."""
    trace = np.empty((STEPS, 6, MEMBERS))
    row = np.ones((6, MEMBERS))
    for n in range(STEPS):
        trace[n] = row


def jr_traced_sweep():
    exp = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
    exp.integration.step_size = DT
    exp.integration.duration = STEPS * DT
    exp.explorations["mu"] = Exploration(
        space=ExplorationAxis(parameter="mu", explored_values=MU.tolist()), keep="trace"
    )
    return exp


if __name__ == "__main__":
    import xarray

    import brainspec.backends.llvm
    import brainspec.backends.numba  # noqa: F401 - imports are not part of a run

    xarray.DataArray(np.zeros(1))  # xarray probes for dask etc. on its first array: its import
    expected = numpy_traced_sweep()
    floor, baseline = best_of_pair(write_once, numpy_traced_sweep, repeat=2)
    print(f"writing the 480 MB trace once: {floor * 1e3:.1f} ms ({floor / baseline:.2f} of numpy)")
    for backend in ("auto", "llvm", "numba"):
        # each first run in a fresh process, so that none pays another's one-off set-up
        first, numpy_there = first_run(
            "bench_traced_sweep", "jr_traced_sweep", backend, "numpy_traced_sweep"
        )
        cold_caches()
        exp = jr_traced_sweep()
        data = exp.run(backend).explorations["mu"].data
        got = data.transpose("time", "variable", "mu").values
        np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-9)
        del data, got
        warm, baseline = best_of_pair(lambda exp=exp, b=backend: exp.run(b), numpy_traced_sweep)
        report(
            f"JR 1000 mu x 10k steps traced, {backend} first run vs numpy (in a fresh process)",
            first, numpy_there, 0.5,
        )  # fmt: skip
        report(
            f"JR 1000 mu x 10k steps traced, {backend} repeated run vs numpy", warm, baseline, 0.15
        )
