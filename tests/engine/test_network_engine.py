"""Coupled and delayed networks against a hand-written reference loop (TVB's convention)."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.registry import available
from brainspec.schema import Coupling, Network, Stimulus

BACKENDS = [b for b in ("numpy", "numba", "jax", "llvm") if b in available()]

W = np.array([[0.0, 0.5, 0.2], [0.3, 0.0, 0.0], [0.0, 1.0, 0.0]])
L = np.array([[0.0, 6.0, 9.0], [3.0, 0.0, 0.0], [0.0, 12.0, 0.0]])  # mm; 3 mm/ms, dt 0.5


def oscillators():
    return Dynamics(
        name="Osc",
        state_variables={
            "x": {"equation": "y", "initial_value": 1.0, "coupling_variable": True},
            "y": {"equation": "-w**2*x - g*y + c", "initial_value": 0.0},
        },
        parameters={"w": {"value": [1.0, 1.3, 0.7]}, "g": {"value": 0.1}},
        coupling_inputs={"c": {}},
    )


def experiment(lengths=True, pre="x_j - x_i", post="a*tanh(gx)", method="Heun"):
    net = Network(weights=W.tolist(), lengths=L.tolist() if lengths else None)
    exp = SimulationExperiment(
        dynamics=oscillators(),
        network=net,
        coupling=Coupling(
            pre_expression=pre, post_expression=post, parameters={"a": {"value": 0.8}}
        ),
    )
    exp.integration.method = method
    exp.integration.step_size = 0.5
    exp.integration.duration = 40.0
    return exp


def reference(exp, delayed=True):
    """A plain loop: history of x, delays rint(L / v / dt), coupling held over the stages."""
    dt, n_steps = 0.5, 80
    w = np.array([1.0, 1.3, 0.7])
    d = np.rint(L / 3.0 / dt).astype(int) if delayed else np.zeros((3, 3), int)
    x, y = np.ones(3), np.zeros(3)
    history = [x.copy()]  # history[k] = x at step k; before 0: the initial state

    def past(n, j, i):
        k = n - d[i, j]
        return history[k][j] if k >= 0 else history[0][j]

    def f(x, y, c):
        return y, -(w**2) * x - 0.1 * y + c

    rows = []
    for n in range(n_steps):
        c = np.zeros(3)
        for i in range(3):
            gx = sum(W[i, j] * (past(n, j, i) - x[i]) for j in range(3) if W[i, j] != 0)
            c[i] = 0.8 * np.tanh(gx)
        fx, fy = f(x, y, c)
        if exp.integration.method == "Euler":
            x, y = x + dt * fx, y + dt * fy
        else:
            x1, y1 = x + dt * fx, y + dt * fy
            gx1, gy1 = f(x1, y1, c)
            x, y = x + dt * (0.5 * fx + 0.5 * gx1), y + dt * (0.5 * fy + 0.5 * gy1)
        history.append(x.copy())
        rows.append(np.stack([x, y]))
    return np.array(rows)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("method", ["Euler", "Heun"])
@pytest.mark.parametrize("delayed", [False, True])
def test_network_equals_the_reference_loop(backend, method, delayed):
    exp = experiment(lengths=delayed, method=method)
    data = exp.run(backend).integration.data
    assert data.dims == ("time", "variable", "node")
    np.testing.assert_allclose(data.values, reference(exp, delayed), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_named_state_pre_expression_and_targets(backend):
    d = Dynamics(
        name="Two",
        state_variables={
            "u": {"equation": "-u + c1", "initial_value": 1.0},
            "v": {"equation": "-v + c2", "initial_value": 2.0},
        },
        coupling_inputs={"c1": {}, "c2": {}},
    )
    exp = SimulationExperiment(
        dynamics=d,
        network=Network(weights=[[0, 1], [1, 0]]),
        coupling=Coupling(pre_expression="u_j - v_j", targets=["c2"]),
    )
    exp.integration.step_size, exp.integration.duration, exp.integration.method = 0.1, 0.1, "Euler"
    data = exp.run(backend).integration.data
    # one Euler step: u unchanged input, v gets (u_j - v_j) = 1 - 2 = -1
    np.testing.assert_allclose(data.sel(variable="u").values[0], [0.9, 0.9])
    np.testing.assert_allclose(data.sel(variable="v").values[0], [2 - 0.1 * (2 + 1)] * 2)


@pytest.mark.parametrize("backend", BACKENDS)
def test_stimulus_on_chosen_nodes(backend):
    d = Dynamics(name="S", state_variables={"x": {"equation": "-x + I"}}, coupling_inputs={"I": {}})
    exp = SimulationExperiment(dynamics=d, network=Network(number_of_nodes=3))
    exp.stimuli["pulse"] = Stimulus(
        target="I",
        expression="amp*where(t >= 1, 1, 0)",
        parameters={"amp": {"value": 2.0}},
        nodes=[1, 2],
        weights=[1.0, 0.5],
    )
    exp.integration.step_size, exp.integration.duration, exp.integration.method = 0.5, 20.0, "Euler"
    x = exp.run(backend).integration.data.sel(variable="x").values
    np.testing.assert_allclose(x[-1], [0.0, 2.0, 1.0], atol=1e-4)
    assert x[1, 1] == 0.0 and x[2, 1] > 0  # the stimulus starts at t = 1 (step 2)


def test_weights_without_coupling_and_bad_targets():
    exp = experiment()
    exp.coupling = None
    with pytest.raises(SpecError, match="has weights but the experiment has no coupling"):
        exp.run("numpy")
    exp = experiment()
    exp.coupling.targets = ["cc"]
    with pytest.raises(SpecError, match=r"'cc' is not a coupling input.*did you mean 'c'"):
        exp.run("numpy")


def test_node_wise_parameters_need_one_value_per_node():
    exp = experiment()
    exp.dynamics.parameters["w"].value = [1.0, 2.0]
    with pytest.raises(SpecError, match="2 values but the network has 3 nodes"):
        exp.run("numpy")


def test_node_wise_initial_values():
    from brainspec.engine.run import make_plan

    exp = experiment()
    exp.dynamics.state_variables["x"].initial_value = [0.5, -1.0, 2.0]
    x = list(exp.dynamics.state_variables).index("x")
    assert make_plan(exp).x0[x, :, 0].tolist() == [0.5, -1.0, 2.0]
    same = experiment()
    same.dynamics.state_variables["x"].initial_value = [0.5, 0.5, 0.5]
    scalar = experiment()
    scalar.dynamics.state_variables["x"].initial_value = 0.5
    np.testing.assert_array_equal(
        same.run("numpy").integration.data.values, scalar.run("numpy").integration.data.values
    )
    exp.dynamics.state_variables["x"].initial_value = [1.0, 2.0]
    with pytest.raises(SpecError, match="initial value of 'x' has 2 values but the network has 3"):
        exp.run("numpy")


@pytest.mark.parametrize("backend", BACKENDS)
def test_sweep_over_coupling_strength_equals_single_runs(backend):
    from brainspec.schema import Exploration, ExplorationAxis

    exp = experiment()
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=[0.0, 0.8, 2.0])
    )
    sweep = exp.run(backend).explorations["a"].data
    assert sweep.dims == ("coupling.a", "time", "variable", "node")
    for a in (0.0, 0.8, 2.0):
        single = experiment()
        single.coupling.parameters["a"].value = a
        expected = single.run(backend).integration.data.values
        np.testing.assert_allclose(sweep.sel({"coupling.a": a}).values, expected, rtol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_sweep_over_conduction_speed_equals_single_runs(backend):
    from brainspec.schema import Exploration, ExplorationAxis

    exp = experiment()
    speeds = [1.5, 3.0, 12.0]
    exp.explorations["v"] = Exploration(
        space=ExplorationAxis(parameter="network.conduction_speed", explored_values=speeds)
    )
    sweep = exp.run(backend).explorations["v"].data
    for v in speeds:
        single = experiment()
        single.network.parameters["conduction_speed"].value = v
        expected = single.run(backend).integration.data.values
        got = sweep.sel({"network.conduction_speed": v}).values
        np.testing.assert_allclose(got, expected, rtol=1e-12)
    assert not np.allclose(
        sweep.isel({"network.conduction_speed": 0}).values,
        sweep.isel({"network.conduction_speed": 2}).values,
    )


def test_observations_of_a_run():
    from brainspec.schema import Observation

    exp = experiment()
    exp.integration.duration = 4000.0
    exp.observations["bold"] = Observation(
        imaging_modality="BOLD", period=500.0, expression="x", parameters={"warmup": {"value": 0}}
    )  # a 4 s run: no warm-up
    exp.observations["fc"] = Observation(kind="functional_connectivity", source="bold")
    exp.observations["sub"] = Observation(period=10.0, variables=["x"])
    res = exp.run("numpy")
    bold, fc, sub = (res.observations[k].data for k in ("bold", "fc", "sub"))
    assert bold.dims == ("time", "node") and bold.sizes["time"] == 8
    assert fc.dims == ("node", "node_") and np.allclose(np.diag(fc.values), 1.0)
    assert sub.dims == ("time", "node")
    x = res.integration.data.sel(variable="x")
    np.testing.assert_array_equal(sub.values, x.sel(time=sub.coords["time"]).values)


def test_real_connectome_with_delays_on_every_backend():
    from brainspec.network import list_db

    if "connectivity_76" not in list_db():
        pytest.fail("tvb-data (installed by make test) should provide connectivity_76")
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("Generic2dOscillator"),
        network=Network.from_db("connectivity_76"),
        coupling=Coupling.from_db("Linear", parameters={"a": 0.01}),
    )
    exp.integration.step_size, exp.integration.duration = 0.1, 30.0
    for sv in exp.dynamics.state_variables.values():
        sv.initial_value = 0.1
    runs = {b: exp.run(b).integration.data for b in BACKENDS}
    ref = runs["numpy"]
    assert ref.sizes["node"] == 76 and np.isfinite(ref.values).all()
    for data in runs.values():
        np.testing.assert_allclose(data.values, ref.values, rtol=1e-11, atol=1e-12)
    # delays matter: the same run without lengths differs
    exp.network.lengths = None
    assert not np.allclose(exp.run("numpy").integration.data.values, ref.values)


def test_noise_per_node():
    from brainspec.schema import Noise

    exp = experiment()
    exp.integration.noise = Noise(intensity={"y": [0.0, 0.1, 0.0]}, seed=3)
    noisy = exp.run("numpy").integration.data.sel(variable="y").values
    quiet = experiment().run("numpy").integration.data.sel(variable="y").values
    assert not np.allclose(noisy[:, 1], quiet[:, 1])
    # node 0 and 2 get no noise of their own, only what the coupling carries from node 1
    np.testing.assert_array_equal(noisy[0, [0, 2]], quiet[0, [0, 2]])
