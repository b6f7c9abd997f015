"""CMA-ES with per-node parameters and several starts, TPE, replicates, and fits in stages."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.optimize import loss, run_optimization, run_order
from brainspec.schema import (
    Exploration,
    ExplorationAxis,
    FreeParameter,
    Noise,
    Observation,
    Optimization,
    Target,
)

N = 5
A_TRUE = 0.4
I_TRUE = [0.3, -0.2, 0.1, 0.5, -0.4]


def delayed_network(a: float, drive, seed: int) -> SimulationExperiment:
    """Five noisy rate units on a random symmetric connectome with tract lengths (delays of
    5-15 steps), each with its own drive ``I``; observed by FC and each node's mean."""
    rng = np.random.default_rng(3)
    w = rng.random((N, N))
    w = (w + w.T) / 2
    np.fill_diagonal(w, 0.0)
    lengths = 10 + 20 * rng.random((N, N))
    lengths = (lengths + lengths.T) / 2
    d = Dynamics(
        name="DrivenRate",
        state_variables={"x": {"equation": "(-x + tanh(c + I))/tau", "coupling_variable": True}},
        parameters={"tau": {"value": 10.0}, "I": {"value": drive}},
        coupling_inputs={"c": {}},
    )
    network = {"number_of_nodes": N, "weights": w.tolist(), "lengths": lengths.tolist(),
               "parameters": {"conduction_speed": {"value": 2.0}}}  # fmt: skip
    exp = SimulationExperiment(dynamics=d, network=network, coupling="Linear")
    exp.coupling.parameters["a"].value = a
    exp.integration.step_size, exp.integration.duration = 1.0, 8000.0
    exp.integration.noise = Noise(intensity=0.1, seed=seed)
    exp.observations = {
        "fc": Observation(kind="functional_connectivity"),
        "mean": Observation(kind="temporal_average", period=8000.0),
    }
    return exp


@pytest.fixture(scope="module")
def synthetic():
    """The FC and node means of a run at a = 0.4 and I = I_TRUE (noise seed 1)."""
    run = delayed_network(A_TRUE, I_TRUE, seed=1).run("numba")
    return run.observations["fc"].data.values, run.observations["mean"].data.values


def targets(synthetic) -> dict:
    fc, mean = synthetic
    return {"fc": Target(observation="fc", data=fc, loss="rmse"),
            "mean": Target(observation="mean", data=mean, loss="rmse")}  # fmt: skip


def free(per_node: bool = True) -> dict:
    out = {"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=0.8)}
    if per_node:
        out["I"] = FreeParameter(value=0.0, lo=-1.0, hi=1.0, per_node=True)
    return out


def test_cma_recovers_the_coupling_and_each_nodes_drive(synthetic):
    """Fitted with other noise (seed 2) from a = 0.1, I = 0: six search dimensions.

    The loss at the true values with the fit's noise is about 0.09; the fit must get below it
    (the search found the true basin, and what is left is the noise's). Within that noise the
    coupling is known to about 0.05 and each drive to about 0.1 (measured: a 0.389 and drives
    within 0.07 after 60 generations, 0.359 and 0.085 after 25).
    """
    exp = delayed_network(0.1, 0.0, seed=2)
    exp.optimizations["fit"] = Optimization(
        free_parameters=free(), targets=targets(synthetic), max_steps=40, sigma=0.5, seed=0
    )
    fit = exp.run("numba").optimizations["fit"]
    at_truth = delayed_network(A_TRUE, I_TRUE, seed=2).run("numba").observations
    truth_loss = sum(
        loss("rmse", at_truth[k].data.values, data)
        for k, data in zip(["fc", "mean"], synthetic, strict=True)
    )
    assert fit.loss <= truth_loss
    assert abs(fit.best["coupling.a"] - A_TRUE) < 0.05
    assert np.max(np.abs(np.array(fit.best["I"]) - I_TRUE)) < 0.1
    labels = fit.history["parameter"].values.tolist()
    assert labels == ["coupling.a", "I[0]", "I[1]", "I[2]", "I[3]", "I[4]"]
    assert fit.best_experiment.dynamics.parameters["I"].value == fit.best["I"]
    assert fit.history.sizes["member"] == 4 + int(3 * np.log(6))  # CMA-ES's default for 6


def test_tpe_recovers_the_coupling(synthetic):
    exp = delayed_network(0.1, I_TRUE, seed=2)
    exp.optimizations["fit"] = Optimization(
        free_parameters=free(per_node=False), targets=targets(synthetic), method="tpe",
        max_steps=8, population=6, seed=0,
    )  # fmt: skip
    fit = exp.run("numba").optimizations["fit"]
    assert abs(fit.best["coupling.a"] - A_TRUE) < 0.05
    population = fit.history["population_loss"].values
    assert population.shape == (8, 6)
    np.testing.assert_array_equal(population.min(axis=1), fit.history["loss"].values)
    assert fit.loss == population.min()
    # the first trial is the start (a = 0.1): its loss is the start's
    start = delayed_network(0.1, I_TRUE, seed=2).run("numba").observations
    start_loss = sum(
        loss("rmse", start[k].data.values, d)
        for k, d in zip(["fc", "mean"], synthetic, strict=True)
    )
    assert population[0, 0] == pytest.approx(start_loss, rel=1e-12)
    assert "mean" not in fit.history  # TPE has no search distribution to report


def test_tpe_needs_bounds_and_one_start(synthetic):
    exp = delayed_network(0.1, I_TRUE, seed=2)
    exp.optimizations["fit"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, transform="log")},
        targets=targets(synthetic), method="tpe", max_steps=1,
    )  # fmt: skip
    with pytest.raises(SpecError, match="'coupling.a' has no lo and hi"):
        run_optimization(exp, "fit", backend="numpy")
    exp.optimizations["fit"] = Optimization(
        free_parameters=free(False), targets=targets(synthetic), method="tpe", starts=2
    )
    with pytest.raises(SpecError, match="starts are for 'cma' and 'adam'"):
        run_optimization(exp, "fit", backend="numpy")


