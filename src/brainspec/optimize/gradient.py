"""Gradient fits: the loss and its gradient through the whole simulation on jax, and Adam.

:func:`value_and_grad` gives the loss of an optimisation and its gradient with respect to the
free parameters' values, for one's own optimiser; :func:`run_adam` runs the optimisation with
optax's Adam in the free parameters' search space (:class:`~brainspec.optimize.search
.SearchSpace`: a sigmoid's bounds are never reached, so they never clip a gradient to zero).
Both run the forward model of :mod:`brainspec.optimize.differentiable`: the experiment's run
with its noise fixed (the draws of its seed, in every evaluation), its observations and the
targets' losses, all in jax.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import FreeParameter, Observation, Optimization, Target
>>> d = Dynamics(state_variables={"x": {"equation": "k - x", "initial_value": 0.0}},
...              parameters={"k": {"value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d, observations={
...     "mean": Observation(kind="temporal_average", period=10.0)})
>>> exp.integration.step_size, exp.integration.duration = 0.1, 20.0
>>> exp.optimizations["k"] = Optimization(
...     free_parameters={"k": FreeParameter(value=1.0, lo=0.0, hi=5.0)},
...     targets={"mean": Target(observation="mean", data=[[2.0], [3.0]], loss="rmse")},
...     method="adam", max_steps=60, learning_rate=0.2)
>>> loss, grads = value_and_grad(exp, "k")({"k": 1.0})
>>> bool(grads["k"] < 0)  # a larger k brings the averages up towards the data
True
>>> fit = run_adam(exp, "k")
>>> fit.history.sizes["step"], bool(fit.loss < 0.6 * fit.history["loss"][0])
(60, True)
"""

from __future__ import annotations

import logging
import time

import numpy as np
import xarray as xr

from brainspec.errors import SpecError

__all__ = ["run_adam", "search_slope", "value_and_grad"]

log = logging.getLogger(__name__)


def value_and_grad(experiment, name: str, *, seed: int | None = None, **options):
    """A function ``values -> (loss, gradients)`` of optimisation ``name`` of ``experiment``.

    ``values`` maps free parameters (named as in the optimisation) to numbers, or for a
    ``per_node`` one to one number per node; parameters left out take their start values.
    ``gradients`` has the same keys (per-node ones: arrays of one derivative per node).
    ``seed`` is the noise seed when the experiment sets none (default: one drawn now; the
    function's ``forward.seed``); ``options`` go to
    :func:`~brainspec.optimize.differentiable.differentiable` (``chunk_steps``,
    ``checkpoint``, ``truncate``). The first call compiles (seconds), later ones reuse it.

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> from brainspec.schema import FreeParameter, Observation, Optimization, Target
    >>> d = Dynamics(state_variables={"x": {"equation": "k - x", "initial_value": 0.0}},
    ...              parameters={"k": {"value": 1.0}})
    >>> exp = SimulationExperiment(dynamics=d, observations={"x": Observation(kind="raw")})
    >>> exp.integration.step_size, exp.integration.duration = 0.5, 1.0
    >>> exp.optimizations["k"] = Optimization(free_parameters={"k": FreeParameter(value=1.0)},
    ...     targets={"x": Target(observation="x", data=[[0.0], [0.0]], loss="rmse")})
    >>> f = value_and_grad(exp, "k")
    >>> loss, grads = f({"k": 2.0})
    >>> round(loss, 6), round(grads["k"], 6)  # Heun: x = 0.375 k, then 0.609375 k: rmse 0.505946 k
    (1.011892, 0.505946)
    """
    from brainspec.optimize.differentiable import differentiable

    forward = differentiable(experiment, name, seed=seed, **options)
    free = forward.optimization.free_parameters

    def evaluate(values: dict):
        full = {p: free[p].value for p in forward.names} | dict(values)
        n = forward.plan.batch_shape[0]
        for p in forward.per_node:
            full[p] = np.broadcast_to(np.asarray(full[p], dtype=float), (n,))
        total, _, grads = forward.value_and_grad(full)
        return total, grads

    evaluate.forward = forward
    return evaluate


def search_slope(parameter, z):
    """``d value / d z`` of a :class:`~brainspec.schema.FreeParameter`'s
    :meth:`~brainspec.schema.FreeParameter.from_search` at ``z`` (0 where a bound clips).

    Examples
    --------
    >>> from brainspec.schema import FreeParameter
    >>> float(search_slope(FreeParameter(value=1.0, lo=0.0, hi=2.0), 0.0))
    0.5
    """
    z = np.asarray(z, dtype=float)
    value = np.asarray(parameter.from_search(z), dtype=float)
    if parameter.transform == "sigmoid":
        return (value - parameter.lo) * (parameter.hi - value) / (parameter.hi - parameter.lo)
    slope = np.exp(np.minimum(z, 700.0)) if parameter.transform == "log" else np.ones_like(z)
    inside = np.ones(z.shape, dtype=bool)
    if parameter.lo is not None:
        inside &= value > parameter.lo
    if parameter.hi is not None:
        inside &= value < parameter.hi
    return np.where(inside & (z < 700.0), slope, 0.0)


def _refuse(name, optimization) -> None:
    if optimization.tuners:
        raise SpecError(
            f"optimization '{name}': method 'adam' has no gradient through tuners (FIC)",
            hint="tune first (brainspec.optimize.fic) and fit without tuners, or use method 'cma'",
        )
    if optimization.replicates > 1:
        raise SpecError(
            f"optimization '{name}': method 'adam' follows one noise realisation "
            f"(replicates is {optimization.replicates})",
            hint="set replicates to 1, or use method 'cma'",
        )


