"""Units and physical dimensions of model equations.

One :mod:`pint` registry serves the whole library. :func:`registry` builds it on first use (that
costs about 100 ms, so importing brainspec does not, nor does it import pint); pint's global
application registry is never changed.

A unit string is anything pint reads (``'m/s**2'``, ``'1/ms'``, ``'mV**-1'``) or the underscore
form of model files, ``NUM[_per_DEN]`` or ``per_DEN``: each side is unit tokens joined by ``_`` and
a token may end in an integer power, so ``'m_per_s2'`` is m/s², ``'nS_per_cm2'`` is nS/cm² and
``'per_ms'`` is 1/ms. ``None`` or ``''`` means *no unit given*: unknown, not dimensionless.

:func:`unit_of` finds the unit of an expression with its scale: ``ms`` and ``s`` are both times,
and a term in ``mV/s`` beside one in ``mV/ms`` is multiplied by 0.001, so that a parameter given
as ``0.001 s`` acts exactly as ``1 ms``. Missing units are skipped, never guessed; messages speak
in the units the user wrote (``mV/ms``), not in SI base dimensions.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import sympy
from sympy.core.function import AppliedUndef
from sympy.logic.boolalg import Boolean, BooleanAtom

from brainspec.errors import UnitError, did_you_mean
from brainspec.symbolic.unit_symbols import common_unit_latex

if TYPE_CHECKING:
    import pint

__all__ = [
    "Scaled",
    "conversion_factor",
    "parse_unit",
    "registry",
    "unit_latex",
    "unit_of",
    "unit_text",
]

COMMON_UNITS = (
    "1", "dimensionless", "m", "mm", "cm", "s", "ms", "Hz", "kg", "g", "N", "N_per_m", "m_per_s",
    "m_per_s2", "kg_per_s", "mm_per_ms", "per_s", "per_ms", "V", "mV", "mV_per_ms", "per_mV", "A",
    "nA", "pA", "S", "mS", "uS", "nS", "nS_per_cm2", "F", "uF", "uF_per_cm2", "ohm", "mol", "mM",
    "meter", "second", "millisecond", "kilogram", "newton", "hertz", "volt", "millivolt",
)  # fmt: skip
_HINT = "write e.g. 'm_per_s' or 'm/s', 'per_ms' or '1/ms', 'm_per_s2' or 'm/s**2'"
_POWER = re.compile(r"(.*[A-Za-z])(\d+)")
_KEEP = (sympy.Abs, sympy.re, sympy.im, sympy.conjugate, sympy.floor, sympy.ceiling, sympy.frac)


@functools.cache
def registry() -> pint.UnitRegistry:
    """The library's one pint registry, built on the first call.

    pint keeps its parsed definitions in the cache folder (:func:`brainspec.cache.cache_dir`
    ``("pint")``, pint's own ``cache_folder``), which makes a fresh process's registry about
    eight times cheaper; a cache that cannot be read or written (half written by another
    process, a read-only folder) gives the registry built without it, the same units.

    Examples
    --------
    >>> registry() is registry()
    True
    >>> str(registry().Unit("mV").dimensionality)
    '[mass] * [length] ** 2 / [time] ** 3 / [current]'
    """
    import pint

    from brainspec.cache import cache_dir

    try:
        return pint.UnitRegistry(cache_folder=cache_dir("pint"))
    except Exception:  # pint's cache raises what its files and folder give it
        return pint.UnitRegistry()


def _pint(text: str) -> pint.Unit | None:
    try:
        return registry().parse_units(text) if text else None
    except Exception:  # pint raises many kinds of errors
        return None


@functools.lru_cache(maxsize=1024)
def _parse(text: str) -> pint.Unit:
    """pint first; only if that fails the underscore grammar (``LookupError`` when neither)."""
    unit = _pint(text)
    if unit is not None:
        return unit
    if not re.fullmatch(r"\w+", text):
        raise LookupError(text)
    unit = registry().dimensionless
    for i, side in enumerate(re.split(r"(?:^|_)per_", text)):
        if i == 0 and not side:  # 'per_ms'
            continue
        side_unit = _pint(side)
        if side_unit is None:
            side_unit = functools.reduce(lambda a, b: a * b, map(_token, side.split("_")))
        unit = unit * side_unit if i == 0 else unit / side_unit
    return unit


def _token(token: str) -> pint.Unit:
    """One unit name, maybe with an integer power: ``'s2'`` -> s**2, ``'cm2'`` -> cm**2."""
    unit = _pint(token)
    match = _POWER.fullmatch(token)
    if unit is None and match and (base := _pint(match[1])) is not None:
        unit = base ** int(match[2])
    if unit is None:
        raise LookupError(token)
    return unit


def parse_unit(text: str | None, *, where: str = "") -> pint.Unit | None:
    """Parse a unit string; ``None`` (unknown) when no unit is given.

    Raises :class:`~brainspec.errors.UnitError` naming ``where`` for a unit that cannot be read.

    Examples
    --------
    >>> parse_unit("m_per_s2")
    <Unit('meter / second ** 2')>
    >>> parse_unit("per_ms")
    <Unit('1 / millisecond')>
    >>> parse_unit("") is None
    True
    >>> parse_unit("meterz", where="parameter 'L'")
    Traceback (most recent call last):
    ...
    brainspec.errors.UnitError: parameter 'L': unknown unit 'meterz' (did you mean 'meter'?)
      hint: write e.g. 'm_per_s' or 'm/s', 'per_ms' or '1/ms', 'm_per_s2' or 'm/s**2'
    """
    if text is None or (isinstance(text, str) and not text.strip()):
        return None
    text = str(text).strip()
    try:
        return _parse(text)
    except Exception:
        prefix = f"{where}: " if where else ""
        msg = f"{prefix}unknown unit {text!r}{did_you_mean(text, COMMON_UNITS)}"
        raise UnitError(msg, hint=_HINT) from None


def unit_latex(text: str | None) -> str:
    r"""LaTeX with abbreviated symbols for a unit: ``''`` when no unit, ``'1'`` if dimensionless.

    Micro is written ``\mu`` and ohm ``\Omega``. Unknown units raise like :func:`parse_unit`.

    Examples
    --------
    >>> print(unit_latex("N_per_m"))
    \frac{\mathrm{N}}{\mathrm{m}}
    >>> print(unit_latex("m_per_s2"))
    \frac{\mathrm{m}}{\mathrm{s}^{2}}
    >>> print(unit_latex("uF_per_cm2"))
    \frac{\mu\mathrm{F}}{\mathrm{cm}^{2}}
    >>> unit_latex("dimensionless"), unit_latex(None)
    ('1', '')

    The common forms (``mV_per_ms``, ``uF``, ``1/ms**2``: see
    :mod:`~brainspec.symbolic.unit_symbols`) are printed without pint, so that a report or a
    plot label does not import it.
    """
    if text is not None and (latex := common_unit_latex(str(text).strip())) is not None:
        return latex
    return _pint_latex(text)


def _pint_latex(text: str | None) -> str:
    """:func:`unit_latex` by pint, for every unit pint reads."""
    unit = parse_unit(text)
    if unit is None:
        return ""
    out = f"{unit:~L}" or "1"
    out = re.sub(r"\\mathrm\{[µμ]", r"\\mu\\mathrm{", out)
    return out.replace("Ω", r"\Omega").replace("°", r"{}^{\circ}")


def unit_text(unit: pint.Unit | None) -> str:
    """A unit as the user writes it: ``'mV/ms'``, ``'m/s**2'``, ``'1'`` when dimensionless.

    >>> unit_text(parse_unit("mV_per_ms")), unit_text(parse_unit("1")), unit_text(None)
    ('mV/ms', '1', 'no unit')
    """
    if unit is None:
        return "no unit"
    return f"{unit:~C}" or "1"


def conversion_factor(source: pint.Unit, target: pint.Unit) -> float:
    """What a value in ``source`` is multiplied by to be in ``target``: exactly 1.0 when the
    two agree to 1e-12 (``kHz * ms`` and ``1``), so that consistent models keep their numbers
    bit for bit. Raises :class:`~brainspec.errors.UnitError` when the dimensions differ.

    >>> conversion_factor(parse_unit("s"), parse_unit("ms"))
    1000.0
    >>> conversion_factor(parse_unit("kHz") * parse_unit("ms"), registry().dimensionless)
    1.0
    """
    if source == target:
        return 1.0
    if source.dimensionality != target.dimensionality:
        raise UnitError(f"{unit_text(source)} cannot be converted to {unit_text(target)}")
    factor = float(registry().Quantity(1.0, source).to(target).magnitude)
    return 1.0 if abs(factor - 1.0) <= 1e-12 else factor


@dataclass(frozen=True)
class Scaled:
    """An expression with its unit (``None``: unknown) and the conversions made inside it.

    ``expr`` is the expression with a factor on every term whose unit had another scale than
    its neighbours' (``tau`` in s beside a rate in 1/ms); it is the very object given when
    nothing was converted. ``conversions`` describes each factor.
    """

    expr: sympy.Basic
    unit: pint.Unit | None
    conversions: tuple[str, ...] = ()


def _polymorphic(e: sympy.Basic) -> bool:
    """0 and ±oo agree with any unit (``x > 0``, ``Piecewise((0, c), (v, True))``)."""
    return bool(e.is_Number and (e == 0 or e.is_infinite))


def unit_of(
    expr: sympy.Basic,
    units: Mapping[str, Any],
    *,
    target: pint.Unit | str | None = None,
    functions: Mapping[str, tuple[tuple[sympy.Symbol, ...], sympy.Basic]] | None = None,
) -> Scaled:
    """The unit of a sympy expression, with the expression converted to consistent scales.

    ``units`` maps symbol names to unit strings or pint Units (``None`` or absent: unknown).
    Terms of a sum, branches of a Piecewise, arguments of Min/Max/Mod/atan2 and the two sides
    of a relational must have one dimension: a term of another scale is multiplied by the
    factor that converts it (to ``target`` when given, else to the first term's unit); literal
    0 and ``oo`` agree with anything. ``exp``, ``log``, trigonometric and other known functions
    take dimensionless arguments (converted: ``exp(t/tau)`` with t in ms and tau in s is
    ``exp(0.001*t/tau)``); ``Abs``, ``floor``, ``ceiling`` keep the unit; ``sign`` and
    ``Heaviside`` take any argument. A user function in ``functions`` (``name -> (arguments,
    body)``) has the unit of its body for the units of its arguments; a call whose body needs a
    conversion for them is replaced by the converted body. With ``target`` the whole expression
    is converted to it. An unknown unit anywhere makes the result's unit unknown, never guessed.
    Raises :class:`~brainspec.errors.UnitError`, in the units the user wrote, when dimensions
    disagree.

    Examples
    --------
    >>> k, x, m = sympy.symbols("k x m")
    >>> units = {"k": "N_per_m", "x": "m", "m": "kg"}
    >>> unit_text(unit_of(-k * x / m, units).unit)
    'N/kg'
    >>> unit_of(x + k, units)
    Traceback (most recent call last):
    ...
    brainspec.errors.UnitError: terms of 'k + x' disagree: N/m ('k') vs m ('x')
      hint: every term of a sum or branch of a Piecewise needs the same unit
    >>> v, tau = sympy.symbols("v tau")
    >>> unit_of(-v / tau, {"v": "mV", "tau": "s"}, target="mV/ms").expr
    0.001*(-v/tau)
    """
    return _UnitWalker(units, functions or {}).run(sympy.sympify(expr), _as_unit(target))


def _as_unit(unit: Any) -> pint.Unit | None:
    if unit is None or not isinstance(unit, str):
        return unit
    return parse_unit(unit)


class _UnitWalker:
    """One walk of :func:`unit_of` (the symbols' units parsed once, conversions collected)."""

    def __init__(self, units: Mapping[str, Any], functions: Mapping[str, tuple]):
        self.units = units
        self.functions = functions
        self.known: dict[str, pint.Unit | None] = {}
        self.conversions: list[str] = []
        self.one = registry().dimensionless

    def run(self, expr: sympy.Basic, target: pint.Unit | None) -> Scaled:
        if target is not None and not _polymorphic(expr):
            e, u = self.walk(expr, target)
            e = self.convert(e, u, target)
            return Scaled(e, target if u is not None else None, tuple(self.conversions))
        e, u = self.walk(expr)
        return Scaled(e, u, tuple(self.conversions))

    # -- conversions -------------------------------------------------------------------------
    def convert(self, e: sympy.Basic, unit: pint.Unit | None, target: pint.Unit) -> sympy.Basic:
        """``e`` (in ``unit``) times the factor that puts it in ``target``."""
        if unit is None or _polymorphic(e):
            return e
        try:
            factor = conversion_factor(unit, target)
        except UnitError:
            raise UnitError(f"'{e}' is in {unit_text(unit)}, not in {unit_text(target)}") from None
        if factor == 1.0:
            return e
        self.conversions.append(
            f"'{e}' converted from {unit_text(unit)} to {unit_text(target)} (x {factor:g})"
        )
        return sympy.Mul(sympy.Float(factor), e, evaluate=False)

    def dimensionless(self, arg: sympy.Basic, e: sympy.Basic) -> sympy.Basic:
        new, unit = self.walk(arg)
        if unit is not None and unit.dimensionality != self.one.dimensionality:
            raise UnitError(
                f"the argument of {type(e).__name__} in '{e}' must be dimensionless, "
                f"but '{arg}' is in {unit_text(unit)}",
                hint="divide by a reference value of the same unit, e.g. exp(x / x0)",
            )
        return self.convert(new, unit, self.one)

    def same(self, args, e, target=None) -> tuple[list[sympy.Basic], pint.Unit | None]:
        """The arguments converted to one unit (``target`` or the first known one's)."""
        walked = [self.walk(a, target) if not _polymorphic(a) else (a, None) for a in args]
        known = [(a, n, u) for a, (n, u) in zip(args, walked, strict=True) if u is not None]
        reference = target if target is not None else (known[0][2] if known else None)
        out = []
        for a, (new, unit) in zip(args, walked, strict=True):
            if unit is not None and unit.dimensionality != reference.dimensionality:
                first = known[0] if target is None else (None, None, target)
                shown = f" ('{first[0]}')" if first[0] is not None else ""
                raise UnitError(
                    f"terms of '{e}' disagree: {unit_text(reference)}{shown} "
                    f"vs {unit_text(unit)} ('{a}')",
                    hint="every term of a sum or branch of a Piecewise needs the same unit",
                )
            out.append(self.convert(new, unit, reference) if unit is not None else new)
        complete = len(known) == sum(not _polymorphic(a) for a in args)
        if not complete:
            return out, None
        return out, reference if known else self.one

    # -- the walk ----------------------------------------------------------------------------
    def symbol(self, name: str) -> pint.Unit | None:
        if name not in self.known:
            unit = self.units.get(name)
            self.known[name] = parse_unit(unit, where=f"symbol {name!r}") if isinstance(
                unit, str
            ) else unit  # fmt: skip
        return self.known[name]

    def rebuilt(self, e: sympy.Basic, args: list[sympy.Basic]) -> sympy.Basic:
        """``e`` itself when no argument changed, else ``e`` with the new arguments."""
        if all(a is b for a, b in zip(args, e.args, strict=True)):
            return e
        return e.func(*args)

    def condition(self, c: sympy.Basic) -> sympy.Basic:
        if isinstance(c, sympy.core.relational.Relational):
            args, _ = self.same(c.args, c)
            return self.rebuilt(c, args)
        if isinstance(c, Boolean) and c.args:  # And, Or, Not, ...
            return self.rebuilt(c, [self.condition(a) for a in c.args])
        return c

    def power(self, e: sympy.Pow) -> tuple[sympy.Basic, pint.Unit | None]:
        base, ex = e.args
        if not ex.is_Number:
            return self.rebuilt(
                e, [self.dimensionless(base, e), self.dimensionless(ex, e)]
            ), self.one
        new, unit = self.walk(base)
        if unit is None or unit.dimensionality == self.one.dimensionality:
            if unit is not None:
                new = self.convert(new, unit, self.one)
            return self.rebuilt(e, [new, ex]), None if unit is None else self.one
        if ex.is_Rational:
            p = Fraction(int(ex.p), int(ex.q))
        else:
            p = Fraction(float(ex)).limit_denominator(1000)
            if abs(float(p) - float(ex)) > 1e-12:
                raise UnitError(f"'{e}': a power {ex} of a quantity in {unit_text(unit)}")
        return self.rebuilt(e, [new, ex]), unit ** (int(p) if p.denominator == 1 else float(p))

    def call(self, e: AppliedUndef) -> tuple[sympy.Basic, pint.Unit | None]:
        name = type(e).__name__
        walked = [self.walk(a) for a in e.args]
        args = [n for n, _ in walked]
        arg_units = [u for _, u in walked]
        if name == "dot":  # a mode-weighted sum: the product of its arguments' units
            unit = None if None in arg_units else arg_units[0] * arg_units[1]
            return self.rebuilt(e, args), unit
        if name == "mode_sum":
            return self.rebuilt(e, args), arg_units[0]
        if name not in self.functions:
            return self.rebuilt(e, args), None
        params, body = self.functions[name]
        local = dict(self.units) | {p.name: u for p, u in zip(params, arg_units, strict=True)}
        inner = _UnitWalker(local, self.functions)
        new_body, unit = inner.walk(body)
        if not inner.conversions:
            return self.rebuilt(e, args), unit
        self.conversions += [f"in {name}: {c}" for c in inner.conversions]
        return new_body.xreplace(dict(zip(params, args, strict=True))), unit

    def walk(self, e: sympy.Basic, target=None) -> tuple[sympy.Basic, pint.Unit | None]:
        if isinstance(e, sympy.Symbol):
            return e, self.symbol(e.name)
        if e.is_Number or isinstance(e, sympy.NumberSymbol | BooleanAtom) or e is sympy.I:
            return e, self.one
        if isinstance(e, sympy.Add | sympy.Min | sympy.Max | sympy.Mod):
            args, unit = self.same(e.args, e, target)
            return self.rebuilt(e, args), unit
        if isinstance(e, sympy.Mul):
            walked = [self.walk(a) for a in e.args]
            units = [u for _, u in walked]
            unit = None if None in units else functools.reduce(lambda a, b: a * b, units)
            return self.rebuilt(e, [n for n, _ in walked]), unit
        if isinstance(e, sympy.Pow):
            return self.power(e)
        if isinstance(e, sympy.Piecewise):
            conditions = [self.condition(c) for _, c in e.args]
            branches, unit = self.same([b for b, _ in e.args], e, target)
            pairs = [sympy.Tuple(b, c) for b, c in zip(branches, conditions, strict=True)]
            if all(p == q for p, q in zip(pairs, e.args, strict=True)):
                return e, unit
            return sympy.Piecewise(*pairs), unit
        if isinstance(e, sympy.core.relational.Relational | Boolean):
            return self.condition(e), self.one
        if isinstance(e, sympy.Derivative):
            new, unit = self.walk(e.expr)
            for var, n in e.variable_count:
                var_unit = self.walk(var)[1]
                unit = None if unit is None or var_unit is None else unit / var_unit ** int(n)
            return e, unit
        if isinstance(e, AppliedUndef):
            return self.call(e)
        if isinstance(e, _KEEP):
            new, unit = self.walk(e.args[0])
            return self.rebuilt(e, [new, *e.args[1:]]), unit
        if isinstance(e, sympy.sign | sympy.Heaviside | sympy.arg):
            rest = [self.dimensionless(a, e) for a in e.args[1:]]
            return self.rebuilt(e, [self.walk(e.args[0])[0], *rest]), self.one
        if isinstance(e, sympy.atan2):
            args, _ = self.same(e.args, e)
            return self.rebuilt(e, args), self.one
        if isinstance(e, sympy.DiracDelta):
            new, unit = self.walk(e.args[0])
            return self.rebuilt(e, [new, *e.args[1:]]), None if unit is None else 1 / unit
        if isinstance(e, sympy.Function):
            return self.rebuilt(e, [self.dimensionless(a, e) for a in e.args]), self.one
        return e, None  # an expression kind we do not know: unknown, not guessed
