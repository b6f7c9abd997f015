"""Bifurcation diagrams: a continuation's result drawn against its parameter.

:func:`plot_result` is :meth:`ContinuationResult.plot`; :func:`bifurcation_diagram` is what
``Dynamics.plot(kind="bifurcation", parameter=...)`` calls: it builds an experiment with one
:class:`~brainspec.schema.Continuation`, runs it and draws the result.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "r + x**2", "initial_value": -1.0}},
...              parameters={"r": {"value": -1.0}})
>>> fig = bifurcation_diagram(d, "x", parameter="r", interval=(-2, 1), ds_max=0.2)
>>> ax = fig.axes[0]
>>> [t.get_text() for t in ax.texts], [ln.get_linestyle() for ln in ax.get_lines()][:2]
(['LP'], ['-', '--'])
"""

from __future__ import annotations

import numpy as np

from brainspec.errors import SpecError, did_you_mean
from brainspec.plot.style import styled

__all__ = ["bifurcation_diagram", "plot_result"]

#: the stabilities drawn solid
STABLE = ("stable node", "stable focus", "stable")
#: the colours of equilibria, cycles, fold curves and Hopf curves
COLORS = ("C0", "C1", "C2", "C3")
#: the ends of cycle families written beside them (see brainspec.analysis.continuation.ends)
END_TEXTS = {"snic": "SNIC", "homoclinic": "HOM"}


def _runs(stable: np.ndarray, special: np.ndarray):
    """``(start, stop, stable)`` runs of segments of equal stability (points ``start..stop``);
    a segment ending at a special point takes the stability of its other end."""
    if stable.size < 2:
        return [(0, stable.size - 1, bool(stable[:1].all()))] if stable.size else []
    a, b, sa, sb = stable[:-1], stable[1:], special[:-1], special[1:]
    seg = np.where(sa & ~sb, b, np.where(sb & ~sa, a, a & b))
    cuts = np.flatnonzero(np.diff(seg.astype(int))) + 1
    starts, stops = [0, *cuts], [*cuts, seg.size]
    return [(s, e, bool(seg[s])) for s, e in zip(starts, stops, strict=True)]


def _line(ax, x, y, stable, special, color, lw):
    for s, e, st in _runs(stable, special):
        ax.plot(x[s : e + 1], y[s : e + 1], "-" if st else "--", color=color, lw=lw)


def _select(values, node: int):
    return values.isel(node=node).values if "node" in values.dims else values.values


def _text(sp) -> str:
    """A special point's label; a Hopf point's says super- or subcritical (its ``l1``)."""
    if sp.kind == "hopf" and sp.criticality in ("supercritical", "subcritical"):
        return f"{sp.label} ({sp.criticality[: -len('critical')]})"
    return sp.label


def _mark(ax, x, y, text, color, labels: bool):
    ax.plot([x], [y], "o", ms=4.5, color=color, mec="k", mew=0.6, zorder=5)
    if labels:
        ax.annotate(text, (x, y), xytext=(4, 4), textcoords="offset points", fontsize=8)


def _labels(ax, result, x_name, y_name):
    from brainspec.plot.timeseries import axis_label

    d = result.dynamics
    for name, setter in ((x_name, ax.set_xlabel), (y_name, ax.set_ylabel)):
        unit = None
        if d is not None:
            entry = d.state_variables.get(name) or d.parameters.get(name)
            unit = getattr(entry, "unit", None)
        setter(axis_label(name, unit) if "." not in name else name)


