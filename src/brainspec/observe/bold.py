r"""The Balloon-Windkessel hemodynamic model and the BOLD signal.

A neural signal :math:`z(t)` (node-wise, in :math:`\mathrm{s^{-1}}`) drives the vasodilatory
signal :math:`s`, the normalised blood inflow :math:`f`, venous volume :math:`v` and
deoxyhaemoglobin content :math:`q` (Friston et al. 2000, doi:10.1006/nimg.2000.0630, after the
Balloon model of Buxton et al. 1998, doi:10.1002/mrm.1910390602); time in seconds:

.. math::

    \dot s = z - s/\tau_s - (f - 1)/\tau_f, \qquad \dot f = s, \qquad
    \tau_o \dot v = f - v^{1/\alpha}, \qquad
    \tau_o \dot q = f\,\frac{1 - (1 - E_0)^{1/f}}{E_0} - v^{1/\alpha}\,\frac{q}{v}.

The BOLD signal is the non-linear equation with the *revised* coefficients of Stephan et al.
(2007, doi:10.1016/j.neuroimage.2007.07.040, eqs. 12-13; TVB's default ``RBM``, non-linear):

.. math::

    y = V_0\,[k_1 (1 - q) + k_2 (1 - q/v) + k_3 (1 - v)],\quad
    k_1 = 4.3\,\nu_0 E_0 T_E,\quad k_2 = \varepsilon\, r_0 E_0 T_E,\quad k_3 = 1 - \varepsilon.

Defaults (:data:`DEFAULTS`): :math:`\tau_s = 1/0.65` s and :math:`\tau_f = 1/0.41` s (the rate of
signal decay :math:`\kappa = 0.65\ \mathrm{s^{-1}}` and of flow-dependent elimination
:math:`\gamma = 0.41\ \mathrm{s^{-1}}` of Friston et al. 2000/2003; ``kappa=`` and ``gamma=`` are
accepted as rates), :math:`\tau_o = 0.98` s, :math:`\alpha = 0.32`, :math:`E_0 = 0.4`,
:math:`V_0 = 4` (the 4 % resting venous volume written in percent, so :math:`y` is the percent
signal change, as TVB and SPM do), :math:`\varepsilon = 0.5`, and at 1.5 T :math:`\nu_0 = 40.3`
Hz, :math:`r_0 = 25` Hz, :math:`T_E = 0.04` s (Obata et al. 2004; TVB's ``BalloonModel``).
Older TVB releases used 0.65 and 0.41 *as time constants* (seconds), which makes the response
markedly faster (impulse-response peak near 2 s instead of 3.4 s); pass ``tau_s=0.65, tau_f=0.41``
to reproduce them.
``field_strength`` (tesla) selects :data:`FIELD_STRENGTHS`: :math:`\nu_0 = 40.3\,B_0/1.5` Hz,
with :math:`T_E` and :math:`r_0` of that field (see there).

The hemodynamics start at rest (:math:`s = 0, f = v = q = 1`, BOLD 0) one step before the first
recorded row, and are integrated with Heun's method (explicit trapezoid) at the simulation step,
with the input taken at both ends of each step, vectorised over every trailing axis (nodes,
batch); with numba installed, long runs use the same scheme compiled (``backend=``).

Examples
--------
>>> import numpy as np
>>> t, y = bold_signal(np.zeros((2000, 3)), dt_ms=10.0, period_ms=2000.0)
>>> t[:3].tolist(), y.shape, float(abs(y).max())
([2000.0, 4000.0, 6000.0], (10, 3), 0.0)
>>> round(float(bold_steady_state(0.1)), 4)
1.0588
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from brainspec.errors import SimulationError, SpecError, did_you_mean
from brainspec.observe.monitors import period_steps

__all__ = [
    "CONSTANTS",
    "DEFAULTS",
    "FIELD_STRENGTHS",
    "Hemodynamics",
    "balloon_parameters",
    "bold_equation",
    "bold_signal",
    "bold_steady_state",
    "heun_step",
    "signal",
    "steady_state",
    "step_constants",
]

#: default hemodynamic and BOLD parameters (seconds, hertz; see the module docstring)
DEFAULTS: dict[str, float] = {
    "tau_s": 1 / 0.65,
    "tau_f": 1 / 0.41,
    "tau_o": 0.98,
    "alpha": 0.32,
    "E0": 0.4,
    "V0": 4.0,
    "epsilon": 0.5,
    "nu0": 40.3,
    "r0": 25.0,
    "TE": 0.04,
}

#: named constant sets: ``friston`` (:data:`DEFAULTS`, Friston et al. 2000/2003's rates as time
#: constants) and ``tvb``, the defaults of TVB's ``BalloonModel`` analyzer (tau_s 1.54 s,
#: tau_f 1.44 s: a faster flow response than Friston's 1/0.41 = 2.44 s)
CONSTANTS: dict[str, dict[str, float]] = {
    "friston": DEFAULTS,
    "tvb": DEFAULTS | {"tau_s": 1.54, "tau_f": 1.44},
}

#: per field strength (T): frequency offset nu0 (Hz, proportional to B0), intravascular
#: relaxation slope r0 (Hz) and echo time TE (s). 1.5 T: Obata et al. 2004 / Stephan et al. 2007
#: (SPM's and TVB's values); 3 T: the P-DCM values of Havlicek et al. 2015
#: (doi:10.1016/j.neuroimage.2015.07.078); 7 T: nu0 = 40.3 * 7 / 1.5 Hz and TE = 28 ms; there is
#: no default r0 at 7 T (pass ``r0=``, or ``epsilon=0`` to drop the intravascular term).
FIELD_STRENGTHS: dict[float, dict[str, float]] = {
    1.5: {"nu0": 40.3, "r0": 25.0, "TE": 0.040},
    3.0: {"nu0": 80.6, "r0": 108.0, "TE": 0.035},
    7.0: {"nu0": 188.1, "TE": 0.028},
}

_ALIASES = {"kappa": "tau_s", "gamma": "tau_f"}


def balloon_parameters(constants: str = "friston", **overrides) -> dict[str, np.ndarray | float]:
    """The parameter set: the ``constants`` of :data:`CONSTANTS` (:data:`DEFAULTS`), then
    ``field_strength``, then the overrides.

    Values may be numbers or arrays that broadcast against the node axes of the input.
    ``kappa`` and ``gamma`` are rates (1/s) and set ``tau_s = 1/kappa``, ``tau_f = 1/gamma``.
    The result also holds the BOLD coefficients ``k1``, ``k2``, ``k3``.

    Examples
    --------
    >>> p = balloon_parameters()
    >>> round(p["k1"], 5), round(p["k2"], 5), p["k3"]
    (2.77264, 0.2, 0.5)
    >>> balloon_parameters(field_strength=3)["nu0"]
    80.6
    >>> balloon_parameters("tvb")["tau_f"]
    1.44
    >>> try:
    ...     balloon_parameters(tau_0=1.0)
    ... except ValueError as err:
    ...     print(err)
    unknown BOLD parameter 'tau_0' (did you mean 'tau_s' or 'tau_o' or 'tau_f'?)
    """
    if constants not in CONSTANTS:
        raise SpecError(
            f"unknown BOLD constants '{constants}'{did_you_mean(constants, CONSTANTS)}",
            hint=f"use one of {', '.join(CONSTANTS)}",
        )
    params: dict = dict(CONSTANTS[constants])
    given = dict(overrides)
    field = given.pop("field_strength", None)
    if field is not None:
        key = next((b for b in FIELD_STRENGTHS if abs(b - float(field)) < 1e-9), None)
        if key is None:
            known = ", ".join(f"{b:g}" for b in FIELD_STRENGTHS)
            raise SpecError(f"no BOLD constants for field_strength {field} T (known: {known})")
        params.update(FIELD_STRENGTHS[key])
        if "r0" not in FIELD_STRENGTHS[key] and "r0" not in given:
            if not np.all(np.asarray(given.get("epsilon", 1.0)) == 0):
                raise SpecError(
                    f"field_strength {field:g} T has no default r0",
                    hint="give r0 (Hz), or epsilon=0 to drop the intravascular term",
                )
    names = set(DEFAULTS) | set(_ALIASES)
    for name, value in given.items():
        if name not in names:
            raise SpecError(f"unknown BOLD parameter '{name}'{did_you_mean(name, sorted(names))}")
        value = np.asarray(value, dtype=float)
        value = float(value) if value.ndim == 0 else value
        if name in _ALIASES:
            if np.any(np.asarray(value) <= 0):
                raise SpecError(f"BOLD parameter '{name}' must be positive")
            params[_ALIASES[name]] = 1.0 / value
        else:
            params[name] = value
    for name in ("tau_s", "tau_f", "tau_o", "alpha"):
        if np.any(np.asarray(params[name]) <= 0):
            raise SpecError(f"BOLD parameter '{name}' must be positive")
    if np.any((np.asarray(params["E0"]) <= 0) | (np.asarray(params["E0"]) >= 1)):
        raise SpecError("BOLD parameter 'E0' (resting oxygen extraction) must be in (0, 1)")
    params["k1"] = 4.3 * params["nu0"] * params["E0"] * params["TE"]
    params["k2"] = params["epsilon"] * params["r0"] * params["E0"] * params["TE"]
    params["k3"] = 1.0 - params["epsilon"]
    return params


def bold_equation(v, q, params: Mapping) -> np.ndarray:
    """The BOLD signal ``V0 (k1 (1 - q) + k2 (1 - q/v) + k3 (1 - v))`` of volume and content.

    Examples
    --------
    >>> float(bold_equation(1.0, 1.0, balloon_parameters()))
    0.0
    """
    return signal(v, q, params["V0"], params["k1"], params["k2"], params["k3"])


def signal(v, q, V0, k1, k2, k3):
    """:func:`bold_equation` with its coefficients spelled out (what the compiled loop calls).

    Examples
    --------
    >>> float(signal(1.0, 1.0, 4.0, 2.77, 0.2, 0.5))
    0.0
    """
    return V0 * (k1 * (1 - q) + k2 * (1 - q / v) + k3 * (1 - v))


def steady_state(z0, p: Mapping) -> np.ndarray:
    """The hemodynamic steady state ``(f, v, q)`` (``s = 0``) under a constant drive ``z0``,
    for the parameters ``p`` of :func:`balloon_parameters` (see :func:`bold_steady_state`).

    Examples
    --------
    >>> steady_state(0.0, balloon_parameters()).tolist()
    [1.0, 1.0, 1.0]
    """
    f = 1.0 + p["tau_f"] * np.asarray(z0, dtype=float)
    if np.any(f <= 0):
        raise SpecError(
            f"no hemodynamic steady state: inflow 1 + tau_f z0 must be positive (min z0 = "
            f"{np.min(z0):g})",
            hint="shift or scale the BOLD drive so that it stays above -1/tau_f",
        )
    v = f ** p["alpha"]
    q = v * (1.0 - (1.0 - p["E0"]) ** (1.0 / f)) / p["E0"]
    return np.stack(np.broadcast_arrays(f, v, q))


def bold_steady_state(z0, **params):
    r"""The resting BOLD value under a constant input ``z0`` (analytic).

    With :math:`\dot s = 0` and :math:`\dot f = s = 0`: :math:`f^* = 1 + \tau_f z_0`;
    :math:`\dot v = 0`: :math:`v^* = f^{*\alpha}`; :math:`\dot q = 0`:
    :math:`q^* = v^* E(f^*)/E_0` with :math:`E(f) = 1 - (1 - E_0)^{1/f}`; then the signal equation.
    Needs :math:`f^* > 0`, i.e. :math:`z_0 > -1/\tau_f`.

    Parameters
    ----------
    z0
        The constant input (1/s), a number or an array.
    **params
        Overrides of :data:`DEFAULTS` (see :func:`balloon_parameters`).

    Returns
    -------
    The BOLD value (percent signal change with the default ``V0``).

    Examples
    --------
    >>> float(bold_steady_state(0.0))
    0.0
    >>> bool(bold_steady_state(0.2) > bold_steady_state(0.1) > 0)
    True
    """
    p = balloon_parameters(**params)
    _, v, q = steady_state(z0, p)
    return bold_equation(v, q, p)


def heun_step(s, f, v, q, z_start, z_end, h, inv_tau_s, inv_tau_f, inv_tau_o, inv_alpha, inv_E0,
              log_1mE0):  # fmt: skip
    """One Heun step of length ``h`` (s) of the hemodynamics, the drive ``z_start`` at its start
    and ``z_end`` at its end; the new ``(s, f, v, q)``.

    The one statement of the scheme: the numpy loop calls it on arrays of regions, the compiled
    loop (:mod:`brainspec.observe._bold_numba`) on each region's numbers. The constants are the
    reciprocals of ``tau_s``, ``tau_f``, ``tau_o``, ``alpha``, ``E0`` and ``log(1 - E0)``.

    Examples
    --------
    >>> c = 1 / DEFAULTS["tau_s"], 1 / DEFAULTS["tau_f"], 1 / 0.98, 1 / 0.32, 1 / 0.4, np.log(0.6)
    >>> [float(x) for x in heun_step(0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.01, *c)]
    [0.0, 1.0, 1.0, 1.0]
    """
    outflow = np.exp(inv_alpha * np.log(v))  # v ** (1/alpha)
    ds = z_start - inv_tau_s * s - inv_tau_f * (f - 1.0)
    dv = inv_tau_o * (f - outflow)
    dq = inv_tau_o * (f * (1.0 - np.exp(log_1mE0 / f)) * inv_E0 - outflow * q / v)
    s2, f2, v2, q2 = s + h * ds, f + h * s, v + h * dv, q + h * dq
    outflow2 = np.exp(inv_alpha * np.log(v2))
    ds2 = z_end - inv_tau_s * s2 - inv_tau_f * (f2 - 1.0)
    dv2 = inv_tau_o * (f2 - outflow2)
    dq2 = inv_tau_o * (f2 * (1.0 - np.exp(log_1mE0 / f2)) * inv_E0 - outflow2 * q2 / v2)
    half = 0.5 * h
    return s + half * (ds + ds2), f + half * (s + s2), v + half * (dv + dv2), q + half * (dq + dq2)


def step_constants(p: Mapping) -> tuple:
    """The constants :func:`heun_step` takes, from :func:`balloon_parameters`' result."""
    return (
        1.0 / p["tau_s"],
        1.0 / p["tau_f"],
        1.0 / p["tau_o"],
        1.0 / p["alpha"],
        1.0 / p["E0"],
        np.log(1.0 - p["E0"]),
    )


