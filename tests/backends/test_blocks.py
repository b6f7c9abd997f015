"""The block drivers of the compiled backends (members innermost, on threads) and numba's
branch-free exp."""

from __future__ import annotations

import math
import re

import numba
import numpy as np
import pytest

import brainspec.backends.numba as nb
from brainspec import Dynamics, SimulationExperiment
from brainspec.engine.run import make_plan
from brainspec.lower.plan import time_chunks
from brainspec.schema import Noise


@pytest.fixture(scope="module", autouse=True)
def _cache_dir(tmp_path_factory):
    """Keep this module's generated kernels out of the user's cache."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("BRAINSPEC_CACHE_DIR", str(tmp_path_factory.mktemp("brainspec-cache")))
        yield


# -- exp ----------------------------------------------------------------------------------------
@numba.njit(error_model="numpy")
def _exp_all(x):
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = nb.vexp(x[i])
    return out


def _ulps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance in units in the last place between positive floats (or zeros)."""
    return np.abs(a.view(np.int64) - b.view(np.int64))


def test_exp_within_one_ulp_of_libm():
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(-745.0, 709.0, 50_000), rng.uniform(-30.0, 30.0, 50_000)])
    got = _exp_all(x)
    want = np.array([math.exp(v) for v in x])
    assert _ulps(got, want).max() <= 1
    assert np.mean(got == want) > 0.8  # mostly the same float as libm


SPECIALS = [np.nan, np.inf, -np.inf, 0.0, -0.0, 1e-300, -1e-300, 1.0, -1.0, 709.78,
            709.782712893384, 709.7827128933841, 710.0, 1e308, -708.4, -745.1332191019411,
            -745.1332191019412, -745.2, -1e308]  # fmt: skip


def test_exp_special_values():
    x = np.array(SPECIALS)
    got = _exp_all(x)
    want = np.array([math.exp(v) if v <= 709.782712893384 else np.inf for v in x])
    assert np.isnan(got[0]) and _ulps(got[1:], want[1:]).max() <= 1
    assert got[1] == np.inf and got[2] == 0.0 and (got[3:7] == 1.0).all()
    assert np.isfinite(got[10]) and got[11] == got[12] == got[13] == np.inf  # overflow at the edge
    assert got[15] == 5e-324 and got[16] == 0.0 and got[17] == 0.0  # gradual underflow


def test_math_namespace_has_numpy_semantics():
    @numba.njit(error_model="numpy")
    def specials():
        return (nb.log(-1.0), nb.log(0.0), nb.sqrt(-1.0), nb.arcsin(2.0), nb.arccos(-2.0),
                nb.floor(-1.5), nb.mod(-1.0, 3.0), nb.mod(1.0, 0.0))  # fmt: skip

    log_neg, log_0, sqrt_neg, asin_2, acos_2, floor, mod, mod_0 = specials()  # no exception
    assert np.isnan([log_neg, sqrt_neg, asin_2, acos_2, mod_0]).all() and log_0 == -np.inf
    assert floor == -2.0 and isinstance(floor, float) and mod == 2.0

    @numba.njit(error_model="numpy")
    def apply(x):
        out = np.empty((11, x.size))
        for i in range(x.size):
            v = x[i]
            out[0, i], out[1, i], out[2, i] = nb.log(v), nb.sqrt(v), nb.sin(v)
            out[3, i], out[4, i], out[5, i] = nb.cos(v), nb.tan(v), nb.tanh(v)
            out[6, i], out[7, i], out[8, i] = nb.sinh(v), nb.cosh(v), nb.arctan(v)
            out[9, i], out[10, i] = nb.arcsin(v / 10), nb.arctan2(v, 1.5)
        return out

    x = np.random.default_rng(1).uniform(-10.0, 10.0, 1000)
    with np.errstate(invalid="ignore"):
        want = [np.log(x), np.sqrt(x), np.sin(x), np.cos(x), np.tan(x), np.tanh(x), np.sinh(x),
                np.cosh(x), np.arctan(x), np.arcsin(x / 10), np.arctan2(x, 1.5)]  # fmt: skip
    np.testing.assert_allclose(apply(x), np.array(want), rtol=1e-15, atol=0)  # nan where numpy's


# -- the block drivers against the serial one ---------------------------------------------------
PROBE = Dynamics(
    name="BlockProbe",
    state_variables={
        "x": {
            "equation": "-x + 1/(1 + exp(-a*y)) + 0.9",
            "initial_value": 0.1,
            "domain": {"lo": -0.5, "hi": 0.8, "enforce": "clamp"},
        },
        "y": {"equation": "x - 0.5*y + 0.1*log(1 + x**2)", "initial_value": 0.0},
    },
    parameters={"a": {"value": 2.0}},
)


