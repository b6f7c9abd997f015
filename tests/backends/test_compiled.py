"""The compiled backends (numba, llvm) against the numpy reference and analytic values; numba's
module cache."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import brainspec.backends.numba as nb
import brainspec.backends.numpy as ref
from brainspec import Dynamics, SimulationExperiment
from brainspec.engine.run import make_plan
from brainspec.schema import Noise, Range

TIGHT = {"rtol": 1e-12, "atol": 1e-12}


@pytest.fixture(scope="module", autouse=True)
def _cache_dir(tmp_path_factory):
    """Keep this module's generated kernels out of the user's cache."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("BRAINSPEC_CACHE_DIR", str(tmp_path_factory.mktemp("brainspec-cache")))
        yield


def experiment(dynamics, *, dt=1.0, duration=900.0, method="Heun", noise=None, transient=0.0):
    exp = SimulationExperiment(dynamics=dynamics)
    exp.integration.step_size = dt
    exp.integration.duration = duration
    exp.integration.method = method
    exp.integration.noise = noise
    exp.integration.transient_time = transient
    return exp


def both(engine, plan):
    """(``engine``'s trace, numpy's trace) of ``plan``."""
    return engine.simulate(plan), ref.simulate(plan)


def columns(plan, trace, *names):
    """The trace of one node and member, columns in the order of ``names``."""
    states = list(plan.kernel.program.states)
    return trace[:, [states.index(n) for n in names], 0, 0]


# -- the workshop spring -------------------------------------------------------------------------
def test_workshop_spring(spring, engine):
    plan = make_plan(experiment(spring))
    fast, slow = both(engine, plan)
    assert fast.shape == slow.shape == (900, 2, 1, 1)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    xv = columns(plan, fast, "x", "v")
    np.testing.assert_allclose(xv[:2], [[1.9999, -2.0e-4], [1.99960001, -3.9998e-4]], atol=1e-8)
    np.testing.assert_allclose(xv[:2], columns(plan, slow, "x", "v")[:2], **TIGHT)
    np.testing.assert_allclose(xv[-1], [-1.82238619e00, -8.23964557e-03], rtol=1e-8)
    assert float(xv[:, 0].max() - xv[:, 0].min()) == pytest.approx(3.99999049204372, abs=1e-10)


def test_run_through_the_registry(spring, engine):
    data = experiment(spring).run(engine.NAME).integration.data
    assert data.attrs["backend"] == engine.NAME
    assert data.shape == (900, 2)
    assert float(data.sel(variable="x")[0]) == pytest.approx(1.9999, abs=1e-12)


def test_batch_of_parameters_and_initial_states(spring, engine):
    exp = experiment(spring)
    plan = make_plan(exp, parameter_values={"m": np.array([0.5, 1.0, 2.0])})
    fast, slow = both(engine, plan)
    assert fast.shape == (900, 2, 1, 3)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    assert not np.allclose(fast[..., 0], fast[..., 2])  # members really differ

    states = list(plan.kernel.program.states)
    starts = np.array([[2.0, 0.0], [1.0, 0.5], [-1.0, 0.01], [0.0, 0.0]])[
        :, [states.index("x"), states.index("v")]
    ]
    plan = make_plan(exp, initial_states=starts)
    fast, slow = both(engine, plan)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    assert np.all(fast[:, :, 0, 3] == 0.0)  # the spring at rest stays there
    np.testing.assert_allclose(fast[..., 0], engine.simulate(make_plan(exp))[..., 0], **TIGHT)


def test_transient_rows_are_dropped(spring, engine):
    full = engine.simulate(make_plan(experiment(spring)))
    plan = make_plan(experiment(spring, transient=100.0))
    fast, slow = both(engine, plan)
    assert fast.shape == (800, 2, 1, 1)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    np.testing.assert_array_equal(fast, full[100:])


# -- noise ---------------------------------------------------------------------------------------
def test_additive_noise_matches_numpy_and_the_seed(spring, engine):
    plan = make_plan(experiment(spring, noise=Noise(intensity=0.01, seed=42)))
    fast, slow = both(engine, plan)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    np.testing.assert_array_equal(fast, engine.simulate(plan))  # reproducible
    other = engine.simulate(make_plan(experiment(spring, noise=Noise(intensity=0.01, seed=43))))
    assert np.abs(other - fast).max() > 1e-3
    quiet = engine.simulate(make_plan(experiment(spring)))
    assert np.abs(quiet - fast).max() > 1e-3  # the noise is really there