def bold_signal(
    z: np.ndarray,
    dt_ms: float,
    period_ms: float,
    *,
    times: np.ndarray | None = None,
    backend: str = "auto",
    start: str = "rest",
    **params,
) -> tuple[np.ndarray, np.ndarray]:
    """The BOLD signal of a neural signal ``z``, sampled every ``period_ms`` (the TR).

    Parameters
    ----------
    z
        ``(time, ...)`` the neural drive at each simulation step (1/s); every trailing axis
        (nodes, batch members) is an independent region.
    dt_ms
        The simulation step (ms); the hemodynamics are integrated at this step.
    period_ms
        The sampling period (TR, ms), a whole number of steps.
    times
        ``(time,)`` the time of each row in ms (default ``dt, 2 dt, ...``); samples are taken at
        ``t = k * period_ms``.
    backend
        ``"numpy"`` (the reference loop), ``"numba"`` (the same scheme compiled, per region), or
        ``"auto"``: numba when installed and the run is long (over 10**6 region-steps).
    start
        ``"rest"``: the hemodynamics start at rest (``s = 0, f = v = q = 1``, as if the drive
        had been 0 until then); ``"steady"``: at the steady state of each region's first drive
        value (:func:`bold_steady_state`), so a drive that is already on does not switch on.
    **params
        Overrides of :data:`DEFAULTS`, ``field_strength`` (see :func:`balloon_parameters`).

    Returns
    -------
    times, bold
        The sample times (ms) and ``(n_samples, ...)`` BOLD values.

    Raises
    ------
    SimulationError
        When the hemodynamics leave their domain (inflow or volume not positive), e.g. for a
        strongly negative drive; shift or scale the driving expression.

    Examples
    --------
    >>> t, y = bold_signal(np.full((1200, 2), 0.1), dt_ms=50.0, period_ms=1000.0)
    >>> y.shape, bool(abs(y[-1, 0] - bold_steady_state(0.1)) < 1e-4)
    ((60, 2), True)
    """
    z = np.asarray(z, dtype=float)
    if z.ndim == 0:
        raise SpecError("bold_signal needs a time series (time first)")
    if times is None:
        times = (np.arange(z.shape[0]) + 1) * dt_ms
    return Hemodynamics(dt_ms, period_ms, backend=backend, start=start, **params).feed(z, times)


