"""BOLD as TVB's ``Bold`` monitor makes it: the neural drive convolved with a haemodynamic
response function (HRF) kernel.

Kinds ``bold_volterra`` (TVB's default, the first-order Volterra kernel of the Balloon model,
Friston et al. 2000, doi:10.1006/nimg.2000.0630), ``bold_gamma`` (Boynton et al. 1996),
``bold_double_exponential`` (Polonsky et al. 2000) and ``bold_mixture_of_gammas`` (Glover 1999,
the SPM-like canonical HRF), with the kernels and defaults of TVB's documentation
(``tvb.datatypes.equations``; :data:`KERNELS`; the gamma and double-exponential kernels are
scaled to a peak of ``a``).

The scheme, TVB's, for comparison with TVB's runs: the drive is averaged over 4 ms (whole
steps), the averages of the last ``hrf_length`` (20 s) kept, and at every ``period`` (the TR)
the kernel, sampled every 4 ms over ``hrf_length``, is applied to them; the Volterra kernel's
BOLD is ``k_1 V_0 (sum - 1)``. Two properties of TVB's monitor come with it and are kept so the
numbers agree: the history starts **zero-filled** (the first 20 s of BOLD see a drive that
was 0 before the run: discard them), and the newest 4-ms average is weighted by the kernel's
*last* value (about 0 after 20 s) and the one before by its first, so the response lags the
drive by one 4-ms step. :class:`~brainspec.observe.kinds.Bold` (kind ``bold``) integrates the
Balloon-Windkessel equations instead.

Examples
--------
>>> t = np.arange(0, 20.0, 0.004)  # s
>>> round(float(t[np.argmax(KERNELS["bold_volterra"][0](t, **KERNELS["bold_volterra"][1]))]), 3)
0.8
"""

from __future__ import annotations

import math

import numpy as np

from brainspec.errors import SpecError
from brainspec.observe.context import Streamed

__all__ = ["INTERIM_MS", "KERNELS", "HRFBold", "hrf"]

#: the averaging period of the drive (ms): TVB's stock sample rate of 1/4 per ms
INTERIM_MS = 4.0


def _volterra(t, tau_s, tau_f, k_1, V_0):
    w = np.sqrt(1.0 / tau_f - 1.0 / (4.0 * tau_s**2))
    return np.exp(-0.5 * t / tau_s) * np.sin(w * t) / (3.0 * w)


def _gamma(t, tau, n, a):
    shape = (t / tau) ** (n - 1) * np.exp(-t / tau) / (tau * math.factorial(int(n) - 1))
    return a * shape / shape.max()


def _double_exponential(t, tau_1, f_1, amp_1, tau_2, f_2, amp_2, a):
    shape = amp_1 * np.exp(-t / tau_1) * np.sin(2 * np.pi * f_1 * t) - amp_2 * np.exp(
        -t / tau_2
    ) * np.sin(2 * np.pi * f_2 * t)
    return a * shape / shape.max()


def _mixture_of_gammas(t, a_1, a_2, l, c):  # noqa: E741 - the kernel's lambda, as TVB names it
    return (l * t) ** (a_1 - 1) * np.exp(-l * t) / math.gamma(a_1) - c * (l * t) ** (
        a_2 - 1
    ) * np.exp(-l * t) / math.gamma(a_2)


#: kind -> (kernel of time in s, default parameters)
KERNELS = {
    "bold_volterra": (_volterra, {"tau_s": 0.8, "tau_f": 0.4, "k_1": 5.6, "V_0": 0.02}),
    "bold_gamma": (_gamma, {"tau": 1.08, "n": 3.0, "a": 0.1}),
    "bold_double_exponential": (
        _double_exponential,
        {
            "tau_1": 7.22,
            "f_1": 0.03,
            "amp_1": 0.1,
            "tau_2": 7.4,
            "f_2": 0.12,
            "amp_2": 0.1,
            "a": 0.1,
        },
    ),
    "bold_mixture_of_gammas": (_mixture_of_gammas, {"a_1": 6.0, "a_2": 13.0, "l": 1.0, "c": 0.4}),
}


def hrf(kind: str, length_ms: float = 20_000.0, **params) -> np.ndarray:
    """The kernel of ``kind`` sampled every :data:`INTERIM_MS` over ``length_ms`` (at
    ``0, L/S, 2 L/S, ...`` s for ``S = ceil(length / 4 ms)`` samples, TVB's grid)."""
    function, defaults = KERNELS[kind]
    steps = math.ceil(length_ms / INTERIM_MS)
    times = np.arange(steps) * (length_ms / 1000.0 / steps)
    return function(times, **(defaults | params))


