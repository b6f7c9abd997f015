"""Common random numbers: a member of a noisy sweep equals the single run with its values."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.registry import available
from brainspec.schema import Exploration, ExplorationAxis, Noise

BACKENDS = [b for b in ("numpy", "numba", "llvm", "jax") if b in available()]


def ring_experiment(seed, noise_mode="common"):
    """A noisy linear ring of 4 nodes swept over the coupling strength."""
    d = Dynamics(
        name="NoisyLeak",
        state_variables={"x": {"equation": "-x/tau + c", "coupling_variable": True}},
        parameters={"tau": {"value": 2.0}},
        coupling_inputs={"c": {}},
    )
    exp = SimulationExperiment(
        dynamics=d,
        network={
            "number_of_nodes": 4,
            "weights": [[0, 1, 0, 1], [1, 0, 1, 0], [0, 1, 0, 1], [1, 0, 1, 0]],
        },
        coupling="Linear",
    )
    exp.integration.step_size, exp.integration.duration = 0.05, 20.0
    exp.integration.noise = Noise(intensity=0.3, seed=seed)
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="coupling.a", explored_values=[0.0, 0.2, 0.4]),
        noise=noise_mode,
        chunk_size=2,
    )
    return exp


def single(exp, a, backend):
    one = exp.model_copy(deep=True)
    one.explorations = {}
    one.coupling.parameters["a"].value = a
    return one.run(backend).integration.data


@pytest.mark.parametrize("backend", BACKENDS)
def test_every_member_of_a_noisy_sweep_equals_its_single_run(backend):
    exp = ring_experiment(seed=11)
    sweep = exp.run(backend).explorations["a"].data
    assert sweep.attrs["noise"] == "common" and sweep.attrs["seed"] == 11
    for a in (0.0, 0.2, 0.4):
        member = sweep.sel({"coupling.a": a}).transpose(*single(exp, a, backend).dims)
        np.testing.assert_allclose(member.values, single(exp, a, backend).values, rtol=1e-12)


def test_a_drawn_seed_is_shared_by_the_run_and_its_sweep():
    result = ring_experiment(seed=None).run("numpy")
    seed = result.integration.data.attrs["seed"]
    sweep = result.explorations["a"].data
    assert sweep.attrs["seed"] == seed >= 0
    exp = ring_experiment(seed=seed)
    member = sweep.sel({"coupling.a": 0.2})
    np.testing.assert_allclose(member.values, single(exp, 0.2, "numpy").values, rtol=1e-12)


def test_independent_draws_are_an_explicit_choice():
    exp = ring_experiment(seed=11, noise_mode="independent")
    sweep = exp.run("numpy").explorations["a"].data
    assert sweep.attrs["noise"] == "independent"
    alone = single(exp, 0.2, "numpy")
    member = sweep.sel({"coupling.a": 0.2}).transpose(*alone.dims)
    assert not np.allclose(member.values, alone.values)  # other draws than the single run
    again = exp.run("numpy").explorations["a"].data  # but reproducible from the seed
    np.testing.assert_array_equal(sweep.values, again.values)


def wiener(step_sizes, mode="common"):
    """dx = sigma dW with Euler-Maruyama: x(T) is the Brownian path's value at T."""
    d = Dynamics(name="Wiener", state_variables={"x": {"equation": "0", "initial_value": 0.0}})
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 2.0
    exp.integration.method = "euler"
    exp.integration.noise = Noise(intensity=1.0, seed=4)
    exp.explorations["dt"] = Exploration(
        space=ExplorationAxis(integration="step_size", explored_values=step_sizes),
        keep=["final"],
        noise=mode,
    )
    return exp


def test_a_step_size_sweep_follows_one_brownian_path():
    exp = wiener([0.01, 0.02, 0.05, 0.1])
    result = exp.run("numpy")
    final = result.explorations["dt"].data.sel(reduction="final").values.ravel()
    np.testing.assert_allclose(final, final[0], rtol=1e-12)  # the same W(T) at every step
    assert final[0] == pytest.approx(float(result.integration.data.values[-1].ravel()[0]))
    independent = wiener([0.01, 0.02, 0.05, 0.1], mode="independent").run("numpy")
    other = independent.explorations["dt"].data.sel(reduction="final").values.ravel()
    assert np.ptp(other) > 0.01


def test_a_step_size_that_is_no_multiple_of_the_finest_is_refused():
    with pytest.raises(SpecError, match="whole multiple of the smallest") as err:
        wiener([0.02, 0.05]).run("numpy")
    assert "noise='independent'" in str(err.value)
    wiener([0.02, 0.05], mode="independent").run("numpy")


def test_replicates_repeat_every_member_with_other_noise():
    exp = ring_experiment(seed=11)
    exp.explorations["a"].replicates = 3
    sweep = exp.run("numpy").explorations["a"].data
    assert sweep.dims[:2] == ("coupling.a", "replicate") and sweep.sizes["replicate"] == 3
    for a in (0.0, 0.4):  # replicate 0 is the single run's noise
        member = sweep.sel({"coupling.a": a, "replicate": 0}).transpose(
            *single(exp, a, "numpy").dims
        )
        np.testing.assert_allclose(member.values, single(exp, a, "numpy").values, rtol=1e-12)
    final = sweep.isel(time=-1)
    assert not np.allclose(final.sel(replicate=1), final.sel(replicate=2))
    assert float(final.std("replicate").mean()) > 0.01  # a spread across noise realisations
    chunked = ring_experiment(seed=11)
    chunked.explorations["a"].replicates, chunked.explorations["a"].chunk_size = 3, 4
    np.testing.assert_array_equal(chunked.run("numpy").explorations["a"].data.values, sweep.values)


def test_a_zip_exploration_with_replicates_keeps_its_axes_along_member():
    exp = ring_experiment(seed=2)
    exp.explorations["a"] = Exploration(
        space=[ExplorationAxis(parameter="coupling.a", explored_values=[0.0, 0.2]),
               ExplorationAxis(parameter="tau", explored_values=[1.0, 3.0])],
        mode="zip", replicates=2,
    )  # fmt: skip
    sweep = exp.run("numpy").explorations["a"].data
    assert sweep.dims[:2] == ("member", "replicate")
    assert sweep["tau"].dims == ("member",) and sweep["tau"].values.tolist() == [1.0, 3.0]
