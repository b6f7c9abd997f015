"""Coloured noise, TVB's ``ntau``: the increments, their statistics and their invariances.

TVB's scheme (``tvb.simulator.noise.Noise.coloured``): ``E = exp(-dt/ntau)``, ``eta`` starts
standard normal, each step ``eta <- E eta + sqrt(1 - E^2) z`` and the increment is
``g dt sqrt(1/ntau) eta``. For ``dx = -a x dt`` driven by these increments, one step is
``x <- phi x + c eta`` with ``c = g dt / sqrt(ntau)`` and ``phi = 1 - a dt`` (Euler), or
``x <- phi x + c (1 - a dt / 2) eta`` with ``phi = 1 - a dt + (a dt)^2 / 2`` (Heun: the same
increment in the predictor and the step). ``x`` is then an AR(1) filter of an AR(1) sequence,
whose stationary variance is ``c^2 (1 + phi E) / ((1 - phi^2) (1 - phi E))`` (sum
``phi^(k+l) E^|k-l|`` over k, l >= 0).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import brainspec.lower.plan as plan_module
from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.registry import available, get_backend
from brainspec.engine.run import make_plan
from brainspec.schema import Coupling, Network
from brainspec.schema.experiment import Noise

BACKENDS = [b for b in ("numpy", "numba", "jax", "llvm") if b in available()]


def decay(a: float = 0.5, method: str = "Heun", ntau: float = 2.0, g: float = 0.2, **noise):
    d = Dynamics(
        state_variables={"x": {"equation": "-a*x", "initial_value": 0.0}},
        parameters={"a": {"value": a}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.method = method
    exp.integration.step_size = 0.1
    exp.integration.duration = 400.0
    exp.integration.noise = Noise(intensity=g, ntau=ntau, seed=5, **noise)
    return exp


def stationary_variance(a, dt, ntau, g, method):
    E = math.exp(-dt / ntau)
    c = g * dt / math.sqrt(ntau)
    if method == "Euler":
        phi = 1 - a * dt
    else:
        phi, c = 1 - a * dt + (a * dt) ** 2 / 2, c * (1 - a * dt / 2)
    return c**2 * (1 + phi * E) / ((1 - phi**2) * (1 - phi * E))


@pytest.mark.parametrize("method", ["Euler", "Heun"])
def test_linear_process_has_the_stationary_variance_of_tvbs_scheme(method):
    exp = decay(method=method, ntau=5.0)
    plan = make_plan(exp, batch=1000)
    trace = get_backend("numpy", plan=plan).simulate(plan)[:, 0, 0, :]
    measured = trace[500:].var()  # after 50 time units (10 correlation times of eta)
    expected = stationary_variance(0.5, 0.1, 5.0, 0.2, method)
    assert measured == pytest.approx(expected, rel=0.03)
    # about the continuous limit g^2 / (a (1 + a ntau)), far from white noise's g^2 / (2 a)
    assert expected == pytest.approx(0.2**2 / (0.5 * 3.5), rel=0.05)
    assert measured < 0.7 * 0.2**2 / (2 * 0.5)


def tvb_linear_variance(a, dt, ntau, nsig, n_nodes, steps):
    """The variance of TVB's own Linear model under HeunStochastic and coloured noise."""
    pytest.importorskip("tvb.simulator.simulator", reason="tvb-library is not installed")
    from tvb.datatypes import connectivity
    from tvb.simulator import coupling, integrators, models, monitors, noise, simulator

    conn = connectivity.Connectivity(
        weights=np.zeros((n_nodes, n_nodes)), tract_lengths=np.zeros((n_nodes, n_nodes)),
        region_labels=np.array([f"n{i}" for i in range(n_nodes)]),
        centres=np.zeros((n_nodes, 3)), speed=np.array([3.0]),
    )  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        conn.configure()
        integ = integrators.HeunStochastic(
            dt=dt, noise=noise.Additive(nsig=np.array([nsig]), ntau=ntau, noise_seed=3)
        )
        sim = simulator.Simulator(
            model=models.Linear(gamma=np.array([-a])), connectivity=conn,
            coupling=coupling.Linear(a=np.array([0.0])), integrator=integ,
            monitors=(monitors.Raw(),), simulation_length=steps * dt,
            initial_conditions=np.zeros((1, 1, n_nodes, 1)),
        )  # fmt: skip
        sim.configure()
        ((_, data),) = sim.run()
    return data[500:, 0, :, 0].var()


