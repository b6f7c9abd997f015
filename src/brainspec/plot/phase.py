"""Phase-plane figures: the vector field, trajectories in the plane, and the whole phase plane.

The field is computed over the two states' domains (``state_variables['x'].domain`` or
``domain=``); the other states of a bigger model are held at ``fixed`` values (default: their
initial values). Arrows are drawn in *axes* units, so they point the right way and have readable
lengths even when the two axes differ by orders of magnitude (metres against metres per second);
"speed" (for ``color_by_speed``) is measured in the same units: fractions of the domain per unit
of time. Sample trajectories of a model with more than two states are those of the full model
started on the plane, projected onto it.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "v", "domain": {"lo": -2, "hi": 2}},
...                               "v": {"equation": "-x - 0.5*v", "domain": {"lo": -2, "hi": 2}}})
>>> fig = plot_phaseplane(d, "x", "v", duration=10.0, dt=0.1, n_trajectories=3)
>>> ax = fig.axes[0]
>>> len(ax.collections[-1].get_segments()), ax.get_legend().texts[-1].get_text()
(3, 'stable focus')
"""

from __future__ import annotations

import numpy as np

from brainspec.analysis.stability import STABILITIES
from brainspec.plot.dynamics import (
    MAX_LEGEND,
    colours,
    integrate,
    new_axes,
    set_title,
    start_labels,
)
from brainspec.plot.style import styled
from brainspec.symbolic.modes import state_entry

__all__ = ["MARKERS", "draw_fixed_points", "plot_phase", "plot_phaseplane", "plot_vectorfield"]

#: (marker, fill) per stability: filled when stable, open when unstable, half for saddles
MARKERS = {
    "stable node": ("o", "filled"),
    "stable focus": ("D", "filled"),
    "unstable node": ("o", "open"),
    "unstable focus": ("D", "open"),
    "saddle": ("o", "half"),
    "center": ("s", "open"),
    "non-hyperbolic": ("s", "half"),
}
_NULLCLINE_COLOURS = ("tab:orange", "tab:green")
#: legends over a field: a white, slightly transparent box keeps them readable
_LEGEND_FRAME = {"frameon": True, "framealpha": 0.85, "edgecolor": "none"}


def _label_axes(ax, dynamics, x, y) -> None:
    from brainspec.plot.style import label

    label(ax, dynamics, x, y)


def _draw_field(
    ax,
    dynamics,
    x,
    y,
    *,
    grid_n=20,
    stream=False,
    fixed=None,
    domain=None,
    normalize=False,
    color_by_speed=False,
    cmap=None,
    color=None,
    alpha=None,
    density=1.0,
    **kwargs,
):
    """Draw the field; returns the artist (a Quiver or a StreamplotSet) and the box."""
    from brainspec.analysis._system import domain_box
    from brainspec.analysis.nullclines import vector_field

    box = domain_box(dynamics, (x, y), domain, default=False)
    X, Y, U, V = vector_field(dynamics, x, y, grid_n=grid_n, fixed=fixed, domain=box)
    Lx = (box[x][1] - box[x][0]) or 1.0
    Ly = (box[y][1] - box[y][0]) or 1.0
    Un, Vn = U / Lx, V / Ly  # axes fractions per unit time
    speed = np.hypot(Un, Vn)
    good = np.isfinite(speed)
    lw = kwargs.pop("lw", kwargs.pop("linewidth", None))
    if stream:
        sp = ax.streamplot(
            X,
            Y,
            np.where(good, U, 0.0),
            np.where(good, V, 0.0),
            density=density,
            color=speed if color_by_speed else (color or "0.35"),
            cmap=cmap if color_by_speed else None,
            linewidth=0.8 if lw is None else lw,
            arrowsize=kwargs.pop("arrowsize", 0.9),
            **kwargs,
        )
        if alpha is not None:
            sp.lines.set_alpha(alpha)
            sp.arrows.set_alpha(alpha)
        artist = sp
    else:
        moving = speed[good & (speed > 0)]
        # lengths follow the speed up to its 90th percentile; faster arrows get the full length
        ref = float(np.percentile(moving, 90)) if moving.size else 0.0
        nx, ny = X.shape[1], X.shape[0]
        cell = 0.85 / max(nx - 1, ny - 1, 1)  # the longest arrow spans ~ one grid cell
        with np.errstate(all="ignore"):
            if normalize:
                factor = np.where(speed > 0, cell / speed, 0.0)
            else:
                factor = np.where(speed > ref, cell / speed, cell / ref if ref > 0 else 0.0)
        dX = np.where(good, Un * factor * Lx, 0.0)
        dY = np.where(good, Vn * factor * Ly, 0.0)
        extra = (np.where(good, speed, 0.0),) if color_by_speed else ()
        style = {
            "angles": "xy",
            "scale_units": "xy",
            "scale": 1.0,
            "pivot": "mid",
            "width": 0.0035,
            "headwidth": 3.5,
            "headlength": 4.0,
            "alpha": alpha,
            "zorder": 1,
        }
        if not color_by_speed:
            style["color"] = color or "0.35"
        else:
            style["cmap"] = cmap or "viridis"
        if lw is not None:
            style["linewidth"] = lw
        artist = ax.quiver(X, Y, dX, dY, *extra, **(style | kwargs))
    ax.set_xlim(*box[x])
    ax.set_ylim(*box[y])
    return artist, box