class HRFBold(Streamed):
    """A kernel BOLD kind (see the module docstring): dims ``(time, node)``, sampled every
    ``period`` (a whole number of 4-ms averages); ``parameters``: the kernel's (see
    :data:`KERNELS`) and ``hrf_length`` (ms, default 20 000)."""

    def __init__(self, name: str):
        self.name = name

    def stream(self, context, name, observation):
        return _Convolved(self.name, context, name, observation)


class _Convolved:
    """The kernel BOLD of a run, piece by piece."""

    def __init__(self, kind, context, name, observation):
        from brainspec.observe.derived import parameters

        self.kind, self.context, self.name = kind, context, name
        where = f"observation '{name}'"
        known = KERNELS[kind][1] | {"hrf_length": 20_000.0}
        given = parameters(name, observation, known, f"a {kind} observation")
        self.length = given.pop("hrf_length")
        self.params = given
        to_ms = context.in_seconds * 1e3
        self.dt_ms = context.dt * to_ms
        self.istep = round(INTERIM_MS / self.dt_ms)
        if self.istep < 1 or abs(self.istep * self.dt_ms - INTERIM_MS) > 1e-9:
            raise SpecError(
                f"{where}: the step ({self.dt_ms:g} ms) must divide TVB's 4-ms averages",
                hint="a step of 4 ms divided by a whole number (0.1, 0.5, 1, 2 or 4 ms ...)",
            )
        self.period_ms = float(observation.period) * to_ms
        self.every = round(self.period_ms / INTERIM_MS)  # averages per sample
        if abs(self.every * INTERIM_MS - self.period_ms) > 1e-6:
            raise SpecError(
                f"{where}: the period ({self.period_ms:g} ms) must be a multiple of 4 ms",
                hint="a TR such as 500, 1000 or 2000 ms",
            )
        kernel = hrf(kind, self.length, **self.params)
        # the window of the last S averages, oldest first: TVB's ring weights the newest by
        # the kernel's last value and the one before it by its first
        self.weights = np.concatenate([kernel[-2::-1], kernel[-1:]])
        self.text, self.drive = context.drive(observation, where)
        self.to_ms = to_ms
        self.history = None  # the last S averages, oldest first (zeros before the run)
        self.waiting = None  # the drive's rows after the last whole 4-ms group
        self.count = 0  # averages made so far
        self.times, self.values = [], []

    def feed(self, context) -> None:
        if not len(context.times):
            return
        rows = self.drive(context.trace)  # (time, node, batch)
        if self.history is None:
            self.history = np.zeros((len(self.weights), *rows.shape[1:]))
        if self.waiting is not None:
            rows = np.concatenate([self.waiting, rows])
        n = len(rows) // self.istep
        averages = rows[: n * self.istep].reshape(n, self.istep, *rows.shape[1:]).mean(axis=1)
        self.waiting = rows[n * self.istep :]
        window = np.concatenate([self.history, averages])
        size = len(self.weights)
        counts = self.count + 1 + np.arange(n)  # the number of each average of this piece
        for k in np.flatnonzero(counts % self.every == 0):  # the samples it completes
            m = int(counts[k])
            recent = window[k + 1 : k + 1 + size]
            value = np.tensordot(self.weights, recent, axes=(0, 0))
            if self.kind == "bold_volterra":
                value = self.params["k_1"] * self.params["V_0"] * (value - 1.0)
            self.values.append(value)
            self.times.append(m * INTERIM_MS / self.to_ms)
        self.count += n
        self.history = window[-size:]

    def result(self):
        shape = self.history.shape[1:] if self.history is not None else (0, 1)
        values = np.stack(self.values) if self.values else np.empty((0, *shape))
        times = np.asarray(self.times, dtype=float)
        attrs = {"kind": self.kind, "period": self.period_ms / self.to_ms,
                 "expression": self.text, "hrf_length_ms": self.length,
                 "start": "zero-filled history (TVB's Bold monitor): discard the first "
                 f"{self.length / 1000:g} s"}  # fmt: skip
        attrs["parameters"] = str(self.params)
        return self.context.label(self.name, values, ["time", "node"], times, attrs)
