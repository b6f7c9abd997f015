"""CMA-ES, the covariance matrix adaptation evolution strategy, written from its description.

This is the standard (mu/mu_w, lambda)-CMA-ES as N. Hansen, *The CMA Evolution Strategy: A
Tutorial*, arXiv:1604.00772 (2016), describes it (its Table 1 for the default parameters, and
the algorithm of its Section 4 / Appendix A with positive recombination weights only):

- ``lambda = 4 + floor(3 ln n)`` candidates per generation, ``x_k = m + sigma B D z_k``;
- the best ``mu = floor(lambda / 2)`` are recombined with weights ``w_i ~ ln((lambda + 1)/2)
  - ln i`` (summing to 1; ``mu_eff = 1 / sum w_i**2``);
- the step size ``sigma`` is adapted by cumulative step-size adaptation (the conjugate
  evolution path ``p_sigma``, compared with the expected length of a standard normal vector);
- the covariance ``C`` by a rank-one update (the evolution path ``p_c``, stalled by
  ``h_sigma`` when ``p_sigma`` is long) and a rank-mu update (the selected steps).

One safeguard beyond the tutorial: a generation multiplies ``sigma`` by at most ``e``.

Candidates are asked for (:meth:`CMAES.ask`) and told their losses (:meth:`CMAES.tell`), so a
whole generation can be evaluated at once. Losses that are not finite rank last.

Examples
--------
>>> es = minimize(lambda x: float(((x - 3.0) ** 2).sum()), [0.0, 0.0], sigma=1.0, seed=1)
>>> bool(abs(es.best_x - 3.0).max() < 1e-6), es.best_f < 1e-12
(True, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["CMAES", "minimize"]


class CMAES:
    """The state of a CMA-ES search in ``n`` dimensions: mean, step size, covariance, paths.

    Examples
    --------
    >>> es = CMAES([1.0, 1.0], sigma=0.5, seed=0)
    >>> x = es.ask()
    >>> x.shape, es.population
    ((6, 2), 6)
    >>> es.tell(x, (x ** 2).sum(axis=1)); es.generation
    1
    """

    def __init__(
        self,
        mean: Sequence[float],
        sigma: float,
        *,
        population: int | None = None,
        seed: int | None = None,
    ) -> None:
        self.mean = np.asarray(mean, dtype=float).copy()
        n = self.n = self.mean.size
        if n < 1:
            raise ValueError("CMA-ES needs at least one dimension")
        if not sigma > 0:
            raise ValueError(f"sigma must be positive, not {sigma}")
        self.sigma = float(sigma)
        lam = self.population = population or 4 + int(3 * math.log(n))
        if lam < 2:
            raise ValueError("a population of at least 2 is needed")
        mu = self.mu = lam // 2
        raw = math.log((lam + 1) / 2) - np.log(np.arange(1, mu + 1))
        self.weights = raw / raw.sum()
        mueff = self.mu_eff = 1.0 / float((self.weights**2).sum())
        # Table 1 of the tutorial
        self.c_sigma = (mueff + 2) / (n + mueff + 5)
        self.d_sigma = 1 + 2 * max(0.0, math.sqrt((mueff - 1) / (n + 1)) - 1) + self.c_sigma
        self.c_c = (4 + mueff / n) / (n + 4 + 2 * mueff / n)
        self.c_1 = 2 / ((n + 1.3) ** 2 + mueff)
        self.c_mu = min(1 - self.c_1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ** 2 + mueff))
        self.chi_n = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n**2))  # E||N(0, I)||
        self.p_sigma = np.zeros(n)
        self.p_c = np.zeros(n)
        self.C = np.eye(n)
        self.B = np.eye(n)
        self.D = np.ones(n)
        self.generation = 0
        self.best_x = self.mean.copy()
        self.best_f = math.inf
        self._rng = np.random.default_rng(seed)
        self._asked: np.ndarray | None = None

    def ask(self) -> np.ndarray:
        """The next generation's candidates, ``(population, n)``."""
        z = self._rng.standard_normal((self.population, self.n))
        y = (z * self.D) @ self.B.T  # B D z, row by row
        self._asked = y
        return self.mean + self.sigma * y

    def tell(self, candidates: np.ndarray, losses: Sequence[float]) -> None:
        """Update the distribution from the losses of the candidates :meth:`ask` gave."""
        x = np.asarray(candidates, dtype=float)
        f = np.asarray(losses, dtype=float)
        if x.shape != (self.population, self.n) or f.shape != (self.population,):
            raise ValueError("tell() takes the candidates ask() gave and one loss for each")
        f = np.where(np.isfinite(f), f, np.inf)  # failures rank last
        order = np.argsort(f, kind="stable")
        if f[order[0]] < self.best_f:
            self.best_f, self.best_x = float(f[order[0]]), x[order[0]].copy()
        n, w = self.n, self.weights
        y = (x[order[: self.mu]] - self.mean) / self.sigma  # the selected steps
        y_w = w @ y
        self.mean = self.mean + self.sigma * y_w
        # step size: cumulative path length control with C^(-1/2) y_w = B D^-1 B^T y_w
        inv_sqrt = (self.B / self.D) @ self.B.T
        cs = self.c_sigma
        self.p_sigma = (1 - cs) * self.p_sigma + math.sqrt(cs * (2 - cs) * self.mu_eff) * (
            inv_sqrt @ y_w
        )
        norm = float(np.linalg.norm(self.p_sigma))
        self.generation += 1
        stall = norm / math.sqrt(1 - (1 - cs) ** (2 * self.generation))
        h_sigma = 1.0 if stall < (1.4 + 2 / (n + 1)) * self.chi_n else 0.0
        cc = self.c_c
        self.p_c = (1 - cc) * self.p_c + h_sigma * math.sqrt(cc * (2 - cc) * self.mu_eff) * y_w
        # covariance: rank-one and rank-mu updates
        c1, cmu = self.c_1, self.c_mu
        delta = (1 - h_sigma) * cc * (2 - cc)
        rank_mu = (y * w[:, None]).T @ y
        self.C = (
            (1 + c1 * delta - c1 - cmu) * self.C + c1 * np.outer(self.p_c, self.p_c) + cmu * rank_mu
        )
        self.sigma *= math.exp(min(1.0, (cs / self.d_sigma) * (norm / self.chi_n - 1)))
        self.C = (self.C + self.C.T) / 2
        eigenvalues, self.B = np.linalg.eigh(self.C)
        self.D = np.sqrt(np.maximum(eigenvalues, 1e-300))

    @property
    def condition(self) -> float:
        """The condition number of ``C``."""
        return float((self.D.max() / self.D.min()) ** 2)


def minimize(
    f: Callable[[np.ndarray], float],
    x0: Sequence[float],
    sigma: float,
    *,
    max_steps: int = 1000,
    population: int | None = None,
    seed: int | None = None,
    tol: float = 1e-12,
) -> CMAES:
    """Minimise ``f`` from ``x0`` until ``sigma`` times the largest axis of ``C`` falls below
    ``tol`` or ``max_steps`` generations ran; returns the search (``.best_x``, ``.best_f``).

    Examples
    --------
    >>> es = minimize(lambda x: float(x @ x), [2.0, -1.0, 0.5], sigma=1.0, seed=0)
    >>> es.best_f < 1e-20
    True
    """
    es = CMAES(x0, sigma, population=population, seed=seed)
    for _ in range(max_steps):
        x = es.ask()
        es.tell(x, [f(row) for row in x])
        if es.sigma * es.D.max() < tol:
            break
    return es