def test_several_starts_run_as_one_generation_and_the_best_wins(synthetic):
    exp = delayed_network(0.1, I_TRUE, seed=2)
    exp.optimizations["fit"] = Optimization(
        free_parameters=free(False), targets=targets(synthetic), max_steps=3, population=4,
        starts=3, seed=5,
    )  # fmt: skip
    fit = run_optimization(exp, "fit", backend="numba")
    h = fit.history
    assert h["loss"].dims == ("step", "start") and h.sizes["start"] == 3
    assert h["population_loss"].shape == (3, 12)  # 3 starts x 4 candidates, one exploration
    assert fit.loss == pytest.approx(float(h["best_loss"].values[-1].min()))
    first = h["mean"].values[0, :, 0]  # each start's mean after its first generation
    assert np.all((first > 0.0) & (first < 0.8)) and len(set(np.round(first, 6))) == 3
    winner = int(np.argmin(h["best_loss"].values[-1]))
    line = fit.plot().axes[0].get_lines()[2]  # members, best of the step, best so far
    np.testing.assert_array_equal(line.get_ydata(), h["best_loss"].values[:, winner])


def test_a_previous_stage_sets_the_start_and_a_global_value_starts_every_node():
    from brainspec.optimize import SearchSpace

    space = SearchSpace({"I": FreeParameter(value=0.0, lo=-1.0, hi=1.0, per_node=True)},
                        n_nodes=3, starts_from={"I": 0.5})  # fmt: skip
    np.testing.assert_allclose(space.flat(space.start()), [[0.5, 0.5, 0.5]], rtol=1e-12)
    space = SearchSpace({"I": FreeParameter(value=0.0, lo=-1.0, hi=1.0, per_node=True)},
                        n_nodes=3, starts_from={"I": [0.1, 0.2, -0.3]})  # fmt: skip
    np.testing.assert_allclose(space.flat(space.start()), [[0.1, 0.2, -0.3]], rtol=1e-12)


def test_sobol_starts_lie_in_the_box_and_begin_at_the_start_values():
    from brainspec.optimize import SearchSpace

    space = SearchSpace({"a": FreeParameter(value=0.1, lo=0.0, hi=0.8),
                         "k": FreeParameter(value=2.0, lo=1.0, hi=100.0, transform="log"),
                         "b": FreeParameter(value=-3.0)}, n_nodes=1)  # fmt: skip
    z = space.starts(8, seed=0)
    values = space.flat(z)
    np.testing.assert_allclose(values[0], [0.1, 2.0, -3.0])
    assert np.all((values[:, 0] > 0) & (values[:, 0] < 0.8))
    assert np.all((values[:, 1] >= 1) & (values[:, 1] <= 100))
    assert np.allclose(space.starts(8, seed=0), z)  # reproducible with a seed
    assert np.unique(np.round(values[1:, 0], 9)).size == 7


def test_replicates_average_the_loss_over_noise_realisations(synthetic):
    fc, _ = synthetic
    exp = delayed_network(0.3, I_TRUE, seed=2)
    exp.integration.duration = 2000.0
    exp.observations = {"fc": Observation(kind="functional_connectivity")}
    data = {"fc": Target(observation="fc", data=fc, loss="rmse")}
    exp.optimizations["fit"] = Optimization(
        free_parameters=free(False), targets=data, max_steps=1, population=2, replicates=3,
        seed=1,
    )  # fmt: skip
    fit = run_optimization(exp, "fit", backend="numba")
    a = fit.history["value"].values[0, 0]
    check = delayed_network(0.3, I_TRUE, seed=2)
    check.integration.duration = 2000.0
    check.observations = exp.observations
    check.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=[a]), mode="zip",
        keep=[], replicates=3,
    )  # fmt: skip
    each = check.run("numba").explorations["a"].observations["fc"].isel(member=0)
    losses = [loss("rmse", each.isel(replicate=r).values, fc) for r in range(3)]
    assert len(set(np.round(losses, 9))) == 3  # the realisations differ
    assert float(fit.history["loss"].values[0]) == pytest.approx(np.mean(losses), rel=1e-12)


