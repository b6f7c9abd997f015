"""Whole simulations against The Virtual Brain's own simulator (tvb-library): the same model,
integrator, coupling and delays must give the same time series.

TVB's ``HeunDeterministic`` records the state after each step at ``dt, 2 dt, ...`` like us; its
``Raw`` monitor keeps the model's variables of interest. Delays: TVB rounds
``tract_length / conduction_speed / dt`` to whole steps and reads the history at that lag.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Coupling, Network

tvb = pytest.importorskip("tvb.simulator.simulator", reason="tvb-library is not installed")


def _tvb_run(model, weights, lengths, coupling, dt, length, x0, speed=3.0):
    from tvb.datatypes import connectivity
    from tvb.simulator import integrators, monitors, simulator

    n = weights.shape[0]
    conn = connectivity.Connectivity(
        weights=weights, tract_lengths=lengths, region_labels=np.array([f"n{i}" for i in range(n)]),
        centres=np.zeros((n, 3)), speed=np.array([speed]),
    )  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        conn.configure()
        sim = simulator.Simulator(
            model=model, connectivity=conn, coupling=coupling,
            integrator=integrators.HeunDeterministic(dt=dt), monitors=(monitors.Raw(),),
            simulation_length=length, initial_conditions=x0,
        )  # fmt: skip
        sim.configure()
        ((times, data),) = sim.run()
    return times, data[:, :, :, 0]  # (time, variable of interest, node)


def test_jansen_rit_one_node_matches_tvb():
    from tvb.simulator import coupling, models

    steps, dt = 4000, 0.1
    model = models.JansenRit()
    x0 = np.zeros((1, 6, 1, 1))
    times, theirs = _tvb_run(
        model, np.zeros((1, 1)), np.zeros((1, 1)), coupling.SigmoidalJansenRit(a=np.array([0.0])),
        dt, steps * dt, x0,
    )  # fmt: skip
    exp = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
    exp.integration.step_size, exp.integration.duration = dt, steps * dt
    ours = exp.run("numpy").integration.data
    np.testing.assert_allclose(ours.time.values, times, rtol=1e-12)
    voi = list(model.variables_of_interest)
    np.testing.assert_allclose(
        ours.sel(variable=voi).values, theirs[:, :, 0], rtol=1e-9, atol=1e-10 * np.abs(theirs).max()
    )


@pytest.mark.parametrize("backend", ["numpy", "numba", "llvm"])
def test_delayed_network_of_oscillators_matches_tvb(backend):
    """Four Generic2dOscillators, linear coupling of V, delays of several steps."""
    from tvb.simulator import coupling, models

    rng = np.random.default_rng(7)
    n, steps, dt, speed = 4, 2000, 0.05, 3.0
    weights = rng.uniform(0.0, 1.0, (n, n)) * (1 - np.eye(n))
    lengths = rng.uniform(1.0, 6.0, (n, n)) * (1 - np.eye(n))
    a = 0.05
    model = models.Generic2dOscillator()
    x0 = rng.uniform(-1.0, 1.0, (1, 2, n, 1))
    horizon = int(np.rint(lengths.max() / speed / dt)) + 1
    history = np.repeat(x0, horizon, axis=0)  # constant history: the initial state
    _, theirs = _tvb_run(
        model, weights, lengths, coupling.Linear(a=np.array([a])), dt, steps * dt, history, speed
    )
    exp = SimulationExperiment(dynamics=Dynamics.from_db("Generic2dOscillator"))
    for k, name in enumerate(("V", "W")):
        exp.dynamics.state_variables[name].initial_value = x0[0, k, :, 0].tolist()
    exp.network = Network(
        weights=weights.tolist(),
        lengths=lengths.tolist(),
        parameters={"conduction_speed": {"value": speed}},
    )
    exp.coupling = Coupling.from_db("Linear", parameters={"a": a})
    exp.integration.step_size, exp.integration.duration = dt, steps * dt
    ours = exp.run(backend).integration.data
    voi = list(model.variables_of_interest)
    # rounding only: the sums over edges run in another order, and 2000 steps of oscillators
    # grow 1e-16 differences to ~1e-10; a delay off by one step would differ by ~1e-2
    np.testing.assert_allclose(
        ours.sel(variable=voi).values, theirs, rtol=1e-8, atol=1e-8 * np.abs(theirs).max()
    )
