"""Units with their scale, for a whole model: its time unit, its equations in one consistent
system, and the report of what was checked, converted and left unchecked.

A model's **time unit** is ``Dynamics.time_unit`` when declared; otherwise each term of each
differential equation with known units says it (``dx/dt = v`` with x in m and v in m/s: seconds)
and the most common answer wins; a model whose equations carry no units has none, and runs in
the experiment's ``time_scale``.

Parameters that are times or rates (``tau = 0.01 s``, ``a = 100 Hz``) are used in the model's time
unit, whatever the units of the terms they sit in. Each right-hand side is then converted to its
state's unit per time unit, each derived quantity
with a unit to that unit, and every sum, comparison and function argument to one scale
(:func:`~brainspec.symbolic.units.unit_of`): a term in ``mV/s`` in a model in ``mV/ms`` is
multiplied by 0.001, so that ``tau = 0.001 s`` acts exactly as ``tau = 1 ms``. Terms that are
already consistent are left as they are (the very same expressions), so a consistent model keeps
its numbers bit for bit. Quantities without a unit are taken as they stand and listed as
unchecked. A term whose dimensions cannot match is a problem of the report (and is left as
written); :func:`check_run_units` makes the problems an error, a warning or nothing.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"V": {"unit": "mV", "equation": "-V/tau"}},
...              parameters={"tau": {"value": 0.001, "unit": "s"}}, time_unit="ms")
>>> model = scaled_model(d)
>>> model.parsed.equations["V"]
-0.001*V/tau
>>> model.report.conversions
["parameter 'tau': given in s, used in ms (x 1000)"]
"""

from __future__ import annotations

import dataclasses
import json
import warnings
from collections import Counter
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import sympy

from brainspec.errors import SpecError, UnitError
from brainspec.schema.base import data_of
from brainspec.symbolic.model import TIME, ParsedDynamics, parse_dynamics, parse_scalar
from brainspec.symbolic.modes import element
from brainspec.symbolic.units import conversion_factor, parse_unit, unit_of, unit_text

if TYPE_CHECKING:
    import pint

    from brainspec.schema.dynamics import Dynamics

__all__ = [
    "TIME_UNITS",
    "ScaledModel",
    "UnitReport",
    "check_run_units",
    "model_time_unit",
    "scaled_model",
    "unit_report",
]

#: the time units a model's time unit is named by when it is one of them
TIME_UNITS = ("s", "ms", "us", "ns", "min", "h")

UnitsMode = Literal["error", "warn", "off"]


class UnitReport(list):
    """The unit problems of a model (the list itself: empty when consistent), with what was
    converted (``conversions``), what could not be checked for want of a unit (``unchecked``)
    and the model's time unit (``time_unit``, ``None`` when the equations do not say it;
    ``time_unit_from``: ``"declared"``, ``"equations"`` or ``None``).

    Examples
    --------
    >>> report = UnitReport(["x: bad"], unchecked=["parameter 'a'"], time_unit="ms")
    >>> list(report), report.unchecked, report.time_unit
    (['x: bad'], ["parameter 'a'"], 'ms')
    """

    def __init__(
        self,
        problems=(),
        *,
        conversions=(),
        unchecked=(),
        time_unit: str | None = None,
        time_unit_from: str | None = None,
    ):
        super().__init__(problems)
        self.conversions = list(conversions)
        self.unchecked = list(unchecked)
        self.time_unit = time_unit
        self.time_unit_from = time_unit_from


@dataclass(frozen=True)
class ScaledModel:
    """A model's scalar form with its equations converted to one unit system, and its report."""

    parsed: ParsedDynamics
    report: UnitReport


def scaled_model(dynamics: Dynamics) -> ScaledModel:
    """The scalar form of ``dynamics`` (modes written out) with every equation converted to
    the model's unit system, and the :class:`UnitReport` (cached on the model's content)."""
    text = json.dumps(data_of(dynamics))
    if text not in _SCALED:
        if len(_SCALED) >= 256:
            _SCALED.pop(next(iter(_SCALED)))
        _SCALED[text] = _scale(dynamics)
    return _SCALED[text]


_SCALED: dict[str, ScaledModel] = {}


def unit_report(dynamics: Dynamics) -> UnitReport:
    """The :class:`UnitReport` of ``dynamics`` (see :meth:`brainspec.schema.Dynamics.check_units`)."""
    return scaled_model(dynamics).report


