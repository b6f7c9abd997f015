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

Each in a fresh process: warm time (after the compiling call; best of 3 with ``--quick``),
compile time, and memory: XLA's own account of the computation's buffers (arguments, outputs
and the peak of its temporaries: what the gradient itself holds, the noise included), the
warm run's growth of the resident memory (Linux ``VmHWM``, reset before it through
``/proc/self/clear_refs``; an allocator may reuse what the compiler freed) over the process's
resident memory before it (jax's runtime, about 290 MiB), and the peak while compiling (XLA's
compiler needs more than the run). Ratios against the forward runs measured in this
run. Aim (issue 17): the gradient at most 3x its forward run, under 250 MB. ``--quick`` runs
6,000 steps (and the gradient without checkpointing, whose memory grows with the steps).
"""

from __future__ import annotations

import json
import subprocess
import sys

TVBOPTIM = {"gradient_s": 2.48, "memory_mb": 763, "checkpointed_mb": 223, "ratio": 6.3}

CHILD = r"""
import json, sys, time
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

def status(field):
    with open("/proc/self/status") as f:
        line = next(l for l in f if l.startswith(field + ":"))
    return int(line.split()[1]) / 1024  # MiB

def reset_peak():
    with open("/proc/self/clear_refs", "w") as f:  # Linux: VmHWM := VmRSS
        f.write("5")

if which == "llvm":
    run = exp.model_copy(deep=True)
    run.optimizations = {}
    call = lambda: run.run("llvm")
else:
    from brainspec.optimize.differentiable import differentiable
    f = differentiable(exp, "fit", checkpoint=which != "gradient_full")
    call = (lambda: f.loss(values)) if which == "forward" else (lambda: f.value_and_grad(values))
base = status("VmRSS")
start = time.perf_counter()
call()
first = time.perf_counter() - start
compile_peak = status("VmHWM")
best, run_peak = float("inf"), 0.0
for _ in range(int(sys.argv[3])):
    resident = status("VmRSS")
    reset_peak()
    start = time.perf_counter()
    call()
    best = min(best, time.perf_counter() - start)
    run_peak = max(run_peak, status("VmHWM") - resident)
xla = None
if which != "llvm":  # XLA's own account of the buffers: arguments, outputs, temporaries
    import jax
    from brainspec.backends.jax import x64
    with x64():
        fn = f._jitted["loss" if which == "forward" else "grad"]
        stats = fn.lower(f._theta(values), jax.numpy.asarray(f.W)).compile().memory_analysis()
    xla = (stats.argument_size_in_bytes + stats.output_size_in_bytes
           + stats.temp_size_in_bytes) / 2**20
print(json.dumps({"seconds": best, "compile": first - best, "base_mib": base,
                  "compile_peak_mib": compile_peak, "run_mib": run_peak, "xla_mib": xla}))
"""


def measure(which: str, steps: int, repeat: int) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", CHILD, which, str(steps), str(repeat)],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    quick = "--quick" in sys.argv
    steps, repeat = (6_000, 3) if quick else (60_000, 1)
    kinds = ("forward", "gradient", "llvm") + (("gradient_full",) if quick else ())
    runs = {w: measure(w, steps, repeat) for w in kinds}
    print(f"80-region delayed RWW + BOLD + FC, {steps} steps at dt 1 ms (fresh process each)")
    for which, r in runs.items():
        xla = "" if r["xla_mib"] is None else f"XLA buffers {r['xla_mib']:6.1f} MiB; "
        print(f"  {which:14s} {r['seconds']:7.3f} s warm (compile {r['compile']:6.1f} s); {xla}"
              f"the warm run's resident growth {r['run_mib']:4.0f} MiB over "
              f"{r['base_mib']:.0f} MiB (peak while compiling {r['compile_peak_mib']:.0f} MiB)")  # fmt: skip
    grad, fwd, llvm = runs["gradient"], runs["forward"], runs["llvm"]
    print(f"gradient / jax forward: {grad['seconds'] / fwd['seconds']:.2f} (target <= 3; "
          f"tvboptim {TVBOPTIM['ratio']})")  # fmt: skip
    print(f"gradient / llvm forward: {grad['seconds'] / llvm['seconds']:.2f}")
    if "gradient_full" in runs:
        print(
            f"checkpointed / full gradient time: "
            f"{grad['seconds'] / runs['gradient_full']['seconds']:.2f} (tvboptim 1.28)"
        )
    scale = 60_000 / steps
    print(f"tvboptim (60,000 steps, their CPU): gradient {TVBOPTIM['gradient_s']} s, "
          f"{TVBOPTIM['memory_mb']} MB ({TVBOPTIM['checkpointed_mb']} MB checkpointed)"
          + (f"; ours extrapolated linearly: {grad['seconds'] * scale:.2f} s" if scale > 1 else ""))  # fmt: skip


if __name__ == "__main__":
    main()
