"""From an experiment's :class:`~brainspec.schema.Continuation` to a ContinuationResult.

The stages:

1. the starting equilibria, polished by Newton's method: by default (``"fixed_points"``)
   every equilibrium the phase-plane analysis finds at the start of the parameter's
   interval and at its value in the model (clipped into the interval), and Newton's
   method from the initial values at the latter (an equilibrium outside the box the
   phase-plane analysis searches); with an explicit
   ``initial_state`` (a state, ``"newton"``, a time integration) the one equilibrium there, at
   the parameter's value in the model (clipped into the interval);
2. the branch through each (both directions); a start that lies on a branch already traced
   is skipped, so branches that meet (the lower and middle branch of an S at a fold) are one
   branch and no curve is drawn twice;
3. at each branch point, the other branch (up to ``MAX_BRANCHES`` branches in all);
4. at each Hopf point, the first Lyapunov coefficient (:mod:`~.lyapunov`): super- or
   subcritical;
5. with ``cycles``, the family of periodic orbits a time integration settled on (both ways
   from it), then the family born at each Hopf point (a family that ends at another Hopf
   point covers that one too; at most ``MAX_FAMILIES``); each end of a family is labelled
   (:mod:`~.ends`: a Hopf point, a SNIC, a homoclinic orbit, the interval's end, ...);
6. with ``codim2``, the curve of each fold and each Hopf point in both free parameters (a
   point that lies on a curve already traced is not traced again).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Continuation, Range
>>> d = Dynamics(state_variables={"x": {"equation": "r + x**2"}}, parameters={"r": {"value": -1.0}})
>>> exp = SimulationExperiment(dynamics=d, continuations={
...     "r": Continuation(free_parameters={"r": Range(lo=-2, hi=1)}, ds=0.05, ds_max=0.2,
...                       initial_state={"x": 1.0})})
>>> res = run_continuation(exp, "r")
>>> res.special_points
[SpecialPoint(fold (LP) at r=0)]
>>> br = res.branches[0]
>>> round(float(br.x[0]), 9), str(br.stability[0].values)  # x = sqrt(-r) at r = -2
(1.414213562, 'unstable node')
>>> round(float(br.x[-1]), 9), str(br.stability[-1].values)
(-1.414213562, 'stable node')

By default every equilibrium at the interval's start (and at the model's value) starts a
branch: here both at r = -2 lie on the one branch through the fold, which is traced once.

>>> exp.continuations["r"].initial_state = "fixed_points"
>>> [b.sizes["point"] > 10 for b in run_continuation(exp, "r").equilibria]
[True]
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from brainspec.analysis.continuation.arclength import Options
from brainspec.analysis.continuation.ends import END_LABELS, NEAR, end_label
from brainspec.analysis.continuation.equilibria import EquilibriumCurve, branch, equilibrium, switch
from brainspec.analysis.continuation.lyapunov import criticality, first_lyapunov
from brainspec.analysis.continuation.result import (
    ContinuationResult,
    SpecialPoint,
    curve_dataset,
    cycle_dataset,
    cycle_points,
    equilibrium_dataset,
)
from brainspec.analysis.continuation.start import Settled, settle
from brainspec.analysis.continuation.system import build_system
from brainspec.errors import SpecError, did_you_mean

__all__ = ["run_continuation"]

#: at most this many equilibrium branches (starts and branch switches together)
MAX_BRANCHES = 8
#: at most this many families of cycles
MAX_FAMILIES = 6
#: two points are one when they agree to CLOSE * (1 + |u|) in every coordinate
CLOSE = 1e-6

_EQUILIBRIUM_KINDS = ("fold", "hopf", "branch_point")
_CYCLE_KINDS = ("fold_of_cycles", "period_doubling", "torus")
_CURVE_KINDS = ("cusp", "bogdanov_takens")


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.max(np.abs(a - b)) <= CLOSE * (1.0 + np.max(np.abs(a))))


def _start_values(bounds, p0: float) -> list[float]:
    """The interval's start and the model's value (clipped into the interval), each once."""
    out: list[float] = []
    for v in (bounds[0], p0):
        if not any(abs(v - w) <= 1e-12 * (1.0 + abs(w)) for w in out):
            out.append(float(v))
    return out


def _at(p, value: float) -> np.ndarray:
    q = p.copy()
    q[0] = value
    return q


def _settle(experiment, spec, system, p) -> Settled:
    from brainspec.symbolic.run_time import run_time

    init = spec.initial_state
    duration = getattr(init, "duration", None)
    if duration is None:  # the experiment's, given in its time_scale: in the model's time
        duration = float(experiment.integration.duration) * run_time(experiment).factor
    settled = settle(system, system.x0, p, duration)
    if spec.cycles and settled.kind == "unsettled":
        raise SpecError(
            f"continuation '{spec.name}': a time integration of {duration:g} at "
            f"{system.free[0]} = {p[0]:g} settled neither on an equilibrium nor on a cycle",
            hint="integrate longer (initial_state: {method: time_integration, duration: ...}) "
            "or start from 'fixed_points'",
        )
    return settled


def _guesses(experiment, spec, system, p, bounds, settled):
    """``[(state, parameter value)]`` to start Newton's method from."""
    init = spec.initial_state
    if isinstance(init, dict):
        return [(system.pack(init), p[0])]
    if init == "newton":
        return [(system.x0, p[0])]
    if settled is not None and settled.kind == "equilibrium":
        return [(settled.x, p[0])]
    found = [
        (x, v)
        for v in _start_values(bounds, p[0])
        for x in _fixed_points(experiment, system, _at(p, v))
    ]
    return [*found, (system.x0, p[0])]  # and Newton from the initial values (outside the box?)


