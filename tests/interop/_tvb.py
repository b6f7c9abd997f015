"""Building and running TVB simulators for the interop tests."""

from __future__ import annotations

import warnings

import numpy as np


def connectivity(weights, lengths=None, speed=3.0):
    from tvb.datatypes import connectivity as tvb_connectivity

    weights = np.asarray(weights, dtype=float)
    n = weights.shape[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return tvb_connectivity.Connectivity(
            weights=weights,
            tract_lengths=np.zeros((n, n)) if lengths is None else np.asarray(lengths, float),
            region_labels=np.array([f"r{i}" for i in range(n)]),
            centres=np.arange(3.0 * n).reshape(n, 3),
            speed=np.array([speed]),
        )


def simulator(model, conn, coupling, integrator, length, initial=None, monitors=None):
    from tvb.simulator import monitors as tvb_monitors
    from tvb.simulator import simulator as tvb_simulator

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return tvb_simulator.Simulator(
            model=model,
            connectivity=conn,
            coupling=coupling,
            integrator=integrator,
            monitors=tuple(monitors or (tvb_monitors.Raw(),)),
            simulation_length=length,
            initial_conditions=initial,
        )


def run(sim, configure=True):
    """TVB's outputs, one ``(times, data)`` per monitor; data ``(time, voi, node, mode)``.
    ``configure=False`` for a simulator ``to_tvb`` configured (configuring it again would set
    TVB's clock forward by the history's length)."""
    import logging

    logger = logging.getLogger("tvb")
    level = logger.level
    logger.setLevel(logging.ERROR)  # "random_state supplied for non-stochastic integration"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if configure:
                sim.configure()
            return sim.run()
    finally:
        logger.setLevel(level)


def constant_history(model, conn, dt, state):
    """``state`` (``(n_sv, n_nodes)``) repeated over TVB's whole history horizon."""
    lengths = np.asarray(conn.tract_lengths)
    horizon = int(np.rint(lengths.max() / float(conn.speed[0]) / dt)) + 1
    modes = int(model.number_of_modes)
    one = np.repeat(np.asarray(state, dtype=float)[:, :, None], modes, axis=2)
    return np.repeat(one[None], horizon, axis=0)


def random_state(model, n_nodes, rng):
    """A state drawn inside the middle of the model's ``state_variable_range``."""
    names = list(model.state_variables)
    lo = np.array([model.state_variable_range[s][0] for s in names])[:, None]
    hi = np.array([model.state_variable_range[s][1] for s in names])[:, None]
    return lo + (hi - lo) * rng.uniform(0.3, 0.7, (len(names), n_nodes))


def double_history(monkeypatch):
    """Make TVB keep its delay history in double precision.

    TVB 2.x's ``SparseHistory`` declares its buffer of delayed states and its weights as
    ``NDArray(..., 'f')``, single precision, so every coupling value TVB computes from the
    history is rounded to float32 (relative 6e-8). brainspec computes in double; with TVB's
    history in double too the arithmetic is the same and the runs agree to rounding.
    """
    from tvb.simulator import history
    from tvb.simulator.descriptors import NDArray

    for cls in (history.BaseHistory, history.DenseHistory, history.SparseHistory):
        for value in vars(cls).values():
            if isinstance(value, NDArray) and value.dtype == "f":
                monkeypatch.setattr(value, "dtype", "d")
