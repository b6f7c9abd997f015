"""Gradients through the whole pipeline on jax (brainspec.optimize.differentiable, .gradient):
the forward model against the numpy pipeline, gradients against central finite differences,
a recovery with Adam, the Wong-Wang singularity, the refusals."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("jax")
pytest.importorskip("optax")

from brainspec import Dynamics, SimulationExperiment
from brainspec.errors import SpecError
from brainspec.optimize.differentiable import differentiable
from brainspec.optimize.fit import loss
from brainspec.optimize.gradient import run_adam, search_slope, value_and_grad
from brainspec.schema import (
    Coupling,
    FreeParameter,
    Network,
    Noise,
    Observation,
    Optimization,
    Target,
)


def _network(n: int, seed: int, **options) -> Network:
    rng = np.random.default_rng(seed)
    w = rng.uniform(0.2, 1.0, (n, n))
    np.fill_diagonal(w, 0.0)
    lengths = rng.uniform(5.0, 40.0, (n, n))
    lengths = (lengths + lengths.T) / 2
    np.fill_diagonal(lengths, 0.0)
    return Network(weights=w.tolist(), lengths=lengths.tolist(), **options)


def _wong_wang(n=5, delays="round") -> SimulationExperiment:
    exp = SimulationExperiment(
        dynamics="ReducedWongWang", network=_network(n, 3, delays=delays),
        coupling=Coupling.from_db("Linear", parameters={"a": 0.5}),
    )  # fmt: skip
    exp.integration.step_size = 0.5
    exp.integration.noise = Noise(intensity={"S": 0.01}, seed=7)
    return exp


def _without_fits(exp):
    out = exp.model_copy(deep=True)
    out.optimizations = {}
    return out


def test_forward_equals_the_numpy_pipeline_with_bold_and_fc():
    """A noisy delayed Wong-Wang network: BOLD (short TR, warm-up, after a transient), its FC
    and a temporal average, and the weighted loss, as experiment.run('numpy') and fit.loss."""
    n = 5
    exp = _wong_wang(n)
    exp.integration.duration, exp.integration.transient_time = 3000.0, 100.0
    exp.observations = {
        "bold": Observation(kind="bold", period=50.0, expression="S",
                            parameters={"warmup": {"value": 500.0}}),
        "fc": Observation(kind="functional_connectivity"),
        "avg": Observation(kind="temporal_average", period=10.0),
    }  # fmt: skip
    rng = np.random.default_rng(0)
    fc_data = np.corrcoef(rng.standard_normal((n, 40)))
    avg_data = rng.uniform(0.0, 0.3, (290, n))
    exp.optimizations["fit"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.5, lo=0.0, hi=2.0),
                         "w": FreeParameter(value=0.6, lo=0.0, hi=1.0)},
        targets={"fc": Target(observation="fc", data=fc_data),
                 "avg": Target(observation="avg", data=avg_data, loss="rmse", weight=0.5)},
        method="adam",
    )  # fmt: skip
    forward = differentiable(exp, "fit")
    values = {"coupling.a": 0.5, "w": 0.6}
    ours = forward.observations(values)
    theirs = _without_fits(exp).run("numpy").observations
    for name in ("bold", "fc", "avg"):
        expected = theirs[name].data.values
        assert ours[name].shape == expected.shape
        np.testing.assert_allclose(ours[name], expected, rtol=0, atol=1e-10)
    assert np.ptp(ours["bold"]) > 1e-3  # the BOLD varies: not a comparison of constants
    expected = loss("correlation", theirs["fc"].data.values, fc_data) + 0.5 * loss(
        "rmse", theirs["avg"].data.values, avg_data
    )
    assert abs(forward.loss(values) - expected) < 1e-10
    # another coupling changes the loss: the traced value is used
    assert abs(forward.loss({"coupling.a": 1.0, "w": 0.6}) - expected) > 1e-4


@pytest.fixture(scope="module")
def delayed():
    """A small noisy Wong-Wang network with interpolated delays, its Forward and a point."""
    n = 4
    exp = _wong_wang(n, delays="interpolate")
    exp.integration.duration = 600.0
    exp.observations = {"S": Observation(kind="temporal_average", period=5.0)}
    data = np.random.default_rng(1).uniform(0.0, 0.3, (120, n))
    exp.optimizations["fit"] = Optimization(
        free_parameters={
            "w": FreeParameter(value=0.6, lo=0.0, hi=1.0),
            "coupling.a": FreeParameter(value=0.5, lo=0.0, hi=2.0),
            "network.conduction_speed": FreeParameter(value=3.0, lo=1.0, hi=10.0),
            "I_o": FreeParameter(value=0.33, lo=0.0, hi=1.0, per_node=True),
        },
        targets={"S": Target(observation="S", data=data, loss="rmse")},
        method="adam",
    )
    forward = differentiable(exp, "fit")
    values = {"w": 0.6, "coupling.a": 0.5, "network.conduction_speed": 2.7,
              "I_o": np.array([0.33, 0.31, 0.36, 0.3])}  # fmt: skip
    return exp, forward, values, forward.value_and_grad(values)


@pytest.mark.parametrize(
    "name, h", [("w", 1e-6), ("coupling.a", 1e-6), ("network.conduction_speed", 1e-5)]
)
def test_gradient_equals_central_differences(delayed, name, h):
    _, forward, values, (_, _, grads) = delayed
    up, down = dict(values), dict(values)
    up[name], down[name] = values[name] + h, values[name] - h
    fd = (forward.loss(up) - forward.loss(down)) / (2 * h)
    assert abs(grads[name]) > 1e-4  # a gradient that matters
    assert abs(grads[name] - fd) <= 1e-6 * abs(fd) + 1e-9


def test_per_node_gradient_equals_central_differences(delayed):
    _, forward, values, (_, _, grads) = delayed
    g = grads["I_o"]
    assert g.shape == (4,)
    h = 1e-6
    for i in range(4):
        up, down = dict(values), dict(values)
        up["I_o"], down["I_o"] = values["I_o"].copy(), values["I_o"].copy()
        up["I_o"][i] += h
        down["I_o"][i] -= h
        fd = (forward.loss(up) - forward.loss(down)) / (2 * h)
        assert abs(g[i] - fd) <= 1e-6 * abs(fd) + 1e-9


def test_interpolated_forward_equals_numpy_at_another_speed(delayed):
    """The traced delays (from the traced speed) read the history as the engine does."""
    exp, forward, values, _ = delayed
    other = _without_fits(exp)
    other.network.parameters["conduction_speed"].value = 2.7
    other.dynamics.parameters["I_o"].value = values["I_o"].tolist()
    expected = other.run("numpy").observations["S"].data.values
    np.testing.assert_allclose(forward.observations(values)["S"], expected, rtol=0, atol=1e-12)


def test_a_speed_slower_than_the_history_is_refused(delayed):
    _, forward, values, _ = delayed
    with pytest.raises(SpecError, match="delay history"):
        forward.loss(values | {"network.conduction_speed": 0.5})


def _decay(duration=2.0, **optimization):
    d = Dynamics(state_variables={"x": {"equation": "k - x", "initial_value": 0.0}},
                 parameters={"k": {"value": 1.0}})  # fmt: skip
    exp = SimulationExperiment(dynamics=d, observations={"x": Observation(kind="raw")})
    exp.integration.step_size, exp.integration.duration = 0.1, duration
    rows = round(duration / 0.1)
    exp.optimizations["k"] = Optimization(
        free_parameters={"k": FreeParameter(value=1.0, lo=0.0, hi=5.0)},
        targets={"x": Target(observation="x", data=np.zeros((rows, 1)), loss="rmse")},
        method="adam", **optimization,
    )  # fmt: skip
    return exp


def test_truncated_gradient_follows_one_step_back():
    """With truncate=1 each row's gradient is its last step's alone: Heun's x' = k - x gives
    d x_{n+1} / d k = dt - dt**2 / 2 per step, so d rmse / d k = mean(x (dt - dt^2/2)) / rmse."""
    exp = _decay()
    full = value_and_grad(exp, "k")
    cut = value_and_grad(exp, "k", truncate=1)
    x = cut.forward.observations({"k": 2.0})["x"][:, 0]
    rmse, g = cut({"k": 2.0})
    dt = 0.1
    assert abs(g["k"] - np.mean(x * (dt - dt**2 / 2)) / rmse) < 1e-12
    assert full({"k": 2.0})[1]["k"] > 2 * g["k"]  # the whole history counts more


def test_checkpointing_does_not_change_the_gradient():
    exp = _decay(duration=5.0)
    one = value_and_grad(exp, "k", checkpoint=False)({"k": 1.5})
    two = value_and_grad(exp, "k", chunk_steps=7)({"k": 1.5})
    assert abs(one[0] - two[0]) < 1e-13 and abs(one[1]["k"] - two[1]["k"]) < 1e-12


def test_value_and_grad_takes_the_start_values_for_left_out_parameters():
    exp = _decay()
    f = value_and_grad(exp, "k")
    assert f({}) == f({"k": 1.0})
    with pytest.raises(SpecError, match="unknown parameters kk"):
        f({"kk": 1.0})


@pytest.mark.parametrize(
    "parameter",
    [FreeParameter(value=1.0, lo=0.0, hi=2.0), FreeParameter(value=1.0, transform="log"),
     FreeParameter(value=1.0, lo=0.5, hi=4.0, transform="log"), FreeParameter(value=1.0)],
)  # fmt: skip
def test_search_slope_is_the_derivative_of_from_search(parameter):
    for z in (-1.3, 0.2, 1.1):
        h = 1e-6
        fd = (parameter.from_search(z + h) - parameter.from_search(z - h)) / (2 * h)
        assert abs(search_slope(parameter, z) - fd) < 1e-7


def test_wong_wang_singularity_has_a_finite_gradient():
    """At a x = b the transfer function is 0/0 (limit 1/d): as written its gradient is NaN;
    the differentiable kernel's is finite and is the finite difference of the loss."""
    import jax

    from brainspec.backends.jax import compile_kernel, x64

    d = Dynamics.from_db("ReducedWongWang")
    p = {k: v.value for k, v in d.parameters.items()}
    s0 = 0.1
    singular = p["b"] / p["a"] - p["w"] * p["J_N"] * s0  # I_o with a x = b at S = s0
    exp = SimulationExperiment(dynamics=d, observations={"S": Observation(kind="raw")})
    exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    exp.optimizations["fit"] = Optimization(
        free_parameters={"I_o": FreeParameter(value=singular, lo=0.0, hi=1.0)},
        targets={"S": Target(observation="S", data=np.zeros((10, 1)), loss="rmse")},
        method="adam",
    )
    forward = differentiable(exp, "fit")
    names = forward.plan.kernel.program.parameters
    args = [p[name] for name in names]
    i = names.index("I_o")

    def rate(kernel_scope, value):
        call = list(args)
        call[i] = value
        return kernel_scope["dfun"](s0, *call, 0.0, 0.0, 0.0)[0]

    with x64():
        naive = jax.grad(lambda v: rate(compile_kernel(forward.plan.kernel), v))(singular)
        smooth = jax.grad(lambda v: rate(forward.scope, v))(singular)
        value = rate(forward.scope, singular)
    assert np.isnan(naive) and np.isfinite(smooth)
    expected = -(1.0 / p["d"]) * p["gamma"] * (s0 - 1.0)  # dS/dt at H = 1/d, minus S/tau_s
    assert abs(float(value) - (expected - s0 / p["tau_s"])) < 1e-15
    _, _, grads = forward.value_and_grad({"I_o": singular})
    h = 1e-6
    fd = (forward.loss({"I_o": singular + h}) - forward.loss({"I_o": singular - h})) / (2 * h)
    assert np.isfinite(grads["I_o"]) and abs(grads["I_o"] - fd) <= 1e-6 * abs(fd)


