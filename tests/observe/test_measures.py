"""FC-SC correlation and metastability against their definitions."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from brainspec.errors import SpecError
from brainspec.observe.measures import fc_sc_correlation, metastability, upper_triangle


def test_fc_sc_correlation_is_pearson_over_the_upper_triangles_per_member():
    rng = np.random.default_rng(0)
    w = rng.random((8, 8))
    w = w + w.T
    fcs = np.stack([np.corrcoef(rng.standard_normal((8, 50))) for _ in range(3)])
    fc = xr.DataArray(fcs, dims=("G", "node", "node_"), coords={"G": [0.1, 0.2, 0.3]})
    got = fc_sc_correlation(fc, w)
    rows, cols = np.triu_indices(8, k=1)
    expected = [np.corrcoef(f[rows, cols], w[rows, cols])[0, 1] for f in fcs]
    np.testing.assert_allclose(got.values, expected, rtol=1e-12)
    assert got.dims == ("G",)
    w[0, 1] = w[1, 0] = 0.0  # an unconnected pair drops out of the log correlation
    keep = w[rows, cols] > 0
    logged = fc_sc_correlation(fc, w, log=True)
    expected = [np.corrcoef(f[rows, cols][keep], np.log(w[rows, cols][keep]))[0, 1] for f in fcs]
    np.testing.assert_allclose(logged.values, expected, rtol=1e-12)
    assert upper_triangle(fc).sizes["pair"] == 28
    with pytest.raises(SpecError, match="weights of shape"):
        fc_sc_correlation(fc, w[:4, :4])


def oscillators(phases):
    """BOLD-band oscillations at 0.05 Hz (samples every 500 ms) with the given phase drifts."""
    t = np.arange(phases.shape[0]) * 500.0
    signal = np.cos(2 * np.pi * 0.05 * t[:, None] / 1000.0 + phases)
    return xr.DataArray(signal, dims=("time", "node"), coords={"time": t})


def test_locked_oscillators_have_no_metastability_and_switching_ones_much():
    n_time, n = 4000, 10
    locked = oscillators(np.zeros((n_time, n)))
    assert float(metastability(locked)) < 1e-3
    rng = np.random.default_rng(1)
    spread = rng.uniform(-np.pi, np.pi, n)
    switching = np.where((np.arange(n_time) // 400 % 2 == 0)[:, None], 0.0, spread[None, :])
    smooth = np.apply_along_axis(lambda p: np.convolve(p, np.ones(40) / 40, "same"), 0, switching)
    assert float(metastability(oscillators(smooth))) > 0.2
    with pytest.raises(SpecError, match="Nyquist"):
        metastability(locked, band=(0.01, 5.0))
