"""Running an optimisation: the checks, the targets' data, the loss, the order of stages.

:func:`run_optimization` checks the optimisation against its experiment (free parameters as
exploration axes name them, targets' observations, the data's node count), reads the targets'
data (arrays, or dataset references through :func:`brainspec.datasets.load`), sets the values
of the optimisation it starts from, and runs its method: CMA-ES or TPE by
:func:`~brainspec.optimize.generations.search` (each generation one exploration), Adam by
:func:`~brainspec.optimize.gradient.run_adam` (gradients through the simulation on jax). A
member's loss is the weighted sum of its targets' losses (:func:`loss`). Members draw the
noise of the experiment's single run (common random numbers): the objective is the same
function of the parameters in every evaluation.

Examples
--------
>>> loss("rmse", [[1.0, 0.5], [0.5, 1.0]], [[1.0, 0.2], [0.2, 1.0]])
0.3
"""

from __future__ import annotations

import numpy as np

from brainspec.errors import SpecError, did_you_mean

__all__ = [
    "check", "loss", "run_optimization", "run_order", "set_values", "target_data", "with_values",
]  # fmt: skip


def loss(kind: str, simulated, target) -> float:
    """The loss ``kind`` between ``simulated`` and ``target``.

    ``"correlation"`` is ``1 - r``, Pearson's correlation of the upper triangles (without the
    diagonal) of square matrices, of all values otherwise; ``"rmse"`` the root mean square
    difference (of the same entries; both need arrays of one shape). ``"ks"`` is the
    Kolmogorov-Smirnov distance between the two sets of values (the largest gap between their
    empirical distribution functions), which need not have one shape: an FCD matrix
    (:func:`~brainspec.observe.fcd.fcd`) gives its values between windows that do not overlap,
    a square matrix its upper triangle, anything else all its values; a flat target is a
    distribution already (an empirical FCD's pooled values). ``NaN`` when ``simulated`` is
    not finite or does not vary.

    Examples
    --------
    >>> fc = np.array([[1.0, 0.3, 0.1], [0.3, 1.0, 0.5], [0.1, 0.5, 1.0]])
    >>> loss("correlation", fc, fc), loss("correlation", fc, 2 * fc - 1)
    (0.0, 0.0)
    >>> loss("ks", [0.1, 0.2, 0.3, 0.4], [0.3, 0.4, 0.5, 0.6])  # half of each lies apart
    0.5
    """
    if kind == "ks":
        s, t = _distribution(simulated), _distribution(target)
        if s.size == 0 or not np.all(np.isfinite(s)):
            return float("nan")
        both = np.concatenate([s, t])
        gap = np.abs(np.searchsorted(np.sort(s), both, side="right") / s.size
                     - np.searchsorted(np.sort(t), both, side="right") / t.size)  # fmt: skip
        return round(float(gap.max()), 15)
    s, t = np.asarray(simulated, dtype=float), np.asarray(target, dtype=float)
    if s.shape != t.shape:
        s = np.squeeze(s)
    if s.shape != t.shape:
        raise SpecError(
            f"the observation has shape {s.shape}, its target's data {t.shape}",
            hint="give data of the observation's shape (for FC: nodes x nodes of the network); "
            "loss 'ks' compares distributions of any size",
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


def _distribution(values) -> np.ndarray:
    """The values :func:`loss` ``"ks"`` compares (see there), flat."""
    dims = getattr(values, "dims", ())
    if "window" in dims and "window_" in dims:
        from brainspec.observe.fcd import fcd_values

        return fcd_values(values)
    array = np.squeeze(np.asarray(values, dtype=float))
    if array.ndim == 2 and array.shape[0] == array.shape[1] > 1:
        array = array[np.triu_indices(array.shape[0], 1)]
    return array.ravel()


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
        observation = experiment.observations.get(target.observation)
        kind = getattr(observation, "kind", None)
        kind = getattr(kind, "name", kind)
        if reference is None:
            data = np.asarray(target.data, dtype=float)
        else:
            from brainspec.datasets import load

            dataset, subject, field = reference
            empirical = load(dataset, dataset_subject(dataset, subject))
            labels = [node.label for node in empirical.network.nodes or []]
            if field == "fcd":
                data = _empirical_fcd(experiment, where, target, observation, kind, empirical)
            else:
                data = np.asarray(empirical.fc.values, dtype=float)
        square = data.ndim == 2 and data.shape[0] == data.shape[1]
        if (
            kind == "functional_connectivity"
            or (reference is not None and data.ndim == 2)
            or (square and kind != "fcd")
        ):
            _check_nodes(experiment, where, target.data, data, labels)
        if target.loss == "correlation" and np.isnan(loss("correlation", data, data)):
            raise SpecError(
                f"{where}: the data does not vary (off the diagonal), so no correlation with it "
                "is defined",
                hint="use loss 'rmse', or data that varies",
            )
        out[key] = data
    return out


def _empirical_fcd(experiment, where, target, observation, kind, empirical) -> np.ndarray:
    """The pooled FCD values of a dataset's subjects (each subject's BOLD, windows as the
    target's FCD observation has them), for loss ``"ks"``."""
    from brainspec.observe.derived import parameters
    from brainspec.observe.fcd import fcd, fcd_values
    from brainspec.symbolic.run_time import run_time

    if kind != "fcd" or target.loss != "ks":
        raise SpecError(
            f"{where}: an empirical FCD ('{target.data}') is a distribution of values, matched "
            "by an fcd observation with loss 'ks'",
            hint="observe kind 'fcd' and give the target loss='ks'",
        )
    unit = run_time(experiment).unit
    if unit not in ("ms", "s"):
        raise SpecError(f"{where}: an empirical FCD needs a run in ms or s, not {unit}")
    second = 1000.0 if unit == "ms" else 1.0
    p = parameters(target.observation, observation, {"window": 60.0 * second,
                                                     "step": 2.0 * second}, "an FCD")  # fmt: skip
    bold = empirical.bold
    series = [bold] if "subject" not in bold.dims else [bold.isel(subject=i)
                                                        for i in range(bold.sizes["subject"])]  # fmt: skip
    values = [fcd_values(fcd(b, p["window"] / second, p["step"] / second)) for b in series]
    return np.concatenate(values)


def dataset_subject(dataset: str, subject):
    """A reference's subject (``None``, a name or an index as text, or a list of them) as
    :func:`brainspec.datasets.load` takes it: text that is not a subject's name but a number
    is an index."""
    from brainspec.datasets import subjects

    names = subjects(dataset)

    def one(s: str):
        return int(s) if s.isdigit() and s not in names else s

    if subject is None:
        return None
    return [one(s) for s in subject] if isinstance(subject, list) else one(subject)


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


def with_values(experiment, values: dict):
    """A copy of ``experiment`` with ``values`` (named as exploration axes name them; a model
    parameter's value may be a list, one per node) set, without its explorations,
    continuations and optimisations.

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> d = Dynamics(state_variables={"x": {"equation": "-k*x"}}, parameters={"k": {"value": 1}})
    >>> with_values(SimulationExperiment(dynamics=d), {"k": 2.5}).dynamics.parameters["k"].value
    2.5
    """
    out = set_values(experiment.model_copy(deep=True), values)
    out.explorations, out.continuations, out.optimizations = {}, {}, {}
    return out


def set_values(experiment, values: dict):
    """Set ``values`` (see :func:`with_values`) in ``experiment`` itself; returns it."""
    for name, value in values.items():
        value = np.asarray(value, dtype=float)
        value = float(value) if value.ndim == 0 else value.tolist()
        if name == "network.conduction_speed":
            experiment.network.parameters["conduction_speed"].value = value
        elif name.startswith("coupling."):
            experiment.coupling.parameters[name.removeprefix("coupling.")].value = value
        elif name.startswith("stimulus."):
            _, key, parameter = name.split(".", 2)
            experiment.stimuli[key].parameters[parameter].value = value
        elif name == "noise.intensity":
            experiment.integration.noise.intensity = value
        elif name.startswith("noise.intensity."):
            experiment.integration.noise.intensity[name.removeprefix("noise.intensity.")] = value
        else:
            experiment.dynamics.parameters[name].value = value
    return experiment


def run_optimization(
    experiment,
    name: str,
    *,
    backend: str = "auto",
    client=None,
    progress: bool | None = None,
    seed: int | None = None,
    previous: dict | None = None,
):
    """Run optimisation ``name`` of ``experiment``; returns an
    :class:`~brainspec.results.OptimizationResult` (its ``best_result`` is left for the
    caller: :meth:`SimulationExperiment.run` fills it).

    ``seed`` is the noise seed when the experiment sets none (the one its single run drew);
    ``client`` runs each generation's chunks on a Dask cluster; ``previous`` holds the
    results of the optimisations run before (the one ``start_from`` names must be there:
    :func:`run_order` gives an order in which it is). CMA-ES and TPE run
    :func:`~brainspec.optimize.generations.search`, Adam
    :func:`~brainspec.optimize.gradient.run_adam`.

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
    from brainspec.engine.noise import noise_seed

    optimization = _optimization(experiment, name)
    check(experiment, name)
    if seed is None:  # one seed for every evaluation: the same noise in every one
        seed = noise_seed(experiment)
    starts_from = {}
    if optimization.start_from is not None:
        before = (previous or {}).get(optimization.start_from)
        if before is None:
            raise SpecError(
                f"optimization '{name}' starts from '{optimization.start_from}', which has not run",
                hint="run the experiment (it orders its optimisations), or pass previous=",
            )
        experiment = experiment.model_copy(deep=True)
        set_values(experiment, before.best)
        starts_from = {p: v for p, v in before.best.items() if p in optimization.free_parameters}
    if optimization.method == "adam":
        from brainspec.optimize.gradient import run_adam

        return run_adam(experiment, name, seed=seed, progress=progress, starts_from=starts_from)
    from brainspec.optimize.generations import search

    return search(experiment, name, backend=backend, client=client, progress=progress,
                  seed=seed, starts_from=starts_from)  # fmt: skip


def run_order(experiment) -> list[str]:
    """The experiment's optimisations in an order that runs each after the one it starts
    from (:class:`~brainspec.errors.SpecError` for an unknown name or a cycle).

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> from brainspec.schema import FreeParameter, Optimization, Target
    >>> d = Dynamics(state_variables={"x": {"equation": "-k*x"}}, parameters={"k": {"value": 1}})
    >>> exp = SimulationExperiment(dynamics=d)
    >>> spec = dict(free_parameters={"k": FreeParameter(value=1.0)},
    ...             targets={"x": Target(observation="x", data=[[1.0]])})
    >>> exp.optimizations["regional"] = Optimization(**spec, start_from="global")
    >>> exp.optimizations["global"] = Optimization(**spec)
    >>> run_order(exp)
    ['global', 'regional']
    """
    names = list(experiment.optimizations)
    order: list[str] = []

    def visit(name: str, path: tuple) -> None:
        if name in order:
            return
        if name in path:
            raise SpecError(
                "optimizations start from each other in a cycle: " + " -> ".join((*path, name)),
                hint="one optimisation of the chain must start from its own values",
            )
        before = experiment.optimizations[name].start_from
        if before is not None:
            if before not in experiment.optimizations:
                raise SpecError(
                    f"optimization '{name}': start_from '{before}' is not an optimisation of "
                    f"the experiment{did_you_mean(before, names)}",
                    hint="name another entry of experiment.optimizations",
                )
            visit(before, (*path, name))
        order.append(name)

    for name in names:
        visit(name, ())
    return order
