"""Fitting models to data: the free parameters of an experiment tuned so that its observations
match targets (empirical FC, a spectrum, any observation), by a gradient-free search whose
every generation runs as one exploration (CMA-ES, TPE), or by gradients through the whole
simulation on jax (Adam).

:func:`run_optimization` runs an experiment's :class:`~brainspec.schema.Optimization` (what
``experiment.run()`` does for each of them, in :func:`run_order`); :func:`search` is its
gradient-free half (:mod:`brainspec.optimize.generations`), :class:`SearchSpace` the free
parameters as one search vector; :class:`CMAES` and :func:`minimize` are the CMA-ES it uses
(:mod:`brainspec.optimize.cma`), usable on their own; :func:`loss` is the loss of one
observation against its data. :func:`value_and_grad` is an optimisation's loss and gradient
through the whole simulation on jax (for one's own optimiser), :func:`run_adam` its Adam fit
(:mod:`brainspec.optimize.gradient`). :func:`fic` is feedback inhibition control (each region's
inhibitory weight tuned to hold its excitatory rate at a target, :mod:`brainspec.optimize.fic`),
:func:`fic_values` the same for a batch of members.

Examples
--------
>>> es = minimize(lambda x: float((x ** 2).sum()), [1.0, -1.0], sigma=0.5, seed=0)
>>> es.best_f < 1e-20
True
"""

from brainspec.optimize.cma import CMAES, minimize
from brainspec.optimize.evaluate import held_out
from brainspec.optimize.fic import FICResult, fic, fic_values
from brainspec.optimize.fit import loss, run_optimization, run_order, target_data, with_values
from brainspec.optimize.generations import search
from brainspec.optimize.gradient import run_adam, value_and_grad
from brainspec.optimize.search import SearchSpace

__all__ = [
    "CMAES", "FICResult", "SearchSpace", "fic", "fic_values",
    "held_out", "loss", "minimize", "run_adam", "run_optimization", "run_order", "search",
    "target_data", "value_and_grad", "with_values",
]  # fmt: skip
