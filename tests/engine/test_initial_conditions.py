"""Random initial conditions (TVB's default): uniform in each state's domain, by the run's seed."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.registry import available
from brainspec.engine.run import make_plan
from brainspec.schema import Coupling, Exploration, ExplorationAxis, Network
from brainspec.schema.experiment import Integration, Noise

BACKENDS = [b for b in ("numpy", "numba", "jax", "llvm") if b in available()]

W = [[0.0, 0.5, 0.2], [0.3, 0.0, 0.0], [0.0, 1.0, 0.0]]
L = [[0.0, 6.0, 9.0], [3.0, 0.0, 0.0], [0.0, 12.0, 0.0]]  # mm; 3 mm/ms, dt 0.5: up to 8 steps


def two_states(seed=4) -> SimulationExperiment:
    d = Dynamics(
        state_variables={
            "x": {"equation": "-x + c", "domain": {"lo": -2.0, "hi": 3.0},
                  "coupling_variable": True},
            "y": {"equation": "-y", "domain": {"lo": 0.5, "hi": 0.6},
                  "boundaries": {"lo": 0.55, "hi": 1.0}},
        },
        coupling_inputs={"c": {}},
    )  # fmt: skip
    exp = SimulationExperiment(
        dynamics=d, network=Network(weights=W, lengths=L), coupling=Coupling.from_db("Linear")
    )
    exp.integration.step_size, exp.integration.duration = 0.5, 10.0
    exp.integration.initial_conditions = "random"
    exp.integration.seed = seed
    return exp


def test_draws_are_within_the_domain_and_clamped_to_the_boundaries():
    plan = make_plan(two_states())
    x, y = plan.x0[0, :, 0], plan.x0[1, :, 0]
    assert ((-2.0 <= x) & (x <= 3.0)).all() and len(set(x.tolist())) == 3  # per node
    assert ((0.55 <= y) & (y <= 0.6)).all()  # drawn in [0.5, 0.6], clamped to >= 0.55


def test_reproducible_with_a_seed_and_different_with_another():
    a, b, c = (make_plan(two_states(s)).x0 for s in (4, 4, 5))
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_a_delayed_network_draws_its_whole_history():
    plan = make_plan(two_states())
    horizon = plan.network.horizon
    assert horizon == 9 and plan.history.shape == (horizon, 1, 3, 1)
    rows = plan.history[:, 0, :, 0]
    np.testing.assert_array_equal(rows[0], plan.x0[0, :, 0])  # step 0 is the initial state
    assert len({tuple(r) for r in rows.tolist()}) == horizon  # every row its own draw
    assert ((-2.0 <= rows) & (rows <= 3.0)).all()


def test_backends_start_from_the_same_drawn_history():
    ref = two_states().run("numpy")
    for backend in BACKENDS[1:]:
        np.testing.assert_allclose(
            two_states().run(backend).integration.data.values,
            ref.integration.data.values, rtol=0, atol=1e-12,
        )  # fmt: skip
    # the history matters: starting every row from x0 gives another run
    exp = two_states()
    x0 = make_plan(exp).x0[:, :, 0]
    exp.integration.initial_conditions = "initial_value"
    exp.dynamics.state_variables["x"].initial_value = x0[0].tolist()
    exp.dynamics.state_variables["y"].initial_value = x0[1].tolist()
    same_start = exp.run("numpy").integration.data.values
    assert np.abs(same_start - ref.integration.data.values).max() > 1e-3


def test_the_drawn_state_is_in_the_result_and_its_files(tmp_path):
    exp = two_states()
    exp.integration.seed = None  # drawn, recorded, and written back when saved
    result = exp.run("numpy")
    start = result.integration.initial_state
    plan_seed = result.integration.data.attrs["seed"]
    assert plan_seed >= 0 and start.dims == ("variable", "node")
    again = two_states(seed=plan_seed)
    np.testing.assert_array_equal(start.values, make_plan(again).x0[:, :, 0])
    path = tmp_path / "run.nc"
    result.save(path)
    from brainspec import load_result

    back = load_result(path)
    np.testing.assert_array_equal(back.integration.initial_state.values, start.values)
    assert back.experiment.integration.seed == plan_seed
    assert exp.run("numpy").integration.initial_state is not None
    assert (
        SimulationExperiment(dynamics=exp.dynamics).run("numpy").integration.initial_state is None
    )


def test_noise_seed_seeds_the_draws_too():
    exp = two_states(seed=None)
    exp.integration.noise = Noise(intensity=0.1, seed=8)
    other = two_states(seed=8)
    np.testing.assert_array_equal(make_plan(exp).x0, make_plan(other).x0)
    with pytest.raises(SpecError, match=r"(?s)integration.seed \(3\) and .*disagree.*hint"):
        Integration(noise=Noise(intensity=0.1, seed=8), seed=3)


def test_a_state_without_a_domain_is_refused_by_name():
    exp = two_states()
    exp.dynamics.state_variables["y"].domain = None
    with pytest.raises(SpecError, match=r"(?s)state variable 'y' has no domain.*give it a finite"):
        make_plan(exp)


def test_yaml_says_random_only_when_asked():
    exp = two_states()
    text = exp.render("yaml")
    assert "initial_conditions: random" in text and "seed: 4" in text
    assert SimulationExperiment.from_yaml(text).integration.initial_conditions == "random"
    exp.integration.initial_conditions = "initial_value"
    assert "initial_conditions" not in exp.render("yaml")


def single(common: bool):
    d = Dynamics(
        state_variables={"x": {"equation": "-a*x", "domain": {"lo": 0.0, "hi": 1.0}}},
        parameters={"a": {"value": 1.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    exp.integration.initial_conditions = "random"
    exp.integration.seed = 21
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=[0.5, 1.0, 2.0]),
        noise="common" if common else "independent",
    )
    return exp


@pytest.mark.parametrize("common", [False, True])
def test_exploration_members_follow_the_noise_policy(common):
    exp = single(common)
    result = exp.run("numpy")
    trace = result.explorations["a"].data  # (a, time, variable)
    a = trace.coords["a"].values
    first = trace.isel(time=0).sel(variable="x").values
    x0 = first / (1 - 0.1 * a + (0.1 * a) ** 2 / 2)  # one Heun step of x' = -a x
    single_x0 = float(result.integration.initial_state.sel(variable="x"))
    if common:  # every member starts where the single run did
        np.testing.assert_allclose(x0, single_x0, rtol=1e-12)
    else:
        assert len(set(np.round(x0, 12).tolist())) == 3
    assert ((0 <= x0) & (x0 <= 1)).all()
