"""What a continuation returns: labelled branches (xarray), special points, and a plot.

Every branch is an :class:`xarray.Dataset` along ``point`` (in the order of the arclength),
with ``attrs["kind"]``:

- ``"equilibrium"``: the free parameter, every state (``(point, node)`` for a network), the
  Jacobian's ``eigenvalues`` (complex, ``(point, eig)``, by decreasing real part),
  ``stability`` (:func:`brainspec.analysis.classify`'s names) and ``label`` (the special
  point's kind at located points, else ``""``);
- ``"cycle"``: the free parameter, ``period``, ``<state>_max`` and ``<state>_min`` (the orbit's
  extremes), ``orbit`` (``(point, phase, variable)``: one period at equally spaced phases),
  the Floquet ``multipliers`` (trivial first), ``stability`` (``"stable"`` when every
  nontrivial multiplier is inside the unit circle, else ``"unstable"``; the first point is
  the Hopf point, ``"non-hyperbolic"``), ``label``, ``attrs["ends"]`` (why each end ended)
  and ``attrs["end_labels"]`` (what the family ends in at its first and last point:
  ``"hopf"``, ``"snic"``, ``"homoclinic"``, ``"interval"``, ...; see
  :mod:`brainspec.analysis.continuation.ends`). A family born at a Hopf point starts with
  it; one started from a time integration's orbit runs both ways from that orbit.

Codimension-2 curves (``attrs["kind"]`` ``"fold_curve"`` or ``"hopf_curve"``) are in
:attr:`ContinuationResult.curves`, with both parameters, the states and, on Hopf curves, the
``frequency``.

Examples
--------
>>> sp = SpecialPoint("hopf", {"mu": 0.0}, {"x": 0.0, "y": 0.0}, branch=0, index=3,
...                   frequency=1 / (2 * np.pi))
>>> sp
SpecialPoint(hopf (H) at mu=0, frequency=0.159155)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from brainspec.analysis.stability import classify
from brainspec.schema.base import behaviour

__all__ = ["LABELS", "ContinuationResult", "SpecialPoint"]

#: the short labels of the special points in plots
LABELS = {
    "fold": "LP",
    "hopf": "H",
    "branch_point": "BP",
    "fold_of_cycles": "LPC",
    "period_doubling": "PD",
    "torus": "NS",
    "cusp": "CP",
    "bogdanov_takens": "BT",
}
#: a cycle counts as stable when its nontrivial multipliers are below 1 - STABLE_TOL in modulus
STABLE_TOL = 1e-6
#: equally spaced phases at which a cycle's orbit is kept
ORBIT_POINTS = 101


@dataclass(frozen=True, eq=False)
class SpecialPoint:
    """A located bifurcation point.

    Attributes
    ----------
    kind
        ``"fold"``, ``"hopf"``, ``"branch_point"``; on cycles ``"fold_of_cycles"``,
        ``"period_doubling"``, ``"torus"``; on codimension-2 curves ``"cusp"``,
        ``"bogdanov_takens"``.
    parameters
        The free parameters' values there.
    state
        The state there (for a cycle, the orbit at phase 0); arrays over the nodes for networks.
    branch, index
        Where it lies: ``result.branches[branch]`` (or ``result.curves[branch]`` for
        codimension-2 points, see ``on``) at ``point = index``.
    frequency
        At a Hopf point, ``Im λ / 2π`` (cycles per unit of the model's time).
    period, multipliers
        For points on cycles.
    eigenvalues
        For points on equilibria.
    on
        ``"equilibrium"``, ``"cycle"``, ``"fold_curve"`` or ``"hopf_curve"``.
    lyapunov, criticality
        At a Hopf point of an equilibrium branch, the first Lyapunov coefficient ``l1``
        (:mod:`~brainspec.analysis.continuation.lyapunov`: normalised so that the normal form
        ``dz/dt = (μ + iω) z + c |z|² z`` has ``l1 = Re(c) / ω``) and ``"supercritical"``
        (``l1 < 0``), ``"subcritical"`` (``l1 > 0``) or ``"degenerate"``.
    """

    kind: str
    parameters: dict[str, float]
    state: dict
    branch: int
    index: int
    frequency: float | None = None
    period: float | None = None
    eigenvalues: np.ndarray | None = field(default=None, repr=False)
    multipliers: np.ndarray | None = field(default=None, repr=False)
    on: str = "equilibrium"
    lyapunov: float | None = None
    criticality: str | None = None

    @property
    def label(self) -> str:
        """The short label: LP, H, BP, LPC, PD, NS, CP, BT."""
        return LABELS.get(self.kind, self.kind)

    def __repr__(self) -> str:
        where = ", ".join(f"{k}={v:.6g}" for k, v in self.parameters.items())
        extra = f", frequency={self.frequency:.6g}" if self.frequency is not None else ""
        extra += f", period={self.period:.6g}" if self.period is not None else ""
        if self.lyapunov is not None:
            extra += f", l1={self.lyapunov:.6g}, {self.criticality}"
        return f"SpecialPoint({self.kind} ({self.label}) at {where}{extra})"


def _states(system, X: np.ndarray) -> dict:
    """Data variables of the states from ``X`` ``(points, dim)``."""
    n_s, n_n = len(system.states), system.n_nodes
    X = X.reshape(len(X), n_s, n_n)
    if n_n == 1:
        return {s: ("point", X[:, k, 0]) for k, s in enumerate(system.states)}
    return {s: (("point", "node"), X[:, k, :]) for k, s in enumerate(system.states)}


def _variables(system) -> list[str]:
    if system.n_nodes == 1:
        return list(system.states)
    return [f"{s}[{i}]" for s in system.states for i in range(system.n_nodes)]


def _labels(points) -> np.ndarray:
    return np.array([p.label if p.label in LABELS else "" for p in points], dtype=object)


def equilibrium_dataset(system, parameter, points, reasons, number, fixed) -> xr.Dataset:
    """The Dataset of an equilibrium branch (see the module docstring)."""
    u = np.array([p.u for p in points])
    eig = np.array([np.sort_complex(p.info["eigenvalues"])[::-1] for p in points])
    stability = [classify(p.info["eigenvalues"], scale=p.info["scale"]) for p in points]
    data = {parameter: ("point", u[:, -1]), **_states(system, u[:, :-1])}
    data["eigenvalues"] = (("point", "eig"), eig)
    data["stability"] = ("point", np.array(stability, dtype=object))
    data["label"] = ("point", _labels(points))
    attrs = {"kind": "equilibrium", "parameter": parameter, "branch": number}
    attrs["ends"] = "; ".join(reasons)
    attrs.update({f"fixed_{k}": v for k, v in fixed.items()})
    return xr.Dataset(data, coords={"point": np.arange(len(points))}, attrs=attrs)


def cycle_points(curve, points, hopf_x, hopf_p, k: int):
    """Per-point arrays of a cycle family, the Hopf point (zero amplitude) first (none when
    ``hopf_x`` is None: a family started from an orbit)."""
    if hopf_x is None:
        return [_cycle_row(p) for p in points]
    lam = np.linalg.eigvals(curve.system.jac(hopf_x, hopf_p))
    start = {
        "parameter": hopf_p[k],
        "period": curve.T0,
        "max": hopf_x,
        "min": hopf_x,
        "orbit": np.tile(hopf_x, (ORBIT_POINTS, 1)),
        "multipliers": np.exp(lam * curve.T0),
        "label": "hopf",
    }
    return [start, *(_cycle_row(p) for p in points)]


def _cycle_row(p) -> dict:
    return {
        "parameter": p.u[-1],
        "period": p.u[-2],
        "max": p.info["max"],
        "min": p.info["min"],
        "orbit": p.info["orbit"],
        "multipliers": p.info["multipliers"],
        "label": p.label if p.label in LABELS else "",
    }


def cycle_dataset(system, parameter, rows, reason, number, fixed, ends=None) -> xr.Dataset:
    """The Dataset of a family of cycles (see the module docstring); ``ends``: the labels of
    its first and last point (:mod:`~brainspec.analysis.continuation.ends`)."""
    mu = np.array([r["multipliers"] for r in rows])
    stable = np.all(np.abs(mu[:, 1:]) < 1 - STABLE_TOL, axis=1)
    data = {
        parameter: ("point", np.array([r["parameter"] for r in rows])),
        "period": ("point", np.array([r["period"] for r in rows])),
    }
    for key in ("max", "min"):
        for name, value in _states(system, np.array([r[key] for r in rows])).items():
            data[f"{name}_{key}"] = value
    data["orbit"] = (("point", "phase", "variable"), np.array([r["orbit"] for r in rows]))
    data["multipliers"] = (("point", "multiplier"), mu)
    stability = np.where(stable, "stable", "unstable").astype(object)
    if rows[0]["label"] == "hopf":
        stability[0] = "non-hyperbolic"  # the Hopf point: a cycle of zero amplitude
    data["stability"] = ("point", stability)
    data["label"] = ("point", np.array([r["label"] for r in rows], dtype=object))
    coords = {
        "point": np.arange(len(rows)),
        "phase": np.linspace(0.0, 1.0, ORBIT_POINTS),
        "variable": _variables(system),
    }
    attrs = {"kind": "cycle", "parameter": parameter, "branch": number, "ends": reason}
    if ends is not None:
        attrs["end_labels"] = "; ".join(ends)
    attrs.update({f"fixed_{k}": v for k, v in fixed.items()})
    return xr.Dataset(data, coords=coords, attrs=attrs)


def curve_dataset(system, kind, parameters, points, reasons, number) -> xr.Dataset:
    """The Dataset of a codimension-2 curve (``kind`` ``"fold_curve"`` or ``"hopf_curve"``)."""
    n = system.dim
    u = np.array([p.u for p in points])
    data = {parameters[0]: ("point", u[:, -2]), parameters[1]: ("point", u[:, -1])}
    data.update(_states(system, u[:, :n]))
    if kind == "hopf_curve":
        data["frequency"] = ("point", np.sqrt(np.maximum(u[:, 2 * n], 0.0)) / (2 * np.pi))
    data["label"] = ("point", _labels(points))
    attrs = {"kind": kind, "parameters": list(parameters), "curve": number}
    attrs["ends"] = "; ".join(reasons)
    return xr.Dataset(data, coords={"point": np.arange(len(points))}, attrs=attrs)


@dataclass(eq=False)
class ContinuationResult:
    """The branches, codimension-2 curves and special points of one continuation.

    Attributes
    ----------
    name
        The continuation's name.
    parameters
        The free parameters (the first is continued; both span the codimension-2 curves).
    branches
        Equilibrium branches, then cycle families (``attrs["kind"]`` tells which).
    special_points
        Every located :class:`SpecialPoint`, in the order of the branches.
    curves
        The codimension-2 curves.
    dynamics
        The model (for axis labels and units).
    """

    name: str
    parameters: tuple[str, ...]
    branches: list[xr.Dataset]
    special_points: list[SpecialPoint]
    curves: list[xr.Dataset] = field(default_factory=list)
    dynamics: object = field(default=None, repr=False)

    @property
    def parameter(self) -> str:
        """The continued parameter."""
        return self.parameters[0]

    @property
    def equilibria(self) -> list[xr.Dataset]:
        """The equilibrium branches."""
        return [b for b in self.branches if b.attrs["kind"] == "equilibrium"]

    @property
    def cycles(self) -> list[xr.Dataset]:
        """The families of periodic orbits."""
        return [b for b in self.branches if b.attrs["kind"] == "cycle"]

    def special(self, kind: str) -> list[SpecialPoint]:
        """The special points of one kind (``"fold"``, ``"hopf"``, ...)."""
        return [sp for sp in self.special_points if sp.kind == kind]

    def plot(self, variable: str | None = None, ax=None, **options):
        """Draw the bifurcation diagram of ``variable`` against the parameter; a Figure.

        Stable equilibria solid, unstable dashed, cycles as the envelope of their maximum
        and minimum, special points marked and labelled. ``variable`` may be the second free
        parameter: the codimension-2 curves in the parameter plane. Options: ``node`` (for a
        network, default 0), ``labels`` (default True), ``colors`` (equilibria, cycles),
        ``title``, ``lw``. See :func:`brainspec.plot.continuation.plot_result`.
        """
        return behaviour("ContinuationResult.plot")(self, variable, ax=ax, **options)

    def __repr__(self) -> str:
        kinds = [sp.kind for sp in self.special_points]
        counts = ", ".join(f"{k}: {kinds.count(k)}" for k in dict.fromkeys(kinds)) or "none"
        return (
            f"ContinuationResult({self.name!r} in {', '.join(self.parameters)}: "
            f"{len(self.equilibria)} equilibrium branch(es), {len(self.cycles)} cycle "
            f"family(ies), {len(self.curves)} curve(s); special points: {counts})"
        )
