"""The vector field on a grid and the nullclines of two state variables.

Both evaluate the model's generated ``dfun`` (the code every backend runs, see
:mod:`brainspec.lower.kernel`) once on whole numpy grids: no Python loop over grid points.
The other states are held at ``fixed`` values or their initial values; coupling inputs are 0
unless given in ``fixed``.

Nullclines are the zero contours of each derivative, extracted by marching squares
(:mod:`contourpy`, which matplotlib ships): curves, not an image. A nullcline along which the
derivative touches zero without changing sign (``x' = x**2``) has no crossing to find.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "v", "domain": {"lo": -1, "hi": 1}},
...                               "v": {"equation": "-x", "domain": {"lo": -1, "hi": 1}}})
>>> X, Y, U, V = vector_field(d, "x", "v", grid_n=3)
>>> U.tolist(), V.tolist()
([[-1.0, -1.0, -1.0], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]], [[1.0, -0.0, -1.0], [1.0, -0.0, -1.0], [1.0, -0.0, -1.0]])
>>> curves = nullclines(d, "x", "v", grid_n=11)
>>> [c.shape for c in curves["x"]], float(abs(curves["x"][0][:, 1]).max())  # v = 0
([(11, 2)], 0.0)
"""

from __future__ import annotations

import numpy as np
import sympy

from brainspec.analysis._system import Setting, domain_box, setting
from brainspec.errors import SpecError

__all__ = ["evaluate_field", "nullclines", "vector_field"]


def evaluate_field(st: Setting, grids: dict[str, np.ndarray]) -> list[np.ndarray]:
    """The free states' derivatives on numpy arrays (one call of the generated ``dfun``)."""
    from brainspec.backends.numpy import compile_kernel
    from brainspec.lower.kernel import KernelSpec

    prog = st.program
    dfun = compile_kernel(KernelSpec(prog, "Euler"))["dfun"]
    shape = np.broadcast_shapes(*(np.shape(g) for g in grids.values()))
    args = [grids[s] if s in grids else st.held[s] for s in prog.states]
    args += [float(st.values[sympy.Symbol(p)]) for p in prog.parameters]
    args += [float(st.values[sympy.Symbol(c)]) for c in prog.coupling_inputs]
    args.append(float(st.values[sympy.Symbol("t")]))
    with np.errstate(all="ignore"):
        out = dfun(*args)
    index = {s: i for i, s in enumerate(prog.states)}
    return [np.broadcast_to(np.asarray(out[index[s]], dtype=float), shape).copy() for s in st.free]


def _grid(dynamics, x, y, grid_n, fixed, domain):
    if x == y:
        raise SpecError(f"the two axes are both '{x}'", hint="choose two different states")
    st = setting(dynamics, (x, y), fixed)
    box = domain_box(dynamics, (x, y), domain, default=False)
    nx, ny = (grid_n, grid_n) if np.ndim(grid_n) == 0 else grid_n
    xs = np.linspace(*box[x], int(nx))
    ys = np.linspace(*box[y], int(ny))
    X, Y = np.meshgrid(xs, ys)
    return st, xs, ys, X, Y


def vector_field(dynamics, x: str, y: str, *, grid_n=20, fixed=None, domain=None):
    """The vector field of ``x`` and ``y`` on a grid over their domains.

    Parameters
    ----------
    dynamics
        The model.
    x, y
        The state variables on the horizontal and vertical axes.
    grid_n
        Grid points per axis (an int, or ``(nx, ny)``).
    fixed
        Values of the other states (default: their initial values), or of parameters and
        coupling inputs; a dict or a fixed point.
    domain
        ``name -> Range`` or ``(lo, hi)`` overriding the states' domains (one of the two is
        needed for ``x`` and ``y``).

    Returns
    -------
    X, Y, U, V : numpy.ndarray
        Each ``(ny, nx)``, as :func:`numpy.meshgrid` gives them (matplotlib's ``quiver`` and
        ``streamplot`` layout): positions and the derivatives ``dx/dt``, ``dy/dt``.
    """
    st, _, _, X, Y = _grid(dynamics, x, y, grid_n, fixed, domain)
    U, V = evaluate_field(st, {x: X, y: Y})
    return X, Y, U, V


def nullclines(dynamics, x: str, y: str, *, grid_n=200, fixed=None, domain=None):
    """The nullclines ``dx/dt = 0`` and ``dy/dt = 0`` as curves in the ``(x, y)`` plane.

    Parameters
    ----------
    dynamics, x, y, fixed, domain
        As for :func:`vector_field`.
    grid_n
        Grid points per axis for the contour extraction (an int, or ``(nx, ny)``); the curves
        are exact where the field is linear between grid points.

    Returns
    -------
    dict
        ``{x: curves, y: curves}``: for each state, a list of ``(N, 2)`` arrays of ``(x, y)``
        points along the curves where its derivative vanishes (empty when there is none).
    """
    import contourpy

    st, xs, ys, X, Y = _grid(dynamics, x, y, grid_n, fixed, domain)
    curves = {}
    for name, Z in zip((x, y), evaluate_field(st, {x: X, y: Y}), strict=True):
        if not np.any(np.isfinite(Z)) or np.all(Z == 0):
            curves[name] = []
            continue
        gen = contourpy.contour_generator(xs, ys, np.ma.masked_invalid(Z), line_type="Separate")
        curves[name] = [np.asarray(c, dtype=float) for c in gen.lines(0.0) if len(c) > 1]
    return curves