@styled
def plot_vectorfield(dynamics, x: str, y: str, *, ax=None, title=None, figsize=None, **options):
    """The vector field of ``x`` and ``y`` over their domains, as arrows or streamlines.

    Parameters
    ----------
    dynamics
        The model.
    x, y
        The state variables on the horizontal and vertical axes.
    ax
        An axes to draw into (default: a new figure).
    grid_n
        Grid points per axis (default 20; an int or ``(nx, ny)``).
    stream
        Streamlines (:meth:`~matplotlib.axes.Axes.streamplot`, with ``density``) instead of
        arrows (:meth:`~matplotlib.axes.Axes.quiver`).
    normalize
        Arrows of equal length (direction only). By default lengths are proportional to the
        speed up to its 90th percentile on the grid, and the faster arrows are drawn at that
        full length (about one grid cell), so that a few fast corners do not shrink the rest.
    color_by_speed, cmap, color, alpha, lw
        Colour by speed through ``cmap``, or one ``color``; transparency; line width.
    fixed, domain
        Values of the other states or parameters; domains overriding the states' own.
    title, figsize
        The title (default: the model's name on a new figure; ``False``: none) and size.
    **options
        The rest pass to ``quiver`` or ``streamplot``.

    Raises
    ------
    brainspec.SpecError
        When ``x`` or ``y`` has no domain.
    """
    fig, ax_ = new_axes(ax, figsize)
    _draw_field(ax_, dynamics, x, y, **options)
    _label_axes(ax_, dynamics, x, y)
    set_title(ax_, dynamics, title, ax is None)
    return fig


@styled
def plot_phase(
    dynamics,
    x: str,
    y: str,
    *,
    ax=None,
    u_0=None,
    n_trials: int | None = None,
    cmap=None,
    color=None,
    lw=None,
    marker="o",
    markersize=36.0,
    legend: bool = True,
    title=None,
    figsize=None,
    **options,
):
    """Trajectories in the ``(x, y)`` plane from the initial states ``u_0``, with start markers.

    Parameters
    ----------
    dynamics, x, y, ax
        As for :func:`plot_vectorfield`.
    u_0, n_trials
        Initial states ``(n_trials, n_states)`` (or a dict by name; default the initial values).
    cmap, color, lw
        Trajectory colours (from a colormap, or one for all) and line width.
    marker, markersize
        The start markers (one scatter of all starts; ``marker=None`` for none).
    legend
        Name each trajectory's start in a legend (up to 12).
    **options
        ``duration``, ``dt``, ``method``, ``backend``, ``parameters``; the rest pass to
        :meth:`~matplotlib.axes.Axes.plot`.
    """
    from brainspec.analysis.trajectories import initial_states

    u = initial_states(dynamics, u_0, n_trials)
    _, X = integrate(dynamics, u, options)
    states = list(dynamics.state_variables)
    ix, iy = states.index(x), states.index(y)
    fig, ax_ = new_axes(ax, figsize)
    cols = colours(len(u), cmap, color)
    labels = start_labels(dynamics, u) if legend and len(u) <= MAX_LEGEND else [None] * len(u)
    if lw is not None:
        options["lw"] = lw
    for i in range(len(u)):
        ax_.plot(X[i, :, ix], X[i, :, iy], color=cols[i], label=labels[i], zorder=2, **options)
    if marker is not None:
        ax_.scatter(u[:, ix], u[:, iy], s=markersize, c=cols, marker=marker, zorder=4,
                    edgecolors="white", linewidths=0.6)  # fmt: skip
    if legend and 1 < len(u) <= MAX_LEGEND:
        ax_.legend(title="start", loc="upper right", **_LEGEND_FRAME)
    _label_axes(ax_, dynamics, x, y)
    set_title(ax_, dynamics, title, ax is None)
    return fig


def draw_fixed_points(ax, points, x: str, y: str, *, markersize=7.0, color="black"):
    """Mark fixed points by stability: one labelled artist per stability present.

    Stable ones are filled, unstable ones open (white inside), saddles and non-hyperbolic ones
    half filled; nodes are circles, foci diamonds, centres and non-hyperbolic points squares.
    """
    artists = []
    for stability in STABILITIES:
        group = [p for p in points if p.stability == stability]
        if not group:
            continue
        marker, fill = MARKERS[stability]
        (line,) = ax.plot(
            [p.state[x] for p in group],
            [p.state[y] for p in group],
            linestyle="none",
            marker=marker,
            markersize=markersize,
            markeredgecolor=color,
            markeredgewidth=1.2,
            markerfacecolor="white" if fill == "open" else color,
            markerfacecoloralt="white",
            fillstyle="left" if fill == "half" else "full",
            label=stability,
            zorder=6,
            clip_on=False,
        )
        artists.append(line)
    return artists


