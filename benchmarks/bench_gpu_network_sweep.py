"""A 256-member network sweep on a GPU against the CPU (issue 18): the global coupling of SupHopf
on the 80-region HCP connectome with delays (conduction speed 3 mm/ms), dt 0.1 ms, keeping each
member's mean, on jax (the GPU when jax sees one) and on llvm (every core of this machine, the
batched network driver) in this process.

Printed: jax's device, both wall times (jax warm, after its compile; llvm warm), the ratio, and
the largest difference of the members' means between the two backends (the same arithmetic in
another order: round-off). Without a GPU it runs on jax's CPU device, which is only a check
that the script works.

``python benchmarks/bench_gpu_network_sweep.py [DURATION_MS [MEMBERS]]`` (default 2000, 256).
"""

from __future__ import annotations

import os
import sys
import tempfile

import numpy as np
from _timing import best_of

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from brainspec import Dynamics, SimulationExperiment, datasets
from brainspec.explore.execute import run_exploration
from brainspec.schema import Coupling, Exploration, ExplorationAxis

DURATION = float(sys.argv[1]) if len(sys.argv) > 1 else 2000.0
MEMBERS = int(sys.argv[2]) if len(sys.argv) > 2 else 256


def coupling_sweep() -> SimulationExperiment:
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("SupHopf"),
        network=datasets.load("hcp").network,
        coupling=Coupling.from_db("Linear", parameters={"a": 0.01}),
    )
    exp.integration.step_size, exp.integration.duration = 0.1, DURATION
    values = np.linspace(0.0, 0.05, MEMBERS).tolist()
    exp.explorations["g"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=values), keep=["mean"]
    )
    return exp


def run(exp, backend: str) -> np.ndarray:
    return run_exploration(exp, "g", backend=backend, progress=False).data.values


if __name__ == "__main__":
    import jax

    exp = coupling_sweep()
    device = jax.devices()[0]
    means = {b: run(exp, b) for b in ("jax", "llvm")}  # compiles both
    seconds = {b: best_of(lambda b=b: run(exp, b), repeat=2) for b in means}
    difference = float(np.max(np.abs(means["jax"] - means["llvm"])))
    print(f"{MEMBERS} couplings x {DURATION:g} ms, HCP 80 regions with delays, dt 0.1 ms")
    print(f"  jax on {device.platform} ({device.device_kind}): {seconds['jax']:.2f} s")
    print(f"  llvm on {os.cpu_count()} CPUs: {seconds['llvm']:.2f} s")
    print(f"  jax / llvm: {seconds['jax'] / seconds['llvm']:.2f}; means agree to {difference:.1e}")
