"""The space a fit searches and the gradient-free searches that walk it, one generation at a time.

:class:`SearchSpace` maps an optimisation's free parameters to one unbounded vector ``z``:
each parameter one coordinate, a ``per_node`` one a coordinate per node, each through its
:class:`~brainspec.schema.FreeParameter` transform (so bounds never clip a step); it gives the
start (the free parameters' values, or another optimisation's best), further starts from a
scrambled Sobol sequence over the box, and the parameters' values of any ``z``.

The searches share one interface: ``ask()`` gives a generation's candidates ``(population,
dims)``, ``tell(z, losses)`` their losses (non-finite ranks last), ``best_x``/``best_f`` the
best seen. :class:`MultiStartCMA` runs one CMA-ES (:mod:`brainspec.optimize.cma`) per start,
their candidates asked together, so that every generation is one batched exploration;
:class:`TPESearch` is optuna's tree-structured Parzen estimator (Bergstra et al., NeurIPS 2011)
through its ask/tell interface, ``population`` trials per generation.

Examples
--------
>>> from brainspec.schema import FreeParameter
>>> space = SearchSpace({"a": FreeParameter(value=0.5, lo=0.0, hi=1.0),
...                      "k": FreeParameter(value=2.0, per_node=True)}, n_nodes=3)
>>> space.dims, space.labels
(4, ['a', 'k[0]', 'k[1]', 'k[2]'])
>>> space.start().tolist()
[0.0, 2.0, 2.0, 2.0]
>>> space.values([[0.0, 1.0, 2.0, 3.0]])["k"].tolist()
[[1.0, 2.0, 3.0]]
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping

import numpy as np

from brainspec.errors import SpecError
from brainspec.optimize.cma import CMAES

__all__ = ["MultiStartCMA", "SearchSpace", "TPESearch"]


class SearchSpace:
    """The free parameters as one search vector (see the module docstring).

    ``starts_from`` overrides start values (a previous stage's best: a number, or one per
    node); a number given for a ``per_node`` parameter starts every node there.
    """

    def __init__(self, free: Mapping, n_nodes: int, starts_from: Mapping | None = None) -> None:
        self.names = list(free)
        self.free = [free[name] for name in self.names]
        self.sizes = [n_nodes if p.per_node else 1 for p in self.free]
        self.n_nodes = n_nodes
        self.starts_from = dict(starts_from or {})
        bounds = np.cumsum([0, *self.sizes])
        self.slices = [slice(int(a), int(b)) for a, b in itertools.pairwise(bounds)]

    @property
    def dims(self) -> int:
        """The length of the search vector."""
        return int(sum(self.sizes))

    @property
    def labels(self) -> list[str]:
        """A name per coordinate: the parameter's, with ``[node]`` for per-node ones."""
        return [
            name if size == 1 and not p.per_node else f"{name}[{i}]"
            for name, p, size in zip(self.names, self.free, self.sizes, strict=True)
            for i in range(size)
        ]

    def start(self) -> np.ndarray:
        """The search vector of the start values."""
        z = np.empty(self.dims)
        for name, p, where, size in zip(
            self.names, self.free, self.slices, self.sizes, strict=True
        ):
            value = self.starts_from.get(name, p.value)
            value = np.broadcast_to(np.asarray(value, dtype=float), (size,))
            z[where] = p.to_search(value)
        return z

    def starts(self, count: int, seed: int | None) -> np.ndarray:
        """``(count, dims)`` start points: the start values, then scrambled Sobol points over
        the box (uniform in a sigmoid's bounds, log-uniform between a log transform's, and a
        standard normal's quantiles around the start where a parameter is unbounded)."""
        out = np.empty((count, self.dims))
        out[0] = self.start()
        if count == 1:
            return out
        from scipy.stats import norm, qmc

        m = max(0, int(np.ceil(np.log2(count - 1))))  # a power of two keeps Sobol's balance
        u = qmc.Sobol(self.dims, scramble=True, seed=seed).random_base2(m)[: count - 1]
        u = np.clip(u, 1e-9, 1 - 1e-9)
        for p, where in zip(self.free, self.slices, strict=True):
            part = u[:, where]
            if p.transform == "sigmoid":
                out[1:, where] = np.log(part / (1.0 - part))
            elif p.transform == "log" and p.lo is not None and p.hi is not None:
                out[1:, where] = np.log(p.lo) + part * (np.log(p.hi) - np.log(p.lo))
            else:
                out[1:, where] = out[0, where] + norm.ppf(part)
        return out

    def values(self, z) -> dict[str, np.ndarray]:
        """Each parameter's values at the rows of ``z``: ``(rows,)``, or ``(rows, nodes)`` for a
        per-node parameter."""
        z = np.atleast_2d(np.asarray(z, dtype=float))
        return {
            name: (p.from_search(z[:, where]) if p.per_node else p.from_search(z[:, where][:, 0]))
            for name, p, where in zip(self.names, self.free, self.slices, strict=True)
        }

    def best(self, z) -> dict[str, float | list[float]]:
        """The values at one point ``z``, as an experiment takes them (per-node ones as lists)."""
        return {name: v[0].tolist() for name, v in self.values(z).items()}

    def flat(self, z) -> np.ndarray:
        """``(rows, dims)``: the parameters' values at the rows of ``z``, one per coordinate."""
        values = self.values(z)
        return np.column_stack([values[name].reshape(len(values[name]), -1) for name in self.names])


