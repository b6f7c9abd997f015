"""Many trajectories of a model in one batched run (one batch member per initial state).

Examples
--------
>>> import numpy as np
>>> from brainspec import Dynamics
>>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
>>> t, X = trajectories(d, np.array([[1.0], [2.0]]), duration=1.0, dt=0.5)
>>> t.tolist(), X.shape
([0.0, 0.5, 1.0], (2, 3, 1))
>>> X[:, 0, 0].tolist()
[1.0, 2.0]
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from brainspec.analysis._system import _scalar
from brainspec.errors import SpecError, did_you_mean

__all__ = ["initial_states", "trajectories"]


def initial_states(dynamics, u_0=None, n_trials: int | None = None) -> np.ndarray:
    """Initial states ``(n_trials, n_states)`` from ``u_0``.

    ``u_0`` is an array ``(n_trials, n_states)`` (or one state ``(n_states,)``), a dict
    ``name -> value(s)`` (other states at their initial values), or ``None`` for the model's
    initial values.
    """
    names = list(dynamics.state_variables)
    base = np.array(
        [
            _scalar("initial value of", n, sv.initial_value)
            for n, sv in dynamics.state_variables.items()
        ]
    )
    if u_0 is None:
        u = base[None, :]
    elif isinstance(u_0, Mapping):
        for key in u_0:
            if key not in names:
                raise SpecError(f"u_0: '{key}' is not a state variable{did_you_mean(key, names)}")
        n = max([np.size(v) for v in u_0.values()] + [1])
        u = np.tile(base, (n, 1))
        for key, value in u_0.items():
            u[:, names.index(key)] = np.broadcast_to(np.ravel(np.asarray(value, float)), n)
    else:
        u = np.atleast_2d(np.asarray(u_0, dtype=float))
        if u.ndim != 2 or u.shape[1] != len(names):
            raise SpecError(
                f"u_0 has shape {np.shape(u_0)}, but {dynamics.name} has {len(names)} state "
                f"variables ({', '.join(names)})",
                hint="give one row per trial and one column per state variable",
            )
    if n_trials is not None:
        if u.shape[0] == 1 and n_trials > 1 and u_0 is None:
            u = np.repeat(u, n_trials, axis=0)
        elif u.shape[0] != n_trials:
            raise SpecError(
                f"n_trials is {n_trials} but u_0 has {u.shape[0]} rows",
                hint="give one row of u_0 per trial, or leave n_trials out",
            )
    if not np.all(np.isfinite(u)):
        raise SpecError("u_0 must be finite numbers")
    return u


def trajectories(
    dynamics,
    u_0,
    *,
    duration: float | None = None,
    dt: float | None = None,
    method: str | None = None,
    backend: str = "auto",
    parameters: Mapping[str, float] | None = None,
):
    """Integrate from every row of ``u_0`` at once; the initial states are the first row.

    Parameters
    ----------
    dynamics
        The model.
    u_0
        Initial states ``(n_trials, n_states)``.
    duration, dt, method
        Integration settings (defaults: those of a new
        :class:`~brainspec.schema.SimulationExperiment`).
    backend
        ``"auto"``, ``"numpy"``, ``"numba"`` or ``"jax"``.
    parameters
        Parameter values overriding the model's (one value each).

    Returns
    -------
    times : numpy.ndarray
        ``(n_times,)``, from 0.
    states : numpy.ndarray
        ``(n_trials, n_times, n_states)``; not checked for finiteness (a trajectory that leaves
        for infinity is drawn up to where it is finite).
    """
    from brainspec.backends.registry import get_backend
    from brainspec.engine.run import make_plan
    from brainspec.schema import SimulationExperiment

    experiment = SimulationExperiment(dynamics=dynamics)
    if duration is not None:
        experiment.integration.duration = float(duration)
    if dt is not None:
        experiment.integration.step_size = float(dt)
    if method is not None:
        experiment.integration.method = method
    u = np.atleast_2d(np.asarray(u_0, dtype=float))
    values = {k: np.full(u.shape[0], float(v)) for k, v in (parameters or {}).items()}
    plan = make_plan(experiment, initial_states=u, parameter_values=values or None)
    trace = get_backend(backend, plan=plan).simulate(plan)  # (records, states, nodes, batch)
    states = np.concatenate([u[None, :, :], trace[:, :, 0, :].transpose(0, 2, 1)], axis=0)
    times = np.concatenate([[0.0], plan.times()])
    return times, states.transpose(1, 0, 2)