@styled
def plot_result(
    result,
    variable=None,
    ax=None,
    *,
    node: int = 0,
    labels: bool = True,
    title=None,
    legend: bool = True,
    lw: float | None = None,
):
    """The bifurcation diagram of ``result`` (see :meth:`ContinuationResult.plot`).

    Parameters
    ----------
    result
        A :class:`~brainspec.analysis.continuation.ContinuationResult`.
    variable
        A state variable (default: the first), or the second free parameter for the
        codimension-2 curves in the parameter plane.
    ax
        Axes to draw into (default: a new figure).
    node
        The node drawn, for a network.
    labels
        Write each special point's label (LP, H, BP, LPC, PD, NS, CP, BT) beside it; a Hopf
        point's says whether it is supercritical or subcritical: ``H (super)``, ``H (sub)``
        (the sign of its first Lyapunov coefficient); a family of cycles that ends in a
        saddle-node on an invariant circle or a homoclinic orbit says so at its end (``SNIC``,
        ``HOM``).
    title, legend, lw
        The title (default: the model's name; ``False``: none), whether to draw a legend, the
        line width.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D

    from brainspec.plot.dynamics import new_axes

    skip = ("eigenvalues", "stability", "label", result.parameter)
    states = [v for v in result.branches[0].data_vars if v not in skip]
    variable = variable or (states[0] if states else None)
    fig, ax = new_axes(ax)
    if len(result.parameters) > 1 and variable == result.parameters[1]:
        return _plane(result, fig, ax, labels, title, legend, lw)
    if variable not in states:
        raise SpecError(
            f"cannot plot '{variable}': not a state variable{did_you_mean(variable, states)}",
            hint="choose from " + ", ".join(states),
        )
    par = result.parameter
    handles = {}
    for b in result.equilibria:
        stable = np.isin(b.stability.values, STABLE)
        special = b.label.values != ""
        _line(ax, b[par].values, _select(b[variable], node), stable, special, COLORS[0], lw)
        if stable[~special].any():
            handles.setdefault("stable equilibria", ("-", COLORS[0]))
        if not stable[~special].all():
            handles.setdefault("unstable equilibria", ("--", COLORS[0]))
    for c in result.cycles:
        stable = c.stability.values == "stable"
        special = c.label.values != ""
        for key in ("max", "min"):
            y = _select(c[f"{variable}_{key}"], node)
            _line(ax, c[par].values, y, stable, special, COLORS[1], lw)
        if stable[~special].any():
            handles.setdefault("stable cycles (max, min)", ("-", COLORS[1]))
        if not stable[~special].all():
            handles.setdefault("unstable cycles (max, min)", ("--", COLORS[1]))
        ends = c.attrs.get("end_labels", "").split("; ")
        for index, end in zip((0, -1), ends if len(ends) == 2 else (), strict=False):
            if end in END_TEXTS and labels:
                y = _select(c[f"{variable}_max"], node)[index]
                ax.annotate(END_TEXTS[end], (c[par].values[index], y), xytext=(4, -10),
                            textcoords="offset points", fontsize=8, color=COLORS[1])  # fmt: skip
    for sp in result.special_points:
        if sp.on == "equilibrium":
            y = _select(result.branches[sp.branch][variable], node)[sp.index]
            _mark(ax, sp.parameters[par], y, _text(sp), COLORS[0], labels)
        elif sp.on == "cycle":
            y = _select(result.branches[sp.branch][f"{variable}_max"], node)[sp.index]
            _mark(ax, sp.parameters[par], y, sp.label, COLORS[1], labels)
    _labels(ax, result, par, variable)
    if legend and handles:
        proxies = [Line2D([], [], ls=ls, color=c) for ls, c in handles.values()]
        ax.legend(proxies, list(handles), loc="best")
    if title is not False:
        ax.set_title(title or (result.dynamics.name if result.dynamics is not None else ""))
    return fig


def _plane(result, fig, ax, labels, title, legend, lw):
    p1, p2 = result.parameters
    for c in result.curves:
        color = COLORS[2] if c.attrs["kind"] == "fold_curve" else COLORS[3]
        name = "fold curve" if c.attrs["kind"] == "fold_curve" else "Hopf curve"
        ax.plot(c[p1].values, c[p2].values, "-", color=color, lw=lw, label=name)
    for sp in result.special_points:
        if sp.on in ("equilibrium", "fold_curve", "hopf_curve") and sp.kind != "branch_point":
            value = sp.parameters.get(p2)
            if value is not None:
                _mark(ax, sp.parameters[p1], value, sp.label, "w", labels)
    _labels(ax, result, p1, p2)
    if legend and result.curves:
        handles, names = ax.get_legend_handles_labels()
        unique = dict(zip(names, handles, strict=True))
        ax.legend(list(unique.values()), list(unique), loc="best")
    if title is not False:
        ax.set_title(title or (result.dynamics.name if result.dynamics is not None else ""))
    return fig


#: the options of bifurcation_diagram that go to the Continuation
_SPEC_OPTIONS = ("ds", "ds_min", "ds_max", "max_steps", "initial_state", "cycles")


def bifurcation_diagram(
    dynamics,
    *variables: str,
    parameter: str | None = None,
    interval=None,
    variable: str | None = None,
    **options,
):
    """Continue a model's equilibria in one parameter and draw the bifurcation diagram.

    Parameters
    ----------
    dynamics
        The model.
    *variables, variable
        The state variable to draw (default: the first).
    parameter
        The parameter to continue (required).
    interval
        ``(lo, hi)`` or a Range (default: the parameter's domain).
    **options
        ``ds``, ``ds_min``, ``ds_max``, ``max_steps``, ``initial_state`` and ``cycles`` go to
        the :class:`~brainspec.schema.Continuation` (``ds`` defaults to
        ``min(0.01, ds_max)``); ``ax``, ``node``, ``labels``, ``title``, ``legend`` and ``lw``
        to :func:`plot_result`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from brainspec.analysis.continuation.run import run_continuation
    from brainspec.schema import Continuation, Range, SimulationExperiment

    if parameter is None:
        raise SpecError(
            "kind='bifurcation' (numerical continuation) needs the parameter to continue",
            hint="write e.g. plot('x', kind='bifurcation', parameter='mu', interval=(0, 1))",
        )
    if parameter not in dynamics.parameters:
        known = list(dynamics.parameters)
        raise SpecError(
            f"{dynamics.name}: '{parameter}' is not a parameter{did_you_mean(parameter, known)}",
            hint="choose from " + (", ".join(known) or "none"),
        )
    if interval is None:
        domain = dynamics.parameters[parameter].domain
        if domain is None:
            raise SpecError(
                f"parameter '{parameter}' has no domain to continue over",
                hint="pass interval=(lo, hi)",
            )
        interval = (domain.lo, domain.hi)
    lo, hi = (interval.lo, interval.hi) if hasattr(interval, "lo") else interval
    spec_options = {k: options.pop(k) for k in _SPEC_OPTIONS if k in options}
    if "ds" not in spec_options:
        spec_options["ds"] = min(0.01, spec_options.get("ds_max", 0.1))
    spec = Continuation(free_parameters={parameter: Range(lo=lo, hi=hi)}, **spec_options)
    experiment = SimulationExperiment(dynamics=dynamics, continuations={"diagram": spec})
    result = run_continuation(experiment, "diagram")
    if len(variables) > 1:
        raise SpecError("a bifurcation diagram draws one variable", hint="give one state")
    return plot_result(result, variable or (variables[0] if variables else None), **options)