def test_tvbs_simulator_has_the_same_statistics():
    a, dt, ntau, nsig = 0.5, 0.1, 2.0, 0.02
    g = math.sqrt(2 * nsig)
    theirs = tvb_linear_variance(a, dt, ntau, nsig, n_nodes=60, steps=8000)
    expected = stationary_variance(a, dt, ntau, g, "Heun")
    assert theirs == pytest.approx(expected, rel=0.06)
    exp = decay(a=a, ntau=ntau, nsig=nsig, g=g)
    plan = make_plan(exp, batch=500)
    ours = get_backend("numpy", plan=plan).simulate(plan)[500:, 0, 0, :].var()
    assert ours == pytest.approx(theirs, rel=0.08)


def by_hand(exp, ntau):
    """Euler-Maruyama over the plan's draws, written out (white: ``ntau = 0``)."""
    n, dt, a, g = 200, 0.1, 0.5, 0.2
    rng = np.random.default_rng(5)
    if ntau:
        E = math.exp(-dt / ntau)
        eta = rng.standard_normal((1, 1, 1, 1))[0]
    z = rng.standard_normal((n, 1, 1, 1))
    x, rows = 0.0, []
    for k in range(n):
        if ntau:
            eta = math.sqrt(1 - E**2) * z[k] + E * eta
            w = float(eta[0, 0, 0]) * (dt * math.sqrt(1 / ntau)) * g
        else:
            w = float(z[k, 0, 0, 0]) * math.sqrt(dt) * g
        x = x + dt * (-a * x) + w
        rows.append(x)
    return np.array(rows)


@pytest.mark.parametrize("ntau", [0.0, 2.0])
def test_increments_follow_the_scheme_exactly(ntau):
    exp = decay(method="Euler", ntau=ntau)
    exp.integration.duration = 20.0
    ours = exp.run("numpy").integration.data.values[:, 0]
    if ntau == 0.0:  # white noise: bit for bit the sequence it always was
        np.testing.assert_array_equal(ours, by_hand(exp, 0.0))
    else:
        np.testing.assert_allclose(ours, by_hand(exp, ntau), rtol=0, atol=1e-14)


def network(ntau=1.5):
    d = Dynamics.from_db("Linear")
    d.parameters["gamma"].value = -2.0
    w = [[0.0, 0.5, 0.2], [0.3, 0.0, 0.0], [0.0, 1.0, 0.0]]
    lengths = [[0.0, 6.0, 9.0], [3.0, 0.0, 0.0], [0.0, 12.0, 0.0]]
    exp = SimulationExperiment(
        dynamics=d, network=Network(weights=w, lengths=lengths), coupling=Coupling.from_db("Linear")
    )
    exp.integration.step_size, exp.integration.duration = 0.5, 100.0
    exp.integration.noise = Noise(intensity=0.3, ntau=ntau, seed=9)
    return exp


def test_backends_draw_the_same_coloured_noise():
    ref = network().run("numpy").integration.data.values
    for backend in BACKENDS[1:]:
        np.testing.assert_allclose(
            network().run(backend).integration.data.values, ref, rtol=0, atol=1e-12
        )
    # and a single node (the scalar numpy path and the compiled member loops)
    exp = decay(method="Heun")
    exp.integration.duration = 50.0
    one = exp.run("numpy").integration.data.values
    for backend in BACKENDS[1:]:
        np.testing.assert_allclose(exp.run(backend).integration.data.values, one, atol=1e-12)


@pytest.mark.parametrize("backend", [b for b in ("numpy", "numba") if b in BACKENDS])
def test_a_chunked_run_equals_an_unchunked_one(backend, monkeypatch):
    whole = network().run(backend).integration.data.values
    monkeypatch.setattr(plan_module, "CHUNK_ELEMENTS", 3 * 7)  # 7 steps a chunk
    assert make_plan(network()).chunk_steps() == 7
    np.testing.assert_array_equal(network().run(backend).integration.data.values, whole)


def test_coloured_noise_in_yaml_and_errors():
    exp = network()
    text = exp.render("yaml")
    assert "ntau: 1.5" in text
    assert SimulationExperiment.from_yaml(text).integration.noise.ntau == 1.5
    assert "ntau" not in network(ntau=0.0).render("yaml")  # white noise writes no ntau
    with pytest.raises(SpecError, match="ntau"):
        Noise(intensity=0.1, ntau=-1.0)


def test_stochastic_calculus_is_the_methods():
    exp = network()
    assert exp.integration.calculus == "Stratonovich"
    exp.integration.method = "Euler"
    assert exp.integration.calculus == "Ito"
    exp.integration.method = "RK4"
    assert exp.integration.calculus is None


def test_markdown_says_the_calculus_and_the_colour():
    exp = network()
    exp.integration.noise = Noise(intensity=0.1, expression="x", ntau=1.5)
    text = exp.render("markdown")
    assert "multiplicative (Stratonovich), coloured (ntau 1.5 ms)" in text
    exp.integration.method = "Euler"
    assert "multiplicative (Ito)" in exp.render("markdown")