@styled
def plot_phaseplane(
    dynamics,
    x: str,
    y: str,
    *,
    ax=None,
    n_trajectories: int = 10,
    seed=0,
    show_vectorfield: bool = True,
    show_nullclines: bool = True,
    show_fixed_points: bool = True,
    stream: bool = False,
    grid_n=20,
    nullcline_grid_n=200,
    field_alpha=0.5,
    fixed=None,
    domain=None,
    cmap=None,
    color=None,
    lw=None,
    alpha=None,
    legend: bool = True,
    title=None,
    figsize=None,
    **options,
):
    """The phase plane: field, nullclines, fixed points by stability and sample trajectories.

    Parameters
    ----------
    dynamics, x, y, ax, fixed, domain
        As for :func:`plot_vectorfield`.
    n_trajectories, seed
        Sample trajectories from starts drawn uniformly in the domain (seeded), in one batched
        run; drawn as one :class:`~matplotlib.collections.LineCollection`.
    show_vectorfield, stream, grid_n, field_alpha
        The field (arrows, or streamlines with ``stream=True``), its grid and transparency.
    show_nullclines, nullcline_grid_n
        The nullclines (one colour and legend entry per state) and their grid.
    show_fixed_points
        Fixed points in the domain, marked by stability (see :func:`draw_fixed_points`), with a
        legend entry per stability.
    cmap, color, lw, alpha
        The trajectories' colours (from a colormap, or one for all), width and transparency.
    legend, title, figsize
        The legend, title (default: the model's name on a new figure) and size.
    **options
        ``duration``, ``dt``, ``method``, ``backend``, ``parameters``; the rest pass to the
        trajectories' ``LineCollection``.

    Raises
    ------
    brainspec.SpecError
        When ``x`` or ``y`` has no domain.
    """
    from matplotlib.collections import LineCollection

    from brainspec.analysis._system import domain_box, fixed_values
    from brainspec.analysis.fixedpoints import fixed_points
    from brainspec.analysis.nullclines import nullclines
    from brainspec.analysis.trajectories import initial_states
    from brainspec.render.latex import symbol_latex

    box = domain_box(dynamics, (x, y), domain, default=False)
    held = fixed_values(fixed)
    states = list(dynamics.state_variables)
    ix, iy = states.index(x), states.index(y)
    others = {s: held[s] for s in states if s in held and s not in (x, y)}
    extra = {k: v for k, v in held.items() if k not in states}
    integration = {k: options.pop(k) for k in list(options) if k in _INTEGRATION}
    fig, ax_ = new_axes(ax, figsize)
    if show_vectorfield:
        _draw_field(ax_, dynamics, x, y, grid_n=grid_n, stream=stream, fixed=held, domain=box,
                    alpha=field_alpha)  # fmt: skip
    if show_nullclines:
        curves = nullclines(dynamics, x, y, grid_n=nullcline_grid_n, fixed=held, domain=box)
        for (name, lines), c in zip(curves.items(), _NULLCLINE_COLOURS, strict=True):
            for k, line in enumerate(lines):
                ax_.plot(line[:, 0], line[:, 1], color=c, lw=1.6, zorder=3,
                         label=rf"$\dot{{{symbol_latex(name)}}} = 0$" if k == 0 else None)  # fmt: skip
    if n_trajectories:
        rng = np.random.default_rng(seed)
        u = np.tile(initial_states(dynamics, others or None)[0], (int(n_trajectories), 1))
        u[:, ix] = rng.uniform(*box[x], size=len(u))
        u[:, iy] = rng.uniform(*box[y], size=len(u))
        if extra:
            integration.setdefault("parameters", {}).update(
                {k: v for k, v in extra.items() if k in dynamics.parameters}
            )
        _, X = integrate(dynamics, u, integration)
        segments = []
        for i in range(len(u)):
            xy = X[i][:, [ix, iy]]
            bad = ~np.isfinite(xy).all(axis=1)
            segments.append(xy[: np.argmax(bad)] if bad.any() else xy)
        cols = colours(len(u), cmap, color if (color or cmap) else "tab:blue")
        coll = LineCollection(segments, colors=cols, linewidths=0.8 if lw is None else lw,
                              alpha=alpha, zorder=2, **options)  # fmt: skip
        ax_.add_collection(coll)
    if show_fixed_points:
        free = {s: box[s] for s in (x, y)}
        others_all = {s: held.get(s, state_entry(dynamics, s).initial_value)
                      for s in states if s not in (x, y)}  # fmt: skip
        points = fixed_points(dynamics, domain=free, fixed={**others_all, **extra})
        draw_fixed_points(ax_, points, x, y)
    ax_.set_xlim(*box[x])
    ax_.set_ylim(*box[y])
    if legend and ax_.get_legend_handles_labels()[0]:
        ax_.legend(loc="upper right", **_LEGEND_FRAME)
    _label_axes(ax_, dynamics, x, y)
    set_title(ax_, dynamics, title, ax is None)
    return fig


_INTEGRATION = ("duration", "dt", "step_size", "method", "backend", "parameters")
