"""The registry of observation kinds: what ``Observation.kind`` may name and how each is computed.

An observation kind is an object with

- ``name`` (``str``): what ``Observation(kind=...)`` and YAML files call it;
- ``needs_period`` (``bool``): whether an observation of this kind must give a ``period``;
- ``derived`` (``bool``): whether it is computed from another observation (its ``source``)
  rather than from the states; then ``default_source(observations)`` names the observation
  read when ``source`` is not given (``None``: the raw variables of interest), and a derived
  kind whose result is again a time series says so with ``series = True`` (other derived
  observations may then read it);
- ``compute(context, name, observation, source)``: the :class:`xarray.DataArray` of one
  observation, from an :class:`~brainspec.observe.context.ObservationContext` and, for a
  derived kind, the source's DataArray;
- optionally ``stream(context, name, observation)``, for a kind read from the states: an object
  whose ``feed(context)`` takes one piece of the run after the other (a context with those
  rows) and whose ``result()`` is the DataArray, so that a long run or an exploration's members
  are observed without holding their traces (:mod:`brainspec.observe.stream`). A kind without
  it is computed once on the whole trace, which is then held.

The built-in kinds are ``raw``, ``subsample``, ``temporal_average`` (:class:`Monitor`),
``bold`` (:class:`Bold`), TVB's kernel BOLD ``bold_volterra``, ``bold_gamma``,
``bold_double_exponential``, ``bold_mixture_of_gammas`` (:mod:`brainspec.observe.hrf`),
``eeg``, ``meg`` and ``seeg``
(:class:`~brainspec.observe.projection.SensorProjection`), and the derived ones of :mod:`brainspec.observe.derived`:
``functional_connectivity``, ``fcd``, ``spectrum`` and ``preprocessed``.
:func:`register` adds a kind object (``Observation(kind=obj)`` registers it too); the schema
checks every ``Observation.kind`` against this registry (:func:`kind_of`). A specification
names its kinds, so a process that reads it (a Dask worker, a later session) must register a
custom kind before it loads the file.

Examples
--------
>>> sorted(KINDS)
['bold', 'bold_double_exponential', 'bold_gamma', 'bold_mixture_of_gammas', 'bold_tvb', 'bold_volterra', 'eeg', 'fcd', 'functional_connectivity', 'meg', 'preprocessed', 'raw', 'seeg', 'spectrum', 'subsample', 'temporal_average']
>>> kind_of("bold").needs_period, kind_of("functional_connectivity").derived
(True, True)
>>> kind_of("fc_")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown observation kind 'fc_' (did you mean 'fcd'?)
  hint: the kinds are bold, bold_double_exponential, bold_gamma, bold_mixture_of_gammas, bold_tvb, bold_volterra, eeg, fcd, functional_connectivity, meg, preprocessed, raw, seeg, spectrum, subsample, temporal_average; brainspec.observe.register adds one
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from brainspec.errors import SpecError, did_you_mean
from brainspec.observe.bold import Hemodynamics
from brainspec.observe.context import Streamed
from brainspec.observe.derived import FCD, FunctionalConnectivity, Preprocessed, Spectrum, named
from brainspec.observe.hrf import KERNELS as HRF_KERNELS
from brainspec.observe.hrf import HRFBold
from brainspec.observe.monitors import (
    complete_windows,
    period_steps,
    raw,
    subsample,
    temporal_average,
)
from brainspec.observe.projection import SensorProjection

__all__ = [
    "KINDS",
    "Bold",
    "Monitor",
    "default_warmup",
    "interest_stream",
    "kind_of",
    "register",
]


class Monitor(Streamed):
    """A sampling of chosen state variables: ``raw``, ``subsample`` or ``temporal_average``.

    ``sample(values, times, period, dt)`` returns the sampled times and values; dims
    ``(time, node)`` for one variable, ``(time, variable, node)`` for several (default: the
    variables of interest). A ``windowed`` sampling (the temporal average) reads windows of
    ``period``, so a piece's rows after its last whole window wait for the next piece.
    """

    def __init__(self, name: str, sample, needs_period: bool, windowed: bool = False):
        self.name = name
        self.needs_period = needs_period
        self.windowed = windowed
        self._sample = sample

    def stream(self, context, name, observation):
        variables = observation.variables or context.interest
        return _Sampling(self, context, name, variables, observation.period)


class _Sampling:
    """A monitor's samples, piece by piece."""

    def __init__(self, monitor: Monitor, context, name, variables, period):
        self.monitor, self.context, self.name, self.period = monitor, context, name, period
        self.variables, self.index = context.indices(name, variables)
        if period is not None:
            self.steps = period_steps(period, context.dt)
        self.times, self.values = [], []
        self.waiting = None  # (times, values) after the last whole window

    def feed(self, context) -> None:
        values, times = context.trace[:, self.index], context.times
        if self.monitor.windowed:
            times, values, self.waiting = complete_windows(
                times, values, context.dt, self.steps, self.waiting
            )
        t, v = self.monitor._sample(values, times, self.period, context.dt)
        self.times.append(t)
        self.values.append(v)

    def result(self):
        shape = (0, len(self.index), *self.context.trace.shape[2:])
        times = np.concatenate(self.times) if self.times else np.empty(0)
        values = np.concatenate(self.values) if self.values else np.empty(shape)
        period, variables = self.period, self.variables
        attrs = {"kind": self.monitor.name, "period": -1.0 if period is None else float(period)}
        if len(variables) == 1:
            attrs["variable"] = variables[0]
            return self.context.label(self.name, values[:, 0], ["time", "node"], times, attrs)
        dims = ["time", "variable", "node"]
        array = self.context.label(self.name, values, dims, times, attrs)
        return array.assign_coords(variable=list(variables))


