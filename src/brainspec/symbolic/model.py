"""A whole model's equations, parsed and checked: the symbol table and evaluation order.

:func:`parse_dynamics` is the single place where a :class:`~brainspec.schema.Dynamics` becomes
sympy. It checks every rule of the specification that needs the equations (undefined names,
duplicate names, cycles, arity of user functions, the time symbol) and returns a
:class:`ParsedDynamics` that the renderers, the unit check and the lowering step share.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "v"}, "v": {"equation": "-(k/m) * x"}},
...              parameters={"k": {"value": 1.0}, "m": {"value": 2.0}})
>>> p = parse_dynamics(d)
>>> p.equations
{'x': v, 'v': -k*x/m}
"""

from __future__ import annotations

import json
import keyword
import unicodedata
from dataclasses import dataclass
from graphlib import CycleError, TopologicalSorter
from typing import TYPE_CHECKING

import sympy

from brainspec.errors import SpecError
from brainspec.schema.base import data_of
from brainspec.symbolic.modes import MODE_FUNCTIONS
from brainspec.symbolic.parse import called_functions, free_names, parse_expression

if TYPE_CHECKING:
    from brainspec.schema.dynamics import Dynamics

__all__ = [
    "SOFT_KEYWORDS",
    "TIME",
    "ParsedDynamics",
    "name_problem",
    "parse_dynamics",
    "parse_scalar",
]

#: the name of time in equations of non-autonomous models
TIME = "t"

#: Python's soft keywords, of every version brainspec runs on (3.12 added ``type``), so that a
#: specification valid on one Python is valid on all
SOFT_KEYWORDS = frozenset({"_", "case", "match", "type", *keyword.softkwlist})


@dataclass(frozen=True)
class ParsedDynamics:
    """The equations of a model as sympy expressions, each dict in evaluation order.

    Attributes
    ----------
    states, parameters, coupling_inputs
        Names in declaration order.
    derived_parameters
        ``name -> expression`` of parameters, in dependency order.
    functions
        ``name -> (arguments, body)`` of user functions (bodies not inlined).
    derived_variables
        ``name -> expression``, in dependency order.
    equations
        ``state -> right-hand side``, in declaration order.
    """

    name: str
    states: tuple[str, ...]
    parameters: tuple[str, ...]
    coupling_inputs: tuple[str, ...]
    derived_parameters: dict[str, sympy.Expr]
    functions: dict[str, tuple[tuple[sympy.Symbol, ...], sympy.Expr]]
    derived_variables: dict[str, sympy.Expr]
    equations: dict[str, sympy.Expr]

    @property
    def uses_time(self) -> bool:
        """True when an equation or derived variable depends on time ``t``."""
        exprs = list(self.equations.values()) + list(self.derived_variables.values())
        return any(sympy.Symbol(TIME) in e.free_symbols for e in exprs)


def parse_dynamics(dynamics: Dynamics) -> ParsedDynamics:
    """Parse and check every equation of ``dynamics`` (cached on the model's content).

    Raises
    ------
    brainspec.SpecError
        For the first problem found, naming the model, the entry and the equation.
    """
    return _parsed(dynamics, json.dumps(data_of(dynamics)))


def parse_scalar(dynamics: Dynamics) -> ParsedDynamics:
    """:func:`parse_dynamics` with the modes written out (cached; see
    :func:`brainspec.symbolic.modes.expand_modes`)."""
    from brainspec.symbolic.modes import expand_modes

    text = json.dumps(data_of(dynamics))
    if text not in _SCALAR:
        _remember(_SCALAR, text, expand_modes(_parsed(dynamics, text), dynamics))
    return _SCALAR[text]


#: parsed models (as written, and with their modes written out) by the model's JSON text: a
#: model edited afterwards has another text, so it is parsed again
_PARSED: dict[str, ParsedDynamics] = {}
_SCALAR: dict[str, ParsedDynamics] = {}
#: how many parsed models each cache keeps (oldest dropped first)
MAX_PARSED = 256


def _parsed(dynamics: Dynamics, text: str) -> ParsedDynamics:
    """The parse of ``dynamics``, whose JSON text is ``text`` (parsed once per text)."""
    if text not in _PARSED:
        _remember(_PARSED, text, _Parser(dynamics).run())
    return _PARSED[text]


def _remember(cache: dict, key: str, value: ParsedDynamics) -> None:
    if len(cache) >= MAX_PARSED:
        cache.pop(next(iter(cache)))
    cache[key] = value


