"""TVB simulators converted with ``SimulationExperiment.from_tvb`` and run by brainspec, against
TVB's own run of the same simulator (tvb-library).

Deterministic runs must agree to rounding: the arithmetic is the same (Heun, Euler or RK4 with
the coupling held over the step, delays rounded to steps), only the order of sums differs, so
the worst difference is a few ulps grown by the dynamics (~1e-16 to ~1e-10 over thousands of
steps; a delay off by one step or a parameter not carried over differs by ~1e-2). TVB keeps
its delay history in single precision (``_tvb.double_history``): the network runs compare
with TVB's history made double, where the arithmetic is the same, and once as TVB ships,
where the difference is float32 rounding of the coupling.
"""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import SimulationExperiment

from . import _tvb

pytest.importorskip("tvb.simulator.simulator", reason="tvb-library is not installed")


def _voi(result, model):
    """brainspec's integration result as TVB's Raw data ``(time, voi, node)``."""
    data = result.integration.data
    values = data.sel(variable=list(model.variables_of_interest)).values
    return values.reshape(values.shape[0], values.shape[1], -1)


def _tvb_voi(data):
    return data[:, :, :, 0]


#: model -> (its TVB instance with some parameters away from the defaults, dt, steps)
MODELS = {
    "JansenRit": (lambda m: m.JansenRit(mu=np.array([0.15]), A=np.array([3.4])), 0.1, 3000),
    "ReducedWongWang": (lambda m: m.ReducedWongWang(w=np.array([0.8])), 0.1, 2000),
    "Generic2dOscillator": (lambda m: m.Generic2dOscillator(a=np.array([-0.5])), 0.05, 3000),
    "Kuramoto": (lambda m: m.Kuramoto(omega=np.array([1.3])), 0.1, 2000),
    "WilsonCowan": (lambda m: m.WilsonCowan(P=np.array([1.1])), 0.1, 2000),
    "SupHopf": (lambda m: m.SupHopf(a=np.array([0.3]), omega=np.array([0.6])), 0.1, 2000),
    "ReducedSetFitzHughNagumo": (lambda m: m.ReducedSetFitzHughNagumo(), 0.1, 1000),
}


