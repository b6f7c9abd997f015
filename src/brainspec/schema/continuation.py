"""Specification of a numerical continuation (bifurcation analysis) of equilibria and cycles.

Examples
--------
>>> c = Continuation(free_parameters={"mu": Range(lo=-0.1, hi=0.6)}, ds=0.01)
>>> c.parameter, c.initial_state
('mu', 'fixed_points')

A start from a time integration (TVB-O writes it this way):

>>> c = Continuation(free_parameters={"mu": Range(lo=0.12, hi=0.5)}, cycles=True,
...                  initial_state={"method": "time_integration", "duration": 2000})
>>> c.initial_state
TimeIntegration(method='time_integration', duration=2000.0)
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from brainspec.errors import SpecError
from brainspec.schema.base import SpecModel, behaviour
from brainspec.schema.dynamics import Range

__all__ = ["Continuation", "TimeIntegration"]

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]


class TimeIntegration(SpecModel):
    """Start from where a time integration at the start value of the parameter settles.

    ``duration`` is in the model's time unit (default: the experiment's
    ``integration.duration``, converted from its ``time_scale``). The integration starts from the model's initial values; where
    it settles on an equilibrium, the equilibrium branch starts there; where it settles on a
    periodic orbit (and ``cycles`` is on), the family of cycles starts from that orbit (no
    Hopf point needed) and the equilibrium branches from every fixed point, as by default.
    """

    method: Literal["time_integration"] = "time_integration"
    duration: Positive | None = None


class Continuation(SpecModel):
    """Pseudo-arclength continuation in one free parameter (two for codimension-2 curves).

    ``free_parameters`` maps the continued parameter to its interval (a second entry, when
    given, is the second parameter of codimension-2 continuation of the special points found).
    ``initial_state`` is where branches start:

    - ``"fixed_points"`` (the default): every equilibrium the phase-plane analysis
      (:func:`brainspec.analysis.fixed_points`) finds at the start of the interval and at
      the model's value of the parameter (clipped into the interval), and where Newton's
      method from the initial values leads at the latter, so that every branch
      through one of them is in the diagram (a start lying on a branch already traced is
      skipped: branches that meet, e.g. at a fold, are one branch);
    - ``"newton"`` (a Newton solve from the initial values) or a state given by name (a
      dict): one start at the model's value of the parameter (clipped into the interval),
      the branch through it only (the behaviour before every branch was started);
    - ``{"method": "time_integration", "duration": ...}`` (:class:`TimeIntegration`), or
      ``"integration"`` (the same over the experiment's ``integration.duration``): the state
      a time integration at the model's value settles on. An equilibrium starts the one
      branch through it; a periodic orbit starts a family of cycles (with ``cycles``), and
      the equilibria then start as with ``"fixed_points"`` (as they do when it settles on
      neither; with ``cycles``, that is an error: integrate longer).

    ``ds`` is the first arclength step, adapted between ``ds_min`` and ``ds_max``; ``cycles``
    continues the periodic orbits born at Hopf points (and the one a time integration
    settles on).
    """

    name: str | None = None
    free_parameters: dict[str, Range]
    ds: Positive = 0.01
    ds_min: Positive = 1e-6
    ds_max: Positive = 0.1
    max_steps: Annotated[int, Field(ge=1)] = 2000
    initial_state: (
        Literal["newton", "integration", "fixed_points"] | TimeIntegration | dict[str, float]
    ) = "fixed_points"
    cycles: bool = False
    codim2: bool = False

    @model_validator(mode="after")
    def _check(self) -> Continuation:
        if not 1 <= len(self.free_parameters) <= 2:
            raise SpecError("give one free parameter (and a second for codimension-2 curves)")
        if self.codim2 and len(self.free_parameters) != 2:
            raise SpecError("codim2 needs two free parameters")
        if not self.ds_min <= self.ds <= self.ds_max:
            raise SpecError(
                f"need ds_min <= ds <= ds_max (got {self.ds_min}, {self.ds}, {self.ds_max})"
            )
        return self

    @property
    def parameter(self) -> str:
        """The (first) continued parameter."""
        return next(iter(self.free_parameters))

    @classmethod
    def from_yaml(cls, source: str | Path, dialect: str | None = None) -> Continuation:
        """Load a continuation from YAML text or a ``.yaml`` file, TVB-O's continuation files
        included (``free_parameters`` as a list, ``branches`` from ``hopf:all``: see
        :mod:`brainspec.io.tvbo_files`); a file's ``dynamics`` names the model whose parameters
        it must continue. ``SimulationExperiment.from_yaml`` reads the same file as an
        experiment with that model, keeping what has no field here.

        Examples
        --------
        >>> c = Continuation.from_yaml(
        ...     "dynamics: Generic2dOscillator\\nfree_parameters: [{name: a, domain: {lo: -5, hi: 5}}]\\n")
        >>> c.parameter, c.free_parameters["a"].lo
        ('a', -5.0)
        """
        return behaviour("Continuation.from_yaml")(cls, source, dialect)
