"""Functional connectivity: the Pearson correlation across nodes of a time series.

:func:`correlation_matrix` works on numpy arrays; :func:`functional_connectivity` takes a labelled
:class:`xarray.DataArray` (dims including ``time`` and ``node``) or an array
``(time, node)``, ``(time, variable, node)`` or ``(time, variable, node, batch)``, and returns a
DataArray with the input's dims, ``time`` removed and ``node_`` (the second node axis, same
labels) inserted right after ``node``: ``(node, node_)``, ``(variable, node, node_)``, ...
There is one matrix per variable and batch member. A node whose series is constant has no
correlation (NaN in its row and column).

Examples
--------
>>> import numpy as np
>>> x = np.random.default_rng(0).standard_normal((200, 3))
>>> fc = functional_connectivity(x, labels=["a", "b", "c"])
>>> fc.dims, fc.coords["node_"].values.tolist()
(('node', 'node_'), ['a', 'b', 'c'])
>>> bool(np.allclose(fc.values, np.corrcoef(x.T)))
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from brainspec.errors import SpecError

__all__ = ["correlation_matrix", "functional_connectivity"]


def correlation_matrix(x: np.ndarray, *, time_axis: int = 0, node_axis: int = -1) -> np.ndarray:
    """Pearson correlations between the nodes of ``x``: shape ``(*other axes, node, node)``.

    A node that does not vary (its fluctuations below 1e-10 of its magnitude: rounding) has no
    correlation with anything: its row and column are NaN, never the correlation of rounding
    errors.

    Examples
    --------
    >>> x = np.array([[0.0, 1.0, 2.0], [1.0, 0.0, 4.0]]).T      # (time 3, node 2)
    >>> correlation_matrix(x).round(3).tolist()
    [[1.0, 0.721], [0.721, 1.0]]
    >>> flat = np.stack([np.arange(4.0), np.full(4, 0.3) + [0, 1e-17, 0, 0]], axis=1)
    >>> correlation_matrix(flat).tolist()
    [[1.0, nan], [nan, nan]]
    """
    x = np.asarray(x, dtype=float)
    if x.ndim < 2:
        raise SpecError("functional connectivity needs a (time, node) series")
    time_axis %= x.ndim
    node_axis %= x.ndim
    if time_axis == node_axis:
        raise SpecError("the time and node axes must differ")
    x = np.moveaxis(x, (node_axis, time_axis), (-2, -1))
    if x.shape[-1] < 2:
        raise SpecError(f"functional connectivity needs at least 2 samples, not {x.shape[-1]}")
    xc = x - x.mean(axis=-1, keepdims=True)
    norm = np.sqrt(np.einsum("...it,...it->...i", xc, xc))
    scale = np.sqrt(x.shape[-1]) * np.abs(x).max(axis=-1)
    norm = np.where(norm > 1e-10 * scale, norm, np.nan)  # a constant node: no correlation
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = xc / norm[..., None]
        r = np.einsum("...it,...jt->...ij", unit, unit)
    return np.clip(r, -1.0, 1.0)


def functional_connectivity(
    series,
    times: np.ndarray | None = None,
    *,
    discard: float = 0.0,
    labels: Sequence[str] | None = None,
) -> xr.DataArray:
    """The correlation matrix across nodes of ``series`` (see the module docstring).

    Parameters
    ----------
    series
        A DataArray with ``time`` and ``node`` dims, or an array with time first and nodes on
        axis 1 (2-D) or 2 (3-D, 4-D: ``(time, variable, node, batch)``).
    times
        The sample times of an array (default: a DataArray's ``time`` coordinate, else
        ``0, 1, ...``).
    discard
        Drop the samples in the first ``discard`` time units of the series
        (``t < t_first + discard``), e.g. the BOLD transient.
    labels
        Node labels (default: a DataArray's ``node`` coordinate, else ``0, 1, ...``).

    Returns
    -------
    xarray.DataArray
        Dims as the input without ``time``, with ``node_`` after ``node``.

    Examples
    --------
    >>> same = np.tile(np.sin(np.arange(50.0))[:, None], (1, 4))
    >>> bool(np.allclose(functional_connectivity(same).values, 1.0))
    True
    >>> functional_connectivity(same, np.arange(50.0), discard=10.0).attrs["n_samples"]
    40
    """
    if isinstance(series, xr.DataArray):
        if "time" not in series.dims or "node" not in series.dims:
            raise SpecError(f"functional connectivity needs time and node dims, not {series.dims}")
        dims = list(series.dims)
        values = series.values
        if times is None and "time" in series.coords:
            times = series.coords["time"].values
        if labels is None and "node" in series.coords:
            labels = [str(v) for v in series.coords["node"].values]
        coords = {
            d: series.coords[d].values
            for d in dims
            if d not in ("time", "node") and d in series.coords
        }
    else:
        values = np.asarray(series, dtype=float)
        if values.ndim == 2:
            dims = ["time", "node"]
        elif values.ndim in (3, 4):
            dims = ["time", "variable", "node", "batch"][: values.ndim]
        else:
            raise SpecError(f"functional connectivity needs 2 to 4 axes, not {values.ndim}")
        coords = {}
    n_time = values.shape[dims.index("time")]
    times = np.arange(n_time, dtype=float) if times is None else np.asarray(times, dtype=float)
    if times.shape != (n_time,):
        raise SpecError(f"the series has {n_time} samples but {times.size} times")
    if discard < 0:
        raise SpecError(f"discard must not be negative ({discard})")
    keep = times >= times[0] + discard if n_time else np.zeros(0, dtype=bool)
    if discard and keep.sum() < 2:
        span = f"{times[-1] - times[0]:g}" if n_time else "0"
        raise SpecError(
            f"functional connectivity: discarding {discard:g} leaves {int(keep.sum())} of "
            f"{n_time} samples (the series spans {span})",
            hint="a shorter discard, or a longer run",
        )
    values = np.compress(keep, values, axis=dims.index("time"))
    r = correlation_matrix(values, time_axis=dims.index("time"), node_axis=dims.index("node"))
    n_nodes = r.shape[-1]
    labels = [str(i) for i in range(n_nodes)] if labels is None else [str(v) for v in labels]
    if len(labels) != n_nodes:
        raise SpecError(f"{len(labels)} labels for {n_nodes} nodes")
    rest = [d for d in dims if d not in ("time", "node")]
    out = xr.DataArray(
        r,
        dims=[*rest, "node", "node_"],
        coords={**coords, "node": labels, "node_": labels},
        attrs={"n_samples": int(keep.sum()), "discard": float(discard)},
    )
    order = []
    for d in dims:
        if d == "time":
            continue
        order.append(d)
        if d == "node":
            order.append("node_")
    return out.transpose(*order)
