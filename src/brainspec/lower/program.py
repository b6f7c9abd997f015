"""Lowering: a validated specification becomes one backend-neutral :class:`Program`.

The program is what every backend prints into code; no backend reads the specification.
It holds, in evaluation order:

- the state vector, the runtime parameter vector (model parameters, then derived parameters,
  which are evaluated once per run from the others), the coupling inputs;
- the right-hand sides with user functions inlined and common subexpressions eliminated
  (``assignments`` then ``derivatives``), and the derived variables as extra outputs;
- the multiplicative noise expressions ``g(X)``, when the noise has them;
- the exact Jacobian of the vector field (computed on first use).

Parameter and initial values are *not* part of a program: they are runtime data, so changing them
never recompiles anything. :attr:`Program.key` (:func:`structure_key`) identifies the structure
for caches.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "v"}, "v": {"equation": "-(k/m) * x"}},
...              parameters={"k": {"value": 1.0}, "m": {"value": 2.0}})
>>> prog = lower(d)
>>> prog.states, prog.parameters
(('x', 'v'), ('k', 'm'))
>>> prog.jacobian
Matrix([
[   0, 1],
[-k/m, 0]])
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass, field
from functools import cached_property
from graphlib import TopologicalSorter

import sympy
from sympy.core.function import AppliedUndef

from brainspec.errors import refuse_deep_nesting
from brainspec.lower.derivatives import jacobian
from brainspec.schema.base import data_of
from brainspec.symbolic.model import TIME, ParsedDynamics
from brainspec.symbolic.modes import mode_expressions, parameter_shape
from brainspec.symbolic.parse import called_functions, free_names
from brainspec.symbolic.scale import scaled_model

__all__ = [
    "MAX_PROGRAMS",
    "SMALL_FUNCTION_OPS",
    "Program",
    "Temporary",
    "canonical",
    "lower",
    "lowered",
    "program_of",
    "structure_key",
]

#: user functions with at most this many operations (and no calls) are inlined where called
SMALL_FUNCTION_OPS = 12


class Temporary(sympy.Symbol):
    """A common subexpression of the lowering (``_t0``, ``_t1``...): a symbol of its own class,
    so that it never equals a user's symbol of the same name and prints as itself in code."""


@dataclass(frozen=True)
class Program:
    """The backend-neutral form of a model (see the module docstring).

    Attributes
    ----------
    functions
        ``(name, arguments, body)`` of the user functions; the parameters a body uses are
        appended to its arguments, and every call passes them.
    assignments
        ``(symbol, expression)`` in evaluation order: the common subexpressions and the derived
        variables, shared by derivatives, outputs and noise.
    derivatives
        One expression per state (in terms of states, parameters, inputs, time, assignments).
    outputs
        ``name -> expression`` of derived variables, for recording.
    noise
        ``g(X)`` per state for multiplicative noise, else ``None`` (additive or no noise).
    """

    name: str = field(compare=False)  # for messages only: a renamed model reuses its kernels
    states: tuple[str, ...]
    parameters: tuple[str, ...]
    model_parameters: tuple[str, ...]
    derived_parameters: tuple[tuple[str, sympy.Expr], ...]
    coupling_inputs: tuple[str, ...]
    functions: tuple[tuple[str, tuple[sympy.Symbol, ...], sympy.Expr], ...]
    assignments: tuple[tuple[sympy.Symbol, sympy.Expr], ...]
    derivatives: tuple[sympy.Expr, ...]
    outputs: tuple[tuple[str, sympy.Expr], ...]
    noise: tuple[sympy.Expr, ...] | None
    parsed: ParsedDynamics = field(repr=False, compare=False)
    discrete: bool = False
    uses_time: bool = False

    @cached_property
    def full_rhs(self) -> tuple[sympy.Expr, ...]:
        """The right-hand sides with functions inlined and derived variables substituted:
        expressions of states, parameters, inputs and time only (computed on first use)."""
        funcs = self.parsed.functions
        dv_full: dict[sympy.Symbol, sympy.Expr] = {}
        for name, expr in self.parsed.derived_variables.items():
            dv_full[sympy.Symbol(name)] = _inline_functions(expr, funcs).xreplace(dv_full)
        return tuple(
            _inline_functions(self.parsed.equations[s], funcs).xreplace(dv_full)
            for s in self.states
        )

    @cached_property
    def key(self) -> str:
        """:func:`structure_key` of the program (not of parameter or initial values)."""
        return structure_key(self)

    @cached_property
    def jacobian(self) -> sympy.Matrix:
        """The exact Jacobian ``d f_i / d x_j`` of the vector field, almost everywhere (see
        :func:`brainspec.lower.derivatives.jacobian`)."""
        return jacobian(self.full_rhs, [sympy.Symbol(s) for s in self.states])

    @property
    def time_symbol(self) -> sympy.Symbol:
        """The symbol of time in the expressions."""
        return sympy.Symbol(TIME)

    def describe(self) -> str:
        """The program as readable pseudo-code (what every backend prints).

        Examples
        --------
        >>> from brainspec import Dynamics
        >>> d = Dynamics(state_variables={"x": {"equation": "-a*x"}}, parameters={"a": {"value": 1}})
        >>> print(lower(d).describe())
        program Dynamics: states (x), parameters (a)
        dx = -a*x
        """
        from brainspec.symbolic.printing import to_text

        lines = [
            f"program {self.name}: states ({', '.join(self.states)}), "
            f"parameters ({', '.join(self.parameters)})"
        ]
        if self.coupling_inputs:
            lines.append(f"inputs ({', '.join(self.coupling_inputs)})")
        lines += [f"{n} = {to_text(e)}  # derived parameter" for n, e in self.derived_parameters]
        lines += [
            f"{n}({', '.join(a.name for a in args)}) = {to_text(body)}"
            for n, args, body in self.functions
        ]
        lines += [f"{s} = {to_text(e)}" for s, e in self.assignments]
        lines += [
            f"d{s} = {to_text(e)}" for s, e in zip(self.states, self.derivatives, strict=True)
        ]
        lines += [f"{n} = {to_text(e)}  # output" for n, e in self.outputs]
        if self.noise is not None:
            lines += [f"g_{s} = {to_text(e)}" for s, e in zip(self.states, self.noise, strict=True)]
        return "\n".join(lines)


