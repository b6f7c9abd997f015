"""A model with some symbols held at values: the shared ground of the phase-plane analysis.

:func:`setting` resolves what is *free* (the states that are solved for or put on a grid) and the
value of everything else: model parameters (overridable), derived parameters (computed from them),
the other states (``fixed`` or their initial values), coupling inputs (0 unless given) and time
(0 unless given). Values are kept exact (rationals) for sympy and as floats for numpy.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "v"}, "v": {"equation": "-(k/m) * x"}},
...              parameters={"k": {"value": 0.5}, "m": {"value": 1.0}})
>>> s = setting(d, ("x", "v"))
>>> s.exprs
(v, -x/2)
>>> s.evaluate({"x": 2.0, "v": 0.0})
[0.0, -1.0]
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy

from brainspec.backends.numpy import vectorised
from brainspec.errors import SpecError, did_you_mean
from brainspec.lower.derivatives import jacobian, switching_functions
from brainspec.lower.program import lowered
from brainspec.symbolic.modes import parameter_value, state_entry

__all__ = ["Setting", "domain_box", "exact", "program", "setting"]


def program(dynamics):
    """The lowered program of ``dynamics`` (shared with the simulator's cache)."""
    dynamics.validate(units="off")
    return lowered(dynamics)


def exact(value) -> sympy.Expr:
    """A float as the rational number its shortest repr spells (``0.00015 -> 3/20000``)."""
    if isinstance(value, sympy.Basic):
        return value
    value = float(value)
    if not math.isfinite(value):
        raise SpecError(f"value {value} is not a finite number")
    return sympy.Rational(repr(value))


def _rationalise(expr: sympy.Expr) -> sympy.Expr:
    floats = expr.atoms(sympy.Float)
    return expr.xreplace({f: exact(float(f)) for f in floats}) if floats else expr


def _scalar(kind: str, name: str, value) -> float:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return float(arr)
    if arr.size and np.all(arr == arr.flat[0]):
        return float(arr.flat[0])
    raise SpecError(
        f"{kind} '{name}' has {arr.size} different values; phase-plane analysis needs one",
        hint=f"choose one with fixed={{'{name}': value}}",
    )


def fixed_values(fixed) -> dict[str, float]:
    """``fixed`` as a dict: a mapping, a fixed point (its ``state``) or None."""
    if fixed is None:
        return {}
    if hasattr(fixed, "state") and not isinstance(fixed, Mapping):
        fixed = fixed.state
    if not isinstance(fixed, Mapping):
        raise SpecError(
            f"fixed must be a mapping of names to values, not {type(fixed).__name__}",
            hint="write fixed={'z': 0.0}",
        )
    return dict(fixed)


@dataclass(frozen=True, eq=False)
class Setting:
    """Free states and the exact value of every other symbol (see the module docstring)."""

    dynamics: object
    program: object
    free: tuple[str, ...]
    values: dict[sympy.Symbol, sympy.Expr]
    held: dict[str, float]

    @cached_property
    def symbols(self) -> tuple[sympy.Symbol, ...]:
        """The free states as sympy symbols."""
        return tuple(sympy.Symbol(s) for s in self.free)

    @cached_property
    def exprs(self) -> tuple[sympy.Expr, ...]:
        """The right-hand sides of the free states with every other symbol replaced by its value."""
        index = {s: i for i, s in enumerate(self.program.states)}
        return tuple(
            _rationalise(self.program.full_rhs[index[s]].xreplace(self.values)) for s in self.free
        )

    @cached_property
    def jacobian_exprs(self) -> sympy.Matrix:
        """The exact Jacobian of :attr:`exprs` in the free states (almost everywhere: see
        :func:`brainspec.lower.derivatives.jacobian`)."""
        return jacobian(self.exprs, self.symbols)

    @cached_property
    def _functions(self):
        """The field and its Jacobian on numpy arrays, evaluated as a run evaluates them."""
        return (
            vectorised(self.symbols, self.exprs),
            vectorised(self.symbols, list(self.jacobian_exprs)),
        )

    @cached_property
    def _switches(self):
        """The switching functions of the field (zero where it is not smooth), on numpy."""
        found = switching_functions(self.exprs)
        return vectorised(self.symbols, found) if found else None

    def on_switch(self, z: np.ndarray, tol: float = 1e-9) -> bool:
        """Whether the point ``z`` (``(n_free,)``) lies on a switching surface of the field
        (a switching function within ``tol`` of zero, relative to the point's size)."""
        if self._switches is None:
            return False
        with np.errstate(all="ignore"):
            values = np.abs(np.array(self._switches(*z), dtype=float))
        return bool(np.any(values <= tol * (1.0 + float(np.max(np.abs(z), initial=0.0)))))

    def residual(self, z: np.ndarray) -> np.ndarray:
        """The free states' derivatives at ``z`` of shape ``(n_free, ...)`` (broadcast)."""
        with np.errstate(all="ignore"):
            out = self._functions[0](*z)
        return np.stack([np.broadcast_to(np.asarray(o, dtype=float), z.shape[1:]) for o in out])

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        """The exact Jacobian at ``z`` of shape ``(n_free, ...)``: ``(n_free, n_free, ...)``."""
        n = len(self.free)
        with np.errstate(all="ignore"):
            out = self._functions[1](*z)
        flat = [np.broadcast_to(np.asarray(o, dtype=float), z.shape[1:]) for o in out]
        return np.stack(flat).reshape(n, n, *z.shape[1:])

    def evaluate(self, point: Mapping[str, float]) -> list[float]:
        """The free states' derivatives at one point (a dict by name)."""
        z = np.array([float(point[s]) for s in self.free])
        return self.residual(z).tolist()

    def full_state(self, z) -> dict[str, float]:
        """Every state by name: the free ones from ``z``, the others at their held values."""
        given = dict(zip(self.free, (float(v) for v in z), strict=True))
        return {s: given.get(s, self.held.get(s, 0.0)) for s in self.program.states}


def setting(dynamics, free, fixed=None, *, need_time: bool = False) -> Setting:
    """Hold everything but the states ``free`` at values (see the module docstring).

    ``fixed`` maps state, parameter or coupling-input names (or ``"t"``) to values. States that
    are neither free nor fixed are held at their initial values.
    """
    prog = program(dynamics)
    if dynamics.is_discrete:
        raise SpecError(
            f"{dynamics.name}: phase-plane analysis of maps (system_type: discrete) is not "
            "available yet",
            hint="it covers continuous-time systems",
        )
    given = fixed_values(fixed)
    known = (*prog.states, *prog.model_parameters, *prog.coupling_inputs, "t")
    for name in given:
        if name not in known:
            raise SpecError(
                f"{dynamics.name}: cannot fix '{name}': it is not a state, model parameter or "
                f"coupling input{did_you_mean(name, known)}"
            )
    for name in free:
        if name not in prog.states:
            raise SpecError(
                f"{dynamics.name}: '{name}' is not a state variable"
                f"{did_you_mean(name, prog.states)}",
                hint="choose from " + ", ".join(prog.states),
            )
    if need_time and prog.uses_time and "t" not in given:
        raise SpecError(
            f"{dynamics.name} depends on time t, so it has no fixed points as such",
            hint="freeze time with fixed={'t': 0.0}",
        )
    values: dict[sympy.Symbol, sympy.Expr] = {}
    for name in prog.model_parameters:
        raw = given[name] if name in given else parameter_value(dynamics, name)
        values[sympy.Symbol(name)] = exact(_scalar("parameter", name, raw))
    for name, expr in prog.derived_parameters:
        values[sympy.Symbol(name)] = _rationalise(expr.xreplace(values))
    held: dict[str, float] = {}
    for name in prog.states:
        if name in free:
            continue
        raw = given.get(name, state_entry(dynamics, name).initial_value)
        held[name] = _scalar("state", name, raw)
        values[sympy.Symbol(name)] = exact(held[name])
    for name in prog.coupling_inputs:
        values[sympy.Symbol(name)] = exact(_scalar("input", name, given.get(name, 0.0)))
    values[sympy.Symbol("t")] = exact(_scalar("time", "t", given.get("t", 0.0)))
    return Setting(dynamics, prog, tuple(free), values, held)


def domain_box(dynamics, names, domain=None, *, default: bool) -> dict[str, tuple[float, float]]:
    """``name -> (lo, hi)`` for ``names``: from ``domain`` (Range or pair), else the state's own.

    A state without either gets, when ``default`` is true, the box
    ``initial_value ± max(1, 2·|initial_value|)`` (which holds both the initial value and 0);
    otherwise a :class:`~brainspec.SpecError` says how to set one.
    """
    given = dict(domain or {})
    for name in given:
        if name not in program(dynamics).states:
            raise SpecError(
                f"domain given for '{name}', which is not a state variable"
                f"{did_you_mean(name, program(dynamics).states)}"
            )
    box = {}
    for name in names:
        rng = given.get(name, state_entry(dynamics, name).domain)
        if rng is None:
            if not default:
                raise SpecError(
                    f"{dynamics.name}: state variable '{name}' has no domain, so there is no "
                    "region to draw",
                    hint=f"set {name}'s domain: state_variables['{name}'].domain = "
                    "Range(lo=..., hi=...) (from brainspec.schema import Range), "
                    f"or pass domain={{'{name}': (lo, hi)}}",
                )
            x0 = float(state_entry(dynamics, name).initial_value)
            half = max(1.0, 2.0 * abs(x0))
            box[name] = (x0 - half, x0 + half)
            continue
        lo, hi = (rng.lo, rng.hi) if hasattr(rng, "lo") else rng
        lo, hi = float(lo), float(hi)
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise SpecError(f"domain of '{name}' must be finite with lo <= hi, got ({lo}, {hi})")
        box[name] = (lo, hi)
    return box
