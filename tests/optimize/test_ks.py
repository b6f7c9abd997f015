"""The Kolmogorov-Smirnov loss: FCD distributions, empirical FCD targets, refused by gradients."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from scipy.stats import ks_2samp

from brainspec import SimulationExperiment, SpecError
from brainspec.observe.fcd import fcd, fcd_values
from brainspec.optimize import loss, run_optimization, target_data
from brainspec.schema import FreeParameter, Noise, Observation, Optimization, Target


def test_ks_is_the_two_sample_statistic():
    rng = np.random.default_rng(0)
    for n, m in [(50, 50), (80, 130), (7, 300)]:
        a, b = rng.normal(0, 1, n), rng.normal(0.3, 1.2, m)
        assert loss("ks", a, b) == pytest.approx(ks_2samp(a, b).statistic, abs=1e-12)
    a = rng.normal(size=20)
    assert loss("ks", a, a) == 0.0
    assert np.isnan(loss("ks", np.full(3, np.nan), a))


def test_ks_reads_an_fcd_between_windows_that_do_not_overlap():
    rng = np.random.default_rng(1)
    t = np.arange(1, 3001) * 10.0
    series = xr.DataArray(rng.standard_normal((3000, 5)), dims=("time", "node"),
                          coords={"time": t})  # fmt: skip
    matrix = fcd(series, window=2000.0, step=500.0)
    assert matrix.attrs["overlap"] == 4
    other = rng.uniform(-0.2, 0.2, 200)
    expected = ks_2samp(fcd_values(matrix), other).statistic
    assert loss("ks", matrix, other) == pytest.approx(expected, abs=1e-12)
    # the plain array would count the overlapping windows too: another number
    assert loss("ks", matrix.values, other) != pytest.approx(expected, abs=1e-6)


def _rate_network(a: float, seed: int, n: int = 8) -> SimulationExperiment:
    rng = np.random.default_rng(5)
    w = rng.random((n, n)) * (rng.random((n, n)) < 0.5)
    w = (w + w.T) / 2
    np.fill_diagonal(w, 0.0)
    exp = SimulationExperiment(
        dynamics={"name": "Rate", "state_variables": {"x": {"equation": "(-x + tanh(c))/10",
                                                            "coupling_variable": True}},
                  "coupling_inputs": {"c": {}}},
        network={"number_of_nodes": n, "weights": w.tolist()}, coupling="Linear",
    )  # fmt: skip
    exp.coupling.parameters["a"].value = a
    exp.integration.step_size, exp.integration.duration = 1.0, 20_000.0
    exp.integration.noise = Noise(intensity=0.1, seed=seed)
    exp.observations = {"fcd": Observation(kind="fcd", parameters={
        "window": {"value": 2000.0}, "step": {"value": 500.0}})}  # fmt: skip
    return exp


def test_a_gradient_free_fit_matches_an_fcd_distribution_and_a_gradient_one_refuses_it():
    truth = _rate_network(0.5, seed=1).run("numba").observations["fcd"].data
    target = fcd_values(truth)
    exp = _rate_network(0.2, seed=2)
    exp.optimizations["fcd"] = Optimization(  # KS is flat (near 1) where no value overlaps
        free_parameters={"coupling.a": FreeParameter(value=0.2, lo=0.0, hi=0.8)},
        targets={"fcd": Target(observation="fcd", data=target, loss="ks")},
        max_steps=5, population=6, seed=0,
    )  # fmt: skip
    fit = run_optimization(exp, "fcd", backend="numba")
    start = float(fit.history["population_loss"].values[0].max())
    assert fit.loss < 0.5 * start
    assert abs(fit.best["coupling.a"] - 0.5) < 0.1  # measured on a grid: least at 0.5 (0.11)
    exp.optimizations["fcd"] = exp.optimizations["fcd"].model_copy(update={"method": "adam"})
    with pytest.raises(SpecError, match="loss 'ks' has no useful gradient"):
        run_optimization(exp, "fcd")


def test_an_empirical_fcd_pools_the_subjects_values():
    from brainspec.datasets import load

    try:
        hcp = load("hcp")
    except SpecError as err:
        pytest.skip(str(err))
    exp = SimulationExperiment(dynamics="ReducedWongWang", network=hcp.network, coupling="Linear")
    exp.observations = {
        "bold": Observation(kind="bold", period=720.0),
        "fcd": Observation(kind="fcd", parameters={"window": {"value": 57_600.0},
                                                   "step": {"value": 7200.0}}),
    }  # fmt: skip
    exp.optimizations["f"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=1.0)},
        targets={"fcd": Target(observation="fcd", data="hcp:0,1:fcd", loss="ks")},
    )  # fmt: skip
    data = target_data(exp, "f")["fcd"]
    expected = [fcd_values(fcd(load("hcp", s).bold, 57.6, 7.2)) for s in (0, 1)]
    np.testing.assert_allclose(data, np.concatenate(expected), rtol=1e-12)
    assert data.ndim == 1 and -1 <= data.min() and data.max() <= 1
    exp.optimizations["f"].targets["fcd"] = Target(observation="fcd", data="hcp:0:fcd")
    with pytest.raises(SpecError, match="matched by an fcd observation with loss 'ks'"):
        target_data(exp, "f")