def structure_key(obj, *also) -> str:
    """The cache key of a lowered object: a hash of everything that shapes the code made from it.

    ``obj`` is a frozen dataclass (a :class:`Program`, a coupling or stimulus term, a kernel
    spec...); every field that takes part in its equality goes in (a field added later does
    too), sympy expressions as ``srepr`` (exact: floats with all their digits, symbols with their
    class and assumptions), nested objects with a ``key`` by that key, and brainspec's version.
    Every compile cache (in memory, on disk, on Dask workers) keys by it. ``also`` are further
    objects described into the key (a kernel's method tableau).

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> one = lower(Dynamics(state_variables={"x": {"equation": "-x + 0.1"}}))
    >>> two = lower(Dynamics(state_variables={"x": {"equation": "-x + 0.1000000000000001"}}))
    >>> one.key == structure_key(one), one.key == two.key
    (True, False)
    """
    from brainspec._version import __version__

    text = f"brainspec {__version__}: {_describe(obj, top=True)}"
    text += "".join(f"; {_describe(extra)}" for extra in also)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _describe(obj, top: bool = False) -> str:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        if not top and hasattr(obj, "key"):
            return f"{type(obj).__name__}<{obj.key}>"
        parts = (
            f"{f.name}={_describe(getattr(obj, f.name))}"
            for f in dataclasses.fields(obj)
            if f.compare
        )
        return f"{type(obj).__name__}({', '.join(parts)})"
    if isinstance(obj, sympy.Basic):
        return sympy.srepr(obj)
    if isinstance(obj, (tuple, list)):
        return f"({', '.join(_describe(o) for o in obj)})"
    if isinstance(obj, dict):
        return f"{{{', '.join(f'{_describe(k)}: {_describe(v)}' for k, v in obj.items())}}}"
    return repr(obj)


def _inline_functions(expr: sympy.Expr, functions: dict) -> sympy.Expr:
    """Replace calls of user functions by their bodies (repeatedly: functions may call others)."""
    for _ in range(len(functions) + 1):
        applied = [f for f in expr.atoms(AppliedUndef) if f.func.__name__ in functions]
        if not applied:
            return expr
        mapping = {}
        for call in applied:
            args, body = functions[call.func.__name__]
            mapping[call] = body.xreplace(dict(zip(args, call.args, strict=True)))
        expr = expr.xreplace(mapping)
    return expr


