"""Specification of optimisations: free parameters fitted so that observations match data.

An :class:`Optimization` names its free parameters as exploration axes name them (``"mu"``,
``"coupling.a"``, ``"network.conduction_speed"``), each with a start value, bounds and a
transform to the unbounded space the search works in, and its targets: an observation of the
experiment, the data it should match (an array, or a dataset reference such as
``"hcp:group:fc"`` that a YAML file keeps as it is), a loss and a weight.

Examples
--------
>>> opt = Optimization(
...     free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=1.0)},
...     targets={"fc": Target(observation="fc", data="hcp:group:fc")})
>>> opt.method, opt.free_parameters["coupling.a"].transform, opt.targets["fc"].loss
('cma', 'sigmoid', 'correlation')
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from brainspec.errors import SpecError
from brainspec.schema.base import SpecModel

__all__ = ["LOSSES", "FreeParameter", "Optimization", "Target"]

#: the losses a target may use: ``correlation`` is 1 - Pearson's r (of the upper triangles of
#: square matrices, of all values otherwise), ``rmse`` the root mean square difference
LOSSES = ("correlation", "rmse")

Finite = Annotated[float, Field(allow_inf_nan=False)]


class FreeParameter(SpecModel):
    """A parameter the optimisation varies: its start ``value``, bounds and ``transform``.

    The search works in an unbounded space: ``transform="sigmoid"`` maps it onto ``(lo, hi)``
    (the default when both bounds are given), ``"log"`` onto positive values (``lo``/``hi``,
    when given, then clip), ``None`` is the identity (clipped to ``lo``/``hi`` when given).

    Examples
    --------
    >>> p = FreeParameter(value=1.0, lo=0.0, hi=2.0)
    >>> p.transform, p.to_search(1.0), p.from_search(0.0), round(p.from_search(-2.0), 6)
    ('sigmoid', 0.0, 1.0, 0.238406)
    >>> FreeParameter(value=-1.0, transform="log")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: FreeParameter: value -1.0 must be positive with transform 'log'
    """

    value: Finite
    lo: Finite | None = None
    hi: Finite | None = None
    transform: Literal["sigmoid", "log"] | None = None
    per_node: bool = False

    @model_validator(mode="before")
    @classmethod
    def _default_transform(cls, data: Any) -> Any:
        if isinstance(data, dict) and "transform" not in data:
            if data.get("lo") is not None and data.get("hi") is not None:
                data = {**data, "transform": "sigmoid"}
        return data

    @model_validator(mode="after")
    def _check(self) -> FreeParameter:
        lo, hi, v = self.lo, self.hi, self.value
        if lo is not None and hi is not None and not lo < hi:
            raise SpecError(f"lo ({lo}) must be below hi ({hi})")
        if self.transform == "sigmoid":
            if lo is None or hi is None:
                raise SpecError("transform 'sigmoid' needs both lo and hi")
            if not lo < v < hi:
                raise SpecError(f"value {v} must lie strictly between lo ({lo}) and hi ({hi})")
        else:
            if self.transform == "log" and v <= 0:
                raise SpecError(f"value {v} must be positive with transform 'log'")
            if (lo is not None and v < lo) or (hi is not None and v > hi):
                raise SpecError(f"value {v} lies outside [{lo}, {hi}]")
        return self

    def to_search(self, value: float) -> float:
        """``value`` in the unbounded space the search works in."""
        if self.transform == "sigmoid":
            u = (value - self.lo) / (self.hi - self.lo)
            return math.log(u / (1.0 - u))
        if self.transform == "log":
            return math.log(value)
        return float(value)

    def from_search(self, z: float) -> float:
        """The parameter's value at the search-space point ``z`` (clipped to the bounds)."""
        if self.transform == "sigmoid":
            u = 0.5 * (1.0 + math.tanh(0.5 * z))  # the logistic function, without overflow
            return self.lo + (self.hi - self.lo) * u
        value = math.exp(min(z, 700.0)) if self.transform == "log" else float(z)
        if self.lo is not None:
            value = max(value, self.lo)
        if self.hi is not None:
            value = min(value, self.hi)
        return value