def probe_plan(members, *, noise=True, transient=2.0, dynamics=PROBE, method="Heun", swept="a"):
    exp = SimulationExperiment(dynamics=dynamics)
    exp.integration.step_size, exp.integration.duration = 0.05, 20.0
    exp.integration.transient_time = transient
    exp.integration.method = method
    exp.integration.noise = Noise(intensity=0.05, seed=3) if noise else None
    return make_plan(exp, parameter_values={swept: np.linspace(0.5, 3.0, members)})


@pytest.fixture
def small_chunks(monkeypatch):
    """Chunks of a few steps, so that states, statistics and noise cross chunk boundaries."""
    monkeypatch.setattr("brainspec.lower.plan.CHUNK_ELEMENTS", 4000)


@pytest.mark.parametrize("members", [130, 64, 16])
def test_block_driver_matches_the_serial_driver(members, small_chunks, monkeypatch, engine):
    plan = probe_plan(members)
    assert plan.kernel.noise == "additive" and plan.kernel.clamp
    assert 1 < len(list(time_chunks(plan))) and plan.n_transient > 0
    blocks = engine.simulate(plan)
    monkeypatch.setattr(engine, "SERIAL_BELOW", 10**9)  # integrate_serial for every batch
    serial = engine.simulate(plan)
    assert blocks.shape == serial.shape == (plan.n_steps - plan.n_transient, 2, 1, members)
    np.testing.assert_allclose(blocks, serial, rtol=1e-13, atol=1e-15)
    x = blocks[:, 0]
    assert x.max() == 0.8 and x.min() >= -0.5  # the clamp holds
    assert np.ptp(blocks[-1, 1, 0]) > 0.1  # members differ


@pytest.mark.parametrize("method", ["Euler", "RK4"])
def test_every_namespace_function_in_blocks(method, monkeypatch, engine):
    from test_compiled import KITCHEN_SINK

    plan = probe_plan(
        20, noise=False, transient=0.0, dynamics=KITCHEN_SINK, method=method, swept="mu"
    )
    blocks = engine.simulate(plan)
    monkeypatch.setattr(engine, "SERIAL_BELOW", 10**9)
    np.testing.assert_allclose(blocks, engine.simulate(plan), rtol=1e-12, atol=1e-12)
    assert np.isfinite(blocks).all() and np.ptp(blocks[-1, 0, 0]) > 0.1


def test_multiplicative_noise_in_blocks(monkeypatch, engine):
    exp = SimulationExperiment(dynamics=PROBE)
    exp.integration.step_size, exp.integration.duration = 0.05, 10.0
    exp.integration.noise = Noise(intensity=0.1, expression="x", seed=5)
    plan = make_plan(exp, parameter_values={"a": np.linspace(0.5, 3.0, 40)})
    assert plan.kernel.noise == "multiplicative"
    blocks = engine.simulate(plan)
    monkeypatch.setattr(engine, "SERIAL_BELOW", 10**9)
    np.testing.assert_allclose(blocks, engine.simulate(plan), rtol=1e-13, atol=1e-15)


def test_block_driver_is_vectorised():
    plan = probe_plan(130)
    nb.simulate(plan)
    block = nb.compile_kernel(plan.kernel)["_integrate_block"]
    llvm = block.inspect_llvm(block.signatures[0])
    assert not re.search(r"call [^\n]*@\S*(dfun|step)", llvm)  # the step is inlined
    assert re.search(r"<\d+ x double>", llvm)  # and the loop over members vectorised


def _trace_stats(trace: np.ndarray) -> dict[str, np.ndarray]:
    """The reductions the stats driver keeps, from a full trace."""
    with np.errstate(invalid="ignore", over="ignore"):
        mean = trace.mean(axis=0)
        stats = {
            "mean": mean,
            "m2": ((trace - mean) ** 2).sum(axis=0),
            "min": np.nanmin(trace, axis=0),
            "max": np.nanmax(trace, axis=0),
            "final": trace[-1],
        }
    bad = ~np.isfinite(trace)  # (rows, states, nodes, batch)
    any_bad = bad.any(axis=1)
    row = np.where(any_bad.any(axis=0), any_bad.argmax(axis=0), -1)
    first = np.take_along_axis(bad, np.maximum(row, 0)[None, None], axis=0)[0]
    stats["bad_row"] = row[0]
    stats["bad_state"] = np.where(row >= 0, first.argmax(axis=0), 0)[0]
    return stats


