"""The figure of an optimisation: its loss curve, and each target beside the best fit."""

from __future__ import annotations

import numpy as np

from brainspec.optimize.evaluate import upper_r
from brainspec.plot.observations import plot_matrix

__all__ = ["plot_optimization"]


def plot_optimization(result, *, figsize=None):
    """The loss per step of an :class:`~brainspec.results.OptimizationResult` (each
    generation's best, the best so far, every member as dots, each target's share), and for
    each target whose data is a matrix (an FC) the data beside the best parameters' observation
    (from ``result.best_result``, when it holds one). With several starts the curves are
    those of the start that won; a history without a population (a gradient fit's) draws its
    loss alone. The Figure.

    Examples
    --------
    >>> import numpy as np, xarray as xr
    >>> from brainspec.results import OptimizationResult
    >>> history = xr.Dataset({"loss": ("step", [1.0, 0.5]), "best_loss": ("step", [1.0, 0.5]),
    ...     "population_loss": (("step", "member"), [[1.0, 2.0], [0.5, 0.7]]),
    ...     "target_loss": (("step", "target"), [[1.0], [0.5]])},
    ...     coords={"step": [0, 1], "target": ["fc"], "observation": ("target", ["fc"])})
    >>> fig = plot_optimization(OptimizationResult("g", {"a": 1.0}, 0.5, history))
    >>> [ax.get_title() for ax in fig.axes]
    ['optimization g: loss']
    """
    import matplotlib.pyplot as plt

    h = result.history
    matrices = []
    best = result.best_result
    for key in h["target"].values.tolist():
        data = np.asarray(result.targets.get(key, []))
        observation = str(h["observation"].sel(target=key).values)
        fitted = None if best is None else best.observations.get(observation)
        if data.ndim == 2 and data.shape[0] == data.shape[1] > 1 and fitted is not None:
            matrices.append((key, data, fitted.data))
    columns = 1 + 2 * len(matrices)
    fig, axes = plt.subplots(
        1, columns, figsize=figsize or (4.8 * columns, 4.2), layout="constrained", squeeze=False
    )
    ax = axes[0, 0]
    steps = h["step"].values
    if "start" in h.dims:  # several starts: the curves of the one that won
        h = h.isel(start=int(np.argmin(h["best_loss"].values[-1])))
    members = h["population_loss"].values if "population_loss" in h else h["loss"].values[:, None]
    finite = np.isfinite(members)
    if "population_loss" in h:
        ax.plot(np.broadcast_to(steps[:, None], members.shape)[finite], members[finite], ".",
                color="0.7", markersize=3, label="members")  # fmt: skip
    ax.plot(steps, h["loss"].values, "-", color="C0", label="best of the step")
    ax.plot(steps, h["best_loss"].values, "--", color="k", label="best so far")
    if h.sizes["target"] > 1:
        for j, key in enumerate(h["target"].values.tolist()):
            ax.plot(steps, h["target_loss"].values[:, j], ":", label=f"target {key}")
    if np.all(members[finite] > 0):
        ax.set_yscale("log")
    ax.set_xlabel("step (generation)")
    ax.set_ylabel("loss")
    ax.set_title(f"optimization {result.name}: loss")
    ax.legend(fontsize=8)
    for i, (key, data, fitted) in enumerate(matrices):
        values = fitted.squeeze()
        labels = [str(v) for v in values["node"].values] if "node" in values.coords else None
        plot_matrix(data, axes[0, 1 + 2 * i], title=f"target {key}: data", labels=labels)
        r = upper_r(values.values, data)
        plot_matrix(values, axes[0, 2 + 2 * i], title=f"best fit (r = {r:.2f})")
    return fig
