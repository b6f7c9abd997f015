"""Running one integration: specification -> program -> plan -> backend -> trace.

:func:`make_plan` turns a :class:`~brainspec.schema.SimulationExperiment` into a
:class:`~brainspec.lower.plan.RunPlan` (arrays only); :func:`run_integration` picks a backend,
integrates and checks the trace is finite; a network's arrays are
:func:`brainspec.engine.network.network_arrays`'. The whole experiment (observations, explorations,
continuations, the labelled result) is :func:`brainspec.runner.run_experiment`.

Semantics (pinned by the reference implementation): the first recorded row is the state after the
first step, so times run ``dt, 2 dt, ..., duration``; ``transient_time`` is integrated and its
rows dropped (the times then start after it). Noise intensity is sigma in ``dX = f dt + sigma dW``.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> d = Dynamics(state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
...              parameters={"a": {"value": 2.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.5, 2.0
>>> plan = make_plan(exp)
>>> plan.n_steps, plan.x0.shape, plan.times().tolist()
(4, (1, 1, 1), [0.5, 1.0, 1.5, 2.0])
"""

from __future__ import annotations

import contextlib
import logging
import math
import sys
from collections.abc import Mapping
from functools import partial

import numpy as np

from brainspec.engine.network import network_arrays
from brainspec.engine.noise import noise_parameters, noise_seed, swept_noise
from brainspec.errors import SimulationError, SpecError, did_you_mean
from brainspec.lower.draws import RandomStart
from brainspec.lower.kernel import KernelSpec
from brainspec.lower.network import lower_coupling, lower_stimuli
from brainspec.lower.plan import RunPlan, check_trace
from brainspec.lower.program import Program, program_of
from brainspec.symbolic.modes import element, parameter_shape, parameter_value, state_entry
from brainspec.symbolic.run_time import run_time

__all__ = [
    "check_finite",
    "clamp_intervals",
    "make_plan",
    "plan_of",
    "random_start",
    "recorded_states",
    "run_integration",
    "steps_of",
    "sweepable_parameters",
]

log = logging.getLogger(__name__)


def steps_of(duration: float, dt: float, what: str) -> int:
    """``duration / dt`` as a whole number of steps, or a SpecError naming ``what``."""
    n = round(duration / dt)
    if abs(n * dt - duration) > 1e-9 * max(1.0, abs(duration)):
        raise SpecError(
            f"integration.{what} ({duration}) is not a whole number of steps of {dt}",
            hint=f"use {what} = {n * dt:g} or choose a step_size that divides it",
        )
    return n


