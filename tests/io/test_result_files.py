"""Whole results in files: every observation, exploration and continuation comes back, and the
experiment inside runs again to the same numbers (the noise seed the run drew is saved)."""

from __future__ import annotations

import shutil

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from brainspec import Dynamics, SimulationExperiment, SpecError, load_result
from brainspec.analysis.continuation import ContinuationResult, SpecialPoint
from brainspec.archive import decode, encode
from brainspec.results import EXPERIMENT_HASH, spec_hash
from brainspec.schema import Continuation, Exploration, ExplorationAxis, Noise, Range
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation

SUFFIXES = [".nc", ".zarr"]
#: the member that diverges overflows in its spectrum before it is found out
pytestmark = pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
HOPF = {"x": "mu*x - y - x*(x**2 + y**2)", "y": "x + mu*y - y*(x**2 + y**2)"}


def noisy_ring() -> SimulationExperiment:
    """Three noisy nodes (no seed) with every kind of observation, one that cannot be computed,
    and three explorations: observations only (``keep: []``), traces of a zip, and one whose
    second member diverges (``g = 5``)."""
    d = Dynamics(
        name="NoisyRate",
        state_variables={
            "x": {"equation": "(-x + tanh(c + 0.5))/tau + g*x", "coupling_variable": True},
            "y": {"equation": "(x - y)/tau_y"},
        },
        parameters={"tau": {"value": 10.0}, "tau_y": {"value": 30.0}, "g": {"value": 0.0}},
        coupling_inputs={"c": {}},
    )
    weights = np.roll(np.eye(3), 1, axis=1) + np.roll(np.eye(3), -1, axis=1)
    exp = SimulationExperiment(
        dynamics=d, network={"number_of_nodes": 3, "weights": weights.tolist()}, coupling="Linear"
    )
    exp.integration.step_size, exp.integration.duration = 0.5, 400.0
    exp.integration.noise = Noise(intensity=0.05)
    window = {"window": Parameter(value=100.0), "step": Parameter(value=50.0)}
    exp.observations = {
        "sub": Observation(period=5.0, variables=["x", "y"]),
        "bold": Observation(kind="bold", period=20.0, expression="x",
                            parameters={"warmup": Parameter(value=0.0)}),
        "fc": Observation(kind="functional_connectivity"),
        "fc/sub": Observation(kind="functional_connectivity", source="sub"),
        "fcd": Observation(kind="fcd", source="sub", parameters=window),
        "psd": Observation(kind="spectrum", source="sub",
                           parameters={"segment": Parameter(value=100.0)}),
        "late": Observation(kind="functional_connectivity", source="sub",
                            parameters={"discard": Parameter(value=5000.0)}),
    }  # fmt: skip
    axis = ExplorationAxis(parameter="coupling.a", explored_values=[0.0, 0.3])
    exp.explorations = {
        "a": Exploration(space=axis),
        "zipped": Exploration(
            space=[axis, ExplorationAxis(parameter="tau", explored_values=[10.0, 12.0])],
            mode="zip", keep="trace", subsample=4,
        ),
        "g": Exploration(space=ExplorationAxis(parameter="g", explored_values=[0.0, 5.0])),
    }  # fmt: skip
    return exp


def hopf() -> SimulationExperiment:
    """A Hopf normal form: an equilibrium branch (complex eigenvalues), a family of cycles
    (complex multipliers) and a Hopf point; and the codimension-2 curve of a cusp."""
    d = Dynamics(
        name="Hopf",
        state_variables={k: {"equation": v} for k, v in HOPF.items()},
        parameters={"mu": {"value": -0.5}},
    )
    cycles = Continuation(free_parameters={"mu": Range(lo=-0.5, hi=0.5)}, ds_max=0.1,
                          cycles=True, initial_state={"x": 0.1, "y": 0.0})  # fmt: skip
    exp = SimulationExperiment(dynamics=d, continuations={"mu": cycles})
    exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    return exp


def cusp() -> SimulationExperiment:
    d = Dynamics(
        name="Cusp",
        state_variables={"x": {"equation": "a + b*x - x**3", "initial_value": 1.0}},
        parameters={"a": {"value": 0.0}, "b": {"value": 1.0}},
    )
    spec = Continuation(
        free_parameters={"a": Range(lo=-1, hi=1), "b": Range(lo=-0.5, hi=1.5)},
        ds=0.02, ds_max=0.05, codim2=True, initial_state={"x": 1.0},
    )  # fmt: skip
    exp = SimulationExperiment(dynamics=d, continuations={"a": spec})
    exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    return exp


@pytest.fixture(scope="module")
def ring():
    exp = noisy_ring()
    return exp, exp.run("numpy")


@pytest.fixture(scope="module", params=SUFFIXES)
def ring_file(ring, request, tmp_path_factory):
    """The noisy ring's result saved once per format."""
    return ring[1].save(tmp_path_factory.mktemp("ring") / f"ring{request.param}")


@pytest.fixture(scope="module")
def continued():
    return [hopf().run("numpy"), cusp().run("numpy")]


