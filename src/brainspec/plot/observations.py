"""Figures of observations as papers show them: FC and SC matrices, FCD, BOLD, spectra.

- :func:`hemisphere_order`: the node order that puts each hemisphere's regions together (from
  TVB's ``l``/``r`` label prefixes, else the sign of the x coordinate of the centres);
- :func:`plot_matrix`: a labelled ``(node, node_)`` matrix with its colour bar, in that order;
- :func:`plot_fcd`: an FCD matrix (time in s on both axes) and the histogram of its values
  between windows that share no sample;
- :func:`plot_series`: time series (BOLD, ...) of chosen regions, labelled, with units;
- :func:`plot_spectrum`: power spectral densities in Hz on a log scale, with their peaks;
- :func:`plot_observation`: what ``ObservationResult.plot`` draws, chosen by the data's dims.

Examples
--------
>>> hemisphere_order(["rA", "lA", "rB", "lB"])
[1, 3, 0, 2]
"""

from __future__ import annotations

import numpy as np

from brainspec.errors import SpecError
from brainspec.observe.fcd import fcd_histogram
from brainspec.symbolic.run_time import RunTime

__all__ = [
    "hemisphere_order",
    "plot_fcd",
    "plot_matrix",
    "plot_observation",
    "plot_series",
    "plot_spectrum",
]


def hemisphere_order(labels, centres=None) -> list[int]:
    """Node indices with the left hemisphere first, then the right, each in its own order."""
    labels = [str(label) for label in labels]
    if labels and all(label[:1].lower() in "lr" and len(label) > 1 for label in labels):
        side = [0 if label[0].lower() == "l" else 1 for label in labels]
    elif centres is not None and len(centres) == len(labels):
        side = [0 if float(c[0]) < 0 else 1 for c in centres]
    else:
        return list(range(len(labels)))
    return sorted(range(len(labels)), key=lambda i: (side[i], i))


def plot_matrix(matrix, ax=None, *, title=None, label="correlation", centres=None, **imshow):
    """Draw ``matrix`` (a DataArray ``(node, node_)`` or an array with ``labels=``) ordered by
    hemisphere; the Axes. Labels are shown when there are at most 90 nodes."""
    import matplotlib.pyplot as plt

    labels = imshow.pop("labels", None)
    if hasattr(matrix, "dims"):
        labels = [str(v) for v in matrix["node"].values] if labels is None else labels
        values = matrix.transpose("node", "node_").values
    else:
        values = np.asarray(matrix, dtype=float)
        labels = [str(i) for i in range(len(values))] if labels is None else list(labels)
    order = hemisphere_order(labels, centres)
    values = values[np.ix_(order, order)]
    if ax is None:
        _, ax = plt.subplots(figsize=(6.0, 5.2), layout="constrained")
    options = {"vmin": -1.0, "vmax": 1.0, "cmap": "RdBu_r"} | imshow
    image = ax.imshow(values, interpolation="nearest", **options)
    ax.figure.colorbar(image, ax=ax, label=label, shrink=0.85)
    if len(labels) <= 90:
        names = [labels[i] for i in order]
        ax.set_xticks(range(len(names)), names, rotation=90, fontsize=4.5)
        ax.set_yticks(range(len(names)), names, fontsize=4.5)
    if title:
        ax.set_title(title)
    return ax


def plot_fcd(matrix, axes=None, *, time_unit="ms", title=None):
    """Draw an FCD matrix ``(window, window_)`` and the histogram of its values between
    windows that share no sample; the two Axes."""
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10.0, 4.2), layout="constrained",
                               gridspec_kw={"width_ratios": [1.2, 1.0]})  # fmt: skip
    left, right = axes
    centres = np.asarray(matrix["window"].values, dtype=float) * RunTime(time_unit).in_seconds()
    extent = [centres[0], centres[-1], centres[-1], centres[0]]
    image = left.imshow(matrix.transpose("window", "window_").values, extent=extent,
                        vmin=-1.0, vmax=1.0, cmap="RdBu_r")  # fmt: skip
    left.figure.colorbar(image, ax=left, label="FC correlation between windows", shrink=0.85)
    left.set_xlabel("window centre [s]")
    left.set_ylabel("window centre [s]")
    counts, edges = fcd_histogram(matrix)
    right.bar(edges[:-1], counts / max(counts.sum(), 1), width=np.diff(edges), align="edge",
              color="0.35")  # fmt: skip
    right.set_xlabel("FCD value (windows that share no sample)")
    right.set_ylabel("fraction")
    if title:
        left.set_title(title)
    return left, right