def _function_parameters(parsed: ParsedDynamics) -> dict[str, tuple[sympy.Symbol, ...]]:
    """The parameters each user function's body uses, its callees' included, in model order."""
    params = list(parsed.parameters) + list(parsed.derived_parameters)
    direct = {
        name: free_names(body) - {a.name for a in args}
        for name, (args, body) in parsed.functions.items()
    }
    calls = {name: called_functions(body) for name, (_, body) in parsed.functions.items()}
    used: dict[str, tuple[sympy.Symbol, ...]] = {}
    for name in parsed.functions:
        names, todo, seen = set(direct[name]), list(calls[name]), {name}
        while todo:
            callee = todo.pop()
            if callee not in seen:
                seen.add(callee)
                names |= direct[callee]
                todo += calls[callee]
        used[name] = tuple(sympy.Symbol(p) for p in params if p in names)
    return used


def _pass_parameters(expr: sympy.Expr, used: dict) -> sympy.Expr:
    """Every call ``f(a)`` becomes ``f(a, p1, p2)``: the parameters f's body reads."""
    return expr.replace(
        lambda e: isinstance(e, AppliedUndef) and e.func.__name__ in used,
        lambda e: e.func(*e.args, *used[e.func.__name__]),
    )


def _in_order(assignments: dict[sympy.Symbol, sympy.Expr]) -> tuple:
    """Assignments sorted so that each comes after the ones it reads."""
    deps = {s: e.free_symbols & set(assignments) for s, e in assignments.items()}
    return tuple((s, assignments[s]) for s in TopologicalSorter(deps).static_order())


@refuse_deep_nesting
def lower(spec, noise_expression: str | None = None) -> Program:
    """Lower a :class:`~brainspec.schema.Dynamics` (or an experiment's) into a :class:`Program`.

    Derived variables stay named assignments and user functions stay functions, so the program
    grows with the model, not with its fully expanded expressions; only small leaf functions
    (at most ``SMALL_FUNCTION_OPS`` operations, calling no other function) are inlined.
    ``noise_expression`` is the multiplicative noise ``g(X)`` (the experiment's
    ``integration.noise.expression``); when given for an experiment it is read from there.
    """
    dynamics = getattr(spec, "dynamics", spec)
    integration = getattr(spec, "integration", None)
    if noise_expression is None and integration is not None and integration.noise is not None:
        noise_expression = integration.noise.expression
    # the scalar form with every term in the model's unit system (the same expressions when
    # the units are consistent; see brainspec.symbolic.scale)
    parsed: ParsedDynamics = scaled_model(dynamics).parsed
    funcs = parsed.functions
    # small leaf functions (a sigmoid) are inlined: a call costs more than their arithmetic
    small = {
        name: funcs[name]
        for name, (_, body) in funcs.items()
        if not called_functions(body) and sympy.count_ops(body) <= SMALL_FUNCTION_OPS
    }
    kept = {name: f for name, f in funcs.items() if name not in small}
    used = {n: p for n, p in _function_parameters(parsed).items() if n in kept}

    def prepare(expr: sympy.Expr) -> sympy.Expr:
        return _pass_parameters(_inline_functions(expr, small), used)

    derived_params = tuple(
        (name, canonical(_inline_functions(expr, funcs)))
        for name, expr in parsed.derived_parameters.items()
    )
    functions = tuple(
        (name, (*args, *used[name]), canonical(prepare(body)))
        for name, (args, body) in kept.items()
    )
    dv_names = [sympy.Symbol(n) for n in parsed.derived_variables]
    dv_exprs = [prepare(e) for e in parsed.derived_variables.values()]
    rhs = [prepare(parsed.equations[s]) for s in parsed.states]
    noise = None
    if noise_expression:
        noise = [prepare(e) for e in _noise_expressions(dynamics, noise_expression)]

    targets = [canonical(e) for e in rhs + dv_exprs + list(noise or ())]
    temps = sympy.numbered_symbols("_t", cls=Temporary)
    replacements, reduced = sympy.cse(targets, symbols=temps, optimizations="basic")
    replacements = [(t, canonical(e)) for t, e in replacements]
    reduced = [canonical(e) for e in reduced]
    n, m = len(rhs), len(dv_exprs)
    assignments = dict(replacements)
    assignments.update(zip(dv_names, reduced[n : n + m], strict=True))
    return Program(
        name=dynamics.name,
        states=parsed.states,
        parameters=parsed.parameters + tuple(name for name, _ in derived_params),
        model_parameters=parsed.parameters,
        derived_parameters=derived_params,
        coupling_inputs=parsed.coupling_inputs,
        functions=functions,
        assignments=_in_order(assignments),
        derivatives=tuple(reduced[:n]),
        outputs=tuple((sym.name, sym) for sym in dv_names),
        noise=tuple(reduced[n + m :]) if noise is not None else None,
        parsed=parsed,
        discrete=dynamics.is_discrete,
        uses_time=parsed.uses_time,
    )


