"""The derived observation kinds: computed from another observation (their ``source``).

- :class:`FunctionalConnectivity` (``functional_connectivity``), :class:`FCD` (``fcd``),
  :class:`Spectrum` (``spectrum``) and :class:`Preprocessed` (``preprocessed``: the source
  detrended, band-passed, optionally without its global signal, z-scored).

Each reads its ``parameters`` by name (:func:`parameters`: unknown names are refused with the
known ones listed) and names its source in its attrs. :mod:`brainspec.observe.kinds` registers
them.

Examples
--------
>>> FunctionalConnectivity().default_source({"b": type("Obs", (), {"kind": "bold"})()})
'b'
"""

from __future__ import annotations

import contextlib

import numpy as np
import xarray as xr

from brainspec.errors import SpecError, did_you_mean
from brainspec.observe.fc import functional_connectivity
from brainspec.observe.fcd import fcd, spectrum
from brainspec.observe.preprocess import BAND, preprocess

__all__ = [
    "FCD",
    "FunctionalConnectivity",
    "Preprocessed",
    "Spectrum",
    "named",
    "parameters",
]


@contextlib.contextmanager
def named(where: str):
    """A SpecError raised inside names the observation."""
    try:
        yield
    except SpecError as err:
        raise SpecError(f"{where}: {err.message}", hint=err.hint) from None


def parameters(name: str, observation, known: dict, what: str) -> dict:
    """``observation.parameters`` as numbers, ``known`` giving each name and its default
    (``None``: not set); an unknown name is a SpecError that lists the known ones."""
    given = {key: p.value for key, p in observation.parameters.items()}
    for key in given:
        if key not in known:
            raise SpecError(
                f"observation '{name}': unknown parameter '{key}'{did_you_mean(key, known)}",
                hint=f"{what} takes {', '.join(known)}",
            )
    return known | given


def _first_bold(observations) -> str | None:
    return next((n for n, o in observations.items() if o.kind == "bold"), None)


class FunctionalConnectivity:
    """The correlation across nodes of the observation named by ``source`` (default: the first
    BOLD observation, else the raw variables of interest), dims ``(node, node_)``;
    ``parameters``: ``discard`` (time dropped at the start), ``fisher_z`` (1: the Fisher z,
    ``arctanh(r)``, of each correlation; the diagonal is then NaN)."""

    name = "functional_connectivity"
    needs_period = False
    derived = True

    def default_source(self, observations) -> str | None:
        return _first_bold(observations)

    def compute(self, context, name, observation, source):
        known = {"discard": 0.0, "fisher_z": 0.0}
        params = parameters(name, observation, known, "a functional connectivity")
        data = functional_connectivity(source, discard=params["discard"])
        if params["fisher_z"]:
            diagonal = xr.DataArray(np.eye(data.sizes["node"], dtype=bool), dims=("node", "node_"))
            with np.errstate(divide="ignore"):
                data = np.arctanh(data.clip(-1.0, 1.0)).where(~diagonal).transpose(*data.dims)
        data.attrs.update(kind=self.name, source=source.name, fisher_z=int(params["fisher_z"]))
        data.name = name
        return data


class FCD:
    """FCD (:func:`brainspec.observe.fcd.fcd`) of the observation named by ``source``
    (default: the first BOLD observation, else the raw variables of interest), dims
    ``(window, window_)``; ``parameters``: ``window`` and ``step`` in the run's time unit
    (default 60 s and 2 s)."""

    name = "fcd"
    needs_period = False
    derived = True

    def default_source(self, observations) -> str | None:
        return _first_bold(observations)

    def compute(self, context, name, observation, source):
        second = 1.0 / context.in_seconds
        known = {"window": 60.0 * second, "step": 2.0 * second}
        params = parameters(name, observation, known, "an FCD")
        with named(f"observation '{name}'"):
            data = fcd(source, params["window"], params["step"])
        for dim in ("window", "window_"):
            data[dim].attrs["units"] = context.scale
        data.attrs.update(kind=self.name, source=source.name)
        data.name = name
        return data


class Spectrum:
    """The power spectral density (Welch; :func:`brainspec.observe.fcd.spectrum`) of the
    observation named by ``source`` (default: the raw variables of interest), dims
    ``(frequency, node)`` in Hz with the coordinate ``peak_frequency``; ``parameters``:
    ``segment`` (the length of Welch's segments in the run's time unit; default a quarter of
    the series) and ``discard`` (time dropped at the start)."""

    name = "spectrum"
    needs_period = False
    derived = True

    def default_source(self, observations) -> str | None:
        return None

    def compute(self, context, name, observation, source):
        known = {"segment": None, "discard": 0.0}
        params = parameters(name, observation, known, "a spectrum")
        times = source["time"].values
        if params["discard"] and times.size:
            source = source.sel(time=times[times >= times[0] + params["discard"]])
        with named(f"observation '{name}'"):
            data = spectrum(source, params["segment"], time_unit=context.scale)
        data.attrs.update(kind=self.name, source=source.name)
        data.name = name
        return data


class Preprocessed:
    """The observation named by ``source`` (default: the first BOLD observation) preprocessed
    as empirical BOLD is (:func:`brainspec.observe.preprocess.preprocess`), dims as the
    source; ``parameters``: ``detrend`` (1/0, default 1), ``band_lo``/``band_hi`` (Hz, default
    0.01 and 0.1; ``band_hi: 0`` leaves it unfiltered), ``global_signal`` (1/0, default 0),
    ``zscore`` (1/0, default 1). An FC whose ``source`` is this observation is the FC of the
    preprocessed signal."""

    name = "preprocessed"
    needs_period = False
    derived = True
    series = True  # a time series: other derived observations may read it

    def default_source(self, observations) -> str | None:
        return _first_bold(observations)

    def compute(self, context, name, observation, source):
        known = {"detrend": 1.0, "band_lo": BAND[0], "band_hi": BAND[1], "global_signal": 0.0,
                 "zscore": 1.0}  # fmt: skip
        p = parameters(name, observation, known, "a preprocessing")
        band = (p["band_lo"], p["band_hi"]) if p["band_hi"] else None
        with named(f"observation '{name}'"):
            data = preprocess(
                source, detrend=bool(p["detrend"]), band=band,
                global_signal=bool(p["global_signal"]), zscore=bool(p["zscore"]),
                time_unit=context.scale,
            )  # fmt: skip
        data.attrs.update(kind=self.name, source=source.name)
        data.name = name
        return data
