"""The spring-mass workshop notebook as a script.

It runs the notebook's cells that brainspec implements so far, prints what the notebook prints,
and writes the reports and figures to the output folder (``--out``, default ``workshop-output``).

    python examples/spring_mass_workshop.py --out workshop-output
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis, Range


def section(title: str) -> None:
    print(f"\n# {title}\n")


def spring_model() -> Dynamics:
    """Section 1.2: the undamped spring, written as metadata."""
    return Dynamics(
        name="SpringMass",
        description="Undamped spring-mass oscillator in first-order form.",
        state_variables={
            "x": {
                "description": "Displacement from equilibrium",
                "unit": "m",
                "equation": {"rhs": "v"},
                "initial_value": 2.0,
            },
            "v": {
                "description": "Velocity",
                "unit": "m_per_s",
                "equation": {"rhs": "-(k/m) * x"},
                "initial_value": 0.0,
            },
        },
        parameters={
            "k": {"description": "Spring stiffness", "unit": "N_per_m", "value": 0.0001},
            "m": {"description": "Mass", "unit": "kg", "value": 1.0},
        },
    )


def damped_model() -> Dynamics:
    """Section 1.7: damping and a constant load."""
    return Dynamics(
        name="DampedLoadedSpringMass",
        description="Spring-mass oscillator with damping and a constant load.",
        state_variables={
            "x": {
                "description": "Displacement from equilibrium",
                "unit": "m",
                "equation": {"rhs": "v"},
                "initial_value": 2.0,
            },
            "v": {
                "description": "Velocity",
                "unit": "m_per_s",
                "equation": {"rhs": "-(k/m) * x - (c/m) * v + g_eff"},
                "initial_value": 0.0,
            },
        },
        parameters={
            "k": {"description": "Spring stiffness", "unit": "N_per_m", "value": 0.0001},
            "m": {"description": "Mass", "unit": "kg", "value": 1.0},
            "c": {"description": "Damping coefficient", "unit": "kg_per_s", "value": 0.006},
            "g_eff": {
                "description": "Constant effective load",
                "unit": "m_per_s2",
                "value": 0.00015,
            },
        },
    )


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)

    section("1.2 From a second-order equation to brainspec")
    spring = spring_model()
    print(spring.render("yaml"))
    (out / "spring.md").write_text(spring.render("markdown"))
    print(f"unit check: {spring.check_units() or 'consistent'}")

    section("1.3 Run a simulation experiment")
    experiment = SimulationExperiment(dynamics=spring)
    experiment.integration.duration = 900.0
    experiment.integration.step_size = 1.0
    print(experiment.render("yaml"))
    (out / "spring_experiment.yaml").write_text(experiment.render("yaml"))
    result = experiment.run()
    print(result.integration.data)
    fig = result.integration.plot()
    fig.savefig(out / "spring_timeseries.png", dpi=120)
    x = result.integration.data.sel(variable="x")
    v = result.integration.data.sel(variable="v")
    x.attrs["description"] = "Displacement from equilibrium"
    v.attrs["description"] = "Velocity"
    print(float(x.max() - x.min()))

    section("1.4 Initial conditions: same flow, different trajectories")
    initial_conditions = np.array([[-1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]])
    fig = spring.plot(
        "x",
        kind="timeseries",
        duration=900.0,
        dt=1.0,
        n_trials=len(initial_conditions),
        u_0=initial_conditions,
        cmap="viridis",
    )
    fig.savefig(out / "spring_initial_conditions.png", dpi=120)

    section("1.5 Phase space: the geometry of the flow")
    fig, ax = plt.subplots()
    spring.state_variables["x"].domain = Range(lo=-5, hi=5)
    spring.state_variables["v"].domain = Range(lo=-0.05, hi=0.05)
    spring.plot("x", "v", kind="vectorfield", ax=ax)
    fig.savefig(out / "spring_vectorfield.png", dpi=120)
    fig = spring.plot(
        "x", "v", kind="phaseplane", duration=900.0, dt=1.0, n_trajectories=4, show_nullclines=False
    )
    fig.savefig(out / "spring_phaseplane.png", dpi=120)
    for point in spring.fixed_points():
        print(f"fixed point {point.state}: {point.stability}")

    section("1.6 Parameters: changing the system itself")
    mass_experiment = SimulationExperiment(dynamics=spring)
    mass_experiment.integration.duration = 1200.0
    mass_experiment.integration.step_size = 1.0
    mass_experiment.dynamics.state_variables["x"].initial_value = -2.0
    mass_experiment.dynamics.state_variables["v"].initial_value = 0.0
    mass_experiment.explorations["mass_sweep"] = Exploration(
        name="mass_sweep",
        space=ExplorationAxis(parameter="m", explored_values=[0.5, 1.0, 2.0]),
    )
    mass_result = mass_experiment.run()
    fig = mass_result.explorations["mass_sweep"].plot(overlay=True)
    fig.savefig(out / "mass_sweep.png", dpi=120)
    print(mass_result.explorations["mass_sweep"].data.sizes)

    section("1.7 Toward realism: damping and load")
    damped_spring = damped_model()
    print(damped_spring.render("markdown"))
    (out / "damped_spring.md").write_text(damped_spring.render("markdown"))
    damped_experiment = SimulationExperiment(dynamics=damped_spring)
    damped_experiment.integration.duration = 1800.0
    damped_experiment.integration.step_size = 1.0
    damped_result = damped_experiment.run()
    fig = damped_result.integration.plot()
    fig.suptitle("Damped oscillator state variables")
    fig.savefig(out / "damped_timeseries.png", dpi=120)
    print(f"final state: {damped_result.integration.data[-1].values}")

    damped_initial_conditions = np.array([[-2.5, 0.0], [-1.5, 0.015], [2.5, -0.01]])
    damped_spring.state_variables["x"].domain = Range(lo=-5, hi=5)
    damped_spring.state_variables["v"].domain = Range(lo=-0.05, hi=0.05)
    fig, ax = plt.subplots(figsize=(5.2, 4.8))
    damped_spring.plot("x", "v", kind="vectorfield", ax=ax, alpha=0.35, grid_n=24, stream=True)
    damped_spring.plot(
        "x",
        "v",
        kind="phase",
        ax=ax,
        duration=1800.0,
        dt=1.0,
        n_trials=len(damped_initial_conditions),
        u_0=damped_initial_conditions,
        cmap="plasma",
        lw=1.5,
    )
    params = damped_spring.parameters
    x_equilibrium = params["m"].value * params["g_eff"].value / params["k"].value
    ax.plot(x_equilibrium, 0.0, "o", color="C3", ms=7, mec="white", mew=1.0, zorder=10)
    ax.set_title("Damping turns closed loops into spirals")
    fig.tight_layout()
    fig.savefig(out / "damped_phase.png", dpi=120)
    fig = damped_spring.plot(
        "x",
        "v",
        kind="phaseplane",
        duration=1800.0,
        dt=1.0,
        n_trajectories=100,
        show_nullclines=False,
        lw=0.1,
    )
    fig.savefig(out / "damped_phaseplane.png", dpi=120)
    for point in damped_spring.fixed_points():
        print(f"fixed point {point.state}: {point.stability}")

    section("1.9 From spring-mass to neural mass models")
    neural_mass_models = Dynamics.list_db(model_type="neural_mass")
    print(neural_mass_models[:8])
    jansen_rit = Dynamics.from_db("JansenRit")
    print("state variables:", list(jansen_rit.state_variables))
    print("first parameters:", list(jansen_rit.parameters)[:8])

    section("1.9.1 Task: a single-node Jansen-Rit simulation")
    jr_experiment = SimulationExperiment(dynamics=jansen_rit)
    jr_result = jr_experiment.run()
    fig = jr_result.integration.plot(variables=["y0", "y1", "y2"])
    fig.savefig(out / "jansen_rit.png", dpi=120)
    print(f"Jansen-Rit dominant frequency of y1 - y2: {dominant_hz(jr_result):.1f} Hz")
    # TVB's defaults (v0 = 5.52 mV) oscillate at about 7 Hz, as TVB's own simulator does; the
    # 1995 paper's values (v0 = 6 mV) give its alpha rhythm
    jr1995 = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit1995")).run()
    print(f"JansenRit1995 (the paper's values): {dominant_hz(jr1995):.1f} Hz")

    section("Beyond the workshop: Jansen-Rit's bifurcation diagram in mu")
    from brainspec.schema import Continuation

    jr_experiment.continuations["mu"] = Continuation(
        free_parameters={"mu": Range(lo=-0.1, hi=0.6)}, ds=0.01, ds_max=0.1, cycles=True
    )
    from brainspec.analysis.continuation import run_continuation

    diagram = run_continuation(jr_experiment, "mu")
    for point in diagram.special_points:
        line = f"{point.kind:>14} at mu = {point.parameters['mu']:.6f}"
        if point.lyapunov is not None:  # the first Lyapunov coefficient of a Hopf point
            line += f" ({point.criticality}, l1 = {point.lyapunov:.3g})"
        print(line)
    for family in diagram.cycles:
        print(
            f"  a family of cycles from mu = {float(family['mu'][0]):.4f} to "
            f"{float(family['mu'][-1]):.4f}, ending in: {family.attrs['end_labels']}"
        )
    fig = diagram.plot("y0")
    fig.savefig(out / "jansen_rit_bifurcation.png", dpi=120)

    section("Beyond the workshop: a resting-state study on a human connectome")
    resting_state_section(out)

    print(f"\nreports and figures written to {out}/")


def dominant_hz(result) -> float:
    """The dominant frequency of Jansen-Rit's EEG-like output y1 - y2 after 200 ms (time in ms)."""
    data = result.integration.data
    eeg = (data.sel(variable="y1") - data.sel(variable="y2")).sel(time=slice(200.0, None))
    late = eeg.values - eeg.values.mean()
    spectrum = np.abs(np.fft.rfft(late))
    freqs = np.fft.rfftfreq(late.size, d=float(data.time[1] - data.time[0])) * 1000.0
    return float(freqs[spectrum.argmax()])


