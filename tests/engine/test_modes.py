"""Models with modes (number_of_modes > 1): written once, expanded to scalars, run on every
backend, against hand-written matrix loops."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.schema import Coupling, Exploration, ExplorationAxis, Network, Noise

A = [[0.2, 0.5, 0.0], [0.1, 0.3, 0.4], [0.6, 0.0, 0.2]]
G = [1.0, 2.0, 0.5]
K, DT, STEPS = 0.7, 0.01, 200


def three_modes(**extra) -> Dynamics:
    """dx = -x + K*A x + 0.1*sum(x) + c + tanh(y); dy = x - g*y (per-mode g), A a matrix."""
    return Dynamics(
        name="ThreeModes",
        number_of_modes=3,
        state_variables={
            "x": {
                "equation": "-x + k*dot(A, x) + 0.1*mode_sum(x) + mode_sum(c) + tanh(y)",
                "initial_value": 1.0,
                "coupling_variable": True,
            },
            "y": {"equation": "x - g*y", "initial_value": -0.5},
        },
        parameters={"k": {"value": K}, "g": {"value": G}, "A": {"value": A}},
        coupling_inputs={"c": {}},
        **extra,
    )


def experiment(dynamics=None) -> SimulationExperiment:
    exp = SimulationExperiment(dynamics=dynamics or three_modes())
    exp.integration.step_size, exp.integration.duration = DT, STEPS * DT
    return exp


def hand_heun(f, x0, steps=STEPS, dt=DT):
    """A plain Heun loop over a state array of any shape: the rows after each step."""
    x, out = np.array(x0, dtype=float), []
    for _ in range(steps):
        k0 = f(x)
        k1 = f(x + dt * k0)
        x = x + dt * (k0 + k1) / 2
        out.append(x)
    return np.array(out)


def reference(c=0.0):
    Am, g = np.array(A), np.array(G)

    def f(s):
        x, y = s
        return np.array([-x + K * Am @ x + 0.1 * x.sum() + c + np.tanh(y), x - g * y])

    return hand_heun(f, [np.ones(3), -0.5 * np.ones(3)])  # (time, variable, mode)


@pytest.mark.parametrize("backend", ["numpy", "numba", "jax", "llvm"])
def test_modes_match_a_hand_written_matrix_loop(backend):
    data = experiment().run(backend).integration.data
    assert data.dims == ("time", "variable", "mode")
    assert list(data.coords["variable"].values) == ["x", "y"]
    assert list(data.coords["mode"].values) == [0, 1, 2]
    np.testing.assert_allclose(data.values, reference(), rtol=1e-12, atol=1e-14)


def test_scalar_form_names_and_vector_times_matrix():
    d = Dynamics(
        number_of_modes=2,
        state_variables={"x": {"equation": "dot(x, A)"}},
        parameters={"A": {"value": [[1.0, 2.0], [3.0, 4.0]]}},
    )
    p = d.scalar_form()
    assert p.states == ("x[0]", "x[1]")
    # numpy's dot(x, A): sum_k x[k] A[k, i] (TVB's numpy.dot(xi, Aik))
    assert str(p.equations["x[1]"]) == "A[0,1]*x[0] + A[1,1]*x[1]"
    assert d.parsed().states == ("x",)  # the written model keeps its names


def test_one_mode_dot_and_mode_sum_reduce_to_product_and_identity():
    d = Dynamics(
        state_variables={"x": {"equation": "-dot(a, x) + mode_sum(x)", "initial_value": 1.0}},
        parameters={"a": {"value": 3.0}},
    )
    data = experiment(d).run("numpy").integration.data
    assert data.dims == ("time", "variable")
    expected = hand_heun(lambda x: -2.0 * x, [1.0])
    np.testing.assert_allclose(data.values[:, 0], expected[:, 0], rtol=1e-13)


def test_vector_derived_parameters_are_per_mode():
    d = three_modes()
    d.derived_parameters = {"g2": {"equation": "2*g"}}
    d.state_variables["y"].equation = "x - g2*y/2"
    data = experiment(d).run("numpy").integration.data
    np.testing.assert_allclose(data.values, reference(), rtol=1e-12, atol=1e-14)


def test_network_couples_mode_by_mode():
    """Two nodes, linear coupling: each mode of c receives a*sum_j w_ij x_j (that mode)."""
    w = np.array([[0.0, 1.0], [0.5, 0.0]])
    exp = experiment()
    exp.network = Network(weights=w.tolist())
    exp.coupling = Coupling(post_expression="a*gx", parameters={"a": {"value": 0.3}})
    data = exp.run("numpy").integration.data
    assert data.dims == ("time", "variable", "node", "mode")
    Am, g = np.array(A), np.array(G)

    def f(s, c):  # s: (variable, node, mode); c (node, mode) is held over the step
        x, y = s
        dx = -x + K * x @ Am.T + 0.1 * x.sum(1, keepdims=True) + c.sum(1, keepdims=True)
        return np.array([dx + np.tanh(y), x - g * y])

    s, rows = np.array([np.ones((2, 3)), -0.5 * np.ones((2, 3))]), []
    for _ in range(STEPS):  # the coupling is computed once per step, from its start
        c = 0.3 * w @ s[0]
        k0 = f(s, c)
        s = s + DT * (k0 + f(s + DT * k0, c)) / 2
        rows.append(s)
    expected = np.array(rows)
    np.testing.assert_allclose(data.values, expected, rtol=1e-12, atol=1e-14)
    numba = exp.run("numba").integration.data
    np.testing.assert_allclose(numba.values, data.values, rtol=1e-12, atol=1e-14)


def test_noise_on_a_state_reaches_all_its_modes():
    exp = experiment()
    exp.integration.noise = Noise(intensity={"y": 0.1}, seed=3)
    data = exp.run("numpy").integration.data
    deterministic = experiment().run("numpy").integration.data
    moved = np.abs(data - deterministic).max("time")
    assert (moved.sel(variable="y") > 1e-3).all()
    assert (moved.sel(variable="x") > 0).all()  # through tanh(y)


def test_sweeps_over_a_scalar_parameter_and_an_initial_value():
    exp = experiment()
    exp.explorations["k"] = Exploration(
        space=ExplorationAxis(parameter="k", explored_values=[0.0, K]), keep=["final"]
    )
    exp.explorations["x0"] = Exploration(
        space=ExplorationAxis(state_variable="x", explored_values=[1.0, 2.0]), keep=["final"]
    )
    result = exp.run("numpy")
    final = result.explorations["k"].data
    assert final.dims == ("k", "reduction", "variable", "mode")
    np.testing.assert_allclose(final.sel(k=K).values[0], reference()[-1], rtol=1e-12)
    starts = result.explorations["x0"].data
    np.testing.assert_allclose(starts.sel(x=1.0).values[0], reference()[-1], rtol=1e-12)
    assert not np.allclose(starts.sel(x=2.0).values, starts.sel(x=1.0).values)


def test_a_per_mode_parameter_cannot_be_swept():
    exp = experiment()
    exp.explorations["g"] = Exploration(space=ExplorationAxis(parameter="g", explored_values=[1]))
    with pytest.raises(SpecError, match="parameter 'g' has one value per mode"):
        exp.run("numpy")


def test_yaml_round_trip_keeps_matrices_and_modes():
    d = three_modes()
    back = Dynamics.from_yaml(d.render("yaml"))
    assert back.number_of_modes == 3
    assert back.parameters["A"].value == A
    assert back.render("yaml") == d.render("yaml")
    assert back.scalar_form().equations == d.scalar_form().equations


def test_units_of_dot_and_mode_sum():
    d = Dynamics(
        number_of_modes=2,
        state_variables={"v": {"equation": "dot(W, v)/tau + mode_sum(v)/tau", "unit": "mV"}},
        parameters={
            "W": {"value": [[1.0, 0.0], [0.0, 1.0]], "unit": "1"},
            "tau": {"value": 1, "unit": "ms"},
        },
    )
    assert d.check_units() == []
    d.state_variables["v"].equation = "dot(W, v) + mode_sum(v)/tau"
    problems = d.check_units()
    assert problems and "state variable 'v'" in problems[0]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: setattr(d.state_variables["y"], "equation", "A*y"), "only be used inside dot"),
        (
            lambda d: setattr(d, "parameters", {**d.parameters, "A": {"value": [[1.0], [2.0]]}}),
            "must be 3x3",
        ),
        (
            lambda d: setattr(d.state_variables["y"], "equation", "dot(A, A)"),
            "dot of two matrices",
        ),
        (
            lambda d: setattr(d, "functions", {"f": {"arguments": ["u"], "equation": "u*g"}}),
            "function 'f': the body reads the per-mode quantity 'g'",
        ),
        (
            lambda d: setattr(d, "parameters", {**d.parameters, "dot": {"value": 1.0}}),
            "parameter 'dot': the name is reserved",
        ),
    ],
    ids=["matrix-outside-dot", "matrix-size", "dot-of-matrices", "function-reads-mode", "reserved"],
)
def test_mode_mistakes_are_named(change, message):
    d = three_modes()
    change(d)
    with pytest.raises(SpecError, match=message):
        d.validate()


def test_observations_of_a_model_with_modes():
    from brainspec.schema import Observation

    exp = experiment()
    exp.integration.duration = 2000 * DT
    exp.observations["avg"] = Observation(kind="temporal_average", period=0.1, variables=["x"])
    short = {"warmup": {"value": 0.0}}  # a run of 2000 steps: no warm-up
    exp.observations["bold"] = Observation(imaging_modality="BOLD", period=5.0, parameters=short)
    exp.observations["bold_x1"] = Observation(
        imaging_modality="BOLD", period=5.0, expression="mode_sum(x)", parameters=short
    )
    result = exp.run("numpy")
    avg = result.observations["avg"].data
    assert list(avg.coords["variable"].values) == ["x[0]", "x[1]", "x[2]"]
    raw = result.integration.data.sel(variable="x").values[:10].mean(axis=0)
    assert avg.dims == ("time", "variable", "node")
    np.testing.assert_allclose(avg.values[0, :, 0], raw, rtol=1e-12)
    # the default BOLD drive of a model with modes is the sum over the modes
    np.testing.assert_array_equal(
        result.observations["bold"].data.values, result.observations["bold_x1"].data.values
    )
    exp.observations["bad"] = Observation(imaging_modality="BOLD", period=5.0, expression="x")
    with pytest.raises(SpecError, match="one value per mode, but the signal needs one per node"):
        exp.run("numpy")


def test_a_two_axis_reduction_with_modes_draws_a_heatmap_per_mode():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.collections import QuadMesh

    exp = experiment()
    exp.explorations["grid"] = Exploration(
        space=[
            ExplorationAxis(parameter="k", explored_values=[0.0, 0.5, 0.7]),
            ExplorationAxis(state_variable="x", explored_values=[1.0, 2.0]),
        ],
        keep=["ptp"],
    )
    fig = exp.run("numpy").explorations["grid"].plot(variable="x")
    panels = [ax for ax in fig.axes if ax.get_title()]  # the others are colour bars
    assert [ax.get_title() for ax in panels] == [f"ptp of $x$, mode {m}" for m in range(3)]
    assert all(isinstance(ax.collections[0], QuadMesh) for ax in panels)
