"""Fitting the global coupling of a Wong-Wang network to the empirical FC of the HCP group.

The reduced Wong-Wang model with excitatory and inhibitory populations (Deco et al. 2014) runs
on the group structural connectome of the HCP subjects that neurolib ships (80 cortical AAL2
regions, tract lengths as delays at 3 mm/ms), with noise, and its BOLD FC is compared with the
group's empirical FC (Pearson's r of the upper triangles). The steps:

1. the model as it comes (every region's inhibitory weight J_i = 1) at the starting coupling;
2. feedback inhibition control (FIC) there: each region's J_i tuned so that its excitatory rate
   sits at 3 Hz (:func:`brainspec.optimize.fic`);
3. two CMA-ES fits of the global coupling G (``experiment.optimizations``, run by
   ``experiment.run()``: every generation one batched exploration, the same noise in every
   evaluation): one with the weights of step 2 held, and one as FIC asks for it,
   ``Optimization(tuners=[FIC()])``: every candidate G tuned by FIC before it runs (all
   candidates of a generation in one batched run per FIC iteration). The weights FIC needs
   grow with G, so a fit that holds them lets the rates drift away from 3 Hz as G moves; FIC
   at the held fit's G shows what that fit was worth.

What it printed here (180 s of BOLD per run, seeds as below): r = 0.08 as it comes (G = 0.2,
rates 4 to 29 Hz), 0.30 for the fit with the weights held (G = 0.28, rates up to 13 Hz; 0.16
once FIC re-tunes them there), 0.56 for the fit with FIC (G = 0.43; 0.64 with another noise
seed; under noise the mean rates are 3.5 to 12 Hz, above the noise-free 3 Hz). About 5 CPU
minutes.

    python examples/fit_wong_wang_hcp.py --out wong-wang-output [--quick]

The HCP-derived matrices fall under the HCP's Open Access Data Use Terms (printed below).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from brainspec import SimulationExperiment
from brainspec.datasets import load
from brainspec.models import load_model
from brainspec.optimize import fic
from brainspec.optimize.evaluate import upper_r
from brainspec.schema import FIC, FreeParameter, Noise, Observation, Optimization, Target

#: the starting global coupling (Linear coupling with a = 1 on the max-normalised SC)
G_START = 0.2
#: the fitted coupling's bounds: above about 0.5 no inhibitory weights hold every region at
#: 3 Hz on this connectome (the target state loses its stability)
G_BOUNDS = (0.05, 0.6)
#: the HCP's repetition time (ms)
TR = 720.0


def wong_wang(network, duration: float, warmup: float) -> SimulationExperiment:
    """ReducedWongWangExcInh on ``network``, dt 1 ms, noise 0.01 on both gating variables,
    BOLD of S_e every TR (the first ``warmup`` ms dropped) and its FC, and the mean S_e (for
    the rates)."""
    exp = SimulationExperiment(
        dynamics=load_model("ReducedWongWangExcInh"), network=network, coupling="Linear"
    )
    exp.coupling.parameters["a"].value = 1.0
    exp.dynamics.parameters["G"].value = G_START
    exp.integration.step_size = 1.0
    exp.integration.duration = duration
    exp.integration.noise = Noise(intensity={"S_e": 0.01, "S_i": 0.01}, seed=1)
    exp.observations = {
        "bold": Observation(
            kind="bold", period=TR, expression="S_e", parameters={"warmup": {"value": warmup}}
        ),
        "fc": Observation(kind="functional_connectivity"),
        "mean_S_e": Observation(kind="temporal_average", period=duration, variables=["S_e"]),
    }
    return exp


def rates(result) -> np.ndarray:
    """The excitatory rate (Hz) at which each region's mean S_e is at rest: dS_e/dt = 0 gives
    H_e = S_e / (tau_e gamma_e (1 - S_e)); under noise, the rate its mean S_e stands for."""
    p = result.experiment.dynamics.parameters
    S_e = np.asarray(result.observations["mean_S_e"].data.values).squeeze()
    return S_e / (p["tau_e"].value * p["gamma_e"].value * (1.0 - S_e))


def describe(name: str, result, empirical) -> float:
    r = upper_r(result.observations["fc"].data.values, empirical)
    h = rates(result)
    print(f"{name:<44} FC r = {r:5.3f}   rates {np.median(h):5.2f} Hz "
          f"(median; {h.min():.2f} to {h.max():.2f})")  # fmt: skip
    return r


def main(out: Path, quick: bool = False) -> dict[str, float]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from brainspec.plot.observations import plot_matrix

    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    data = load("hcp")
    empirical = data.fc.values
    print(f"HCP group ({data.bold.sizes['subject']} subjects): {data.network.number_of_nodes} "
          f"regions. {data.terms}")  # fmt: skip
    # 3 minutes of BOLD (250 TRs, of which the first 20 s are the hemodynamics' warm-up);
    # --quick: 10 s after a 2 s warm-up, enough to exercise every step, not for a meaningful FC
    duration, warmup = (12_000.0, 2_000.0) if quick else (180_000.0, 20_000.0)
    # FIC: noise-free runs of 2.4 s, the first 1.2 s discarded (near G = 0.45 the target state
    # relaxes in about a second); at most 30 iterations (beyond G = 0.5 none suffice)
    tuning = FIC(duration=2400.0, transient=1200.0, tolerance=0.02, max_iterations=5 if quick
                 else 30)  # fmt: skip
    steps, population = (1, 2) if quick else (6, 4)
    print(f"simulated time per run: {duration / 1000:g} s at dt 1 ms "
          f"({int((duration - warmup) / TR)} BOLD samples after the warm-up); CMA-ES: {steps} "
          f"generations of {population}")  # fmt: skip

    # 1. as it comes
    exp = wong_wang(data.network, duration, warmup)
    before = exp.run()
    r_before = describe(f"1. G = {G_START}, J_i = 1", before, empirical)

    # 2. FIC at the starting coupling
    tuned = fic(exp, tuning)
    print(f"2. FIC at G = {G_START}: {tuned.iterations} iterations, largest |rate - 3 Hz| "
          f"{np.abs(tuned.error).max():.4f} Hz (noise-free), J_i {tuned.values.min():.3f} to "
          f"{tuned.values.max():.3f}")  # fmt: skip

    # 3. the fits; the main integration is the tuned network at the starting G
    exp = tuned.experiment
    for name, tuners in (("held", []), ("fic", [tuning])):
        exp.optimizations[name] = Optimization(
            free_parameters={"G": FreeParameter(value=G_START, lo=G_BOUNDS[0], hi=G_BOUNDS[1])},
            targets={"fc": Target(observation="fc", data="hcp:group:fc")},
            method="cma", max_steps=steps, population=population, sigma=0.8, seed=0,
            tuners=tuners,
        )  # fmt: skip
    result = exp.run()
    describe(f"   G = {G_START}, J_i by FIC", result, empirical)
    held = result.optimizations["held"]
    G_held = held.best["G"]
    r_held = describe(f"3. fitted G = {G_held:.3f}, J_i held", held.best_result, empirical)
    retuned = fic(held.best_experiment, tuning)
    print(f"   FIC at G = {G_held:.3f}: {retuned.iterations} iterations, largest |rate - 3 Hz| "
          f"{np.abs(retuned.error).max():.4f} Hz, mean J_i {tuned.values.mean():.3f} -> "
          f"{retuned.values.mean():.3f}")  # fmt: skip
    describe(f"   G = {G_held:.3f}, J_i by FIC there", retuned.experiment.run(), empirical)
    fit = result.optimizations["fic"]
    G_fit = fit.best["G"]
    after = fit.best_result
    J_fit = np.asarray(after.experiment.dynamics.parameters["J_i"].value)
    r_after = describe(f"   fitted G = {G_fit:.3f} with FIC (mean J_i {J_fit.mean():.3f})", after,
                       empirical)  # fmt: skip
    other = after.experiment.model_copy(deep=True)  # the fit saw one noise realisation
    other.integration.noise.seed = 2
    describe("   the same with other noise (seed 2)", other.run(), empirical)
    fig = fit.plot()
    fig.savefig(out / "fit_wong_wang_hcp_fit.png", dpi=110)
    plt.close(fig)

    print(f"FC correlation before: {r_before:.3f}, after: {r_after:.3f} (G = {G_fit:.3f} with "
          f"FIC; the fit with the start's weights held: {r_held:.3f} at G = {G_held:.3f}; "
          "published: tvboptim's tutorial 0.35 with a global coupling and weight, neurolib's "
          "fits about 0.5)")  # fmt: skip

    fig, axes = plt.subplots(1, 3, figsize=(15.0, 4.8), layout="constrained")
    plot_matrix(data.fc, axes[0], title="empirical FC (HCP group)")
    plot_matrix(before.observations["fc"].data, axes[1],
                title=f"before: G = {G_START}, J_i = 1 (r = {r_before:.2f})")  # fmt: skip
    plot_matrix(after.observations["fc"].data, axes[2],
                title=f"after: G = {G_fit:.3f} with FIC (r = {r_after:.2f})")  # fmt: skip
    fig.savefig(out / "fit_wong_wang_hcp_fc.png", dpi=110)
    plt.close(fig)
    print(f"figures in {out} ({time.perf_counter() - start:.0f} s)")
    return {"before": r_before, "after": r_after, "held": r_held, "G": G_fit}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("wong-wang-output"))
    parser.add_argument(
        "--quick", action="store_true", help="12 s runs, one generation of 2: a smoke test"
    )
    args = parser.parse_args()
    main(args.out, quick=args.quick)