class MultiStartCMA:
    """One CMA-ES per start point, asked and told together: ``population`` candidates per
    start, ``starts x population`` per generation (start-major)."""

    def __init__(self, starts: np.ndarray, sigma: float, population: int, seed: int | None):
        seeds = np.random.SeedSequence(seed).spawn(len(starts)) if seed is not None else None
        self.searches = [
            CMAES(start, sigma, population=population,
                  seed=None if seeds is None else int(seeds[k].generate_state(1)[0]))
            for k, start in enumerate(starts)
        ]  # fmt: skip
        self.population = population

    def ask(self) -> np.ndarray:
        return np.concatenate([es.ask() for es in self.searches])

    def tell(self, z: np.ndarray, losses: np.ndarray) -> None:
        for k, es in enumerate(self.searches):
            part = slice(k * self.population, (k + 1) * self.population)
            es.tell(z[part], losses[part])

    @property
    def best_f(self) -> float:
        return min(es.best_f for es in self.searches)

    @property
    def best_x(self) -> np.ndarray:
        return min(self.searches, key=lambda es: es.best_f).best_x

    def state(self) -> dict[str, np.ndarray]:
        """Per start: the search distribution's ``mean`` (search space) and ``sigma``."""
        return {
            "mean": np.array([es.mean for es in self.searches]),
            "sigma": np.array([es.sigma for es in self.searches]),
        }


class TPESearch:
    """optuna's TPE over the free parameters' boxes (every parameter needs ``lo`` and ``hi``;
    a log transform searches log-uniformly), ``population`` trials asked per generation."""

    def __init__(self, space: SearchSpace, population: int, seed: int | None, name: str):
        import optuna

        missing = [n for n, p in zip(space.names, space.free, strict=True)
                   if p.lo is None or p.hi is None]  # fmt: skip
        if missing:
            raise SpecError(
                f"optimization '{name}': method 'tpe' samples a box, but free parameter "
                f"'{missing[0]}' has no lo and hi",
                hint="give every free parameter lo and hi, or use method 'cma'",
            )
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        sampler = optuna.samplers.TPESampler(seed=seed, multivariate=True)
        self.study = optuna.create_study(sampler=sampler, direction="minimize")
        self.space = space
        self.population = population
        self.distributions = {
            label: optuna.distributions.FloatDistribution(p.lo, p.hi, log=p.transform == "log")
            for label, p in zip(space.labels, self._each(space.free), strict=True)
        }
        self.study.enqueue_trial(dict(zip(space.labels, space.flat(space.start())[0], strict=True)))
        self.trials: list = []
        self.best_f, self.best_x = np.inf, space.start()

    def _each(self, free):
        return [p for p, size in zip(free, self.space.sizes, strict=True) for _ in range(size)]

    def ask(self) -> np.ndarray:
        self.trials = [self.study.ask(self.distributions) for _ in range(self.population)]
        values = np.array([[t.params[label] for label in self.space.labels] for t in self.trials])
        z = np.empty_like(values)
        for p, where in zip(self.space.free, self.space.slices, strict=True):
            z[:, where] = p.to_search(np.clip(values[:, where], p.lo, p.hi))
        return z

    def tell(self, z: np.ndarray, losses: np.ndarray) -> None:
        from optuna.trial import TrialState

        for trial, value, row in zip(self.trials, losses, z, strict=True):
            if np.isfinite(value):
                self.study.tell(trial, float(value))
                if value < self.best_f:
                    self.best_f, self.best_x = float(value), row.copy()
            else:  # a failed member: recorded as failed, never a crash
                self.study.tell(trial, state=TrialState.FAIL)

    def state(self) -> dict[str, np.ndarray]:
        return {}
