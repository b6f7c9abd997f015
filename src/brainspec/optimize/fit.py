"""Running an optimisation: every generation of candidates is one exploration of the experiment.

:func:`run_optimization` checks the optimisation against its experiment (free parameters as
exploration axes name them, targets' observations, the data's node count), reads the targets'
data (arrays, or dataset references through :func:`brainspec.datasets.load`), and runs CMA-ES
(:mod:`brainspec.optimize.cma`) in the free parameters' search space: each generation's
candidates are the members of one ``zip`` exploration, so a generation runs batched on the
local cores (or a Dask ``client``'s), each member's observations streamed as it runs. A
member's loss is the weighted sum of its targets' losses (:func:`loss`); a member that failed
(non-finite) ranks last. Members draw the noise of the experiment's single run (common random
numbers): the objective is the same function of the parameters in every generation.

Examples
--------
>>> loss("rmse", [[1.0, 0.5], [0.5, 1.0]], [[1.0, 0.2], [0.2, 1.0]])
0.3
"""

from __future__ import annotations

import logging
import time

import numpy as np
import xarray as xr

from brainspec.errors import SpecError, did_you_mean
from brainspec.optimize.cma import CMAES

__all__ = ["GENERATION", "check", "loss", "run_optimization", "target_data", "with_values"]

log = logging.getLogger(__name__)

#: the name of the exploration each generation runs as
GENERATION = "_generation"


def loss(kind: str, simulated, target) -> float:
    """The loss ``kind`` between ``simulated`` and ``target`` (arrays of the same shape).

    ``"correlation"`` is ``1 - r``, Pearson's correlation of the upper triangles (without the
    diagonal) of square matrices, of all values otherwise; ``"rmse"`` the root mean square
    difference (of the same entries). ``NaN`` when ``simulated`` is not finite or does not vary.

    Examples
    --------
    >>> fc = np.array([[1.0, 0.3, 0.1], [0.3, 1.0, 0.5], [0.1, 0.5, 1.0]])
    >>> loss("correlation", fc, fc), loss("correlation", fc, 2 * fc - 1)
    (0.0, 0.0)
    """
    s, t = np.asarray(simulated, dtype=float), np.asarray(target, dtype=float)
    if s.shape != t.shape:
        s = np.squeeze(s)
    if s.shape != t.shape:
        raise SpecError(
            f"the observation has shape {s.shape}, its target's data {t.shape}",
            hint="give data of the observation's shape (for FC: nodes x nodes of the network)",
        )
    if s.ndim == 2 and s.shape[0] == s.shape[1] and s.shape[0] > 1:
        upper = np.triu_indices(s.shape[0], 1)
        s, t = s[upper], t[upper]
    s, t = s.ravel(), t.ravel()
    if not np.all(np.isfinite(s)):
        return float("nan")
    if kind == "rmse":
        return round(float(np.sqrt(np.mean((s - t) ** 2))), 15)
    if kind == "correlation":
        sd, td = s - s.mean(), t - t.mean()
        norm = float(np.sqrt((sd @ sd) * (td @ td)))
        if norm <= 1e-300:
            return float("nan")
        return round(1.0 - float(sd @ td) / norm, 15)
    raise SpecError(f"unknown loss '{kind}'")


def _optimization(experiment, name: str):
    if name not in experiment.optimizations:
        names = list(experiment.optimizations)
        raise SpecError(f"no optimization named '{name}'{did_you_mean(name, names)}")
    experiment.complete()
    return experiment.optimizations[name]


def target_data(experiment, name: str) -> dict[str, np.ndarray]:
    """The data of each target of optimisation ``name``, read and checked against the
    experiment: a dataset reference is read with :func:`brainspec.datasets.load` (its FC); an
    FC's node count (and the nodes' labels, when both have them) must be the network's."""
    optimization = _optimization(experiment, name)
    out = {}
    for key, target in optimization.targets.items():
        where = f"optimization '{name}', target '{key}'"
        reference = target.reference
        labels = None
        if reference is None:
            data = np.asarray(target.data, dtype=float)
        else:
            from brainspec.datasets import load, subjects

            dataset, subject, _ = reference
            if subject is not None and subject.isdigit() and subject not in subjects(dataset):
                subject = int(subject)  # an index
            empirical = load(dataset, subject)
            data = np.asarray(empirical.fc.values, dtype=float)
            labels = [node.label for node in empirical.network.nodes or []]
        observation = experiment.observations.get(target.observation)
        kind = getattr(observation, "kind", None)
        kind = getattr(kind, "name", kind)
        square = data.ndim == 2 and data.shape[0] == data.shape[1]
        if kind == "functional_connectivity" or reference is not None or square:
            _check_nodes(experiment, where, target.data, data, labels)
        if target.loss == "correlation" and np.isnan(loss("correlation", data, data)):
            raise SpecError(
                f"{where}: the data does not vary (off the diagonal), so no correlation with it "
                "is defined",
                hint="use loss 'rmse', or data that varies",
            )
        out[key] = data
    return out