def run_adam(experiment, name: str, *, seed: int | None = None, progress: bool | None = None,
             starts_from: dict | None = None):  # fmt: skip
    """Run optimisation ``name`` of ``experiment`` with Adam (optax; ``learning_rate``,
    ``max_steps`` steps, from each of ``starts`` start points of the search space); returns an
    :class:`~brainspec.results.OptimizationResult`.

    ``seed`` is the noise seed of every evaluation when the experiment sets none (default: a
    fresh one); ``starts_from`` start values that replace the free parameters' own. Each step
    evaluates the loss and its gradient at the current point and takes one Adam step in the
    search space; a point whose loss or gradient is not finite is recorded and the step
    skipped.

    The history has, over ``step``: ``loss`` (at the step's point), ``best_loss`` (the best so
    far), ``target_loss`` (``target``), ``value`` (``parameter``: the point's values, a
    coordinate per node of a per-node parameter), ``gradient_norm`` (of the gradient in the
    search space), ``population_loss`` (``member``: the one point) and ``wall_time``; with
    ``starts`` above 1 all but ``population_loss`` have a ``start`` dimension (the starts run
    one after the other).
    """
    import optax

    from brainspec.engine.noise import noise_seed
    from brainspec.optimize.differentiable import differentiable
    from brainspec.optimize.fit import _optimization, with_values
    from brainspec.optimize.generations import same_noise
    from brainspec.optimize.search import SearchSpace
    from brainspec.results import OptimizationResult

    optimization = _optimization(experiment, name)
    _refuse(name, optimization)
    if seed is None:
        seed = noise_seed(experiment)
    forward = differentiable(experiment, name, seed=seed)
    free = optimization.free_parameters
    space = SearchSpace(free, experiment.network.number_of_nodes, starts_from)
    starts = space.starts(optimization.starts, optimization.seed)
    adam = optax.adam(optimization.learning_rate)
    keys = ("loss", "best_loss", "target_loss", "value", "gradient_norm", "wall_time")
    rows = {k: [[] for _ in starts] for k in keys}
    clock = time.perf_counter()
    best = (np.inf, starts[0])
    bar = _bar(progress, optimization.max_steps * len(starts), name)
    for s, z in enumerate(starts):
        z = z.copy()
        state = adam.init(z)
        best_here = np.inf
        for step in range(optimization.max_steps):
            values = {p: (v[0] if p in forward.per_node else float(v[0]))
                      for p, v in space.values(z).items()}  # fmt: skip
            total, per_target, grads = forward.value_and_grad(values)
            g = np.concatenate([
                np.atleast_1d(grads[p]) * search_slope(free[p], z[where])
                for p, where in zip(space.names, space.slices, strict=True)
            ])  # fmt: skip
            finite = np.isfinite(total) and np.all(np.isfinite(g))
            if np.isfinite(total) and total < best[0]:
                best = (total, z.copy())
            best_here = min(best_here, total) if np.isfinite(total) else best_here
            for key, value in (("loss", total), ("best_loss", best_here),
                               ("target_loss", per_target), ("value", space.flat(z)[0]),
                               ("gradient_norm", float(np.linalg.norm(g))),
                               ("wall_time", time.perf_counter() - clock)):  # fmt: skip
                rows[key][s].append(value)
            log.info("optimization %s: start %d, step %d, loss %.6g, |grad| %.3g",
                     name, s, step, total, np.linalg.norm(g))  # fmt: skip
            if finite:
                updates, state = adam.update(g, state, z)
                z = np.asarray(optax.apply_updates(z, updates))
            else:
                log.warning("optimization %s: step %d has a non-finite loss or gradient; "
                            "the step is skipped", name, step)  # fmt: skip
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    if not np.isfinite(best[0]):
        log.warning("optimization %s: no step had a finite loss", name)
    best_values = space.best(best[1])
    history = _history(name, optimization, space, forward.seed, rows)
    best_experiment = with_values(experiment, best_values)
    same_noise(best_experiment, forward.seed)
    return OptimizationResult(
        name=name, best=best_values, loss=float(best[0]), history=history,
        targets=forward.data, best_experiment=best_experiment,
    )  # fmt: skip


def _bar(progress, total: int, name: str):
    if not progress:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=f"optimization {name}", unit="step")


def _history(name, optimization, space, seed, rows) -> xr.Dataset:
    """The history Dataset of :func:`run_adam` from its rows (per start, one per step)."""
    per_start = optimization.starts > 1
    s = ("start",) if per_start else ()

    def shaped(key: str) -> np.ndarray:
        array = np.array(rows[key], dtype=float)  # (start, step, ...)
        array = np.moveaxis(array, 0, 1)
        return array if per_start else array[:, 0]

    variables = {
        "loss": (("step", *s), shaped("loss")),
        "best_loss": (("step", *s), shaped("best_loss")),
        "target_loss": (("step", *s, "target"), shaped("target_loss")),
        "value": (("step", *s, "parameter"), shaped("value")),
        "gradient_norm": (("step", *s), shaped("gradient_norm")),
        "population_loss": (("step", "member"), shaped("loss").reshape(optimization.max_steps, -1)),
        "wall_time": (("step", *s), shaped("wall_time"), {"units": "s"}),
    }
    targets = optimization.targets
    coords = {
        "step": np.arange(optimization.max_steps),
        "target": list(targets),
        "observation": ("target", [t.observation for t in targets.values()]),
        "parameter": space.labels,
    }
    if per_start:
        coords["start"] = np.arange(optimization.starts)
    attrs = {"optimization": name, "method": "adam", "learning_rate": optimization.learning_rate,
             "seed": -1 if optimization.seed is None else optimization.seed,
             "noise_seed": -1 if seed is None else int(seed)}  # fmt: skip
    return xr.Dataset(variables, coords=coords, attrs=attrs)