def plot_series(data, nodes=None, ax=None, *, ylabel=None, time_unit=None):
    """Draw the time series ``data`` ``(time, node)`` of ``nodes`` (labels or indices;
    default the first six), time in seconds; the Axes."""
    import matplotlib.pyplot as plt

    labels = [str(v) for v in data["node"].values]
    picked = list(range(min(6, len(labels)))) if nodes is None else [
        labels.index(n) if isinstance(n, str) else int(n) for n in nodes
    ]  # fmt: skip
    unit = time_unit or data["time"].attrs.get("units", "ms")
    seconds = np.asarray(data["time"].values, dtype=float) * RunTime(unit).in_seconds()
    if ax is None:
        _, ax = plt.subplots(figsize=(8.0, 3.6), layout="constrained")
    values = data.transpose("time", "node").values
    for i in picked:
        ax.plot(seconds, values[:, i], lw=1.0, label=labels[i])
    ax.set_xlabel("time [s]")
    units = data.attrs.get("units")
    default = f"{data.name or 'signal'}" + (f" [{units}]" if units else "")
    ax.set_ylabel(ylabel or default)
    ax.legend(fontsize="small", ncol=min(3, len(picked)), loc="upper right")
    return ax


def plot_spectrum(data, ax=None, *, nodes=None):
    """Draw the power spectral densities ``data`` ``(frequency, node)`` of ``nodes`` (default
    the first six) on a log scale, each peak marked; the Axes."""
    import matplotlib.pyplot as plt

    labels = [str(v) for v in data["node"].values]
    picked = range(min(6, len(labels))) if nodes is None else nodes
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.8), layout="constrained")
    freqs = data["frequency"].values
    values = data.transpose("frequency", "node").values
    for i in picked:
        (line,) = ax.semilogy(freqs[1:], values[1:, i], lw=1.0, label=labels[i])
        if "peak_frequency" in data.coords:
            peak = float(data.coords["peak_frequency"].values[i])
            ax.axvline(peak, color=line.get_color(), lw=0.6, ls=":")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("power spectral density")
    ax.legend(fontsize="small", ncol=min(3, len(picked)), loc="upper right")
    return ax


def plot_observation(result, ax=None, **kwargs):
    """The figure of an :class:`~brainspec.observe.observe.ObservationResult`, by its dims: a
    matrix ``(node, node_)`` (FC), an FCD ``(window, window_)``, a spectrum ``(frequency,
    node)`` or a time series (one line per node, a panel per variable). Other dims (a batch,
    a variable of an FC) are shown at their first value. The Figure."""
    import matplotlib.pyplot as plt

    data = result.data
    shown = {"node", "node_", "window", "window_", "frequency", "time", "variable"}
    extra = [
        d for d in data.dims if d not in shown or ("time" not in data.dims and d == "variable")
    ]
    if extra:
        data = data.isel({d: 0 for d in extra})
    if "node_" in data.dims:
        return plot_matrix(data, ax, title=result.name, **kwargs).figure
    if "window" in data.dims:
        if ax is not None:
            raise SpecError(
                f"observation '{result.name}': an FCD is drawn on two axes, its matrix and its "
                "histogram",
                hint="call .plot() without ax, or plot_fcd(data, axes=(left, right))",
            )
        unit = data["window"].attrs.get("units", "ms")
        return plot_fcd(data, time_unit=unit, title=result.name)[0].figure
    if "frequency" in data.dims:
        axis = plot_spectrum(data, ax)
        axis.set_title(result.name)
        return axis.figure
    panels = list(data.coords["variable"].values) if "variable" in data.dims else [None]
    if ax is None:
        _, grid = plt.subplots(
            len(panels), 1, sharex=True, squeeze=False, layout="constrained",
            figsize=(6.4, 1.9 * len(panels) + 0.8),
        )  # fmt: skip
        axes = list(grid[:, 0])
    else:
        axes = [ax] * len(panels)
    units = data.attrs.get("units")
    for axis, name in zip(axes, panels, strict=True):
        series = data if name is None else data.sel(variable=name)
        values = series.transpose("time", ...).values.reshape(series.sizes["time"], -1)
        lines = axis.plot(data.coords["time"].values, values, **({"lw": 1.2} | kwargs))
        if "node" in series.dims and len(lines) == series.sizes["node"] <= 10:
            for line, label in zip(lines, series.coords["node"].values, strict=True):
                line.set_label(str(label))
            axis.legend(fontsize="small", loc="upper right")
        label = str(name) if name is not None else data.attrs.get("label", result.name)
        axis.set_ylabel(f"{label} [{units}]" if units else label)
    unit = data.coords["time"].attrs.get("units", "")
    axes[-1].set_xlabel(f"time [{unit}]" if unit else "time")
    axes[0].set_title(result.name)
    return axes[0].figure
