"""One CMA-ES generation of a resting-state fit against the same members run one at a time.

The job (issue 17): the reduced Wong-Wang model on the HCP group's 80-region connectome with
its tract lengths as delays, noise, BOLD at TR 720 ms and its FC, the FC's correlation with the
group's empirical FC as the loss. A generation of 32 candidate couplings runs as one exploration
(`brainspec.optimize.search`, one step of 32); the baseline is the loop a user writes: 32 single
runs of the experiment with each coupling, each FC compared with the data. Both on llvm, both
warm (compiled before timing), in this process; the losses must be the same numbers.

``--quick`` runs 30 s of model time instead of 80 s (the BOLD drops its first 20 s).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

import numpy as np

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from brainspec import SimulationExperiment, datasets
from brainspec.optimize import loss, search, with_values
from brainspec.schema import Coupling, FreeParameter, Noise, Observation, Optimization, Target

MEMBERS = 32
SECONDS = 30 if "--quick" in sys.argv else 80  # BOLD drops its first 20 s (warm-up)


def experiment() -> SimulationExperiment:
    hcp = datasets.load("hcp")
    exp = SimulationExperiment(
        dynamics="ReducedWongWang",
        network=hcp.network,
        coupling=Coupling.from_db("Linear", parameters={"a": 0.2}),
    )
    exp.integration.step_size, exp.integration.duration = 1.0, SECONDS * 1000.0
    exp.integration.noise = Noise(intensity={"S": 0.003}, seed=1)
    exp.observations = {
        "bold": Observation(kind="bold", period=720.0),
        "fc": Observation(kind="functional_connectivity"),
    }
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.2, lo=0.0, hi=0.6)},
        targets={"fc": Target(observation="fc", data=hcp.fc.values)},
        max_steps=1, population=MEMBERS, seed=0,
    )  # fmt: skip
    return exp


def main() -> None:
    exp = experiment()
    data = exp.optimizations["g"].targets["fc"].data
    search(exp, "g", backend="llvm")  # compile
    start = time.perf_counter()
    fit = search(exp, "g", backend="llvm")
    generation = time.perf_counter() - start
    couplings = fit.history["value"].values[0]  # the generation's best; the members' values:
    members = fit.history["population_loss"].values[0]
    values = _members(exp)
    single = with_values(exp, {})
    single.run("llvm")  # compile
    start = time.perf_counter()
    looped = []
    for a in values:
        single.coupling.parameters["a"].value = float(a)
        fc = single.run("llvm").observations["fc"].data.values
        looped.append(loss("correlation", fc, np.asarray(data)))
    loop = time.perf_counter() - start
    same = np.allclose(looped, members, rtol=1e-10, atol=1e-12)
    print(f"{MEMBERS} members, 80 regions with delays, {SECONDS} s of model time at dt 1 ms, llvm")
    print(f"  one generation (one exploration): {generation:.2f} s")
    print(f"  {MEMBERS} single runs in a loop:     {loop:.2f} s")
    print(f"  ratio generation / loop: {generation / loop:.2f}; the same losses: {same}")
    print(f"  best of the generation: a = {couplings[0]:.3f}, FC r = {1 - fit.loss:.3f}")


def _members(exp) -> np.ndarray:
    """The couplings of the generation's members (CMA-ES's first draw with the same seed)."""
    from brainspec.optimize.search import MultiStartCMA, SearchSpace

    opt = exp.optimizations["g"]
    space = SearchSpace(opt.free_parameters, exp.network.number_of_nodes)
    searcher = MultiStartCMA(space.starts(1, opt.seed), opt.sigma, MEMBERS, opt.seed)
    return space.values(searcher.ask())["coupling.a"]


if __name__ == "__main__":
    main()
