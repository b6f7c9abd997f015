"""The experiment's observations for every member of an exploration, streamed as it runs."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis, Noise
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation

VALUES = [0.0, 0.3, 0.6]


def observed_ring(keep=None, chunk_size=2, seed=3):
    """A noisy ring of 6 nodes with monitors, BOLD and two FCs, swept over the coupling."""
    d = Dynamics(
        name="NoisyRate",
        state_variables={
            "x": {"equation": "(-x + tanh(c + 0.5))/tau", "coupling_variable": True},
            "y": {"equation": "(x - y)/tau_y"},
        },
        parameters={"tau": {"value": 10.0}, "tau_y": {"value": 30.0}},
        coupling_inputs={"c": {}},
    )
    n = 6
    weights = np.roll(np.eye(n), 1, axis=1) + np.roll(np.eye(n), -1, axis=1)
    exp = SimulationExperiment(
        dynamics=d,
        network={"number_of_nodes": n, "weights": weights.tolist()},
        coupling="Linear",
    )
    exp.integration.step_size, exp.integration.duration = 0.5, 3000.0
    exp.integration.noise = Noise(intensity=0.05, seed=seed)
    exp.observations = {
        "sub": Observation(period=10.0, variables=["x", "y"]),
        "avg": Observation(kind="temporal_average", period=35.0),  # windows cut across chunks
        "bold": Observation(
            kind="bold",
            period=100.0,
            expression="x",
            parameters={"tau_s": Parameter(value=0.2), "warmup": Parameter(value=200.0)},
        ),
        "fc": Observation(kind="functional_connectivity"),
        "fc_raw": Observation(
            kind="functional_connectivity",
            source="sub",
            parameters={"discard": Parameter(value=500.0)},
        ),
    }
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=VALUES),
        keep=keep,
        chunk_size=chunk_size,
    )
    return exp


def alone(exp, a):
    one = exp.model_copy(deep=True)
    one.explorations = {}
    one.coupling.parameters["a"].value = a
    return one.run("numpy")


@pytest.fixture(scope="module")
def swept():
    exp = observed_ring()
    return exp, exp.run("numpy")


def test_every_members_observations_equal_its_run_alone(swept):
    exp, result = swept
    sweep = result.explorations["a"]
    assert set(sweep.observations) == set(exp.observations) and not sweep.observation_failures
    for a in VALUES:
        single = alone(exp, a).observations
        for name, array in sweep.observations.items():
            member = array.sel({"coupling.a": a})
            assert member.dims == single[name].data.dims
            np.testing.assert_allclose(member.values, single[name].data.values, rtol=1e-11)
            for dim in member.dims:
                np.testing.assert_array_equal(member[dim].values, single[name].data[dim].values)


def test_observations_have_the_axes_first_and_say_their_source(swept):
    _, result = swept
    obs = result.explorations["a"].observations
    assert obs["bold"].dims == ("coupling.a", "time", "node")
    assert obs["sub"].dims == ("coupling.a", "time", "variable", "node")
    assert obs["fc"].dims == ("coupling.a", "node", "node_")
    assert obs["fc"].attrs["source"] == "bold" and obs["fc_raw"].attrs["source"] == "sub"
    assert (
        obs["fc"].sel({"coupling.a": 0.6}).values.mean()
        > obs["fc"].sel({"coupling.a": 0.0}).values.mean()
    )  # coupling correlates the ring


def test_traces_are_kept_only_when_asked(swept):
    _, result = swept
    data = result.explorations["a"].data
    assert data.sizes["reduction"] == 0 and data.attrs["keep"] == "[]"
    kept = observed_ring(keep="trace").run("numpy").explorations["a"]
    assert kept.data.dims[:2] == ("coupling.a", "time") and set(kept.observations) == {
        "sub", "avg", "bold", "fc", "fc_raw"
    }  # fmt: skip
    plain = observed_ring()
    plain.observations = {}
    assert plain.run("numpy").explorations["a"].data.dims[:2] == ("coupling.a", "time")


def test_the_chunking_changes_no_observation(swept):
    _, result = swept
    one_chunk = observed_ring(chunk_size=3).run("numpy").explorations["a"].observations
    for name, array in result.explorations["a"].observations.items():
        np.testing.assert_array_equal(array.values, one_chunk[name].values)


def test_an_observation_that_fails_leaves_the_run_and_the_others():
    exp = observed_ring()
    exp.observations["fc_raw"].parameters["discard"].value = 5000.0  # longer than the run
    result = exp.run("numpy")
    assert "fc_raw" not in result.observations
    assert "discard" in result.observation_failures["fc_raw"]
    assert result.integration.data.sizes["time"] == 6000
    assert {"sub", "avg", "bold", "fc"} <= set(result.observations)
    sweep = result.explorations["a"]
    assert "discard" in sweep.observation_failures["fc_raw"]
    assert "fc_raw" not in sweep.observations and "fc" in sweep.observations


def test_a_member_that_diverges_has_nan_observations_and_the_others_numbers():
    d = Dynamics(
        name="Growth",
        state_variables={"x": {"equation": "r*x", "initial_value": 1.0}},
        parameters={"r": {"value": 0.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.1, 400.0
    exp.observations = {"sub": Observation(period=10.0), "bold": Observation(
        kind="bold", period=100.0, expression="0.01*x",
        parameters={"warmup": Parameter(value=0.0)})}  # fmt: skip
    exp.explorations["r"] = Exploration(
        space=ExplorationAxis(parameter="r", explored_values=[0.0, 5.0, -0.01])
    )
    sweep = exp.run("numpy").explorations["r"]
    assert [f["member"] for f in sweep.failures] == [1]
    for name in ("sub", "bold"):
        values = sweep.observations[name].values
        assert np.isnan(values[1]).all() and np.isfinite(values[[0, 2]]).all()


def test_a_store_keeps_the_observations_and_a_resumed_sweep_reads_them(
    swept, tmp_path, monkeypatch
):
    from brainspec.explore import execute

    _, local = swept
    store = tmp_path / "s.zarr"
    calls = []
    real = execute.run_chunk

    def interrupted(*args):
        if calls:
            raise KeyboardInterrupt  # the second chunk never runs
        calls.append(args[2])
        return real(*args)

    monkeypatch.setattr(execute, "run_chunk", interrupted)
    with pytest.raises(KeyboardInterrupt):
        observed_ring().run("numpy", store=store)
    monkeypatch.setattr(execute, "run_chunk", lambda *a: calls.append(a[2]) or real(*a))
    resumed = observed_ring().run("numpy", store=store).explorations["a"]
    assert calls == [0, 2]  # the first chunk came from the store
    for name, array in local.explorations["a"].observations.items():
        xr.testing.assert_equal(array, resumed.observations[name])  # values, dims and coords
    exp = observed_ring()
    exp.observations["fc_raw"].parameters["discard"].value = 5000.0
    broken = exp.run("numpy", store=tmp_path / "b.zarr").explorations["a"]
    assert "members 0:2" in broken.observation_failures["fc_raw"]


def test_observations_come_back_from_a_dask_cluster(swept):
    from distributed import Client, LocalCluster

    _, local = swept
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        remote = observed_ring().run("numpy", client=client).explorations["a"].observations
    for name, array in local.explorations["a"].observations.items():
        np.testing.assert_array_equal(array.values, remote[name].values)