def _resting(n=5, g=0.2, i_o=0.27) -> SimulationExperiment:
    """A noisy delayed Wong-Wang network observed as the FC of 10 ms averages of S."""
    exp = SimulationExperiment(
        dynamics="ReducedWongWang", network=_network(n, 5),
        coupling=Coupling.from_db("Linear", parameters={"a": g}),
    )  # fmt: skip
    exp.dynamics.parameters["I_o"].value = i_o
    exp.integration.step_size, exp.integration.duration = 1.0, 2000.0
    exp.integration.transient_time = 200.0
    exp.integration.noise = Noise(intensity={"S": 0.02}, seed=11)
    exp.observations = {
        "avg": Observation(kind="temporal_average", period=10.0),
        "fc": Observation(kind="functional_connectivity", source="avg"),
    }
    return exp


def test_adam_recovers_a_global_coupling_and_a_regional_parameter():
    """Synthetic FC from G* = 0.3 and the regional input I_o* = 0.3; Adam from G = 0.2,
    I_o = 0.27 lands near both (the fit draws the synthetic run's noise: its loss is 0 at the
    truth)."""
    fc = _resting(g=0.3, i_o=0.3).run("numpy").observations["fc"].data.values
    exp = _resting()
    exp.optimizations["fit"] = Optimization(
        free_parameters={
            "coupling.a": FreeParameter(value=0.2, lo=0.0, hi=2.0),
            "I_o": FreeParameter(value=0.27, lo=0.2, hi=0.45),
        },
        targets={"fc": Target(observation="fc", data=fc, loss="rmse")},
        method="adam", max_steps=60, learning_rate=0.1,
    )  # fmt: skip
    fit = run_adam(exp, "fit")
    assert fit.history["loss"][0] > 100 * fit.loss
    assert abs(fit.best["coupling.a"] - 0.3) < 0.015 and abs(fit.best["I_o"] - 0.3) < 0.003
    assert fit.history["value"].sizes == {"step": 60, "parameter": 2}
    assert set(fit.history) >= {"loss", "best_loss", "target_loss", "gradient_norm", "wall_time"}
    assert float(fit.history["best_loss"][-1]) == fit.loss
    best = fit.best_experiment
    assert best.coupling.parameters["a"].value == fit.best["coupling.a"]
    assert not best.optimizations and best.integration.noise.seed == 11