def test_additive_noise_over_several_chunks(spring, monkeypatch, engine):
    monkeypatch.setattr("brainspec.lower.plan.CHUNK_ELEMENTS", 64)
    plan = make_plan(experiment(spring, noise=Noise(intensity=0.01, seed=7)))
    assert plan.chunk_steps() < plan.n_steps
    fast, slow = both(engine, plan)
    np.testing.assert_allclose(fast, slow, **TIGHT)


def test_multiplicative_noise_matches_numpy(spring, engine):
    noise = Noise(intensity=0.1, expression="x", seed=1)
    plan = make_plan(experiment(spring, noise=noise))
    assert plan.kernel.noise == "multiplicative"
    fast, slow = both(engine, plan)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    assert np.abs(fast - engine.simulate(make_plan(experiment(spring)))).max() > 1e-3


# -- every namespace function, every method -------------------------------------------------------
KITCHEN_SINK = Dynamics(
    name="KitchenSink",
    state_variables={
        "x": {"equation": "y", "initial_value": 1.5},
        "y": {
            "equation": "mu*(1 - x**2)*y - w**2*x + 0.01*heaviside(x) - 0.01*heaviside(-x, 0.5)"
            " + 0.001*sign(y) + 0.001*tanh(x)*cosh(0.1*y)/cosh(0.1*x)",
            "initial_value": 0.2,
        },
        "z": {
            "equation": "-z + sigm(x) + 0.1*where(x > 0 and y < 1 or not z > 2, min(x, y, 0.5),"
            " max(abs(x), 0.1)) + 0.01*(sin(x) + cos(y) + tan(0.1*x) + sinh(0.1*y))"
            " + 0.01*(arcsin(0.1*tanh(x)) + arccos(0.1*tanh(y)) + atan(x) + atan2(y, 1 + r))"
            " + 0.001*(floor(x) + ceil(y) + mod(z, 0.3)) + 0.01*log(1 + x**2) + 0.01*exp(-r)"
            " + 0.001*(x if y > 0 else -x)",
            "initial_value": 0.0,
        },
    },
    parameters={"mu": {"value": 1.2}, "f": {"value": 0.15}},
    derived_parameters={"w": {"equation": "2*pi*f"}},
    derived_variables={"r": {"equation": "sqrt(x**2 + y**2)"}},
    functions={"sigm": {"arguments": ["u"], "equation": "1/(1 + exp(-u))"}},
)


@pytest.mark.parametrize("method", ["Euler", "Heun", "RK4"])
def test_methods_agree_on_a_nonlinear_model(method, engine):
    plan = make_plan(experiment(KITCHEN_SINK, dt=0.01, duration=20.0, method=method))
    fast, slow = both(engine, plan)
    assert np.isfinite(fast).all()
    np.testing.assert_allclose(fast, slow, **TIGHT)
    assert np.ptp(fast[:, 0]) > 1.0  # it oscillates through the switches


def test_every_namespace_name_is_defined():
    scope = nb.namespace()
    assert set(scope) == set(nb.NAMESPACE_NAMES)
    assert scope["heaviside"](0.0, 0.25) == 0.25 and np.isnan(scope["heaviside"](np.nan, 0.5))
    assert scope["minimum"](1, 2.5) == 1 and np.isnan(scope["maximum"](1.0, np.nan))
    assert scope["sign"](-0.0) == 0.0 and scope["sign"](-3.0) == -1.0
    assert scope["where"](False, 1.0, 2.0) == 2.0 and scope["logical_not"](False)


# -- maps and clamping ---------------------------------------------------------------------------
def test_discrete_map(engine):
    logistic = Dynamics(
        name="Logistic",
        system_type="discrete",
        state_variables={
            "x": {"equation": "r*x*(1 - x)", "initial_value": 0.2},
            "n": {"equation": "n + 1"},
            "c": {"equation": "3"},  # an integer constant: still a float state
        },
        parameters={"r": {"value": 2.5}},
    )
    plan = make_plan(experiment(logistic, duration=50.0))
    fast, slow = both(engine, plan)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    x, n, c = columns(plan, fast, "x", "n", "c").T
    assert x[0] == pytest.approx(2.5 * 0.2 * 0.8, abs=1e-15)
    assert x[-1] == pytest.approx(0.6, abs=1e-12)  # the stable fixed point
    np.testing.assert_array_equal(n, np.arange(1, 51))
    assert fast.dtype == np.float64 and np.all(c == 3.0)