class _Parser:
    def __init__(self, dynamics: Dynamics):
        self.d = dynamics
        self.title = f"Dynamics '{dynamics.name}'"

    def error(self, where: str, message: str, hint: str | None = None) -> SpecError:
        return SpecError(f"{self.title}, {where}: {message}", hint=hint)

    def run(self) -> ParsedDynamics:
        d = self.d
        self._check_names()
        arity = MODE_FUNCTIONS | {name: len(fn.arguments) for name, fn in d.functions.items()}
        params = set(d.parameters) | set(d.derived_parameters)

        def parse(where: str, eq, known: set[str]) -> sympy.Expr:
            if eq.latex:
                raise self.error(where, "LaTeX equations cannot be parsed", "write rhs as text")
            try:
                return parse_expression(eq.rhs, known=known, functions=arity, where=where)
            except SpecError as err:
                raise SpecError(f"{self.title}, {err.message}", hint=err.hint) from None

        functions = {}
        for name, fn in d.functions.items():
            if len(set(fn.arguments)) != len(fn.arguments):
                raise self.error(f"function '{name}'", "an argument name is repeated")
            body = parse(f"function '{name}'", fn.equation, set(fn.arguments) | params)
            functions[name] = (tuple(sympy.Symbol(a) for a in fn.arguments), body)
        self._order(
            "function", {n: called_functions(b) & set(functions) for n, (_, b) in functions.items()}
        )

        derived_params = {
            name: parse(f"derived parameter '{name}'", dp.equation, params - {name})
            for name, dp in d.derived_parameters.items()
        }
        derived_params = self._ordered("derived parameter", derived_params)

        everything = params | set(d.state_variables) | set(d.derived_variables)
        everything |= set(d.coupling_inputs) | {TIME}
        derived_vars = {
            name: parse(f"derived variable '{name}'", dv.equation, everything - {name})
            for name, dv in d.derived_variables.items()
        }
        derived_vars = self._ordered("derived variable", derived_vars)

        equations = {}
        for name, sv in d.state_variables.items():
            where = f"state variable '{name}'"
            if sv.equation is None:
                raise self.error(
                    where, "has no equation", f"give it one, e.g. equation: {{rhs: '-{name}'}}"
                )
            if sv.equation_order != 1:
                raise self.error(
                    where,
                    f"equation_order {sv.equation_order} is not supported",
                    "write the model as a first-order system (introduce a velocity variable)",
                )
            equations[name] = parse(where, sv.equation, everything)
        if not equations:
            raise self.error("state_variables", "the model has no state variables")

        parsed = ParsedDynamics(
            name=d.name,
            states=tuple(d.state_variables),
            parameters=tuple(d.parameters),
            coupling_inputs=tuple(d.coupling_inputs),
            derived_parameters=derived_params,
            functions=functions,
            derived_variables=derived_vars,
            equations=equations,
        )
        if d.autonomous and parsed.uses_time:
            raise self.error(
                "autonomous",
                "the equations use time 't' but the model says autonomous: true",
                "set autonomous: false",
            )
        return parsed

    def _check_names(self) -> None:
        seen: dict[str, tuple[str, str]] = {}
        kinds = (
            ("parameter", self.d.parameters),
            ("derived parameter", self.d.derived_parameters),
            ("state variable", self.d.state_variables),
            ("derived variable", self.d.derived_variables),
            ("coupling input", self.d.coupling_inputs),
            ("function", self.d.functions),
        )
        for kind, entries in kinds:
            for name in entries:
                problem = name_problem(name)
                if problem:
                    raise self.error(f"{kind} '{name}'", *problem)
                if name in MODE_FUNCTIONS:
                    raise self.error(
                        f"{kind} '{name}'", "the name is reserved for a mode function", "rename it"
                    )
                folded = unicodedata.normalize("NFKC", name)
                if folded in seen:
                    other_kind, other = seen[folded]
                    same = "" if other == name else f" ('{other}': Python reads both as '{folded}')"
                    raise self.error(
                        f"{kind} '{name}'",
                        f"the name is also used by a {other_kind}{same}",
                        "every name must be unique across parameters, variables and functions",
                    )
                seen[folded] = (kind, name)
        for name, fn in self.d.functions.items():
            for arg in fn.arguments:
                problem = name_problem(arg)
                if problem:
                    raise self.error(f"function '{name}', argument '{arg}'", *problem)

    def _order(self, kind: str, deps: dict[str, set[str]]) -> list[str]:
        try:
            return list(TopologicalSorter(deps).static_order())
        except CycleError as err:
            cycle = " -> ".join(err.args[1])
            raise self.error(
                f"{kind}s",
                f"circular definition: {cycle}",
                "break the cycle; a quantity cannot depend on itself",
            ) from None

    def _ordered(self, kind: str, exprs: dict[str, sympy.Expr]) -> dict[str, sympy.Expr]:
        deps = {name: free_names(e) & set(exprs) for name, e in exprs.items()}
        return {name: exprs[name] for name in self._order(kind, deps)}


def name_problem(name: str) -> tuple[str, str] | None:
    """What is wrong with ``name`` as the name of a model quantity (``(message, hint)``), or
    ``None``. A name is an identifier (Python's rules, Unicode letters included), not a Python
    keyword or soft keyword (``lambda``, ``match``...), and not ``t`` (time). Builtins such as
    ``max`` or ``range`` are fine, as is any shape the generated code uses for its own names:
    generated code mangles every user name (see :func:`brainspec.lower.kernel.code_name`).

    Examples
    --------
    >>> name_problem("s1_x") is None, name_problem("range") is None, name_problem("_x") is None
    (True, True, True)
    >>> name_problem("lambda")
    ('is a Python keyword, which equations cannot use as a name', "rename it, e.g. 'lambda_'")
    """
    if not isinstance(name, str) or not name.isidentifier():
        return (
            "is not a valid name",
            "use letters, digits and _, and do not start with a digit",
        )
    if keyword.iskeyword(name) or name in SOFT_KEYWORDS:
        kind = "soft keyword" if name in SOFT_KEYWORDS else "keyword"
        return (
            f"is a Python {kind}, which equations cannot use as a name",
            f"rename it, e.g. '{name}_'",
        )
    if unicodedata.normalize("NFKC", name) == TIME:
        return ("is reserved for time", "rename it, e.g. 't_'")
    return None
