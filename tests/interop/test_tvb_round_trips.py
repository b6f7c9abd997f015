"""``to_tvb`` and the round trip ``from_tvb(to_tvb(x))``, and what TVB cannot represent."""

from __future__ import annotations

import math

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.schema import Coupling, Network, Noise, Observation, Stimulus

from . import _tvb

pytest.importorskip("tvb.simulator.simulator", reason="tvb-library is not installed")


def _experiment():
    """JansenRit on a directed 4-node network with delays, every part away from its default."""
    rng = np.random.default_rng(4)
    n = 4
    d = Dynamics.from_db("JansenRit")
    d.parameters["mu"].value = 0.12
    d.parameters["a"].value = [0.1, 0.1, 0.11, 0.09]  # per node
    d.state_variables["y0"].initial_value = [0.1, 0.2, 0.0, 0.05]
    d.state_variables["y1"].initial_value = 12.0
    exp = SimulationExperiment(dynamics=d)
    exp.network = Network.from_matrices(
        rng.uniform(0, 1, (n, n)) * (1 - np.eye(n)),
        rng.uniform(5, 25, (n, n)) * (1 - np.eye(n)),
        labels=["a", "b", "c", "d"],
        centres=rng.uniform(-50, 50, (n, 3)),
        conduction_speed=5.0,
    )
    exp.coupling = Coupling.from_db("SigmoidalJansenRit", {"a": 0.8})
    exp.integration.step_size, exp.integration.duration = 0.1, 300.0
    exp.observations = {
        "avg": Observation(kind="temporal_average", period=2.0, variables=["y1", "y2"]),
        "sub": Observation(kind="subsample", period=1.0),
        "raw_y0": Observation(kind="raw", variables=["y0"]),
    }
    return exp


def test_an_experiment_to_tvb_runs_to_the_same_numbers(monkeypatch):
    _tvb.double_history(monkeypatch)
    exp = _experiment()
    sim = exp.to_tvb()
    assert type(sim.integrator).__name__ == "HeunDeterministic" and sim.simulation_length == 300.0
    assert sim.connectivity.speed.tolist() == [5.0] and sim.connectivity.idelays.max() > 20
    assert sim.model.a.ravel().tolist() == [0.1, 0.1, 0.11, 0.09]
    (t_raw, raw), (t_avg, avg), (_, sub), (_, raw_y0) = _tvb.run(sim, configure=False)
    ours = exp.run("numpy")
    voi = list(sim.model.variables_of_interest)
    # TVB's clock set back to 0 (a given history counts as steps taken): the same times
    np.testing.assert_allclose(ours.integration.data.time.values, t_raw, rtol=1e-12)
    theirs = raw[:, :, :, 0]
    np.testing.assert_allclose(
        ours.integration.data.sel(variable=voi).values, theirs,
        rtol=1e-12, atol=1e-12 * np.abs(theirs).max(),
    )  # fmt: skip
    mine = ours.observations["avg"].data
    np.testing.assert_allclose(mine["time"].values, t_avg, rtol=1e-12)
    np.testing.assert_allclose(mine.values, avg[:, :, :, 0], rtol=1e-12, atol=1e-12 * 30)
    assert sub.shape[0] == ours.observations["sub"].data.sizes["time"] == 300
    np.testing.assert_allclose(ours.observations["raw_y0"].data.values, raw_y0[:, 0, :, 0],
                               rtol=1e-12, atol=1e-12)  # fmt: skip


def _without_names(exp):
    """The data of an experiment without what TVB does not hold: observation names (TVB's
    monitors have none) and the network's ``source``."""
    data = exp.to_data()
    observations = list(data.get("observations", {}).values())
    for o in observations:
        o.pop("name")
    data["observations"] = sorted(observations, key=str)
    data["network"].pop("source", None)
    return data


def test_an_experiment_round_trips_through_tvb():
    exp = _experiment()
    again = SimulationExperiment.from_tvb(exp.to_tvb())
    assert _without_names(again) == _without_names(exp)
    assert again.network.source == "converted from a TVB Connectivity"


