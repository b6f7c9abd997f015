"""Figures of exploration results: overlays, grids of members, and heatmaps of reductions.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Exploration, ExplorationAxis
>>> d = Dynamics(state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
...              parameters={"a": {"value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 2.0
>>> exp.explorations["decay"] = Exploration(
...     space=ExplorationAxis(parameter="a", explored_values=[0.5, 1.0, 2.0]))
>>> fig = exp.run("numpy").explorations["decay"].plot(overlay=True)
>>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
['$a$ = 0.5', '$a$ = 1', '$a$ = 2']
"""

from __future__ import annotations

import itertools

import numpy as np

from brainspec.plot.timeseries import axis_label

__all__ = ["member_label", "plot_exploration"]


def _axis_dims(data) -> list[str]:
    return [d for d in data.dims if d not in ("time", "reduction", "variable", "node")]


def member_label(data, index: dict) -> str:
    """``$m$ = 0.5, $k$ = 1`` for the member at ``index`` (zip: its axis values)."""
    from brainspec.render.latex import symbol_latex

    if "member" in index:
        names = [c for c in data.coords if c != "member" and data.coords[c].dims == ("member",)]
        pairs = [(n, data.coords[n].values[index["member"]]) for n in names]
    else:
        pairs = [(d, data.coords[d].values[i]) for d, i in index.items()]
    return ", ".join(f"${symbol_latex(str(n))}$ = {float(v):g}" for n, v in pairs)


def _members(data):
    dims = _axis_dims(data)
    for combo in itertools.product(*(range(data.sizes[d]) for d in dims)):
        yield dict(zip(dims, combo, strict=True))


def plot_exploration(result, *, overlay: bool = False, variable=None, cmap="viridis", **kw):
    """Draw an exploration (see the module docstring); returns the Figure."""
    import matplotlib.pyplot as plt

    data = result.data
    variables = [variable] if variable else list(data.coords["variable"].values)
    units = result.units
    if "reduction" in data.dims:
        return _plot_reductions(result, variables, cmap, **kw)
    members = list(_members(data))
    colours = plt.get_cmap(cmap)(np.linspace(0.1, 0.9, max(1, len(members))))
    time = data.coords["time"].values
    time_unit = data.coords["time"].attrs.get("units", "")
    if overlay:
        fig, axes = plt.subplots(
            len(variables),
            1,
            sharex=True,
            squeeze=False,
            figsize=(6.4, 1.9 * len(variables) + 0.9),
            layout="constrained",
        )
        for row, name in enumerate(variables):
            ax = axes[row, 0]
            for colour, index in zip(colours, members, strict=True):
                series = data.isel(index).sel(variable=name).values
                ax.plot(
                    time,
                    series.reshape(len(time), -1),
                    color=colour,
                    label=member_label(data, index),
                    **({"lw": 1.3} | kw),
                )
            ax.set_ylabel(axis_label(str(name), units.get(str(name))))
        axes[0, 0].legend(frameon=False, fontsize="small", loc="best")
        axes[-1, 0].set_xlabel(f"time [{time_unit}]" if time_unit else "time")
        return fig
    fig, axes = plt.subplots(
        len(variables),
        len(members),
        sharex=True,
        sharey="row",
        squeeze=False,
        figsize=(2.6 * len(members) + 1, 1.9 * len(variables) + 1),
        layout="constrained",
    )
    for col, (colour, index) in enumerate(zip(colours, members, strict=True)):
        axes[0, col].set_title(member_label(data, index), fontsize="small")
        for row, name in enumerate(variables):
            series = data.isel(index).sel(variable=name).values
            axes[row, col].plot(
                time, series.reshape(len(time), -1), color=colour, **({"lw": 1.2} | kw)
            )
            if col == 0:
                axes[row, col].set_ylabel(axis_label(str(name), units.get(str(name))))
    for ax in axes[-1]:
        ax.set_xlabel(f"time [{time_unit}]" if time_unit else "time")
    return fig


def _plot_reductions(result, variables, cmap, **kw):
    import matplotlib.pyplot as plt

    data = result.data
    dims = [d for d in _axis_dims(data) if d != "mode"]  # a model's modes get rows of their own
    modes = list(data.coords["mode"].values) if "mode" in data.dims else [None]
    rows = [(red, mode) for red in data.coords["reduction"].values for mode in modes]
    fig, axes = plt.subplots(
        len(rows),
        len(variables),
        squeeze=False,
        figsize=(3.6 * len(variables) + 0.6, 2.8 * len(rows) + 0.4),
        layout="constrained",
    )
    for row, (red, mode) in enumerate(rows):
        for col, name in enumerate(variables):
            ax = axes[row, col]
            values = data.sel(reduction=red, variable=name)
            title = f"{red} of {axis_label(str(name), None)}"
            if mode is not None:
                values = values.sel(mode=mode)
                title += f", mode {mode}"
            if len(dims) == 2 and "node" not in values.dims:
                y, x = dims
                mesh = ax.pcolormesh(
                    data.coords[x].values,
                    data.coords[y].values,
                    values.values,
                    cmap=cmap,
                    shading="nearest",
                    **kw,
                )
                fig.colorbar(mesh, ax=ax)
                ax.set_xlabel(axis_label(x, None))
                ax.set_ylabel(axis_label(y, None))
            else:
                dim = dims[0]
                x = np.arange(data.sizes[dim]) if dim == "member" else data.coords[dim].values
                ax.plot(x, values.values.reshape(len(x), -1), marker="o", **({"lw": 1.2} | kw))
                ax.set_xlabel(axis_label(dim, None))
            ax.set_title(title, fontsize="small")
    return fig
