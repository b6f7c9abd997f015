"""The engine on the reference backend: the notebook's numbers, orders, noise, errors, files."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationError, SimulationExperiment, SpecError, load_result
from brainspec.backends import numpy as numpy_backend
from brainspec.engine.run import make_plan
from brainspec.schema import Noise, Range


def workshop_experiment(spring, duration=900.0, dt=1.0, method="Heun"):
    exp = SimulationExperiment(dynamics=spring)
    exp.integration.duration = duration
    exp.integration.step_size = dt
    exp.integration.method = method
    return exp


def hand_written_heun(x, v, k, m, dt, n):
    """A plain Python Heun loop of the spring: the independent reference."""
    rows = []
    for _ in range(n):
        fx, fv = v, -k / m * x
        x1, v1 = x + dt * fx, v + dt * fv
        gx, gv = v1, -k / m * x1
        x, v = x + dt / 2 * (fx + gx), v + dt / 2 * (fv + gv)
        rows.append((x, v))
    return np.array(rows)


def test_notebook_rows(spring):
    data = workshop_experiment(spring).run("numpy").integration.data
    assert data.dims == ("time", "variable")
    assert data.shape == (900, 2)
    assert list(data.coords["variable"].values) == ["x", "v"]
    assert data.coords["time"].values[0] == 1.0 and data.coords["time"].values[-1] == 900.0
    np.testing.assert_allclose(
        data.values[:3],
        [
            [1.99990000e00, -2.00000000e-04],
            [1.99960001e00, -3.99980000e-04],
            [1.99910004e00, -5.99920002e-04],
        ],
        rtol=1e-8,
    )
    np.testing.assert_allclose(
        data.values[-3:],
        [
            [-1.80554324e00, -8.60245663e-03],
            [-1.81405542e00, -8.42147219e-03],
            [-1.82238619e00, -8.23964557e-03],
        ],
        rtol=1e-8,
    )
    x = data.sel(variable="x")
    assert float(x.max() - x.min()) == pytest.approx(3.99999049204372, abs=1e-13)


def test_against_a_hand_written_loop(spring):
    data = workshop_experiment(spring).run("numpy").integration.data
    np.testing.assert_allclose(
        data.values, hand_written_heun(2.0, 0.0, 1e-4, 1.0, 1.0, 900), rtol=1e-14, atol=1e-16
    )


def test_damped_spring_settles_at_the_load_equilibrium(damped_spring):
    exp = workshop_experiment(damped_spring, duration=1800.0)
    final = exp.run("numpy").integration.data[-1].values
    assert final[0] == pytest.approx(1.0 * 0.00015 / 0.0001, abs=0.05)


@pytest.mark.parametrize(
    ("method", "order", "dts"),
    [
        ("Euler", 1, [1.0, 0.5, 0.25, 0.125]),
        ("Heun", 2, [4.0, 2.0, 1.0, 0.5]),
        ("RK4", 4, [8.0, 4.0, 2.0, 1.0]),
    ],
)
@pytest.mark.parametrize("backend", ["numpy", "numba", "jax", "llvm"])
def test_convergence_order(spring, method, order, dts, backend):
    errors = []
    for dt in dts:
        data = workshop_experiment(spring, duration=400.0, dt=dt, method=method).run(backend)
        x = data.integration.data.sel(variable="x").values[-1]
        errors.append(abs(x - 2.0 * np.cos(0.01 * 400.0)))
    observed = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(observed, order, atol=0.1)


def ou_experiment(sigma=1.0, tau=1.0, seed=7, method="Euler"):
    d = Dynamics(
        name="OU", state_variables={"x": {"equation": "-x/tau"}}, parameters={"tau": {"value": tau}}
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.method = method
    exp.integration.step_size = 0.01
    exp.integration.duration = 5.0
    exp.integration.noise = Noise(intensity=sigma, seed=seed)
    return exp


@pytest.mark.parametrize("method", ["Euler", "Heun"])
def test_ornstein_uhlenbeck_stationary_variance(method):
    plan = make_plan(ou_experiment(method=method), initial_states=np.zeros((4000, 1)))
    final = numpy_backend.simulate(plan)[-1, 0, 0, :]
    assert final.var() == pytest.approx(0.5, rel=0.05)
    assert abs(final.mean()) < 4 * np.sqrt(0.5 / 4000)


def test_seeds_reproduce_and_differ():
    a = ou_experiment(seed=1).run("numpy").integration.data.values
    b = ou_experiment(seed=1).run("numpy").integration.data.values
    c = ou_experiment(seed=2).run("numpy").integration.data.values
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    res = ou_experiment(seed=1).run("numpy")
    assert res.integration.data.attrs["seed"] == 1


def test_unseeded_noise_records_its_seed():
    exp = ou_experiment(seed=None)
    res = exp.run("numpy")
    seed = res.integration.data.attrs["seed"]
    exp.integration.noise.seed = seed
    np.testing.assert_array_equal(
        exp.run("numpy").integration.data.values, res.integration.data.values
    )


def test_noise_targets_and_errors(spring):
    exp = workshop_experiment(spring, method="Euler")
    exp.integration.noise = Noise(intensity={"v": 1e-3}, seed=0)
    data = exp.run("numpy").integration.data
    quiet = workshop_experiment(spring, method="Euler").run("numpy").integration.data
    assert data.sel(variable="x").values[0] == quiet.sel(variable="x").values[0]
    assert data.sel(variable="v").values[0] != quiet.sel(variable="v").values[0]
    exp.integration.noise = Noise(intensity={"speed": 1e-3})
    with pytest.raises(SpecError, match="'speed' is not a state variable"):
        exp.run("numpy")
    exp.integration.noise = Noise(intensity=1e-3)
    exp.integration.method = "RK4"
    with pytest.raises(SpecError, match="no stochastic form"):
        exp.run("numpy")


def test_diverging_model_raises_simulation_error():
    d = Dynamics(name="Blowup", state_variables={"x": {"equation": "x**2", "initial_value": 1.0}})
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size = 0.01
    exp.integration.duration = 5.0
    with pytest.raises(SimulationError) as err:
        exp.run("numpy")
    assert err.value.variable == "x" and err.value.node == 0
    assert 0.9 < err.value.time < 5.0
    assert "state variable 'x'" in str(err.value) and "node_0" in str(err.value)
    data = exp.run("numpy", keep_nonfinite=True).integration.data
    assert not np.isfinite(data.values[-1]).all()


def test_transient_is_dropped(spring):
    exp = workshop_experiment(spring)
    exp.integration.transient_time = 100.0
    data = exp.run("numpy").integration.data
    full = workshop_experiment(spring).run("numpy").integration.data
    assert data.shape == (800, 2)
    assert data.coords["time"].values[0] == 101.0
    np.testing.assert_array_equal(data.values, full.values[100:])


def test_clamped_domain(spring):
    spring.state_variables["x"].domain = Range(lo=-1.0, hi=1.5, enforce="clamp")
    data = workshop_experiment(spring).run("numpy").integration.data.sel(variable="x")
    assert float(data.max()) == 1.5 and float(data.min()) == -1.0


def test_discrete_map():
    d = Dynamics(
        name="Logistic",
        system_type="discrete",
        state_variables={"x": {"equation": "r*x*(1 - x)", "initial_value": 0.1}},
        parameters={"r": {"value": 2.5}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size = 1.0
    exp.integration.duration = 200.0
    x = exp.run("numpy").integration.data.sel(variable="x").values
    assert x[0] == pytest.approx(2.5 * 0.1 * 0.9)
    assert x[-1] == pytest.approx(1 - 1 / 2.5)


def test_duration_must_be_whole_steps(spring):
    exp = workshop_experiment(spring, duration=10.5, dt=1.0)
    with pytest.raises(SpecError, match="not a whole number of steps"):
        exp.run("numpy")


def test_unknown_backend(spring):
    with pytest.raises(SpecError, match=r"(?s)unknown backend .cuda.*numpy, numba, jax"):
        workshop_experiment(spring).run("cuda")


def test_provenance_attrs(spring):
    attrs = workshop_experiment(spring).run("numpy").integration.data.attrs
    assert attrs["backend"] == "numpy" and attrs["method"] == "Heun" and attrs["dt"] == 1.0
    assert len(attrs["spec_hash"]) == 16 and attrs["brainspec_version"]
    assert '"v": "m_per_s"' in attrs["units"]


def test_auto_picks_numpy_for_small_jobs(spring):
    assert workshop_experiment(spring).run().integration.data.attrs["backend"] == "numpy"


@pytest.mark.parametrize("suffix", [".nc", ".zarr"])
def test_save_and_load_round_trip(tmp_path, spring, suffix):
    exp = workshop_experiment(spring)
    res = exp.run("numpy")
    path = res.save(tmp_path / f"spring{suffix}")
    loaded = load_result(path)
    np.testing.assert_array_equal(loaded.integration.data.values, res.integration.data.values)
    assert loaded.integration.data.attrs["spec_hash"] == res.integration.data.attrs["spec_hash"]
    assert loaded.experiment.render("yaml") == exp.render("yaml")
    rerun = loaded.experiment.run("numpy")
    np.testing.assert_array_equal(rerun.integration.data.values, res.integration.data.values)


def test_derived_parameters_and_functions_run():
    d = Dynamics(
        name="Sig",
        state_variables={"y": {"equation": "S(y) - rate*y", "initial_value": 0.0}},
        parameters={"tau": {"value": 2.0}, "r": {"value": 0.56}},
        derived_parameters={"rate": {"equation": "1/tau"}},
        functions={"S": {"arguments": ["u"], "equation": "1/(1 + exp(-r*u))"}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 50.0
    y = exp.run("numpy").integration.data.values[-1, 0]
    # the fixed point of y = 2 S(y)
    assert y == pytest.approx(2 / (1 + np.exp(-0.56 * y)), abs=1e-6)


def test_render_numpy_source(spring):
    text = workshop_experiment(spring).render("numpy")
    assert "def step(u_x, u_v, u_k, u_m, t, dt):" in text  # user names mangled: u_<name>
    assert "d_u_v = -u_k*u_x/u_m" in text


@pytest.mark.parametrize("backend", ["numpy", "numba", "jax", "llvm"])
def test_progress_bar_counts_every_step(spring, backend, capsys):
    exp = workshop_experiment(spring, duration=5000.0)
    data = exp.run(backend, progress=True).integration.data
    err = capsys.readouterr().err
    assert "integration" in err and "5.00k/5.00k" in err
    plain = workshop_experiment(spring, duration=5000.0).run(backend).integration.data
    np.testing.assert_array_equal(data.values, plain.values)


def test_second_run_with_new_values_does_not_compile_again(spring):
    from brainspec.backends import numba as nb
    from brainspec.lower.program import program_of

    exp = workshop_experiment(spring)
    exp.run("numba")
    compiled = len(nb._CACHE)
    program = program_of(exp)
    exp.dynamics.parameters["k"].value = 4e-4
    exp.dynamics.state_variables["x"].initial_value = 1.0
    exp.dynamics.parameters["k"].description = "stiffer"
    exp.run("numba")
    assert program_of(exp) is program  # not lowered again either
    assert len(nb._CACHE) == compiled
    integrate = nb.compile_kernel(make_plan(exp).kernel)["_integrate_serial"]
    assert len(integrate.signatures) == 1


def test_second_llvm_run_with_new_values_does_not_compile_again(spring):
    from brainspec.backends import llvm

    exp = workshop_experiment(spring)
    first = exp.run("llvm").integration.data
    kernels = dict(llvm._CACHE)
    integrate = llvm.compile_kernel(make_plan(exp).kernel)["integrate_serial"]
    exp.dynamics.parameters["k"].value = 4e-4
    exp.dynamics.state_variables["x"].initial_value = 1.0
    second = exp.run("llvm").integration.data
    assert llvm._CACHE == kernels
    assert llvm.compile_kernel(make_plan(exp).kernel)["integrate_serial"] is integrate
    assert float(second[0, 0]) != float(first[0, 0])  # the new values are used