def model_time_unit(dynamics: Dynamics) -> str | None:
    """The model's time unit: declared, inferred from its equations, or ``None`` (no units).

    >>> from brainspec import Dynamics
    >>> model_time_unit(Dynamics.from_db("SpringMass")), model_time_unit(Dynamics.from_db("JansenRit"))
    ('s', 'ms')
    """
    return unit_report(dynamics).time_unit


def check_run_units(dynamics: Dynamics, units: UnitsMode = "error") -> UnitReport:
    """Act on the unit problems of ``dynamics`` before a run: ``"error"`` raises a
    :class:`~brainspec.errors.UnitError` listing them, ``"warn"`` warns, ``"off"`` says nothing
    (conversions of consistent terms are made in every mode). Returns the report."""
    if units not in ("error", "warn", "off"):
        raise SpecError(f"units must be 'error', 'warn' or 'off', not {units!r}")
    report = unit_report(dynamics)
    if not report or units == "off":
        return report
    text = f"{dynamics.name}: " + "; ".join(report)
    if units == "warn":
        warnings.warn(f"unit problems: {text}", stacklevel=3)
        return report
    raise UnitError(
        text,
        hint="fix the units (or run with units='warn' to go ahead, units='off' to be silent)",
    )


# -- the pass ---------------------------------------------------------------------------------


def _unit(text: str | None, where: str, problems: list[str]) -> pint.Unit | None:
    try:
        return parse_unit(text, where=where)
    except UnitError as err:
        problems.append(err.message)
        return None


def _declared_units(dynamics: Dynamics, problems: list[str], unchecked: list[str]) -> dict:
    """Units of the parameters, states and coupling inputs as written (``None``: no unit)."""
    units: dict[str, Any] = {}
    for kind, entries in (
        ("parameter", dynamics.parameters),
        ("state variable", dynamics.state_variables),
        ("coupling input", dynamics.coupling_inputs),
    ):
        for name, entry in entries.items():
            units[name] = _unit(entry.unit, f"{kind} '{name}'", problems)
            if entry.unit is None:
                unchecked.append(f"{kind} '{name}'")
    return units


def _named_time_unit(unit: pint.Unit) -> str:
    """``'ms'`` for a unit equal to a millisecond (``1/kHz`` included), else its text."""
    for name in TIME_UNITS:
        if conversion_factor(unit, parse_unit(name)) == 1.0:
            return name
    return unit_text(unit)


def _infer_time_unit(parsed: ParsedDynamics, units: dict) -> str | None:
    """The time unit the terms of the differential equations imply (``None``: none).

    Terms made of states alone (``dx/dt = v``) say it best: they vote first. Only when there
    are none do the other terms vote (``dS/dt = -S/tau``), which a time constant of another
    scale would sway; the most common answer wins (ties: the first).
    """
    second = parse_unit("s").dimensionality
    states = set(parsed.states)

    def timeless(symbol: sympy.Symbol) -> bool:
        unit = units.get(symbol.name)
        return symbol.name in states or (unit is not None and "[time]" not in unit.dimensionality)

    votes: dict[bool, Counter[str]] = {True: Counter(), False: Counter()}
    order: list[str] = []
    for state, rhs in parsed.equations.items():
        state_unit = units.get(state)
        if state_unit is None:
            continue
        for term in sympy.Add.make_args(rhs):
            try:
                term_unit = unit_of(term, units, functions=parsed.functions).unit
            except UnitError:
                continue
            if term_unit is None or (state_unit / term_unit).dimensionality != second:
                continue
            name = _named_time_unit(state_unit / term_unit)
            votes[all(map(timeless, term.free_symbols))][name] += 1
            if name not in order:
                order.append(name)
    counted = votes[True] or votes[False]
    if not counted:
        return None
    return max(counted, key=lambda name: (counted[name], -order.index(name)))


def _missing_division(got: pint.Unit, expected: pint.Unit, time_parameters: list[str]) -> str:
    """A hint for a right-hand side that is a time factor off."""
    second = parse_unit("s").dimensionality
    if (got / expected).dimensionality == second:
        names = " or ".join(time_parameters[:2]) or "a time constant"
        return f" (is a division by {names} missing?)"
    if (expected / got).dimensionality == second:
        return " (is a time constant multiplied where it should divide?)"
    return ""


def _check_per_time(state: str, state_unit: pint.Unit, rhs_unit: pint.Unit) -> None:
    """Without a time unit, at least the dimension: ``d state/dt`` is the state per time."""
    if (state_unit / rhs_unit).dimensionality != parse_unit("s").dimensionality:
        raise UnitError(
            f"rhs of {state} is in {unit_text(rhs_unit)} but d{state}/dt must be in "
            f"{unit_text(state_unit)} per unit of time"
        )


