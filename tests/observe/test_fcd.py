"""FCD, spectra and Fisher's z against processes whose answer is known."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from brainspec import Dynamics, SimulationExperiment
from brainspec.errors import SpecError
from brainspec.observe import observe
from brainspec.observe.fcd import fcd, fcd_histogram, spectrum
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation

PERIOD = 10.0  # ms between samples


def series(values):
    times = (np.arange(values.shape[0]) + 1) * PERIOD
    return xr.DataArray(values, dims=("time", "node"), coords={"time": times}, name="x")


def non_overlapping(matrix):
    rows, cols = np.triu_indices(matrix.sizes["window"], k=matrix.attrs["overlap"])
    return matrix.values[rows, cols]


def test_the_fcd_of_a_stationary_process_without_structure_is_flat():
    x = np.random.default_rng(0).standard_normal((4000, 20))
    matrix = fcd(series(x), window=1000.0, step=500.0)
    assert matrix.attrs["overlap"] == 2
    np.testing.assert_allclose(np.diag(matrix.values), 1.0)
    values = non_overlapping(matrix)
    assert abs(values.mean()) < 0.02 and values.std() < 0.12  # 1/sqrt(190 pairs) = 0.07


def test_a_process_that_switches_between_two_states_gives_two_blocks():
    rng = np.random.default_rng(1)
    n, half = 12, 3000
    x = rng.standard_normal((2 * half, n))
    shared = rng.standard_normal((2 * half, 1))
    x[:half, : n // 2] += 1.5 * shared[:half]  # state A: the first six nodes move together
    x[half:, n // 2 :] += 1.5 * shared[half:]  # state B: the last six
    matrix = fcd(series(x), window=1000.0, step=1000.0)
    centres = matrix["window"].values
    in_a, in_b = centres < half * PERIOD, centres > half * PERIOD
    a_a = matrix.values[np.ix_(in_a, in_a)][~np.eye(in_a.sum(), dtype=bool)]
    a_b = matrix.values[np.ix_(in_a, in_b)]
    assert a_a.mean() > 0.8 and abs(a_b.mean()) < 0.3
    counts, _ = fcd_histogram(matrix, bins=[-1.0, 0.5, 1.0])
    assert counts.sum() == len(non_overlapping(matrix)) and counts[1] > 0 and counts[0] > 0


def test_welch_finds_the_frequency_of_a_sine_in_noise():
    t = (np.arange(20_000) + 1) * 1.0  # ms
    rng = np.random.default_rng(2)
    x = np.stack([np.sin(2 * np.pi * f * t / 1000.0) for f in (6.0, 11.0, 40.0)], axis=1)
    x += 0.5 * rng.standard_normal(x.shape)
    data = xr.DataArray(x, dims=("time", "node"), coords={"time": t})
    psd = spectrum(data, segment=2000.0)
    assert psd["frequency"].attrs["units"] == "Hz" and psd["frequency"].values[1] == 0.5
    np.testing.assert_allclose(psd.coords["peak_frequency"].values, [6.0, 11.0, 40.0])
    np.testing.assert_allclose(psd.coords["global_power"].values, psd.values.mean(axis=1))
    assert float(psd.coords["global_peak_frequency"]) in (6.0, 11.0, 40.0)
    total = np.trapezoid(psd.values, psd["frequency"].values, axis=0)
    np.testing.assert_allclose(total, x.var(axis=0), rtol=0.05)  # Parseval: the variance


def experiment(n_nodes=4):
    exp = SimulationExperiment(
        dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}),
        network={"number_of_nodes": n_nodes},
    )
    return exp


def test_the_kinds_read_their_source_and_name_it():
    t = (np.arange(20_000) + 1) * 1.0
    rng = np.random.default_rng(3)
    x = np.sin(2 * np.pi * 8.0 * t / 1000.0)[:, None] + 0.3 * rng.standard_normal((t.size, 4))
    exp = experiment()
    exp.observations = {
        "sub": Observation(period=5.0),
        "psd": Observation(kind="spectrum", source="sub", parameters={
            "segment": Parameter(value=2000.0), "discard": Parameter(value=1000.0)}),
        "psd_raw": Observation(kind="spectrum"),
        "dyn": Observation(kind="fcd", source="sub", parameters={
            "window": Parameter(value=2000.0), "step": Parameter(value=1000.0)}),
        "z": Observation(kind="functional_connectivity", source="sub",
                         parameters={"fisher_z": Parameter(value=1.0)}),
        "r": Observation(kind="functional_connectivity", source="sub"),
    }  # fmt: skip
    out = observe(exp, x[:, None, :], t, dt=1.0)
    assert (
        out["psd"].data.dims == ("frequency", "node") and out["psd"].data.attrs["source"] == "sub"
    )
    np.testing.assert_allclose(out["psd"].data.coords["peak_frequency"].values, 8.0)
    assert out["psd_raw"].data.attrs["source"] == "raw"
    assert out["dyn"].data.dims == ("window", "window_") and out["dyn"].data.sizes["window"] == 19
    z, r = out["z"].data.values, out["r"].data.values
    off = ~np.eye(4, dtype=bool)
    np.testing.assert_allclose(z[off], np.arctanh(r[off]))
    assert np.isnan(np.diag(z)).all()


def test_mistakes_name_the_observation_and_the_fix():
    t = (np.arange(1000) + 1) * 1.0
    exp = experiment()
    exp.observations = {
        "sub": Observation(period=5.0),
        "dyn": Observation(kind="fcd", source="sub", parameters={"width": Parameter(value=1.0)}),
    }
    with pytest.raises(SpecError, match=r"unknown parameter 'width'") as err:
        observe(exp, np.ones((1000, 1, 4)), t, 1.0)
    assert "window, step" in str(err.value)
    exp.observations["dyn"].parameters = {"window": Parameter(value=60000.0)}
    with pytest.raises(SpecError, match="observation 'dyn': an FCD window of 12000 samples"):
        observe(exp, np.ones((1000, 1, 4)), t, 1.0)