def test_noise_and_random_initial_conditions_round_trip():
    exp = SimulationExperiment(dynamics="ReducedWongWang", network={"number_of_nodes": 3})
    exp.integration.method = "Euler"
    exp.integration.noise = Noise(nsig={"S": [1e-4, 2e-4, 3e-4]}, seed=9)
    exp.integration.step_size, exp.integration.duration = 0.5, 100.0
    exp.integration.initial_conditions = "random"
    exp.coupling = Coupling.from_db("Linear", {"a": 0.1, "b": 0.0})
    sim = exp.to_tvb()
    assert type(sim.integrator).__name__ == "EulerStochastic"
    assert sim.integrator.noise.noise_seed == 9
    again = SimulationExperiment.from_tvb(sim)
    assert again.integration.noise.nsig == [1e-4, 2e-4, 3e-4]  # S is the only state
    assert again.integration.noise.intensity == exp.integration.noise.intensity["S"]
    assert again.integration.initial_conditions == "random"
    again.integration.noise, exp.integration.noise = None, None
    again.network, exp.network = Network(), Network()  # TVB's connectivity has matrices
    assert _without_names(again) == _without_names(exp)


@pytest.mark.parametrize(
    "name", ["JansenRit", "ReducedWongWang", "Generic2dOscillator", "Kuramoto", "SupHopf",
             "WilsonCowan", "Epileptor", "ZerlautAdaptationFirstOrder", "ReducedSetHindmarshRose"],
)  # fmt: skip
def test_models_round_trip(name):
    from tvb.simulator import models

    d = Dynamics.from_db(name)
    first = next(
        p for p in d.parameters if np.asarray(getattr(getattr(models, name)(), p, 1)).dtype == float
    )
    d.parameters[first].value = d.parameters[first].value * 0.9 + 0.01
    model = d.to_tvb()
    assert isinstance(model, getattr(models, name))
    again = Dynamics.from_tvb(model)
    assert again.parameters[first].value == d.parameters[first].value
    # the run-relevant parts agree; domains take TVB's state_variable_range
    for part in ("parameters", "state_variables", "derived_variables", "coupling_inputs"):
        ours = {k: v.to_data() for k, v in getattr(d, part).items()}
        theirs = {k: v.to_data() for k, v in getattr(again, part).items()}
        for entry in (*ours.values(), *theirs.values()):
            entry.pop("domain", None)
        assert theirs == ours, part
    for s, sv in again.state_variables.items():
        assert [sv.domain.lo, sv.domain.hi] == model.state_variable_range[s].tolist()


def test_zerlaut_array_parameters_convert_both_ways():
    from tvb.simulator import models

    model = models.ZerlautAdaptationFirstOrder(P_e=np.linspace(-0.05, 0.01, 10))
    d = Dynamics.from_tvb(model)
    assert [d.parameters[f"P_e{i}"].value for i in range(10)] == model.P_e.tolist()
    assert d.to_tvb().P_e.tolist() == model.P_e.tolist()


@pytest.mark.parametrize("name", Coupling.list_db())
def test_couplings_round_trip(name):
    c = Coupling.from_db(name)
    for p in c.parameters.values():
        p.value = p.value * 0.5 + 0.25
    back = Coupling.from_tvb(c.to_tvb(number_of_nodes=4), 1)
    if name == "Kuramoto":  # TVB 2.x divides by the number of coupling variables, not N
        assert back.post_expression == "a*gx"
        assert back.parameters["a"].value == pytest.approx(c.parameters["a"].value / 4)
        assert Coupling.from_tvb(back.to_tvb()).parameters["a"].value == back.parameters["a"].value
        return
    assert back.to_data() == c.to_data()


def test_networks_round_trip():
    net = _experiment().network
    again = Network.from_tvb(net.to_tvb())
    assert again.weights == net.weights and again.lengths == net.lengths
    assert again.centres == net.centres and again.labels == net.labels
    assert again.conduction_speed == net.conduction_speed


# -- what does not convert --------------------------------------------------------------------
def test_a_tvb_model_class_of_ones_own_is_refused():
    from tvb.simulator import models

    class MyOscillator(models.Generic2dOscillator):
        pass

    with pytest.raises(SpecError, match="TVB model class 'MyOscillator' has no equivalent"):
        Dynamics.from_tvb(MyOscillator())


def test_expressions_among_tvbs_default_variables_of_interest_are_left_to_observations():
    from tvb.simulator import models

    d = Dynamics.from_tvb(models.Epileptor())  # TVB's default: ['x2 - x1', 'z']
    assert [s for s, sv in d.state_variables.items() if sv.variable_of_interest] == ["z"]
    d = Dynamics.from_tvb(models.JansenRit(variables_of_interest=["y1", "y2"]))
    assert [s for s, sv in d.state_variables.items() if sv.variable_of_interest] == ["y1", "y2"]
    with pytest.raises(SpecError, match="parameter 'N_tot' = 100.5, but TVB's is of type int64"):
        bad = Dynamics.from_db("ZerlautAdaptationFirstOrder")
        bad.parameters["N_tot"].value = 100.5
        bad.to_tvb()