def _values(what: str, value, n_nodes: int) -> np.ndarray:
    """One value per node from a number or a per-node list (``what`` names it in errors)."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n_nodes, float(arr))
    if arr.shape != (n_nodes,):
        raise SpecError(
            f"{what} has {arr.size} values but the network has {n_nodes} nodes",
            hint="give one value, or one per node",
        )
    return arr


def make_plan(
    experiment,
    *,
    initial_states: np.ndarray | None = None,
    parameter_values: Mapping[str, np.ndarray] | None = None,
    batch: int | None = None,
) -> RunPlan:
    """Build the arrays for a run of ``experiment``.

    Parameters
    ----------
    initial_states
        ``(n_batch, n_states)`` initial states, one row per batch member (default: the
        specification's initial values, one member).
    parameter_values
        ``name -> (n_batch,)`` values per batch member, overriding the specification; a model
        parameter may also be ``(n_batch, n_nodes)``, a value per member and node.
    batch
        The number of members (default: from the arrays given, else 1).
    """
    d = experiment.dynamics
    d.validate(units="off")  # the structure; the unit policy is the runner's
    integ = experiment.integration
    if integ.is_adaptive:
        raise SpecError(f"method '{integ.method}' is adaptive and has no fixed-step plan")
    prog = program_of(experiment)
    n_nodes = experiment.network.number_of_nodes
    states = list(prog.states)

    given = batch
    batch = batch or 1
    if initial_states is not None:
        initial_states = np.atleast_2d(np.asarray(initial_states, dtype=float))
        if initial_states.shape[1] != len(states):
            raise SpecError(
                f"initial states have {initial_states.shape[1]} columns but the model has "
                f"{len(states)} state variables ({', '.join(states)})"
            )
        batch = initial_states.shape[0]
    overrides = dict(parameter_values or {})
    sweepable = sweepable_parameters(experiment)
    for name, values in overrides.items():
        if name not in sweepable:
            raise SpecError(f"unknown parameter '{name}'{did_you_mean(name, sweepable)}")
        values = np.asarray(values, dtype=float)
        if values.ndim == 2:  # (members, nodes): a model parameter per member and node
            if name not in d.parameters or values.shape[1] != n_nodes:
                raise SpecError(
                    f"parameter '{name}' has values of shape {values.shape}; per member and "
                    f"node they must be (members, {n_nodes}) for a model parameter",
                    hint="give one value per member, or a (members, nodes) array of a model "
                    "parameter",
                )
        else:
            values = np.atleast_1d(values)
        members = values.shape[0] if values.ndim == 2 else values.size
        if batch == 1 and given is None:
            batch = members
        if members not in (1, batch):
            raise SpecError(f"parameter '{name}' has {members} values for {batch} members")
        overrides[name] = values

    if initial_states is None:  # one value, or one per node
        x0 = np.array(
            [
                _values(f"initial value of '{s}'", state_entry(d, s).initial_value, n_nodes)
                for s in states
            ]
        )
        x0 = np.broadcast_to(x0[:, :, None], (len(states), n_nodes, batch)).copy()
    else:
        x0 = np.broadcast_to(initial_states.T[:, None, :], (len(states), n_nodes, batch)).copy()

    params = np.empty((len(prog.parameters), n_nodes, batch))
    for i, name in enumerate(prog.model_parameters):
        if name in overrides:
            given_values = overrides[name]
            params[i] = given_values.T if given_values.ndim == 2 else given_values[None, :]
        else:
            value = parameter_value(d, name)
            params[i] = _values(f"parameter '{name}'", value, n_nodes)[:, None]
    _derived_parameters(prog, params)

    method = "map" if d.is_discrete else integ.method
    sigma, noise_states, kind, seed = _noise(experiment, prog, (n_nodes, batch))
    swept_noise(experiment, prog, sigma, noise_states, overrides)
    clamp = clamp_intervals(d, states)
    clock = run_time(experiment)  # durations in time_scale, the run in the model's time
    dt = integ.step_size * clock.factor
    coupling = lower_coupling(experiment, prog)
    stimuli = lower_stimuli(experiment, prog)
    network = None
    if coupling is not None or stimuli:
        network = network_arrays(experiment, coupling, batch, dt, overrides)
    n_steps = steps_of(integ.duration * clock.factor, dt, "duration")
    n_transient = steps_of(integ.transient_time * clock.factor, dt, "transient_time")
    if n_transient >= n_steps:
        raise SpecError(
            f"integration.transient_time ({integ.transient_time}) leaves nothing of duration "
            f"({integ.duration}) to record",
            hint="the transient is part of the duration; make duration longer",
        )
    if integ.initial_conditions == "random" and seed is None:
        seed = noise_seed(experiment)  # the run's seed, drawn and recorded like the noise's
    plan = RunPlan(
        kernel=KernelSpec(
            *(prog, _method_name(method), kind, noise_states, clamp, coupling, stimuli),
            delays="round" if network is None or network.fractions is None else "interpolate",
        ),
        x0=x0,
        params=params,
        inputs=np.zeros((len(prog.coupling_inputs), n_nodes, batch)),
        dt=dt,
        n_steps=n_steps,
        n_transient=n_transient,
        sigma=sigma,
        seed=seed,
        ntau=integ.noise.ntau * clock.factor if sigma is not None else 0.0,
        time_scale=clock.unit,
        network=network,
    )
    if integ.initial_conditions == "random" and initial_states is None:
        plan.random_start = random_start(d, states, clamp, plan)
        plan.draw_initial()
    return plan


def random_start(dynamics, states, clamp, plan: RunPlan) -> RandomStart:
    """The :class:`~brainspec.lower.draws.RandomStart` of ``initial_conditions: random``: each
    state uniform in its ``domain`` (a SpecError naming a state without one)."""
    lo, hi = np.empty(len(states)), np.empty(len(states))
    for i, s in enumerate(states):
        domain = state_entry(dynamics, s).domain
        if domain is None or not (math.isfinite(domain.lo) and math.isfinite(domain.hi)):
            raise SpecError(
                f"integration.initial_conditions is 'random' but state variable '{s}' has "
                + ("no domain" if domain is None else "an infinite domain")
                + " to draw its initial value from",
                hint=f"give it a finite domain (state_variables['{element(s)[0]}'].domain = "
                "Range(lo=..., hi=...)) or set initial_conditions: initial_value",
            )
        lo[i], hi[i] = domain.lo, domain.hi
    net = plan.network
    cp = plan.kernel.coupling
    rows = tuple(cp.history_states) if cp is not None else ()
    return RandomStart(lo, hi, clamp, rows, net.horizon if net is not None else 1)


def clamp_intervals(dynamics, states) -> tuple[tuple[int, float, float], ...]:
    """``(state index, lo, hi)`` of each state the integration clamps: its ``boundaries``, or
    its ``domain`` when that says ``enforce: clamp``; an interval infinite on both sides is left
    out (the kernel clamps only the finite sides).

    >>> from brainspec import Dynamics
    >>> d = Dynamics(state_variables={
    ...     "r": {"equation": "-r", "boundaries": {"lo": 0, "hi": float("inf")}},
    ...     "v": {"equation": "-v", "domain": {"lo": -1, "hi": 1, "enforce": "clamp"}},
    ...     "w": {"equation": "-w", "domain": {"lo": -1, "hi": 1}}})
    >>> clamp_intervals(d, ["r", "v", "w"])
    ((0, 0.0, inf), (1, -1.0, 1.0))
    """
    out = []
    for i, s in enumerate(states):
        entry = state_entry(dynamics, s)
        interval = entry.boundaries
        if interval is None and entry.domain is not None and entry.domain.enforce == "clamp":
            interval = entry.domain
        if interval is not None and (math.isfinite(interval.lo) or math.isfinite(interval.hi)):
            out.append((i, float(interval.lo), float(interval.hi)))
    return tuple(out)


def plan_of(experiment, **options) -> RunPlan:
    """:func:`make_plan`, or for an adaptive method its arrays and sampling grid
    (:func:`~brainspec.engine.adaptive.adaptive_plan`); the same ``options``."""
    if experiment.integration.is_adaptive:
        from brainspec.engine.adaptive import adaptive_plan

        return adaptive_plan(experiment, **options)
    return make_plan(experiment, **options)


def sweepable_parameters(experiment) -> list[str]:
    """Names a batch may vary: model parameters, ``network.conduction_speed`` (with lengths),
    ``coupling.<p>``, ``stimulus.<name>.<p>`` and the noise's intensity
    (:func:`noise_parameters`)."""
    d = experiment.dynamics
    names = [n for n, p in d.parameters.items() if not parameter_shape(p.value, d.number_of_modes)]
    if experiment.network.has_lengths:
        names.append("network.conduction_speed")
    if experiment.coupling is not None:
        names += [f"coupling.{p}" for p in experiment.coupling.parameters]
    for key, stim in experiment.stimuli.items():
        names += [f"stimulus.{key}.{p}" for p in stim.parameters]
    return names + list(noise_parameters(experiment))


def _check_run(plan: RunPlan, keep_nonfinite: bool) -> None:
    """Refuse a run whose trace would not fit the memory budget, before compiling or allocating
    anything: the float64 trace of the recorded states and the times. (The mask of
    :func:`check_finite`, a byte a number, is made chunk by chunk.)"""
    check_trace(plan, per_row=8, shape=plan.recorded_shape())


def recorded_states(dynamics, states) -> tuple[int, ...] | None:
    """The indices of ``states`` (the program's, one per mode) whose state variable is
    recorded (``StateVariable.record``); None when every one is.

    >>> from brainspec import Dynamics
    >>> d = Dynamics(state_variables={"x": {"equation": "y"},
    ...                               "y": {"equation": "-x", "record": False}})
    >>> recorded_states(d, ["x", "y"]), recorded_states(d, ["x"])
    ((0,), None)
    """
    keep = tuple(i for i, s in enumerate(states) if state_entry(dynamics, s).record)
    return None if len(keep) == len(states) else keep


def _method_name(method: str) -> str:
    if method == "map":
        return method
    from brainspec.integrators.methods import method as integration_method

    return integration_method(method).name


def _derived_parameters(prog: Program, params: np.ndarray) -> None:
    """Fill the derived parameters' rows of ``params`` from the model parameters (numpy)."""
    if not prog.derived_parameters:
        return
    import sympy

    from brainspec.backends.numpy import namespace
    from brainspec.lower.kernel import KernelPrinter

    scope = namespace()
    printer = KernelPrinter()
    for i, name in enumerate(prog.parameters):
        scope[printer.doprint(sympy.Symbol(name))] = params[i]
    n_model = len(prog.model_parameters)
    for j, (name, expr) in enumerate(prog.derived_parameters):
        value = eval(printer.doprint(expr), scope)
        params[n_model + j] = value
        scope[printer.doprint(sympy.Symbol(name))] = params[n_model + j]


def _noise(experiment, prog: Program, shape):
    """``(sigma, noisy state indices, kind, seed)`` from ``integration.noise``."""
    noise = experiment.integration.noise
    if noise is None:
        return None, (), "none", None
    states = list(experiment.dynamics.state_variables)
    base_of = [element(s)[0] for s in prog.states]  # a state's modes share its noise
    targets = noise.targets
    if isinstance(noise.intensity, dict):
        intensity = dict(noise.intensity)
        targets = targets or list(intensity)
    else:
        targets = targets or states
        intensity = dict.fromkeys(targets, noise.intensity)
    for name in list(targets) + list(intensity):
        if name not in states:
            raise SpecError(
                f"integration.noise: '{name}' is not a state variable{did_you_mean(name, states)}"
            )
    n_nodes = shape[0]
    per_node = {
        s: _values(f"the noise intensity of '{s}'", intensity[s], n_nodes)
        for s in targets
        if s in intensity
    }
    noisy = tuple(i for i, s in enumerate(base_of) if s in per_node and per_node[s].any())
    if not noisy:
        return None, (), "none", None
    sigma = np.empty((len(noisy), *shape))
    for row, i in enumerate(noisy):
        sigma[row] = per_node[base_of[i]][:, None]
    seed = noise_seed(experiment)
    kind = "multiplicative" if noise.expression else "additive"
    return sigma, noisy, kind, seed


def check_finite(trace: np.ndarray, plan: RunPlan, states, node_labels, first: int = 0) -> None:
    """Raise :class:`SimulationError` at the first non-finite value of ``trace`` (its rows
    from recorded row ``first`` on)."""
    finite = np.isfinite(trace)
    if finite.all():
        return
    r, s, node, member = (int(v[0]) for v in np.nonzero(~finite))
    time = float(plan.times()[first + r])
    where = f"node {node_labels[node]}" + (f", batch member {member}" if trace.shape[3] > 1 else "")
    raise SimulationError(
        f"state variable '{states[s]}' became {trace[r, s, node, member]} at t = {time:g} "
        f"({where}); the model diverged",
        variable=states[s],
        node=node,
        time=time,
    )


#: runs with at least this many steps show a progress bar (on a terminal, or when asked)
PROGRESS_STEPS = 100_000


@contextlib.contextmanager
def _progress_bar(plan: RunPlan, progress: bool | None):
    """A tqdm bar over the run's steps, or None (only on a TTY unless asked; long runs only)."""
    show = progress if progress is not None else sys.stderr.isatty()
    if not show or (progress is None and plan.n_steps < PROGRESS_STEPS):
        yield None
        return
    from tqdm.auto import tqdm

    with tqdm(total=plan.n_steps, desc="integration", unit="step", unit_scale=True) as bar:
        yield bar


def run_integration(
    experiment, backend: str = "auto", *, keep_nonfinite: bool = False, progress=None,
    observe=None,
) -> tuple[np.ndarray, RunPlan, str]:  # fmt: skip
    """Integrate ``experiment`` once on ``backend`` (fixed-step or adaptive): ``(trace, plan,
    the name of the backend that ran)``. The trace holds the recorded states only
    (``StateVariable.record``; ``plan.recorded``). Every state is checked finite (a
    :class:`~brainspec.SimulationError` names the first variable, node and time that diverged)
    unless ``keep_nonfinite``.

    ``observe``, when given, is called with the plan before the run; what it returns is called
    with ``(first_row, rows)`` for each piece of rows of *all* states as they are made (the
    observations, which may read states that are not recorded).

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> exp = SimulationExperiment(dynamics=Dynamics(
    ...     state_variables={"x": {"equation": "-x", "initial_value": 1.0}}))
    >>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    >>> trace, plan, name = run_integration(exp, "numpy")
    >>> trace.shape, name
    ((10, 1, 1, 1), 'numpy')
    """
    from brainspec.backends.registry import get_backend

    experiment.complete()
    labels = [n.label or str(n.id) for n in experiment.network.nodes]

    def sinks(plan: RunPlan) -> list:
        states = plan.kernel.program.states
        found = [] if keep_nonfinite else [partial(_finite_rows, plan, states, labels)]
        return found + ([observe(plan)] if observe is not None else [])

    if experiment.integration.is_adaptive:
        from brainspec.engine.adaptive import simulate_adaptive

        engine = get_backend(backend, adaptive=experiment.integration.method.lower())
        trace, plan = simulate_adaptive(experiment, engine)
        plan.recorded = recorded_states(experiment.dynamics, plan.kernel.program.states)
        return _recorded(trace, plan, sinks(plan)), plan, engine.NAME
    plan = make_plan(experiment)
    plan.recorded = recorded_states(experiment.dynamics, plan.kernel.program.states)
    _check_run(plan, keep_nonfinite)
    engine = get_backend(backend, plan=plan)
    log.info("running %s with backend %s", experiment.dynamics.name, engine.NAME)
    found = sinks(plan)
    plan.sink = partial(_feed, found) if found else None
    if plan.sink is not None:
        plan.sink.holds_rows = observe is not None  # an observation may keep its pieces
    plan.trace_out = out = np.empty(plan.recorded_shape())
    with _progress_bar(plan, progress) as plan.progress:
        trace = engine.simulate(plan)
    plan.progress = plan.sink = plan.trace_out = None
    if trace is not out:  # a backend of the user's, which does not record through a Recorder
        trace = _recorded(trace, plan, found)
    return trace, plan, engine.NAME


def _feed(sinks, first: int, rows: np.ndarray) -> None:
    for sink in sinks:
        sink(first, rows)


def _finite_rows(plan: RunPlan, states, labels, first: int, rows: np.ndarray) -> None:
    check_finite(rows, plan, states, labels, first)


def _recorded(trace: np.ndarray, plan: RunPlan, sinks) -> np.ndarray:
    """A whole trace of every state handed to ``sinks``, then its recorded states."""
    _feed(sinks, 0, trace)
    return trace if plan.recorded is None else trace[:, list(plan.recorded)]
