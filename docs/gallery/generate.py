"""The model gallery: one page per database model, generated from its YAML when the site is built.

This file is an mkdocs hook (``hooks:`` in ``mkdocs.yml``): :func:`on_config` adds the gallery to
the navigation, :func:`on_files` writes the pages and their figures into the build (nothing is
written to ``docs/``, nothing is cached). A page is the model's Markdown report
(:meth:`brainspec.Dynamics.render`: description, equations in LaTeX, state variables with
domains and boundaries, parameters with units, domains and descriptions, IRI and groundings,
references) with two figures made by running the model:

- a time series from the YAML's initial values, parameters at their values, coupling inputs at
  0 (one node, no network), no noise, for the duration in :data:`RUNS` (a map is iterated).
  When that run stands still (the initial values are an equilibrium) trajectories from starts
  drawn in the state variables' domains are drawn as well;
- a phase portrait: for a two-state flow the phase plane (field, nullclines, fixed points by
  stability, trajectories: ``Dynamics.plot(kind="phaseplane")``); for a flow of more states the
  run's projection on its first two state variables; for a map its iterates in the plane (or,
  for one state, its return map x_{n+1} against x_n).

``python docs/gallery/generate.py NAME [OUT]`` writes one model's page and figures to ``OUT``
(default ``build/gallery``) to look at them without building the site.
"""

from __future__ import annotations

import io
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: the gallery's folder in the site
GALLERY = "gallery"
#: the section titles of ``model_type``, in the order the index and the navigation list them
TYPE_TITLES = {
    "neural_mass": "Neural masses",
    "mean_field": "Mean fields",
    "spiking": "Spiking neurons",
    "phase_oscillator": "Phase oscillators",
    "phenomenological": "Phenomenological models",
    "generic": "Classic dynamical systems",
    None: "Other models",
}


@dataclass(frozen=True)
class Run:
    """How a model's figures are made: its run's ``duration`` and step ``dt`` (in the model's time
    unit; for a map the number of iterations and 1), and the phase plane's options."""

    duration: float
    dt: float
    #: the time axis' label, when the model's own unit is not brainspec's inference (ms)
    time_label: str | None = None
    #: the time series' window, from 0 (default: the whole run; the portrait draws it all)
    series: float | None = None
    #: the phase plane's trajectories (their duration, default the run's)
    plane_duration: float | None = None
    #: further options of ``plot(kind="phaseplane")``
    plane: dict = field(default_factory=dict)


#: the runs by model type (continuous models), when :data:`RUNS` has none of its own
TYPE_RUNS = {
    "neural_mass": Run(1000.0, 0.05),
    "mean_field": Run(1000.0, 0.05),
    "spiking": Run(1000.0, 0.05),
    "phase_oscillator": Run(100.0, 0.05),
    "phenomenological": Run(1000.0, 0.05),
    "generic": Run(100.0, 0.01),
    None: Run(1000.0, 0.05),
}
#: a map's run: its iterations
MAP_RUN = Run(200.0, 1.0)

