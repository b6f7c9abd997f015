"""Equilibria and their linear stability, from the eigenvalues of the exact Jacobian.

:func:`classify` names an equilibrium by the eigenvalues of its Jacobian:

=====================  ===========================================================
``"stable node"``      every eigenvalue has a negative real part, all are real
``"stable focus"``     every real part negative, some eigenvalues complex
``"unstable node"``    every real part positive, all real
``"unstable focus"``   every real part positive, some complex
``"saddle"``           real parts of both signs, none zero (saddle-foci included)
``"center"``           every eigenvalue purely imaginary and nonzero
``"non-hyperbolic"``   any other case with a zero real part (linearisation undecided)
=====================  ===========================================================

A real part counts as zero when ``|Re λ| <= rtol · ‖J‖``; an imaginary part when it is below
``max(rtol, 1e-6) · ‖J‖`` (a repeated eigenvalue splits by about that much numerically). A ``"center"`` is the linear
verdict: a nonlinear system may still spiral slowly in or out there.

Examples
--------
>>> classify([-1.0, -2.0])
'stable node'
>>> classify([0.5 + 1j, 0.5 - 1j])
'unstable focus'
>>> classify([1j, -1j])
'center'
>>> classify([0.0, -1.0])
'non-hyperbolic'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["STABILITIES", "FixedPoint", "classify"]

#: the names :func:`classify` gives, in the order the plots' legends use
STABILITIES = (
    "stable node",
    "stable focus",
    "unstable node",
    "unstable focus",
    "saddle",
    "center",
    "non-hyperbolic",
)


def classify(eigenvalues, *, scale: float | None = None, rtol: float = 1e-8) -> str:
    """The stability of an equilibrium with these Jacobian eigenvalues (see the module docstring).

    Parameters
    ----------
    eigenvalues
        The eigenvalues of the Jacobian at the equilibrium.
    scale
        The magnitude against which a real part counts as zero (the Jacobian's norm); default the
        largest eigenvalue modulus.
    rtol
        The relative tolerance for a zero real or imaginary part.
    """
    lam = np.asarray(eigenvalues, dtype=complex).ravel()
    if lam.size == 0:
        raise ValueError("no eigenvalues to classify")
    if scale is None:
        scale = float(np.max(np.abs(lam)))
    tol = rtol * max(float(scale), 1e-300)
    # a repeated eigenvalue of a defective matrix splits by ~sqrt(machine epsilon) numerically
    im_tol = max(tol, 1e-6 * float(scale))
    re, im = lam.real, lam.imag
    zero = np.abs(re) <= tol
    if zero.any():
        if zero.all() and np.all(np.abs(im) > im_tol):
            return "center"
        return "non-hyperbolic"
    oscillating = bool(np.any(np.abs(im) > im_tol))
    if np.all(re < 0):
        return "stable focus" if oscillating else "stable node"
    if np.all(re > 0):
        return "unstable focus" if oscillating else "unstable node"
    return "saddle"


@dataclass(frozen=True, eq=False)
class FixedPoint:
    """One equilibrium.

    Attributes
    ----------
    state
        Every state variable's value by name (held ones included).
    eigenvalues
        The eigenvalues of the Jacobian of the solved states, a complex array.
    stability
        One of :data:`STABILITIES` (see :func:`classify`).
    jacobian
        The exact Jacobian of the solved states evaluated there.
    solved
        The names of the solved states (the others were held fixed).
    method
        ``"symbolic"`` (sympy) or ``"newton"`` (numerical root finding).
    smooth
        False for an equilibrium on a switching surface of the field (where a ``heaviside``,
        ``abs``, ``sign``, ``min``/``max``, ``floor``, ``mod`` or a condition switches): the
        field is not differentiable there, so the Jacobian, the eigenvalues and the stability
        are those of one side (the almost-everywhere derivative), not a linearisation.
    """

    state: dict[str, float]
    eigenvalues: np.ndarray
    stability: str
    jacobian: np.ndarray
    solved: tuple[str, ...]
    method: str
    smooth: bool = True

    @property
    def stable(self) -> bool:
        """True when every eigenvalue has a negative real part (asymptotically stable)."""
        return self.stability in ("stable node", "stable focus")

    def __repr__(self) -> str:
        where = ", ".join(f"{k}={v:.6g}" for k, v in self.state.items())
        edge = "" if self.smooth else ", on a switching surface"
        return f"FixedPoint({where}, stability={self.stability!r}{edge})"
