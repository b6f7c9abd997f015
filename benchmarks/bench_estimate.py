"""How close ``experiment.estimate().seconds`` comes to the run it estimates (issue 18).

Jobs: a Jansen-Rit sweep of mu (the single run and an exploration that keeps ``ptp``) at two
sizes, 100 members x 5,000 Heun steps and 1,000 members x 20,000 steps, and a 76-node
network (TVB's connectivity_76, linear coupling, delays) at 2,000 and 20,000 steps. Each is
estimated, then run (the kernel is compiled by then: the estimate compiled it), and the ratio
estimate / run printed; aim: within a factor of two either way. Also printed: what the estimate
itself took.
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np
from _timing import best_of

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Coupling, Exploration, ExplorationAxis, Network


def jr_sweep(members: int, steps: int) -> SimulationExperiment:
    exp = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
    exp.integration.step_size, exp.integration.duration = 0.1, steps * 0.1
    exp.explorations["mu"] = Exploration(
        space=ExplorationAxis(
            parameter="mu", explored_values=np.linspace(0, 0.4, members).tolist()
        ),
        keep=["ptp"],
    )
    return exp


def network_run(steps: int) -> SimulationExperiment:
    exp = SimulationExperiment(dynamics=Dynamics.from_db("Generic2dOscillator"))
    exp.network = Network.from_db("connectivity_76")
    exp.coupling = Coupling.from_db("Linear")
    exp.integration.step_size, exp.integration.duration = 0.1, steps * 0.1
    return exp


def compare(label: str, exp: SimulationExperiment, backend: str = "auto") -> None:
    start = time.perf_counter()
    cost = exp.estimate(backend)
    took = time.perf_counter() - start
    real = best_of(lambda: exp.run(backend), repeat=2)
    ratio = cost.seconds / real
    verdict = "ok" if 0.5 <= ratio <= 2 else "MISSED"
    print(
        f"{label} on {cost.integration.backend}: estimate {cost.seconds * 1e3:.1f} ms "
        f"(+ {cost.compile_seconds * 1e3:.0f} ms compiling; the estimate took {took * 1e3:.0f} ms),"
        f" run {real * 1e3:.1f} ms, ratio {ratio:.2f} (aim 0.5-2: {verdict})"
    )


if __name__ == "__main__":
    import xarray

    import brainspec.backends.llvm
    import brainspec.backends.numba  # noqa: F401 - imports are not part of a run

    xarray.DataArray(np.zeros(1))  # xarray's probe on its first array: its import
    compare("JR 100 mu x 5k steps", jr_sweep(100, 5_000))
    compare("JR 1000 mu x 20k steps", jr_sweep(1000, 20_000))
    compare("76-node network, 2k steps", network_run(2_000))
    compare("76-node network, 20k steps", network_run(20_000))
