"""Empirical-style preprocessing: each step against what it must remove or keep."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from brainspec import Dynamics, SimulationExperiment
from brainspec.errors import SpecError
from brainspec.observe import observe
from brainspec.observe.preprocess import preprocess
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation

TR = 2000.0  # ms
T = np.arange(600) * TR


def bold(values):
    return xr.DataArray(values, dims=("time", "node"), coords={"time": T}, name="bold")


def sine(hz, phase=0.0):
    return np.sin(2 * np.pi * hz * T / 1000.0 + phase)


def test_the_band_pass_keeps_the_resting_band_and_removes_drift_and_fast_parts():
    inside = sine(0.05)
    x = inside + 0.8 * sine(0.2) + 0.02 * np.arange(T.size) + 2.0 * sine(0.002)
    clean = preprocess(bold(np.stack([x, 2 * x + 1], axis=1)), zscore=False)
    for node in range(2):
        r = np.corrcoef(clean.values[50:-50, node], inside[50:-50])[0, 1]
        assert r > 0.99
    z = preprocess(bold(np.stack([x, 2 * x + 1], axis=1)))
    np.testing.assert_allclose(z.mean("time"), 0.0, atol=1e-12)
    np.testing.assert_allclose(z.std("time"), 1.0, rtol=1e-12)
    np.testing.assert_allclose(z.values[:, 0], z.values[:, 1], atol=1e-9)  # same up to scale


def test_global_signal_regression_removes_the_shared_part():
    rng = np.random.default_rng(0)
    shared = rng.standard_normal((T.size, 1))
    x = rng.standard_normal((T.size, 8)) + 1.5 * shared
    before = np.corrcoef(x.T)[~np.eye(8, dtype=bool)].mean()
    opts = {"detrend": False, "band": None, "global_signal": True}
    cleaned = preprocess(bold(x), zscore=False, **opts).values
    g = x.mean(axis=1) - x.mean()
    assert np.abs((cleaned - cleaned.mean(axis=0)).T @ g).max() < 1e-9  # orthogonal to it
    assert np.abs(cleaned.mean(axis=1) - cleaned.mean()).max() < 1e-12  # a flat mean
    after = np.corrcoef(preprocess(bold(x), **opts).values.T)[~np.eye(8, dtype=bool)].mean()
    assert before > 0.6 and abs(after) < 0.2


def test_arrays_and_labelled_series_are_treated_alike():
    x = np.random.default_rng(1).standard_normal((T.size, 3)).cumsum(axis=0)
    labelled = preprocess(bold(x), global_signal=True)
    plain = preprocess(x, period=TR, global_signal=True)
    np.testing.assert_array_equal(labelled.values, plain)
    assert "band_hz" in labelled.attrs["preprocessed"]
    with pytest.raises(SpecError, match="period"):
        preprocess(x)
    with pytest.raises(SpecError, match="Nyquist"):
        preprocess(bold(x), band=(0.01, 0.3))


def experiment():
    exp = SimulationExperiment(
        dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}),
        network={"number_of_nodes": 4},
    )
    return exp


def test_fc_of_the_preprocessed_signal_and_the_order_of_derived_observations():
    rng = np.random.default_rng(2)
    x = rng.standard_normal((T.size, 4)) + 3 * rng.standard_normal((T.size, 1))
    exp = experiment()
    exp.observations = {
        "fc_clean": Observation(kind="functional_connectivity", source="clean"),
        "clean": Observation(kind="preprocessed", source="sub",
                             parameters={"global_signal": Parameter(value=1.0)}),
        "sub": Observation(period=TR),
    }  # fmt: skip
    out = observe(exp, x[:, None, :], T + TR, dt=TR)
    expected = preprocess(out["sub"].data, global_signal=True)
    np.testing.assert_allclose(out["clean"].data.values, expected.values)
    assert out["fc_clean"].data.attrs["source"] == "clean"
    np.testing.assert_allclose(out["fc_clean"].data.values, np.corrcoef(expected.values.T))
    exp.observations["clean"].source = "fc_clean"
    with pytest.raises(SpecError, match="source 'fc_clean' is itself derived"):
        observe(exp, x[:, None, :], T + TR, dt=TR)
    exp.observations = {
        "a": Observation(kind="preprocessed", source="b"),
        "b": Observation(kind="preprocessed", source="a"),
    }
    with pytest.raises(SpecError, match="in a circle"):
        observe(exp, x[:, None, :], T + TR, dt=TR)
