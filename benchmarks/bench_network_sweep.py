"""Network sweeps in blocks of members (issue 18): a 16-member sweep of the global coupling on
the 80-region HCP connectome with delays, against 16 single runs of the same job in this
process. Target: at most 0.3x the 16 single runs on 2 cores, and at most a quarter of
neurolib's time for its own job, neurolib run here as the baseline.

- The issue's job: SupHopf (``x`` and ``y`` coupled: two sums per edge), linear coupling,
  conduction speed 3 mm/ms (delays up to 83 ms: 829 steps of history), dt 0.1 ms, ``DURATION``
  ms; on llvm and numba, keeping reductions (``mean``) and keeping traces. ``before`` is the
  same sweep run one member at a time (the member driver, as before the block driver).
- neurolib's job: 16 runs of its ``HopfModel`` (neurolib 0.6.2, a numba loop: Euler, diffusive
  coupling ``K_gl sum_j Cmat_ij (x_j(t - D_ij) - x_i)``, a = 0.25, w = 0.2, 20 mm/ms, dt
  0.1 ms, ``NEUROLIB_DURATION`` ms: 10 s), one per value of ``K_gl`` in ``COUPLINGS``, on
  brainspec's own HCP connectome (its weights as ``Cmat``, its tract lengths in mm as
  ``Dmat``), against the same job written as a brainspec model and run as one 16-member
  sweep on llvm. neurolib's first run compiles its loop and is not timed. Its time is the
  16 runs one after the other, each taking the mean of its ``x`` trace (the sweep keeps that
  mean); "one run" is the fastest of them, against brainspec's one run (best of 2).

Both programs run the same equations from the same state. neurolib takes ``Cmat`` as given
(diagonal zeroed; its docstring says normalised, its code does not), rounds delays to
``around(length / signalV / dt)`` steps as brainspec does (``rint``), holds the history before
t = 0 constant at the initial state (``xs_init`` of one column, repeated over the longest
delay) as brainspec does for ``initial_value`` starts, and has no noise by default
(``sigma_ou = 0``; it still draws its normals each run, which is part of its time). Its random
start is one uniform draw in +-0.5 per node; brainspec's ``initial_conditions: random`` would
draw every row of the history anew, so the benchmark draws the start once (seeded) and gives
it to both: neurolib as ``xs_init``/``ys_init``, brainspec as per-node ``initial_value``.
Before timing, the ``x`` traces of one run of each at the largest coupling are compared over
the whole duration, and after it the sweep's member means against neurolib's 16 runs: both
max abs differences are printed. They are round-off (the sums run in another order), which
grows along the orbits: x within 4e-14 after 2 s, 1.2e-11 after 10 s; the means within 2e-14.

Times are best-of-N wall clock (neurolib's 16 runs: once); other jobs share the machine, so
the ratios are the numbers to read. Beside each wall-clock ratio, the ratio of CPU time (both
threads of the sweep; neurolib's loop runs on one), which a loaded machine disturbs less: on
two free cores the sweep's wall time is about half its CPU time, so half the CPU ratio is what
the target reads on such a machine.

Needs neurolib and dpath (``make`` installs both: neurolib without its other dependencies).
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
SPEED = 20.0  # mm/ms, neurolib's signalV


def suphopf(hcp):
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("SupHopf"),
        network=hcp.network,
        coupling=Coupling.from_db("Linear", parameters={"a": 0.01}),
    )
    exp.integration.step_size, exp.integration.duration = DT, DURATION
    return exp


def start(n: int) -> np.ndarray:
    """``(2, n)``: neurolib's kind of random start (``x`` and ``y`` uniform in +-0.5 per node),
    drawn once for both programs."""
    return np.random.default_rng(0).uniform(-0.5, 0.5, (2, n))


def neurolib_hopf(hcp, x0):
    """neurolib's Hopf network (its default parameters), Euler, x sent along the edges, from
    the state ``x0`` (its history before t = 0: that state)."""
    d = Dynamics(
        state_variables={
            "x": {"equation": "(a - x**2 - y**2)*x - w*y + c", "coupling_variable": True,
                  "initial_value": x0[0].tolist()},
            "y": {"equation": "(a - x**2 - y**2)*y + w*x", "initial_value": x0[1].tolist()},
        },
        parameters={"a": {"value": 0.25}, "w": {"value": 0.2}},
        coupling_inputs={"c": {}},
    )  # fmt: skip
    coupling = Coupling(pre_expression="x_j - x_i", post_expression="K*gx",
                        parameters={"K": {"value": 0.6}})  # fmt: skip
    exp = SimulationExperiment(dynamics=d, network=hcp.network.model_copy(deep=True),
                               coupling=coupling)  # fmt: skip
    exp.network.parameters["conduction_speed"].value = SPEED
    integ = exp.integration
    integ.method, integ.step_size, integ.duration = "Euler", DT, NEUROLIB_DURATION
    return exp


def neurolib_model(hcp, x0):
    """neurolib's own ``HopfModel`` on the same connectome, from the same state, no noise."""
    from neurolib.models.hopf import HopfModel

    net = hcp.network
    model = HopfModel(Cmat=net.weight_matrix(), Dmat=net.length_matrix())
    model.params.update(dt=DT, duration=NEUROLIB_DURATION, signalV=SPEED, sigma_ou=0.0,
                        xs_init=x0[0][:, None], ys_init=x0[1][:, None])  # fmt: skip
    return model