class Bold(Streamed):
    """The Balloon-Windkessel BOLD signal sampled every ``period`` (the TR), dims
    ``(time, node)``; driven by ``expression`` of the states (default: the first variable of
    interest, summed over modes), parameters from ``parameters`` (see
    :mod:`brainspec.observe.bold`).

    The hemodynamics start at the steady state of each region's drive at the first recorded
    row (after the experiment's transient), so a drive that is on does not switch on; and the
    samples of a warm-up are dropped, because the neural transient that every region shares
    still passes through the hemodynamics and would correlate them: ``parameters: {warmup:
    {value: ...}}`` in the run's time unit, by default :func:`default_warmup` (at least 20 s).

    The drive is a rate in 1/s whose scale is the user's choice (``expression`` scales it).
    The kind ``bold`` takes Friston's constants, ``bold_tvb`` those of TVB's ``BalloonModel``
    analyzer (:data:`brainspec.observe.bold.CONSTANTS`); ``parameters`` override either.

    The Balloon model was fitted for drives of order 0.1 to 1 (a steady drive of 0.1 gives
    1.06 % signal change, 0.5 gives 3.5 %, 1 gives 5.0 %; the response saturates above); a
    drive below ``-1/tau_f`` (-0.41) has no steady state and makes the hemodynamics diverge.
    """

    def __init__(self, name: str = "bold", constants: str = "friston"):
        self.name = name
        self.constants = constants

    def stream(self, context, name, observation):
        return _Hemodynamic(context, name, observation, self.constants)


class _Hemodynamic:
    """A BOLD observation, piece by piece: the drive of each piece through one
    :class:`~brainspec.observe.bold.Hemodynamics`."""

    def __init__(self, context, name, observation, constants="friston"):
        self.context, self.name, self.where = context, name, f"observation '{name}'"
        self.text, self.drive = context.drive(observation, self.where)
        self.params = {key: _values(p) for key, p in observation.parameters.items()}
        self.constants = constants
        warmup = self.params.pop("warmup", None)
        self.period = float(observation.period)
        self.to_ms = context.in_seconds * 1e3
        diverged = "nan" if context.keep_batch else "raise"  # a sweep: that member's NaN
        with named(self.where):
            self.blood = Hemodynamics(
                context.dt * self.to_ms, self.period * self.to_ms, start="steady",
                diverged=diverged, constants=constants, **self.params,
            )  # fmt: skip
        if warmup is None:
            warmup = default_warmup(self.blood.p) / self.to_ms
        elif np.ndim(warmup) or warmup < 0:
            raise SpecError(f"{self.where}: warmup must be one number, not negative")
        self.warmup = float(warmup)
        self.first_time = self.last_time = None
        self.times, self.values = [], []

    def feed(self, context) -> None:
        if not len(context.times):
            return
        if self.first_time is None:
            self.first_time = float(context.times[0])
        self.last_time = float(context.times[-1])
        z = self.drive(context.trace)
        with named(self.where):
            t, y = self.blood.feed(z, context.times * self.to_ms)
        t = t / self.to_ms
        kept = t >= self.first_time + self.warmup - 1e-9 * self.period
        self.times.append(t[kept])
        self.values.append(y[kept])

    def result(self):
        params = self.params
        attrs = {
            "kind": "bold",
            "period": self.period,
            "warmup": self.warmup,
            "start": "steady state of the first drive",
            "expression": self.text,
            "constants": self.constants,
            "units": "" if "V0" in params else "%",
            "parameters": json.dumps({k: np.asarray(v).tolist() for k, v in params.items()}),
        }
        if not self.times or not sum(t.size for t in self.times):
            span = (
                f"from {self.first_time:g} to {self.last_time:g}"
                if self.first_time is not None
                else "no rows"
            )
            raise SpecError(
                f"{self.where}: no BOLD sample after the warm-up of {self.warmup:g} "
                f"{self.context.scale} (the run records {span})",
                hint="a longer run, or parameters: {warmup: {value: ...}} shorter",
            )
        times = np.concatenate(self.times)
        values = np.concatenate(self.values)
        return self.context.label(self.name, values, ["time", "node"], times, attrs)


