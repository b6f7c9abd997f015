"""Specification of observations: what is recorded besides the raw states.

Kinds: ``raw`` (every step), ``subsample`` (every ``period``), ``temporal_average`` (the mean
over each ``period``), ``bold`` (the Balloon-Windkessel BOLD signal sampled every ``period`` = TR,
driven by ``expression`` or the first variable of interest), and ``functional_connectivity``
(the correlation across nodes of the observation named by ``source``); ``kind`` is checked
against the registry of :mod:`brainspec.observe.kinds`, which may hold kinds of one's own
(``kind=`` also takes such a kind object, which is then registered). An observation with
``imaging_modality: BOLD`` is of kind ``bold``, ``EEG`` of ``eeg``, ``MEG`` of ``meg`` and
``SEEG`` (or ``iEEG``) of ``seeg``: projections of the regions' activity onto sensors through
a ``lead_field`` (a named one such as ``"tvb-data:eeg_65"``, or a file of one's own; see
:mod:`brainspec.observe.projection`).

Examples
--------
>>> Observation(imaging_modality="BOLD", period=2000.0).kind
'bold'
>>> Observation(period=1.0).kind
'subsample'
>>> Observation(kind="functional_connectivity").source is None
True
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field, field_validator, model_validator

from brainspec.errors import SpecError
from brainspec.schema.base import SpecModel, behaviour
from brainspec.schema.dynamics import Parameter

__all__ = ["MODALITIES", "Observation"]

#: imaging modality -> the kind of observation it is
MODALITIES = {"BOLD": "bold", "EEG": "eeg", "MEG": "meg", "SEEG": "seeg", "IEEG": "seeg"}


class Observation(SpecModel):
    """One observation of the simulated states (see the module docstring)."""

    name: str | None = None
    kind: str | None = None
    imaging_modality: str | None = None
    period: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    variables: list[str] | None = None
    expression: str | None = None
    source: str | None = None
    lead_field: str | None = None
    parameters: dict[str, Parameter] = Field(default_factory=dict)

    @field_validator("kind", mode="before")
    @classmethod
    def _registered(cls, kind: Any) -> Any:
        """A kind object is registered and stands for its name; a name must be registered."""
        if kind is None:
            return None
        return behaviour("Observation.kind")(kind).name

    @model_validator(mode="after")
    def _kind(self) -> Observation:
        modality = (self.imaging_modality or "").upper()
        if modality and modality not in MODALITIES:
            raise SpecError(
                f"imaging_modality '{self.imaging_modality}' is not supported",
                hint=f"use one of {', '.join(MODALITIES)}, or leave it out",
            )
        if self.kind is None:
            if modality:
                self.kind = MODALITIES[modality]
            elif self.period is not None:
                self.kind = "subsample"
            else:
                self.kind = "raw"
        if behaviour("Observation.kind")(self.kind).needs_period and self.period is None:
            raise SpecError(f"a {self.kind} observation needs a period (ms)")
        for key, param in self.parameters.items():
            if param.name is None:
                param.name = key
        return self