class Hemodynamics:
    """The hemodynamic state of every region, advanced by :meth:`feed` one piece of the neural
    drive after the other (what a streamed observation does); :func:`bold_signal` is one feed.

    The state starts at the first feed, at rest or at the steady state of each region's first
    drive value (``start="steady"``); each later feed continues where the last one stopped (its first step takes the drive at the previous piece's last row), so pieces give
    the numbers of the whole series at once. Hemodynamics that leave their domain raise a
    :class:`~brainspec.SimulationError`, or with ``diverged="nan"`` (regions that are members
    of a sweep) give NaN for those regions only.

    Examples
    --------
    >>> z = np.full((1200, 2), 0.1)
    >>> whole = bold_signal(z, dt_ms=50.0, period_ms=1000.0)[1]
    >>> blood = Hemodynamics(50.0, 1000.0)
    >>> times = np.arange(1, 1201) * 50.0
    >>> parts = [blood.feed(z[a:b], times[a:b])[1] for a, b in ((0, 500), (500, 1200))]
    >>> bool(np.array_equal(np.concatenate(parts), whole))
    True
    """

    def __init__(
        self,
        dt_ms: float,
        period_ms: float,
        *,
        backend: str = "auto",
        start: str = "rest",
        diverged: str = "raise",
        **params,
    ):
        if backend not in ("auto", "numpy", "numba"):
            raise SpecError(f"unknown BOLD backend '{backend}'", hint="use auto, numpy or numba")
        if start not in ("rest", "steady"):
            raise SpecError(f"unknown BOLD start '{start}'", hint="use 'rest' or 'steady'")
        self.start = start
        self.raises = diverged == "raise"
        self.dt_ms = dt_ms
        self.m = period_steps(period_ms, dt_ms, "BOLD period (TR)")
        self.p = balloon_parameters(**params)
        self.backend = backend
        self.state: np.ndarray | None = None  # (s, f, v, q) stacked: (4, *shape)
        self.z_prev: np.ndarray | None = None

    def feed(self, z: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The BOLD samples (times in ms, values) that fall in this piece ``z`` ``(time, ...)``
        with the time of each row ``times`` (ms)."""
        z = np.asarray(z, dtype=float)
        n = z.shape[0]
        times = np.asarray(times, dtype=float)
        if times.shape != (n,):
            raise SpecError(f"the neural signal has {n} rows but {times.size} times")
        p = self.p
        steps = np.rint(times / self.dt_ms).astype(np.int64)
        take = steps % self.m == 0
        rows = np.flatnonzero(take)
        if self.state is None:
            shape = np.broadcast_shapes(z.shape[1:], *(np.shape(p[k]) for k in DEFAULTS))
            self.z_prev = np.broadcast_to(z[0], shape).copy() if n else np.zeros(shape)
            self.state = np.ones((4, *shape))
            self.state[0] = 0.0
            if self.start == "steady":
                self.state[1:] = steady_state(self.z_prev, p)
            if self.backend == "auto":
                size = n * int(np.prod(shape, dtype=np.int64))
                self.backend = "numba" if size > 10**6 and _numba_installed() else "numpy"
        if not n:
            return times[rows], np.empty((0, *self.state.shape[1:]))
        h = self.dt_ms * 1e-3
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            if self.backend == "numba":
                from brainspec.observe import _bold_numba

                out = _bold_numba.integrate(z, h, take, p, self.state, self.z_prev)
            else:
                out = self._numpy(z, h, take, rows.size, times)
        if self.raises and not np.isfinite(out).all():
            bad = np.flatnonzero(~np.isfinite(out.reshape(out.shape[0], -1)).all(axis=1))[0]
            _diverged(times[rows][bad])
        if self.raises and not np.isfinite(self.state[1:3]).all():
            _diverged(times[-1])
        return times[rows], out

    def _numpy(self, z, h, take, n_rows, times) -> np.ndarray:
        """The reference loop, vectorised over the regions."""
        s, f, v, q = self.state
        out = np.empty((n_rows, *self.state.shape[1:]))
        slot = 0
        z_prev = self.z_prev
        c = step_constants(self.p)
        for i in range(z.shape[0]):
            z_now = z[i]
            s, f, v, q = heun_step(s, f, v, q, z_prev, z_now, h, *c)
            if take[i]:
                out[slot] = bold_equation(v, q, self.p)
                if self.raises and not np.isfinite(out[slot]).all():
                    _diverged(times[i])
                slot += 1
            z_prev = z_now
        self.state = np.stack(np.broadcast_arrays(s, f, v, q))
        self.z_prev = np.broadcast_to(z_prev, self.state.shape[1:]).copy()
        return out


def _numba_installed() -> bool:
    from importlib.util import find_spec

    return find_spec("numba") is not None


def _diverged(time_ms: float):
    raise SimulationError(
        f"the BOLD hemodynamics diverged by t = {time_ms:g} ms (inflow or volume left the "
        "positive domain); the neural drive is too negative or too large: shift or scale the "
        "expression",
        time=time_ms,
    )
