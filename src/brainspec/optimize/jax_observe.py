"""The observations a fit compares with data, in jax: what the numpy pipeline of
:mod:`brainspec.observe` computes, as differentiable functions of the recorded states.

:func:`observers` reads an experiment's targets and gives one :class:`Observer` per
observation read from the states (``raw``, ``subsample``, ``temporal_average``, ``bold``,
``bold_tvb``) that they need, directly or as the source of a ``functional_connectivity``. An
observer says what each step emits (:meth:`Observer.emit`: the states it samples, or the BOLD
signal of its hemodynamics, which it advances every step) and which emitted rows are its
samples (:meth:`Observer.select`); its settings (variables, periods, BOLD constants, warm-up)
come from the stream the numpy pipeline would make for it, so both compute the same numbers:
the same rows, windows and stamps, hemodynamics started at the steady state of the first
recorded row's drive and integrated with Heun's method at the simulation step
(:func:`hemodynamic_step`), the same warm-up. :func:`connectivity` is
:func:`brainspec.observe.fc.correlation_matrix` and :func:`target_loss` is
:func:`brainspec.optimize.fit.loss`, on jax arrays.

Examples
--------
>>> import numpy as np
>>> from brainspec.backends.jax import x64
>>> with x64():
...     value = float(target_loss("rmse", np.array([[1.0, 0.5], [0.5, 1.0]]),
...                               np.array([[1.0, 0.2], [0.2, 1.0]])))
>>> round(value, 12)
0.3
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from brainspec.errors import SpecError
from brainspec.observe.bold import signal

__all__ = [
    "GRADIENT_LOSSES",
    "STATE_KINDS",
    "Observer",
    "connectivity",
    "hemodynamic_step",
    "observers",
    "steady_state",
    "target_loss",
]

#: the kinds read from the states that the differentiable pipeline computes
STATE_KINDS = ("raw", "subsample", "temporal_average", "bold", "bold_tvb")

#: the losses with a useful gradient
GRADIENT_LOSSES = ("correlation", "rmse")


def hemodynamic_step(state, z_start, z_end, h, c):
    """One Heun step of the Balloon-Windkessel hemodynamics ``(s, f, v, q)`` (jax):
    :func:`brainspec.observe.bold.heun_step`'s scheme, ``c`` its
    :func:`~brainspec.observe.bold.step_constants`."""
    import jax.numpy as jnp

    inv_tau_s, inv_tau_f, inv_tau_o, inv_alpha, inv_E0, log_1mE0 = c

    def rates(s, f, v, q, z):
        outflow = jnp.exp(inv_alpha * jnp.log(v))
        ds = z - inv_tau_s * s - inv_tau_f * (f - 1.0)
        dv = inv_tau_o * (f - outflow)
        dq = inv_tau_o * (f * (1.0 - jnp.exp(log_1mE0 / f)) * inv_E0 - outflow * q / v)
        return ds, s, dv, dq

    k1 = rates(*state, z_start)
    mid = tuple(x + h * k for x, k in zip(state, k1, strict=True))
    k2 = rates(*mid, z_end)
    return tuple(x + 0.5 * h * (a + b) for x, a, b in zip(state, k1, k2, strict=True))


def steady_state(z0, p):
    """The hemodynamic state ``(s, f, v, q)`` at rest under the constant drive ``z0`` (jax):
    :func:`brainspec.observe.bold.steady_state` with ``s = 0``."""
    import jax.numpy as jnp

    f = 1.0 + p["tau_f"] * z0
    v = f ** p["alpha"]
    q = v * (1.0 - (1.0 - p["E0"]) ** (1.0 / f)) / p["E0"]
    return jnp.zeros_like(f), f, v, q


def connectivity(x):
    """Pearson correlations between the nodes of ``x`` ``(time, [variable,] node)``, shape
    ``([variable,] node, node)``; a node that does not vary gives NaN (as
    :func:`brainspec.observe.fc.correlation_matrix`)."""
    import jax.numpy as jnp

    x = jnp.moveaxis(x, 0, -1)  # (..., node, time)
    xc = x - x.mean(axis=-1, keepdims=True)
    norm = jnp.sqrt(jnp.sum(xc * xc, axis=-1))
    scale = np.sqrt(x.shape[-1]) * jnp.abs(x).max(axis=-1)
    varies = norm > 1e-10 * scale
    unit = xc / jnp.where(varies, norm, 1.0)[..., None]
    r = jnp.einsum("...it,...jt->...ij", unit, unit)
    bad = ~(varies[..., :, None] & varies[..., None, :])
    return jnp.where(bad, jnp.nan, jnp.clip(r, -1.0, 1.0))


def target_loss(kind: str, simulated, target: np.ndarray):
    """The loss ``kind`` of :func:`brainspec.optimize.fit.loss` (``correlation``: 1 - Pearson
    r of the upper triangles of square matrices, of all values otherwise; ``rmse``), on jax
    arrays; NaN where the simulation is not finite or does not vary."""
    import jax.numpy as jnp

    t = np.asarray(target, dtype=float)
    s = simulated
    if s.shape != t.shape:
        s = jnp.squeeze(s)
    if s.shape != t.shape:
        raise SpecError(
            f"the observation has shape {tuple(s.shape)}, its target's data {t.shape}",
            hint="give data of the observation's shape (for FC: nodes x nodes of the network)",
        )
    if s.ndim == 2 and s.shape[0] == s.shape[1] and s.shape[0] > 1:
        upper = np.triu_indices(s.shape[0], 1)
        s, t = s[upper], t[upper]
    s, t = s.ravel(), t.ravel()
    finite = jnp.all(jnp.isfinite(s))
    s = jnp.where(finite, s, 0.0)
    if kind == "rmse":
        value = jnp.sqrt(jnp.mean((s - t) ** 2))
    elif kind == "correlation":
        sd, td = s - s.mean(), t - t.mean()
        norm2 = jnp.sum(sd * sd) * float(td @ td)
        ok = norm2 > 1e-600
        value = 1.0 - jnp.sum(sd * td) / jnp.sqrt(jnp.where(ok, norm2, 1.0))
        value = jnp.where(ok, value, jnp.nan)
    else:
        raise SpecError(
            f"loss '{kind}' has no useful gradient",
            hint=f"gradient methods take the losses {', '.join(GRADIENT_LOSSES)}; use method "
            "'cma' for the others",
        )
    return jnp.where(finite, value, jnp.nan)


@dataclass
class Observer:
    """One observation read from the states, as the differentiable run computes it.

    ``kind`` is a monitor's (``raw``, ``subsample``, ``temporal_average``) or ``"bold"``;
    ``index`` the states a monitor samples (``variables`` their names), ``period`` its period
    in steps (1 for ``raw``; the TR for BOLD); for BOLD, ``drive`` the compiled drive (a jax
    function of the state tuple), ``p`` the Balloon parameters, ``c`` the step constants, ``h``
    the step in seconds, ``to_ms`` milliseconds per unit of the run's time, and the warm-up
    ``warmup`` after the first recorded row at ``first_time`` (``period_time`` the TR; all
    three in the run's time unit).
    """

    name: str
    kind: str
    period: int
    index: list = field(default_factory=list)
    variables: list = field(default_factory=list)
    drive: object = None
    p: dict | None = None
    c: tuple = ()
    h: float = 0.0
    warmup: float = 0.0
    first_time: float = 0.0
    period_time: float = 0.0
    to_ms: float = 1.0

    @property
    def bold(self) -> bool:
        return self.kind == "bold"

    def rest(self, shape):
        """The hemodynamic carry ``(s, f, v, q, z_prev)`` before the run: at rest (empty for
        a monitor)."""
        import jax.numpy as jnp

        if not self.bold:
            return ()
        one = jnp.ones(shape)
        return (0.0 * one, one, one, one, 0.0 * one)

    def emit(self, carry, state, reset):
        """``(carry, emitted)`` after a step whose new states are ``state``: a monitor's
        states ``(variables, node)``; BOLD's signal ``(node,)`` after one hemodynamic step,
        from the steady state of the drive where ``reset`` (up to the first recorded step,
        where the numpy pipeline starts the hemodynamics so, the drive held over the step)."""
        import jax.numpy as jnp

        if not self.bold:
            return carry, jnp.stack([state[i][:, 0] for i in self.index])
        z = self.drive(state)
        start = steady_state(z, self.p)
        hemo = tuple(jnp.where(reset, a, b) for a, b in zip(start, carry[:4], strict=True))
        hemo = hemodynamic_step(hemo, jnp.where(reset, z, carry[4]), z, self.h, self.c)
        p = self.p
        y = signal(hemo[2], hemo[3], p["V0"], p["k1"], p["k2"], p["k3"])
        return (*hemo, z), y[:, 0]

    def recorded(self, ends: np.ndarray, first: int, n_steps: int) -> np.ndarray:
        """Which of the samples ending at the steps ``ends`` (``n + 1``) the numpy pipeline
        has: recorded (the steps from ``first`` on, a window whole) and before the end."""
        start = ends - (self.period if self.kind == "temporal_average" else 1)
        return (start >= first) & (ends <= n_steps)

    def select(self, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(rows, ends)`` of this observation's samples among the emitted rows of the steps
        ``steps`` (absolute step numbers, consecutive): indices into the rows (a window's
        rows ``(n_windows, period)``, averaged) and the step ``n + 1`` each sample (window)
        ends at; a window must lie whole inside ``steps``."""
        if self.kind == "raw":
            return np.arange(steps.size), steps + 1
        ends = np.flatnonzero((steps + 1) % self.period == 0)
        if self.kind == "temporal_average":
            ends = ends[ends >= self.period - 1]
            rows = ends[:, None] + np.arange(1 - self.period, 1)[None, :]
            return rows, steps[ends] + 1
        return ends, steps[ends] + 1

    def stamps(self, ends: np.ndarray, dt: float) -> np.ndarray:
        """The times of the samples that end at the steps ``ends``, computed as the numpy
        pipeline stamps them (a window at its centre; BOLD through milliseconds)."""
        if self.kind == "temporal_average":
            return ends.astype(float) * dt - 0.5 * self.period * dt
        if self.bold:
            return ends * dt * self.to_ms / self.to_ms
        return ends * dt

    def reduce(self, rows, emitted):
        """The samples of ``emitted`` at ``rows`` (from :meth:`select`)."""
        if self.kind == "temporal_average":
            return emitted[rows].mean(axis=1)
        return emitted[rows]

    def finish(self, values, times):
        """``(values, times)`` of the whole observation, after BOLD's warm-up."""
        if not self.bold:
            return values, times
        keep = times >= self.first_time + self.warmup - 1e-9 * self.period_time
        return values[np.flatnonzero(keep)], times[keep]


def _drive_function(text: str, states, where: str):
    """The jax function of a state tuple that ``text`` (an expression of the states) is."""
    import sympy

    from brainspec.backends.jax import namespace
    from brainspec.lower.kernel import KernelPrinter
    from brainspec.symbolic.parse import parse_expression

    states = list(states)
    expr = parse_expression(text, known=set(states), where=where)
    printer = KernelPrinter()
    names = [printer.doprint(sympy.Symbol(s)) for s in states]
    code = compile(printer.doprint(expr), f"<{where}>", "eval")
    base = namespace()

    def drive(state):
        import jax.numpy as jnp

        scope = dict(base, **dict(zip(names, state, strict=True)))
        value = eval(code, scope)  # printed from a parsed, checked expression
        return jnp.broadcast_to(jnp.asarray(value, dtype=state[0].dtype), state[0].shape)

    return drive


def observers(experiment, plan, observations: list[str]) -> dict[str, Observer]:
    """The :class:`Observer` of each of ``observations`` (names of observations read from the
    states; None: the raw variables of interest, a derived observation's default source) for a
    run of ``plan``; a kind the differentiable pipeline does not compute is a
    :class:`~brainspec.errors.SpecError` naming it."""
    from brainspec.observe.context import ObservationContext
    from brainspec.observe.kinds import interest_stream, kind_of

    states = plan.kernel.program.states
    context = ObservationContext.of_run(experiment, plan.dt, states, plan.batch_shape[0])
    out = {}
    for name in observations:
        if name is None:
            stream = interest_stream(context)
            out[name] = Observer("raw", "raw", 1, stream.index, stream.variables)
            continue
        obs = experiment.observations[name]
        kind = kind_of(obs.kind)
        if kind.name not in STATE_KINDS:
            raise SpecError(
                f"observation '{name}' is of kind '{kind.name}', which the gradient does not "
                "go through",
                hint=f"gradient methods observe {', '.join(STATE_KINDS)} and "
                "functional_connectivity of them; use method 'cma' for the others",
            )
        stream = kind.stream(context, name, obs)
        if kind.name.startswith("bold"):
            if experiment.dynamics.number_of_modes > 1:
                raise SpecError(
                    f"observation '{name}': the gradient's BOLD does not read models with modes",
                    hint="use method 'cma'",
                )
            blood = stream.blood
            from brainspec.observe.bold import step_constants

            out[name] = Observer(
                name, "bold", blood.m, drive=_drive_function(stream.text, states, stream.where),
                p=blood.p, c=step_constants(blood.p), h=blood.dt_ms * 1e-3,
                warmup=stream.warmup, first_time=float(plan.times()[0]),
                period_time=stream.period, to_ms=stream.to_ms,
            )  # fmt: skip
        else:
            period = 1 if kind.name == "raw" else stream.steps
            out[name] = Observer(name, kind.name, period, stream.index, stream.variables)
    return out
