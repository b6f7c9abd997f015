"""Gradient-free fits: every generation of candidates is one exploration of the experiment.

:func:`search` walks the free parameters' search space
(:class:`~brainspec.optimize.search.SearchSpace`) with CMA-ES (one search per start) or TPE:
each generation's candidates are the members of one ``zip`` exploration (per-node parameters
as axes with a value per node), so a generation runs batched on the local cores (or a Dask
``client``'s), each member's observations streamed as it runs; with ``replicates`` each
member runs that many noise realisations and its loss is their mean. A member that failed
(non-finite) ranks last.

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
...     method="tpe", max_steps=6, population=4, seed=0)
>>> fit = search(exp, "k", backend="numpy")
>>> fit.history.sizes["step"], bool(fit.loss < fit.history["loss"][0])
(6, True)
"""

from __future__ import annotations

import logging
import time

import numpy as np
import xarray as xr

from brainspec.errors import SpecError
from brainspec.optimize.fit import _optimization, loss, set_values, target_data, with_values
from brainspec.optimize.search import MultiStartCMA, SearchSpace, TPESearch

__all__ = ["GENERATION", "search"]

log = logging.getLogger(__name__)

#: the name of the exploration each generation runs as
GENERATION = "_generation"


def _generation(experiment, space: SearchSpace, z: np.ndarray, replicates: int, tuners):
    """``experiment`` with one exploration whose members are the rows of ``z`` (tuned by
    ``tuners`` before they run)."""
    from brainspec.schema.exploration import Exploration, ExplorationAxis

    trial = with_values(experiment, {})
    axes = [
        ExplorationAxis(parameter=name, explored_values=values.tolist())
        for name, values in space.values(z).items()
    ]
    trial.explorations[GENERATION] = Exploration(
        space=axes, mode="zip", keep=[], replicates=replicates, tuners=tuners
    )
    return trial


def _member_losses(swept, targets, data, n_members: int) -> np.ndarray:
    """``(members, targets)``: each member's loss per target (the mean over replicates)."""
    out = np.full((n_members, len(targets)), np.nan)
    for j, (key, target) in enumerate(targets.items()):
        observed = swept.observations.get(target.observation)
        if observed is None:  # the observation failed for every member
            continue
        for i in range(n_members):
            member = observed.isel(member=i)
            if "replicate" in member.dims:
                each = [loss(target.loss, member.isel(replicate=r), data[key])
                        for r in range(member.sizes["replicate"])]  # fmt: skip
                out[i, j] = float(np.mean(each))
            else:
                out[i, j] = loss(target.loss, member, data[key])
    return out