def default_warmup(params) -> float:
    """The BOLD warm-up (ms): eight times the slowest hemodynamic time constant, at least
    20 s (20 s with the default constants, whose slowest is tau_f = 2.44 s).

    Examples
    --------
    >>> from brainspec.observe.bold import balloon_parameters
    >>> default_warmup(balloon_parameters()), default_warmup(balloon_parameters(tau_o=4.0))
    (20000.0, 32000.0)
    """
    slowest = max(float(np.max(params[k])) for k in ("tau_s", "tau_f", "tau_o"))
    return 1e3 * max(20.0, 8.0 * slowest)


def _every_row(values, times, period, dt):
    return raw(values, times)


_RAW = Monitor("raw", _every_row, needs_period=False)


def interest_stream(context):
    """The raw trace of the variables of interest, named ``raw``, piece by piece: a derived
    kind's default source."""
    return _Sampling(_RAW, context, "raw", context.interest, None)


def _values(param) -> Any:
    value = param.value
    return np.asarray(value, dtype=float)[:, None] if isinstance(value, list) else float(value)


KINDS: dict[str, Any] = {}


def register(kind) -> str:
    """Add ``kind`` (see the module docstring) to :data:`KINDS`; its name.

    Registering the same object again is a no-op; a taken name with another object is refused.

    Examples
    --------
    >>> register(KINDS["raw"])
    'raw'
    >>> register(object())
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: an observation kind needs name, needs_period, derived, compute
      hint: see brainspec.observe.kinds for what each means
    """
    name = getattr(kind, "name", None)
    ok = isinstance(name, str) and name.isidentifier() and callable(getattr(kind, "compute", None))
    flags = [getattr(kind, flag, None) for flag in ("needs_period", "derived")]
    ok = ok and all(isinstance(flag, bool) for flag in flags)
    if ok and kind.derived:
        ok = callable(getattr(kind, "default_source", None))
    if not ok:
        raise SpecError(
            "an observation kind needs name, needs_period, derived, compute"
            + (" and default_source" if getattr(kind, "derived", False) is True else ""),
            hint="see brainspec.observe.kinds for what each means",
        )
    taken = KINDS.get(name)
    if taken is not None and taken is not kind:
        raise SpecError(
            f"observation kind '{name}' is taken by {type(taken).__name__}",
            hint="give the new kind another name",
        )
    KINDS[name] = kind
    return name


def kind_of(kind):
    """The registered kind named ``kind`` (an object is registered first)."""
    if not isinstance(kind, str):
        kind = register(kind)
    found = KINDS.get(kind)
    if found is None:
        raise SpecError(
            f"unknown observation kind '{kind}'{did_you_mean(kind, KINDS)}",
            hint=f"the kinds are {', '.join(sorted(KINDS))}; brainspec.observe.register adds one",
        )
    return found


for _kind in (
    _RAW,
    Monitor("subsample", subsample, needs_period=True),
    Monitor("temporal_average", temporal_average, needs_period=True, windowed=True),
    Bold(),
    Bold("bold_tvb", constants="tvb"),
    FunctionalConnectivity(),
    FCD(),
    Spectrum(),
    Preprocessed(),
    *(SensorProjection(modality) for modality in ("eeg", "meg", "seeg")),
    *(HRFBold(kind) for kind in HRF_KERNELS),
):
    register(_kind)