def _check_nodes(experiment, where: str, given, data: np.ndarray, labels) -> None:
    net = experiment.network
    n = net.number_of_nodes
    if data.ndim != 2 or data.shape != (n, n):
        source = f"'{given}'" if isinstance(given, str) else "the data"
        raise SpecError(
            f"{where}: {source} is {' x '.join(map(str, data.shape))}, but the experiment's "
            f"network has {n} nodes",
            hint="run the experiment on the data's network (brainspec.datasets.load(name)"
            ".network for a dataset) or give data of its size",
        )
    mine = [node.label for node in net.nodes or []]
    if labels and mine and all(labels) and all(mine) and labels != mine:
        first = next(i for i, (a, b) in enumerate(zip(labels, mine, strict=True)) if a != b)
        raise SpecError(
            f"{where}: the network's nodes are not the dataset's: node {first} is "
            f"'{mine[first]}' here and '{labels[first]}' there",
            hint="use the dataset's network (brainspec.datasets.load(name).network)",
        )


def check(experiment, name: str) -> None:
    """Refuse an optimisation whose free parameters the experiment cannot vary or whose
    targets name observations it does not have (:class:`~brainspec.errors.SpecError` with a
    did-you-mean).

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> from brainspec.schema import FreeParameter, Observation, Optimization, Target
    >>> d = Dynamics(state_variables={"x": {"equation": "-k*x"}}, parameters={"k": {"value": 1}})
    >>> exp = SimulationExperiment(dynamics=d, observations={"fc": Observation(
    ...     kind="functional_connectivity")})
    >>> exp.optimizations["fit"] = Optimization(free_parameters={"kk": FreeParameter(value=1)},
    ...     targets={"fc": Target(observation="fc", data=[[1.0]])})
    >>> check(exp, "fit")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: optimization 'fit': free parameter 'kk' is not a parameter the experiment can vary (did you mean 'k'?)
      hint: free parameters are named as exploration axes name them: k
    """
    from brainspec.engine.run import sweepable_parameters

    optimization = _optimization(experiment, name)
    known = sweepable_parameters(experiment)
    for parameter in optimization.free_parameters:
        if parameter not in known:
            raise SpecError(
                f"optimization '{name}': free parameter '{parameter}' is not a parameter the "
                f"experiment can vary{did_you_mean(parameter, known)}",
                hint="free parameters are named as exploration axes name them: " + ", ".join(known),
            )
    for key, target in optimization.targets.items():
        if target.observation not in experiment.observations:
            names = list(experiment.observations)
            raise SpecError(
                f"optimization '{name}', target '{key}': the experiment has no observation "
                f"'{target.observation}'{did_you_mean(target.observation, names)}",
                hint="add it to experiment.observations"
                + (f" (it has {', '.join(names)})" if names else ""),
            )


def with_values(experiment, values: dict[str, float]):
    """A copy of ``experiment`` with ``values`` (named as exploration axes name them) set,
    without its explorations, continuations and optimisations.

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> d = Dynamics(state_variables={"x": {"equation": "-k*x"}}, parameters={"k": {"value": 1}})
    >>> with_values(SimulationExperiment(dynamics=d), {"k": 2.5}).dynamics.parameters["k"].value
    2.5
    """
    out = experiment.model_copy(deep=True)
    out.explorations, out.continuations, out.optimizations = {}, {}, {}
    for name, value in values.items():
        value = float(value)
        if name == "network.conduction_speed":
            out.network.conduction_speed = value
        elif name.startswith("coupling."):
            out.coupling.parameters[name.removeprefix("coupling.")].value = value
        elif name.startswith("stimulus."):
            _, key, parameter = name.split(".", 2)
            out.stimuli[key].parameters[parameter].value = value
        else:
            out.dynamics.parameters[name].value = value
    return out


def _generation(experiment, names, values: np.ndarray):
    """``experiment`` with one exploration whose members are the rows of ``values``."""
    from brainspec.schema.exploration import Exploration, ExplorationAxis

    trial = with_values(experiment, {})
    axes = [
        ExplorationAxis(parameter=p, explored_values=values[:, i].tolist())
        for i, p in enumerate(names)
    ]
    trial.explorations[GENERATION] = Exploration(space=axes, mode="zip", keep=[])
    return trial