def test_unsupported_observation_kind_is_refused():
    exp = _wong_wang(3)
    exp.integration.duration = 100.0
    exp.observations = {"psd": Observation(kind="spectrum")}
    exp.optimizations["fit"] = Optimization(
        free_parameters={"w": FreeParameter(value=0.6, lo=0.0, hi=1.0)},
        targets={"psd": Target(observation="psd", data=[[0.0, 0.0]], loss="rmse")},
        method="adam",
    )  # fmt: skip
    with pytest.raises(SpecError, match="'psd' is of kind 'spectrum'.*gradient does not go"):
        differentiable(exp, "fit")
    exp.observations = {"fc": Observation(kind="functional_connectivity", source="meg"),
                        "meg": Observation(kind="fcd")}  # fmt: skip
    fc = np.corrcoef(np.random.default_rng(0).standard_normal((3, 20)))
    exp.optimizations["fit"].targets = {"fc": Target(observation="fc", data=fc)}
    with pytest.raises(SpecError, match="'meg' is of kind 'fcd'"):
        differentiable(exp, "fit")


def test_speed_with_rounded_delays_is_refused():
    exp = _wong_wang(3)
    exp.integration.duration = 100.0
    exp.observations = {"S": Observation(kind="raw")}
    exp.optimizations["fit"] = Optimization(
        free_parameters={"network.conduction_speed": FreeParameter(value=3.0, lo=1.0, hi=9.0)},
        targets={"S": Target(observation="S", data=np.zeros((200, 3)), loss="rmse")},
        method="adam",
    )  # fmt: skip
    with pytest.raises(SpecError, match="rounded delays") as err:
        differentiable(exp, "fit")
    assert "delays='interpolate'" in err.value.hint


