"""A whole TVB ``Simulator`` as a :class:`~brainspec.SimulationExperiment`, and back.

What converts (beside the model of :mod:`brainspec.interop.tvb`, the coupling and connectivity of
:mod:`brainspec.interop.tvb_network`):

- integrators: ``HeunDeterministic``/``HeunStochastic`` -> ``Heun``,
  ``EulerDeterministic``/``EulerStochastic`` -> ``Euler``,
  ``RungeKutta4thOrderDeterministic`` -> ``RK4``, with ``dt`` as ``step_size``;
- noise: ``Additive(nsig)`` -> ``Noise(nsig=...)`` (TVB's meaning, ``g = sqrt(2 nsig)``; one
  value, one per state variable, per node or both), its ``noise_seed`` as the seed (brainspec
  draws its own stream from it, not TVB's); ``ntau > 0`` (coloured noise) -> ``Noise.ntau``
  where the schema has it;
- monitors: ``Raw`` -> the integration result itself, ``RawVoi`` -> a ``raw`` observation of
  its variables, ``SubSample`` and ``TemporalAverage``
  -> observations of kinds ``subsample`` and ``temporal_average`` (same times: TVB stamps an
  average at the middle of its window), ``Bold`` -> the kernel BOLD kinds of
  :mod:`brainspec.observe.hrf` (``bold_volterra``, ``bold_gamma``, ...), one observation per
  variable of interest;
- ``simulation_length`` -> ``integration.duration``, rounded up to whole steps as TVB does;
- initial conditions: TVB's ``initial_conditions`` (its history, ``(time, state, node,
  mode)``) that are constant in time -> each state's ``initial_value`` (per node where they
  differ). TVB counts the rows of a given history as steps taken, so its clock (and the
  phase of its monitors' windows) starts at ``(len(history) - 1) * dt`` where brainspec's
  starts at 0 (``experiment_to_tvb`` sets TVB's clock back to 0). Without them TVB draws random ones within ``state_variable_range``, which becomes
  ``integration.initial_conditions = "random"`` where the schema has it (else the database's
  initial values are kept).

Refused with a :class:`~brainspec.SpecError` naming the part: multiplicative noise (TVB
evaluates ``b(X)`` once per step at its start, an Ito scheme, where brainspec's Heun is
Stratonovich), surfaces, stimuli, initial histories that vary in time, the projection
monitors (EEG, MEG, iEEG: give brainspec the lead field as an ``Observation``), spatial and
global averages, afferent coupling, other integrators; going to TVB, a transient, adaptive or
other methods, explorations, continuations, stimuli and observation kinds TVB has no monitor
for.

Examples
--------
>>> INTEGRATORS["RungeKutta4thOrderDeterministic"], INTEGRATORS["HeunStochastic"]
(('RK4', False), ('Heun', True))
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from brainspec.errors import SpecError
from brainspec.interop.tvb import dynamics_from_tvb, dynamics_to_tvb, tvb_module
from brainspec.interop.tvb_monitors import monitors_from_tvb, monitors_to_tvb
from brainspec.interop.tvb_network import (
    coupling_from_tvb,
    coupling_to_tvb,
    network_from_tvb,
    network_to_tvb,
)
from brainspec.symbolic.run_time import run_time

__all__ = ["experiment_from_tvb", "experiment_to_tvb"]

#: TVB integrator class -> (brainspec method, stochastic)
INTEGRATORS = {
    "HeunDeterministic": ("Heun", False),
    "HeunStochastic": ("Heun", True),
    "EulerDeterministic": ("Euler", False),
    "EulerStochastic": ("Euler", True),
    "RungeKutta4thOrderDeterministic": ("RK4", False),
}


# -- from TVB --------------------------------------------------------------------------------
def experiment_from_tvb(simulator):
    """A :class:`~brainspec.SimulationExperiment` that runs what a TVB ``Simulator`` runs.

    See the module docstring for what maps to what.

    Examples
    --------
    >>> from tvb.datatypes.connectivity import Connectivity
    >>> from tvb.simulator import coupling, integrators, models, monitors, noise, simulator
    >>> sim = simulator.Simulator(
    ...     model=models.Generic2dOscillator(), coupling=coupling.Linear(a=np.array([0.1])),
    ...     connectivity=Connectivity(weights=np.ones((2, 2)), tract_lengths=np.ones((2, 2))),
    ...     integrator=integrators.HeunStochastic(dt=0.5, noise=noise.Additive(nsig=np.array([1e-4]))),
    ...     monitors=[monitors.TemporalAverage(period=2.0)], simulation_length=100.0)
    >>> exp = experiment_from_tvb(sim)
    >>> exp.integration.method, exp.integration.noise.nsig, exp.coupling.parameters["a"].value
    ('Heun', 0.0001, 0.1)
    >>> exp.observations["temporal_average"].period, exp.integration.initial_conditions
    (2.0, 'random')
    """
    from brainspec.schema import Integration, Network, SimulationExperiment

    for part in ("surface", "stimulus"):
        if getattr(simulator, part, None) is not None:
            raise SpecError(
                f"TVB Simulator with a {part}: brainspec converts region simulations "
                "without stimuli",
                hint=f"leave out the {part}, or add a brainspec Stimulus by hand",
            )
    model = simulator.model
    dynamics = dynamics_from_tvb(model)
    n_cvar = len(np.asarray(model.cvar).ravel())
    coupling = coupling_from_tvb(simulator.coupling, n_cvar)
    conn = simulator.connectivity
    network = Network() if conn is None else network_from_tvb(conn)
    method, stochastic, dt = _integrator_from_tvb(simulator.integrator)
    n_steps = math.ceil(float(simulator.simulation_length) / dt)
    integration = Integration(method=method, step_size=dt, duration=n_steps * dt)
    if stochastic:
        integration.noise = _noise_from_tvb(simulator.integrator.noise, dynamics, network)
    _initial_from_tvb(simulator.initial_conditions, dynamics, integration)
    exp = SimulationExperiment(
        dynamics=dynamics, integration=integration, network=network, coupling=coupling
    )
    exp.observations = monitors_from_tvb(simulator.monitors, model)
    return exp


def _integrator_from_tvb(integrator):
    name = type(integrator).__name__
    if name not in INTEGRATORS:
        raise SpecError(
            f"TVB integrator {name} has no equivalent in brainspec",
            hint="use one of " + ", ".join(INTEGRATORS),
        )
    for attr in ("clamped_state_variable_indices", "clamped_state_variable_values"):
        if getattr(integrator, attr, None) is not None:
            raise SpecError(f"TVB integrator {name} with {attr}: clamped states do not convert")
    method, stochastic = INTEGRATORS[name]
    return method, stochastic, float(integrator.dt)


def _noise_from_tvb(noise, dynamics, network):
    from brainspec.schema import Noise

    name = type(noise).__name__
    if name != "Additive":
        raise SpecError(
            f"TVB noise {name} does not convert: TVB's stochastic schemes evaluate b(X) once, "
            "at the start of each step (Ito), and brainspec's multiplicative Heun is Stratonovich",
            hint="use Additive noise, or write Noise(expression=...) for brainspec's own scheme",
        )
    states = list(dynamics.state_variables)
    n = network.number_of_nodes
    nsig = np.asarray(noise.nsig, dtype=float)
    if nsig.ndim == 3:  # configured: (state, node, mode)
        if not np.all(nsig == nsig[..., :1]):
            raise SpecError("TVB noise with nsig that differs between modes does not convert")
        nsig = nsig[..., 0]
        if nsig.shape[1] == 1:
            nsig = nsig[:, 0]
    if nsig.ndim == 2 and nsig.shape[0] == len(states) and np.all(nsig == nsig[:1]):
        nsig = nsig[0]  # the same for every state: per node
    if nsig.size == 1:
        value = float(nsig.ravel()[0])
    elif nsig.shape == (len(states),):
        value = dict(zip(states, nsig.tolist(), strict=True))
    elif nsig.shape == (n,):
        value = nsig.tolist()
    elif nsig.shape == (len(states), n):
        value = dict(zip(states, nsig.tolist(), strict=True))
    else:
        raise SpecError(f"TVB noise nsig of shape {nsig.shape} does not convert")
    seed = getattr(noise, "noise_seed", None)
    kwargs = {"nsig": value, "seed": None if seed is None else int(seed)}
    ntau = float(getattr(noise, "ntau", 0.0) or 0.0)
    if ntau > 0:
        if "ntau" not in Noise.model_fields:
            raise SpecError("TVB noise with ntau > 0 (coloured noise) does not convert here")
        kwargs["ntau"] = ntau
    return Noise(**kwargs)


def _initial_from_tvb(history, dynamics, integration) -> None:
    if history is None:
        if "initial_conditions" in type(integration).model_fields:
            integration.initial_conditions = "random"
        return
    history = np.asarray(history, dtype=float)
    if history.ndim != 4 or history.shape[1] != len(dynamics.state_variables):
        raise SpecError(
            f"TVB initial_conditions of shape {history.shape}: expected (time, "
            f"{len(dynamics.state_variables)} state variables, node, mode)"
        )
    if not np.all(history == history[-1:]):
        raise SpecError(
            "TVB initial_conditions vary in time; brainspec's history before t = 0 is the "
            "initial state",
            hint="give a history constant in time (the initial state repeated)",
        )
    state = history[-1]
    if not np.all(state == state[..., :1]):
        raise SpecError("TVB initial_conditions differ between modes; brainspec's do not")
    for k, sv in enumerate(dynamics.state_variables.values()):
        values = state[k, :, 0]
        sv.initial_value = float(values[0]) if np.all(values == values[0]) else values.tolist()


# -- to TVB ----------------------------------------------------------------------------------
def experiment_to_tvb(experiment):
    """A configured TVB ``Simulator`` that runs what ``experiment`` runs (see the module
    docstring; its first monitor is ``Raw``, then one per observation).

    The initial state becomes TVB's ``initial_conditions``, repeated over the whole history
    (brainspec's history before t = 0 is the initial state), and TVB's clock is set to start
    at 0 as brainspec's does (configuring the simulator again would move it on by the
    history's length); ``initial_conditions="random"`` leaves TVB to draw them. An experiment
    without a coupling gets TVB's ``Linear(a=0, b=0)``, which adds nothing.

    Raises
    ------
    SpecError
        Naming the first part TVB cannot represent.

    Examples
    --------
    >>> from brainspec import SimulationExperiment
    >>> exp = SimulationExperiment(dynamics="Generic2dOscillator")
    >>> exp.integration.step_size, exp.integration.duration = 0.1, 50.0
    >>> sim = experiment_to_tvb(exp)
    >>> type(sim).__name__, type(sim.integrator).__name__, sim.initial_conditions.shape
    ('Simulator', 'HeunDeterministic', (1, 2, 1, 1))
    >>> exp.integration.transient_time = 10.0
    >>> experiment_to_tvb(exp)
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: integration.transient_time (10.0): TVB's Simulator has no transient
      hint: set transient_time to 0 and drop the first rows of TVB's output
    """
    for part in ("stimuli", "explorations", "continuations"):
        if getattr(experiment, part):
            raise SpecError(f"experiment with {part}: TVB's Simulator has none to convert to")
    if experiment.network.delays != "round":
        raise SpecError(
            f"network.delays is '{experiment.network.delays}': TVB's Simulator rounds every "
            "delay to whole steps",
            hint="set network.delays = 'round' to convert (the delays then read as TVB's)",
        )
    integ = experiment.integration
    if integ.transient_time:
        raise SpecError(
            f"integration.transient_time ({integ.transient_time}): TVB's Simulator has no "
            "transient",
            hint="set transient_time to 0 and drop the first rows of TVB's output",
        )
    clock = run_time(experiment)
    if clock.unit != "ms" or clock.factor != 1.0:
        given = integ.time_scale or clock.unit
        raise SpecError(
            f"the experiment's times are in {given} and its model's in {clock.unit}: TVB's "
            "time is in ms",
            hint="give the model's time in ms and leave integration.time_scale unset",
        )
    random_initial = getattr(integ, "initial_conditions", None) == "random"
    simulator = tvb_module("simulator")
    model = dynamics_to_tvb(experiment.dynamics, ranges_matter=random_initial)
    network = experiment.network
    n_cvar = len(np.asarray(model.cvar).ravel())
    if experiment.coupling is None:
        coupling = tvb_module("coupling").Linear(a=np.array([0.0]), b=np.array([0.0]))
    else:
        coupling = coupling_to_tvb(experiment.coupling, network.number_of_nodes, n_cvar)
    conn = network_to_tvb(network)
    integrator = _integrator_to_tvb(experiment, len(model.state_variables))
    monitors = monitors_to_tvb(experiment, model)
    history = None if random_initial else _history(experiment, conn, model)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sim = simulator.Simulator(
            model=model,
            connectivity=conn,
            coupling=coupling,
            integrator=integrator,
            monitors=monitors,
            simulation_length=float(integ.duration),
            conduction_speed=float(network.conduction_speed),
            initial_conditions=history,
        )
        sim.configure()
    # TVB counts a given history's rows as steps already taken (its clock would start at
    # len(history) - 1); the history is constant, so its clock may start at 0, as brainspec's
    sim.current_step = 0
    return sim


def _integrator_to_tvb(experiment, n_states):
    integrators = tvb_module("integrators")
    integ = experiment.integration
    noise = integ.noise
    names = {"Heun": "Heun", "Euler": "Euler", "RK4": "RungeKutta4thOrder"}
    if integ.method not in names:
        raise SpecError(
            f"integration.method '{integ.method}' has no TVB integrator",
            hint="TVB integrates with Heun, Euler or RK4 at a fixed step",
        )
    dt = float(integ.step_size)
    if noise is None:
        return getattr(integrators, f"{names[integ.method]}Deterministic")(dt=dt)
    if integ.method == "RK4":
        raise SpecError("integration: TVB has no stochastic RK4", hint="use Heun or Euler")
    if noise.expression:
        raise SpecError(
            "integration.noise.expression (multiplicative noise): TVB's Multiplicative noise "
            "is another calculus (b(X) at the start of the step)",
            hint="use additive noise to convert to TVB",
        )
    if getattr(noise, "ntau", None):
        kwargs = {"ntau": float(noise.ntau)}
    else:
        kwargs = {}
    nsig = _nsig(experiment)
    noise_module = tvb_module("noise")
    seed = 42 if noise.seed is None else int(noise.seed)
    additive = noise_module.Additive(nsig=nsig, noise_seed=seed, **kwargs)
    return getattr(integrators, f"{names[integ.method]}Stochastic")(dt=dt, noise=additive)


def _nsig(experiment) -> np.ndarray:
    """TVB's nsig array, ``(state,)`` or ``(state, node)``, from the noise's intensity."""
    noise = experiment.integration.noise
    states = list(experiment.dynamics.state_variables)
    n = experiment.network.number_of_nodes
    given, square = (noise.intensity, True) if noise.nsig is None else (noise.nsig, False)
    if isinstance(given, dict):
        values = dict(given)
        targets = noise.targets or list(values)
    else:
        targets = noise.targets or states
        values = dict.fromkeys(targets, given)
    rows = []
    for s in states:
        v = np.asarray(values.get(s, 0.0) if s in targets else 0.0, dtype=float)
        rows.append(np.broadcast_to(v**2 / 2.0 if square else v, (n,)))
    nsig = np.array(rows)
    if np.all(nsig == nsig[:, :1]):
        return nsig[:, 0]
    return nsig


def _history(experiment, conn, model) -> np.ndarray:
    dt = float(experiment.integration.step_size)
    delays = np.rint(np.asarray(conn.tract_lengths) / float(conn.speed.ravel()[0]) / dt)
    horizon = int(delays.max()) + 1
    n, modes = experiment.network.number_of_nodes, int(model.number_of_modes)
    state = np.empty((len(experiment.dynamics.state_variables), n, modes))
    for k, sv in enumerate(experiment.dynamics.state_variables.values()):
        state[k] = np.broadcast_to(np.asarray(sv.initial_value, dtype=float), (n,))[:, None]
    return np.repeat(state[None], horizon, axis=0)