def small():
    """A result with one observation (one group): quick to write."""
    exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
    exp.integration.step_size, exp.integration.duration = 0.5, 20.0
    exp.observations = {"sub": Observation(period=2.0)}
    return exp.run("numpy")


def assert_same_array(back: xr.DataArray, original: xr.DataArray) -> None:
    """Equal values, coordinates, attributes, name and dtypes."""
    xr.testing.assert_identical(back, original)
    assert back.name == original.name
    for name, variable in original.coords.items():
        assert back[name].dtype == variable.dtype, name
    assert back.dtype == original.dtype


def assert_same_sweep(back, original) -> None:
    assert back.name == original.name and back.failures == original.failures
    assert back.observation_failures == original.observation_failures
    assert_same_array(back.data, original.data)
    assert list(back.observations) == list(original.observations)
    for name, array in original.observations.items():
        assert_same_array(back.observations[name], array)


def test_every_part_of_a_result_comes_back(ring, ring_file):
    _, result = ring
    back = load_result(ring_file)
    assert_same_array(back.integration.data, result.integration.data)
    assert list(back.observations) == list(result.observations)
    for name, obs in result.observations.items():
        assert back.observations[name].name == name and back.observations[name].kind == obs.kind
        assert_same_array(back.observations[name].data, obs.data)
    assert "late" not in back.observations and "discard" in back.observation_failures["late"]
    assert back.observation_failures == result.observation_failures
    assert list(back.explorations) == ["a", "zipped", "g"]
    for name, sweep in result.explorations.items():
        assert_same_sweep(back.explorations[name], sweep)
    assert back.explorations["a"].data.sizes["reduction"] == 0  # keep: [] kept nothing else
    assert back.explorations["zipped"].data.dims[:2] == ("member", "time")
    [failure] = back.explorations["g"].failures
    assert failure["member"] == 1 and np.isnan(back.explorations["g"].observations["bold"][1]).all()


def test_the_seed_the_run_drew_is_saved_and_runs_again_to_the_same_numbers(ring, ring_file):
    exp, result = ring
    back = load_result(ring_file)
    seed = result.integration.data.attrs["seed"]
    assert seed >= 0 and exp.integration.noise.seed is None  # the experiment itself is unchanged
    assert back.experiment.integration.noise.seed == seed
    groups = xr.open_groups(ring_file, engine="zarr" if ring_file.suffix == ".zarr" else None)
    assert groups["/"].attrs[EXPERIMENT_HASH] == spec_hash(back.experiment)
    for ds in groups.values():
        ds.close()
    again = back.experiment.run("numpy")
    np.testing.assert_array_equal(again.integration.data.values, result.integration.data.values)
    assert set(again.observations) == set(result.observations)
    for name, obs in result.observations.items():
        xr.testing.assert_equal(again.observations[name].data, obs.data)
    assert again.observation_failures == result.observation_failures
    for name, sweep in result.explorations.items():
        rerun = again.explorations[name]
        xr.testing.assert_equal(rerun.data, sweep.data)
        assert rerun.failures == sweep.failures
        for obs, array in sweep.observations.items():
            xr.testing.assert_equal(rerun.observations[obs], array)


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_continuations_come_back_with_their_special_points(continued, tmp_path, suffix):
    for k, result in enumerate(continued):
        back = load_result(result.save(tmp_path / f"c{k}{suffix}"))
        for name, res in result.continuations.items():
            got = back.continuations[name]
            assert isinstance(got, ContinuationResult) and got.dynamics is back.experiment.dynamics
            assert (got.name, got.parameters) == (res.name, res.parameters)
            assert len(got.branches) == len(res.branches) and len(got.curves) == len(res.curves)
            for a, b in zip(got.branches + got.curves, res.branches + res.curves, strict=True):
                xr.testing.assert_identical(a, b)
                assert all(a[v].dtype == b[v].dtype for v in b.variables)
            assert repr(got.special_points) == repr(res.special_points)
            for a, b in zip(got.special_points, res.special_points, strict=True):
                assert_same_point(a, b)
            again = back.experiment.run("numpy").continuations[name]
            for a, b in zip(again.branches + again.curves, res.branches + res.curves, strict=True):
                xr.testing.assert_identical(a, b)
        if k == 0:
            equilibria, cycles = back.continuations["mu"].branches
            assert equilibria.eigenvalues.dtype == cycles.multipliers.dtype == complex
            assert np.abs(equilibria.eigenvalues.imag).max() > 0.9
            assert [p.kind for p in back.continuations["mu"].special_points] == ["hopf"]
        else:
            [curve] = back.continuations["a"].curves
            assert curve.attrs["parameters"] == ["a", "b"] and curve.attrs["kind"] == "fold_curve"
            assert [p.on for p in back.continuations["a"].special("cusp")] == ["fold_curve"]


