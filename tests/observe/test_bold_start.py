"""The BOLD observation reports connectivity, not its own start: a steady-state start of the
hemodynamics and a warm-up that the shared neural transient cannot pass."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.observe import bold_signal, bold_steady_state
from brainspec.schema import Noise
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation


def regions(n=10, duration=600.0, sigma=0.3, x0=3.0, warmup=None, seed=2):
    """``n`` uncoupled regions (time in s): an Ornstein-Uhlenbeck rate around 1 that every
    region starts far from (x0), the shared transient of a resting-state run."""
    d = Dynamics(
        name="OURate",
        state_variables={"x": {"equation": "(1 - x)/tau", "initial_value": x0}},
        parameters={"tau": {"value": 0.05}},
    )
    exp = SimulationExperiment(dynamics=d, network={"number_of_nodes": n})
    exp.integration.step_size, exp.integration.duration = 0.002, duration
    exp.integration.time_scale = "s"
    exp.integration.noise = Noise(intensity=sigma, seed=seed)
    params = {} if warmup is None else {"warmup": Parameter(value=warmup)}
    exp.observations = {
        "bold": Observation(kind="bold", period=2.0, expression="x", parameters=params),
        "fc": Observation(kind="functional_connectivity"),
    }
    return exp


def null_mean_abs_r(series: np.ndarray) -> float:
    """E|r| of two independent series with the autocorrelation of ``series`` ``(time, node)``:
    var(r) = (1/N) sum_k rho(k)**2 (Bartlett 1946), |r| half-normal."""
    x = series - series.mean(axis=0)
    n = x.shape[0]
    acf = np.array([np.mean(np.sum(x[: n - k] * x[k:], axis=0) / np.sum(x * x, axis=0))
                    for k in range(n // 4)])  # fmt: skip
    var = (1.0 + 2.0 * np.sum(acf[1:] ** 2)) / n
    return float(np.sqrt(2.0 / np.pi * var))


def off_diagonal(fc: np.ndarray) -> np.ndarray:
    return fc[~np.eye(fc.shape[0], dtype=bool)]


@pytest.fixture(scope="module")
def resting():
    return regions().run()


def test_independent_regions_give_fc_at_the_null_level(resting):
    bold = resting.observations["bold"].data
    assert bold.attrs["warmup"] == 20.0 and float(bold["time"][0]) >= 20.0
    r = np.abs(off_diagonal(resting.observations["fc"].data.values))
    null = null_mean_abs_r(bold.values)
    assert 0.6 * null < r.mean() < 1.5 * null, (r.mean(), null)
    assert r.mean() < 0.2


def test_without_the_steady_start_and_warm_up_the_transient_is_reported_as_fc(resting):
    """The same neural drive through hemodynamics started at rest, all samples kept: the
    switch-on and the shared transient correlate every pair."""
    x = resting.integration.data.sel(variable="x").values  # (time, node), dt = 2 ms
    _, y = bold_signal(x, dt_ms=2.0, period_ms=2000.0, start="rest")
    r = np.abs(off_diagonal(np.corrcoef(y.T)))
    assert r.mean() > 0.5 > 3 * np.abs(off_diagonal(resting.observations["fc"].data.values)).mean()


def test_a_drive_that_is_on_from_the_start_gives_constant_bold_and_no_fc():
    exp = regions(n=4, duration=60.0, sigma=0.0, x0=1.0, warmup=0.0)
    exp.integration.noise = None
    result = exp.run()
    bold = result.observations["bold"].data.values
    np.testing.assert_allclose(bold, bold_steady_state(1.0), rtol=0, atol=1e-12)
    assert np.isnan(result.observations["fc"].data.values).all()  # nothing varies: no FC