def test_clamped_states_constant_derivatives_and_inputs(engine):
    d = Dynamics(
        name="Clamped",
        coupling_inputs={"c_in": {}},  # held at zero without a network
        state_variables={
            "x": {"equation": "1", "domain": Range(lo=-1.0, hi=0.5, enforce="clamp")},
            "y": {"equation": "0", "initial_value": 0.25},
            "z": {
                "equation": "-2*z + x + c_in",
                "initial_value": 1.0,
                "domain": {"lo": 0.2, "hi": 2.0, "enforce": "clamp"},
            },
        },
    )
    plan = make_plan(experiment(d, dt=0.1, duration=3.0, method="RK4"))
    assert plan.kernel.clamp and plan.inputs.shape == (1, 1, 1)
    fast, slow = both(engine, plan)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    x, y, z = columns(plan, fast, "x", "y", "z").T
    np.testing.assert_allclose(x[:4], [0.1, 0.2, 0.3, 0.4], atol=1e-15)
    assert np.all(x[5:] == 0.5) and np.all(y == 0.25)
    assert z.min() >= 0.2 and z[-1] == pytest.approx(0.25, abs=5e-3)


# -- compilation and caching ---------------------------------------------------------------------
def test_render_source_is_the_compiled_module(spring):
    kernel = make_plan(experiment(spring)).kernel
    text = nb.render_source(kernel)
    assert "def _integrate_block(X, P, C, W, out, dt, start, count, n_transient, b0, b1):" in text
    assert "for _j in range(64):" in text  # members innermost, in blocks
    assert text == nb.render_source(kernel)  # deterministic: its hash names the cache file
    scope = nb.compile_kernel(kernel)
    assert scope is nb.compile_kernel(kernel)
    assert {"dfun", "step", "outputs", "integrate"} <= set(scope)
    # the module was imported from the cache file holding exactly this text
    assert Path(scope["__file__"]).read_text(encoding="utf-8") == text


def test_unwritable_cache_dir_compiles_in_memory(tmp_path, monkeypatch):
    blocker = tmp_path / "not-a-directory"
    blocker.write_text("")
    monkeypatch.setenv("BRAINSPEC_CACHE_DIR", str(blocker))
    d = Dynamics(name="InMemory", state_variables={"q": {"equation": "-0.5*q", "initial_value": 1}})
    plan = make_plan(experiment(d, dt=0.1, duration=1.0, method="Euler"))
    assert "__file__" not in nb.compile_kernel(plan.kernel)
    fast, slow = both(nb, plan)
    np.testing.assert_allclose(fast, slow, **TIGHT)
    assert fast[-1, 0, 0, 0] == pytest.approx(0.95**10, rel=1e-14)


_SCRIPT = textwrap.dedent(
    """
    import sys
    import brainspec
    assert "numba" not in sys.modules  # importing brainspec does not import numba
    from brainspec import Dynamics, SimulationExperiment
    from brainspec.backends import numba as nb
    from brainspec.engine.run import make_plan

    d = Dynamics(name="CacheProbe", state_variables={"x": {"equation": "-x", "initial_value": 1}})
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.5, 2.0
    exp.integration.method = "Euler"
    trace = nb.simulate(make_plan(exp))
    scope = nb.compile_kernel(make_plan(exp).kernel)
    stats = scope["_integrate_serial"].stats  # one member
    print(scope["__file__"], sum(stats.cache_hits.values()), float(trace[-1, 0, 0, 0]))
    """
)


def test_disk_cache_is_reused_by_a_fresh_process(tmp_path):
    env = {**os.environ, "BRAINSPEC_CACHE_DIR": str(tmp_path)}

    def run():
        done = subprocess.run(
            [sys.executable, "-c", _SCRIPT], env=env, capture_output=True, text=True, check=False
        )
        assert done.returncode == 0, done.stderr
        path, hits, last = done.stdout.split()
        return path, int(hits), float(last)

    path, hits, last = run()
    assert os.path.dirname(path) == str(tmp_path / "numba") and os.path.exists(path)
    assert hits == 0 and last == pytest.approx(0.5**4)
    assert any(name.startswith("brainspec_numba_") for name in os.listdir(tmp_path / "numba"))
    mtime = os.stat(path).st_mtime_ns
    path2, hits, last2 = run()
    assert path2 == path and os.stat(path).st_mtime_ns == mtime  # the module file is reused
    assert hits >= 1 and last2 == last  # and numba loaded the compiled kernel from disk
