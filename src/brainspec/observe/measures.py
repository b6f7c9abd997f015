"""Summary measures that resting-state studies report: FC-SC correlation, metastability.

- :func:`upper_triangle`: the values above the diagonal of ``(node, node_)`` matrices;
- :func:`fc_sc_correlation`: Pearson correlation between the upper triangles of FC and of the
  structural weights (Honey et al. 2009, doi:10.1073/pnas.0811168106);
- :func:`metastability`: the standard deviation over time of the Kuramoto order parameter of
  the band-passed signals' phases (Shanahan 2010, doi:10.1063/1.3305451; Deco et al. 2017,
  doi:10.1038/s41598-017-03073-5: 0.01-0.1 Hz for BOLD).

Each takes labelled DataArrays and keeps their other dims (an exploration's axes, a batch).

Examples
--------
>>> import numpy as np, xarray as xr
>>> w = np.array([[0, 1, 2], [1, 0, 3], [2, 3, 0.0]])
>>> fc = xr.DataArray(0.1 * w + np.eye(3), dims=("node", "node_"))
>>> round(float(fc_sc_correlation(fc, w)), 12)
1.0
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from brainspec.errors import SpecError

__all__ = ["fc_sc_correlation", "metastability", "upper_triangle"]


def upper_triangle(matrix: xr.DataArray) -> xr.DataArray:
    """The values above the diagonal of ``matrix`` ``(..., node, node_, ...)`` on a ``pair``
    dim (row-major order)."""
    n = matrix.sizes["node"]
    rows, cols = np.triu_indices(n, k=1)
    picked = matrix.isel(
        node=xr.DataArray(rows, dims="pair"), node_=xr.DataArray(cols, dims="pair")
    )
    return picked.drop_vars(["node", "node_"], errors="ignore")


def fc_sc_correlation(fc: xr.DataArray, weights, *, log: bool = False) -> xr.DataArray:
    """The Pearson correlation between the upper triangles of ``fc`` ``(..., node, node_)``
    and of the structural ``weights`` ``(node, node)``; ``log`` correlates with
    ``log(weights)`` over the pairs that are connected."""
    w = np.asarray(weights, dtype=float)
    n = fc.sizes["node"]
    if w.shape != (n, n):
        raise SpecError(f"weights of shape {w.shape} for an FC of {n} nodes")
    rows, cols = np.triu_indices(n, k=1)
    structural = w[rows, cols]
    pairs = upper_triangle(fc)
    if log:
        connected = structural > 0
        pairs = pairs.isel(pair=np.flatnonzero(connected))
        structural = np.log(structural[connected])
    s = xr.DataArray(structural - structural.mean(), dims="pair")
    f = pairs - pairs.mean("pair")
    return (f * s).sum("pair") / np.sqrt((f**2).sum("pair") * (s**2).sum("pair"))


def metastability(
    signal: xr.DataArray, band: tuple[float, float] = (0.01, 0.1), *, time_unit: str = "ms"
) -> xr.DataArray:
    """The std over time of the Kuramoto order parameter ``R(t) = |mean_n exp(i phi_n(t))|``
    of ``signal`` ``(time, node, ...)``, its phases ``phi`` those of the analytic signal
    (Hilbert) after a zero-phase 2nd-order Butterworth band-pass ``band`` (Hz); a tenth of
    the samples at each end is dropped (the filter's edges)."""
    from scipy.signal import butter, filtfilt, hilbert

    per_second = {"ms": 1000.0, "s": 1.0}.get(time_unit)
    if per_second is None:
        raise SpecError(f"metastability needs time in ms or s, not '{time_unit}'")
    times = np.asarray(signal["time"].values, dtype=float)
    if times.size < 20:
        raise SpecError(f"metastability needs at least 20 samples, not {times.size}")
    fs = per_second / (times[1] - times[0])
    low, high = band
    if not 0 < low < high < fs / 2:
        raise SpecError(
            f"the band {band} Hz must lie between 0 and the Nyquist frequency {fs / 2:g} Hz"
        )
    other = [d for d in signal.dims if d not in ("time", "node")]
    values = signal.transpose("time", "node", *other).values
    b, a = butter(2, [low / (fs / 2), high / (fs / 2)], btype="band")
    filtered = filtfilt(b, a, values - values.mean(axis=0), axis=0)
    phases = np.angle(hilbert(filtered, axis=0))
    edge = times.size // 10
    order = np.abs(np.exp(1j * phases[edge : times.size - edge]).mean(axis=1))
    coords = {d: signal[d].values for d in other if d in signal.coords}
    return xr.DataArray(order.std(axis=0), dims=other, coords=coords, attrs={"band_hz": band})