def _fixed_points(experiment, system, p) -> list[np.ndarray]:
    """Every equilibrium of one node (no coupling input), on every node."""
    from brainspec.analysis.fixedpoints import fixed_points

    held = {n: float(v) for n, v in zip(system.free, p, strict=True) if "." not in n}
    with warnings.catch_warnings():  # guesses only: a search cut short is not the user's
        warnings.simplefilter("ignore", RuntimeWarning)
        points = fixed_points(experiment.dynamics, fixed=held)
    return [
        np.repeat([fp.state[s] for s in system.states], system.n_nodes).astype(float)
        for fp in points
    ]


def _starts(experiment, spec, system, p, bounds, settled) -> list[np.ndarray]:
    """The starting points ``u = (x, parameter)``, each once."""
    found: list[np.ndarray] = []
    guesses = _guesses(experiment, spec, system, p, bounds, settled)
    for attempt in range(2):
        for guess, value in guesses:
            x = equilibrium(system, guess, _at(p, value))
            if x is None:
                continue
            u = np.append(x, value)
            if not any(_close(u, y) for y in found):
                found.append(u)
        if found or spec.initial_state != "newton" or attempt:
            break
        guesses = [(x, p[0]) for x in _fixed_points(experiment, system, p)]  # Newton failed
    if not found and not (settled is not None and settled.kind == "cycle" and spec.cycles):
        where = ", ".join(f"{v:g}" for v in _start_values(bounds, p[0]))
        raise SpecError(
            f"continuation '{spec.name}': no equilibrium found to start from at "
            f"{system.free[0]} = {where} (initial_state: {spec.initial_state!r})",
            hint="give a state near an equilibrium as initial_state, or try 'fixed_points' "
            "or 'integration'",
        )
    return found


def _lies_on(system, curve, points, u: np.ndarray) -> bool:
    """Whether the equilibrium ``u = (x, p)`` lies on the traced branch ``points``: a point of
    it, or, where the branch passes the value ``p``, the equilibrium Newton's method finds from
    the branch interpolated there (a branch that meets ``u``'s is the same curve)."""
    if any(_close(pt.u, u) for pt in points):
        return True
    P = np.array([pt.u[-1] for pt in points])
    X = np.array([pt.u[:-1] for pt in points])
    v, x = u[-1], u[:-1]
    for i in np.flatnonzero((P[:-1] - v) * (P[1:] - v) <= 0):
        if P[i] == P[i + 1]:
            continue
        w = (v - P[i]) / (P[i + 1] - P[i])
        guess = X[i] + w * (X[i + 1] - X[i])
        reach = np.max(np.abs(X[i + 1] - X[i])) + CLOSE * (1.0 + np.max(np.abs(guess)))
        if np.max(np.abs(guess - x)) > reach:
            continue
        y = equilibrium(system, guess, curve.params(u))
        if y is not None and _close(np.append(y, v), u):
            return True
    return False