def test_a_regional_fit_starts_from_the_global_one(synthetic):
    exp = delayed_network(0.1, 0.0, seed=2)
    exp.optimizations["regional"] = Optimization(
        free_parameters={"I": FreeParameter(value=-0.9, lo=-1.0, hi=1.0, per_node=True)},
        targets=targets(synthetic), max_steps=2, population=4, sigma=0.2, seed=0,
        start_from="global",
    )  # fmt: skip
    exp.optimizations["global"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=0.8),
                         "I": FreeParameter(value=0.0, lo=-1.0, hi=1.0)},
        targets=targets(synthetic), max_steps=6, population=6, seed=0,
    )  # fmt: skip
    assert run_order(exp) == ["global", "regional"]
    result = exp.run("numba")
    first, second = result.optimizations["global"], result.optimizations["regional"]
    # the regional stage runs with the global coupling fixed, its drives from the global one
    kept = second.best_experiment.coupling.parameters["a"].value
    assert kept == pytest.approx(first.best["coupling.a"])
    # its first candidates lie around the global drive (sigma 0.2 in the search space: a
    # drive moves by at most 0.1 per unit of it there), not around its own start value -0.9
    drives = np.array(second.history["value"].values[0])
    assert np.all(np.abs(drives - first.best["I"]) < 0.3)
    assert abs(first.best["I"] + 0.9) > 0.6  # so that this tells the two starts apart


def test_stages_in_a_cycle_or_from_nothing_are_refused(synthetic):
    exp = delayed_network(0.1, 0.0, seed=2)
    spec = dict(free_parameters=free(False), targets=targets(synthetic))
    exp.optimizations["a"] = Optimization(**spec, start_from="b")
    exp.optimizations["b"] = Optimization(**spec, start_from="a")
    with pytest.raises(SpecError, match="in a cycle: a -> b -> a"):
        run_order(exp)
    exp.optimizations["b"] = Optimization(**spec, start_from="glob")
    with pytest.raises(SpecError, match="start_from 'glob' is not an optimisation"):
        exp.run("numpy")
    exp.optimizations = {"a": Optimization(**spec, start_from="b"), "b": Optimization(**spec)}
    with pytest.raises(SpecError, match="starts from 'b', which has not run"):
        run_optimization(exp, "a", backend="numpy")


def test_the_new_fields_round_trip_through_yaml(synthetic):
    exp = delayed_network(0.1, 0.0, seed=2)
    exp.optimizations["fit"] = Optimization(
        free_parameters=free(), targets=targets(synthetic), method="tpe", starts=1,
        replicates=2, start_from=None, learning_rate=0.01,
    )  # fmt: skip
    again = SimulationExperiment.from_yaml(exp.render("yaml"))
    assert again.optimizations["fit"] == exp.optimizations["fit"]
    assert again.optimizations["fit"].free_parameters["I"].per_node


def test_with_values_sets_every_kind_of_free_parameter():
    from brainspec.optimize import with_values

    exp = with_values(
        delayed_network(0.1, 0.0, seed=2),
        {"network.conduction_speed": 4.5, "coupling.a": 0.2, "I": [0.1, 0.2, 0.3, 0.4, 0.5]},
    )
    assert exp.network.conduction_speed == 4.5
    assert exp.coupling.parameters["a"].value == 0.2
    assert exp.dynamics.parameters["I"].value == [0.1, 0.2, 0.3, 0.4, 0.5]


def test_a_fit_on_a_dask_cluster_equals_the_local_fit(synthetic):
    """Each generation's chunks (per-node values in the YAML the workers read) run on the
    cluster's workers; the losses are the local ones."""
    from distributed import Client, LocalCluster

    exp = delayed_network(0.1, 0.0, seed=2)
    exp.integration.duration = exp.observations["mean"].period = 2000.0
    exp.optimizations["fit"] = Optimization(
        free_parameters=free(), targets=targets(synthetic), max_steps=2, population=4, seed=0
    )
    local = run_optimization(exp, "fit", backend="numpy")
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        remote = run_optimization(exp, "fit", backend="numpy", client=client)
    np.testing.assert_array_equal(
        remote.history["population_loss"].values, local.history["population_loss"].values
    )
    assert remote.best == local.best
