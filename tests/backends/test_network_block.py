"""Network sweeps in blocks of members (``integrate_network_block``) against one member at a time.

Members that share the connectome's delays run :data:`NETWORK_BLOCK` at a time, members
innermost; each member's sums run in the member driver's order, so the two drivers give the
same bits (models whose code calls ``exp`` use the branch-free ``_vexp`` there: equal to
rounding). Members with delays of their own (a sweep of the conduction speed) run one at a time.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.backends import llvm, members
from brainspec.backends import numpy as numpy_backend
from brainspec.backends.loops import NETWORK_BLOCK, driver
from brainspec.engine.run import make_plan
from brainspec.schema import Coupling, Exploration, ExplorationAxis, Network, Noise, Stimulus

W = [[0.0, 0.5, 0.2, 0.0], [0.3, 0.0, 0.0, 0.7], [0.0, 1.0, 0.0, 0.4], [0.6, 0.0, 0.2, 0.0]]
#: tract lengths (mm): at 2.9 mm/ms and dt 0.25 no delay is a whole number of steps
L = [[0.0, 5.3, 7.9, 0.0], [3.1, 0.0, 0.0, 1.7], [0.0, 12.2, 0.0, 0.35], [9.4, 0.0, 4.45, 0.0]]
#: 11 coupling strengths: a full block and a block of three padded with copies of the last
STRENGTHS = np.linspace(0.0, 1.0, 11)


def oscillators(
    delays="round", pre="x_j - x_i", noise=False, stimulus=False, random=False, coupled=True
):
    """Four damped oscillators, ``x`` sent along the edges, ``c_i = a tanh(sum_j w_ij pre)``
    (none unless ``coupled``)."""
    d = Dynamics(
        state_variables={
            "x": {"equation": "y", "initial_value": 1.0, "coupling_variable": True,
                  "domain": {"lo": -1.0, "hi": 1.0}},
            "y": {"equation": "-w**2*x - 0.1*y + c", "initial_value": 0.0,
                  "domain": {"lo": -0.5, "hi": 0.5}},
        },
        parameters={"w": {"value": [1.0, 1.3, 0.7, 0.9]}},
        coupling_inputs={"c": {}},
    )  # fmt: skip
    net = Network(weights=W, lengths=L, delays=delays) if coupled else Network(number_of_nodes=4)
    net.parameters["conduction_speed"].value = 2.9
    coupling = Coupling(pre_expression=pre, post_expression="a*tanh(gx)",
                        parameters={"a": {"value": 0.8}})  # fmt: skip
    exp = SimulationExperiment(dynamics=d, network=net, coupling=coupling if coupled else None)
    integ = exp.integration
    integ.step_size, integ.duration = 0.25, 40.0
    if noise:
        integ.noise = Noise(intensity={"y": 0.05}, seed=3)
    if stimulus:
        exp.stimuli["pulse"] = Stimulus(
            target="c", expression="A*where(t > 5 and t < 15, 1, 0)", nodes=[1, 2],
            weights=[1.0, 0.5], parameters={"A": {"value": 0.3}},
        )  # fmt: skip
    if random:
        integ.initial_conditions, integ.seed = "random", 11
    return exp


def hopf(n_nodes=5):
    """SupHopf (``x`` and ``y`` both coupling variables: two sums per edge), linear coupling,
    a random connectome with delays."""
    rng = np.random.default_rng(4)
    weights = rng.uniform(0, 1, (n_nodes, n_nodes)) * (rng.uniform(size=(n_nodes,) * 2) < 0.7)
    np.fill_diagonal(weights, 0.0)
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("SupHopf"),
        network=Network(weights=weights.tolist(),
                        lengths=rng.uniform(1, 20, (n_nodes, n_nodes)).tolist()),
        coupling=Coupling.from_db("Linear", parameters={"a": 0.1}),
    )  # fmt: skip
    exp.integration.step_size, exp.integration.duration = 0.1, 20.0
    return exp


def both(plan, backend):
    """The trace of ``plan`` from the block driver and from the member driver, and whether
    :func:`~brainspec.backends.members.simulate_network` chose the block driver."""
    functions = backend.compile_kernel(plan.kernel)
    calls = []
    original = members._network_members

    def spy(*args):
        calls.append(1)
        return original(*args)

    members._network_members = spy
    try:
        blocked = members.simulate_network(plan, functions)
    finally:
        members._network_members = original
    return blocked, original(plan, functions["integrate_network"]), not calls


CASES = {
    "rounded": {},
    "interpolated": {"delays": "interpolate"},
    "noise": {"noise": True, "delays": "interpolate"},
    "stimulus": {"stimulus": True},
    "random start": {"random": True, "delays": "interpolate"},
    "stimulus only": {"stimulus": True, "coupled": False},
}


@pytest.mark.parametrize("case", list(CASES))
def test_the_block_driver_gives_the_member_drivers_bits_on_llvm(case):
    swept = "coupling.a" if CASES[case].get("coupled", True) else "stimulus.pulse.A"
    plan = make_plan(oscillators(**CASES[case]), parameter_values={swept: STRENGTHS})
    blocked, one_by_one, used = both(plan, llvm)
    assert used and blocked.shape == (160, 2, 4, 11)
    np.testing.assert_array_equal(blocked, one_by_one)
    assert np.ptp(blocked[-1, 0, 1]) > 1e-3  # the members differ
    # and the numpy backend's vectorised ring buffer, written independently
    np.testing.assert_allclose(blocked, numpy_backend.simulate(plan), rtol=1e-12, atol=1e-13)


def test_numba_agrees_with_noise_stimuli_interpolation_and_two_coupling_variables():
    from brainspec.backends import numba

    exp = oscillators(delays="interpolate", noise=True, stimulus=True)
    plan = make_plan(exp, parameter_values={"coupling.a": STRENGTHS})
    blocked, one_by_one, used = both(plan, numba)
    assert used
    np.testing.assert_array_equal(blocked, one_by_one)
    np.testing.assert_array_equal(blocked, both(plan, llvm)[0])  # the llvm backend's bits
    plan = make_plan(hopf(), parameter_values={"coupling.a": np.linspace(0, 0.5, 5)})
    assert len(plan.kernel.coupling.terms) == 2
    for backend in (numba, llvm):
        blocked, one_by_one, used = both(plan, backend)
        assert used
        np.testing.assert_array_equal(blocked, one_by_one)


def test_a_coupling_that_calls_exp_agrees_to_rounding():
    exp = oscillators(pre="1/(1 + exp(-4*x_j))")
    plan = make_plan(exp, parameter_values={"coupling.a": STRENGTHS})
    assert "_vexp(" in driver(plan.kernel, "integrate_network_block").body
    blocked, one_by_one, used = both(plan, llvm)
    assert used
    np.testing.assert_allclose(blocked, one_by_one, rtol=1e-13, atol=1e-15)


def test_a_speed_sweep_and_a_few_members_run_one_member_at_a_time():
    speeds = [2.3, 4.1, 2.9, 3.3, 5.0]
    plan = make_plan(oscillators(), parameter_values={"network.conduction_speed": speeds})
    assert (plan.network.delays[:, 0] != plan.network.delays[:, 1]).any()
    blocked, one_by_one, used = both(plan, llvm)
    assert not used
    np.testing.assert_array_equal(blocked, one_by_one)
    few = STRENGTHS[: members.NETWORK_SERIAL_BELOW - 1]
    assert not both(make_plan(oscillators(), parameter_values={"coupling.a": few}), llvm)[2]


def test_the_blocks_read_every_members_delayed_value_in_one_load():
    plan = make_plan(hopf())
    body = driver(plan.kernel, "integrate_network_block").body
    last = NETWORK_BLOCK - 1
    assert "_row = _pos - delays[_e]" in body  # one delay for the block's members
    assert f"H[_b, _src, _row, 1, {last}]" in body  # members innermost, after the two rows
    module = str(llvm.compile_kernel(plan.kernel)["integrate_network_block"].driver.module)
    if "load <" in module:  # optimised here (from the disk cache the IR is not)
        assert re.search(rf"load <{NETWORK_BLOCK} x double>", module)


def sweep(exp, axis, values, keep, chunk_size=None):
    exp.explorations["s"] = Exploration(
        space=ExplorationAxis(parameter=axis, explored_values=list(values)), keep=keep,
        chunk_size=chunk_size,
    )  # fmt: skip
    return exp.run("llvm").explorations["s"].data


@pytest.mark.parametrize("keep", ["trace", ["mean", "final"]])
def test_a_chunked_network_sweep_equals_the_unchunked_one_and_single_runs(keep):
    exp = oscillators(delays="interpolate", noise=True)
    whole = sweep(exp, "coupling.a", STRENGTHS, keep)
    for size in (3, 4):  # chunks one member at a time; chunks of padded blocks
        chunked = sweep(exp, "coupling.a", STRENGTHS, keep, chunk_size=size)
        np.testing.assert_array_equal(chunked.values, whole.values)
    for a in (STRENGTHS[0], STRENGTHS[7], STRENGTHS[-1]):
        exp.coupling.parameters["a"].value = float(a)
        single = exp.run("llvm").integration.data.values
        got = whole.sel({"coupling.a": a}).values
        if keep == "trace":
            np.testing.assert_array_equal(got, single)
        else:
            np.testing.assert_allclose(got[0], single.mean(axis=0), rtol=1e-12, atol=1e-14)
            np.testing.assert_array_equal(got[1], single[-1])


def test_the_blocks_split_over_threads_give_the_same_numbers(monkeypatch):
    plan = make_plan(hopf(), parameter_values={"coupling.a": np.linspace(0, 0.5, 3 * 8 + 1)})
    monkeypatch.setenv("BRAINSPEC_NUM_THREADS", "3")
    threaded = members.simulate_network(plan, llvm.compile_kernel(plan.kernel))
    monkeypatch.setenv("BRAINSPEC_NUM_THREADS", "1")
    np.testing.assert_array_equal(
        threaded, members.simulate_network(plan, llvm.compile_kernel(plan.kernel))
    )


def test_numba_compiles_the_network_block_driver_with_the_slp_vectoriser():
    numba = pytest.importorskip("numba")
    from brainspec.backends.numba import _with_slp

    def pairs(x, y, out):  # straight-line arithmetic on neighbours: only SLP makes it vectors
        a0, a1 = x[0] * y[0] + 1.0, x[1] * y[1] + 1.0
        a2, a3 = x[2] * y[2] + 1.0, x[3] * y[3] + 1.0
        out[0], out[1], out[2], out[3] = a0, a1, a2, a3

    x, y, with_slp, without = np.arange(4.0), np.arange(4.0, 8.0), np.zeros(4), np.zeros(4)
    vectorised, plain = numba.njit(pairs), numba.njit(pairs)
    _with_slp(vectorised)(x, y, with_slp)
    plain(x, y, without)
    np.testing.assert_array_equal(with_slp, x * y + 1.0)
    np.testing.assert_array_equal(without, with_slp)
    assert re.search(r"<[24] x double>", next(iter(vectorised.inspect_llvm().values())))
    assert not re.search(r"x double>", next(iter(plain.inspect_llvm().values())))
    assert numba.core.config.SLP_VECTORIZE == 0  # numba's own setting is left as it was
