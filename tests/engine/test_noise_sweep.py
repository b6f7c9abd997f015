"""The noise intensity as an exploration axis and a free parameter: each member equals the single
run with its intensity (common noise: the same draws, scaled)."""

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.optimize import with_values
from brainspec.schema import Exploration, ExplorationAxis, Noise


def _experiment(intensity):
    d = Dynamics(
        state_variables={"x": {"equation": "-x", "initial_value": 0.0},
                         "y": {"equation": "-2*y + x", "initial_value": 0.0}},
    )  # fmt: skip
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 2.0
    exp.integration.noise = Noise(intensity=intensity, seed=4)
    return exp


@pytest.mark.parametrize("backend", ["numpy", "llvm"])
@pytest.mark.parametrize(
    "intensity, name, values",
    [
        (0.1, "noise.intensity", [0.05, 0.3]),
        ({"x": 0.1, "y": 0.2}, "noise.intensity.y", [0.05, 1.0]),
    ],
)
def test_each_member_is_the_single_run_with_its_intensity(backend, intensity, name, values):
    exp = _experiment(intensity)
    exp.explorations["s"] = Exploration(
        space=ExplorationAxis(parameter=name, explored_values=values), keep="trace"
    )
    swept = exp.run(backend).explorations["s"].data
    for i, value in enumerate(values):
        single = with_values(exp, {name: value}).run(backend).integration.data
        got = swept.isel({swept.dims[0]: i}).transpose(*single.dims)
        np.testing.assert_allclose(got.values, single.values, rtol=1e-12, atol=1e-15)
    assert not np.allclose(swept.isel({swept.dims[0]: 0}), swept.isel({swept.dims[0]: 1}))


def test_a_silent_variable_cannot_be_swept():
    exp = _experiment({"x": 0.1, "y": 0.0})
    exp.explorations["s"] = Exploration(
        space=ExplorationAxis(parameter="noise.intensity.y", explored_values=[0.1])
    )
    with pytest.raises(SpecError, match="intensity of y is 0"):
        exp.run("numpy")
