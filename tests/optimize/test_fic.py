"""Feedback inhibition control on the HCP group connectome (80 regions), checked against the
weights the fixed-point equations of the reduced Wong-Wang model give by hand."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.datasets import load
from brainspec.models import load_model
from brainspec.optimize import fic, fic_values
from brainspec.schema import FIC, FreeParameter, Observation, Optimization, Target

#: short iterations: dt 1 ms, 600 ms of transient and 600 ms averaged (the target state of
#: the HCP network at G <= 0.3 relaxes in about 0.4 s, and each run starts where the last ended)
SPEC = FIC(duration=1200.0, transient=600.0, tolerance=0.01)


@pytest.fixture(scope="module")
def hcp():
    return load("hcp")


def wong_wang(network, G: float) -> SimulationExperiment:
    exp = SimulationExperiment(
        dynamics=load_model("ReducedWongWangExcInh"), network=network, coupling="Linear"
    )
    exp.coupling.parameters["a"].value = 1.0
    exp.dynamics.parameters["G"].value = G
    exp.integration.step_size = 1.0
    return exp


def fixed_point_weights(weights: np.ndarray, G: float, rate: float = 3.0) -> np.ndarray:
    """The J_i that hold every region at ``rate`` (Hz), from the model's equations at a fixed
    point, written out by hand (TVB's parameter values, Deco et al. 2014): the excitatory
    gating S_e follows from the rate alone, hence every region's network input; the current
    I_e from inverting the transfer function; S_i from its own equation (one root); then J_i
    from the balance of I_e."""
    a_e, b_e, d_e, gamma_e, tau_e, w_p, J_N, W_e = 310.0, 125.0, 0.16, 0.000641, 100.0, 1.4, 0.15, 1
    a_i, b_i, d_i, gamma_i, tau_i, W_i, I_o = 615.0, 177.0, 0.087, 0.001, 10.0, 0.7, 0.382

    def H(x, d):
        return x / (1 - np.exp(-d * x))

    S_e = rate * gamma_e * tau_e / (1 + rate * gamma_e * tau_e)  # dS_e/dt = 0
    network_current = G * J_N * weights.sum(axis=1) * S_e  # Linear coupling, a = 1
    I_e = (brentq(lambda x: H(x, d_e) - rate, -100.0, 200.0) + b_e) / a_e
    J = []
    for current in network_current:
        S_i = brentq(
            lambda s: s - tau_i * gamma_i * H(a_i * (W_i * I_o + J_N * S_e - s) - b_i, d_i),
            1e-9,
            1.0,
        )
        J.append((W_e * I_o + w_p * J_N * S_e + current - I_e) / S_i)
    return np.array(J)


@pytest.fixture(scope="module")
def tuned(hcp):
    return fic(wong_wang(hcp.network, 0.3), SPEC)


def test_every_region_is_brought_to_the_target(hcp, tuned):
    assert tuned.values.shape == tuned.rates.shape == (80,)
    assert tuned.converged.all() and tuned.settled.all()
    assert np.abs(tuned.rates - 3.0).max() < 0.01  # the issue asks for 0.5 Hz
    assert tuned.history[0] > 10.0  # untuned (J_i = 1), the regions are far from 3 Hz
    assert tuned.iterations == len(tuned.history) < SPEC.max_iterations
    # the weights are those the fixed-point equations give by hand
    expected = fixed_point_weights(np.asarray(hcp.network.weights), 0.3)
    np.testing.assert_allclose(tuned.values, expected, atol=5e-3)


def test_the_tuned_experiment_rests_at_the_target_in_a_plain_run(tuned):
    """The tuned experiment, run as any other (cold start, from the initial values), settles
    where every region fires at about 3 Hz: at rest dS_e/dt = 0 gives H_e from S_e alone."""
    exp = tuned.experiment
    assert exp.dynamics.parameters["J_i"].value == tuned.values.tolist()
    exp.integration.duration = 4000.0
    S_e = exp.run().integration.data.sel(variable="S_e").values
    assert np.abs(S_e[-1] - S_e[-100]).max() < 1e-5  # at rest
    tau_e, gamma_e = 100.0, 0.000641
    rate = S_e[-1] / (tau_e * gamma_e * (1 - S_e[-1]))
    assert np.abs(rate - 3.0).max() < 0.5
    untuned = wong_wang(exp.network, 0.3)
    untuned.integration.duration = 4000.0
    S_e = untuned.run().integration.data.sel(variable="S_e").values[-1]
    assert np.abs(S_e / (tau_e * gamma_e * (1 - S_e)) - 3.0).max() > 0.5  # not so untuned


def test_the_table_reports_every_region(hcp, tuned):
    table = tuned.table()
    assert list(table.columns) == ["J_i", "rate", "error", "converged"]
    assert list(table.index) == [n.label for n in hcp.network.nodes]
    np.testing.assert_array_equal(table["J_i"].values, tuned.values)


def test_a_batch_of_couplings_is_the_single_runs_and_more_coupling_needs_more_inhibition(hcp):
    exp = wong_wang(hcp.network, 0.3)
    G = np.array([0.15, 0.3])
    batch = fic_values(exp, {"G": G}, SPEC)["J_i"]
    assert batch.shape == (2, 80)
    for k, g in enumerate(G):
        single = fic(wong_wang(hcp.network, float(g)), SPEC)
        np.testing.assert_allclose(batch[k], single.values, rtol=1e-10, atol=1e-12)
    assert batch[1].mean() > batch[0].mean() + 0.05  # the physiology: more input, more inhibition
    weights = np.asarray(hcp.network.weights)
    np.testing.assert_allclose(batch[0], fixed_point_weights(weights, 0.15), atol=5e-3)
    # the same through the coupling's own scale: G = 1 with a = 0.15 is G = 0.15
    by_a = fic_values(wong_wang(hcp.network, 1.0), {"coupling.a": np.array([0.15])}, SPEC)
    np.testing.assert_allclose(by_a["J_i"][0], batch[0], atol=5e-3)


def test_members_start_from_the_weights_they_are_given(hcp):
    exp = wong_wang(hcp.network, 0.15)
    start = fixed_point_weights(np.asarray(hcp.network.weights), 0.15)
    result = fic(exp, SPEC, parameter_values={"G": np.array([0.15]), "J_i": start[None]})
    assert result.values.shape == (1, 80) and result.experiment is None
    assert result.converged.all()
    assert np.abs(result.values[0] - start).max() < 5e-3  # at the answer, it stays there


def test_a_model_without_the_weight_or_the_rate_is_refused():
    d = Dynamics(state_variables={"x": {"equation": "-x"}}, parameters={"J": {"value": 1.0}})
    exp = SimulationExperiment(dynamics=d)
    with pytest.raises(SpecError, match=r"FIC: model .* has no parameter 'J_i' to tune") as err:
        fic(exp)
    assert "FIC(parameter=" in err.value.hint
    with pytest.raises(SpecError, match=r"no derived or state variable 'H_e'"):
        fic(exp, parameter="J")


def test_the_tuners_of_an_optimization_round_trip_in_yaml(hcp):
    exp = wong_wang(hcp.network, 0.3)
    exp.observations["fc"] = Observation(kind="functional_connectivity")
    exp.optimizations["g"] = Optimization(
        free_parameters={"G": FreeParameter(value=0.3, lo=0.05, hi=0.6)},
        targets={"fc": Target(observation="fc", data="hcp:group:fc")},
        tuners=[FIC(target=2.5, tolerance=0.05, duration=3000.0)],
    )
    text = exp.render("yaml")
    again = SimulationExperiment.from_yaml(text)
    assert again.render("yaml") == text
    assert again.optimizations["g"].tuners == [FIC(target=2.5, tolerance=0.05, duration=3000.0)]
    assert Optimization.model_fields["tuners"].default_factory() == []