def _equilibria(system, curve, starts, opts):
    raw = []
    for u in starts:
        if len(raw) >= MAX_BRANCHES:
            break
        if not any(_lies_on(system, curve, points, u) for points, _ in raw):
            raw.append(branch(curve, u, opts))
    resolved: list[np.ndarray] = []
    queue = [pt for points, _ in raw for pt in points if pt.label == "branch_point"]
    while queue and len(raw) < MAX_BRANCHES:
        bp = queue.pop(0)
        if any(_close(bp.u, r) for r in resolved):
            continue
        resolved.append(bp.u)
        found = switch(curve, bp, opts)
        if found is None:
            continue
        raw.append(found)
        for pt in found[0]:
            if pt.label != "branch_point" or any(_close(pt.u, r) for r in resolved):
                continue
            twins = [q for q in queue if _close(pt.u, q.u)]
            if twins:  # both branches through it are known
                resolved.append(pt.u)
            else:
                queue.append(pt)
    return raw


def _special(system, names, p, kind, x, index, branch_no, **extra) -> SpecialPoint:
    values = dict(zip(names, (float(v) for v in p), strict=True))
    return SpecialPoint(kind, values, system.unpack(x), branch_no, index, **extra)


def run_continuation(experiment, name: str) -> ContinuationResult:
    """Run the continuation ``experiment.continuations[name]`` (see the module docstring).

    Parameters
    ----------
    experiment
        A :class:`~brainspec.schema.SimulationExperiment`: its model (one node) or, with a
        network and a coupling, every node (delays do not matter at equilibria). Noise is
        ignored (the deterministic skeleton is continued); stimuli are not allowed.
    name
        The key of the :class:`~brainspec.schema.Continuation` in ``experiment.continuations``.

    Returns
    -------
    ContinuationResult
        ``.branches`` (equilibria, then cycles), ``.special_points``, ``.curves``, ``.plot()``.

    Raises
    ------
    SpecError
        For an unknown continuation or parameter, a model that depends on time, a map, stimuli,
        or when no starting equilibrium is found.
    """
    experiment.complete()
    if name not in experiment.continuations:
        known = list(experiment.continuations)
        raise SpecError(
            f"the experiment has no continuation '{name}'{did_you_mean(name, known)}",
            hint="choose from " + (", ".join(known) or "none (add one to continuations)"),
        )
    spec = experiment.continuations[name]
    system = build_system(experiment, spec)
    names = system.free
    bounds = [(float(r.lo), float(r.hi)) for r in spec.free_parameters.values()]
    for (lo, hi), pname in zip(bounds, names, strict=True):
        if not lo < hi:
            raise SpecError(f"continuation '{name}': the interval of '{pname}' is empty")
    opts = Options(spec.ds, spec.ds_min, spec.ds_max, spec.max_steps)
    p = system.p0.copy()
    p[0] = float(np.clip(p[0], *bounds[0]))
    if spec.codim2 and not bounds[1][0] <= p[1] <= bounds[1][1]:
        raise SpecError(
            f"continuation '{name}': {names[1]} = {p[1]:g} is outside its interval "
            f"[{bounds[1][0]:g}, {bounds[1][1]:g}]",
            hint="the codimension-2 curves start from the model's value of the second parameter",
        )
    fixed = {n: float(v) for n, v in zip(names[1:], p[1:], strict=True)}
    curve = EquilibriumCurve(system, p, bounds[0], p[0])
    init = spec.initial_state
    settled = None
    if init == "integration" or getattr(init, "method", None) == "time_integration":
        settled = _settle(experiment, spec, system, p)
    raw = _equilibria(system, curve, _starts(experiment, spec, system, p, bounds[0], settled), opts)

    branches, specials = [], []
    seen: list[tuple[str, np.ndarray]] = []
    hopfs = []
    for number, (points, reasons) in enumerate(raw):
        branches.append(equilibrium_dataset(system, names[0], points, reasons, number, fixed))
        for index, pt in enumerate(points):
            if pt.label not in _EQUILIBRIUM_KINDS:
                continue
            if any(k == pt.label and _close(pt.u, u) for k, u in seen):
                continue
            seen.append((pt.label, pt.u))
            extra = {"eigenvalues": pt.info["eigenvalues"]}
            if pt.label == "hopf":
                extra["frequency"] = _frequency(pt.info["eigenvalues"])
                extra.update(_lyapunov(system, pt.u[:-1], curve.params(pt.u)))
                hopfs.append(pt)
            specials.append(
                _special(
                    system, names, curve.params(pt.u), pt.label, pt.u[:-1], index, number, **extra
                )
            )

    if spec.cycles:
        folds = [(pt.u[:-1], pt.u[-1]) for points, _ in raw for pt in points if pt.label == "fold"]
        ctx = _Diagram(name, system, names, p, bounds[0], opts, branches, specials, fixed, folds)
        covered: list[int] = []
        if settled is not None and settled.kind == "cycle":
            covered = _orbit_cycles(ctx, settled, hopfs)
        _cycles(ctx, hopfs, covered)
    curves = []
    if spec.codim2:
        curves = _codim2(system, names, p, bounds, opts, specials)
        specials += [sp for c in curves for sp in c[1]]
        curves = [c[0] for c in curves]
    return ContinuationResult(
        name=name,
        parameters=names,
        branches=branches,
        special_points=specials,
        curves=curves,
        dynamics=experiment.dynamics,
    )