#: the runs chosen per model, so that an oscillator shows several cycles and a slow one its
#: slow variable's swing (periods measured from the default run)
RUNS: dict[str, Run] = {
    "BalloonWindkessel": Run(30.0, 0.005, time_label="time [s]"),
    "Chua": Run(100.0, 0.01),
    "ReducedSetFitzHughNagumo": Run(200.0, 0.05),
    "ReducedSetHindmarshRose": Run(500.0, 0.05),
    "CoombesByrne": Run(30.0, 0.005),
    "DampedLoadedSpringMass": Run(2000.0, 0.5),
    "Duffing": Run(200.0, 0.01),
    "Epileptor": Run(4000.0, 0.05),
    "Epileptor2D": Run(4000.0, 0.05),
    "Epileptor3DStefanescuMcDonald": Run(4000.0, 0.05),
    "EpileptorCodim3": Run(4000.0, 0.05),
    "EpileptorCodim3SlowMod": Run(4000.0, 0.05),
    "EpileptorRestingState": Run(4000.0, 0.05),
    "FitzHughNagumo": Run(200.0, 0.02),
    "GastSchmidtKnosche_SD": Run(1000.0, 0.01),
    "GastSchmidtKnosche_SF": Run(300.0, 0.02),
    "HenonMap": Run(3000.0, 1.0, series=100.0),
    "HindmarshRose": Run(2000.0, 0.05),
    "HodgkinHuxley": Run(100.0, 0.01),
    "HopfNormalForm": Run(100.0, 0.01),
    "KIonEx": Run(20000.0, 0.05),
    "Kuramoto": Run(50.0, 0.01),
    "LarterBreakspear": Run(500.0, 0.05),
    "Linear": Run(5.0, 0.002),
    "LogisticMap": Run(100.0, 1.0),
    "Lorenz": Run(40.0, 0.002),
    "LotkaVolterra": Run(100.0, 0.01),
    "Roessler": Run(200.0, 0.01),
    "SpringMass": Run(2000.0, 0.5),
    "StuartLandau": Run(50.0, 0.01),
    "SupHopf": Run(100.0, 0.01),
    "Thomas": Run(500.0, 0.05),
    "VanDerPol": Run(50.0, 0.005),
}

#: trajectories drawn from the domains when the default run stands still
N_STARTS = 3


# -- runs ------------------------------------------------------------------------------------
def run_of(dynamics) -> Run:
    """The :class:`Run` of a model: its own, else its type's (a map: :data:`MAP_RUN`)."""
    if dynamics.name in RUNS:
        return RUNS[dynamics.name]
    if dynamics.is_discrete:
        return MAP_RUN
    return TYPE_RUNS.get(dynamics.model_type, TYPE_RUNS[None])


def scalar_states(dynamics) -> list[tuple[str, int]]:
    """``(state, mode)`` of each column of a run, in the simulator's order (a state per mode)."""
    n = dynamics.number_of_modes
    return [(name, k) for name in dynamics.state_variables for k in range(n)]


def _per_mode(value, n: int) -> list[float]:
    values = np.ravel(np.asarray(value, dtype=float))
    return list(np.broadcast_to(values, (n,)) if values.size == 1 else values[:n])


def default_start(dynamics) -> np.ndarray:
    """The initial values, one column per state and mode."""
    n = dynamics.number_of_modes
    row = []
    for sv in dynamics.state_variables.values():
        row += _per_mode(sv.initial_value if sv.initial_value is not None else 0.0, n)
    return np.array(row, dtype=float)


def domain_starts(dynamics, count: int, seed: int = 0) -> np.ndarray:
    """``count`` starts drawn uniformly in the state variables' domains (seeded)."""
    rng = np.random.default_rng(seed)
    base = default_start(dynamics)
    n = dynamics.number_of_modes
    u = np.tile(base, (count, 1))
    for i, sv in enumerate(dynamics.state_variables.values()):
        box = sv.domain if sv.domain is not None else sv.boundaries
        if box is None:
            continue
        lo, hi = float(box.lo), float(box.hi)
        u[:, i * n : (i + 1) * n] = rng.uniform(lo, hi, size=(count, n))
    return u


def simulate(dynamics, u: np.ndarray, run: Run):
    """``(times, states)`` from the rows of ``u``: ``states`` is ``(trials, times, columns)``."""
    from brainspec.backends.registry import get_backend
    from brainspec.engine.run import make_plan
    from brainspec.schema import SimulationExperiment

    experiment = SimulationExperiment(dynamics=dynamics)
    experiment.integration.duration = float(run.duration)
    experiment.integration.step_size = float(run.dt)
    u = np.atleast_2d(u)
    plan = make_plan(experiment, initial_states=u)
    trace = get_backend("auto", plan=plan).simulate(plan)  # (records, columns, nodes, batch)
    states = np.concatenate([u[None, :, :], trace[:, :, 0, :].transpose(0, 2, 1)], axis=0)
    return np.concatenate([[0.0], plan.times()]), states.transpose(1, 0, 2)


