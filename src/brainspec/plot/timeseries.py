"""Time-series figures of simulation results.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> d = Dynamics(state_variables={"x": {"equation": "v", "unit": "m", "initial_value": 1.0},
...                               "v": {"equation": "-k*x", "unit": "m_per_s"}},
...              parameters={"k": {"value": 1.0, "unit": "1/s**2"}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 10.0
>>> fig = exp.run("numpy").integration.plot()
>>> [ax.get_ylabel() for ax in fig.axes]
['$x$ [$\\\\mathrm{m}$]', '$v$ [$\\\\frac{\\\\mathrm{m}}{\\\\mathrm{s}}$]']
"""

from __future__ import annotations

__all__ = ["axis_label", "plot_integration"]


def axis_label(name: str, unit: str | None) -> str:
    """``$name$ [$unit$]`` in LaTeX (the unit part left out when there is none)."""
    from brainspec.render.latex import symbol_latex
    from brainspec.symbolic.units import unit_latex

    label = f"${symbol_latex(name)}$"
    latex = unit_latex(unit) if unit else ""
    return f"{label} [${latex}$]" if latex and latex != "1" else label


def plot_integration(result, *, variables=None, figsize=None, **line_kwargs):
    """One panel per variable against time (every node, and every mode, as a line; a legend
    names the modes of a model with modes); returns the Figure."""
    import matplotlib.pyplot as plt

    data = result.data
    units = result.units
    names = list(variables or data.coords["variable"].values)
    fig, axes = plt.subplots(
        len(names),
        1,
        sharex=True,
        squeeze=False,
        figsize=figsize or (6.4, 1.9 * len(names) + 0.8),
        layout="constrained",
    )
    time_unit = data.coords["time"].attrs.get("units", "")
    for ax, name in zip(axes[:, 0], names, strict=True):
        series = data.sel(variable=name)
        values = series.values if series.ndim == 1 else series.values.reshape(series.shape[0], -1)
        lines = ax.plot(data.coords["time"].values, values, **({"lw": 1.2} | line_kwargs))
        ax.set_ylabel(axis_label(str(name), units.get(str(name))))
        if "mode" in series.dims and "node" not in series.dims:
            for line, mode in zip(lines, series.coords["mode"].values, strict=True):
                line.set_label(f"mode {mode}")
    if "mode" in data.dims and "node" not in data.dims:
        axes[0, 0].legend(fontsize="small", ncols=data.sizes["mode"], loc="best")
    axes[-1, 0].set_xlabel(f"time [{time_unit}]" if time_unit else "time")
    return fig
