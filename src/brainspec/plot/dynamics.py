"""Plots of a model (not of a result): time series from several starts, and its phase plane.

:func:`plot_dynamics` is what :meth:`brainspec.Dynamics.plot` calls. Every kind returns the
Figure; ``ax=`` draws into an axes you made (several calls can overlay one plot). The figures
are drawn under :func:`brainspec.plot.style.context` (matplotlib's global settings are left
alone), and every batch of trajectories is one batched run of the simulator.

=================  ==========================================================================
``"timeseries"``   variables against time, one line per initial state (:func:`plot_timeseries`)
``"vectorfield"``  arrows or streamlines of the field over the domains
                   (:func:`brainspec.plot.phase.plot_vectorfield`)
``"phase"``        trajectories in the plane from given starts
                   (:func:`brainspec.plot.phase.plot_phase`)
``"phaseplane"``   field, nullclines, fixed points by stability and sample trajectories
                   (:func:`brainspec.plot.phase.plot_phaseplane`)
``"bifurcation"``  continuation of equilibria (and cycles) in ``parameter=``
                   (:func:`brainspec.plot.continuation.bifurcation_diagram`)
=================  ==========================================================================

Examples
--------
>>> import numpy as np
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "v", "initial_value": 1.0},
...                               "v": {"equation": "-x"}})
>>> fig = plot_dynamics(d, "x", duration=6.0, dt=0.1, u_0=np.array([[1.0, 0.0], [2.0, 0.0]]))
>>> [line.get_label() for line in fig.axes[0].get_lines()]
['$x(0) = 1$', '$x(0) = 2$']
>>> plot_dynamics(d, "x", "v", kind="portrait")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown plot kind 'portrait'
  hint: choose one of timeseries, vectorfield, phase, phaseplane, bifurcation
"""

from __future__ import annotations

import numpy as np

from brainspec.errors import SpecError, did_you_mean
from brainspec.plot.style import styled

__all__ = ["KINDS", "plot_dynamics", "plot_timeseries"]

#: the kinds :func:`plot_dynamics` draws
KINDS = ("timeseries", "vectorfield", "phase", "phaseplane", "bifurcation")
#: at most this many initial states are named in a legend
MAX_LEGEND = 12


def plot_dynamics(dynamics, *variables: str, kind: str = "timeseries", **options):
    """Plot ``dynamics``; returns the matplotlib Figure (see the module docstring for the kinds).

    Parameters
    ----------
    dynamics
        The model.
    *variables
        State variables: those to plot against time (default: all), or the two axes of a
        plane (default: the two states of a two-state model).
    kind
        One of :data:`KINDS`.
    **options
        The options of the kind's function, e.g. ``ax``, ``duration``, ``dt``, ``u_0``,
        ``n_trials``, ``cmap``, ``lw``, ``grid_n``, ``stream``, ``n_trajectories``,
        ``show_nullclines``, ``fixed``; the rest pass to matplotlib.
    """
    from brainspec.plot import phase

    key = str(kind).lower()
    if key not in KINDS:
        raise SpecError(
            f"unknown plot kind '{kind}'{did_you_mean(key, KINDS)}",
            hint="choose one of " + ", ".join(KINDS),
        )
    if key == "bifurcation":
        from brainspec.plot.continuation import bifurcation_diagram

        return bifurcation_diagram(dynamics, *variables, **options)
    if key == "timeseries":
        return plot_timeseries(dynamics, *variables, **options)
    x, y = plane(dynamics, variables)
    draw = {
        "vectorfield": phase.plot_vectorfield,
        "phase": phase.plot_phase,
        "phaseplane": phase.plot_phaseplane,
    }[key]
    return draw(dynamics, x, y, **options)


def check_states(dynamics, names) -> list[str]:
    """``names`` if each is a state variable, else a SpecError with a did-you-mean."""
    states = list(dynamics.state_variables)
    for name in names:
        if name not in states:
            raise SpecError(
                f"{dynamics.name}: '{name}' is not a state variable{did_you_mean(name, states)}",
                hint="choose from " + ", ".join(states),
            )
    return list(names)


def plane(dynamics, variables) -> tuple[str, str]:
    """The two state variables of a plane plot."""
    names = list(variables) or list(dynamics.state_variables)
    if len(names) != 2:
        raise SpecError(
            f"a plane plot needs two state variables, got {len(variables)}",
            hint="write e.g. plot('x', 'v', kind='phaseplane')",
        )
    x, y = check_states(dynamics, names)
    if x == y:
        raise SpecError(f"the two axes are both '{x}'", hint="choose two different states")
    return x, y


