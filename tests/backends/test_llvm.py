"""What only the llvm backend has: its IR, its exp, its semantics at special values, its limits.

Its numbers against numpy's are checked with numba's in ``test_compiled.py`` and
``test_blocks.py`` (the ``engine`` fixture) and for every database model in
``tests/models/test_database.py``.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import brainspec.backends.llvm as lv
import brainspec.backends.numba as nb
import brainspec.backends.numpy as ref
from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.members import worker_threads
from brainspec.backends.registry import get_backend
from brainspec.engine.run import make_plan
from brainspec.schema import Coupling, Network, Noise, Stimulus


@pytest.fixture(scope="module", autouse=True)
def _cache_dir(tmp_path_factory):
    """Keep this module's compiled kernels out of the user's cache."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("BRAINSPEC_CACHE_DIR", str(tmp_path_factory.mktemp("brainspec-cache")))
        yield


def experiment(dynamics, *, dt=1.0, duration=40.0):
    exp = SimulationExperiment(dynamics=dynamics)
    exp.integration.step_size, exp.integration.duration = dt, duration
    return exp


#: a map whose driving state x passes exactly through -2, -1.75, ..., 0, ..., 2 and beyond, so
#: that every function meets its special arguments (0, negative, out of domain: nan and inf)
SPECIAL = Dynamics(
    name="SpecialValues",
    system_type="discrete",
    state_variables={
        "x": {"equation": "x + 0.25", "initial_value": -2.5},
        "s": {"equation": "sign(x) + 10*heaviside(x) + 100*heaviside(x, 0.25)"},
        "m": {"equation": "mod(x, 0.75) + 10*mod(x, -0.75) + 100*(x % 2)"},
        "f": {"equation": "floor(x) + 10*ceil(x) + 100*abs(x) + 1000*(x // 0.5)"},
        "w": {"equation": "where(x > -1 and x < 1, 1, where(not x >= 0 or x == 0.5, 2, 3))"},
        "n": {"equation": "min(log(x + 1.5), 1) + 10*max(sqrt(x), 0.5) + 100*min(x, 0.25, 1/x)"},
        "p": {"equation": "x**3 + 10*x**2 + 100*abs(x)**0.5 + 2**x + x**(-2) + abs(x)**1.5"},
        "h": {"equation": "erf(x) + erfc(x) + atan2(x, -0.5) + tanh(x) + sinh(x) + cosh(x)"},
        "a": {"equation": "arcsin(x/3) + arccos(x/3) + atan(x) + tan(x) + log(x) + exp(3*x)"},
        "u": {"equation": "g(x, 2) + (x if x > 0 else -2*x)"},
    },
    functions={"g": {"arguments": ["q", "r"], "equation": "q**r/(1 + exp(-q))"}},
)


@pytest.mark.parametrize("members", [1, 70])
def test_special_values_have_numpy_semantics(members):
    """Serial (libm's exp) and blocks (the branch-free exp): numpy's values, nan and inf where
    numpy has them."""
    plan = make_plan(experiment(SPECIAL), batch=members)
    with np.errstate(all="ignore"):
        got, want = lv.simulate(plan), ref.simulate(plan)
    assert np.isnan(want).any() and np.isinf(want).any()  # the special values are reached
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    np.testing.assert_array_equal(np.isinf(got), np.isinf(want))
    finite = np.isfinite(want)
    np.testing.assert_allclose(got[finite], want[finite], rtol=1e-13, atol=1e-15)
    x = got[:, 0, 0, 0]
    assert 0.0 in x and 0.5 in x  # the exact zero and half are met


def test_block_exp_is_numbas_branch_free_exp_bit_for_bit():
    d = Dynamics(
        name="Exp",
        system_type="discrete",
        state_variables={"x": {"equation": "x + 7.3"}, "e": {"equation": "exp(x)"}},
    )
    starts = np.stack([np.linspace(-760.0, 10.0, 128), np.zeros(128)], axis=1)
    plan = make_plan(experiment(d, duration=100.0), initial_states=starts)
    assert plan.kernel.program.states == ("x", "e")
    with np.errstate(over="ignore"):
        got, numba_blocks, want = lv.simulate(plan), nb.simulate(plan), ref.simulate(plan)
    np.testing.assert_array_equal(got, numba_blocks)
    e, expected = got[:, 1], want[:, 1]
    assert (e == 0).any() and np.isinf(e).any() and (e == expected).mean() > 0.5
    finite = np.isfinite(expected) & (expected > 0)
    assert np.all(np.abs(e[finite] - expected[finite]) <= np.spacing(expected[finite]))


