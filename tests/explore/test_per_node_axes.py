"""Exploration axes with a value per node: each member equals the single run with those values."""

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.errors import SpecError
from brainspec.schema import Exploration, ExplorationAxis, Network


def _experiment():
    d = Dynamics(
        state_variables={"x": {"equation": "-k*x + b", "initial_value": 1.0}},
        parameters={"k": {"value": 1.0}, "b": {"value": 0.0}},
    )
    exp = SimulationExperiment(dynamics=d, network=Network(number_of_nodes=3))
    exp.integration.step_size, exp.integration.duration = 0.01, 1.0
    return exp


K = [[1.0, 2.0, 3.0], [0.5, 0.25, 4.0]]


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_each_member_equals_the_single_run_with_its_node_values(backend):
    exp = _experiment()
    exp.explorations["k"] = Exploration(
        space=[
            ExplorationAxis(parameter="k", explored_values=K),
            ExplorationAxis(parameter="b", explored_values=[0.0, 0.5]),
        ],
        mode="zip",
        keep="trace",
    )
    swept = exp.run(backend).explorations["k"]
    for member, (k, b) in enumerate(zip(K, [0.0, 0.5], strict=True)):
        single = exp.model_copy(deep=True)
        single.explorations = {}
        single.dynamics.parameters["k"].value = k
        single.dynamics.parameters["b"].value = b
        expected = single.run(backend).integration.data.values
        got = swept.data.isel(member=member).transpose(*single.run(backend).integration.data.dims)
        np.testing.assert_array_equal(got.values, expected)


def test_the_yaml_keeps_the_lists_per_node():
    exp = _experiment()
    exp.explorations["k"] = Exploration(
        space=ExplorationAxis(parameter="k", explored_values=K), mode="zip"
    )
    again = SimulationExperiment.from_yaml(exp.render("yaml"))
    assert again.explorations["k"].axes[0].explored_values == K


def test_per_node_values_need_a_zip_and_the_node_count():
    exp = _experiment()
    exp.explorations["k"] = Exploration(space=ExplorationAxis(parameter="k", explored_values=K))
    with pytest.raises(SpecError, match="product cannot grid"):
        exp.run("numpy")
    exp.explorations["k"] = Exploration(
        space=ExplorationAxis(parameter="k", explored_values=[[1.0, 2.0]]), mode="zip"
    )
    with pytest.raises(SpecError, match="2 values per member but the network has 3 nodes"):
        exp.run("numpy")
    with pytest.raises(SpecError, match="different lengths"):
        ExplorationAxis(parameter="k", explored_values=[[1.0, 2.0], [1.0]])