class Target(SpecModel):
    """What one observation should match: ``data`` (an array, kept as nested lists, or a
    dataset reference ``"<dataset>:<subject or group>:fc"`` read by
    :func:`brainspec.datasets.load`), the ``loss`` (see :data:`LOSSES`) and its ``weight``.

    Examples
    --------
    >>> import numpy as np
    >>> Target(observation="fc", data=np.eye(2), loss="rmse").data
    [[1.0, 0.0], [0.0, 1.0]]
    >>> Target(observation="fc", data="hcp:group:fc").reference
    ('hcp', None, 'fc')
    >>> Target(observation="fc", data="hcp:fc")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: Target.data: dataset reference 'hcp:fc' is not '<dataset>:<subject or group>:fc'
      hint: for example 'hcp:group:fc' (the group's FC) or 'hcp:0:fc' (the first subject's)
    """

    observation: str
    data: str | float | list[Any]
    loss: Literal["correlation", "rmse"] = "correlation"
    weight: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 1.0

    @field_validator("data", mode="before")
    @classmethod
    def _plain(cls, value: Any) -> Any:
        """Arrays (numpy, xarray) are held as nested lists of floats, as YAML writes them."""
        if isinstance(value, str | list | int | float):
            return value
        import numpy as np

        return np.asarray(getattr(value, "values", value), dtype=float).tolist()

    @field_validator("data")
    @classmethod
    def _check_data(cls, value: Any) -> Any:
        if isinstance(value, str):
            parts = value.split(":")
            if len(parts) != 3 or not all(parts) or parts[2] != "fc":
                raise SpecError(
                    f"dataset reference '{value}' is not '<dataset>:<subject or group>:fc'",
                    hint="for example 'hcp:group:fc' (the group's FC) or 'hcp:0:fc' (the first "
                    "subject's)",
                )
            return value
        import numpy as np

        try:
            array = np.asarray(value, dtype=float)
        except ValueError:
            raise SpecError("data must be a rectangular array of numbers") from None
        if not np.all(np.isfinite(array)):
            raise SpecError("data holds values that are not finite")
        return array.tolist()

    @property
    def reference(self) -> tuple[str, str | None, str] | None:
        """``(dataset, subject, field)`` of a dataset reference (subject ``None`` for the
        group; a subject's name, or its index when the dataset has no subject of that name),
        ``None`` for data given as an array."""
        if not isinstance(self.data, str):
            return None
        name, subject, what = self.data.split(":")
        return name, None if subject == "group" else subject, what


class Optimization(SpecModel):
    """Fit ``free_parameters`` so that the experiment's observations match ``targets``.

    ``method="cma"`` is CMA-ES (:mod:`brainspec.optimize.cma`): each of its ``max_steps``
    generations draws ``population`` candidates (default ``4 + floor(3 ln n)`` for ``n`` free
    parameters) around a mean that starts at the free parameters' values, with a spread
    ``sigma`` in the search space (the transformed, unbounded one), and runs them as one
    exploration of the experiment. The loss is the weighted sum of the targets' losses; a
    member that fails counts as the worst. ``seed`` makes the search reproducible (with the
    experiment's noise seed, the whole fit).

    Examples
    --------
    >>> Optimization(free_parameters={"k": FreeParameter(value=1.0)},
    ...              targets={"fc": Target(observation="fc", data=[[1.0]])}, max_steps=0)
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: Optimization.max_steps: input should be greater than or equal to 1 (got 0)
    """

    name: str | None = None
    free_parameters: dict[str, FreeParameter]
    targets: dict[str, Target]
    method: Literal["cma", "adam", "tpe"] = "cma"
    max_steps: Annotated[int, Field(ge=1)] = 20
    population: Annotated[int, Field(ge=2)] | None = None
    sigma: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 1.0
    learning_rate: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 0.05
    starts: Annotated[int, Field(ge=1)] = 1
    seed: int | None = None

    @model_validator(mode="after")
    def _check(self) -> Optimization:
        if not self.free_parameters:
            raise SpecError("free_parameters is empty", hint="name at least one parameter")
        if not self.targets:
            raise SpecError("targets is empty", hint="give at least one target")
        return self

    @property
    def population_size(self) -> int:
        """``population``, or CMA-ES's default ``4 + floor(3 ln n)``."""
        if self.population is not None:
            return self.population
        return 4 + int(3 * math.log(len(self.free_parameters)))
