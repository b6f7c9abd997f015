"""``StateVariable.record = False``: the state is integrated (and observed) but not kept.

Every check compares with the same experiment whose states are all recorded (the reference):
the recorded states are bit for bit the reference's, the unrecorded ones are absent from the
trace, the result and its coordinates, observations that read them equal the reference's, and
the kept arrays hold only the recorded fraction of the numbers.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from brainspec import Dynamics, SimulationError, SimulationExperiment, load_result
from brainspec.engine.run import run_integration
from brainspec.schema import Coupling, Exploration, ExplorationAxis, Network, Noise
from brainspec.schema.observation import Observation

DT, DURATION = 0.01, 3.0


def model(record_v: bool = False) -> Dynamics:
    """A damped oscillator with a third, slow state; ``v`` recorded or not."""
    return Dynamics(
        name="Recorded",
        state_variables={
            "x": {"equation": "v", "initial_value": 1.0, "coupling_variable": True},
            "v": {"equation": "-k*x - 0.1*v + c", "initial_value": 0.0, "record": record_v},
            "w": {"equation": "0.5*(x - w)", "initial_value": 0.2},
        },
        parameters={"k": {"value": 2.0}},
        coupling_inputs={"c": {}},
        derived_variables={"energy": {"equation": "0.5*v**2 + 0.5*k*x**2"}},
    )


def experiment(record_v: bool = False, **integration) -> SimulationExperiment:
    exp = SimulationExperiment(dynamics=model(record_v))
    exp.integration.step_size, exp.integration.duration = DT, DURATION
    for key, value in integration.items():
        setattr(exp.integration, key, value)
    return exp


def owner(array: np.ndarray) -> np.ndarray:
    """The array that owns the memory ``array`` views."""
    while isinstance(array.base, np.ndarray):
        array = array.base
    return array


@pytest.mark.parametrize("backend", ["numpy", "numba", "llvm"])
def test_recorded_states_equal_the_full_run_bit_for_bit(backend):
    part = experiment().run(backend).integration.data
    full = experiment(record_v=True).run(backend).integration.data
    assert list(part["variable"].values) == ["x", "w"]
    assert list(full["variable"].values) == ["x", "v", "w"]
    np.testing.assert_array_equal(part.values, full.sel(variable=["x", "w"]).values)
    assert set(json.loads(part.attrs["units"])) == {"x", "w"}


def test_the_trace_holds_only_the_recorded_fraction():
    trace, plan, _ = run_integration(experiment(), "numpy")
    full, _, _ = run_integration(experiment(record_v=True), "numpy")
    assert plan.recorded == (0, 2)
    assert trace.shape == (full.shape[0], 2, 1, 1)
    assert trace.nbytes * 3 == full.nbytes * 2
    np.testing.assert_array_equal(trace, full[:, [0, 2]])
    data = experiment().run("numpy").integration.data
    assert owner(data.values).nbytes == trace.nbytes  # the labelled result is a view of it


def test_a_noisy_network_keeps_its_recorded_states(engine):
    def network_run(record_v):
        exp = experiment(record_v)
        exp.network = Network.from_matrices(
            weights=[[0.0, 0.5, 0.2], [0.3, 0.0, 0.1], [0.4, 0.6, 0.0]],
            lengths=[[0.0, 3.0, 6.0], [3.0, 0.0, 9.0], [6.0, 9.0, 0.0]],
        )
        exp.coupling = Coupling.from_db("Linear")
        exp.integration.noise = Noise(intensity=0.01, seed=4)
        return exp.run(engine.NAME).integration.data

    part, full = network_run(False), network_run(True)
    assert part.dims == ("time", "variable", "node")
    np.testing.assert_array_equal(part.values, full.sel(variable=["x", "w"]).values)


def test_a_transient_and_an_adaptive_solver_keep_the_recorded_states():
    for options in ({"transient_time": 1.0}, {"method": "dopri5"}):
        part = experiment(**options).run("numpy").integration.data
        full = experiment(record_v=True, **options).run("numpy").integration.data
        np.testing.assert_array_equal(part.values, full.sel(variable=["x", "w"]).values)


def observed(record_v: bool) -> SimulationExperiment:
    exp = experiment(record_v, duration=20.0)
    exp.observations = {
        "v_mean": Observation(kind="temporal_average", period=0.5, variables=["v"]),
        "energy": Observation(kind="subsample", period=0.25, expression="energy"),
        "raw_v": Observation(kind="raw", variables=["v"]),
    }
    return exp


def test_observations_of_an_unrecorded_state_equal_the_full_runs():
    part, full = observed(False).run("numpy"), observed(True).run("numpy")
    assert list(part.integration.data["variable"].values) == ["x", "w"]
    assert set(part.observations) == set(full.observations) == {"v_mean", "energy", "raw_v"}
    for name in part.observations:
        np.testing.assert_array_equal(part.observations[name].data.values,
                                      full.observations[name].data.values)  # fmt: skip
    assert np.ptp(part.observations["v_mean"].data.values) > 0.1  # it really reads v


def test_observations_see_every_chunk_of_a_long_run(monkeypatch):
    from brainspec.lower import plan as plan_module

    one = observed(False).run("numpy").observations
    monkeypatch.setattr(plan_module, "CHUNK_ELEMENTS", 300)  # 100 rows of 3 states a chunk
    chunked = observed(False).run("numpy").observations
    for name in one:
        np.testing.assert_allclose(
            chunked[name].data.values, one[name].data.values, rtol=0, atol=1e-15
        )


def test_an_unrecorded_state_that_diverges_is_still_an_error(monkeypatch):
    from brainspec.lower import plan as plan_module

    monkeypatch.setattr(plan_module, "CHUNK_ELEMENTS", 30)  # the divergence in a later chunk
    exp = SimulationExperiment(
        dynamics=Dynamics(state_variables={
            "x": {"equation": "-x", "initial_value": 1.0},
            "y": {"equation": "y**2", "initial_value": 1.0, "record": False},
        })
    )  # fmt: skip
    exp.integration.step_size, exp.integration.duration = 0.1, 2.0
    with pytest.raises(SimulationError, match="state variable 'y' became inf"):
        exp.run("numpy")
    trace, _, _ = run_integration(exp, "numpy", keep_nonfinite=True)
    assert trace.shape[1] == 1 and np.isfinite(trace).all()


def test_a_saved_result_keeps_only_the_recorded_states(tmp_path):
    result = experiment().run("numpy")
    back = load_result(result.save(tmp_path / "r.nc"))
    assert list(back.integration.data["variable"].values) == ["x", "w"]
    np.testing.assert_array_equal(back.integration.data.values, result.integration.data.values)


def sweep(record_v: bool, **exploration) -> SimulationExperiment:
    exp = experiment(record_v)
    exp.integration.noise = Noise(intensity=0.02, seed=9)
    exp.explorations["k"] = Exploration(
        space=ExplorationAxis(parameter="k", explored_values=[0.5, 1.0, 2.0, 3.0, 4.0]),
        **exploration,
    )
    return exp


@pytest.mark.parametrize(
    "options",
    [{}, {"chunk_size": 2}, {"subsample": 3}, {"subsample": 2, "chunk_size": 3},
     {"keep": ["mean", "ptp"], "chunk_size": 2}],
)  # fmt: skip
@pytest.mark.parametrize("backend", ["numpy", "llvm"])
def test_an_exploration_keeps_the_recorded_states(options, backend):
    part = sweep(False, **options).run(backend).explorations["k"].data
    full = sweep(True, **options).run(backend).explorations["k"].data
    assert list(part["variable"].values) == ["x", "w"]
    np.testing.assert_array_equal(part.values, full.sel(variable=["x", "w"]).values)
    if "keep" not in options:  # the kept traces: one buffer of the recorded fraction
        assert owner(part.values).nbytes * 3 == owner(full.values).nbytes * 2
        assert owner(part.values).nbytes == part.values.nbytes


def test_an_explorations_observations_read_unrecorded_states():
    def run(record_v):
        exp = sweep(record_v, chunk_size=2, keep="trace")
        exp.observations = {"v_mean": Observation(kind="temporal_average", period=0.5,
                                                  variables=["v"])}  # fmt: skip
        return exp.run("numpy").explorations["k"]

    part, full = run(False), run(True)
    assert list(part.data["variable"].values) == ["x", "w"]
    np.testing.assert_array_equal(part.observations["v_mean"].values,
                                  full.observations["v_mean"].values)  # fmt: skip
    assert np.isfinite(part.observations["v_mean"].values).all()