def test_per_node_coupling_parameter_is_refused():
    exp = _wong_wang(3)
    exp.integration.duration = 100.0
    exp.observations = {"S": Observation(kind="raw")}
    exp.optimizations["fit"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.5, lo=0.0, hi=1.0, per_node=True)},
        targets={"S": Target(observation="S", data=np.zeros((200, 3)), loss="rmse")},
        method="adam",
    )  # fmt: skip
    with pytest.raises(SpecError, match="only model parameters have a value per node"):
        differentiable(exp, "fit")


def test_rate_is_its_closed_form_with_its_derivative():
    import jax

    from brainspec.backends.jax import x64
    from brainspec.optimize.removable import rate

    with x64():
        for u in (-250.0, -30.0, -1.0, -1e-3, -5e-5, 3e-5, 1e-3, 2.0, 40.0, 800.0):
            e, m = np.exp(-u), -np.expm1(-u)  # m = 1 - exp(-u), without cancellation
            value = u / m
            slope = (m - u * e) / m**2
            assert abs(float(rate(u)) - value) <= 1e-14 * abs(value)
            assert abs(float(jax.grad(rate)(u)) - slope) <= 1e-7 * abs(slope) + 1e-12
        assert float(rate(0.0)) == 1.0 and float(jax.grad(rate)(0.0)) == 0.5