def neurolib_runs(model):
    """neurolib's 16 runs one after the other: (wall, CPU, fastest run) in s and the mean of
    ``x`` per run and node."""
    means, times = [], []
    start_wall, start_cpu = time.perf_counter(), time.process_time()
    for value in COUPLINGS:
        begin = time.perf_counter()
        model.params.K_gl = float(value)
        model.run()
        means.append(model.x.mean(axis=1))
        times.append(time.perf_counter() - begin)
    wall, cpu = time.perf_counter() - start_wall, time.process_time() - start_cpu
    return wall, cpu, min(times), np.array(means)


def singles(exp, parameter, backend):
    def run():
        for value in COUPLINGS:
            exp.coupling.parameters[parameter].value = float(value)
            exp.run(backend)

    return run


def sweep(exp, parameter, backend, keep, one_by_one=False):
    """Exploration ``g`` of the 16 couplings, to run alone (the experiment keeps it only
    while it runs: its single runs stay single); the run returns its result."""
    axis = ExplorationAxis(parameter=f"coupling.{parameter}", explored_values=COUPLINGS.tolist())

    def run():
        shared = members._shared_column
        if one_by_one:  # the member driver, as every network sweep ran before the block driver
            members._shared_column = lambda values: None
        exp.explorations["g"] = Exploration(space=axis, keep=keep)
        try:
            return run_exploration(exp, "g", backend=backend, progress=False)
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


def against_neurolib(hcp) -> None:
    """neurolib's 16 runs and brainspec's 16-member sweep of the same job, checked equal first."""
    x0 = start(hcp.network.number_of_nodes)
    model, exp = neurolib_model(hcp, x0), neurolib_hopf(hcp, x0)
    strongest = float(COUPLINGS[-1])
    model.params.K_gl = exp.coupling.parameters["K"].value = strongest
    model.run()  # compiles neurolib's loop (numba): not timed
    x = exp.run("llvm").integration.data.sel(variable="x").transpose("node", "time").values
    print(f"neurolib's Hopf job, {NEUROLIB_DURATION / 1e3:g} s, 20 mm/ms: x of one neurolib run "
          f"and one brainspec run (llvm) at K = {strongest:g} from the same state, max |diff| "
          f"{np.abs(x - model.x).max():.1e} over {x.size} values (max |x| "
          f"{np.abs(model.x).max():.2f})")  # fmt: skip
    del x
    base, base_cpu, base_one, base_means = neurolib_runs(model)
    means = sweep(exp, "K", "llvm", ["mean"])().data.sel(reduction="mean", variable="x").values
    one = best_of(lambda: exp.run("llvm"), repeat=2)
    ours, ours_cpu = best_times(sweep(exp, "K", "llvm", ["mean"]), repeat=2)
    ratio = ours / base
    print(f"  the sweep's mean x per member and node against neurolib's 16 runs: max |diff| "
          f"{np.abs(means - base_means).max():.1e}")  # fmt: skip
    print(f"  one run: neurolib {base_one:.2f} s (fastest of its 16), brainspec llvm {one:.2f} s "
          f"= {one / base_one:.2f}x")  # fmt: skip
    print(f"  16 couplings: neurolib 16 runs {base:.2f} s (CPU {base_cpu:.2f} s); brainspec "
          f"16-member sweep {ours:.2f} s (CPU {ours_cpu:.2f} s) = {ratio:.2f}x (target <= 0.25: "
          f"{'ok' if ratio <= 0.25 else 'MISSED'}; CPU {ours_cpu / base_cpu:.2f}x), "
          f"{ours / (16 * one):.2f}x 16 brainspec single runs")  # fmt: skip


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
    against_neurolib(hcp)


if __name__ == "__main__":
    main()