@pytest.mark.parametrize(
    ("monitor", "message"),
    [
        ("SpatialAverage", "TVB monitor SpatialAverage has no brainspec observation"),
        ("GlobalAverage", "TVB monitor GlobalAverage has no brainspec observation"),
        ("EEG", "give brainspec its lead field"),
    ],
)
def test_monitors_without_an_observation_are_refused(monitor, message):
    from tvb.simulator import coupling, integrators, models, monitors

    m = getattr(monitors, monitor)
    sim = _tvb.simulator(
        models.Generic2dOscillator(), _tvb.connectivity(np.zeros((2, 2))), coupling.Linear(),
        integrators.HeunDeterministic(dt=0.1), 10.0, monitors=[monitors.Raw(), m()],
    )  # fmt: skip
    with pytest.raises(SpecError, match=message):
        SimulationExperiment.from_tvb(sim)


def test_tvb_parts_without_an_equivalent_are_refused():
    from tvb.simulator import coupling, integrators, models, noise

    conn = _tvb.connectivity(np.zeros((2, 2)))
    model = models.Generic2dOscillator()

    def sim(integrator=None, coupling_=None, initial=None):
        return _tvb.simulator(
            model, conn, coupling_ or coupling.Linear(),
            integrator or integrators.HeunDeterministic(dt=0.1), 10.0, initial,
        )  # fmt: skip

    with pytest.raises(SpecError, match="TVB noise Multiplicative does not convert"):
        SimulationExperiment.from_tvb(
            sim(integrators.HeunStochastic(dt=0.1, noise=noise.Multiplicative()))
        )
    with pytest.raises(SpecError, match="TVB integrator Dopri5 has no equivalent"):
        SimulationExperiment.from_tvb(sim(integrators.Dopri5(dt=0.1)))
    with pytest.raises(SpecError, match="PreSigmoidal with dynamic=True"):
        SimulationExperiment.from_tvb(sim(coupling_=coupling.PreSigmoidal()))
    varying = np.random.default_rng(0).uniform(-1, 1, (3, 2, 2, 1))
    with pytest.raises(SpecError, match="initial_conditions vary in time"):
        SimulationExperiment.from_tvb(sim(initial=varying))


def test_what_tvb_cannot_represent_is_refused():
    with pytest.raises(SpecError, match="model 'Decay' has no TVB class"):
        Dynamics(name="Decay", state_variables={"x": {"equation": "-x"}}).to_tvb()
    edited = Dynamics.from_db("Generic2dOscillator")
    edited.state_variables["V"].equation.rhs += " + 0.1"
    with pytest.raises(SpecError, match="its equations differ from the database model"):
        edited.to_tvb()
    with pytest.raises(SpecError, match="post_expression 'a\\*gx\\*\\*2' is not TVB's"):
        Coupling(name="Linear", post_expression="a*gx**2",
                 parameters={"a": {"value": 1.0}, "b": {"value": 0.0}}).to_tvb()  # fmt: skip
    with pytest.raises(SpecError, match="coupling 'Mine' has no TVB class"):
        Coupling(name="Mine").to_tvb()
    bounded = Dynamics.from_db("ReducedWongWang")
    bounded.state_variables["S"].boundaries = {"lo": 0.0, "hi": 0.5}
    with pytest.raises(SpecError, match="fixes state_variable_boundaries"):
        bounded.to_tvb()

    exp = _experiment()
    exp.integration.transient_time = 10.0
    with pytest.raises(SpecError, match="TVB's Simulator has no transient"):
        exp.to_tvb()
    exp = _experiment()
    exp.observations["fc"] = Observation(kind="functional_connectivity")
    with pytest.raises(SpecError, match=r"observation 'fc' \(functional_connectivity\): TVB has"):
        exp.to_tvb()
    exp = _experiment()
    exp.stimuli = {"pulse": Stimulus(target="c_glob", expression="1.0")}
    with pytest.raises(SpecError, match="experiment with stimuli"):
        exp.to_tvb()
    exp = _experiment()
    exp.integration.method = "dopri5"
    with pytest.raises(SpecError, match="'dopri5' has no TVB integrator"):
        exp.to_tvb()
    exp = _experiment()
    exp.integration.noise = Noise(intensity=0.1, expression="y0")
    with pytest.raises(SpecError, match="multiplicative noise"):
        exp.to_tvb()
    assert not math.isnan(exp.network.conduction_speed)
