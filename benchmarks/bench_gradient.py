"""The gradient of a whole resting-state fit through the simulation (issue 17's speed anchor).

tvboptim's published figures: the gradient of an 84-region delayed reduced Wong-Wang network,
60,000 steps at dt 1 ms, takes 2.48 s and 763 MB on CPU (223 MB with checkpointing, 1.28x
slower), 6.3x its forward run. The same job here, on the 80 cortical regions of the HCP group
connectome (``brainspec.datasets.load("hcp")``, tract lengths at 3 mm/ms: delays up to 83
steps), noise on S, BOLD (TR 720 ms) and its FC against the group's empirical FC
(correlation loss), the gradient with respect to the global coupling and ``w``:

- the gradient (``value_and_grad``, checkpointed chunks; and without checkpointing);
- the forward run of the same jax function (its loss, no gradient);
- brainspec's compiled forward run (``experiment.run("llvm")``: simulation, BOLD and FC).

Each in a fresh process: warm time (best of 3 after the compiling call), compile time, and
peak resident memory (``ru_maxrss``) with the memory before the first compile (the process
with jax imported and the noise drawn) subtracted as well. Ratios against the forward runs
measured in this run. Aim (issue 17): the gradient at most 3x its forward run, under 250 MB.
``--quick`` runs 6,000 steps.
"""

from __future__ import annotations

import json
import subprocess
import sys

TVBOPTIM = {"gradient_s": 2.48, "memory_mb": 763, "checkpointed_mb": 223, "ratio": 6.3}

CHILD = r"""
import json, resource, sys, time
import numpy as np
from brainspec import SimulationExperiment
from brainspec.datasets import load
from brainspec.schema import Coupling, FreeParameter, Noise, Observation, Optimization, Target

which, steps = sys.argv[1], int(sys.argv[2])
hcp = load("hcp")
exp = SimulationExperiment(dynamics="ReducedWongWang", network=hcp.network,
                           coupling=Coupling.from_db("Linear", parameters={"a": 0.5}))
exp.integration.step_size, exp.integration.duration = 1.0, float(steps)
exp.integration.noise = Noise(intensity={"S": 0.003}, seed=1)
warmup = 20_000.0 if steps >= 60_000 else steps / 3
exp.observations = {"bold": Observation(kind="bold", period=720.0, expression="S",
                                        parameters={"warmup": {"value": warmup}}),
                    "fc": Observation(kind="functional_connectivity")}
exp.optimizations["fit"] = Optimization(
    free_parameters={"coupling.a": FreeParameter(value=0.5, lo=0.0, hi=2.0),
                     "w": FreeParameter(value=0.6, lo=0.0, hi=1.0)},
    targets={"fc": Target(observation="fc", data=hcp.fc.values)}, method="adam")
values = {"coupling.a": 0.5, "w": 0.6}

def rss():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # MiB on Linux

if which == "llvm":
    run = exp.model_copy(deep=True)
    run.optimizations = {}
    call = lambda: run.run("llvm")
    base = rss()
else:
    from brainspec.optimize.differentiable import differentiable
    f = differentiable(exp, "fit", checkpoint=which != "gradient_full")
    call = (lambda: f.loss(values)) if which == "forward" else (lambda: f.value_and_grad(values))
    base = rss()
start = time.perf_counter()
call()
first = time.perf_counter() - start
best = float("inf")
for _ in range(3):
    start = time.perf_counter()
    call()
    best = min(best, time.perf_counter() - start)
print(json.dumps({"seconds": best, "compile": first - best, "peak_mib": rss(), "base_mib": base}))
"""


def measure(which: str, steps: int) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", CHILD, which, str(steps)], check=True, capture_output=True, text=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    steps = 6_000 if "--quick" in sys.argv else 60_000
    runs = {w: measure(w, steps) for w in ("forward", "gradient", "gradient_full", "llvm")}
    print(f"80-region delayed RWW + BOLD + FC, {steps} steps at dt 1 ms (fresh process each)")
    for which, r in runs.items():
        print(f"  {which:14s} {r['seconds']:7.3f} s warm (compile {r['compile']:6.1f} s), peak "
              f"{r['peak_mib']:6.0f} MiB, {r['peak_mib'] - r['base_mib']:6.0f} MiB over the "
              f"{r['base_mib']:.0f} MiB before it ran")  # fmt: skip
    grad, fwd, llvm = runs["gradient"], runs["forward"], runs["llvm"]
    print(f"gradient / jax forward: {grad['seconds'] / fwd['seconds']:.2f} (target <= 3; "
          f"tvboptim {TVBOPTIM['ratio']})")  # fmt: skip
    print(f"gradient / llvm forward: {grad['seconds'] / llvm['seconds']:.2f}")
    print(f"checkpointed / full gradient time: "
          f"{grad['seconds'] / runs['gradient_full']['seconds']:.2f} (tvboptim 1.28)")
    scale = 60_000 / steps
    print(f"tvboptim (60,000 steps, their CPU): gradient {TVBOPTIM['gradient_s']} s, "
          f"{TVBOPTIM['memory_mb']} MB ({TVBOPTIM['checkpointed_mb']} MB checkpointed)"
          + (f"; ours extrapolated linearly: {grad['seconds'] * scale:.2f} s" if scale > 1 else ""))  # fmt: skip


if __name__ == "__main__":
    main()
