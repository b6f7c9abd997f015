"""Figures of observations as papers show them: FC and SC matrices, FCD, BOLD, spectra.

- :func:`hemisphere_order`: the node order that puts each hemisphere's regions together (from
  TVB's ``l``/``r`` label prefixes, else the sign of the x coordinate of the centres);
- :func:`plot_matrix`: a labelled ``(node, node_)`` matrix with its colour bar, in that order;
- :func:`plot_fcd`: an FCD matrix (time in s on both axes) and the histogram of its values
  between windows that share no sample;
- :func:`plot_series`: time series (BOLD, ...) of chosen regions, labelled, with units.

Examples
--------
>>> hemisphere_order(["rA", "lA", "rB", "lB"])
[1, 3, 0, 2]
"""

from __future__ import annotations

import numpy as np

from brainspec.observe.fcd import fcd_histogram

__all__ = ["hemisphere_order", "plot_fcd", "plot_matrix", "plot_series"]

_SECONDS = {"ms": 1e-3, "s": 1.0}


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
    centres = np.asarray(matrix["window"].values, dtype=float) * _SECONDS[time_unit]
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
    seconds = np.asarray(data["time"].values, dtype=float) * _SECONDS.get(unit, 1.0)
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