@pytest.mark.parametrize("name", sorted(MODELS))
def test_one_node_models_equal_tvbs_run(name):
    from tvb.simulator import coupling, integrators, models

    make, dt, steps = MODELS[name]
    model = make(models)
    conn = _tvb.connectivity(np.zeros((1, 1)))
    x0 = _tvb.random_state(model, 1, np.random.default_rng(len(name)))
    sim = _tvb.simulator(
        model, conn, coupling.Linear(a=np.array([0.0])), integrators.HeunDeterministic(dt=dt),
        steps * dt, _tvb.constant_history(model, conn, dt, x0),
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    assert exp.dynamics.name == name and exp.integration.duration == pytest.approx(steps * dt)
    ((times, theirs),) = _tvb.run(sim)
    ours = exp.run("numpy")
    np.testing.assert_allclose(ours.integration.data.time.values, times, rtol=1e-12)
    theirs = _tvb_voi(theirs)
    if model.number_of_modes > 1:
        theirs = np.asarray(_tvb.run(sim)[0][1])  # (time, voi, node, mode)
        ours_values = ours.integration.data.sel(variable=list(model.variables_of_interest))
        ours_values = ours_values.values.reshape(theirs.shape)
    else:
        ours_values = _voi(ours, model)
    scale = np.abs(theirs).max()
    np.testing.assert_allclose(ours_values, theirs, rtol=1e-10, atol=1e-10 * scale)


@pytest.mark.parametrize(
    ("integrator", "method"),
    [("EulerDeterministic", "Euler"), ("RungeKutta4thOrderDeterministic", "RK4")],
)
def test_euler_and_rk4_equal_tvbs(integrator, method):
    from tvb.simulator import coupling, integrators, models

    model = models.JansenRit()
    conn = _tvb.connectivity(np.zeros((1, 1)))
    x0 = _tvb.random_state(model, 1, np.random.default_rng(3))
    sim = _tvb.simulator(
        model, conn, coupling.SigmoidalJansenRit(a=np.array([0.0])),
        getattr(integrators, integrator)(dt=0.1), 200.0, _tvb.constant_history(model, conn, 0.1, x0),
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    assert exp.integration.method == method
    ((_, theirs),) = _tvb.run(sim)
    theirs = _tvb_voi(theirs)
    np.testing.assert_allclose(
        _voi(exp.run("numpy"), model), theirs, rtol=1e-10, atol=1e-10 * np.abs(theirs).max()
    )


@pytest.mark.parametrize("history", ["double", "float32"])
def test_a_delayed_connectome_76_equals_tvbs_run(history, monkeypatch):
    """TVB's connectivity_76 (tvb-data), Linear coupling, speed 4 mm/ms, Heun at 0.1 ms: delays
    up to ~40 steps, random initial state per node as a constant history."""
    pytest.importorskip("tvb_data")
    if history == "double":
        _tvb.double_history(monkeypatch)
    import warnings

    from tvb.datatypes import connectivity
    from tvb.simulator import coupling, integrators, models

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        conn = connectivity.Connectivity.from_file("connectivity_76.zip")
    conn.speed = np.array([4.0])
    model = models.Generic2dOscillator(a=np.array([-0.3]))
    dt, steps = 0.1, 600
    x0 = _tvb.random_state(model, 76, np.random.default_rng(76))
    sim = _tvb.simulator(
        model, conn, coupling.Linear(a=np.array([0.0152])), integrators.HeunDeterministic(dt=dt),
        steps * dt, _tvb.constant_history(model, conn, dt, x0),
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    net = exp.network
    assert net.number_of_nodes == 76 and net.conduction_speed == 4.0
    assert net.labels == [str(x) for x in conn.region_labels]
    assert exp.dynamics.state_variables["V"].initial_value == x0[0].tolist()
    ((_, theirs),) = _tvb.run(sim)
    assert int(conn.idelays.max()) > 30  # the delays matter
    theirs = _tvb_voi(theirs)
    ours = _voi(exp.run("numba"), model)
    scale = np.abs(theirs).max()
    if history == "double":  # the same arithmetic: rounding (measured: 7e-16 of the scale)
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12 * scale)
    else:  # TVB's float32 history: each coupling value off by ~6e-8 relative, which 600
        # steps of these damped oscillators accumulate to ~1e-8 of the scale (measured 1.2e-8)
        error = np.abs(ours - theirs).max() / scale
        assert 1e-12 < error < 1e-7


def test_a_small_directed_network_with_per_node_parameters_equals_tvbs_run(monkeypatch):
    """Five Kuramoto oscillators with their own frequencies (a per-node parameter), TVB's
    Kuramoto coupling (a / n_cvar * gx in TVB 2.x), asymmetric weights, delays of several steps."""
    from tvb.simulator import coupling, integrators, models

    _tvb.double_history(monkeypatch)
    rng = np.random.default_rng(5)
    n, dt, steps = 5, 0.05, 1500
    weights = rng.uniform(0, 1, (n, n)) * (1 - np.eye(n))
    lengths = rng.uniform(2, 12, (n, n)) * (1 - np.eye(n))
    model = models.Kuramoto(omega=rng.uniform(0.5, 1.5, n))
    conn = _tvb.connectivity(weights, lengths, speed=2.5)
    x0 = rng.uniform(0, 2 * np.pi, (1, n))
    sim = _tvb.simulator(
        model, conn, coupling.Kuramoto(a=np.array([0.4])), integrators.HeunDeterministic(dt=dt),
        steps * dt, _tvb.constant_history(model, conn, dt, x0),
    )  # fmt: skip
    exp = SimulationExperiment.from_tvb(sim)
    assert exp.dynamics.parameters["omega"].value == model.omega.tolist()
    assert exp.network.weights == weights.tolist()  # weights[i][j]: the edge j -> i in both
    ((_, theirs),) = _tvb.run(sim)
    theirs = _tvb_voi(theirs)
    np.testing.assert_allclose(
        _voi(exp.run("numpy"), model), theirs, rtol=1e-12, atol=1e-12 * np.abs(theirs).max()
    )