def resting_state_section(out: Path) -> None:
    """The resting-state study: the reduced Wong-Wang model (Deco et al. 2013) on TVB's
    76-region connectome with delays, noise, 5 minutes of BOLD, its FC and FCD, and the FC-SC
    correlation over a sweep of the global coupling."""
    import matplotlib.pyplot as plt

    from brainspec.observe.fcd import fcd_values
    from brainspec.observe.measures import fc_sc_correlation, metastability, upper_triangle
    from brainspec.plot.observations import plot_fcd, plot_matrix, plot_series
    from brainspec.schema import Exploration, ExplorationAxis, Network, Noise, Observation

    if "connectivity_76" not in Network.list_db():
        print("connectivity_76 needs the tvb-data package (pip install tvb-data); skipped")
        return
    network = Network.from_db("connectivity_76")
    experiment = SimulationExperiment(
        dynamics="ReducedWongWang", network=network, coupling="Linear"
    )
    experiment.coupling.parameters["a"].value = 0.007  # the global coupling G
    experiment.integration.step_size = 1.0  # ms; tau_s is 100 ms
    experiment.integration.duration = 300_000.0  # 5 minutes
    experiment.integration.transient_time = 2_000.0
    experiment.integration.noise = Noise(intensity={"S": 0.003}, seed=1)
    # BOLD of the NMDA gating S every TR = 2 s; the hemodynamics start at the steady state of
    # the first drive and the first 20 s are dropped (the default warm-up)
    experiment.observations = {
        "bold": Observation(kind="bold", period=2000.0, expression="S"),
        "fc": Observation(kind="functional_connectivity"),
        "fcd": Observation(kind="fcd", parameters={"window": {"value": 60_000.0},
                                                   "step": {"value": 4_000.0}}),
    }  # fmt: skip
    couplings = [0.004, 0.006, 0.007, 0.008, 0.010]
    experiment.explorations["G"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=couplings),
        replicates=3,  # every coupling with 3 noise realisations: the measures' spread
    )
    result = experiment.run()
    sweep = result.explorations["G"].observations
    weights = np.asarray(network.weights)
    fc_sc = fc_sc_correlation(sweep["fc"], weights)  # (G, replicate)
    meta = metastability(sweep["bold"].transpose("time", "node", ...))
    mean_fc = upper_triangle(sweep["fc"]).mean("pair")
    noise = result.explorations["G"].data.attrs["noise"]
    print(f"{network.number_of_nodes} regions, {sweep['bold'].sizes['time']} BOLD samples "
          f"(TR 2 s) after the warm-up, {noise} noise, 3 replicates per coupling "
          "(mean +- std across them)")  # fmt: skip
    print("   G        mean FC         FC-SC        FCD std    metastability")
    for g in couplings:
        at = {"coupling.a": g}
        spread = [fcd_values(sweep["fcd"].sel(at | {"replicate": r})).std() for r in range(3)]
        cells = [(mean_fc.sel(at).values), (fc_sc.sel(at).values), np.array(spread),
                 (meta.sel(at).values)]  # fmt: skip
        print(f"{g:6.3f}" + "".join(f"   {c.mean():6.3f} +- {c.std():5.3f}" for c in cells))
    by_coupling = fc_sc.mean("replicate")
    best = couplings[int(np.argmax(by_coupling.values))]
    print(f"the FC-SC correlation peaks at G = {best} ({float(by_coupling.max()):.2f}), where the "
          "regions' activity starts to rise: the near-critical coupling (published for such "
          "models: roughly 0.2 to 0.6)")  # fmt: skip

    fig, ax = plt.subplots(figsize=(5.0, 3.6), layout="constrained")
    ax.errorbar(couplings, by_coupling.values, yerr=fc_sc.std("replicate").values, fmt="o-",
                capsize=3)  # fmt: skip
    ax.set_xlabel("global coupling G (Linear a)")
    ax.set_ylabel("FC-SC correlation (3 noise realisations)")
    fig.savefig(out / "resting_state_fc_sc.png", dpi=130)
    fig, axes = plt.subplots(1, 2, figsize=(12.0, 5.2), layout="constrained")
    with np.errstate(divide="ignore"):
        log_weights = np.where(weights > 0, np.log10(weights), np.nan)
    plot_matrix(log_weights, axes[0], title="SC (connectivity_76)", label="log10 weight",
                labels=list(network.labels), cmap="viridis", vmin=None, vmax=None)  # fmt: skip
    best_fc = sweep["fc"].sel({"coupling.a": best, "replicate": 0})
    plot_matrix(best_fc, axes[1], title=f"BOLD FC, G = {best}")
    fig.savefig(out / "resting_state_fc.png", dpi=130)
    best_fcd = sweep["fcd"].sel({"coupling.a": best, "replicate": 0})
    left, _ = plot_fcd(best_fcd, title=f"FCD, G = {best}")
    left.figure.savefig(out / "resting_state_fcd.png", dpi=130)
    ax = plot_series(result.observations["bold"].data, nodes=[0, 1, 38, 39])
    ax.figure.savefig(out / "resting_state_bold.png", dpi=130)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("workshop-output"))
    main(parser.parse_args().out)