def _without_units(dynamics: Dynamics) -> bool:
    """True when the model gives no unit anywhere (TVB's models mostly)."""
    entries = [
        *dynamics.parameters.values(), *dynamics.state_variables.values(),
        *dynamics.coupling_inputs.values(), *dynamics.derived_parameters.values(),
        *dynamics.derived_variables.values(),
    ]  # fmt: skip
    return dynamics.time_unit is None and all(not e.unit for e in entries)


def _scale(dynamics: Dynamics) -> ScaledModel:
    problems: list[str] = []
    unchecked: list[str] = []
    conversions: list[str] = []
    units = _declared_units(dynamics, problems, unchecked)
    if _without_units(dynamics):  # nothing to check or convert (and pint is not loaded)
        derived = [*dynamics.derived_parameters.items(), *dynamics.derived_variables.items()]
        kinds = ["derived parameter"] * len(dynamics.derived_parameters)
        kinds += ["derived variable"] * len(dynamics.derived_variables)
        unchecked += [f"{kind} '{name}'" for kind, (name, _) in zip(kinds, derived, strict=True)]
        return ScaledModel(parse_scalar(dynamics), UnitReport(unchecked=unchecked))
    parsed = parse_dynamics(dynamics)
    if dynamics.time_unit is not None:
        time = _unit(dynamics.time_unit, "Dynamics.time_unit", problems)
        if time is not None and time.dimensionality != parse_unit("s").dimensionality:
            problems.append(f"Dynamics.time_unit '{dynamics.time_unit}' is not a unit of time")
            time = None
        time_name = dynamics.time_unit if time is not None else None
        time_from = "declared" if time is not None else None
    else:
        time_name, time_from = None, None

    def derived(kind: str, exprs: dict, entries: dict, report: bool, functions: dict) -> dict:
        out = {}
        for name, expr in exprs.items():
            where = f"{kind} '{name}'"
            declared = _unit(entries[name].unit, where, problems) if name in entries else None
            try:
                s = unit_of(expr, units, target=declared, functions=functions)
            except UnitError as err:  # without a declared unit: literals may hide units
                if report:
                    (problems if declared is not None else unchecked).append(
                        f"{where}: {err.message}" if declared is not None else where
                    )
                units[name] = declared
                out[name] = expr
                continue
            if report:
                conversions.extend(f"{where}: {c}" for c in s.conversions)
                if s.unit is None and declared is None:
                    unchecked.append(where)
            units[name] = declared if declared is not None else s.unit
            out[name] = s.expr
        return out

    def equations(exprs: dict, report: bool, functions: dict) -> dict:
        out = {}
        for name, rhs in exprs.items():
            base = element(name)[0]
            where = f"state variable '{base}'"
            state_unit = units.get(base)
            if state_unit is None or dynamics.is_discrete:
                expected = state_unit
            else:
                expected = None if time is None else state_unit / time
            try:
                s = unit_of(rhs, units, functions=functions)
                if expected is None and state_unit is not None and s.unit is not None:
                    _check_per_time(base, state_unit, s.unit)
                if expected is not None and s.unit is not None:
                    if s.unit.dimensionality != expected.dimensionality:
                        lhs = base if dynamics.is_discrete else f"d{base}/dt"
                        hint = _missing_division(s.unit, expected, time_parameters)
                        raise UnitError(
                            f"rhs of {base} is in {unit_text(s.unit)} but {lhs} is in "
                            f"{unit_text(expected)}{hint}"
                        )
                if expected is not None:  # every term with a unit converted to the lhs's
                    s = unit_of(rhs, units, target=expected, functions=functions)
            except UnitError as err:  # a state without a unit: literals may hide units
                if report and state_unit is not None:
                    problems.append(f"{where}: {err.message}")
                out[name] = rhs
                continue
            if report:
                conversions.extend(f"{where}: {c}" for c in s.conversions)
            out[name] = s.expr
        return out

    if dynamics.time_unit is None and not dynamics.is_discrete:
        # the units of the derived quantities first (silently), then the time unit they imply
        functions = parsed.functions
        derived(
            "derived parameter",
            parsed.derived_parameters,
            dynamics.derived_parameters,
            False,
            functions,
        )
        derived(
            "derived variable",
            parsed.derived_variables,
            dynamics.derived_variables,
            False,
            functions,
        )
        time_name = _infer_time_unit(parsed, units)
        time_from = "equations" if time_name is not None else None
    time = parse_unit(time_name) if time_name is not None else None
    units[TIME] = time
    second = parse_unit("s").dimensionality
    time_parameters = [
        name
        for name, u in units.items()
        if name != TIME and u is not None and u.dimensionality == second
    ]
    # times and rates in another scale than the model's time are used in it (x their factor)
    factors = _time_factors(dynamics, units, time, conversions)

    # the model as written gives the report; its scalar form (modes written out) is converted
    parsed = _with_factors(parsed, factors)
    functions = parsed.functions
    derived(
        "derived parameter", parsed.derived_parameters, dynamics.derived_parameters, True, functions
    )
    derived(
        "derived variable", parsed.derived_variables, dynamics.derived_variables, True, functions
    )
    equations(parsed.equations, True, functions)
    scalar = _with_factors(parse_scalar(dynamics), factors)
    functions = scalar.functions
    for name in _names(scalar):
        units.setdefault(name, units.get(element(name)[0]))
    scaled = dataclasses.replace(
        scalar,
        derived_parameters=derived(
            "derived parameter",
            scalar.derived_parameters,
            _by_base(dynamics.derived_parameters, scalar.derived_parameters),
            False,
            functions,
        ),
        derived_variables=derived(
            "derived variable",
            scalar.derived_variables,
            _by_base(dynamics.derived_variables, scalar.derived_variables),
            False,
            functions,
        ),
        equations=equations(scalar.equations, False, functions),
    )
    report = UnitReport(
        problems,
        conversions=conversions,
        unchecked=unchecked,
        time_unit=time_name,
        time_unit_from=time_from,
    )
    return ScaledModel(scaled, report)


