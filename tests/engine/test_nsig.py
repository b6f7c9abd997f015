"""TVB's nsig: Noise(nsig=D) is g = sqrt(2 D), so a TVB script's noise carries over as it is."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.schema import Noise


def test_nsig_sets_the_intensity_and_both_survive_yaml():
    noise = Noise(nsig={"y4": 1e-6, "y5": [2e-6, 8e-6]}, seed=1)
    assert noise.intensity == {"y4": 2e-6**0.5, "y5": [4e-6**0.5, 16e-6**0.5]}
    exp = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))
    exp.integration.noise = Noise(nsig=1e-6)
    again = SimulationExperiment.from_yaml(exp.render("yaml")).integration.noise
    assert again.nsig == 1e-6 and again.intensity == pytest.approx(2e-6**0.5, rel=1e-15)


def test_an_intensity_that_disagrees_with_nsig_is_refused():
    with pytest.raises(SpecError, match=r"intensity 0.1 and nsig 1e-06 disagree") as err:
        Noise(intensity=0.1, nsig=1e-6)
    assert "give one of them" in str(err.value)
    assert Noise(intensity=0.1, nsig=0.005).intensity == 0.1  # consistent: accepted


def test_the_ornstein_uhlenbeck_variance_is_nsig_over_theta():
    """dx = -theta x dt + sqrt(2 D) dW has the stationary variance D / theta."""
    theta, nsig = 0.1, 0.01
    d = Dynamics(state_variables={"x": {"equation": "-theta*x", "initial_value": 0.0}},
                 parameters={"theta": {"value": theta}})  # fmt: skip
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.1, 200_000.0
    exp.integration.transient_time = 100.0
    exp.integration.noise = Noise(nsig=nsig, seed=7)
    x = exp.run("llvm").integration.data.values.ravel()
    assert np.var(x) == pytest.approx(nsig / theta, rel=0.05)
