"""Specification of explorations: declarative sweeps over parameters and initial values.

Examples
--------
>>> ExplorationAxis(parameter="m", explored_values=[0.5, 1.0, 2.0]).values()
[0.5, 1.0, 2.0]
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from brainspec.errors import SpecError, did_you_mean
from brainspec.schema.base import SpecModel
from brainspec.schema.dynamics import Range
from brainspec.schema.optimization import FIC

__all__ = ["REDUCTIONS", "Exploration", "ExplorationAxis"]


class ExplorationAxis(SpecModel):
    """One axis of a sweep: what varies (a parameter, or a state variable's initial value) and
    its values (``explored_values`` or a sampled ``domain``).

    ``parameter`` names a model parameter, a coupling parameter as ``coupling.<name>`` or a
    stimulus parameter as ``stimulus.<stimulus>.<name>``; ``integration: step_size`` sweeps the
    integration step (members then have different time grids, so such a sweep keeps reductions).
    A model parameter's ``explored_values`` may also be one list per member, a value per node
    (:attr:`per_node`; a ``zip`` exploration's axis, as a fit's generations are).

    Examples
    --------
    >>> ExplorationAxis(parameter="m", explored_values=[0.5, 1.0, 2.0]).values()
    [0.5, 1.0, 2.0]
    >>> ExplorationAxis(parameter="k", domain=Range(lo=0, hi=1, n=3)).values()
    [0.0, 0.5, 1.0]
    >>> ExplorationAxis(parameter="k", explored_values=[[1, 2], [3, 4]]).per_node
    True
    """

    parameter: str | None = None
    state_variable: str | None = None
    integration: Literal["step_size"] | None = None
    explored_values: list[float] | list[list[float]] | None = None
    domain: Range | None = None

    @model_validator(mode="after")
    def _check(self) -> ExplorationAxis:
        given = [
            x for x in (self.parameter, self.state_variable, self.integration) if x is not None
        ]
        if len(given) != 1:
            raise SpecError("give exactly one of parameter, state_variable or integration")
        if (self.explored_values is None) == (self.domain is None):
            raise SpecError("give exactly one of explored_values or domain")
        if self.explored_values is not None and not self.explored_values:
            raise SpecError("explored_values is empty")
        if self.per_node:
            if self.parameter is None:
                raise SpecError(
                    "explored_values per node are for a model parameter",
                    hint="give the initial values or step sizes as a list of numbers",
                )
            if len({len(v) for v in self.explored_values}) != 1:
                raise SpecError(
                    f"explored_values of '{self.parameter}' per node have different lengths",
                    hint="give every member one value per node of the network",
                )
        return self

    @property
    def per_node(self) -> bool:
        """Whether each member's value is a list, one value per node."""
        values = self.explored_values
        return bool(values) and isinstance(values[0], list)

    @property
    def target(self) -> str:
        """The name of what this axis varies."""
        return next(x for x in (self.parameter, self.state_variable, self.integration) if x)

    @property
    def size(self) -> int | float:
        """How many values this axis takes, counted without making them (see ``Range.size``)."""
        if self.explored_values is not None:
            return len(self.explored_values)
        return self.domain.size

    def values(self) -> list[float]:
        """The values this axis takes."""
        if self.explored_values is not None:
            return list(self.explored_values)
        return self.domain.values()


REDUCTIONS = ("final", "mean", "std", "min", "max", "ptp", "dominant_frequency")


class Exploration(SpecModel):
    """A declarative sweep over one or more axes, combined as a ``product`` or ``zip``.

    Every observation of the experiment (BOLD, FC ...) is computed for every member, streamed
    as the members run (``ExplorationResult.observations``). ``keep`` says what else is kept of
    each member: ``"trace"`` (every ``subsample``-th row), a list of reductions computed per
    member and variable (``final``, ``mean``, ``std``, ``min``, ``max``, ``ptp``,
    ``dominant_frequency`` in Hz for ms time), so that memory grows with the number of members,
    not members x steps, or ``[]`` (nothing). Left out, it is ``"trace"`` for an experiment
    without observations and ``[]`` for one with them: traces are kept when asked. ``chunk_size`` fixes how many members run
    together (default: as many as fit the memory budget).

    ``noise`` says how members draw their noise: ``"common"`` (the default, common random
    numbers) gives every member the noise of the experiment's single run with the same seed, so
    a member equals the single run with its values and differences between members are the
    parameters' doing, not the noise's; ``"independent"`` gives member ``i`` its own stream,
    seeded by ``(seed, i)``. Either way results do not depend on chunking. In a sweep of the
    step size the draws cannot be the same: with common noise every member follows one Brownian
    path, drawn on the finest step (each member's increment is the sum of the finer ones), so
    each step size must be a whole multiple of the smallest; members at the smallest step equal
    the single run at that step.

    ``replicates`` above 1 runs every member that many times with other noise, along a last
    ``replicate`` dimension, so that a measure's spread across noise realisations comes with
    it (``result.observations["fc"].std("replicate")``). Replicate 0 draws the single run's
    noise; replicate ``r`` draws from the stream seeded by ``(seed, r)``, shared by every
    member of that replicate with common noise (their own ``(seed, member)`` streams with
    independent noise).

    ``tuners`` (:class:`~brainspec.schema.FIC`) run before the members do, each member tuned
    at its own values (feedback inhibition control's weights depend on the global coupling),
    all members of a chunk in one batched tuning run per iteration.

    Examples
    --------
    >>> e = Exploration(name="mass_sweep",
    ...                 space=ExplorationAxis(parameter="m", explored_values=[0.5, 1.0, 2.0]))
    >>> [axis.parameter for axis in e.axes]
    ['m']
    >>> Exploration(space=e.space, keep=["mean", "median"])
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: Exploration.keep: unknown reduction 'median' (did you mean 'mean' or 'min'?)
      hint: keep 'trace' or a list of: final, mean, std, min, max, ptp, dominant_frequency; observations (BOLD, FC ...) are the experiment's, computed for every member
    """

    name: str | None = None
    space: ExplorationAxis | list[ExplorationAxis]
    mode: Literal["product", "zip"] = "product"
    keep: str | list[str] | None = None
    subsample: Annotated[int, Field(ge=1)] = 1
    chunk_size: Annotated[int, Field(ge=1)] | None = None
    noise: Literal["common", "independent"] = "common"
    replicates: Annotated[int, Field(ge=1)] = 1
    tuners: list[FIC] = Field(default_factory=list)

    @field_validator("keep")
    @classmethod
    def _check_keep(cls, value: str | list[str] | None) -> str | list[str] | None:
        if value is None or value == "trace":
            return value
        for item in [value] if isinstance(value, str) else value:
            if item not in REDUCTIONS:
                raise SpecError(
                    f"unknown reduction '{item}'{did_you_mean(item, REDUCTIONS)}",
                    hint="keep 'trace' or a list of: "
                    + ", ".join(REDUCTIONS)
                    + "; observations (BOLD, FC ...) are the experiment's, computed for every "
                    "member",
                )
        return [value] if isinstance(value, str) else value

    def to_data(self) -> dict:
        """Plain data; ``keep: []`` (nothing besides the observations) is written, not left
        out like other empty entries, since leaving it out means the default."""
        data = super().to_data()
        if self.keep != []:
            return data
        return {k: data.get(k, []) for k in type(self).model_fields if k in data or k == "keep"}

    @property
    def reductions(self) -> list[str]:
        """The reductions kept (empty when the trace is kept)."""
        return [] if self.keep in (None, "trace") else list(self.keep)

    @property
    def keeps_trace(self) -> bool:
        """Whether each member's trace is kept (``keep`` left out counts as ``"trace"`` until
        :meth:`resolved` says otherwise)."""
        return self.keep in (None, "trace")

    def resolved(self, observed: bool) -> Exploration:
        """This exploration with ``keep`` given: as it is, or by default ``[]`` when the
        experiment has observations (``observed``) and ``"trace"`` when it has none.

        Examples
        --------
        >>> e = Exploration(space=ExplorationAxis(parameter="a", explored_values=[1.0]))
        >>> e.resolved(observed=True).keep, e.resolved(observed=False).keep
        ([], 'trace')
        """
        if self.keep is not None:
            return self
        return self.model_copy(update={"keep": [] if observed else "trace"})

    @property
    def axes(self) -> list[ExplorationAxis]:
        """The axes as a list."""
        return self.space if isinstance(self.space, list) else [self.space]