def _time_factors(dynamics: Dynamics, units: dict, time, conversions: list[str]) -> dict:
    """``parameter -> factor`` for the parameters that are powers of a time (time constants,
    rates: ``a = 100 Hz``) in another scale than the model's time unit; each is then used in
    the model's unit (``0.1 /ms``), whatever the units of the terms it sits in (which may have
    none). Their units in ``units`` become the model's."""
    if time is None:
        return {}
    factors = {}
    for name in dynamics.parameters:
        unit = units.get(name)
        if unit is None or set(unit.dimensionality) != {"[time]"}:
            continue
        power = unit.dimensionality["[time]"]
        used = time ** (int(power) if float(power).is_integer() else power)
        factor = conversion_factor(unit, used)
        if factor != 1.0:
            factors[name] = factor
            units[name] = used
            conversions.append(
                f"parameter '{name}': given in {unit_text(unit)}, used in {unit_text(used)} "
                f"(x {factor:g})"
            )
    return factors


def _with_factors(parsed: ParsedDynamics, factors: dict) -> ParsedDynamics:
    """``parsed`` with each parameter of ``factors`` (and its elements, ``g[0]``) replaced by
    its factor times itself, in every expression and function body."""
    if not factors:
        return parsed
    exprs = [*parsed.equations.values(), *parsed.derived_variables.values()]
    exprs += [*parsed.derived_parameters.values(), *(b for _, b in parsed.functions.values())]
    symbols = {s for e in exprs for s in e.free_symbols if element(s.name)[0] in factors}
    scaled = {
        s: sympy.Mul(sympy.Float(factors[element(s.name)[0]]), s, evaluate=False) for s in symbols
    }

    def each(entries: dict) -> dict:
        return {name: e.xreplace(scaled) for name, e in entries.items()}

    functions = {
        name: (args, body.xreplace({s: v for s, v in scaled.items() if s not in args}))
        for name, (args, body) in parsed.functions.items()
    }
    return dataclasses.replace(
        parsed,
        derived_parameters=each(parsed.derived_parameters),
        functions=functions,
        derived_variables=each(parsed.derived_variables),
        equations=each(parsed.equations),
    )


def _names(parsed: ParsedDynamics) -> set[str]:
    """Every symbol name the scalar form uses (``xi[0]``, ``tau``, ...)."""
    exprs = [*parsed.equations.values(), *parsed.derived_variables.values()]
    exprs += list(parsed.derived_parameters.values())
    return {s.name for e in exprs for s in e.free_symbols}


def _by_base(entries: dict, expanded: dict) -> dict:
    """The schema entry of each expanded name (``e_i[0]`` -> the entry of ``e_i``)."""
    return {name: entries[element(name)[0]] for name in expanded if element(name)[0] in entries}