def run_optimization(
    experiment,
    name: str,
    *,
    backend: str = "auto",
    client=None,
    progress: bool | None = None,
    seed: int | None = None,
):
    """Run optimisation ``name`` of ``experiment``; returns an
    :class:`~brainspec.results.OptimizationResult` (its ``best_result`` is left for the
    caller: :meth:`SimulationExperiment.run` fills it).

    ``seed`` is the noise seed when the experiment sets none (the one its single run drew);
    ``client`` runs each generation's chunks on a Dask cluster.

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
    ...     max_steps=15, population=6, seed=0)
    >>> fit = run_optimization(exp, "k", backend="numpy")
    >>> fit.history.sizes["step"], bool(fit.loss < fit.history["loss"][0])
    (15, True)
    """
    from brainspec.engine.run import noise_seed
    from brainspec.explore.execute import run_exploration
    from brainspec.results import OptimizationResult

    optimization = _optimization(experiment, name)
    check(experiment, name)
    data = target_data(experiment, name)
    if seed is None:  # one seed for every generation: the same noise in every evaluation
        seed = noise_seed(experiment)
    names = list(optimization.free_parameters)
    free = [optimization.free_parameters[p] for p in names]
    targets = optimization.targets

    def values_of(z: np.ndarray) -> np.ndarray:
        return np.array([[p.from_search(float(v)) for p, v in zip(free, row, strict=True)]
                         for row in np.atleast_2d(z)])  # fmt: skip

    es = CMAES(
        [p.to_search(p.value) for p in free],
        optimization.sigma,
        population=optimization.population_size,
        seed=optimization.seed,
    )
    rows: dict[str, list] = {k: [] for k in ("loss", "best_loss", "target_loss",
                                             "population_loss", "mean", "sigma", "wall_time")}  # fmt: skip
    weights = np.array([t.weight for t in targets.values()])
    start = time.perf_counter()
    best_total = np.inf
    for step in range(optimization.max_steps):
        z = es.ask()
        values = values_of(z)
        swept = run_exploration(
            _generation(experiment, names, values), GENERATION,
            backend=backend, client=client, progress=progress, seed=seed,
        )  # fmt: skip
        per_target = np.empty((es.population, len(targets)))
        for j, (key, target) in enumerate(targets.items()):
            observed = swept.observations.get(target.observation)
            for i in range(es.population):
                if observed is None:  # the observation failed for every member
                    per_target[i, j] = np.nan
                    continue
                member = observed.isel({observed.dims[0]: i}).values
                per_target[i, j] = loss(target.loss, member, data[key])
        total = per_target @ weights
        total = np.where(np.isfinite(total), total, np.inf)
        es.tell(z, total)
        best = int(np.argmin(total))
        best_total = min(best_total, float(total[best]))
        rows["loss"].append(float(total[best]))
        rows["best_loss"].append(best_total)
        rows["target_loss"].append(per_target[best])
        rows["population_loss"].append(total)
        rows["mean"].append(values_of(es.mean)[0])
        rows["sigma"].append(es.sigma)
        rows["wall_time"].append(time.perf_counter() - start)
        log.info("optimization %s: step %d, loss %.6g (best %.6g), sigma %.3g",
                 name, step, total[best], best_total, es.sigma)  # fmt: skip
    if not np.isfinite(es.best_f):
        log.warning("optimization %s: no member had a finite loss", name)
    best_values = dict(zip(names, values_of(es.best_x)[0].tolist(), strict=True))
    history = xr.Dataset(
        {
            "loss": ("step", rows["loss"]),
            "best_loss": ("step", rows["best_loss"]),
            "target_loss": (("step", "target"), np.array(rows["target_loss"])),
            "population_loss": (("step", "member"), np.array(rows["population_loss"])),
            "mean": (("step", "parameter"), np.array(rows["mean"])),
            "sigma": ("step", rows["sigma"]),
            "wall_time": ("step", rows["wall_time"], {"units": "s"}),
        },
        coords={"step": np.arange(optimization.max_steps), "target": list(targets),
                "observation": ("target", [t.observation for t in targets.values()]),
                "parameter": names},
        attrs={"optimization": name, "method": optimization.method,
               "seed": -1 if optimization.seed is None else optimization.seed},
    )  # fmt: skip
    best_experiment = with_values(experiment, best_values)
    _same_noise(best_experiment, seed)
    return OptimizationResult(
        name=name, best=best_values, loss=float(es.best_f), history=history, targets=data,
        best_experiment=best_experiment,
    )  # fmt: skip


def _same_noise(experiment, seed) -> None:
    """Give ``experiment`` the noise seed the fit ran with, so that its run is the best
    member's."""
    integ = experiment.integration
    if seed is None:
        return
    if integ.noise is not None and integ.noise.seed is None and integ.seed is None:
        integ.noise.seed = int(seed)
    elif integ.noise is None and integ.initial_conditions == "random" and integ.seed is None:
        integ.seed = int(seed)
