"""Observations of a simulation: sampling monitors, the BOLD signal, functional connectivity.

- :mod:`~brainspec.observe.monitors`: :func:`raw`, :func:`subsample`, :func:`temporal_average`;
- :mod:`~brainspec.observe.bold`: the Balloon-Windkessel model, :func:`bold_signal`,
  :func:`bold_steady_state`;
- :mod:`~brainspec.observe.fc`: :func:`functional_connectivity`;
- :mod:`~brainspec.observe.fcd`: :func:`fcd` (and its :func:`fcd_histogram`), :func:`spectrum`;
- :mod:`~brainspec.observe.measures`: :func:`fc_sc_correlation`, :func:`metastability`;
- :mod:`~brainspec.observe.stream`: :class:`ObservationStream`, observations piece by piece;
- :mod:`~brainspec.observe.kinds`: the registry of observation kinds (:func:`register`,
  :func:`kind_of`, :data:`KINDS`);
- :mod:`~brainspec.observe.observe`: :func:`observe` evaluates an experiment's observations.

Examples
--------
>>> import numpy as np
>>> from brainspec.observe import subsample
>>> subsample(np.arange(4.0), np.arange(1, 5) * 1.0, period=2.0, dt=1.0)[1].tolist()
[1.0, 3.0]
"""

from brainspec.observe.bold import (
    DEFAULTS,
    FIELD_STRENGTHS,
    balloon_parameters,
    bold_equation,
    bold_signal,
    bold_steady_state,
)
from brainspec.observe.expressions import evaluate_expression
from brainspec.observe.fc import correlation_matrix, functional_connectivity
from brainspec.observe.fcd import fcd, fcd_histogram, fcd_values, spectrum
from brainspec.observe.kinds import KINDS, kind_of, register
from brainspec.observe.measures import fc_sc_correlation, metastability
from brainspec.observe.monitors import period_steps, raw, sample_rows, subsample, temporal_average
from brainspec.observe.observe import ObservationResult, observe
from brainspec.observe.stream import ObservationStream

__all__ = [
    "DEFAULTS",
    "FIELD_STRENGTHS",
    "KINDS",
    "ObservationResult",
    "ObservationStream",
    "balloon_parameters",
    "bold_equation",
    "bold_signal",
    "bold_steady_state",
    "correlation_matrix",
    "evaluate_expression",
    "fc_sc_correlation",
    "fcd",
    "fcd_histogram",
    "fcd_values",
    "functional_connectivity",
    "kind_of",
    "metastability",
    "observe",
    "period_steps",
    "raw",
    "register",
    "sample_rows",
    "spectrum",
    "subsample",
    "temporal_average",
]
