"""The Jacobian and the fixed points (equilibria) of a model, with their stability.

:func:`fixed_points` finds every equilibrium in a box of state space:

- *symbolically* when every right-hand side is a polynomial or rational function of the solved
  states (after substituting parameter values as exact rationals) and the system is small (Bézout
  bound at most ``max_degree``); ``sympy.solve`` then runs under a time limit (``timeout``
  seconds, enforced with ``SIGALRM`` where the platform and thread allow it);
- otherwise, or when that fails or runs out of time, *numerically*: Newton's method with the
  exact Jacobian from a grid of starts, plus a bounded solve in every grid cell that brackets a
  zero, polished with :func:`scipy.optimize.root` and deduplicated (see
  :mod:`brainspec.analysis._newton`).

Each equilibrium is classified from the eigenvalues of the exact Jacobian of the solved states
(:func:`brainspec.analysis.stability.classify`).

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "x - x**3"}, "y": {"equation": "-y"}})
>>> for p in fixed_points(d, domain={"x": (-2, 2), "y": (-1, 1)}):
...     print(p.state, p.stability)
{'x': -1.0, 'y': 0.0} stable node
{'x': 0.0, 'y': 0.0} saddle
{'x': 1.0, 'y': 0.0} stable node
"""

from __future__ import annotations

import math
import signal
import threading
import warnings
from contextlib import contextmanager

import numpy as np
import sympy

from brainspec.analysis._newton import search, search_sampled, unique
from brainspec.analysis._system import domain_box, fixed_values, program, setting
from brainspec.analysis.stability import FixedPoint, classify
from brainspec.errors import SpecError, did_you_mean
from brainspec.symbolic.modes import state_entry

__all__ = ["fixed_points", "jacobian"]


def jacobian(dynamics, at=None, **fixed):
    """The exact Jacobian ``d f_i / d x_j`` of the model's vector field.

    Parameters
    ----------
    dynamics
        The model.
    at
        ``None`` for the symbolic matrix; a state (dict by name, or a fixed point) for its value.
        States missing from ``at`` take their ``fixed`` or initial values.
    **fixed
        Values of states, parameters or coupling inputs to substitute (parameters otherwise take
        the model's values when ``at`` is given, and stay symbols when it is not).

    Returns
    -------
    sympy.Matrix or numpy.ndarray
        ``n_states x n_states``, rows and columns in state-variable order.

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> d = Dynamics(state_variables={"x": {"equation": "v"}, "v": {"equation": "-(k/m) * x"}},
    ...              parameters={"k": {"value": 4.0}, "m": {"value": 1.0}})
    >>> jacobian(d)
    Matrix([
    [   0, 1],
    [-k/m, 0]])
    >>> jacobian(d, m=2)
    Matrix([
    [   0, 1],
    [-k/2, 0]])
    >>> jacobian(d, at={"x": 0.0, "v": 0.0}).tolist()
    [[0.0, 1.0], [-4.0, 0.0]]
    """
    prog = program(dynamics)
    if at is None:
        known = (*prog.states, *prog.parameters, *prog.coupling_inputs, "t")
        for name in fixed:
            if name not in known:
                raise SpecError(f"cannot substitute '{name}'{did_you_mean(name, known)}")
        subs = {sympy.Symbol(k): sympy.sympify(v) for k, v in fixed.items()}
        return prog.jacobian.xreplace(subs) if subs else prog.jacobian
    point = fixed_values(at)
    for name in point:
        if name not in prog.states:
            raise SpecError(
                f"at: '{name}' is not a state variable{did_you_mean(name, prog.states)}"
            )
    held = {k: v for k, v in fixed.items() if k not in prog.states}
    st = setting(dynamics, prog.states, held)
    z = np.array(
        [
            float(point.get(s, fixed.get(s, state_entry(dynamics, s).initial_value)))
            for s in prog.states
        ]
    )
    return st.jacobian(z[:, None])[..., 0]


class _Timeout(BaseException):
    """Raised by the alarm; a BaseException so that no ``except Exception`` in sympy eats it."""


