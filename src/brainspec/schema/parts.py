"""The parts of a model: ranges, equations, parameters, state and derived variables, functions.

Examples
--------
>>> StateVariable(equation="v", unit="m", initial_value=2.0).equation.rhs
'v'
>>> Range(lo=0, hi=1, n=3).values()
[0.0, 0.5, 1.0]
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from brainspec.budget import check_memory
from brainspec.errors import SpecError
from brainspec.schema.base import SpecModel
from brainspec.schema.ontology import Curie, Iri

__all__ = [
    "CouplingInput",
    "DerivedParameter",
    "DerivedVariable",
    "Equation",
    "FiniteFloat",
    "Function",
    "ModelType",
    "Parameter",
    "Range",
    "StateVariable",
]

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
#: bytes one sample point of a :class:`Range` takes in the list :meth:`Range.values` returns
VALUE_BYTES = 32  # a float object (24) and the list's pointer to it (8)
ModelType = Literal[
    "neural_mass", "mean_field", "phase_oscillator", "phenomenological", "spiking", "generic"
]


class Range(SpecModel):
    """An interval, optionally sampled: ``Range(lo, hi, n=... | step=..., log_scale=...)``.

    Used as a state variable's or parameter's domain (plots, random starts, clamping) and as an
    exploration axis.

    Examples
    --------
    >>> Range(lo=0, hi=1, n=5).values()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> Range(lo=1, hi=100, n=3, log_scale=True).values()
    [1.0, 10.0, 100.0]
    >>> Range(lo=0, hi=1, step=0.5).values()
    [0.0, 0.5, 1.0]
    """

    lo: float
    hi: float
    n: Annotated[int, Field(ge=1)] | None = None
    step: Annotated[float, Field(gt=0)] | None = None
    log_scale: bool = False
    enforce: Literal["clamp"] | None = None

    @model_validator(mode="after")
    def _check(self) -> Range:
        if math.isnan(self.lo) or math.isnan(self.hi):
            raise SpecError("lo and hi must be numbers, not NaN")
        if self.lo > self.hi:
            raise SpecError(f"lo ({self.lo}) is greater than hi ({self.hi})", hint="swap them")
        if self.n is not None and self.step is not None:
            raise SpecError("give either n or step, not both")
        if self.log_scale and self.lo <= 0:
            raise SpecError("log_scale needs lo > 0", hint="use a positive lower bound")
        if self.step is not None and self.log_scale:
            raise SpecError("step cannot be combined with log_scale; give n instead")
        return self

    @property
    def size(self) -> int | float:
        """How many sample points :meth:`values` gives, counted without making them (``inf``
        when ``step`` is too small for the interval to be counted).

        >>> Range(lo=0, hi=1, step=0.25).size, Range(lo=0, hi=1, n=3).size
        (5, 3)
        """
        if self.step is not None:
            count = (self.hi - self.lo) / self.step * (1 + 1e-12)
            return math.floor(count) + 1 if math.isfinite(count) else math.inf
        if self.n is None:
            raise SpecError("this Range has neither n nor step, so it has no sample points")
        return self.n

    def values(self) -> list[float]:
        """The sample points: ``n`` points (linear or logarithmic) or every ``step`` from lo to hi.

        Their number is checked against the memory budget (:mod:`brainspec.budget`) first.
        """
        count = self.size
        sampling = f"step={self.step:g}" if self.step is not None else f"n={self.n}"
        check_memory(
            count * VALUE_BYTES,
            f"the {count if math.isfinite(count) else 'countless'} sample points of "
            f"Range(lo={self.lo:g}, hi={self.hi:g}, {sampling})",
            fix="a larger step" if self.step is not None else "a smaller n",
        )
        if self.step is not None:
            return [self.lo + i * self.step for i in range(count)]
        if self.n == 1:
            return [self.lo]
        if self.log_scale:
            a, b = math.log10(self.lo), math.log10(self.hi)
            return [10 ** (a + (b - a) * i / (self.n - 1)) for i in range(self.n)]
        return [self.lo + (self.hi - self.lo) * i / (self.n - 1) for i in range(self.n)]


class Equation(SpecModel):
    """An equation ``lhs = rhs``; ``rhs`` is an expression string (see :mod:`brainspec.symbolic`).

    A bare string is accepted wherever an Equation is expected.

    Examples
    --------
    >>> Equation(rhs="-(k/m) * x").rhs
    '-(k/m) * x'
    """

    lhs: str | None = None
    rhs: str
    latex: bool = False

    @field_validator("rhs", mode="before")
    @classmethod
    def _number_as_text(cls, value: Any) -> Any:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return repr(value)
        return value

    @field_validator("rhs")
    @classmethod
    def _not_blank(cls, value: str) -> str:
        if not value.strip():
            raise SpecError("rhs is empty", hint="write an expression such as 'v' or '-k*x/m'")
        return value


def _equation_from_text(value: Any) -> Any:
    """A bare rhs (text or number) stands for ``Equation(rhs=value)``."""
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        return {"rhs": value}
    return value


class Parameter(SpecModel):
    """A model or network parameter.

    Examples
    --------
    >>> Parameter(value=1.0, unit="kg", description="Mass").value
    1.0
    """

    name: str | None = None
    label: str | None = None
    value: FiniteFloat | list[FiniteFloat] | list[list[FiniteFloat]]
    default: FiniteFloat | None = None
    description: str | None = None
    unit: str | None = None
    domain: Range | None = None
    iri: Iri | None = None
    definition: str | None = None
    grounding: list[Curie] = Field(default_factory=list)


class StateVariable(SpecModel):
    """A state variable with its equation of motion.

    ``domain`` is the range the variable is sampled, plotted and randomly started in (TVB's
    ``state_variable_range``); ``boundaries`` is the interval the integration keeps it in (TVB's
    ``state_variable_boundaries``): every stage and every step is clamped to it, an infinite side
    (``-inf``/``inf``, ``.inf`` in YAML) is not clamped. Without ``boundaries``, a ``domain`` with
    ``enforce: clamp`` clamps instead.

    Examples
    --------
    >>> StateVariable(equation="v", unit="m", initial_value=2.0).equation.rhs
    'v'
    >>> sv = StateVariable(equation="-r", boundaries={"lo": 0.0, "hi": float("inf")})
    >>> sv.boundaries.to_data()
    {'lo': 0.0, 'hi': inf, 'log_scale': False}
    >>> StateVariable(equation="-r", boundaries={"lo": 0.0, "hi": 1.0, "n": 3})
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: StateVariable.boundaries: an interval, not samples: n, step, log_scale and enforce do not apply
      hint: give only lo and hi (boundaries: {lo: 0.0, hi: .inf})
    """

    name: str | None = None
    description: str | None = None
    equation: Equation | None = None
    unit: str | None = None
    record: bool = True
    variable_of_interest: bool = True
    coupling_variable: bool = False
    equation_type: Literal["differential", "difference"] = "differential"
    equation_order: Annotated[int, Field(ge=1)] = 1
    initial_value: FiniteFloat | list[FiniteFloat] = 0.0
    domain: Range | None = None
    boundaries: Range | None = None
    iri: Iri | None = None
    label: str | None = None
    definition: str | None = None
    grounding: list[Curie] = Field(default_factory=list)

    _normalise_equation = field_validator("equation", mode="before")(
        lambda value: _equation_from_text(value)
    )

    @field_validator("boundaries")
    @classmethod
    def _interval_only(cls, value: Range | None) -> Range | None:
        if value is not None and (
            value.n is not None or value.step is not None or value.log_scale or value.enforce
        ):
            raise SpecError(
                "an interval, not samples: n, step, log_scale and enforce do not apply",
                hint="give only lo and hi (boundaries: {lo: 0.0, hi: .inf})",
            )
        return value


class DerivedVariable(SpecModel):
    """A named expression of states and parameters, evaluated every step before the equations.

    Examples
    --------
    >>> DerivedVariable(equation="y1 - y2", unit="mV").equation.rhs
    'y1 - y2'
    """

    name: str | None = None
    description: str | None = None
    equation: Equation
    unit: str | None = None
    record: bool = False

    _normalise_equation = field_validator("equation", mode="before")(
        lambda value: _equation_from_text(value)
    )


class DerivedParameter(SpecModel):
    """A parameter computed from other parameters, e.g. ``omega = sqrt(k/m)``.

    Examples
    --------
    >>> DerivedParameter(equation="sqrt(k/m)").equation.rhs
    'sqrt(k/m)'
    """

    name: str | None = None
    description: str | None = None
    equation: Equation
    unit: str | None = None

    _normalise_equation = field_validator("equation", mode="before")(
        lambda value: _equation_from_text(value)
    )


class Function(SpecModel):
    """A user function of named arguments, callable from any equation of the model.

    Its body may use its arguments and the model's parameters.

    Examples
    --------
    >>> f = Function(arguments=["v"], equation="2*e0 / (1 + exp(r*(v0 - v)))")
    >>> f.arguments
    ['v']
    """

    name: str | None = None
    description: str | None = None
    arguments: list[str]
    equation: Equation

    _normalise_equation = field_validator("equation", mode="before")(
        lambda value: _equation_from_text(value)
    )


class CouplingInput(SpecModel):
    """A symbol that a network feeds into the model's equations (e.g. Jansen-Rit's ``c_glob``).

    Examples
    --------
    >>> CouplingInput(description="global coupling input").unit is None
    True
    """

    name: str | None = None
    description: str | None = None
    unit: str | None = None
