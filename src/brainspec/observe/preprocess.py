"""Empirical-style preprocessing of BOLD, applied alike to simulated and to measured series.

:func:`preprocess` runs, in this order, the steps a resting-state pipeline applies before FC:
linear detrending, a zero-phase Butterworth band-pass (0.01-0.1 Hz by default), global-signal
regression (the mean over nodes regressed out of every node) and z-scoring, each optional. It
takes a labelled :class:`xarray.DataArray` with ``time`` and ``node`` dims (a ``batch``, an
exploration's axes and so on are kept) or an array ``(time, node)`` with its sampling period,
so a subject's measured BOLD and a simulated one go through the same function. The
observation kind ``preprocessed`` (:class:`brainspec.observe.kinds.Preprocessed`) applies it
to another observation, so FC can be computed of the preprocessed signal.

Examples
--------
>>> import numpy as np, xarray as xr
>>> t = np.arange(300) * 2000.0  # ms, TR = 2 s
>>> drift = np.linspace(0, 5, 300)[:, None] + np.sin(2 * np.pi * 0.05 * t / 1000)[:, None]
>>> bold = xr.DataArray(drift * [1.0, 2.0], dims=("time", "node"), coords={"time": t})
>>> clean = preprocess(bold)
>>> bool(abs(float(clean.mean())) < 1e-12), np.round(clean.std("time").values, 6).tolist()
(True, [1.0, 1.0])
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from brainspec.errors import SpecError

__all__ = ["BAND", "preprocess"]

#: the default band-pass (Hz): the resting-state band of most FC studies
BAND = (0.01, 0.1)

_PER_SECOND = {"ms": 1000.0, "s": 1.0}


def preprocess(
    series,
    *,
    period: float | None = None,
    detrend: bool = True,
    band: tuple[float, float] | None = BAND,
    global_signal: bool = False,
    zscore: bool = True,
    time_unit: str = "ms",
    order: int = 2,
):
    """``series`` detrended, band-passed to ``band`` (Hz; ``None``: not filtered), with the
    global signal regressed out when ``global_signal``, z-scored; the same type back.

    ``period`` is the sampling period of an array (default: from a DataArray's ``time``
    coordinate), in ``time_unit``. The filter is ``order``-th order Butterworth run forwards
    and backwards (no phase shift).
    """
    from scipy.signal import butter, filtfilt
    from scipy.signal import detrend as linear_detrend

    if time_unit not in _PER_SECOND:
        raise SpecError(f"preprocessing needs time in ms or s, not '{time_unit}'")
    labelled = isinstance(series, xr.DataArray)
    if labelled:
        if "time" not in series.dims or "node" not in series.dims:
            raise SpecError(f"preprocessing needs time and node dims, not {series.dims}")
        other = [d for d in series.dims if d not in ("time", "node")]
        array = series.transpose("time", "node", *other)
        values = array.values.astype(float)
        if period is None:
            times = np.asarray(series["time"].values, dtype=float)
            if times.size < 2:
                raise SpecError("preprocessing needs at least 2 samples")
            period = float(times[1] - times[0])
    else:
        values = np.asarray(series, dtype=float)
        if values.ndim < 2:
            raise SpecError("preprocessing needs a (time, node) series")
        if period is None and band is not None:
            raise SpecError("give the sampling period of an array (period=...)")
    n = values.shape[0]
    if detrend:
        values = linear_detrend(values, axis=0, type="linear")
    if band is not None:
        fs = _PER_SECOND[time_unit] / period
        low, high = band
        if not 0 < low < high < fs / 2:
            raise SpecError(
                f"the band {band} Hz must lie between 0 and the Nyquist frequency {fs / 2:g} Hz "
                f"(TR {period:g} {time_unit})"
            )
        b, a = butter(order, [low / (fs / 2), high / (fs / 2)], btype="band")
        if n <= 3 * max(len(a), len(b)):
            raise SpecError(f"{n} samples are too few to band-pass; a longer run")
        values = filtfilt(b, a, values, axis=0)
    if global_signal:
        g = values.mean(axis=1, keepdims=True)
        g = g - g.mean(axis=0, keepdims=True)
        centred = values - values.mean(axis=0, keepdims=True)
        beta = (g * centred).sum(axis=0, keepdims=True) / (g * g).sum(axis=0, keepdims=True)
        values = values - beta * g
    if zscore:
        spread = values.std(axis=0, keepdims=True)
        values = (values - values.mean(axis=0, keepdims=True)) / np.where(spread > 0, spread, 1.0)
    if not labelled:
        return values
    steps = {"detrend": int(detrend), "band_hz": list(band) if band else "none",
             "global_signal": int(global_signal), "zscore": int(zscore)}  # fmt: skip
    out = array.copy(data=values)
    out.attrs = {**series.attrs, "preprocessed": str(steps)}
    return out.transpose(*series.dims)