def test_stats_driver_matches_reductions_of_the_trace(small_chunks, engine):
    plan = probe_plan(130)
    got, want = engine.simulate_stats(plan), _trace_stats(engine.simulate(plan))
    for key in ("mean", "m2", "min", "max", "final"):
        np.testing.assert_allclose(got[key], want[key], rtol=1e-12, atol=1e-12, err_msg=key)
    assert (got["bad_row"] == -1).all() and (got["bad_state"] == 0).all()


@pytest.mark.parametrize("kept", [("min", "max"), ("mean",), ("mean", "m2")])
def test_stats_driver_keeps_only_what_is_asked(kept, engine):
    plan = probe_plan(70)
    got, want = engine.simulate_stats(plan, kept), _trace_stats(engine.simulate(plan))
    start = {"mean": 0.0, "m2": 0.0, "min": np.inf, "max": -np.inf}
    for key in ("mean", "m2", "min", "max", "final"):
        if key in kept or key == "final":
            np.testing.assert_allclose(got[key], want[key], rtol=1e-12, atol=1e-12, err_msg=key)
        else:
            assert (got[key] == start[key]).all(), key
    if engine is nb:  # numba's module has only the statistics asked for
        source = nb.render_source(plan.kernel, kept)
        assert ("_lo" in source or "< _v" in source) == ("min" in kept)
    with pytest.raises(ValueError, match="m2 with mean"):
        engine.simulate_stats(plan, ("m2",))


def test_stats_driver_notes_the_first_non_finite_step(small_chunks, engine):
    blowup = Dynamics(
        name="BlowUp",
        state_variables={
            "u": {"equation": "0.1*u", "initial_value": 1.0},
            "v": {"equation": "(a - 1)*v**2", "initial_value": 1.0},  # inf at 1/(a - 1) if a > 1
        },
        parameters={"a": {"value": 1.0}},
    )
    plan = probe_plan(70, noise=False, transient=0.25, dynamics=blowup)
    got, want = engine.simulate_stats(plan), _trace_stats(engine.simulate(plan))
    rows = got["bad_row"][0]
    assert (rows >= 0).sum() > 10 and (rows == -1).sum() > 10  # some blow up, others do not
    np.testing.assert_array_equal(rows, want["bad_row"])
    np.testing.assert_array_equal(got["bad_state"][0], want["bad_state"])
    assert (got["bad_state"][0][rows >= 0] == 1).all()
    ok = rows == -1
    for key in ("mean", "m2", "min", "max", "final"):
        np.testing.assert_allclose(got[key][..., ok], want[key][..., ok], rtol=1e-12, err_msg=key)


# -- the threads --------------------------------------------------------------------------------
def test_run_blocks_covers_every_block_once_and_raises_errors(monkeypatch):
    monkeypatch.setattr(numba.config, "NUMBA_NUM_THREADS", 3)
    seen = []

    def kernel(tag, b0, b1):
        seen.extend(range(b0, b1))

    nb.run_blocks(kernel, 5 * nb.BLOCK + 1, "tag")
    assert sorted(seen) == list(range(6))

    def failing(b0, b1):
        seen.append(b0)
        if b0 > 0:
            raise ZeroDivisionError(f"block {b0}")

    seen.clear()
    with pytest.raises(ZeroDivisionError, match="block"):
        nb.run_blocks(failing, 6 * nb.BLOCK)
    assert sorted(seen) == [0, 2, 4]  # every share ran to its end first


@pytest.mark.parametrize("name", ["ZetterbergJansen", "ReducedSetFitzHughNagumo", "KIonEx"])
def test_blocks_of_models_with_many_arguments(name, engine):
    """More than 30 arguments: CPython would call the step through *args, which numba cannot
    inline; the block drivers write the step out instead. The numbers must be numpy's."""
    from brainspec.backends import numpy as npb
    from brainspec.models import load_model

    d = load_model(name)
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size = 0.001 if name == "KIonEx" else 0.01
    exp.integration.duration = 100 * exp.integration.step_size
    first = next(iter(d.parameters))
    base = float(np.ravel(d.parameters[first].value)[0]) or 1.0
    plan = make_plan(exp, parameter_values={first: base * np.linspace(0.99, 1.01, 20)})
    source = nb.render_source(plan.kernel)
    step = re.search(r"^def step\(([^)]*)\)", source, flags=re.MULTILINE)
    assert len(step[1].split(",")) > 30 and "_vec_step(" not in source
    np.testing.assert_allclose(engine.simulate(plan), npb.simulate(plan), rtol=1e-9, atol=1e-12)
