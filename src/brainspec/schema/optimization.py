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
from brainspec.schema.base import SpecModel, behaviour

__all__ = ["FIC", "LOSSES", "FreeParameter", "Optimization", "Target"]

#: the losses a target may use: ``correlation`` is 1 - Pearson's r (of the upper triangles of
#: square matrices, of all values otherwise), ``rmse`` the root mean square difference, ``ks``
#: the Kolmogorov-Smirnov distance of the two sets of values (an FCD's, for example: no
#: gradient, so gradient-free methods only)
LOSSES = ("correlation", "rmse", "ks")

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

    def to_search(self, value):
        """``value`` (a number or an array) in the unbounded space the search works in (a
        sigmoid's bounds themselves go to a large finite number)."""
        import numpy as np

        v = np.asarray(value, dtype=float)
        if self.transform == "sigmoid":
            u = np.clip((v - self.lo) / (self.hi - self.lo), 1e-15, 1.0 - 1e-15)
            z = np.log(u / (1.0 - u))
        elif self.transform == "log":
            z = np.log(v)
        else:
            z = v
        return float(z) if z.ndim == 0 else z

    def from_search(self, z):
        """The parameter's value at the search-space point ``z`` (a number or an array;
        clipped to the bounds)."""
        import numpy as np

        z = np.asarray(z, dtype=float)
        if self.transform == "sigmoid":
            u = 0.5 * (1.0 + np.tanh(0.5 * z))  # the logistic function, without overflow
            value = self.lo + (self.hi - self.lo) * u
        else:
            value = np.exp(np.minimum(z, 700.0)) if self.transform == "log" else z
            if self.lo is not None or self.hi is not None:
                value = np.clip(value, self.lo, self.hi)
        return float(value) if value.ndim == 0 else value


