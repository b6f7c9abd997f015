"""Explorations: Jansen-Rit, 1,000 values of mu, 10,000 Heun steps each (dt 0.1 ms).

Baseline, in this process: a vectorised numpy Heun of the same arithmetic (all members at once,
a Python loop over steps). Targets (issue 4): brainspec's first run (compile included; timed in
a fresh process against numpy's time there, :func:`_timing.first_run`) at most 1/2 and a
repeated run (by turns with numpy's, :func:`_timing.best_of_pair`) at most 1/7 of the numpy
time. Also: members x steps per second for the spring
with 10^5 members, against a hand-written numba loop.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
from _timing import best_of, best_of_pair, cold_caches, first_run, report

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis, Range

MEMBERS, STEPS, DT = 1000, 10_000, 0.1
MU = np.linspace(0.0, 0.4, MEMBERS)
P = dict(A=3.25, B=22.0, J=135.0, a_1=1.0, a_2=0.8, a_3=0.25, a_4=0.25, a=0.1, b=0.05,
         nu_max=0.0025, r=0.56, v0=5.52)  # fmt: skip


def jansen_rit_rhs():
    """Jansen-Rit's right-hand side for ``(6, MEMBERS)`` states, one ``mu`` per member (numpy)."""
    A, B, J, a_1, a_2, a_3, a_4, a, b, nu_max, r, v0 = P.values()

    def sigm(v):
        return 2 * nu_max / (1 + np.exp(r * (v0 - v)))

    def f(y):
        return np.stack([
            y[3], y[4], y[5],
            A * a * sigm(y[1] - y[2]) - 2 * a * y[3] - a**2 * y[0],
            A * a * (MU + a_2 * J * sigm(a_1 * J * y[0])) - 2 * a * y[4] - a**2 * y[1],
            B * b * a_4 * J * sigm(a_3 * J * y[0]) - 2 * b * y[5] - b**2 * y[2],
        ])  # fmt: skip

    return f


def numpy_sweep():
    f = jansen_rit_rhs()
    y = np.zeros((6, MEMBERS))
    lo, hi = np.full((6, MEMBERS), np.inf), np.full((6, MEMBERS), -np.inf)
    for _ in range(STEPS):
        k0 = f(y)
        k1 = f(y + DT * k0)
        y = y + DT * (0.5 * k0 + 0.5 * k1)
        np.minimum(lo, y, out=lo)
        np.maximum(hi, y, out=hi)
    return hi - lo


def jr_sweep():
    exp = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
    exp.integration.step_size = DT
    exp.integration.duration = STEPS * DT
    exp.explorations["mu"] = Exploration(
        space=ExplorationAxis(parameter="mu", explored_values=MU.tolist()), keep=["ptp"]
    )
    return exp


def spring_sweep(members: int, steps: int):
    exp = SimulationExperiment(dynamics=Dynamics.from_db("SpringMass"))
    exp.integration.step_size, exp.integration.duration = 1.0, float(steps)
    exp.explorations["k"] = Exploration(
        space=ExplorationAxis(parameter="k", domain=Range(lo=1e-5, hi=1e-3, n=members)),
        keep=["final"],
    )
    return exp


def hand_numba_spring(members: int, steps: int):
    import numba

    @numba.njit(parallel=True, cache=False)
    def loop(k, steps, dt):
        out = np.empty((k.size, 2))
        for i in numba.prange(k.size):
            x, v = 2.0, 0.0
            for _ in range(steps):
                fx, fv = v, -k[i] * x
                x1, v1 = x + dt * fx, v + dt * fv
                x, v = x + dt * 0.5 * (fx + v1), v + dt * 0.5 * (fv - k[i] * x1)
            out[i, 0], out[i, 1] = x, v
        return out

    k = np.linspace(1e-5, 1e-3, members)
    return lambda: loop(k, steps, 1.0)


if __name__ == "__main__":
    import xarray

    import brainspec.backends.jax
    import brainspec.backends.llvm
    import brainspec.backends.numba  # noqa: F401 - imports are not part of a run

    xarray.DataArray(np.zeros(1))  # xarray probes for dask etc. on its first array: its import
    expected = numpy_sweep()
    for backend in ("auto", "llvm", "numba", "jax"):
        # each first run in a fresh process, so that none pays another's one-off set-up
        first, numpy_there = first_run("bench_exploration", "jr_sweep", backend, "numpy_sweep")
        cold_caches()
        exp = jr_sweep()
        got = exp.run(backend).explorations["mu"].data.sel(reduction="ptp").values
        np.testing.assert_allclose(got, expected.T, rtol=1e-6, atol=1e-9)
        warm, baseline = best_of_pair(lambda exp=exp, b=backend: exp.run(b), numpy_sweep, 2)
        report(
            f"JR 1000 mu x 10k steps, {backend} first run vs numpy (in a fresh process)",
            first, numpy_there, 0.5,
        )  # fmt: skip
        report(f"JR 1000 mu x 10k steps, {backend} repeated run vs numpy", warm, baseline, 1 / 7)
    members, steps = 100_000, 1000
    hand = hand_numba_spring(members, steps)
    hand()
    hand_time = best_of(hand, repeat=2)
    for backend in ("llvm", "numba"):
        exp = spring_sweep(members, steps)
        exp.run(backend)
        ours = best_of(lambda exp=exp, b=backend: exp.run(b), repeat=2)
        rate = members * steps / ours
        print(
            f"spring sweep, 10^5 members x {steps} steps on {backend}: {rate / 1e6:.1f} M member-steps/s"
        )
        report(
            f"spring 10^5 members, {backend} sweep vs hand-written parallel numba loop",
            ours,
            hand_time,
        )