def canonical(expr: sympy.Expr) -> sympy.Expr:
    """``expr`` with the terms of every sum and the factors of every product in one order
    (sympy's sort key, then the terms' own canonical text), however it was built: sympy's
    rewriting (``cse``, substitutions) keeps terms in orders that follow Python's per-process
    string hashing, which would give each process (each Dask worker) another kernel text, key and
    rounding. Nothing is re-evaluated.

    Examples
    --------
    >>> x, y = sympy.symbols("x y")
    >>> one = sympy.Add(sympy.Mod(y, 2), 10 * sympy.Mod(x, 3), evaluate=False)
    >>> two = sympy.Add(10 * sympy.Mod(x, 3), sympy.Mod(y, 2), evaluate=False)
    >>> one.args == two.args, canonical(one).args == canonical(two).args
    (False, True)
    """
    if not expr.args:
        return expr
    args = [canonical(a) for a in expr.args]
    if isinstance(expr, (sympy.Add, sympy.Mul)):
        args.sort(key=lambda a: (sympy.default_sort_key(a), sympy.srepr(a)))
        return expr.func(*args, evaluate=False)
    return expr.func(*args)


def _noise_expressions(dynamics, text: str) -> list[sympy.Expr]:
    """Parse ``g(X)``: the same expression for every state."""
    from brainspec.symbolic.parse import parse_expression

    parsed = dynamics.parsed()
    known = set(parsed.states) | set(parsed.parameters) | set(parsed.derived_parameters)
    known |= set(parsed.derived_variables) | set(parsed.coupling_inputs) | {TIME}
    expr = parse_expression(
        text,
        known=known,
        functions={k: len(a) for k, (a, _) in parsed.functions.items()},
        where="integration.noise.expression",
    )
    per_mode = mode_expressions(dynamics, expr, "integration.noise.expression")
    return [e for _ in parsed.states for e in per_mode]


# -- the cache of lowered programs -------------------------------------------------------------
_PROGRAMS: dict[str, Program] = {}
#: how many lowered programs are kept (oldest dropped first)
MAX_PROGRAMS = 128
#: the fields of a model that never shape its program: runtime values and prose (every other
#: field does, so one added later keys the cache too)
_VALUE_FIELDS = frozenset(
    {"value", "default", "initial_value", "description", "label", "references", "model_type"}
)


def _structure(dynamics) -> dict:
    """What a program depends on: the model's data without its values and prose."""

    def fields(entry):
        return {k: v for k, v in entry.items() if k not in _VALUE_FIELDS}

    data = fields(data_of(dynamics))
    for section, entries in data.items():  # name -> entry: drop the entries' value fields
        if isinstance(entries, dict):
            data[section] = {
                name: fields(entry) if isinstance(entry, dict) else entry
                for name, entry in entries.items()
            }
    modes = dynamics.number_of_modes
    for name, p in dynamics.parameters.items():  # scalar, per mode or matrix: other programs
        data.setdefault("parameters", {}).setdefault(name, {})["shape"] = parameter_shape(
            p.value, modes
        )
    return data


def program_of(experiment) -> Program:
    """The lowered program of an experiment (its dynamics and noise expression), from the
    cache of :func:`lowered`."""
    noise = experiment.integration.noise
    return lowered(experiment.dynamics, noise.expression if noise is not None else None)


def lowered(dynamics, noise_expression: str | None = None) -> Program:
    """The lowered program of ``dynamics``, cached on its structure (equations, names, noise
    expression), so runs that differ only in values lower once."""
    key = json.dumps([_structure(dynamics), noise_expression])
    if key not in _PROGRAMS:
        if len(_PROGRAMS) >= MAX_PROGRAMS:
            _PROGRAMS.pop(next(iter(_PROGRAMS)))
        _PROGRAMS[key] = lower(dynamics, noise_expression=noise_expression)
    return _PROGRAMS[key]