def _frequency(eigenvalues: np.ndarray) -> float:
    """``|Im λ| / 2π`` of the eigenvalue nearest the imaginary axis with ``Im λ > 0``."""
    lam = eigenvalues[eigenvalues.imag > 0]
    return float(lam[np.argmin(np.abs(lam.real))].imag / (2 * np.pi))


@dataclass
class _Diagram:
    """What the families of cycles are added to (and need)."""

    name: str
    system: object
    names: tuple
    p: np.ndarray
    bounds: tuple
    opts: Options
    branches: list
    specials: list
    fixed: dict
    folds: list


def _lyapunov(system, x, p) -> dict:
    """``lyapunov`` and ``criticality`` of the Hopf point ``(x, p)`` (empty where singular)."""
    try:
        l1, size = first_lyapunov(system, x, p, terms=True)
    except np.linalg.LinAlgError:
        return {}
    if not np.isfinite(l1):
        return {}
    return {"lyapunov": l1, "criticality": criticality(l1, size)}


def _nearest_hopf(hopfs, value: float, bounds, skip=()) -> int | None:
    """The Hopf point nearest ``value`` of the parameter (within ``NEAR`` of the interval)."""
    others = [j for j in range(len(hopfs)) if j not in skip]
    if not others:
        return None
    j = min(others, key=lambda j: abs(hopfs[j].u[-1] - value))
    return j if abs(hopfs[j].u[-1] - value) <= NEAR * (bounds[1] - bounds[0]) else None


def _orbit_cycles(ctx, settled, hopfs) -> list[int]:
    """The family through the orbit a time integration settled on; the Hopf points where it
    ends (covered: their families are this one)."""
    from brainspec.analysis.continuation.cycles import orbit_family

    system, names, p, bounds = ctx.system, ctx.names, ctx.p, ctx.bounds
    found = orbit_family(system, settled.orbit, settled.period, p, bounds, ctx.opts)
    if found is None:
        raise SpecError(
            f"continuation '{ctx.name}': the cycle of period {settled.period:g} that the time "
            f"integration settled on at {names[0]} = {p[0]:g} does not converge as a "
            "periodic orbit",
            hint="integrate longer, or continue the cycles from the Hopf points "
            "(initial_state: fixed_points)",
        )
    curve, points, reasons, _ = found
    ends = [
        end_label(system, pt, why, p, 0, bounds, ctx.folds, settled.period)
        for pt, why in ((points[0], reasons[0]), (points[-1], reasons[1]))
    ]
    covered = []
    for pt, label in zip((points[0], points[-1]), ends, strict=True):
        j = _nearest_hopf(hopfs, pt.u[-1], bounds, covered) if label == "hopf" else None
        if j is not None:
            covered.append(j)
    rows = cycle_points(curve, points, None, p, 0)
    why = "; ".join(_explain(r, e) for r, e in zip(reasons, ends, strict=True))
    _add_family(ctx, points, rows, why, ends, 0)
    return covered


