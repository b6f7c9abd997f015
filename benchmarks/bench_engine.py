"""Jansen-Rit, one node, 100,000 Heun steps at dt 0.1 ms: brainspec against plain loops.

Baselines, run in this process:
- a plain numpy Heun loop in Python (the state as one float64 array, the same arithmetic);
- a hand-written numba loop of the same arithmetic (the limit a compiled kernel can reach).

Targets (issue 3): first run (compile included, empty kernel caches; brainspec, its backends and
xarray already imported) at most 1/2 of the numpy loop; a repeated run at most 1/20 of it. A
backend's first run in the process pays its one-off initialisation (numba's about 0.5 s; auto
pays llvm's). "auto" picks llvm for this size (numpy, stepping one member in Python floats,
below 5e4 state updates).
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np
from _timing import best_of, cold_caches, report

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from brainspec import Dynamics, SimulationExperiment

STEPS, DT = 100_000, 0.1
P = dict(A=3.25, B=22.0, J=135.0, a_1=1.0, a_2=0.8, a_3=0.25, a_4=0.25, a=0.1, b=0.05,
         mu=0.22, nu_max=0.0025, r=0.56, v0=5.52)  # fmt: skip


def jr_dfun(y, A, B, J, a_1, a_2, a_3, a_4, a, b, mu, nu_max, r, v0):
    def sigm(v):
        return 2 * nu_max / (1 + np.exp(r * (v0 - v)))

    return np.array([
        y[3], y[4], y[5],
        A * a * sigm(y[1] - y[2]) - 2 * a * y[3] - a**2 * y[0],
        A * a * (mu + a_2 * J * sigm(a_1 * J * y[0])) - 2 * a * y[4] - a**2 * y[1],
        B * b * a_4 * J * sigm(a_3 * J * y[0]) - 2 * b * y[5] - b**2 * y[2],
    ])  # fmt: skip


def numpy_loop():
    y = np.zeros(6)
    out = np.empty((STEPS, 6))
    for n in range(STEPS):
        k0 = jr_dfun(y, **P)
        k1 = jr_dfun(y + DT * k0, **P)
        y = y + DT * (0.5 * k0 + 0.5 * k1)
        out[n] = y
    return out


def hand_numba():
    import numba

    @numba.njit(cache=False)
    def loop(n_steps, dt, A, B, J, a_1, a_2, a_3, a_4, a, b, mu, nu_max, r, v0):
        out = np.empty((n_steps, 6))
        y = np.zeros(6)
        k0, k1, y1 = np.empty(6), np.empty(6), np.empty(6)
        for n in range(n_steps):
            for k, yy in ((k0, y), (k1, y1)):
                s1 = 2 * nu_max / (1 + np.exp(r * (v0 - (yy[1] - yy[2]))))
                s2 = 2 * nu_max / (1 + np.exp(r * (v0 - a_1 * J * yy[0])))
                s3 = 2 * nu_max / (1 + np.exp(r * (v0 - a_3 * J * yy[0])))
                k[0], k[1], k[2] = yy[3], yy[4], yy[5]
                k[3] = A * a * s1 - 2 * a * yy[3] - a**2 * yy[0]
                k[4] = A * a * (mu + a_2 * J * s2) - 2 * a * yy[4] - a**2 * yy[1]
                k[5] = B * b * a_4 * J * s3 - 2 * b * yy[5] - b**2 * yy[2]
                if k is k0:
                    for i in range(6):
                        y1[i] = y[i] + dt * k0[i]
            for i in range(6):
                y[i] = y[i] + dt * (0.5 * k0[i] + 0.5 * k1[i])
            out[n] = y
        return out

    def run():
        return loop(STEPS, DT, *P.values())

    return run


def experiment():
    exp = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
    exp.integration.step_size = DT
    exp.integration.duration = STEPS * DT
    return exp


if __name__ == "__main__":
    import xarray  # imports are not part of a run

    import brainspec.backends.jax
    import brainspec.backends.llvm
    import brainspec.backends.numba  # noqa: F401

    baseline = best_of(numpy_loop, repeat=1)
    reference = numpy_loop()
    xarray.DataArray(np.zeros(1))  # xarray probes for dask etc. on its first array: its import
    for backend in ("auto", "llvm", "numpy", "numba", "jax"):
        cold_caches()
        exp = experiment()
        start = time.perf_counter()
        data = exp.run(backend).integration.data
        first = time.perf_counter() - start
        np.testing.assert_allclose(data.values, reference, rtol=1e-6, atol=1e-9)  # rounding only
        warm = best_of(lambda exp=exp, b=backend: exp.run(b), repeat=3)
        report(f"JR 100k steps, {backend} first run (compile) vs numpy loop", first, baseline, 0.5)
        report(f"JR 100k steps, {backend} repeated run vs numpy loop", warm, baseline, 1 / 20)
    hand = hand_numba()
    hand()
    hand_time = best_of(hand, repeat=3)
    from brainspec.backends.registry import get_backend
    from brainspec.engine.run import make_plan

    for backend in ("llvm", "numba"):
        exp = experiment()
        exp.run(backend)
        warm = best_of(lambda exp=exp, b=backend: exp.run(b), repeat=3)
        report(
            f"JR 100k steps, {backend} repeated run vs a hand-written numba loop", warm, hand_time
        )
        plan, engine = make_plan(exp), get_backend(backend)
        kernel_only = best_of(lambda plan=plan, engine=engine: engine.simulate(plan), repeat=3)
        report(
            f"JR 100k steps, {backend} kernel alone vs the hand-written numba loop",
            kernel_only,
            hand_time,
        )