@contextmanager
def _time_limit(seconds: float | None):
    usable = (
        seconds is not None
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
        and signal.getitimer(signal.ITIMER_REAL)[0] == 0
    )
    if not usable:
        yield
        return

    def _alarm(signum, frame):
        raise _Timeout

    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _solve_symbolic(st, timeout: float | None, max_degree: int):
    """``(points, continua)``: the real isolated solutions, and the solutions that are curves.

    ``points`` is ``None`` when sympy is not to be tried or gives no answer in time.
    """
    syms = list(st.symbols)
    numerators, denominators = [], []
    for expr in st.exprs:
        if expr.free_symbols - set(syms) or not expr.is_rational_function(*syms):
            return None, []
        num, den = sympy.together(expr).as_numer_denom()
        numerators.append(sympy.expand(num))
        denominators.append(den)
    degrees = [sympy.Poly(n, *syms).total_degree() for n in numerators]
    if math.prod(max(1, deg) for deg in degrees) > max_degree:
        return None, []
    try:
        with _time_limit(timeout):
            solutions = sympy.solve(numerators, syms, dict=True)
    except _Timeout:
        return None, []
    except (NotImplementedError, ValueError, TypeError, ZeroDivisionError):
        return None, []
    points, continua = [], []
    for sol in solutions:
        if set(sol) != set(syms) or any(v.free_symbols for v in sol.values()):
            continua.append(sol)
            continue
        values = [complex(sympy.N(sol[s], 30)) for s in syms]
        if any(abs(v.imag) > 1e-12 * (1 + abs(v.real)) for v in values):
            continue
        if any(sympy.N(d.xreplace(sol), 30) == 0 for d in denominators):
            continue
        points.append(np.array([v.real for v in values]))
    return points, continua


#: above this many grid starts (3**9 for the default grid), Newton starts from Sobol points
MAX_GRID_STARTS = 10_000
#: how many Sobol starts replace the grid in many dimensions
SAMPLED_STARTS = 2048


def _default_grid(d: int) -> int:
    """Grid points per dimension for the numerical search (about 2,000 starts in all)."""
    return {1: 201, 2: 41, 3: 13}.get(d, max(3, round(2000 ** (1 / d))))