def test_render_shows_the_drivers_and_the_block_loop_vectorises(tmp_path, monkeypatch):
    monkeypatch.setenv("BRAINSPEC_CACHE_DIR", str(tmp_path))  # compiled here, not loaded
    monkeypatch.setattr(lv, "_CACHE", {})
    exp = experiment(Dynamics.from_db("JansenRit"), dt=0.1, duration=1.0)
    text = exp.render("llvm")
    assert text.startswith("; brainspec llvm kernel: method Heun")
    for driver in ("integrate_serial", "integrate_block", "stats_block"):
        assert f'define void @"{driver}"' in text
    assert "integrate_network" not in text  # no network: not its driver
    assert text == exp.render("llvm")
    plan = make_plan(exp, parameter_values={"mu": np.linspace(0.1, 0.3, 100)})
    lv.simulate_stats(plan, ("min", "max"))
    optimised = str(lv.compile_kernel(plan.kernel, ("min", "max"))["integrate_stats"].driver.module)
    assert re.search(r"<\d+ x double>", optimised)  # the loop over a block's members
    assert "_vexp" not in optimised.split("define")[-1]  # inlined where it is called
    assert "@exp(" not in optimised  # no scalar libm exp left in the block loop


def test_each_driver_compiles_on_first_use():
    plan = make_plan(experiment(Dynamics.from_db("JansenRit"), dt=0.1, duration=1.0))
    kernel = lv.compile_kernel(plan.kernel)
    lv.simulate(plan)
    assert set(kernel) == {"integrate_serial"}  # one member: the block drivers never compiled
    assert lv.compile_kernel(plan.kernel) is kernel
    with pytest.raises(KeyError, match="entry points"):
        kernel["dfun"]


def test_auto_picks_llvm_beyond_small_jobs_networks_included():
    d = Dynamics.from_db("Generic2dOscillator")
    exp = experiment(d, dt=0.1, duration=50_000.0)
    exp.network = Network(weights=[[0, 1], [1, 0]])
    exp.coupling = Coupling(post_expression="a*gx", parameters={"a": {"value": 0.01}})
    assert get_backend("auto", plan=make_plan(exp)).NAME == "llvm"
    single = make_plan(experiment(d, dt=0.1, duration=50_000.0))
    assert get_backend("auto", plan=single).NAME == "llvm"
    small = make_plan(experiment(d, dt=0.1, duration=10.0))
    assert get_backend("auto", plan=small).NAME == "numpy"


def test_noisy_stimulated_network_sweep_matches_numpy():
    """Noise per node, a stimulus, delays and a sweep over the coupling strength (members on
    threads): numpy's numbers."""
    d = Dynamics.from_db("Generic2dOscillator")
    exp = experiment(d, dt=0.1, duration=30.0)
    exp.network = Network(weights=[[0, 1, 0.5], [1, 0, 0], [0.2, 0.3, 0]],
                          lengths=[[0, 3, 4], [3, 0, 0], [4, 1, 0]])  # fmt: skip
    exp.coupling = Coupling(post_expression="a*gx", parameters={"a": {"value": 0.05}})
    exp.stimuli["pulse"] = Stimulus(
        expression="A*where(t > 5 and t < 10, 1, 0)", parameters={"A": {"value": 0.4}}, nodes=[1],
        target="c_glob",
    )  # fmt: skip
    exp.integration.noise = Noise(intensity={"V": [0.0, 0.02, 0.01]}, seed=11)
    plan = make_plan(exp, parameter_values={"coupling.a": np.linspace(0.0, 0.2, 5)})
    assert plan.network is not None and plan.kernel.stimuli and plan.sigma is not None
    got, want = lv.simulate(plan), ref.simulate(plan)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert np.ptp(got[-1, 0, 1]) > 1e-3  # the members differ


