"""The jax backend agrees with the numpy reference (to rounding) and keeps the user's x64 flag."""

from __future__ import annotations

import numpy as np
import pytest

jax = pytest.importorskip("jax")

from brainspec import Dynamics, SimulationExperiment  # noqa: E402
from brainspec.backends import jax as jax_backend  # noqa: E402
from brainspec.backends import numpy as numpy_backend  # noqa: E402
from brainspec.engine.run import make_plan  # noqa: E402
from brainspec.schema import Noise  # noqa: E402


def _experiment(dynamics, method="Heun", dt=1.0, duration=900.0, **integration):
    exp = SimulationExperiment(dynamics=dynamics)
    exp.integration.method = method
    exp.integration.step_size = dt
    exp.integration.duration = duration
    for key, value in integration.items():
        setattr(exp.integration, key, value)
    return exp


def _both(plan):
    return jax_backend.simulate(plan), numpy_backend.simulate(plan)


@pytest.fixture
def nonlinear() -> Dynamics:
    """Every namespace function the brief names, a user function, derived variable and parameter."""
    return Dynamics(
        name="Nonlinear",
        state_variables={
            "x": {"equation": "v", "initial_value": 0.7},
            "v": {
                "equation": (
                    "-omega2*x - c*v + drive + where(x > 0, 0.1*exp(-x), -0.05*x**2)"
                    " + 0.02*heaviside(v, 0.5) - 0.01*min(x, 0.3) + 0.01*max(v, -0.2)"
                    " - 0.03*abs(v) + sat(x)"
                ),
                "initial_value": -0.2,
            },
        },
        parameters={
            "k": {"value": 2.0},
            "m": {"value": 1.5},
            "c": {"value": 0.1},
        },
        derived_parameters={"omega2": {"equation": "k/m"}},
        derived_variables={"drive": {"equation": "0.05*tanh(3*x)"}},
        functions={"sat": {"arguments": ["u"], "equation": "0.02*u/(1 + u**2)"}},
    )


def test_workshop_spring_values(spring):
    data = _experiment(spring).run("jax").integration.data
    assert data.attrs["backend"] == "jax"
    values = data.sel(variable=["x", "v"]).values
    np.testing.assert_allclose(values[:2], [[1.9999, -2.0e-4], [1.99960001, -3.9998e-4]], rtol=1e-8)
    np.testing.assert_allclose(values[-1], [-1.82238619, -8.23964557e-03], rtol=1e-8)
    x = data.sel(variable="x").values
    assert float(x.max() - x.min()) == pytest.approx(3.99999049204372, abs=1e-10)
    assert data.time.values[0] == 1.0 and data.time.values[-1] == 900.0


@pytest.mark.parametrize("method", ["Euler", "Heun", "RK4"])
def test_nonlinear_matches_numpy(nonlinear, method):
    plan = make_plan(_experiment(nonlinear, method, dt=0.05, duration=40.0))
    got, want = _both(plan)
    assert got.dtype == np.float64 and got.shape == want.shape == (800, 2, 1, 1)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert np.ptp(want[:, 0]) > 0.1  # the run goes somewhere


def test_batches_of_parameters_and_initial_states(spring):
    exp = _experiment(spring, "RK4", duration=300.0)
    plan = make_plan(exp, parameter_values={"m": np.array([0.5, 1, 2])})
    got, want = _both(plan)
    assert got.shape == (300, 2, 1, 3)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)
    assert not np.allclose(got[..., 0], got[..., 2])
    states = list(plan.kernel.program.states)
    members = [{"x": 2.0, "v": 0.0}, {"x": 1.0, "v": 0.01}]
    plan = make_plan(exp, initial_states=np.array([[m[s] for s in states] for m in members]))
    got, want = _both(plan)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)
    x, v = states.index("x"), states.index("v")
    assert got[0, x, 0, 1] == pytest.approx(1.0 + 0.01 - 0.5e-4, rel=1e-6)
    assert got[0, v, 0, 1] == pytest.approx(0.01 - 1e-4, rel=1e-3)


