"""Adaptive methods (scipy on numpy, diffrax on jax) against exact solutions, on the fixed grid."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from brainspec import Dynamics, SimulationError, SimulationExperiment, SpecError
from brainspec.backends import numpy as numpy_backend
from brainspec.engine.adaptive import adaptive_plan, jacobian_source, simulate_adaptive
from brainspec.engine.run import make_plan
from brainspec.schema import Network, Noise

ON_NUMPY = [("numpy", "dopri5"), ("numpy", "lsoda")]
ON_JAX = [("jax", "dopri5"), ("jax", "tsit5")]
needs_jax = pytest.mark.skipif(importlib.util.find_spec("diffrax") is None, reason="needs diffrax")
ALL = [*ON_NUMPY, *(pytest.param(*case, marks=needs_jax) for case in ON_JAX)]


def _experiment(dynamics, method, dt=1.0, duration=900.0, tol=1e-10, nodes=1, **integration):
    exp = SimulationExperiment(dynamics=dynamics, network=Network(number_of_nodes=nodes))
    exp.integration.method = method
    exp.integration.step_size = dt
    exp.integration.duration = duration
    exp.integration.abs_tol = exp.integration.rel_tol = tol
    for key, value in integration.items():
        setattr(exp.integration, key, value)
    return exp


def _damped_exact(t, x0=2.0, k=1e-4, m=1.0, c=0.006, g=0.00015):
    """x(t) of ``x'' = -(k/m) x - (c/m) x' + g`` from rest at x0 (underdamped)."""
    xs = g * m / k
    gamma, w0 = c / (2 * m), np.sqrt(k / m)
    wd = np.sqrt(w0**2 - gamma**2)
    a = x0 - xs
    return xs + np.exp(-gamma * t) * (a * np.cos(wd * t) + a * gamma / wd * np.sin(wd * t))


@pytest.mark.parametrize(("backend", "method"), ALL)
def test_undamped_spring_exact(spring, backend, method):
    data = _experiment(spring, method).run(backend).integration.data
    t = data.time.values
    np.testing.assert_array_equal(t, np.arange(1, 901) * 1.0)
    assert data.attrs["method"] == method and data.attrs["backend"] == backend
    x, v = data.sel(variable="x").values, data.sel(variable="v").values
    np.testing.assert_allclose(x, 2 * np.cos(0.01 * t), rtol=0, atol=1e-7)
    np.testing.assert_allclose(v, -0.02 * np.sin(0.01 * t), rtol=0, atol=1e-9)
    if backend == "jax":
        import jax

        assert jax.config.jax_enable_x64 is False  # diffrax ran in float64 without flipping it


@pytest.mark.parametrize(("backend", "method"), ALL)
def test_damped_spring_exact(damped_spring, backend, method):
    data = _experiment(damped_spring, method, transient_time=100.0).run(backend).integration.data
    t = data.time.values
    np.testing.assert_array_equal(t, np.arange(101, 901) * 1.0)
    np.testing.assert_allclose(data.sel(variable="x").values, _damped_exact(t), atol=1e-7)


def test_grid_is_the_fixed_step_grid(spring):
    for dt, duration, transient in ((1.0, 900.0, 0.0), (0.1, 3.0, 1.0), (0.25, 10.0, 2.5)):
        exp = _experiment(spring, "Heun", dt=dt, duration=duration, transient_time=transient)
        fixed = make_plan(exp).times()
        exp.integration.method = "dopri5"
        plan = adaptive_plan(exp)
        np.testing.assert_array_equal(plan.times(), fixed)
        trace, plan2 = simulate_adaptive(exp, numpy_backend)
        assert trace.shape == (fixed.size, 2, 1, 1)
        np.testing.assert_array_equal(plan2.times(), fixed)