def assert_same_point(a: SpecialPoint, b: SpecialPoint) -> None:
    for field in ("kind", "parameters", "branch", "index", "frequency", "period", "on"):
        assert getattr(a, field) == getattr(b, field), field
    assert a.state.keys() == b.state.keys()
    for name, value in b.state.items():
        np.testing.assert_array_equal(a.state[name], value)
    for field in ("eigenvalues", "multipliers"):
        expected = getattr(b, field)
        if expected is None:
            assert getattr(a, field) is None
        else:
            assert getattr(a, field).dtype == expected.dtype
            np.testing.assert_array_equal(getattr(a, field), expected)


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_special_points_of_cycles_and_networks(continued, tmp_path, suffix):
    """States over nodes (arrays), complex multipliers, a period, NaN: as they were."""
    result = continued[0]
    point = SpecialPoint(
        "period_doubling", {"mu": 0.25}, {"x": np.array([0.1, np.nan]), "y": np.zeros(2)},
        branch=1, index=4, period=6.25, on="cycle",
        multipliers=np.array([1.0 + 0j, -1.0 + 1e-9j, 0.3 - 0.2j]),
    )  # fmt: skip
    original = result.continuations["mu"]
    result.continuations["pd"] = ContinuationResult(
        "pd", ("mu",), original.branches, [point], dynamics=original.dynamics
    )
    try:
        back = load_result(result.save(tmp_path / f"pd{suffix}")).continuations["pd"]
    finally:
        del result.continuations["pd"]
    [got] = back.special_points
    assert_same_point(got, point)
    assert got.eigenvalues is None and got.label == "PD"


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_what_netcdf_cannot_hold_is_encoded_and_restored(tmp_path, suffix):
    index = pd.Index([(1, "a"), (2, "b")], tupleize_cols=False, name="pair")
    ds = xr.Dataset(
        {
            "z": (("pair", "k"), np.array([[1 + 2j, np.nan], [3j, -1.0]])),
            "label": ("k", np.array(["", "H"], dtype=object)),
            "fixed": ("k", np.array(["ab", "c"])),
            "none": ("empty", np.array([], dtype=object)),
            "mixed": ("k", np.array([None, 1.5], dtype=object)),
        },
        coords={"pair": index, "k": [0.5, np.nan], "w": ("k", [1j, 2.0]),
                "empty": np.array([], dtype=object)},
        attrs={"on": True, "n": None, "nested": {"a": [1, 2]}, "nan": np.nan, "big": 2**64,
               "text": "é", "seed": 2**62, "dt": 0.1},
    )  # fmt: skip
    ds["z"].attrs = {"units": {"z": "m"}}
    path = tmp_path / f"codec{suffix}"
    if suffix == ".zarr":
        encode(ds).to_zarr(path, zarr_format=2)
        opened = xr.open_zarr(path)
    else:
        encode(ds).to_netcdf(path)
        opened = xr.open_dataset(path)
    with opened:
        back = decode(opened.load())
    xr.testing.assert_identical(back, ds)
    assert list(back.data_vars) == list(ds.data_vars)
    for name, variable in ds.variables.items():
        assert back[name].dtype == variable.dtype, name
    assert back.indexes["pair"].tolist() == [(1, "a"), (2, "b")]
    assert back.attrs["on"] is True and back.attrs["n"] is None and np.isnan(back.attrs["nan"])
    assert type(back.attrs["seed"]) is int and back.attrs["big"] == 2**64


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_saving_again_replaces_the_file(tmp_path, suffix):
    path = small().save(tmp_path / f"r{suffix}")
    assert list(load_result(path).observations) == ["sub"]
    plain = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
    plain.integration.step_size, plain.integration.duration = 0.5, 2.0
    back = load_result(plain.run("numpy").save(path))
    assert back.observations == {} and back.explorations == {} and back.continuations == {}
    assert back.integration.data.shape == (4, 1) and back.observation_failures == {}


def test_a_file_of_an_earlier_version_loads(tmp_path):
    """The integration alone, with no codec: as ``ExperimentResult.save`` wrote it before."""
    exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
    exp.integration.step_size, exp.integration.duration = 0.5, 2.0
    data = exp.run("numpy").integration.data
    ds = data.to_dataset(name="integration")
    ds.attrs = {"experiment_yaml": exp.render("yaml"), "brainspec_version": "0.0.9"}
    ds.to_netcdf(tmp_path / "old.nc")
    back = load_result(tmp_path / "old.nc")
    np.testing.assert_array_equal(back.integration.data.values, data.values)
    assert back.integration.data.attrs == data.attrs and back.observations == {}


def test_a_group_the_file_lists_but_lacks_is_refused(tmp_path):
    path = small().save(tmp_path / "r.nc")
    xr.Dataset(attrs={"names": '["sub", "gone"]'}).to_netcdf(path, mode="a", group="observations")
    with pytest.raises(SpecError, match=r"cannot read the result file .*r\.nc: KeyError"):
        load_result(path)


def test_a_zarr_store_missing_chunks_of_a_group_is_refused(tmp_path):
    path = small().save(tmp_path / "r.zarr")
    damaged = tmp_path / "holes.zarr"
    shutil.copytree(path, damaged)
    for chunk in (damaged / "observations" / "sub" / "data").iterdir():
        if not chunk.name.startswith("."):
            chunk.unlink()
    with pytest.raises(SpecError, match=r"lacks 1 of the 1 chunks of 'observations/sub/data'"):
        load_result(damaged)
