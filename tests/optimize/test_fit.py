"""Fitting a known parameter back from synthetic data, each generation run as one exploration."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.optimize import loss, run_optimization
from brainspec.schema import FreeParameter, Noise, Observation, Optimization, Target

A_TRUE = 0.4
N = 10


def noisy_network(seed: int, a: float = A_TRUE) -> SimulationExperiment:
    """A random, symmetric 10-node connectome of noisy rate units, coupled linearly, with FC."""
    rng = np.random.default_rng(7)
    w = rng.random((N, N)) * (rng.random((N, N)) < 0.4)
    w = (w + w.T) / 2
    np.fill_diagonal(w, 0.0)
    d = Dynamics(
        name="NoisyRate",
        state_variables={"x": {"equation": "(-x + tanh(c))/tau", "coupling_variable": True}},
        parameters={"tau": {"value": 10.0}},
        coupling_inputs={"c": {}},
    )
    exp = SimulationExperiment(
        dynamics=d, network={"number_of_nodes": N, "weights": w.tolist()}, coupling="Linear"
    )
    exp.coupling.parameters["a"].value = a
    exp.integration.step_size, exp.integration.duration = 1.0, 10000.0
    exp.integration.noise = Noise(intensity=0.1, seed=seed)
    exp.observations = {"fc": Observation(kind="functional_connectivity")}
    return exp


def random_fc() -> np.ndarray:
    return np.corrcoef(np.random.default_rng(0).standard_normal((N, 50)))


@pytest.fixture(scope="module")
def fitted():
    """The FC of a run at a = 0.4 (noise seed 1) fitted from a = 0.1 with other noise (seed 2).

    Why 0.03: on a grid of step 0.01 the rmse of the FC of seeds 2 ... 6 against this target is
    least at 0.40 or 0.41 (the noise of 10 s of FC moves the optimum by about 0.01), and the
    loss there (about 0.04) is well below the loss 0.05 away (0.07 and more, seed 2 on a grid of
    0.05). Three times that spread is still a tenth of the distance from the start (0.3).
    """
    target = noisy_network(seed=1).run("numpy").observations["fc"].data.values
    exp = noisy_network(seed=2, a=0.1)
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=0.55)},
        targets={"fc": Target(observation="fc", data=target, loss="rmse")},
        max_steps=8, population=6, sigma=1.0, seed=0,
    )  # fmt: skip
    return exp, target, exp.run("numpy")


def test_the_coupling_is_recovered_from_the_fc_of_other_noise(fitted):
    _, target, result = fitted
    fit = result.optimizations["g"]
    assert abs(fit.best["coupling.a"] - A_TRUE) < 0.03
    start = loss("rmse", result.observations["fc"].data.values, target)
    assert fit.loss < 0.6 * start  # the fit improved on the start
    assert fit.history["best_loss"].values[-1] == pytest.approx(fit.loss)
    assert np.all(np.diff(fit.history["best_loss"].values) <= 0)


def test_the_history_and_the_best_result(fitted):
    exp, target, result = fitted
    fit = result.optimizations["g"]
    h = fit.history
    assert h.sizes == {"step": 8, "target": 1, "member": 6, "parameter": 1}
    assert set(h.data_vars) == {"loss", "best_loss", "target_loss", "population_loss", "mean", "value",
                                "sigma", "wall_time"}  # fmt: skip
    assert np.all(np.diff(h["wall_time"].values) > 0)
    assert np.all((h["mean"].values > 0.0) & (h["mean"].values < 0.55))
    # the best result is the best member run again, with the fit's noise: the same loss
    best = fit.best_result
    assert best.experiment.coupling.parameters["a"].value == fit.best["coupling.a"]
    assert loss("rmse", best.observations["fc"].data.values, target) == pytest.approx(
        fit.loss, abs=1e-12
    )
    assert not best.optimizations and not best.experiment.optimizations
    assert exp.coupling.parameters["a"].value == 0.1  # the experiment itself is not changed


def test_a_fit_is_deterministic_with_its_seeds():
    exp = noisy_network(seed=2, a=0.1)
    exp.integration.duration = 500.0
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=0.55)},
        targets={"fc": Target(observation="fc", data=random_fc().tolist(), loss="correlation")},
        max_steps=2, population=4, seed=5,
    )  # fmt: skip
    one = run_optimization(exp, "g", backend="numpy")
    two = run_optimization(exp, "g", backend="numpy")
    assert np.all(np.isfinite(one.history["population_loss"]))
    assert one.best == two.best and one.best["coupling.a"] != 0.1
    np.testing.assert_array_equal(one.history["population_loss"], two.history["population_loss"])


def test_a_target_of_another_size_names_both():
    exp = noisy_network(seed=2)
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=0.55)},
        targets={"fc": Target(observation="fc", data=np.eye(4).tolist())},
    )
    with pytest.raises(SpecError, match="target 'fc': the data is 4 x 4, but the experiment's "
                       "network has 10 nodes"):  # fmt: skip
        run_optimization(exp, "g", backend="numpy")


def test_a_correlation_with_data_that_does_not_vary_is_refused():
    exp = noisy_network(seed=2)
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=0.55)},
        targets={"fc": Target(observation="fc", data=np.eye(N).tolist())},
    )
    with pytest.raises(SpecError, match="target 'fc': the data does not vary"):
        run_optimization(exp, "g", backend="numpy")


def test_unknown_parameters_and_observations_get_a_did_you_mean():
    exp = noisy_network(seed=2)
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.aa": FreeParameter(value=0.1)},
        targets={"fc": Target(observation="fcc", data=np.eye(N).tolist())},
    )
    with pytest.raises(
        SpecError, match=r"free parameter 'coupling.aa' .*did you mean 'coupling.a'"
    ):
        exp.run("numpy")
    exp.optimizations["g"].free_parameters = {"tau": FreeParameter(value=10.0, transform="log")}
    with pytest.raises(SpecError, match=r"no observation 'fcc' \(did you mean 'fc'\?\)"):
        exp.run("numpy")


def test_the_figure_shows_the_loss_and_the_fc_beside_its_target(fitted, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    _, _, result = fitted
    fig = result.optimizations["g"].plot()
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles[0] == "optimization g: loss" and titles[1] == "target fc: data"
    assert titles[2].startswith("best fit (r = ")
    fig.savefig(tmp_path / "fit.png", dpi=80)
    assert (tmp_path / "fit.png").stat().st_size > 10_000


def test_without_a_noise_seed_every_generation_draws_the_same_noise():
    """One seed is drawn for the whole fit: the best member, run again, has the best loss."""
    exp = noisy_network(seed=2, a=0.1)
    exp.integration.noise.seed = None
    exp.integration.duration = 500.0
    target = np.eye(N) * 0.5 + 0.5
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=0.55)},
        targets={"fc": Target(observation="fc", data=target.tolist(), loss="rmse")},
        max_steps=3, population=4, seed=1,
    )  # fmt: skip
    fit = run_optimization(exp, "g", backend="numpy")
    again = fit.best_experiment.run("numpy").observations["fc"].data.values
    assert fit.best_experiment.integration.noise.seed is not None
    assert loss("rmse", again, target) == pytest.approx(fit.loss, abs=1e-12)


def test_a_saved_fit_comes_back(fitted, tmp_path):
    from brainspec import load_result

    _, _, result = fitted
    fit = result.optimizations["g"]
    again = load_result(result.save(tmp_path / "fit.nc")).optimizations["g"]
    assert again.best == fit.best and again.loss == fit.loss
    for name in fit.history.data_vars:
        np.testing.assert_array_equal(again.history[name].values, fit.history[name].values)
    np.testing.assert_array_equal(again.targets["fc"], fit.targets["fc"])
    rerun = again.best_experiment.run("numpy").observations["fc"].data.values
    assert loss("rmse", rerun, fit.targets["fc"]) == pytest.approx(fit.loss, abs=1e-12)
