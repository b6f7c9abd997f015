"""FIC as a tuner: every member of an exploration or a fit's generation tuned at its values."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import SimulationExperiment, SpecError
from brainspec.models import load_model
from brainspec.optimize.fic import fic
from brainspec.schema import (
    FIC,
    Exploration,
    ExplorationAxis,
    FreeParameter,
    Observation,
    Optimization,
    Target,
)

TUNING = FIC(duration=1000.0, transient=600.0)


def three_nodes() -> SimulationExperiment:
    exp = SimulationExperiment(
        dynamics=load_model("ReducedWongWangExcInh"),
        network={"number_of_nodes": 3, "weights": [[0, 1, 1], [1, 0, 0], [1, 0, 0]]},
        coupling="Linear",
    )
    exp.integration.step_size, exp.integration.duration = 1.0, 1000.0
    return exp


def test_each_member_of_an_exploration_runs_with_its_own_tuned_weights():
    exp = three_nodes()
    couplings = [0.02, 0.1]  # FIC converges on this small hub network up to about 0.1
    exp.explorations["g"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=couplings),
        keep=["final"], tuners=[TUNING],
    )  # fmt: skip
    swept = exp.run("numba").explorations["g"]
    for i, a in enumerate(couplings):
        single = exp.model_copy(deep=True)
        single.explorations = {}
        single.coupling.parameters["a"].value = a
        tuned = fic(single, TUNING, backend="numba").experiment
        expected = tuned.run("numba").integration.data.isel(time=-1)
        got = swept.data.sel(reduction="final").isel({swept.data.dims[0]: i})
        np.testing.assert_allclose(got.values, expected.values.reshape(got.shape), rtol=1e-9)
    # the members' weights differ: the stronger coupling needs more inhibition at the hub
    batched = fic(exp, TUNING, parameter_values={"coupling.a": np.array(couplings)},
                  backend="numba")  # fmt: skip
    assert batched.converged.all() and batched.values[1, 0] > batched.values[0, 0]


def test_a_fit_with_a_tuner_gives_its_best_experiment_the_tuned_weights():
    exp = three_nodes()
    exp.observations = {"mean": Observation(kind="temporal_average", period=1000.0,
                                            variables=["S_e"])}  # fmt: skip
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.05, lo=0.0, hi=0.1)},
        targets={"mean": Target(observation="mean", data=[[0.2, 0.2, 0.2]], loss="rmse")},
        max_steps=2, population=3, seed=0, tuners=[TUNING],
    )  # fmt: skip
    fit = exp.run("numba").optimizations["g"]
    J = fit.best_experiment.dynamics.parameters["J_i"].value
    untuned = fit.best_experiment.model_copy(deep=True)
    untuned.dynamics.parameters["J_i"].value = 1.0  # the experiment's own start
    expected = fic(untuned, TUNING, backend="numba").values
    assert isinstance(J, list) and len(J) == 3
    np.testing.assert_allclose(J, expected, rtol=1e-9)
    assert fit.best_result is not None  # it ran with them
    assert fit.history["population_loss"].shape == (2, 3)
    assert np.isfinite(fit.loss)


def test_tuners_round_trip_through_yaml():
    exp = three_nodes()
    exp.explorations["g"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=[0.1]), tuners=[TUNING]
    )
    again = SimulationExperiment.from_yaml(exp.render("yaml"))
    assert again.explorations["g"].tuners == [TUNING]
    with pytest.raises(SpecError, match=r"tuners\[0\]\.tolerance"):
        Exploration(space=ExplorationAxis(parameter="coupling.a", explored_values=[0.1]),
                    tuners=[{"tolerance": -1.0}])  # fmt: skip