class Target(SpecModel):
    """What one observation should match: ``data`` (an array, kept as nested lists, or a
    dataset reference ``"<dataset>:<subject or group>:fc"`` read by
    :func:`brainspec.datasets.load`; ``":fcd"`` for the subjects' FCD values, with the windows
    of the target's FCD observation, matched by loss ``"ks"``), the ``loss`` (see
    :data:`LOSSES`) and its ``weight``.

    Examples
    --------
    >>> import numpy as np
    >>> Target(observation="fc", data=np.eye(2), loss="rmse").data
    [[1.0, 0.0], [0.0, 1.0]]
    >>> Target(observation="fc", data="hcp:group:fc").reference
    ('hcp', None, 'fc')
    >>> Target(observation="fc", data="hcp:0,1,2:fc").reference  # the group of three subjects
    ('hcp', ['0', '1', '2'], 'fc')
    >>> Target(observation="fc", data="hcp:fc")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: Target.data: dataset reference 'hcp:fc' is not '<dataset>:<subject or group>:fc' (or ':fcd')
      hint: for example 'hcp:group:fc' (the group's FC), 'hcp:0:fc' (the first subject's) or 'hcp:group:fcd' (the subjects' FCD values, for loss 'ks')
    """

    observation: str
    data: str | float | list[Any]
    loss: Literal["correlation", "rmse", "ks"] = "correlation"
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
            if len(parts) != 3 or not all(parts) or parts[2] not in ("fc", "fcd"):
                raise SpecError(
                    f"dataset reference '{value}' is not '<dataset>:<subject or group>:fc' "
                    "(or ':fcd')",
                    hint="for example 'hcp:group:fc' (the group's FC), 'hcp:0:fc' (the first "
                    "subject's) or 'hcp:group:fcd' (the subjects' FCD values, for loss 'ks')",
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
    def reference(self) -> tuple[str, str | list[str] | None, str] | None:
        """``(dataset, subject, field)`` of a dataset reference (subject ``None`` for the
        group; a subject's name, or its index when the dataset has no subject of that name; a
        list of them, written with commas as in ``"hcp:0,1,2,3:fc"``, for the group of those
        subjects), ``None`` for data given as an array."""
        if not isinstance(self.data, str):
            return None
        name, subject, what = self.data.split(":")
        if "," in subject:
            return name, [s.strip() for s in subject.split(",") if s.strip()], what
        return name, None if subject == "group" else subject, what


class FIC(SpecModel):
    """Feedback inhibition control (Deco et al. 2014, J Neurosci 34:7886): each region's
    inhibitory weight ``parameter`` tuned so that the time average of its excitatory ``rate``
    (a derived variable or state of the model) sits at ``target``, noise-free.

    Every iteration integrates the experiment without noise for ``duration`` (in the
    experiment's time unit, as ``integration.duration``), discards ``transient`` and averages
    the rate over the rest; it stops when every region is within ``tolerance`` of the target
    and its rate has settled (the two halves of the window agree within ``tolerance``), or
    after ``max_iterations``. ``target`` and ``tolerance`` are in the rate's unit (Hz for
    ReducedWongWangExcInh's ``H_e``). :func:`brainspec.optimize.fic` runs it; as one of an
    optimisation's ``tuners`` it runs before every evaluation, at that evaluation's
    parameters.

    Examples
    --------
    >>> FIC().target, FIC().parameter, FIC().rate
    (3.0, 'J_i', 'H_e')
    >>> FIC(duration=500.0, transient=500.0)
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: FIC: transient (500.0) leaves nothing of duration (500.0) to average
      hint: make duration longer than transient
    """

    target: Annotated[float, Field(allow_inf_nan=False)] = 3.0
    tolerance: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 0.01
    max_iterations: Annotated[int, Field(ge=1)] = 50
    duration: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 2000.0
    transient: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 1000.0
    parameter: str = "J_i"
    rate: str = "H_e"

    @model_validator(mode="after")
    def _check(self) -> FIC:
        if self.transient >= self.duration:
            raise SpecError(
                f"transient ({self.transient}) leaves nothing of duration ({self.duration}) "
                "to average",
                hint="make duration longer than transient",
            )
        return self

    def tune(self, experiment, parameter_values=None, *, backend: str = "auto") -> dict:
        """The tuned weights of every member, ``{parameter: (members, nodes)}``
        (:func:`brainspec.optimize.fic.fic_values`)."""
        return behaviour("FIC.tune")(self, experiment, parameter_values, backend=backend)


class Optimization(SpecModel):
    """Fit ``free_parameters`` so that the experiment's observations match ``targets``.

    ``method="cma"`` is CMA-ES (:mod:`brainspec.optimize.cma`): each of its ``max_steps``
    generations draws ``population`` candidates (default ``4 + floor(3 ln n)`` for ``n``
    search dimensions: one per free parameter, one per node of a ``per_node`` one) around a
    mean that starts at the free parameters' values, with a spread ``sigma`` in the search
    space (the transformed, unbounded one), and runs them as one exploration of the
    experiment. ``method="tpe"`` is optuna's tree-structured Parzen estimator, ``population``
    trials per generation (every free parameter needs ``lo`` and ``hi``); ``method="adam"``
    follows the gradient of the loss through the whole simulation on the jax backend
    (:mod:`brainspec.optimize.gradient`), ``max_steps`` steps of size ``learning_rate`` in the
    search space. The loss is the weighted sum of the targets' losses; a member that fails
    counts as the worst.

    ``starts`` above 1 runs that many searches (CMA-ES and Adam), from the free parameters'
    values and from scrambled Sobol points over their box, every generation of all of them one
    exploration; the best of all is the result. ``replicates`` above 1 evaluates every
    candidate with that many noise realisations and averages its loss. ``start_from`` names
    another optimisation of the experiment, run first: this one starts from its best values
    (its own free parameters from them where it shares them, a global value broadcast to every
    node of a ``per_node`` one), the other's further parameters fixed at them: a global fit,
    then a regional one. ``tuners`` (:class:`FIC`) run before every evaluation, at its
    parameters (FIC's inhibitory weights depend on the global coupling). ``seed`` makes the
    search reproducible (with the experiment's noise seed, the whole fit).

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
    replicates: Annotated[int, Field(ge=1)] = 1
    start_from: str | None = None
    tuners: list[FIC] = Field(default_factory=list)
    seed: int | None = None

    @model_validator(mode="after")
    def _check(self) -> Optimization:
        if not self.free_parameters:
            raise SpecError("free_parameters is empty", hint="name at least one parameter")
        if not self.targets:
            raise SpecError("targets is empty", hint="give at least one target")
        return self

    def population_size(self, dims: int) -> int:
        """``population``, or CMA-ES's default ``4 + floor(3 ln dims)`` for a search of
        ``dims`` dimensions."""
        if self.population is not None:
            return self.population
        return 4 + int(3 * math.log(dims))
