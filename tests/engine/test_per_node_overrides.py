"""make_plan's per-member, per-node parameter values (what FIC and per-node fits batch)."""

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.engine.run import make_plan
from brainspec.errors import SpecError
from brainspec.schema import Network


def _experiment():
    d = Dynamics(
        state_variables={"x": {"equation": "-k*x", "initial_value": 1.0}},
        parameters={"k": {"value": 1.0}},
    )
    exp = SimulationExperiment(dynamics=d, network=Network(number_of_nodes=3))
    exp.integration.step_size, exp.integration.duration = 0.01, 1.0
    return exp


def test_values_per_member_and_node_reach_each_node():
    k = np.array([[1.0, 2.0, 3.0], [0.5, 0.25, 4.0]])
    plan = make_plan(_experiment(), parameter_values={"k": k})
    assert plan.params.shape == (1, 3, 2)
    np.testing.assert_array_equal(plan.params[0], k.T)


def test_each_member_and_node_decays_at_its_own_rate():
    from brainspec.backends import numpy as numpy_backend

    k = np.array([[1.0, 2.0, 3.0], [0.5, 0.25, 4.0]])
    plan = make_plan(_experiment(), parameter_values={"k": k})
    trace = numpy_backend.simulate(plan)
    heun = 1 - 0.01 * k.T + (0.01 * k.T) ** 2 / 2  # Heun's growth factor per step
    np.testing.assert_allclose(trace[-1, 0], heun**100, rtol=1e-12)


def test_a_wrong_node_count_names_the_parameter_and_the_shape():
    with pytest.raises(SpecError, match=r"'k' has values of shape \(2, 4\).*\(members, 3\)"):
        make_plan(_experiment(), parameter_values={"k": np.ones((2, 4))})