def _explain(reason: str, label: str) -> str:
    """The reason a trace ended, with what a growing period turned out to be."""
    if "period grew" in reason and label in ("snic", "homoclinic", "long_period"):
        return reason.replace(" (a homoclinic orbit near?)", f": {END_LABELS[label]}")
    return reason


def _add_family(ctx, points, rows, reason, ends, offset):
    system, names, p = ctx.system, ctx.names, ctx.p
    number = len(ctx.branches)
    ctx.branches.append(cycle_dataset(system, names[0], rows, reason, number, ctx.fixed, ends))
    for index, pt in enumerate(points, start=offset):
        if pt.label not in _CYCLE_KINDS:
            continue
        cp = p.copy()
        cp[0] = pt.u[-1]
        ctx.specials.append(
            _special(
                system,
                names,
                cp,
                pt.label,
                pt.info["orbit"][0],
                index,
                number,
                period=float(pt.u[-2]),
                multipliers=pt.info["multipliers"],
                on="cycle",
            )
        )


def _cycles(ctx, hopfs, covered):
    from brainspec.analysis.continuation.cycles import cycle_family

    system, p, bounds = ctx.system, ctx.p, ctx.bounds
    families = len([b for b in ctx.branches if b.attrs["kind"] == "cycle"])
    for i, hopf in enumerate(hopfs):
        if i in covered or families >= MAX_FAMILIES:
            continue
        hp = p.copy()
        hp[0] = hopf.u[-1]
        found = cycle_family(system, hopf.u[:-1], hp, bounds, ctx.opts)
        if found is None:
            continue
        families += 1
        curve, points, reason = found
        end = end_label(system, points[-1], reason, hp, 0, bounds, ctx.folds, curve.T0)
        if end == "hopf":
            j = _nearest_hopf(hopfs, points[-1].u[-1], bounds, [i])
            if j is not None:
                covered.append(j)
        rows = cycle_points(curve, points, hopf.u[:-1], hp, 0)
        _add_family(ctx, points, rows, _explain(reason, end), ["hopf", end], 1)


def _codim2(system, names, p, bounds, opts, specials):
    from brainspec.analysis.continuation.codim2 import fold_curve, hopf_curve

    out = []
    traced: list[tuple[str, list]] = []
    for sp in [s for s in specials if s.kind in ("fold", "hopf") and s.on == "equilibrium"]:
        x = np.concatenate([np.atleast_1d(sp.state[s]) for s in system.states])
        u = np.append(x, sp.parameters[names[0]])
        kind = f"{sp.kind}_curve"
        if any(k == kind and _crosses(points, u, system.dim) for k, points in traced):
            continue
        sp_p = np.array([sp.parameters[names[0]], p[1]])
        make = fold_curve if sp.kind == "fold" else hopf_curve
        _, points, reasons = make(system, x, sp_p, bounds, opts)
        traced.append((kind, points))
        number = len(out)
        ds = curve_dataset(system, kind, names, points, reasons, number)
        found = [
            _special(system, names, pt.u[-2:], pt.label, pt.u[: system.dim], i, number, on=kind)
            for i, pt in enumerate(points)
            if pt.label in _CURVE_KINDS
        ]
        out.append((ds, found))
    return out


def _crosses(points, u: np.ndarray, n: int) -> bool:
    """Whether a curve's crossing of the second parameter's start value is at ``u = (x, p1)``."""
    return any(
        _close(u, np.append(pt.u[:n], pt.u[-2]))
        for i, pt in enumerate(points)
        if pt.label == "crossing" or i == 0
    )
