"""Our CMA-ES on analytic functions with known minima (Hansen's tutorial, arXiv:1604.00772)."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec.optimize import CMAES, minimize


def sphere(x):
    return float(x @ x)


def ellipsoid(x):
    """Axis scales from 1 to 1000: condition number 1e6."""
    n = x.size
    return float(sum(1e6 ** (i / (n - 1)) * x[i] ** 2 for i in range(n)))


def rosenbrock(x):
    return float(np.sum(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2))


CASES = [(sphere, 0.0, -2.0), (ellipsoid, 0.0, -2.0), (rosenbrock, 1.0, 0.0)]


@pytest.mark.parametrize("n", [2, 3, 4])
@pytest.mark.parametrize(
    ("f", "minimum", "start"), CASES, ids=["sphere", "ellipsoid", "rosenbrock"]
)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_it_converges_to_the_known_minimum(f, minimum, start, n, seed):
    es = minimize(f, np.full(n, start), sigma=0.5, seed=seed, max_steps=2000, tol=1e-12)
    assert np.abs(es.best_x - minimum).max() < 1e-8
    assert es.best_f < 1e-16
    assert es.generation < 600  # about 120-330 generations in 2-4 dims


def test_the_covariance_learns_the_ellipsoids_axes():
    """On the ellipsoid C becomes the inverse Hessian up to a factor: its condition number
    nears the Hessian's 1e6 (within a factor of ten)."""
    es = CMAES(np.full(3, -2.0), 0.5, seed=0)
    for _ in range(250):
        x = es.ask()
        es.tell(x, [ellipsoid(row) for row in x])
    assert 1e5 < es.condition < 1e7


def test_a_seed_makes_it_deterministic():
    one = minimize(rosenbrock, [0.0, 0.0, 0.0], 0.5, seed=4, max_steps=50)
    two = minimize(rosenbrock, [0.0, 0.0, 0.0], 0.5, seed=4, max_steps=50)
    three = minimize(rosenbrock, [0.0, 0.0, 0.0], 0.5, seed=5, max_steps=50)
    assert one.best_f == two.best_f and np.array_equal(one.mean, two.mean)
    assert one.best_f != three.best_f


def test_the_default_parameters_are_the_tutorials():
    es = CMAES(np.zeros(10), 1.0)
    assert (es.population, es.mu) == (10, 5)  # 4 + floor(3 ln 10), lambda / 2
    assert es.weights.sum() == pytest.approx(1.0) and np.all(np.diff(es.weights) < 0)
    assert es.mu_eff == pytest.approx(1 / np.sum(es.weights**2))
    assert es.chi_n == pytest.approx(np.sqrt(10) * (1 - 1 / 40 + 1 / 2100))


def test_failed_candidates_rank_last():
    es = CMAES([0.0, 0.0], 1.0, seed=0)
    x = es.ask()
    losses = np.full(es.population, np.nan)
    losses[3] = 1.0
    es.tell(x, losses)
    assert np.array_equal(es.best_x, x[3]) and es.best_f == 1.0
    assert np.all(np.isfinite(es.mean)) and np.isfinite(es.sigma)


def test_tell_refuses_other_shapes():
    es = CMAES([0.0], 1.0, seed=0)
    with pytest.raises(ValueError, match="one loss for each"):
        es.tell(es.ask(), [1.0])
