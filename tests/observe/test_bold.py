"""The Balloon-Windkessel BOLD model against independent references."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from brainspec.errors import SimulationError, SpecError
from brainspec.observe import balloon_parameters, bold_signal, bold_steady_state

# Written out here from the papers, independently of the module:
# Friston et al. 2000 (kappa = 0.65 /s, gamma = 0.41 /s, tau = 0.98 s, alpha = 0.32), E0 = 0.4;
# Stephan et al. 2007 eq. 12 at 1.5 T: nu0 = 40.3 Hz, r0 = 25 Hz, TE = 0.04 s, epsilon = 0.5.
KAPPA, GAMMA, TAU, ALPHA, E0 = 0.65, 0.41, 0.98, 0.32, 0.4
V0, EPS, NU0, R0, TE = 4.0, 0.5, 40.3, 25.0, 0.04


def balloon_rhs(y, z):
    s, f, v, q = y
    return np.array(
        [
            z - KAPPA * s - GAMMA * (f - 1.0),
            s,
            (f - v ** (1.0 / ALPHA)) / TAU,
            (f * (1.0 - (1.0 - E0) ** (1.0 / f)) / E0 - v ** (1.0 / ALPHA) * q / v) / TAU,
        ]
    )


def signal(v, q):
    k1 = 4.3 * NU0 * E0 * TE
    k2 = EPS * R0 * E0 * TE
    k3 = 1.0 - EPS
    return V0 * (k1 * (1.0 - q) + k2 * (1.0 - q / v) + k3 * (1.0 - v))


@pytest.mark.parametrize("z0", [0.0, 0.05, 0.3, -0.2])
def test_steady_state_is_a_zero_of_the_independent_rhs(z0):
    y = fsolve(lambda y: balloon_rhs(y, z0), [0.0, 1.2, 1.1, 0.9], xtol=1e-13)
    assert np.allclose(balloon_rhs(y, z0), 0.0, atol=1e-10)
    assert y[0] == pytest.approx(0.0, abs=1e-10)
    assert bold_steady_state(z0) == pytest.approx(signal(y[2], y[3]), rel=1e-8, abs=1e-12)


def test_steady_state_flow_is_one_plus_tau_f_z0():
    # dv/dt = 0 and ds/dt = 0 at s = 0 pin f* = 1 + z0/gamma; check via V0 = 1, k's -> v only
    p = balloon_parameters()
    assert p["tau_f"] == pytest.approx(1 / GAMMA)
    with pytest.raises(SpecError, match="no hemodynamic steady state"):
        bold_steady_state(-1.0 / p["tau_f"] - 0.01)


@pytest.mark.parametrize("z0", [0.1, 0.5])
def test_constant_input_converges_to_the_steady_state(z0):
    t, y = bold_signal(np.full((1500, 2), z0), dt_ms=40.0, period_ms=2000.0)
    assert t[-1] == 60000.0
    assert np.allclose(y[-1], bold_steady_state(z0), rtol=1e-5)
    assert not np.allclose(y[0], bold_steady_state(z0), rtol=0.1)  # it did take time


def test_zero_input_stays_at_rest():
    _, y = bold_signal(np.zeros((5000, 4, 2)), dt_ms=1.0, period_ms=100.0)
    assert y.shape == (50, 4, 2)
    assert np.abs(y).max() < 1e-12


def test_samples_are_taken_at_multiples_of_the_tr():
    times = (np.arange(3000) + 251) * 2.0  # after a 500 ms transient, dt = 2 ms
    t, _ = bold_signal(np.zeros((3000, 1)), 2.0, 720.0, times=times)
    assert np.allclose(t % 720.0, 0.0) and t[0] == 720.0 and t[-1] == 6480.0
    with pytest.raises(SpecError, match="whole number of steps"):
        bold_signal(np.zeros((30, 1)), 2.0, 721.0)


def _impulse(**params):
    dt = 10.0
    z = np.zeros(4000)  # 40 s
    z[:10] = 1.0  # a 100 ms pulse
    t, y = bold_signal(z, dt, 100.0, **params)
    return t / 1000.0, y


def test_impulse_response_peaks_seconds_later_then_undershoots():
    t, y = _impulse()
    peak = t[np.argmax(y)]
    assert 3.0 <= peak <= 6.0  # ~3.4 s with Friston et al.'s kappa, gamma, tau = 0.98 s
    after = t > peak
    trough = t[after][np.argmin(y[after])]
    assert y[after].min() < -0.05 * y.max()  # the post-stimulus undershoot
    assert 6.0 < trough < 16.0
    assert abs(y[-1]) < 0.02 * y.max()  # back to rest


def test_impulse_response_with_spm_priors_peaks_at_4_to_6_s():
    # SPM's priors (kappa = 0.64, gamma = 0.32, tau = 2 s) give the canonical ~5 s peak
    t, y = _impulse(kappa=0.64, gamma=0.32, tau_o=2.0)
    assert 4.0 <= t[np.argmax(y)] <= 6.0
    assert y[t > t[np.argmax(y)]].min() < 0


def test_matches_an_adaptive_ode_solution():
    dt_ms = 5.0
    n = 6000  # 30 s
    omega = 2 * np.pi / 7.0

    def drive(t_s):
        return 0.3 * (1.0 + np.sin(omega * t_s))

    t_ms = (np.arange(n) + 1) * dt_ms
    t, y = bold_signal(drive(t_ms / 1000.0), dt_ms, 1000.0, times=t_ms)
    y0 = [0.0, 1.0, 1.0, 1.0]
    ref = solve_ivp(
        lambda ts, x: balloon_rhs(x, drive(ts)),
        (0.0, t[-1] / 1000.0),
        y0,
        t_eval=t / 1000.0,
        rtol=1e-10,
        atol=1e-12,
        method="DOP853",
    )
    expected = signal(ref.y[2], ref.y[3])
    assert np.abs(y - expected).max() < 1e-4 * np.abs(expected).max()


def test_vectorised_over_nodes_and_batch_equals_node_by_node():
    rng = np.random.default_rng(3)
    z = 0.2 + 0.1 * np.cumsum(rng.standard_normal((3000, 3, 2)), axis=0) / 30.0
    t, y = bold_signal(z, 2.0, 500.0)
    for i in range(3):
        for b in range(2):
            ti, yi = bold_signal(z[:, i, b], 2.0, 500.0)
            assert np.array_equal(ti, t)
            assert np.allclose(yi, y[:, i, b], rtol=0, atol=1e-13)


def test_per_node_parameters_equal_separate_runs():
    z = np.full((2000, 3), 0.2)
    tau_s = np.array([1.2, 1.5, 2.0])
    _, y = bold_signal(z, 5.0, 1000.0, tau_s=tau_s)
    for i in range(3):
        _, yi = bold_signal(z[:, i], 5.0, 1000.0, tau_s=tau_s[i])
        assert np.allclose(yi, y[:, i], atol=1e-13)


def test_parameters_field_strengths_and_aliases():
    p = balloon_parameters()
    assert p["k1"] == pytest.approx(4.3 * NU0 * E0 * TE)
    assert p["k2"] == pytest.approx(EPS * R0 * E0 * TE) and p["k3"] == pytest.approx(0.5)
    p3 = balloon_parameters(field_strength=3.0)
    assert p3["k1"] == pytest.approx(4.3 * 80.6 * 0.4 * 0.035)
    assert p3["k2"] == pytest.approx(0.5 * 108.0 * 0.4 * 0.035)
    assert balloon_parameters(kappa=2.0)["tau_s"] == 0.5
    assert balloon_parameters(field_strength=7, epsilon=0.0)["k1"] == pytest.approx(
        4.3 * 188.1 * 0.4 * 0.028
    )
    with pytest.raises(SpecError, match="no default r0"):
        balloon_parameters(field_strength=7)
    with pytest.raises(SpecError, match="field_strength 9"):
        balloon_parameters(field_strength=9)
    with pytest.raises(SpecError, match="did you mean 'alpha'"):
        balloon_parameters(alpa=0.3)
    with pytest.raises(SpecError, match="positive"):
        balloon_parameters(tau_o=0.0)


def test_old_tvb_time_constants_make_a_faster_response():
    t, y = _impulse(tau_s=0.65, tau_f=0.41)
    t_default, y_default = _impulse()
    assert t[np.argmax(y)] < t_default[np.argmax(y_default)] - 1.0


def test_a_strongly_negative_drive_is_a_simulation_error():
    with pytest.raises(SimulationError, match="diverged"):
        bold_signal(np.full((20000, 1), -5.0), 1.0, 500.0)


def test_numba_loop_equals_the_numpy_loop():
    pytest.importorskip("numba")
    rng = np.random.default_rng(5)
    z = 0.3 + 0.05 * rng.standard_normal((4000, 3, 2))
    tau_o = np.array([0.9, 1.0, 1.2])[:, None]
    t, y = bold_signal(z, 2.0, 400.0, backend="numpy", tau_o=tau_o)
    t2, y2 = bold_signal(z, 2.0, 400.0, backend="numba", tau_o=tau_o)
    assert np.array_equal(t, t2)
    assert np.allclose(y, y2, rtol=0, atol=1e-12)
    with pytest.raises(SimulationError, match="diverged"):
        bold_signal(np.full((20000, 1), -5.0), 1.0, 500.0, backend="numba")
    with pytest.raises(SpecError, match="backend"):
        bold_signal(z, 2.0, 400.0, backend="cuda")


def test_the_database_model_has_the_hemodynamics_of_the_observation():
    """Dynamics.from_db("BalloonWindkessel") (Friston 2000's classic signal coefficients) and
    the BOLD observation (Stephan 2007's revised ones) share the state equations: the model run
    by the engine with Heun's method equals heun_step iterated by hand."""
    from brainspec import Dynamics, SimulationExperiment
    from brainspec.observe.bold import heun_step

    model = Dynamics.from_db("BalloonWindkessel")
    for name, value in {"kappa": KAPPA, "gamma": GAMMA, "tau": TAU, "alpha": ALPHA, "E0": E0,
                        "u": 0.4}.items():  # fmt: skip
        model.parameters[name].value = value
    h, steps = 0.01, 600
    exp = SimulationExperiment(
        dynamics=model,
        integration={"duration": h * steps, "step_size": h, "method": "heun", "time_scale": "s"},
    )
    run = exp.run(backend="numpy").integration.data
    constants = (KAPPA, GAMMA, 1 / TAU, 1 / ALPHA, 1 / E0, np.log(1 - E0))
    state, expected = (0.0, 1.0, 1.0, 1.0), []
    for _ in range(steps):
        state = heun_step(*state, 0.4, 0.4, h, *constants)
        expected.append(state)
    got = run.transpose("time", "variable", ...).values.reshape(steps, 4)
    np.testing.assert_allclose(got, np.array(expected), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_pieces_fed_one_after_the_other_equal_the_whole_series(backend):
    from brainspec.observe.bold import Hemodynamics

    if backend == "numba":
        pytest.importorskip("numba")
    rng = np.random.default_rng(8)
    z = 0.3 + 0.05 * rng.standard_normal((3000, 3, 2))
    times = np.arange(1, 3001) * 2.0
    whole = bold_signal(z, 2.0, 400.0, backend=backend, tau_o=1.1)
    blood = Hemodynamics(2.0, 400.0, backend=backend, tau_o=1.1)
    cuts = [0, 1, 777, 778, 2000, 3000]  # pieces of one row, and not aligned with the TR
    parts = [blood.feed(z[a:b], times[a:b]) for a, b in itertools.pairwise(cuts)]
    np.testing.assert_array_equal(np.concatenate([t for t, _ in parts]), whole[0])
    np.testing.assert_array_equal(np.concatenate([y for _, y in parts]), whole[1])


def test_tvbs_balloon_constants_give_tvbs_balloon_model():
    """TVB's BalloonModel analyzer on the same drive: equal to the sampling of the drive (TVB
    holds each sample through its step, ours interpolates it), and Friston's constants are not."""
    pytest.importorskip("tvb.analyzers.fmri_balloon", reason="tvb-library is not installed")
    import warnings

    from tvb.analyzers.fmri_balloon import BalloonModel
    from tvb.datatypes import connectivity
    from tvb.datatypes.time_series import TimeSeriesRegion

    t = np.arange(60_000) * 1.0  # ms
    slow = np.sin(2 * np.pi * 0.05 * t / 1000)[:, None] * np.array([1.0, 0.5, -0.7])
    z = 0.5 + 0.3 * slow + 0.05 * np.sin(2 * np.pi * t / 1000)[:, None]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        conn = connectivity.Connectivity(weights=np.zeros((3, 3)), tract_lengths=np.zeros((3, 3)),
                                         region_labels=np.array(list("abc")),
                                         centres=np.zeros((3, 3)))  # fmt: skip
        series = TimeSeriesRegion(data=z[:, None, :, None], time=t, sample_period=1.0,
                                  sample_period_unit="ms", connectivity=conn)  # fmt: skip
        series.configure()
        theirs = BalloonModel(time_series=series).evaluate().data[1:, 0, :, 0]
    scale = np.abs(theirs).max()
    _, ours = bold_signal(z[1:], 1.0, 1.0, times=t[1:], constants="tvb")  # from rest at t[0]
    assert np.abs(ours - theirs).max() < 2e-4 * scale
    _, friston = bold_signal(z[1:], 1.0, 1.0, times=t[1:])
    assert np.abs(friston - theirs).max() > 0.1 * scale
    with pytest.raises(SpecError, match="unknown BOLD constants 'tbv'"):
        bold_signal(z, 1.0, 1.0, constants="tbv")