def search(
    experiment,
    name: str,
    *,
    backend: str = "auto",
    client=None,
    progress: bool | None = None,
    seed: int | None = None,
    starts_from: dict | None = None,
):
    """Run the gradient-free optimisation ``name`` (``method`` ``"cma"`` or ``"tpe"``) of
    ``experiment``, every generation one exploration; returns an
    :class:`~brainspec.results.OptimizationResult`.

    ``seed`` is the noise seed of every evaluation; ``starts_from`` start values that replace
    the free parameters' own (a previous stage's best).

    The history has, over ``step``: ``loss`` (the generation's best), ``best_loss`` (the best
    so far), ``target_loss`` (``target``: of the generation's best), ``population_loss``
    (``member``: every candidate), ``value`` (``parameter``: the generation's best candidate's
    values, a coordinate per node of a per-node parameter) and ``wall_time``; CMA-ES also the
    search distribution's ``mean`` (in the parameters' values) and ``sigma``. With ``starts``
    above 1 all but ``population_loss`` and ``wall_time`` have a ``start`` dimension.
    """
    from brainspec.explore.execute import run_exploration
    from brainspec.results import OptimizationResult

    optimization = _optimization(experiment, name)
    data = target_data(experiment, name)
    targets = optimization.targets
    space = SearchSpace(
        optimization.free_parameters, experiment.network.number_of_nodes, starts_from
    )
    population = optimization.population_size(space.dims)
    if optimization.method == "tpe":
        if optimization.starts > 1:
            raise SpecError(
                f"optimization '{name}': method 'tpe' samples the whole box; starts are for "
                "'cma' and 'adam'",
                hint="leave starts at 1, or use method 'cma'",
            )
        searcher = TPESearch(space, population, optimization.seed, name)
    else:
        starts = space.starts(optimization.starts, optimization.seed)
        searcher = MultiStartCMA(starts, optimization.sigma, population, optimization.seed)
    n_starts = optimization.starts
    weights = np.array([t.weight for t in targets.values()])
    rows: dict[str, list] = {k: [] for k in ("loss", "best_loss", "target_loss", "value",
                                             "population_loss", "mean", "sigma", "wall_time")}  # fmt: skip
    clock = time.perf_counter()
    best_so_far = np.full(n_starts, np.inf)
    for step in range(optimization.max_steps):
        z = searcher.ask()
        swept = run_exploration(
            _generation(experiment, space, z, optimization.replicates, optimization.tuners),
            GENERATION,
            backend=backend, client=client, progress=progress, seed=seed,
        )  # fmt: skip
        per_target = _member_losses(swept, targets, data, len(z))
        total = per_target @ weights
        total = np.where(np.isfinite(total), total, np.inf)
        searcher.tell(z, total)
        by_start = total.reshape(n_starts, -1)
        best = np.argmin(by_start, axis=1) + np.arange(n_starts) * by_start.shape[1]
        best_so_far = np.minimum(best_so_far, total[best])
        rows["loss"].append(total[best])
        rows["best_loss"].append(best_so_far.copy())
        rows["target_loss"].append(per_target[best])
        rows["value"].append(space.flat(z[best]))
        rows["population_loss"].append(total)
        state = searcher.state()
        if state:
            rows["mean"].append(space.flat(state["mean"]))
            rows["sigma"].append(state["sigma"])
        rows["wall_time"].append(time.perf_counter() - clock)
        log.info("optimization %s: step %d, loss %.6g (best %.6g)",
                 name, step, total.min(), best_so_far.min())  # fmt: skip
    if not np.isfinite(searcher.best_f):
        log.warning("optimization %s: no member had a finite loss", name)
    best_values = space.best(searcher.best_x)
    history = _history(name, optimization, space, targets, rows)
    best_experiment = with_values(experiment, best_values)
    for tuner in optimization.tuners:  # the best values' tuned weights, as its member had
        from brainspec.optimize.fic import fic_values

        tuned = fic_values(best_experiment, None, tuner, backend=backend)
        set_values(best_experiment, {name: values[0] for name, values in tuned.items()})
    same_noise(best_experiment, seed)
    return OptimizationResult(
        name=name, best=best_values, loss=float(searcher.best_f), history=history, targets=data,
        best_experiment=best_experiment,
    )  # fmt: skip


def _history(name, optimization, space, targets, rows) -> xr.Dataset:
    """The history Dataset of :func:`search` from its rows (one per generation)."""
    per_start = optimization.starts > 1
    s = ("start",) if per_start else ()

    def shaped(key: str) -> np.ndarray:
        array = np.array(rows[key])
        return array if per_start else array[:, 0]

    variables = {
        "loss": (("step", *s), shaped("loss")),
        "best_loss": (("step", *s), shaped("best_loss")),
        "target_loss": (("step", *s, "target"), shaped("target_loss")),
        "value": (("step", *s, "parameter"), shaped("value")),
        "population_loss": (("step", "member"), np.array(rows["population_loss"])),
        "wall_time": ("step", rows["wall_time"], {"units": "s"}),
    }
    if rows["mean"]:
        variables["mean"] = (("step", *s, "parameter"), shaped("mean"))
        variables["sigma"] = (("step", *s), shaped("sigma"))
    coords = {
        "step": np.arange(optimization.max_steps),
        "target": list(targets),
        "observation": ("target", [t.observation for t in targets.values()]),
        "parameter": space.labels,
    }
    if per_start:
        coords["start"] = np.arange(optimization.starts)
    attrs = {"optimization": name, "method": optimization.method,
             "seed": -1 if optimization.seed is None else optimization.seed}  # fmt: skip
    return xr.Dataset(variables, coords=coords, attrs=attrs)


def same_noise(experiment, seed) -> None:
    """Give ``experiment`` the noise seed the fit ran with, so that its run is the best
    member's."""
    integ = experiment.integration
    if seed is None:
        return
    if integ.noise is not None and integ.noise.seed is None and integ.seed is None:
        integ.noise.seed = int(seed)
    elif integ.noise is None and integ.initial_conditions == "random" and integ.seed is None:
        integ.seed = int(seed)
