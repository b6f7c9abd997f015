"""A network's runtime arrays: its edges (CSR, sorted by target), their delays in steps (rounded,
or whole steps and fractions for interpolated reads), the coupling and stimulus values per
member, and the size of the delay history the backends keep, checked against the memory budget
before anything of that size is allocated.

Examples
--------
>>> import numpy as np
>>> history_numbers(np.array([3.0, 6.0]), speed=3.0, dt=0.5, n_history=1, n_nodes=2)
(5, 12)
"""

from __future__ import annotations

import math

import numpy as np

from brainspec.budget import check_memory, dimensions
from brainspec.errors import SpecError, UnitError
from brainspec.lower.plan import NetworkArrays
from brainspec.network.connectome import edges
from brainspec.symbolic.run_time import run_time
from brainspec.symbolic.units import conversion_factor, parse_unit

__all__ = ["delay_factor", "history_numbers", "network_arrays"]


def network_arrays(experiment, coupling, batch: int, dt: float, overrides=None) -> NetworkArrays:
    """The runtime arrays of the network: edges, delays in steps, coupling and stimulus values.

    Delays are ``d = length / conduction_speed / dt`` steps: ``rint(d)``, or with
    ``network.delays == "interpolate"`` ``floor(d)`` and the fractions ``d - floor(d)``."""
    net = experiment.network
    n = net.number_of_nodes
    targets, sources, weights, lengths = edges(net)  # sorted by target, then source
    indptr = np.searchsorted(targets, np.arange(n + 1)).astype(np.int64)
    overrides = overrides or {}
    speed = overrides.get("network.conduction_speed", np.array([net.conduction_speed]))
    speed = np.asarray(speed, dtype=float)
    if np.any(speed <= 0):
        raise SpecError("network.conduction_speed must be positive")
    edge_lengths = lengths[:, None] * delay_factor(experiment)  # length / speed in run time
    rows = coupling.history_states if coupling is not None else ()
    interpolate = net.delays == "interpolate"
    _check_history(edge_lengths, speed, dt, max(len(rows), 1), n, batch, interpolate)
    steps = edge_lengths / speed[None, :] / dt
    whole = np.floor(steps) if interpolate else np.rint(steps)
    delays = np.ascontiguousarray(np.broadcast_to(whole.astype(np.int64), (targets.size, batch)))
    fractions = None
    if interpolate:
        fractions = np.ascontiguousarray(np.broadcast_to(steps - whole, (targets.size, batch)))

    def values(params, prefix: str) -> np.ndarray:
        out = np.empty((len(params), batch))
        for i, (name, p) in enumerate(params.items()):
            given = overrides.get(f"{prefix}{name}")
            out[i] = given if given is not None else float(np.asarray(p.value, dtype=float))
        return out

    cparams = (
        values(experiment.coupling.parameters, "coupling.") if coupling else np.zeros((0, batch))
    )
    modes = experiment.dynamics.number_of_modes  # one stimulus term per mode (lower_stimuli)
    stim_params, stim_weights = [], np.zeros((len(experiment.stimuli) * modes, n))
    for k, (key, stim) in enumerate(experiment.stimuli.items()):
        stim_params += [values(stim.parameters, f"stimulus.{key}.")] * modes
        nodes = stim.nodes if stim.nodes is not None else list(range(n))
        if any(i >= n for i in nodes):
            raise SpecError(f"stimulus '{key}': node index out of range (n = {n})")
        weight = stim.weights if stim.weights is not None else 1.0
        stim_weights[k * modes : (k + 1) * modes, nodes] = weight
    return NetworkArrays(
        n_nodes=n,
        targets=targets,
        sources=sources,
        weights=weights,
        delays=delays,
        indptr=indptr,
        coupling_params=cparams,
        stimulus_params=stim_params,
        stimulus_weights=stim_weights,
        fractions=fractions,
    )


def delay_factor(experiment) -> float:
    """What ``length / conduction_speed`` (``distance_unit`` over the speed's unit, mm / (mm/ms)
    by default) is multiplied by to be in the run's time unit (1 for TVB's ms)."""
    net = experiment.network
    speed = net.parameters.get("conduction_speed")
    speed_unit = (speed.unit if speed is not None else None) or f"{net.distance_unit}/ms"
    run_unit = run_time(experiment).unit
    distance = net.distance_unit
    if speed_unit in (f"{distance}/{run_unit}", f"{distance}_per_{run_unit}"):
        return 1.0  # a distance per the run's time unit: nothing to convert (no pint to load)
    where = "network.parameters['conduction_speed'].unit"
    delay_unit = parse_unit(net.distance_unit, where="network.distance_unit") / parse_unit(
        speed_unit, where=where
    )
    try:
        return conversion_factor(delay_unit, parse_unit(run_unit))
    except UnitError:
        raise SpecError(
            f"tract lengths in {net.distance_unit} over a conduction speed in {speed_unit} are not "
            "a time",
            hint="give the conduction speed in a length per time, e.g. mm_per_ms",
        ) from None


def history_numbers(
    edge_lengths, speed: float, dt: float, n_history: int, n_nodes: int, interpolate=False
):
    """``(horizon, numbers per member)`` of a network's delay history: the backends keep
    ``horizon`` = the longest delay in steps + 1 steps of the ``n_history`` coupling variables
    at every node, and one delay per edge (``inf`` where the delays are not finite). With
    ``interpolate`` (``Network(delays="interpolate")``) the longest delay is ``floor`` of
    ``length / speed / dt``, the history keeps one step more and each edge a fraction too.

    >>> history_numbers(np.array([3.0, 6.0]), speed=3.0, dt=0.5, n_history=1, n_nodes=2)
    (5, 12)
    >>> history_numbers(np.array([3.0, 6.0]), speed=3.0, dt=0.5, n_history=1, n_nodes=2,
    ...                 interpolate=True)
    (6, 16)
    """
    whole = np.floor if interpolate else np.rint
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        longest = float(whole(np.max(edge_lengths) / speed / dt))  # = the delays' max
    extra, per_edge = (2, 2) if interpolate else (1, 1)
    horizon = int(longest) + extra if np.isfinite(longest) else math.inf
    return horizon, horizon * n_history * n_nodes + per_edge * edge_lengths.size


def _check_history(
    edge_lengths, speed, dt: float, n_history: int, n: int, batch: int, interpolate=False
) -> None:
    """Refuse a delay history that would not fit the memory budget, before anything of its size
    is allocated (:func:`history_numbers` float64 numbers per member)."""
    if not edge_lengths.size:
        return
    horizon, numbers = history_numbers(
        edge_lengths, speed.min(), dt, n_history, n, interpolate=interpolate
    )
    longest = horizon - (2 if interpolate else 1)
    nbytes = numbers * batch * 8
    sizes = [(horizon, "step"), (n_history, "coupling variable"), (n, "node")]
    if batch > 1:
        sizes.append((batch, "member"))
    fix = (
        f"a shorter longest delay (now {longest:g} steps of {dt:g}): shorter tract lengths "
        f"(the longest is {float(edge_lengths.max()):g}), a larger conduction_speed (now "
        f"{float(speed.min()):g}) or a larger step_size"
    )
    if batch > 1:
        fix += ", fewer members per chunk (the exploration's chunk_size)"
    check_memory(nbytes, f"the delay history of the network ({dimensions(*sizes)})", fix)
