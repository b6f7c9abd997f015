"""Fitting the global coupling of a Wong-Wang network to the empirical FC of the HCP group.

The reduced Wong-Wang model with excitatory and inhibitory populations (Deco et al. 2014) runs
on the group structural connectome of the HCP subjects that neurolib ships (80 cortical AAL2
regions, tract lengths as delays at 3 mm/ms), with noise, and its BOLD FC is compared with the
group's empirical FC (Pearson's r of the upper triangles). The steps:

1. the model as it comes (every region's inhibitory weight J_i = 1) at the starting coupling;
2. feedback inhibition control (FIC) there: each region's J_i tuned so that its excitatory rate
   sits at 3 Hz (:func:`brainspec.optimize.fic`);
3. CMA-ES fits the global coupling G with those weights held (``experiment.optimizations``,
   every generation one batched exploration, the same noise in every evaluation);
4. FIC again at the fitted coupling (the weights FIC needs grow with G), and the FC of the
   tuned network there.

FIC belongs before every evaluation of the fit, at that evaluation's G
(``Optimization(tuners=[FIC()])``); here it runs at the start and at the fitted coupling, and
the fit in between holds the start's weights.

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
from brainspec.optimize import fic, loss
from brainspec.schema import FIC, FreeParameter, Noise, Observation, Optimization, Target

#: the starting global coupling (Linear coupling with a = 1 on the max-normalised SC)
G_START = 0.2
#: the fitted coupling's bounds: above about 0.5 no inhibitory weights hold every region at
#: 3 Hz on this connectome (the target state loses its stability)
G_BOUNDS = (0.05, 0.6)
#: the HCP's repetition time (ms)
TR = 720.0


def wong_wang(network, duration: float) -> SimulationExperiment:
    """ReducedWongWangExcInh on ``network``, dt 1 ms, noise 0.01 on both gating variables,
    BOLD of S_e every TR and its FC, and the mean S_e (for the rates)."""
    exp = SimulationExperiment(
        dynamics=load_model("ReducedWongWangExcInh"), network=network, coupling="Linear"
    )
    exp.coupling.parameters["a"].value = 1.0
    exp.dynamics.parameters["G"].value = G_START
    exp.integration.step_size = 1.0
    exp.integration.duration = duration
    exp.integration.noise = Noise(intensity={"S_e": 0.01, "S_i": 0.01}, seed=1)
    exp.observations = {
        "bold": Observation(kind="bold", period=TR, expression="S_e"),
        "fc": Observation(kind="functional_connectivity"),
        "mean_S_e": Observation(kind="temporal_average", period=duration, variables=["S_e"]),
    }
    return exp


def correlation(fc, empirical) -> float:
    """Pearson's r of the upper triangles."""
    return 1.0 - loss("correlation", np.asarray(fc), np.asarray(empirical))


def rates(result) -> np.ndarray:
    """The excitatory rate (Hz) at which each region's mean S_e is at rest: dS_e/dt = 0 gives
    H_e = S_e / (tau_e gamma_e (1 - S_e)); under noise, the rate its mean S_e stands for."""
    p = result.experiment.dynamics.parameters
    S_e = np.asarray(result.observations["mean_S_e"].data.values).squeeze()
    return S_e / (p["tau_e"].value * p["gamma_e"].value * (1.0 - S_e))


def describe(name: str, result, empirical) -> float:
    r = correlation(result.observations["fc"].data.values, empirical)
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
    # --quick: 30 s, enough to exercise every step but not for a meaningful FC
    duration = 30_000.0 if quick else 180_000.0
    tuning = FIC(duration=1200.0, transient=600.0, tolerance=0.01, max_iterations=8 if quick
                 else 50)  # fmt: skip
    print(f"simulated time per run: {duration / 1000:g} s at dt 1 ms "
          f"({int((duration - 20_000) / TR)} BOLD samples after the warm-up)")  # fmt: skip

    # 1. as it comes
    exp = wong_wang(data.network, duration)
    before = exp.run()
    r_before = describe(f"1. G = {G_START}, J_i = 1", before, empirical)

    # 2. FIC at the starting coupling
    tuned = fic(exp, tuning)
    print(f"2. FIC at G = {G_START}: {tuned.iterations} iterations, largest |rate - 3 Hz| "
          f"{np.abs(tuned.error).max():.4f} Hz (noise-free), J_i {tuned.values.min():.3f} to "
          f"{tuned.values.max():.3f}")  # fmt: skip

    # 3. CMA-ES fits G with the start's weights held; experiment.run() also runs the main
    #    integration: the FIC-tuned network at the starting coupling
    exp = tuned.experiment
    exp.optimizations["G"] = Optimization(
        free_parameters={"G": FreeParameter(value=G_START, lo=G_BOUNDS[0], hi=G_BOUNDS[1])},
        targets={"fc": Target(observation="fc", data="hcp:group:fc")},
        method="cma",
        max_steps=2 if quick else 6,
        population=2 if quick else 4,
        sigma=0.8,
        seed=0,
    )
    result = exp.run()
    describe(f"   G = {G_START}, J_i by FIC", result, empirical)
    fit = result.optimizations["G"]
    G_fit = fit.best["G"]
    r_fit = describe(f"3. fitted G = {G_fit:.3f}, J_i by FIC at {G_START}", fit.best_result,
                     empirical)  # fmt: skip
    fig = fit.plot()
    fig.savefig(out / "fit_wong_wang_hcp_fit.png", dpi=110)
    plt.close(fig)

    # 4. FIC at the fitted coupling
    retuned = fic(fit.best_experiment, tuning)
    print(f"4. FIC at G = {G_fit:.3f}: {retuned.iterations} iterations, largest |rate - 3 Hz| "
          f"{np.abs(retuned.error).max():.4f} Hz, mean J_i {tuned.values.mean():.3f} -> "
          f"{retuned.values.mean():.3f}")  # fmt: skip
    after = retuned.experiment.run()
    r_after = describe(f"   fitted G = {G_fit:.3f}, J_i by FIC there", after, empirical)

    print(f"FC correlation before: {r_before:.3f}, after: {r_after:.3f} "
          f"(fit with the start's weights: {r_fit:.3f}; published: tvboptim's tutorial 0.35 "
          f"with a global coupling and weight, neurolib's fits about 0.5)")  # fmt: skip

    fig, axes = plt.subplots(1, 3, figsize=(15.0, 4.8), layout="constrained")
    plot_matrix(empirical, axes[0], title="empirical FC (HCP group)")
    plot_matrix(before.observations["fc"].data, axes[1],
                title=f"before: G = {G_START}, J_i = 1 (r = {r_before:.2f})")  # fmt: skip
    plot_matrix(after.observations["fc"].data, axes[2],
                title=f"after: G = {G_fit:.3f}, FIC (r = {r_after:.2f})")  # fmt: skip
    fig.savefig(out / "fit_wong_wang_hcp_fc.png", dpi=110)
    plt.close(fig)
    print(f"figures in {out} ({time.perf_counter() - start:.0f} s)")
    return {"before": r_before, "after": r_after, "fit": r_fit, "G": G_fit}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("wong-wang-output"))
    parser.add_argument("--quick", action="store_true", help="30 s runs, a 2-step fit")
    args = parser.parse_args()
    main(args.out, quick=args.quick)
