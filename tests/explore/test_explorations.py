"""Explorations: the notebook's sweep, shapes, reductions, errors, Dask, resumable Zarr stores."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.explore import execute
from brainspec.schema import Exploration, ExplorationAxis, Noise, Range


def mass_experiment(spring, duration=1200.0):
    exp = SimulationExperiment(dynamics=spring)
    exp.integration.duration = duration
    exp.integration.step_size = 1.0
    exp.dynamics.state_variables["x"].initial_value = -2.0
    exp.dynamics.state_variables["v"].initial_value = 0.0
    exp.explorations["mass_sweep"] = Exploration(
        name="mass_sweep",
        space=ExplorationAxis(parameter="m", explored_values=[0.5, 1.0, 2.0]),
    )
    return exp


def test_notebook_mass_sweep_equals_plain_runs(spring):
    exp = mass_experiment(spring)
    result = exp.run("numpy")
    sweep = result.explorations["mass_sweep"].data
    assert sweep.dims == ("m", "time", "variable")
    assert sweep.shape == (3, 1200, 2)
    assert result.integration.data.shape == (1200, 2)
    for m in (0.5, 1.0, 2.0):
        single = mass_experiment(spring)
        single.explorations.clear()
        single.dynamics.parameters["m"].value = m
        plain = single.run("numpy").integration.data
        np.testing.assert_allclose(sweep.sel(m=m).values, plain.values, rtol=1e-13, atol=1e-15)
    # heavier mass oscillates more slowly: fewer zero crossings
    crossings = [
        int((np.diff(np.sign(sweep.sel(m=m, variable="x").values)) != 0).sum())
        for m in (0.5, 1.0, 2.0)
    ]
    assert crossings[0] > crossings[1] > crossings[2]


def test_overlay_plot_has_a_legend_of_values(spring, tmp_path):
    fig = mass_experiment(spring).run("numpy").explorations["mass_sweep"].plot(overlay=True)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["$m$ = 0.5", "$m$ = 1", "$m$ = 2"]
    assert len(fig.axes[0].get_lines()) == 3
    fig.savefig(tmp_path / "mass_sweep.png")
    grid = mass_experiment(spring).run("numpy").explorations["mass_sweep"].plot()
    assert len(grid.axes) == 6


def test_product_grid_from_ranges(spring):
    exp = mass_experiment(spring, duration=50.0)
    exp.explorations["grid"] = Exploration(
        space=[
            ExplorationAxis(parameter="k", domain=Range(lo=1e-4, hi=3e-4, n=3)),
            ExplorationAxis(state_variable="x", domain=Range(lo=0.0, hi=1.0, step=0.5)),
        ],
    )
    data = exp.run("numpy").explorations["grid"].data
    assert data.dims == ("k", "x", "time", "variable")
    assert data.shape == (3, 3, 50, 2)
    np.testing.assert_allclose(data.coords["k"].values, [1e-4, 2e-4, 3e-4])
    # the x axis sets the initial displacement: after one step x = x0 (v0 = 0, Heun)
    first = data.isel(time=0).sel(variable="x").values
    k = data.coords["k"].values[:, None]
    x0 = data.coords["x"].values[None, :]
    np.testing.assert_allclose(first, x0 * (1 - k / 2), rtol=1e-12)


def test_zip_mode_has_one_member_dimension(spring):
    exp = mass_experiment(spring, duration=20.0)
    exp.explorations["pairs"] = Exploration(
        mode="zip",
        space=[
            ExplorationAxis(parameter="m", explored_values=[1.0, 2.0]),
            ExplorationAxis(parameter="k", explored_values=[1e-4, 4e-4]),
        ],
    )
    data = exp.run("numpy").explorations["pairs"].data
    assert data.dims == ("member", "time", "variable")
    assert data.coords["m"].values.tolist() == [1.0, 2.0]
    assert data.coords["k"].dims == ("member",)
    exp.explorations["pairs"].space[1].explored_values = [1e-4]
    with pytest.raises(SpecError, match="zip needs axes of equal length"):
        exp.run("numpy")


@pytest.mark.parametrize("backend", ["numpy", "numba", "jax", "llvm"])
@pytest.mark.parametrize("with_spectrum", [True, False])
def test_reductions_equal_reductions_of_the_trace(spring, backend, with_spectrum):
    exp = mass_experiment(spring, duration=6000.0)
    exp.integration.transient_time = 50.0
    traces = exp.run("numpy").explorations["mass_sweep"].data
    keep = ["final", "mean", "std", "min", "max", "ptp"]
    exp.explorations["mass_sweep"].keep = keep + (["dominant_frequency"] if with_spectrum else [])
    red = exp.run(backend).explorations["mass_sweep"].data
    assert red.dims == ("m", "reduction", "variable")
    for name, expected in {
        "final": traces.isel(time=-1),
        "mean": traces.mean("time"),
        "std": traces.std("time"),
        "min": traces.min("time"),
        "max": traces.max("time"),
        "ptp": traces.max("time") - traces.min("time"),
    }.items():
        np.testing.assert_allclose(
            red.sel(reduction=name).values, expected.values, rtol=1e-12, atol=1e-15
        )
    if with_spectrum:
        freq = red.sel(reduction="dominant_frequency", variable="x").values
        # the spring is in seconds: omega = sqrt(k/m) per s, f = omega / 2 pi Hz; the
        # spectrum's resolution is 1 / 5950 s
        expected = np.sqrt(1e-4 / np.array([0.5, 1.0, 2.0])) / (2 * np.pi)
        np.testing.assert_allclose(freq, expected, atol=1 / 5950)


def test_subsampled_trace(spring):
    exp = mass_experiment(spring, duration=100.0)
    full = exp.run("numpy").explorations["mass_sweep"].data
    exp.explorations["mass_sweep"].subsample = 10
    sub = exp.run("numpy").explorations["mass_sweep"].data
    assert sub.sizes["time"] == 10
    assert sub.coords["time"].values.tolist() == [10.0 * i for i in range(1, 11)]
    np.testing.assert_array_equal(sub.values, full.sel(time=sub.coords["time"]).values)


def test_unknown_names_are_refused(spring):
    exp = mass_experiment(spring)
    exp.explorations["mass_sweep"].space.parameter = "mass"
    with pytest.raises(SpecError, match=r"unknown parameter 'mass' \(did you mean 'm'"):
        exp.run("numpy")
    exp.explorations["mass_sweep"].space = ExplorationAxis(state_variable="xx", explored_values=[1])
    with pytest.raises(SpecError, match="unknown state variable 'xx'"):
        exp.run("numpy")


@pytest.mark.parametrize("keep", ["trace", ["final", "max"]])
@pytest.mark.parametrize("backend", ["numpy", "numba", "llvm"])
def test_failing_member_is_recorded_without_losing_the_others(backend, keep):
    d = Dynamics(
        name="Growth",
        state_variables={"x": {"equation": "a*x**2", "initial_value": 1.0}},
        parameters={"a": {"value": 0.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 2.0
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=[-1.0, 0.0, 2.0])
    )
    res = exp.run("numpy").explorations["a"]
    assert [f["member"] for f in res.failures] == [2]
    assert "non-finite" in res.failures[0]["reason"]
    assert np.isnan(res.data.sel(a=2.0).values).all()
    np.testing.assert_allclose(res.data.sel(a=0.0).values, 1.0)
    assert res.data.sel(a=-1.0).values[-1, 0] == pytest.approx(1 / (1 + 2.0), rel=1e-3)


def noisy_sweep(seed=5, chunk_size=None):
    d = Dynamics(
        name="OU", state_variables={"x": {"equation": "-x/tau"}}, parameters={"tau": {"value": 1.0}}
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 1.0
    exp.integration.noise = Noise(intensity=0.5, seed=seed)
    exp.explorations["tau"] = Exploration(
        space=ExplorationAxis(parameter="tau", domain=Range(lo=0.5, hi=3.0, n=6)),
        chunk_size=chunk_size,
    )
    return exp


def test_member_noise_does_not_depend_on_chunking():
    whole = noisy_sweep().run("numpy").explorations["tau"].data
    chunked = noisy_sweep(chunk_size=4).run("numpy").explorations["tau"].data
    np.testing.assert_array_equal(whole.values, chunked.values)
    other = noisy_sweep(seed=6).run("numpy").explorations["tau"].data
    assert not np.allclose(whole.values, other.values)


def test_resumed_zarr_sweep_equals_an_uninterrupted_one(tmp_path, monkeypatch):
    uninterrupted = noisy_sweep(seed=None, chunk_size=2).run("numpy", store=tmp_path / "a.zarr")
    store = tmp_path / "b.zarr"
    calls = []
    real = execute.run_chunk

    def interrupted(*args):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(args[2])
        return real(*args)

    exp = noisy_sweep(seed=3, chunk_size=2)
    monkeypatch.setattr(execute, "run_chunk", interrupted)
    with pytest.raises(KeyboardInterrupt):
        exp.run("numpy", store=store)
    monkeypatch.setattr(execute, "run_chunk", lambda *a: calls.append(a[2]) or real(*a))
    resumed = exp.run("numpy", store=store).explorations["tau"].data
    assert calls == [0, 2, 4]  # the third chunk only, on resume
    fresh = noisy_sweep(seed=3, chunk_size=2).run("numpy").explorations["tau"].data
    np.testing.assert_array_equal(resumed.values, fresh.values)
    assert uninterrupted.explorations["tau"].data.shape == fresh.shape


def test_sweep_on_a_local_dask_cluster_equals_the_local_one(caplog):
    from distributed import Client, LocalCluster

    local = noisy_sweep(chunk_size=2).run("numpy").explorations["tau"].data
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        remote = noisy_sweep(chunk_size=2).run("numpy", client=client).explorations["tau"].data
        with caplog.at_level(logging.INFO, logger="brainspec.explore.execute"):
            spread = noisy_sweep().run("numpy", client=client).explorations["tau"].data
    np.testing.assert_array_equal(remote.values, local.values)
    assert remote.dims == local.dims
    # without a chunk size the 6 members are cut so that both workers are busy: 3 chunks of 2
    # or fewer, not one chunk of all (and the members' noise does not depend on the cut)
    assert any("in 3 chunks of up to 2" in r.getMessage() for r in caplog.records)
    np.testing.assert_array_equal(spread.values, local.values)


def test_exploration_yaml_round_trips(spring):
    exp = mass_experiment(spring)
    exp.explorations["mass_sweep"].keep = ["final", "ptp"]
    exp.explorations["mass_sweep"].subsample = 2
    text = exp.render("yaml")
    assert SimulationExperiment.from_yaml(text).render("yaml") == text
    assert "keep:\n    - final\n    - ptp" in text


@pytest.mark.parametrize("backend", ["numpy", "numba", "llvm"])
def test_sweep_over_the_integration_step_shows_heuns_order(spring, backend):
    exp = mass_experiment(spring, duration=400.0)
    exp.explorations.clear()
    exp.explorations["dt"] = Exploration(
        space=[
            ExplorationAxis(parameter="m", explored_values=[1.0, 2.0]),
            ExplorationAxis(integration="step_size", explored_values=[4.0, 2.0, 1.0]),
        ],
        keep=["final"],
    )
    data = exp.run(backend).explorations["dt"].data
    assert data.dims == ("m", "step_size", "reduction", "variable")
    for m in (1.0, 2.0):
        x = data.sel(m=m, reduction="final", variable="x").values
        exact = -2.0 * np.cos(np.sqrt(1e-4 / m) * 400.0)
        errors = np.abs(x - exact)
        np.testing.assert_allclose(np.log2(errors[:-1] / errors[1:]), 2.0, atol=0.1)
        single = mass_experiment(spring, duration=400.0)
        single.explorations.clear()
        single.dynamics.parameters["m"].value = m
        single.integration.step_size = 2.0
        final = single.run(backend).integration.data.sel(variable="x").values[-1]
        assert x[1] == pytest.approx(final, rel=1e-12)


def test_step_size_sweeps_need_reductions(spring):
    exp = mass_experiment(spring)
    exp.explorations["mass_sweep"].space = ExplorationAxis(
        integration="step_size", explored_values=[1.0, 2.0]
    )
    with pytest.raises(SpecError, match="different time grids"):
        exp.run("numpy")