def new_axes(ax=None, figsize=None):
    """``(figure, axes)``: the given axes and its figure, or a new pair."""
    if ax is not None:
        return ax.figure, ax
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=figsize)
    return fig, ax


def colours(n: int, cmap=None, color=None) -> list:
    """``n`` colours: ``color`` for all, else evenly from ``cmap``, else matplotlib's cycle."""
    import matplotlib as mpl

    if color is not None:
        return [color] * n
    if cmap is None and n <= 10:
        return [f"C{i}" for i in range(n)]
    cm = mpl.colormaps[cmap or "viridis"] if not hasattr(cmap, "N") else cmap
    return list(cm(np.linspace(0.05, 0.85, n) if n > 1 else [0.4]))


def start_labels(dynamics, u: np.ndarray) -> list[str]:
    """One legend label per initial state, naming the states that differ between them."""
    from brainspec.render.latex import symbol_latex

    names = list(dynamics.state_variables)
    varying = [j for j in range(u.shape[1]) if np.ptp(u[:, j]) > 0] or list(range(u.shape[1]))
    return [
        "$" + ",\\ ".join(f"{symbol_latex(names[j])}(0) = {row[j]:.4g}" for j in varying) + "$"
        for row in u
    ]


def integrate(dynamics, u, options: dict):
    """Trajectories from the rows of ``u``, with the integration options taken out of ``options``."""
    from brainspec.analysis.trajectories import trajectories

    dt = options.pop("dt", None)
    step_size = options.pop("step_size", None)
    return trajectories(
        dynamics,
        u,
        duration=options.pop("duration", None),
        dt=dt if dt is not None else step_size,
        method=options.pop("method", None),
        backend=options.pop("backend", "auto"),
        parameters=options.pop("parameters", None),
    )


def set_title(ax, dynamics, title, made: bool) -> None:
    """``title`` (default: the model's name on a new axes; ``False``: none)."""
    if title is False:
        return
    if title is None and made:
        title = dynamics.name
    if title:
        ax.set_title(title)


@styled
def plot_timeseries(
    dynamics,
    *variables: str,
    ax=None,
    u_0=None,
    n_trials: int | None = None,
    cmap=None,
    color=None,
    legend: bool = True,
    title=None,
    figsize=None,
    **options,
):
    """State variables against time from ``n_trials`` initial states, all in one batched run.

    Parameters
    ----------
    dynamics
        The model.
    *variables
        The state variables to draw, one panel each (default: all).
    ax
        An axes to draw into (one variable), or a sequence of axes (one per variable).
    u_0
        Initial states ``(n_trials, n_states)`` (or a dict by name); default the initial values.
    n_trials
        The number of trials (default: the rows of ``u_0``).
    cmap, color
        Trial colours: evenly spaced from a colormap, or one colour for all.
    legend
        Name each trial's initial value in a legend (up to 12 trials).
    title, figsize
        The figure's title (default the model's name) and size.
    **options
        ``duration``, ``dt``, ``method``, ``backend``, ``parameters``; the rest pass to
        :meth:`matplotlib.axes.Axes.plot`.
    """
    from brainspec.analysis.trajectories import initial_states
    from brainspec.plot.timeseries import axis_label
    from brainspec.symbolic.scale import model_time_unit

    names = check_states(dynamics, variables or list(dynamics.state_variables))
    u = initial_states(dynamics, u_0, n_trials)
    t, X = integrate(dynamics, u, options)
    made = ax is None
    if made:
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(
            len(names), 1, sharex=True, squeeze=False, figsize=figsize or _size(len(names))
        )
        axes = list(axes[:, 0])
    else:
        axes = list(ax) if np.iterable(ax) else [ax]
        if len(axes) != len(names):
            raise SpecError(f"{len(names)} variables need {len(names)} axes, got {len(axes)}")
        fig = axes[0].figure
    states = list(dynamics.state_variables)
    cols = colours(len(u), cmap, color)
    labels = start_labels(dynamics, u)
    for k, (a, name) in enumerate(zip(axes, names, strict=True)):
        j = states.index(name)
        for i in range(len(u)):
            a.plot(t, X[i, :, j], color=cols[i], label=labels[i] if k == 0 else None, **options)
        a.set_ylabel(axis_label(name, dynamics.state_variables[name].unit))
    axes[-1].set_xlabel(f"time [{model_time_unit(dynamics) or 'ms'}]")
    if legend and 1 < len(u) <= MAX_LEGEND:
        axes[0].legend(title="initial state", loc="best")
    set_title(axes[0], dynamics, title, made)
    return fig


def _size(n_panels: int) -> tuple[float, float]:
    return (6.4, 1.9 * n_panels + 1.0)