def fixed_points(
    dynamics,
    domain=None,
    *,
    fixed=None,
    method: str = "auto",
    grid_n: int | None = None,
    timeout: float | None = 2.0,
    max_degree: int = 64,
    rtol: float = 1e-8,
    tol: float = 1e-6,
) -> list[FixedPoint]:
    """Every equilibrium in the box of the state variables' domains, with its stability.

    Parameters
    ----------
    dynamics
        The model (continuous time; autonomous, or time frozen with ``fixed={"t": ...}``).
    domain
        ``name -> Range`` or ``(lo, hi)``, overriding the state variables' own domains. A state
        with neither is searched in ``initial_value ± max(1, 2·|initial_value|)``.
    fixed
        States held at values (a 2-D slice of a bigger model; a dict or a :class:`FixedPoint`),
        and parameter or coupling-input values overriding the model's. The other states are solved.
    method
        ``"auto"`` (symbolic where possible, else numerical), ``"symbolic"`` (an error when not
        possible) or ``"newton"``.
    grid_n
        Grid points per solved state for the numerical search (default: about 2,000 starts;
        beyond 8 solved states, where even 3 points per state make too big a grid, Newton
        starts from 2,048 Sobol points of the box instead, without the grid's bracketing).
    timeout
        Seconds allowed for ``sympy.solve`` (``None``: no limit).
    max_degree
        Largest Bézout bound (product of the equations' degrees) tried symbolically.
    rtol
        Relative tolerance for a zero real part of an eigenvalue (see ``classify``).
    tol
        Two equilibria closer than ``tol`` times the box size in every coordinate are one.

    Returns
    -------
    list of FixedPoint
        Sorted by the solved states' values; ``.state``, ``.eigenvalues``, ``.stability``.

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> d = Dynamics(state_variables={"x": {"equation": "v"},
    ...                               "v": {"equation": "-k*x - c*v + g"}},
    ...              parameters={"k": {"value": 1.0}, "c": {"value": 0.5}, "g": {"value": 2.0}})
    >>> [p] = fixed_points(d, domain={"x": (0, 5)})  # v: the default box, -1 to 1
    >>> p.state, p.stability, p.method
    ({'x': 2.0, 'v': 0.0}, 'stable focus', 'symbolic')
    """
    if method not in ("auto", "symbolic", "newton"):
        raise SpecError(f"unknown method '{method}'", hint="choose auto, symbolic or newton")
    given = fixed_values(fixed)
    prog = program(dynamics)
    free = tuple(s for s in prog.states if s not in given)
    if not free:
        raise SpecError("every state is fixed, so there is nothing to solve for")
    st = setting(dynamics, free, given, need_time=True)
    box = domain_box(dynamics, free, domain, default=True)
    for name, expr in zip(free, st.exprs, strict=True):
        if expr == 0:
            raise SpecError(
                f"{dynamics.name}: d{name}/dt is 0 everywhere, so every value of '{name}' is an "
                "equilibrium",
                hint=f"hold it with fixed={{'{name}': value}}",
            )
    lo = np.array([box[s][0] for s in free])
    hi = np.array([box[s][1] for s in free])
    width = np.where(hi > lo, hi - lo, 1.0)

    key = (st.symbols, st.exprs, tuple(lo), tuple(hi), method, grid_n, timeout, max_degree)
    if key not in _SOLVED:
        if len(_SOLVED) >= 64:
            _SOLVED.pop(next(iter(_SOLVED)))
        _SOLVED[key] = _solve(st, dynamics.name, lo, hi, method, grid_n, timeout, max_degree)
    points, used = _SOLVED[key]
    slack = 1e-9 * width
    points = [p for p in points if np.all((p >= lo - slack) & (p <= hi + slack))]
    points = unique(points, width, tol)
    points.sort(key=tuple)
    result = []
    for p in points:
        J = st.jacobian(p[:, None])[..., 0]
        if not np.all(np.isfinite(J)):
            continue
        eig = np.linalg.eigvals(J).astype(complex)
        stability = classify(eig, scale=float(np.linalg.norm(J)), rtol=rtol)
        smooth = not st.on_switch(p)
        p = np.where(np.abs(p) <= 1e-14 * width, 0.0, p)  # print -0.0 and 1e-17 as 0
        result.append(FixedPoint(st.full_state(p), eig, stability, J, free, used, smooth))
    return result


#: solver results by (symbols, expressions, box, options), oldest dropped first
_SOLVED: dict = {}


def _solve(st, name, lo, hi, method, grid_n, timeout, max_degree):
    """``(points, method used)``: every zero found, not yet filtered to the box."""
    points, used = None, "symbolic"
    if method != "newton":
        points, continua = _solve_symbolic(st, timeout, max_degree)
        if continua:
            curves = "; ".join(", ".join(f"{k} = {v}" for k, v in c.items()) for c in continua)
            warnings.warn(
                f"{name}: some equilibria are not isolated ({curves}, a continuum); only the "
                "isolated ones are reported",
                RuntimeWarning,
                stacklevel=3,
            )
        if points is None and method == "symbolic":
            raise SpecError(
                f"{name}: the equilibria cannot be solved symbolically (the right-hand "
                "sides are not polynomial or rational, the system is too large, or sympy ran "
                "out of time)",
                hint="use method='auto' or 'newton'",
            )
    if points is None:
        used = "newton"
        if grid_n is None and _default_grid(len(lo)) ** len(lo) > MAX_GRID_STARTS:
            points = search_sampled(st.residual, st.jacobian, lo, hi, SAMPLED_STARTS)
        else:
            points = search(st.residual, st.jacobian, lo, hi, grid_n or _default_grid(len(lo)))
    return [np.asarray(p, dtype=float) for p in points], used