def test_additive_noise_same_numbers_as_numpy(spring):
    noise = Noise(intensity={"v": 1e-3}, seed=42)
    exp = _experiment(spring, "Heun", duration=200.0, noise=noise)
    got, want = _both(make_plan(exp))
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)
    quiet = numpy_backend.simulate(make_plan(_experiment(spring, "Heun", duration=200.0)))
    assert np.abs(got - quiet).max() > 1e-4  # the noise is there
    a = exp.run("jax").integration.data
    b = exp.run("numpy").integration.data
    np.testing.assert_allclose(a.values, b.values, rtol=1e-12, atol=1e-14)
    assert a.attrs["seed"] == b.attrs["seed"] == 42 and a.attrs["noise"] == "additive"


def test_multiplicative_noise(spring):
    noise = Noise(intensity=0.01, expression="x", seed=7)
    for method in ("Euler", "Heun"):
        got, want = _both(make_plan(_experiment(spring, method, duration=200.0, noise=noise)))
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)


def test_logistic_map():
    logistic = Dynamics(
        name="Logistic",
        state_variables={"x": {"equation": "r*x*(1 - x)", "initial_value": 0.2}},
        parameters={"r": {"value": 3.2}},
        system_type="discrete",
    )
    plan = make_plan(_experiment(logistic, dt=1.0, duration=50.0))
    assert plan.kernel.method == "map"
    got, want = _both(plan)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert got[0, 0, 0, 0] == pytest.approx(3.2 * 0.2 * 0.8)


def test_constant_map_keeps_its_shape():
    constant = Dynamics(
        name="Constant",
        state_variables={"x": {"equation": "0.5", "initial_value": 0.2}},
        system_type="discrete",
    )
    plan = make_plan(_experiment(constant, dt=1.0, duration=5.0))
    got, want = _both(plan)
    np.testing.assert_array_equal(got, want)


def test_clamping():
    grow = Dynamics(
        name="Grow",
        state_variables={
            "x": {
                "equation": "1.0",
                "initial_value": 0.0,
                "domain": {"lo": 0, "hi": 0.5, "enforce": "clamp"},
            }
        },
    )
    plan = make_plan(_experiment(grow, "Heun", dt=0.1, duration=2.0))
    assert plan.kernel.clamp
    got, want = _both(plan)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert got.max() == 0.5 and got[0, 0, 0, 0] == pytest.approx(0.1)


def test_transient_rows_dropped(spring):
    exp = _experiment(spring, "Heun", duration=900.0, transient_time=300.0)
    plan = make_plan(exp)
    got, want = _both(plan)
    assert got.shape[0] == 600
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14)
    full = jax_backend.simulate(make_plan(_experiment(spring, duration=900.0)))
    np.testing.assert_array_equal(got, full[300:])
    assert exp.run("jax").integration.data.time.values[0] == 301.0


def test_chunks_agree_with_one_chunk(spring, monkeypatch):
    import brainspec.lower.plan as plan_module

    exp = _experiment(spring, "Heun", duration=100.0, transient_time=25.0)
    exp.integration.noise = Noise(intensity=1e-3, seed=3)
    whole = jax_backend.simulate(make_plan(exp))
    monkeypatch.setattr(plan_module, "CHUNK_ELEMENTS", 2 * 7)  # 7 steps a chunk, 2 states
    plan = make_plan(exp)
    assert plan.chunk_steps() == 7
    chunked, want = _both(plan)
    np.testing.assert_allclose(chunked, want, rtol=1e-12, atol=1e-14)
    # the noise is drawn per chunk, as on numpy: same stream, same values
    np.testing.assert_allclose(chunked, whole, rtol=1e-12, atol=1e-14)


def test_user_x64_flag_unchanged(spring):
    before = jax.config.jax_enable_x64
    assert before is False  # the default; brainspec must not flip it
    data = _experiment(spring, duration=10.0).run("jax").integration.data
    assert data.dtype == np.float64
    assert jax.config.jax_enable_x64 is before
    assert jax.numpy.ones(1).dtype == np.float32


def test_render_source(spring):
    plan = make_plan(_experiment(spring))
    text = jax_backend.render_source(plan.kernel)
    assert "def step(" in text and "next_u_x = " in text and "next_u_v = " in text
    assert "def scan_chunk(" in text and "lax.scan" in text
    compile(text, "<render>", "exec")