@pytest.mark.parametrize(("backend", "method"), ALL)
def test_several_nodes(spring, backend, method):
    """Several nodes: each one is the same oscillator; the whole vector is one system."""
    exp = _experiment(spring, method, duration=300.0, nodes=3)
    data = exp.run(backend).integration.data
    assert data.dims == ("time", "variable", "node")
    t = data.time.values
    for node in range(3):
        np.testing.assert_allclose(
            data.sel(variable="x").values[:, node], 2 * np.cos(0.01 * t), atol=1e-7
        )


def test_noise_raises(spring):
    exp = _experiment(spring, "dopri5", noise=Noise(intensity=0.01, seed=1))
    with pytest.raises(SpecError, match="deterministic"):
        exp.run("numpy")


def test_tsit5_on_numpy_raises_with_hint(spring):
    with pytest.raises(SpecError, match="tsit5") as err:
        _experiment(spring, "tsit5").run("numpy")
    assert "dopri5" in str(err.value) and "backend='jax'" in str(err.value)


@needs_jax
def test_lsoda_on_jax_raises_with_hint(spring):
    with pytest.raises(SpecError, match="lsoda") as err:
        _experiment(spring, "lsoda").run("jax")
    assert "dopri5" in str(err.value) and "backend='numpy'" in str(err.value)


def test_discrete_map_raises():
    logistic = Dynamics(
        name="Logistic",
        state_variables={"x": {"equation": "r*x*(1 - x)", "initial_value": 0.2}},
        parameters={"r": {"value": 3.2}},
        system_type="discrete",
    )
    with pytest.raises(SpecError, match="discrete map"):
        _experiment(logistic, "dopri5", duration=10.0).run("numpy")


def test_unknown_engine_raises(spring):
    class Numba:
        NAME = "numba"

    with pytest.raises(SpecError, match="no adaptive integrator"):
        simulate_adaptive(_experiment(spring, "dopri5"), Numba)


def test_lsoda_exact_jacobian_with_abs_and_minmax():
    from brainspec.lower.program import lower

    d = Dynamics(
        state_variables={
            "x": {"equation": "-abs(x)*x + min(y, 1)", "initial_value": 0.5},
            "y": {"equation": "-y + heaviside(x, 0.5)", "initial_value": 0.1},
        }
    )
    source = jacobian_source(lower(d))
    assert source is not None and "sign(u_x)" in source and "DiracDelta" not in source
    lsoda = _experiment(d, "lsoda", dt=0.1, duration=5.0).run("numpy").integration.data
    dopri = _experiment(d, "dopri5", dt=0.1, duration=5.0).run("numpy").integration.data
    np.testing.assert_allclose(lsoda.values, dopri.values, atol=1e-6)


def test_lsoda_differentiates_a_step_function_almost_everywhere():
    """floor' = 0 between its jumps: LSODA gets the exact Jacobian (it was differenced)."""
    from brainspec.lower.program import lower

    d = Dynamics(state_variables={"x": {"equation": "-x + 0.1*floor(3*x)", "initial_value": 2.0}})
    assert jacobian_source(lower(d)) == "def jac(u_x, t):\n    return ((-1,),)"
    lsoda = _experiment(d, "lsoda", dt=0.1, duration=2.0, tol=1e-8).run("numpy").integration.data
    dopri = _experiment(d, "dopri5", dt=0.1, duration=2.0, tol=1e-8).run("numpy").integration.data
    np.testing.assert_allclose(lsoda.values, dopri.values, atol=1e-5)


@pytest.mark.parametrize(
    ("backend", "method"), [*ON_NUMPY, pytest.param("jax", "dopri5", marks=needs_jax)]
)
def test_blow_up_raises_simulation_error(backend, method):
    """x' = x**2 from x = 1 reaches infinity at t = 1: a SimulationError near there, no hang."""
    d = Dynamics(state_variables={"x": {"equation": "x**2", "initial_value": 1.0}})
    with pytest.raises(SimulationError, match="diverged") as err:
        _experiment(d, method, dt=0.1, duration=2.0).run(backend)
    assert err.value.time == pytest.approx(1.0, abs=1e-6)
