"""Sweeps with adaptive methods: every member solved as its own system (scipy and diffrax)."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis

K_VALUES = [0.5, 1.0, 4.0]


def oscillator(method: str) -> SimulationExperiment:
    """x'' = -k x from x = 1, v = 0: x(t) = cos(sqrt(k) t)."""
    d = Dynamics(
        state_variables={
            "x": {"equation": "v", "initial_value": 1.0},
            "v": {"equation": "-k*x"},
        },
        parameters={"k": {"value": 1.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.method = method
    exp.integration.step_size, exp.integration.duration = 0.1, 10.0
    exp.integration.rel_tol, exp.integration.abs_tol = 1e-10, 1e-12
    return exp


@pytest.mark.parametrize(("method", "backend"), [("dopri5", "numpy"), ("lsoda", "numpy"),
                                                 ("tsit5", "jax")])  # fmt: skip
def test_adaptive_sweep_members_equal_their_own_runs(method, backend):
    exp = oscillator(method)
    exp.explorations["k"] = Exploration(
        space=ExplorationAxis(parameter="k", explored_values=K_VALUES)
    )
    sweep = exp.run(backend).explorations["k"].data
    assert sweep.dims == ("k", "time", "variable")
    times = sweep.coords["time"].values
    for k in K_VALUES:
        single = oscillator(method)
        single.dynamics.parameters["k"].value = k
        alone = single.run(backend).integration.data
        # its own system: the same steps as a run of that member alone
        np.testing.assert_allclose(sweep.sel(k=k).values, alone.values, rtol=1e-12, atol=1e-13)
        exact = np.cos(np.sqrt(k) * times)
        np.testing.assert_allclose(sweep.sel(k=k, variable="x").values, exact, atol=1e-6)


def test_adaptive_sweep_reductions_and_a_failing_member():
    """x' = a x**2 from 1 blows up at t = 1/a: a = 0.5 fails inside 4 ms, a = 0.1 does not."""
    d = Dynamics(
        state_variables={"x": {"equation": "a*x**2", "initial_value": 1.0}},
        parameters={"a": {"value": 0.1}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.method = "dopri5"
    exp.integration.step_size, exp.integration.duration = 0.5, 4.0
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=[0.1, 0.5, 0.2]), keep=["final"]
    )
    result = exp.run("numpy").explorations["a"]
    final = result.data.sel(reduction="final", variable="x")
    np.testing.assert_allclose(final.sel(a=0.1), 1 / (1 - 0.1 * 4.0), rtol=1e-5)
    np.testing.assert_allclose(final.sel(a=0.2), 1 / (1 - 0.2 * 4.0), rtol=1e-5)
    assert np.isnan(final.sel(a=0.5))
    [failure] = result.failures
    assert failure["member"] == 1
    assert "dopri5 (scipy) failed" in failure["reason"]