def test_drivers_check_their_arrays():
    plan = make_plan(experiment(Dynamics.from_db("JansenRit"), dt=0.1, duration=1.0))
    integrate = lv.compile_kernel(plan.kernel)["integrate_serial"]
    X = plan.x0.reshape(6, 1).copy()
    P = np.ascontiguousarray(plan.params.reshape(plan.params.shape[0], 1))
    C, W, out = np.zeros((2, 1)), np.zeros((0, 0, 1)), np.zeros((10, 6, 1))
    with pytest.raises(TypeError, match="C-contiguous float64"):
        integrate(X, np.repeat(P, 2, axis=0)[::2], C, W, 0.1, 0, 10, 0, out)  # strided
    with pytest.raises(TypeError, match="float32"):
        integrate(X.astype(np.float32), P, C, W, 0.1, 0, 10, 0, out)
    integrate(X, P, C, W, 0.1, 0, 10, 0, out)
    np.testing.assert_allclose(out, ref.simulate(plan)[:10, :, 0], rtol=1e-13, atol=1e-15)


def test_threads_follow_the_environment(monkeypatch):
    monkeypatch.setenv("BRAINSPEC_NUM_THREADS", "3")
    assert worker_threads() == 3
    plan = make_plan(
        experiment(Dynamics.from_db("JansenRit"), dt=0.1, duration=20.0),
        parameter_values={"mu": np.linspace(0.1, 0.3, 5 * lv.BLOCK + 3)},
    )
    threaded = lv.simulate(plan)
    monkeypatch.setenv("BRAINSPEC_NUM_THREADS", "1")
    np.testing.assert_array_equal(threaded, lv.simulate(plan))


_SCRIPT = textwrap.dedent(
    """
    import sys
    from brainspec import Dynamics, SimulationExperiment
    from brainspec.backends import llvm
    from brainspec.engine.run import make_plan

    d = Dynamics(name="ObjectProbe", state_variables={"x": {"equation": "-x", "initial_value": 1}})
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.5, 2.0
    exp.integration.method = "Euler"
    trace = llvm.simulate(make_plan(exp))
    driver = llvm.compile_kernel(make_plan(exp).kernel)["integrate_serial"].driver
    print("numba" in sys.modules, driver.from_disk, float(trace[-1, 0, 0, 0]))
    """
)


def test_machine_code_is_reused_by_a_fresh_process(tmp_path):
    env = {**os.environ, "BRAINSPEC_CACHE_DIR": str(tmp_path)}

    def run():
        done = subprocess.run(
            [sys.executable, "-c", _SCRIPT], env=env, capture_output=True, text=True, check=False
        )
        assert done.returncode == 0, done.stderr
        numba, from_disk, last = done.stdout.split()
        assert numba == "False"  # the llvm backend does not need numba
        return from_disk == "True", float(last)

    assert run() == (False, 0.5**4)
    (path,) = (tmp_path / "llvm").iterdir()
    assert path.suffix == ".o" and path.stat().st_size > 0
    assert run() == (True, 0.5**4)  # the second process loads the machine code


def test_unwritable_cache_compiles_every_time(tmp_path, monkeypatch):
    blocker = tmp_path / "not-a-directory"
    blocker.write_text("")
    monkeypatch.setenv("BRAINSPEC_CACHE_DIR", str(blocker))
    d = Dynamics(name="NoCache", state_variables={"q": {"equation": "-0.5*q", "initial_value": 1}})
    exp = experiment(d, dt=0.1, duration=1.0)
    exp.integration.method = "Euler"
    trace = lv.simulate(make_plan(exp))
    assert trace[-1, 0, 0, 0] == pytest.approx(0.95**10, rel=1e-14)


def test_an_expression_outside_the_kernel_language_is_named():
    """The kernel source is a small Python subset; anything else is a SpecError naming it."""
    import ast

    from llvmlite import ir

    from brainspec.backends.llvm_expressions import F64, _Expressions

    module = ir.Module()
    fn = ir.Function(module, ir.FunctionType(F64, [F64, F64]), "f")
    builder = ir.IRBuilder(fn.append_basic_block())
    emit = _Expressions(module, builder, {})
    env = dict(zip(("a", "b"), fn.args, strict=True))
    assert emit.emit(ast.parse("where(a < b, a % b, -a)", mode="eval").body, env).type == F64
    for text in ("a @ b", "a < b < 1", "hypot(a, b)", "'text'"):
        with pytest.raises(SpecError, match="the llvm backend cannot compile") as info:
            emit.emit(ast.parse(text, mode="eval").body, env)
        assert ast.unparse(ast.parse(text, mode="eval").body) in str(info.value)
        assert "backend='numba'" in str(info.value)
