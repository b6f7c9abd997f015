"""TVB's monitors as brainspec observations, and back.

``Raw`` is the integration result itself, ``RawVoi`` a ``raw`` observation of its variables,
``SubSample`` and ``TemporalAverage`` the kinds ``subsample`` and ``temporal_average`` (the
same samples and times: TVB stamps an average at the middle of its window), ``Bold`` the kernel
BOLD kinds of :mod:`brainspec.observe.hrf` (:data:`KERNELS`), one observation per variable of
interest, with the kernel's parameters and ``hrf_length``. Every other monitor (the projections
EEG, MEG and iEEG, spatial and global averages, afferent coupling) is refused with a
:class:`~brainspec.SpecError`; so, going to TVB, is every kind TVB has no monitor for.

Examples
--------
>>> KERNELS["FirstOrderVolterra"]
'bold_volterra'
"""

from __future__ import annotations

import numpy as np

from brainspec.errors import SpecError
from brainspec.interop.tvb import tvb_module

__all__ = ["KERNELS", "monitors_from_tvb", "monitors_to_tvb"]

#: TVB's HRF kernel equation -> brainspec's kernel BOLD kind
KERNELS = {
    "FirstOrderVolterra": "bold_volterra",
    "Gamma": "bold_gamma",
    "DoubleExponential": "bold_double_exponential",
    "MixtureOfGammas": "bold_mixture_of_gammas",
}
_SAMPLING = {"SubSample": "subsample", "TemporalAverage": "temporal_average"}


def monitors_from_tvb(monitors, model) -> dict:
    """The observations of TVB monitors (``Raw`` gives none: it is the integration result),
    keyed by kind (``subsample``, ``temporal_average``, ``bold``; ``_2``... for more of one).

    Examples
    --------
    >>> from tvb.simulator import models, monitors
    >>> obs = monitors_from_tvb([monitors.Raw(), monitors.SubSample(period=2.0)],
    ...                         models.JansenRit())
    >>> {k: (o.kind, o.period) for k, o in obs.items()}
    {'subsample': ('subsample', 2.0)}
    """
    from brainspec.schema import Observation
    from brainspec.schema.dynamics import Parameter

    voi = [str(v) for v in model.variables_of_interest]
    states = list(model.state_variables)
    out: dict[str, Observation] = {}

    def add(base, observation):
        key, i = base, 1
        while key in out:
            i += 1
            key = f"{base}_{i}"
        out[key] = observation

    if monitors is None:
        return out
    if not isinstance(monitors, (list, tuple)):
        monitors = [monitors]
    for monitor in monitors:
        name = type(monitor).__name__
        if name == "Raw":
            continue
        indices = getattr(monitor, "variables_of_interest", None)
        every = indices is None or len(indices) == 0
        if every:
            chosen = voi
        else:
            chosen = [voi[int(i)] for i in np.asarray(indices).ravel()]
        unknown = [v for v in chosen if v not in states]
        if unknown:
            raise SpecError(
                f"TVB monitor {name} of {unknown}, which are not state variables",
                hint="observe state variables",
            )
        period = float(monitor.period)
        if name == "RawVoi":
            out_name = "raw" if every else "raw_" + "_".join(chosen)
            add(out_name, Observation(kind="raw", variables=None if every else chosen))
        elif name in _SAMPLING:
            variables = None if every else chosen  # None: the variables of interest
            add(
                _SAMPLING[name],
                Observation(kind=_SAMPLING[name], period=period, variables=variables),
            )
        elif name == "Bold":
            kernel = type(monitor.hrf_kernel).__name__
            if kernel not in KERNELS:
                raise SpecError(f"TVB Bold monitor with the kernel {kernel} does not convert")
            from brainspec.observe.hrf import KERNELS as OURS

            kind = KERNELS[kernel]
            given = dict(monitor.hrf_kernel.parameters)
            params = {k: Parameter(value=float(given[k])) for k in OURS[kind][1] if k in given}
            params["hrf_length"] = Parameter(value=float(monitor.hrf_length))
            for v in chosen:
                base = "bold" if len(chosen) == 1 else f"bold_{v}"
                add(base, Observation(kind=kind, period=period, expression=v, parameters=params))
        else:
            raise SpecError(
                f"TVB monitor {name} has no brainspec observation to convert to"
                + (
                    " (give brainspec its lead field: Observation(imaging_modality=..., "
                    "lead_field=...))"
                    if name in ("EEG", "MEG", "iEEG")
                    else ""
                ),
                hint="Raw, RawVoi, SubSample, TemporalAverage and Bold convert",
            )
    return out


def monitors_to_tvb(experiment, model) -> list:
    """TVB monitors for an experiment's observations: ``Raw`` first, then one per observation
    (a ``raw`` one of chosen variables as ``RawVoi``); ``model`` is the TVB model, whose
    variables of interest the monitors read.

    Examples
    --------
    >>> from brainspec import SimulationExperiment
    >>> from brainspec.schema import Observation
    >>> exp = SimulationExperiment(dynamics="JansenRit")
    >>> exp.observations = {"avg": Observation(kind="temporal_average", period=4.0)}
    >>> [type(m).__name__ for m in monitors_to_tvb(exp, exp.dynamics.to_tvb())]
    ['Raw', 'TemporalAverage']
    """
    monitors = tvb_module("monitors")
    equations = tvb_module("equations")
    voi = [str(v) for v in model.variables_of_interest]
    out = [monitors.Raw()]
    by_kind = {kind: name for name, kind in _SAMPLING.items()}
    kernels = {kind: name for name, kind in KERNELS.items()}
    for key, obs in experiment.observations.items():
        where = f"observation '{key}' ({obs.kind})"
        if obs.kind == "raw" and obs.variables is None:
            continue  # the Raw monitor's
        if obs.kind == "raw" or obs.kind in by_kind:
            chosen = obs.variables or voi
            missing = [v for v in chosen if v not in voi]
            if missing:
                raise SpecError(
                    f"{where}: {missing} are not variables of interest, which TVB's monitors read"
                )
            kwargs = {} if obs.kind == "raw" else {"period": float(obs.period)}
            if obs.variables is not None:
                kwargs["variables_of_interest"] = np.array([voi.index(v) for v in chosen])
            out.append(getattr(monitors, by_kind.get(obs.kind, "RawVoi"))(**kwargs))
        elif obs.kind in kernels:
            drive = (obs.expression or voi[0]).strip()
            if drive not in voi:
                raise SpecError(
                    f"{where}: TVB's Bold monitor is driven by a variable of interest, not "
                    f"'{drive}'",
                    hint=f"drive it by one of {voi}",
                )
            params = {k: float(p.value) for k, p in obs.parameters.items()}
            length = params.pop("hrf_length", 20_000.0)
            kernel = getattr(equations, kernels[obs.kind])()
            kernel.parameters.update(params)  # TVB derives factorial, gamma_a_1 ... itself
            out.append(monitors.Bold(period=float(obs.period), hrf_kernel=kernel,
                                     hrf_length=float(length),
                                     variables_of_interest=np.array([voi.index(drive)])))  # fmt: skip
        else:
            raise SpecError(
                f"{where}: TVB has no monitor for this kind",
                hint="raw, subsample, temporal_average and the kernel BOLD kinds convert",
            )
    return out
