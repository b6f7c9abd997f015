"""How a family of cycles ends: the label of each end of a cycle branch.

The labels (``END_LABELS``), written to a cycle branch's ``attrs["end_labels"]`` (its first
and its last point, ``"; "``-joined; the points themselves are orbits near the end, so their
``label`` stays empty):

- ``"hopf"``: the cycles shrink to an equilibrium at a Hopf point (where a family born at a
  Hopf point starts, and where one ends at another);
- ``"snic"``: the period grows without bound while the orbit passes through a saddle-node
  of the equilibria (a *saddle-node on an invariant circle*): a fold of the equilibrium
  branches lies on the last orbit, at the family's end parameter;
- ``"homoclinic"``: the period grows without bound while the orbit approaches a hyperbolic
  saddle (a homoclinic orbit, a collision of the cycle with the saddle);
- ``"long_period"``: the period grew without bound but no equilibrium was found on the orbit;
- ``"interval"``, ``"max_steps"``, ``"corrector_failed"``, ``"unbounded"``, ``"closed"``: the
  end of the parameter interval, the step limit, the corrector failing at ``ds_min``, a
  solution growing without bound, the family closing on itself.

A collision is judged on the last orbit: its slowest point ``x*`` (where ``|f|`` is
smallest: a long-period orbit lingers near the equilibrium it approaches). A located fold
within ``NEAR`` of the orbit's size of ``x*`` and within ``NEAR`` of the interval of the end
parameter is a SNIC; else Newton from ``x*`` finds the equilibrium there (within ``NEAR``), a
saddle-node when an eigenvalue is below ``ZERO`` times the largest, else a saddle with
eigenvalues of both signs: a homoclinic orbit.

Examples
--------
>>> reason_label("reached the end of the parameter interval")
'interval'
>>> reason_label("the cycles shrank to an equilibrium (another Hopf point)")
'hopf'
"""

from __future__ import annotations

import numpy as np

from brainspec.analysis.continuation.equilibria import equilibrium

__all__ = ["END_LABELS", "end_label", "reason_label"]

END_LABELS = {
    "hopf": "the cycles shrink to an equilibrium at a Hopf point",
    "snic": "a saddle-node on an invariant circle (SNIC), at a fold of the equilibria",
    "homoclinic": "a homoclinic orbit (the cycle collides with a saddle)",
    "long_period": "no equilibrium was found on the orbit",
    "interval": "the end of the parameter interval",
    "max_steps": "max_steps reached",
    "corrector_failed": "the corrector failed at the smallest step (ds_min)",
    "unbounded": "the solution grew without bound",
    "closed": "the family closed on itself",
}
#: a fold or an equilibrium within NEAR of the orbit's size (and of the interval) is on it
NEAR = 0.05
#: an eigenvalue below ZERO times the largest counts as zero (a saddle-node)
ZERO = 1e-2
#: a corrector failure after the period grew GREW times is judged as a collision too
GREW = 5.0

_REASONS = (
    ("shrank", "hopf"),
    ("period grew", "long_period"),
    ("end of the parameter interval", "interval"),
    ("max_steps", "max_steps"),
    ("corrector failed", "corrector_failed"),
    ("grew without bound", "unbounded"),
    ("closed on itself", "closed"),
)


def reason_label(reason: str) -> str:
    """The label of a trace's reason for ending, before a collision is judged."""
    for text, label in _REASONS:
        if text in reason:
            return label
    return reason


def end_label(system, point, reason: str, p, k: int, bounds, folds, T0: float) -> str:
    """The label of the end ``point`` (a cycle :class:`~.arclength.Point`) of a family whose
    trace ended for ``reason`` (module docstring); ``p``: every free parameter's value (the
    ``k``-th is replaced by the point's), ``folds``: the located folds ``[(x, p_k)]``,
    ``T0``: the period the family started with."""
    label = reason_label(reason)
    grew = label == "long_period" or (label == "corrector_failed" and point.u[-2] > GREW * T0)
    if not grew:
        return label
    q = np.array(p, dtype=float)
    q[k] = point.u[-1]
    X = np.asarray(point.info["orbit"])
    speed = np.linalg.norm(system.f(X.T, q), axis=0)
    x_star = X[int(np.argmin(speed))]
    size = float(np.max(X.max(axis=0) - X.min(axis=0)))
    width = float(bounds[1] - bounds[0])
    for x_fold, p_fold in folds:
        near_x = np.max(np.abs(np.asarray(x_fold) - x_star)) <= NEAR * size
        if near_x and abs(p_fold - q[k]) <= NEAR * width:
            return "snic"
    x_eq = equilibrium(system, x_star, q)
    if x_eq is None or np.max(np.abs(x_eq - x_star)) > NEAR * size:
        return "long_period"
    lam = np.linalg.eigvals(system.jac(x_eq, q))
    if np.min(np.abs(lam)) <= ZERO * np.max(np.abs(lam)):
        return "snic"
    if np.any(lam.real > 0) and np.any(lam.real < 0):
        return "homoclinic"
    return "long_period"
