"""Network sweeps in blocks of members (issue 18): a 16-member sweep of the global coupling on
the 80-region HCP connectome with delays, against 16 single runs of the same job in this
process. Target: at most 0.3x the 16 single runs on 2 cores, and at most a quarter of
neurolib's time for its own job.

- The issue's job: SupHopf (``x`` and ``y`` coupled: two sums per edge), linear coupling,
  conduction speed 3 mm/ms (delays up to 83 ms: 829 steps of history), dt 0.1 ms, ``DURATION``
  ms; on llvm and numba, keeping reductions (``mean``) and keeping traces. ``before`` is the
  same sweep run one member at a time (the member driver, as before the block driver).
- neurolib's job: its Hopf network (Euler, diffusive coupling ``K sum_j C_ij (x_j(t - D_ij) -
  x_i)``, a = 0.25, w = 0.2, 20 mm/ms) written as a brainspec model, 10 s at dt 0.1 ms, 16
  couplings, on llvm. neurolib cannot run here (installed without its dependencies), so the
  baseline is the issue's published time for its 16 runs, 24.0 s on the issue's machine: that
  ratio compares two machines, the others are measured in this process.

Times are best-of-N wall clock; other jobs share the machine, so the ratios are the numbers to
read. Beside each wall-clock ratio, the ratio of CPU time (both threads of the sweep), which a
loaded machine disturbs less: on two free cores the sweep's wall time is about half its CPU
time, so half the CPU ratio is what the target reads on such a machine.

``python benchmarks/bench_network_sweep.py [DURATION_MS [NEUROLIB_DURATION_MS]]``.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

import numpy as np
from _timing import best_of

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from brainspec import Dynamics, SimulationExperiment, datasets
from brainspec.backends import members
from brainspec.explore.execute import run_exploration
from brainspec.schema import Coupling, Exploration, ExplorationAxis

DT = 0.1
DURATION = float(sys.argv[1]) if len(sys.argv) > 1 else 2000.0
NEUROLIB_DURATION = float(sys.argv[2]) if len(sys.argv) > 2 else 1e4  # its job: 10 s
COUPLINGS = np.linspace(0.0, 0.05, 16)
NEUROLIB_PUBLISHED_S = 24.0  # the issue: neurolib's 16 Hopf runs of 10 s at dt 0.1 ms
NEUROLIB_SINGLE_S = 1.41  # and one of them


def suphopf(hcp):
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("SupHopf"),
        network=hcp.network,
        coupling=Coupling.from_db("Linear", parameters={"a": 0.01}),
    )
    exp.integration.step_size, exp.integration.duration = DT, DURATION
    return exp


def neurolib_hopf(hcp):
    """neurolib's Hopf network (its default parameters), Euler, x sent along the edges."""
    d = Dynamics(
        state_variables={
            "x": {"equation": "(a - x**2 - y**2)*x - w*y + c", "coupling_variable": True,
                  "domain": {"lo": -0.5, "hi": 0.5}},
            "y": {"equation": "(a - x**2 - y**2)*y + w*x", "domain": {"lo": -0.5, "hi": 0.5}},
        },
        parameters={"a": {"value": 0.25}, "w": {"value": 0.2}},
        coupling_inputs={"c": {}},
    )  # fmt: skip
    coupling = Coupling(pre_expression="x_j - x_i", post_expression="K*gx",
                        parameters={"K": {"value": 0.6}})  # fmt: skip
    exp = SimulationExperiment(dynamics=d, network=hcp.network.model_copy(deep=True),
                               coupling=coupling)  # fmt: skip
    exp.network.parameters["conduction_speed"].value = 20.0
    integ = exp.integration
    integ.method, integ.step_size, integ.duration = "Euler", DT, NEUROLIB_DURATION
    integ.initial_conditions, integ.seed = "random", 0  # as neurolib: uniform in +-0.5
    return exp


def singles(exp, parameter, backend):
    def run():
        for value in COUPLINGS:
            exp.coupling.parameters[parameter].value = float(value)
            exp.run(backend)

    return run


def sweep(exp, parameter, backend, keep, one_by_one=False):
    """Exploration ``g`` of the 16 couplings, to run alone (the experiment keeps it only
    while it runs: its single runs stay single)."""
    axis = ExplorationAxis(parameter=f"coupling.{parameter}", explored_values=COUPLINGS.tolist())

    def run():
        shared = members._shared_column
        if one_by_one:  # the member driver, as every network sweep ran before the block driver
            members._shared_column = lambda values: None
        exp.explorations["g"] = Exploration(space=axis, keep=keep)
        try:
            run_exploration(exp, "g", backend=backend, progress=False)
        finally:
            members._shared_column = shared
            exp.explorations.clear()

    return run


def best_times(fn, repeat: int) -> tuple[float, float]:
    """Best wall time and best CPU time (s, every thread of the process) of ``fn()``."""
    wall = cpu = float("inf")
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        fn()
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    return wall, cpu


def main() -> None:
    hcp = datasets.load("hcp")
    print(f"16-member coupling sweeps, HCP 80 regions with delays, dt {DT} ms; threads "
          f"{members.worker_threads()}; best-of-N wall clock on a shared machine")  # fmt: skip
    for backend in ("llvm", "numba"):
        exp = suphopf(hcp)
        exp.run(backend)  # compile
        for keep in (["mean"], "trace"):
            sweep(exp, "a", backend, keep)()  # compile the block driver
            base, base_cpu = best_times(singles(exp, "a", backend), repeat=2)
            after, after_cpu = best_times(sweep(exp, "a", backend, keep), repeat=3)
            before, before_cpu = best_times(sweep(exp, "a", backend, keep, True), repeat=2)
            print(f"SupHopf {DURATION:g} ms, {backend}, keep {keep}: 16 single runs {base:.2f} s; "
                  f"sweep {after:.2f} s = {after / base:.2f}x (target <= 0.3; CPU "
                  f"{after_cpu / base_cpu:.2f}x), before {before:.2f} s = {before / base:.2f}x "
                  f"(CPU {before_cpu / base_cpu:.2f}x)")  # fmt: skip
    exp = neurolib_hopf(hcp)
    exp.run("llvm")
    sweep(exp, "K", "llvm", ["mean"])()
    one = best_of(lambda: exp.run("llvm"), repeat=2)
    ours, ours_cpu = best_times(sweep(exp, "K", "llvm", ["mean"]), repeat=2)
    print(f"neurolib's Hopf job, {NEUROLIB_DURATION / 1e3:g} s, llvm: one run {one:.2f} s "
          f"(neurolib published {NEUROLIB_SINGLE_S} s); 16-member sweep {ours:.2f} s "
          f"(CPU {ours_cpu:.2f} s) = "
          f"{ours / (16 * one):.2f}x 16 single runs; against neurolib's published "
          f"{NEUROLIB_PUBLISHED_S} s: "
          f"{ours / NEUROLIB_PUBLISHED_S:.2f}x (target <= 0.25; two machines)")  # fmt: skip


if __name__ == "__main__":
    main()
