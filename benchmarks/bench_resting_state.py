"""The resting-state study as users run it: 20 values of the global coupling on TVB's
connectivity_76 (reduced Wong-Wang, delays, noise), 5 minutes of BOLD and its FC per member.

Two ways, each in a fresh process (time and peak resident memory, its imports excluded):

- the exploration: every member's BOLD and FC streamed as it runs, no traces kept;
- the baseline: a loop of single runs, each keeping its trace and computing BOLD and FC from it
  (what a script without per-member observations does).

The two give the same FC per member (common random numbers): the script checks it.
Target (issue 16): the exploration no slower than the loop, and with less memory.
"""

from __future__ import annotations

import json
import subprocess
import sys

COUPLINGS = [0.004 + 0.0004 * i for i in range(20)]

SETUP = """
import json, resource, time
import numpy as np
from brainspec import SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis, Network, Noise, Observation
exp = SimulationExperiment(dynamics="ReducedWongWang", network=Network.from_db("connectivity_76"),
                           coupling="Linear")
exp.integration.step_size, exp.integration.duration = 1.0, 300_000.0
exp.integration.transient_time = 2_000.0
exp.integration.noise = Noise(intensity={"S": 0.003}, seed=1)
exp.observations = {"bold": Observation(kind="bold", period=2000.0, expression="S"),
                    "fc": Observation(kind="functional_connectivity")}
couplings = json.loads(COUPLINGS)
start = time.perf_counter()
"""

SWEEP = """
exp.explorations["G"] = Exploration(space=ExplorationAxis(parameter="coupling.a",
                                                          explored_values=couplings))
from brainspec.explore.execute import run_exploration
fc = run_exploration(exp, "G", seed=1).observations["fc"].values
"""

LOOP = """
fc = []
for a in couplings:
    exp.coupling.parameters["a"].value = a
    fc.append(exp.run().observations["fc"].data.values)
fc = np.stack(fc)
"""

REPORT = """
seconds = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # MiB on Linux
np.save(OUT, fc)
print(json.dumps({"seconds": seconds, "peak_mib": peak}))
"""


def measure(body: str, out: str) -> dict:
    code = (SETUP + body + REPORT).replace("COUPLINGS", repr(json.dumps(COUPLINGS)))
    code = code.replace("OUT", repr(out))
    done = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    import tempfile
    from pathlib import Path

    import numpy as np

    folder = Path(tempfile.mkdtemp(prefix="brainspec-bench-"))
    loop = measure(LOOP, str(folder / "loop.npy"))
    sweep = measure(SWEEP, str(folder / "sweep.npy"))
    same = np.allclose(np.load(folder / "loop.npy"), np.load(folder / "sweep.npy"), rtol=1e-10)
    print(f"20 couplings x 5 min of BOLD + FC on connectivity_76 (per member FC equal: {same})")
    for name, m in (("loop of single runs", loop), ("exploration", sweep)):
        print(f"  {name:>20}: {m['seconds']:6.1f} s, peak memory {m['peak_mib']:6.0f} MiB")
    ratio = sweep["seconds"] / loop["seconds"]
    memory = sweep["peak_mib"] / loop["peak_mib"]
    verdict = "ok" if ratio <= 1.0 and memory < 1.0 else "MISSED"
    print(f"  exploration / loop: time {ratio:.2f}, peak memory {memory:.2f} (target <= 1, < 1: "
          f"{verdict})")  # fmt: skip
    if not same:
        raise SystemExit("the exploration's FC differs from the loop's")


if __name__ == "__main__":
    main()