def stands_still(dynamics, X: np.ndarray) -> bool:
    """True when a run (``(times, columns)``) hardly moves: each column's swing is under a
    thousandth of its state's domain (its initial state is an equilibrium, or nearly)."""
    finite = X[np.all(np.isfinite(X), axis=1)]
    if len(finite) < 2:
        return False
    return bool(np.all(np.ptp(finite, axis=0) <= 1e-3 * _widths(dynamics)))


@dataclass
class Trace:
    """The runs of one model that its figures draw."""

    times: np.ndarray
    states: np.ndarray  # (trials, times, columns); trial 0 from the initial values
    #: what the run from the initial values does: "moves", "settles" (its second half stands
    #: still) or "still" (it hardly moves at all); unless it moves, further trials start from
    #: states drawn in the domains
    course: str
    seconds: float = 0.0

    @property
    def still(self) -> bool:
        return self.course != "moves"


def trace_of(dynamics, run: Run | None = None) -> Trace:
    """Run the model from its initial values (and from domain starts when that run stands still
    or settles)."""
    run = run or run_of(dynamics)
    begin = time.perf_counter()
    u = default_start(dynamics)[None, :]
    t, X = simulate(dynamics, u, run)
    if stands_still(dynamics, X[0]):
        course = "still"
    elif stands_still(dynamics, X[0, len(t) // 2 :]):
        course = "settles"
    else:
        course = "moves"
    if course != "moves":
        u = np.vstack([u, domain_starts(dynamics, N_STARTS)])
        t, X = simulate(dynamics, u, run)
        keep = np.searchsorted(t, settled_by(dynamics, t, X), side="right")
        t, X = t[:keep], X[:, :keep]
    return Trace(t, X, course, time.perf_counter() - begin)


def _widths(dynamics) -> np.ndarray:
    widths = []
    for sv in dynamics.state_variables.values():
        box = sv.domain if sv.domain is not None else sv.boundaries
        widths += [float(box.hi - box.lo) if box is not None else 1.0] * dynamics.number_of_modes
    return np.maximum(np.array(widths), 1e-12)


def settled_by(dynamics, t: np.ndarray, X: np.ndarray) -> float:
    """A round time a little after every trial has come within a thousandth of its domain of
    its final state (the end of the run when one has not)."""
    final = X[:, -1:, :]
    moving = np.abs(X - final) > 1e-3 * _widths(dynamics)
    moving &= np.isfinite(X)
    rows = np.flatnonzero(moving.any(axis=(0, 2)))
    last = t[rows[-1]] if len(rows) else t[min(10, len(t) - 1)]
    wanted = 2.5 * last
    nice = [m * 10.0**k for k in range(-3, 7) for m in (1, 2, 5)]
    return min(next(v for v in nice if v >= wanted), float(t[-1]))


# -- figures -----------------------------------------------------------------------------------
def _png(fig) -> bytes:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100, metadata={"Software": None})
    plt.close(fig)
    return buffer.getvalue()


def _time_label(dynamics, run: Run) -> str:
    from brainspec.symbolic.scale import model_time_unit

    if run.time_label:
        return run.time_label
    if dynamics.is_discrete:
        return "iteration n"
    unit = model_time_unit(dynamics)
    if unit is None and dynamics.model_type == "generic":
        return "time"  # a dimensionless classic system
    return f"time [{unit or 'ms'}]"


def _state_label(dynamics, name: str) -> str:
    from brainspec.plot.timeseries import axis_label

    return axis_label(name, dynamics.state_variables[name].unit)


def timeseries_figure(dynamics, trace: Trace, run: Run):
    """One panel per state variable (its modes as lines), every trial (figure)."""
    import matplotlib.pyplot as plt

    from brainspec.plot.style import context

    names = list(dynamics.state_variables)
    columns = scalar_states(dynamics)
    end = len(trace.times)
    if run.series is not None:
        end = int(np.searchsorted(trace.times, run.series, side="right"))
    ncols = 1 if len(names) <= 4 else 2
    nrows = -(-len(names) // ncols)
    with context():
        fig, axes = plt.subplots(
            nrows, ncols, sharex=True, squeeze=False, figsize=(7.0 * (1 if ncols == 1 else 1.4),
                                                               1.0 + 1.35 * nrows)
        )  # fmt: skip
        for k, name in enumerate(names):
            ax = axes[k % nrows, k // nrows]
            for i in range(trace.states.shape[0]):
                for j, (state, mode) in enumerate(columns):
                    if state != name:
                        continue
                    style = dict(color=f"C{mode if dynamics.number_of_modes > 1 else i}", lw=1.0)
                    if dynamics.is_discrete:
                        style.update(marker=".", markersize=3, lw=0.5)
                    if trace.still and i == 0:
                        style.update(color="black", lw=1.6, ls="--")
                    ax.plot(trace.times[:end], trace.states[i, :end, j], **style)
            ax.set_ylabel(_state_label(dynamics, name))
        for k in range(len(names), nrows * ncols):
            axes[k % nrows, k // nrows].set_visible(False)
        for c in range(ncols):
            last = min(nrows, len(names) - c * nrows) - 1
            axes[last, c].set_xlabel(_time_label(dynamics, run))
            axes[last, c].xaxis.set_tick_params(labelbottom=True)
        fig.suptitle(dynamics.name)
    return fig


def plane_kind(dynamics) -> str:
    """``"phaseplane"`` for an autonomous two-state flow of one mode, else ``"projection"``."""
    two = len(dynamics.state_variables) == 2 and dynamics.number_of_modes == 1
    return (
        "phaseplane" if two and dynamics.autonomous and not dynamics.is_discrete else "projection"
    )


def portrait_figure(dynamics, trace: Trace, run: Run):
    """The phase portrait (see the module docstring), or ``None`` for a one-state flow."""
    import matplotlib.pyplot as plt

    from brainspec.plot.style import context

    names = list(dynamics.state_variables)
    n = dynamics.number_of_modes
    if len(names) == 1 and not dynamics.is_discrete:
        return None
    if plane_kind(dynamics) == "phaseplane":
        return dynamics.plot(
            *names,
            kind="phaseplane",
            duration=run.plane_duration or float(trace.times[-1]),
            dt=run.dt,
            n_trajectories=6,
            figsize=(6.0, 4.8),
            **run.plane,
        )
    with context():
        fig, ax = plt.subplots(figsize=(6.0, 4.8))
        if len(names) == 1:  # a one-state map: its return map
            x = trace.states[:, :, 0]
            ax.plot(x[:, :-1].ravel(), x[:, 1:].ravel(), ".", ms=4, color="C0")
            lo, hi = np.nanmin(x), np.nanmax(x)
            ax.plot([lo, hi], [lo, hi], color="0.6", lw=0.8, label="$x_{n+1} = x_n$")
            ax.set_xlabel("$x_n$")
            ax.set_ylabel("$x_{n+1}$")
            ax.legend(loc="best")
        else:
            ix, iy = 0, n  # the first mode of the first two states
            skip = len(trace.times) // 10 if dynamics.is_discrete else 0
            for i in range(trace.states.shape[0]):
                style = dict(color=f"C{i}", lw=0.8)
                if dynamics.is_discrete:
                    style = dict(color="C0", ls="none", marker=".", ms=1.5)
                if trace.still and i == 0:
                    style = dict(color="black", ls="--", lw=1.4, zorder=3)
                ax.plot(trace.states[i, skip:, ix], trace.states[i, skip:, iy], **style)
                if not dynamics.is_discrete:
                    ax.plot(*trace.states[i, 0, [ix, iy]], "o", color=style["color"], ms=4)
            ax.set_xlabel(_state_label(dynamics, names[0]))
            ax.set_ylabel(_state_label(dynamics, names[1]))
        ax.set_title(dynamics.name)
    return fig


# -- pages -------------------------------------------------------------------------------------
def _caption_timeseries(dynamics, trace: Trace, run: Run) -> str:
    label = _time_label(dynamics, run)
    unit = label.removeprefix("time [").removesuffix("]") if "[" in label else "time units"
    shown = float(trace.times[-1]) if run.series is None else min(run.series, trace.times[-1])
    if dynamics.is_discrete:
        what = f"{shown:g} iterations of the map from the initial values"
    else:
        what = f"{shown:g} {unit} from the initial values (Heun, dt = {run.dt:g} {unit}, no noise)"
    text = f"{what}, parameters at their values"
    if dynamics.coupling_inputs:
        text += ", coupling inputs at 0 (one node, no network)"
    text += "."
    if dynamics.number_of_modes > 1:
        text += f" One line per mode ({dynamics.number_of_modes} modes)."
    if trace.still:
        first = {
            "still": "hardly moves: its initial values are at or near an equilibrium",
            "settles": "settles on an equilibrium",
        }[trace.course]
        text += (
            f" The run from the initial values (dashed black line) {first}; the {N_STARTS} "
            "coloured runs start from states drawn in the state variables' domains."
        )
    return text


def _caption_portrait(dynamics) -> str:
    names = list(dynamics.state_variables)
    if dynamics.is_discrete and len(names) == 1:
        return "The return map: each iterate against the one before."
    if dynamics.is_discrete:
        return f"The iterates in the ({names[0]}, {names[1]}) plane (the first tenth left out)."
    if plane_kind(dynamics) == "phaseplane":
        return (
            "The phase plane over the state variables' domains: the vector field, the nullclines, "
            "the fixed points by stability and trajectories from starts drawn in the domain "
            f'(`Dynamics.from_db("{dynamics.name}").plot(kind="phaseplane")`).'
        )
    return (
        f"The run above projected on its first two state variables, {names[0]} and {names[1]}"
        + (" (first mode)" if dynamics.number_of_modes > 1 else "")
        + "."
    )


def figures_of(dynamics) -> dict[str, tuple[bytes, str]]:
    """``file name -> (PNG, caption)`` of a model's figures."""
    import warnings

    run = run_of(dynamics)
    with warnings.catch_warnings():
        # e.g. "some equilibria are not isolated" (Hopfield): the figure shows the isolated ones
        warnings.simplefilter("ignore", RuntimeWarning)
        trace = trace_of(dynamics, run)
        figures = {
            f"{dynamics.name}-timeseries.png": (
                _png(timeseries_figure(dynamics, trace, run)),
                _caption_timeseries(dynamics, trace, run),
            )
        }
        portrait = portrait_figure(dynamics, trace, run)
    if portrait is not None:
        figures[f"{dynamics.name}-portrait.png"] = (_png(portrait), _caption_portrait(dynamics))
    return figures


def _split_report(report: str) -> tuple[str, str]:
    """The report cut before its state-variable table (the figures go between)."""
    marker = "\n## State Variables"
    head, found, tail = report.partition(marker)
    return (head, found.lstrip("\n") + tail) if found else (report, "")


def model_page(name: str, figures: bool = True) -> tuple[str, dict[str, bytes]]:
    """The Markdown of one model's page and its figures (``file name -> PNG``)."""
    from brainspec import Dynamics
    from brainspec.render.markdown import dynamics_markdown

    dynamics = Dynamics.from_db(name)
    head, tail = _split_report(dynamics_markdown(dynamics, level=1))
    parts = [
        head.rstrip(),
        'Load it with `Dynamics.from_db("' + name + '")` or run it with '
        '`SimulationExperiment(dynamics="' + name + '")`; its YAML is '
        f"`brainspec/models/data/{name}.yaml` (at the end of this page).",
    ]
    pngs = {}
    if figures:
        parts.append("## Default dynamics")
        for file, (png, caption) in figures_of(dynamics).items():
            pngs[file] = png
            what = "time series" if file.endswith("-timeseries.png") else "phase portrait"
            parts.append(f"![{name}: {what}](figures/{file})\n\n{caption}")
    parts.append(tail.rstrip())
    yaml_text = dynamics.render("yaml").rstrip()
    parts.append('??? note "The YAML"\n\n    ```yaml\n' + _indent(yaml_text, 4) + "\n    ```")
    return "\n\n".join(p for p in parts if p) + "\n", pngs


def _indent(text: str, n: int) -> str:
    pad = " " * n
    return "\n".join(pad + line if line else line for line in text.splitlines())


def _first_sentence(text: str | None) -> str:
    if not text:
        return ""
    text = " ".join(text.split())
    cut = text.find(". ")
    return text if cut < 0 else text[: cut + 1]


def by_type() -> dict[str | None, list[str]]:
    """The database's model names by ``model_type`` (the order of :data:`TYPE_TITLES`)."""
    from brainspec import Dynamics

    groups: dict[str | None, list[str]] = {key: [] for key in TYPE_TITLES}
    for name in Dynamics.list_db():
        kind = Dynamics.from_db(name).model_type
        groups[kind if kind in groups else None].append(name)
    return {key: names for key, names in groups.items() if names}


def index_page() -> str:
    """The gallery's index: the models by ``model_type``, one line each."""
    from brainspec import Dynamics

    groups = by_type()
    total = sum(len(v) for v in groups.values())
    parts = [
        "# Model gallery",
        f"The {total} models of brainspec's database (`Dynamics.list_db()`, see "
        "[the model database](../guide/database.md)), one page each, generated from the model's "
        "YAML when this site is built: its equations, state variables, parameters with units, "
        "domains and descriptions, references, a time series from its initial values and its "
        "phase portrait.",
    ]
    for kind, names in groups.items():
        lines = []
        for name in names:
            d = Dynamics.from_db(name)
            system = ", a map" if d.is_discrete else ""
            states = ", ".join(f"`{s}`" for s in d.state_variables)
            lines.append(
                f"- [{name}]({name}.md) ({len(d.state_variables)} states: {states}{system}): "
                + _first_sentence(d.description)
            )
        parts += [f"## {TYPE_TITLES[kind]}", "\n".join(lines)]
    return "\n\n".join(parts) + "\n"


# -- the mkdocs hook -----------------------------------------------------------------------------
def gallery_nav() -> dict:
    """The gallery's navigation entry: the index and a section per model type."""
    sections = [{"Overview": f"{GALLERY}/index.md"}]
    for kind, names in by_type().items():
        sections.append({TYPE_TITLES[kind]: [{n: f"{GALLERY}/{n}.md"} for n in names]})
    return {"Model gallery": sections}


def on_config(config):
    """Add the gallery to the navigation, before the API reference."""
    nav = config.nav
    if nav is None:
        return config
    keys = [next(iter(entry)) if isinstance(entry, dict) else None for entry in nav]
    at = keys.index("API reference") if "API reference" in keys else len(nav)
    if "Model gallery" not in keys:
        nav.insert(at, gallery_nav())
    return config


def on_files(files, config):
    """Generate the gallery's pages and figures into the build."""
    import logging

    from mkdocs.structure.files import File

    from brainspec import Dynamics

    log = logging.getLogger("mkdocs.hooks.gallery")
    begin = time.perf_counter()
    files.append(File.generated(config, f"{GALLERY}/index.md", content=index_page()))
    for name in Dynamics.list_db():
        text, pngs = model_page(name)
        files.append(File.generated(config, f"{GALLERY}/{name}.md", content=text))
        for file, png in pngs.items():
            files.append(File.generated(config, f"{GALLERY}/figures/{file}", content=png))
    log.info(
        "model gallery: %d pages in %.1f s", len(Dynamics.list_db()), time.perf_counter() - begin
    )
    return files


def main(argv: list[str]) -> int:
    """Write one model's page and figures to a folder (default ``build/gallery``)."""
    if not argv:
        print(__doc__)
        return 2
    out = Path(argv[1] if len(argv) > 1 else "build/gallery")
    (out / "figures").mkdir(parents=True, exist_ok=True)
    begin = time.perf_counter()
    text, pngs = model_page(argv[0])
    (out / f"{argv[0]}.md").write_text(text, encoding="utf-8")
    for file, png in pngs.items():
        (out / "figures" / file).write_bytes(png)
    print(f"{argv[0]}: {len(pngs)} figures in {time.perf_counter() - begin:.2f} s -> {out}")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("MPLBACKEND", "Agg")
    sys.exit(main(sys.argv[1:]))
