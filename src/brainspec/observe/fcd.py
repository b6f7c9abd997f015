"""Functional connectivity dynamics (FCD) and power spectra of labelled time series.

:func:`fcd`: the FC of sliding windows (``window`` long, every ``step``), each window's upper
triangle a vector, and the Pearson correlation between those vectors: a ``(window, window_)``
matrix whose blocks are periods of one connectivity state (Hansen et al. 2015,
doi:10.1016/j.neuroimage.2014.11.001). :func:`fcd_values` are its values between windows that
do not overlap and :func:`fcd_histogram` their distribution, the statistic fits compare. :func:`spectrum`: Welch's power
spectral density along time (``frequency`` in Hz), with the frequency of each series' peak.

Series are :class:`xarray.DataArray` objects with ``time`` and ``node`` dims (a ``variable``
or ``batch`` dim is kept: one result each); times are in ms (or s with ``time_unit="s"``).

Examples
--------
>>> import numpy as np
>>> t = np.arange(1, 2001) * 10.0  # ms
>>> rng = np.random.default_rng(1)
>>> x = xr.DataArray(rng.standard_normal((2000, 4)), dims=("time", "node"), coords={"time": t})
>>> out = fcd(x, window=2000.0, step=1000.0)
>>> out.dims, out.sizes["window"]
(('window', 'window_'), 19)
>>> wave = xr.DataArray(np.sin(2 * np.pi * 10.0 * t / 1000)[:, None], dims=("time", "node"),
...                     coords={"time": t})
>>> spectrum(wave).coords["peak_frequency"].values.tolist()
[10.0]
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from brainspec.errors import SpecError
from brainspec.observe.fc import correlation_matrix

__all__ = ["FCD_BINS", "fcd", "fcd_histogram", "fcd_values", "spectrum"]

_PER_SECOND = {"ms": 1000.0, "s": 1.0}


def _sample_period(series: xr.DataArray, what: str) -> float:
    if "time" not in series.dims or "node" not in series.dims:
        raise SpecError(f"{what} needs time and node dims, not {series.dims}")
    times = np.asarray(series["time"].values, dtype=float)
    if times.size < 2:
        raise SpecError(f"{what} needs at least 2 samples, not {times.size}")
    steps = np.diff(times)
    if np.ptp(steps) > 1e-9 * abs(steps[0]):
        raise SpecError(f"{what} needs evenly spaced samples")
    return float(steps[0])


def _samples(length: float, period: float, what: str) -> int:
    n = round(length / period)
    if n < 1 or abs(n * period - length) > 1e-6 * period:
        raise SpecError(
            f"{what} ({length:g}) is not a whole number of samples of {period:g}",
            hint=f"use a multiple of the sampling period, e.g. {max(n, 1) * period:g}",
        )
    return n


def fcd(series: xr.DataArray, window: float, step: float) -> xr.DataArray:
    """The FCD matrix of ``series``: windows of ``window`` time units every ``step``.

    Returns a DataArray ``(..., window, window_)`` whose coordinates are the windows' centre
    times; attrs hold ``window``, ``step`` and ``overlap`` (how many steps apart two windows
    must be not to share a sample).
    """
    period = _sample_period(series, "an FCD")
    width = _samples(window, period, "the FCD window")
    stride = _samples(step, period, "the FCD step")
    other = [d for d in series.dims if d not in ("time", "node")]
    values = series.transpose(*other, "node", "time").values
    n_time = values.shape[-1]
    if width < 3 or width > n_time:
        raise SpecError(
            f"an FCD window of {width} samples does not fit a series of {n_time}",
            hint="a window of at least 3 samples and at most the series' length",
        )
    starts = np.arange(0, n_time - width + 1, stride)
    if starts.size < 2:
        raise SpecError(
            f"a series of {n_time} samples has {starts.size} FCD window of {width}",
            hint="a longer run, a shorter window or a smaller step",
        )
    windows = np.lib.stride_tricks.sliding_window_view(values, width, axis=-1)[..., starts, :]
    windows = np.moveaxis(windows, -2, -3)  # (..., n_windows, node, width)
    fcs = correlation_matrix(windows, time_axis=-1, node_axis=-2)  # (..., n_windows, n, n)
    upper = np.triu_indices(fcs.shape[-1], k=1)
    vectors = fcs[..., upper[0], upper[1]]  # (..., n_windows, pairs)
    matrix = correlation_matrix(vectors, time_axis=-1, node_axis=-2)
    times = np.asarray(series["time"].values, dtype=float)
    centres = 0.5 * (times[starts] + times[starts + width - 1])
    coords = {d: series[d].values for d in other if d in series.coords}
    coords |= {"window": centres, "window_": centres}
    attrs = {"window": float(window), "step": float(step), "overlap": -(-width // stride)}
    return xr.DataArray(matrix, dims=[*other, "window", "window_"], coords=coords, attrs=attrs)


def fcd_values(matrix: xr.DataArray) -> np.ndarray:
    """An FCD matrix's finite values between windows that share no sample
    (``attrs["overlap"]`` or more steps apart), over all its other dims, flat.

    Examples
    --------
    >>> m = xr.DataArray(np.eye(4) * 0.5 + 0.5, dims=("window", "window_"), attrs={"overlap": 2})
    >>> fcd_values(m).tolist()
    [0.5, 0.5, 0.5]
    """
    offset = int(matrix.attrs.get("overlap", 1))
    values = matrix.transpose(..., "window", "window_").values
    rows, cols = np.triu_indices(values.shape[-1], k=offset)
    picked = values[..., rows, cols].ravel()
    return picked[np.isfinite(picked)]


#: the default FCD histogram bins: 40 of width 0.05 over [-1, 1]
FCD_BINS = np.linspace(-1.0, 1.0, 41)


def fcd_histogram(matrix: xr.DataArray, bins=FCD_BINS):
    """``(counts, edges)`` of :func:`fcd_values` (default bins :data:`FCD_BINS`).

    Examples
    --------
    >>> m = xr.DataArray(np.eye(4) * 0.5 + 0.5, dims=("window", "window_"), attrs={"overlap": 2})
    >>> counts, edges = fcd_histogram(m, bins=[0.0, 0.75, 1.0])
    >>> counts.tolist()
    [3, 0]
    """
    return np.histogram(fcd_values(matrix), bins=bins)


def spectrum(
    series: xr.DataArray, segment: float | None = None, *, time_unit: str = "ms"
) -> xr.DataArray:
    """Welch's power spectral density of ``series`` along time: ``(frequency, ...)`` with
    ``frequency`` in Hz, segments of ``segment`` time units (default: a quarter of the series,
    so that about seven half-overlapping segments are averaged), Hann windows, the mean of each
    segment removed. The coordinate ``peak_frequency`` (one per series) is the frequency of
    the largest power above 0 Hz; ``global_power`` is the spectrum averaged over the nodes
    and ``global_peak_frequency`` its peak.
    """
    from scipy.signal import welch

    if time_unit not in _PER_SECOND:
        raise SpecError(f"spectra need time in ms or s, not '{time_unit}'")
    period = _sample_period(series, "a spectrum")
    n_time = series.sizes["time"]
    width = max(8, n_time // 4) if segment is None else _samples(segment, period, "segment")
    if width > n_time:
        raise SpecError(
            f"a spectrum segment of {width} samples is longer than the series ({n_time})",
            hint="a shorter segment, or a longer run",
        )
    other = [d for d in series.dims if d != "time"]
    values = series.transpose("time", *other).values
    fs = _PER_SECOND[time_unit] / period
    freqs, power = welch(values, fs=fs, nperseg=min(width, n_time), axis=0)
    peak = freqs[1:][np.argmax(power[1:], axis=0)] if freqs.size > 1 else np.full(
        power.shape[1:], np.nan
    )  # fmt: skip
    coords = {d: series[d].values for d in other if d in series.coords}
    coords["frequency"] = xr.IndexVariable("frequency", freqs, attrs={"units": "Hz"})
    coords["peak_frequency"] = (other, peak, {"units": "Hz"})
    attrs = {"segment": float(width * period), "window": "hann"}
    out = xr.DataArray(power, dims=["frequency", *other], coords=coords, attrs=attrs)
    if freqs.size > 1:  # the spectrum averaged over the nodes and its peak
        mean = out.mean("node")
        out.coords["global_power"] = mean
        out.coords["global_peak_frequency"] = mean.isel(frequency=slice(1, None)).idxmax(
            "frequency"
        )
    return out
