"""Noise and monitors of TVB simulators converted with ``SimulationExperiment.from_tvb``."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import SimulationExperiment

from . import _tvb

pytest.importorskip("tvb.simulator.simulator", reason="tvb-library is not installed")


def _autocorrelation(x, lag):
    x = x - x.mean(axis=0)
    return float((x[lag:] * x[:-lag]).mean() / (x * x).mean())


def test_additive_noise_gives_tvbs_statistics():
    """TVB's Linear node (dx = gamma x dt + sqrt(2 nsig) dW, an Ornstein-Uhlenbeck process with
    correlation time 1/|gamma| = 1 ms and variance nsig/|gamma|) on 32 uncoupled nodes for
    2000 ms, stochastic Heun at 0.1 ms. TVB draws its own stream, so the statistics are
    compared: mean, variance and the autocorrelation at 1 ms (exp(-1)).

    Tolerances: with 2000 ms per node and a correlation time of 1 ms each run holds about
    32 * 2000 / 2 = 32 000 independent samples, so the mean's standard error is
    sqrt(0.01 / 32 000) = 5.6e-4 and the variance's about sqrt(2 / 32 000) = 0.8 %; the two
    runs differ by sqrt(2) times that. The bounds are 5 such standard errors of the difference
    (mean 4e-3, variance 6 %, autocorrelation 0.03), never reached by chance (seeds fixed),
    and a wrong noise scale (g = nsig instead of sqrt(2 nsig): 20 times too weak in variance),
    a wrong factor 2 or a missing sqrt(dt) falls far outside them.
    """
    from tvb.simulator import coupling, integrators, models, noise

    n, dt, length, gamma, nsig = 32, 0.1, 2000.0, -1.0, 0.01
    model = models.Linear(gamma=np.array([gamma]))
    conn = _tvb.connectivity(np.zeros((n, n)))
    integrator = integrators.HeunStochastic(
        dt=dt, noise=noise.Additive(nsig=np.array([nsig]), noise_seed=11)
    )
    sim = _tvb.simulator(
        model, conn, coupling.Linear(a=np.array([0.0])), integrator, length,
        _tvb.constant_history(model, conn, dt, np.zeros((1, n))),
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    assert exp.integration.noise.nsig == nsig and exp.integration.noise.seed == 11
    assert exp.integration.noise.intensity == pytest.approx((2 * nsig) ** 0.5)
    ((_, theirs),) = _tvb.run(sim)
    skip = 200  # 20 ms: the start at 0 forgotten
    theirs = theirs[skip:, 0, :, 0]
    ours = exp.run("numba").integration.data.values.reshape(-1, n)[skip:]
    assert ours.shape == theirs.shape
    expected_var = nsig / abs(gamma)
    assert abs(ours.mean() - theirs.mean()) < 4e-3
    assert abs(ours.mean()) < 3e-3 and abs(theirs.mean()) < 3e-3
    assert ours.var() == pytest.approx(theirs.var(), rel=0.06)
    assert ours.var() == pytest.approx(expected_var, rel=0.05)
    lag = round(1.0 / dt)
    assert _autocorrelation(ours, lag) == pytest.approx(_autocorrelation(theirs, lag), abs=0.03)
    assert _autocorrelation(ours, lag) == pytest.approx(np.exp(-1.0), abs=0.03)


def test_nsig_per_state_and_per_node_convert():
    from tvb.simulator import coupling, integrators, models, noise

    model = models.Generic2dOscillator()
    conn = _tvb.connectivity(np.zeros((3, 3)))
    for nsig, expected in [
        (np.array([1e-3, 0.0]), {"V": 1e-3, "W": 0.0}),
        (np.array([1e-3, 2e-3, 3e-3]), [1e-3, 2e-3, 3e-3]),
        (np.array([[1e-3, 2e-3, 3e-3], [0.0, 0.0, 1e-4]]),
         {"V": [1e-3, 2e-3, 3e-3], "W": [0.0, 0.0, 1e-4]}),
    ]:  # fmt: skip
        integrator = integrators.EulerStochastic(dt=0.1, noise=noise.Additive(nsig=nsig))
        sim = _tvb.simulator(model, conn, coupling.Linear(), integrator, 10.0)
        exp = SimulationExperiment.from_tvb(sim)
        assert exp.integration.method == "Euler" and exp.integration.noise.nsig == expected
        again = SimulationExperiment.from_tvb(exp.to_tvb())  # TVB's configured nsig, 3-d
        assert again.integration.noise.nsig == expected  # nsig carried as it is, not squared


@pytest.fixture(scope="module")
def monitored():
    """A 3-node Generic2dOscillator network for 4 s at 0.5 ms under TVB's SubSample,
    TemporalAverage and Bold (Gamma kernel, TR 500 ms) monitors, and its conversion."""
    from tvb.datatypes import equations
    from tvb.simulator import coupling, integrators, models, monitors

    model = models.Generic2dOscillator()
    weights = np.array([[0, 1.0, 0.5], [0.3, 0, 1.0], [1.0, 0.2, 0]])
    conn = _tvb.connectivity(weights)
    dt = 0.5
    x0 = _tvb.random_state(model, 3, np.random.default_rng(2))
    kernel = equations.Gamma()
    kernel.parameters["tau"] = 1.2
    sim = _tvb.simulator(
        model, conn, coupling.Linear(a=np.array([0.1])), integrators.HeunDeterministic(dt=dt),
        4000.0, _tvb.constant_history(model, conn, dt, x0),
        [monitors.Raw(), monitors.SubSample(period=2.0), monitors.TemporalAverage(period=5.0),
         monitors.Bold(period=500.0, hrf_kernel=kernel)],
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    with pytest.MonkeyPatch.context() as monkeypatch:
        _tvb.double_history(monkeypatch)  # the same arithmetic (see tests/interop/_tvb.py)
        outputs = _tvb.run(sim)
    return exp, outputs, exp.run("numpy")


def test_monitors_become_observations(monitored):
    exp, _, _ = monitored
    obs = exp.observations
    assert {k: (o.kind, o.period) for k, o in obs.items()} == {
        "subsample": ("subsample", 2.0),
        "temporal_average": ("temporal_average", 5.0),
        "bold": ("bold_gamma", 500.0),
    }
    assert obs["bold"].expression == "V" and obs["bold"].parameters["tau"].value == 1.2


@pytest.mark.parametrize(("index", "name"), [(1, "subsample"), (2, "temporal_average")])
def test_sampling_monitors_equal_tvbs(monitored, index, name):
    _, outputs, result = monitored
    times, theirs = outputs[index]
    ours = result.observations[name].data
    np.testing.assert_allclose(ours["time"].values, times, rtol=1e-12)
    theirs = theirs[:, 0, :, 0]
    np.testing.assert_allclose(ours.values, theirs, rtol=1e-10, atol=1e-12 * np.abs(theirs).max())


def test_bold_monitor_equals_tvbs(monitored):
    _, outputs, result = monitored
    times, theirs = outputs[3]
    ours = result.observations["bold"].data
    np.testing.assert_allclose(ours["time"].values, times, rtol=1e-12)
    theirs = theirs[:, 0, :, 0]
    np.testing.assert_allclose(ours.values, theirs, rtol=0, atol=1e-10 * np.abs(theirs).max())


def test_coloured_noise_gives_tvbs_statistics():
    """TVB's coloured noise (``Additive(ntau=2)``) on the Linear node of the white-noise test:
    ``Noise.ntau`` carries it over. The forcing's correlation time (2 ms) makes the samples
    fewer, about 32 * 2000 / (2 * 3) = 10 700 a run, so the variance's standard error is about
    1.4 % and that of the difference of two runs 2 %: the bound is 10 %; the autocorrelations
    at 1 and 3 ms (0.84 and 0.39, where white forcing gives 0.37 and 0.05) within 0.03."""
    from tvb.simulator import coupling, integrators, models, noise

    n, dt, length, gamma, nsig, ntau = 32, 0.1, 2000.0, -1.0, 0.01, 2.0
    model = models.Linear(gamma=np.array([gamma]))
    conn = _tvb.connectivity(np.zeros((n, n)))
    integrator = integrators.HeunStochastic(
        dt=dt, noise=noise.Additive(nsig=np.array([nsig]), ntau=ntau, noise_seed=3)
    )
    sim = _tvb.simulator(
        model, conn, coupling.Linear(a=np.array([0.0])), integrator, length,
        _tvb.constant_history(model, conn, dt, np.zeros((1, n))),
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    assert exp.integration.noise.ntau == ntau
    ((_, theirs),) = _tvb.run(sim)
    theirs = theirs[200:, 0, :, 0]
    ours = exp.run("numba").integration.data.values.reshape(-1, n)[200:]
    assert ours.var() == pytest.approx(theirs.var(), rel=0.10)
    assert abs(ours.mean() - theirs.mean()) < 0.01
    for lag in (10, 30):
        assert _autocorrelation(ours, lag) == pytest.approx(_autocorrelation(theirs, lag), abs=0.03)
    assert _autocorrelation(ours, 10) > 0.8  # coloured, not white (0.37)


def test_without_initial_conditions_tvb_draws_them_and_so_does_the_conversion():
    from tvb.simulator import coupling, integrators, models

    sim = _tvb.simulator(
        models.Generic2dOscillator(), _tvb.connectivity(np.zeros((3, 3))), coupling.Linear(),
        integrators.HeunDeterministic(dt=0.1), 5.0,
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    assert exp.integration.initial_conditions == "random"
    start = exp.run("numpy").integration.initial_state
    for s, (lo, hi) in models.Generic2dOscillator.state_variable_range.default.items():
        values = start.sel(variable=s).values
        assert np.all((lo <= values) & (values <= hi)) and np.ptp(values) > 0