def test_experiment_run_fits_with_adam_from_several_starts():
    """experiment.run() runs an Adam optimisation (fit.run_optimization -> run_adam); with two
    starts the history has a start dimension and the best of both is the result."""
    exp = _decay(max_steps=40, learning_rate=0.3, starts=2, seed=0)
    exp.optimizations["k"].targets["x"].data = (0.5 * _decay_rows(3.0)).tolist()
    result = exp.run("numpy")
    fit = result.optimizations["k"]
    assert fit.history["loss"].dims == ("step", "start")
    assert abs(fit.best["k"] - 1.5) < 0.05  # the data are half the rows of k = 3
    assert fit.loss == float(fit.history["best_loss"].min())
    assert fit.best_result.observations["x"].data.shape == (20, 1)


def _decay_rows(k: float) -> np.ndarray:
    """The raw rows of _decay() at ``k`` (Heun: x <- x + dt (k - x) (1 - dt/2))."""
    x, rows = 0.0, []
    for _ in range(20):
        x = x + 0.1 * (k - x) * (1 - 0.05)
        rows.append([x])
    return np.array(rows)


def test_the_noise_intensity_has_a_gradient_through_the_fixed_draws():
    """The draws are fixed; a free intensity scales them: the forward at 0.02 equals the numpy
    run at 0.02 (same seed), and the gradient equals central differences."""
    from brainspec.optimize import with_values

    n = 3
    exp = _wong_wang(n)
    exp.integration.duration = 300.0
    exp.observations = {"S": Observation(kind="temporal_average", period=5.0)}
    data = np.random.default_rng(2).uniform(0.0, 0.3, (60, n))
    exp.optimizations["fit"] = Optimization(
        free_parameters={"noise.intensity.S": FreeParameter(value=0.01, lo=0.001, hi=0.1)},
        targets={"S": Target(observation="S", data=data, loss="rmse")}, method="adam",
    )  # fmt: skip
    forward = differentiable(exp, "fit")
    at = {"noise.intensity.S": 0.02}
    expected = with_values(exp, at).run("numpy").observations["S"].data.values
    np.testing.assert_allclose(forward.observations(at)["S"], expected, rtol=0, atol=1e-12)
    _, _, grads = forward.value_and_grad(at)
    h = 1e-6
    fd = (forward.loss({"noise.intensity.S": 0.02 + h})
          - forward.loss({"noise.intensity.S": 0.02 - h})) / (2 * h)  # fmt: skip
    assert abs(grads["noise.intensity.S"]) > 1e-4
    assert abs(grads["noise.intensity.S"] - fd) <= 1e-6 * abs(fd) + 1e-9


def test_adam_recovers_the_coupling_and_each_regions_input():
    """Synthetic data from G* = 0.3 and a regional input per node; FC alone leaves the inputs
    nearly degenerate with the coupling, so the averages of S are a second target. Adam from
    G = 0.2 and I_o = 0.3 on every node lands near all six (measured: G 0.3002, inputs
    within 0.003 after 80 steps)."""
    true_inputs = [0.28, 0.33, 0.30, 0.35, 0.31]
    truth = _resting(g=0.3, i_o=true_inputs).run("numpy").observations
    exp = _resting()
    exp.optimizations["fit"] = Optimization(
        free_parameters={
            "coupling.a": FreeParameter(value=0.2, lo=0.0, hi=2.0),
            "I_o": FreeParameter(value=0.3, lo=0.2, hi=0.45, per_node=True),
        },
        targets={"fc": Target(observation="fc", data=truth["fc"].data.values, loss="rmse"),
                 "avg": Target(observation="avg", data=truth["avg"].data.values, loss="rmse")},
        method="adam", max_steps=80, learning_rate=0.1,
    )  # fmt: skip
    fit = exp.run("numpy").optimizations["fit"]
    assert fit.history["loss"][0] > 100 * fit.loss
    assert abs(fit.best["coupling.a"] - 0.3) < 0.01
    np.testing.assert_allclose(fit.best["I_o"], true_inputs, atol=0.005)
    assert fit.history["value"].sizes == {"step": 80, "parameter": 6}
