"""Analysis, continuation and runs evaluate one vector field, the same way.

Models with ``where``, ``mod``, ``heaviside``, ``min``/``max``, ``abs`` and ``sign``: the
phase-plane analysis' field and the continuation's field equal the numpy kernel's ``dfun`` at any
state, on the switching surfaces too (``heaviside(0)``, ``mod`` of a negative number, a
``where`` at its threshold: a different convention would be off by order one; the analysis holds
parameters as exact rationals, so they agree to rounding, not bit for bit), their Jacobians match central differences away from the switching
surfaces, and a stable equilibrium found by ``fixed_points`` is where a long run settles.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from brainspec import Dynamics, SimulationExperiment
from brainspec.analysis._system import setting
from brainspec.backends.numpy import compile_kernel
from brainspec.engine.run import make_plan

PIECEWISE = {
    "where": "-x + where(x > a, 0.5*y, -0.25) + 0.1*y",
    "mod": "-x + 0.3*mod(y + 2, 1.5) - 0.2",
    "heaviside": "-x + heaviside(y - a, 0.5) + 0.05*x*y",
    "minmax": "-x + min(y, a) + 0.5*max(x - 1, 0)",
    "abs-sign": "-abs(x)*x + 0.2*sign(y) - 0.1*x",
}


def model(kind: str) -> Dynamics:
    return Dynamics(
        name=f"Piecewise-{kind}",
        state_variables={
            "x": {"equation": PIECEWISE[kind], "initial_value": 0.3, "domain": {"lo": -3, "hi": 3}},
            "y": {"equation": "x - b*y", "initial_value": -0.2, "domain": {"lo": -3, "hi": 3}},
        },
        parameters={"a": {"value": 0.25}, "b": {"value": 1.5}},
    )


def kernel_field(d: Dynamics, z: np.ndarray) -> np.ndarray:
    """The numpy kernel's ``dfun`` (what every run integrates) at states ``z`` (2, n)."""
    exp = SimulationExperiment(dynamics=d)
    plan = make_plan(exp)
    dfun = compile_kernel(plan.kernel)["dfun"]
    params = [np.full(z.shape[1], p) for p in plan.params[:, 0, 0]]
    return np.array(dfun(*z, *params, 0.0))


#: states on the switching surfaces of the models (x = a, y = a, y = 0, y + 2 = 1.5 k, x = 1)
SWITCHES = [0.25, 0.0, -0.5, 1.0, -2.0, 1.5, -3.0]
coordinate = st.floats(-3, 3) | st.sampled_from(SWITCHES)
points = st.lists(st.tuples(coordinate, coordinate), min_size=1, max_size=20).map(
    lambda pts: np.array(pts).T
)


@pytest.mark.parametrize("kind", PIECEWISE)
@settings(max_examples=20, deadline=None)
@given(z=points)
def test_the_analysis_field_is_the_kernel_field(kind, z):
    d = model(kind)
    analysis = setting(d, ("x", "y")).residual(z)
    np.testing.assert_allclose(analysis, kernel_field(d, z), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("kind", PIECEWISE)
def test_the_continuation_field_is_the_kernel_field(kind):
    from brainspec.analysis.continuation.system import build_system
    from brainspec.schema import Continuation, Range

    d = model(kind)
    exp = SimulationExperiment(dynamics=d)
    exp.continuations["b"] = Continuation(free_parameters={"b": Range(lo=1.0, hi=2.0)})
    system = build_system(exp, exp.continuations["b"])
    z = np.concatenate(
        [np.random.default_rng(3).uniform(-3, 3, (2, 50)), np.array([SWITCHES, SWITCHES[::-1]])],
        axis=1,
    )
    field = np.stack([system.f(z[:, i], [1.5]) for i in range(z.shape[1])], axis=1)
    np.testing.assert_allclose(field, kernel_field(d, z), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("kind", PIECEWISE)
def test_jacobians_match_differences_away_from_switches(kind):
    d = model(kind)
    s = setting(d, ("x", "y"))
    rng = np.random.default_rng(7)
    z = rng.uniform(-2.5, 2.5, (2, 40))
    h = 1e-6
    exact = s.jacobian(z)
    for j in range(2):
        step = np.zeros((2, 1))
        step[j] = h
        numeric = (s.residual(z + step) - s.residual(z - step)) / (2 * h)
        smooth = np.abs(numeric) < 1e3  # a difference across a switch is of order 1/h
        np.testing.assert_allclose(exact[:, j][smooth], numeric[smooth], atol=1e-6)


@pytest.mark.parametrize("kind", PIECEWISE)
def test_a_stable_equilibrium_is_where_a_run_settles(kind):
    d = model(kind)
    stable = [p for p in d.fixed_points() if p.stability.startswith("stable")]
    assert stable, "each of these models has a stable equilibrium"
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 60.0
    final = exp.run("numpy").integration.data.values[-1]
    nearest = min(stable, key=lambda p: np.hypot(p.state["x"] - final[0], p.state["y"] - final[1]))
    np.testing.assert_allclose(final, [nearest.state["x"], nearest.state["y"]], atol=1e-6)


@pytest.mark.parametrize(
    ("equation", "smooth"),
    [
        ("-abs(x)", False),  # x = 0: the kink of abs
        ("where(x > 0, -x, -2*x)", False),  # x = 0: where the two branches meet
        ("-x + heaviside(x - 2, 0.5)", True),  # x = 0, far from the step at 2
        ("-x + 0.1*min(x - 1, 0)", True),  # x = -1/11, away from x = 1
        ("-max(x, 0) - 2*min(x, 0)", False),  # x = 0, where max and min switch
    ],
)
def test_an_equilibrium_on_a_switching_surface_is_flagged(equation, smooth):
    d = Dynamics(state_variables={"x": {"equation": equation, "domain": {"lo": -3, "hi": 3}}})
    (point,) = d.fixed_points()
    assert point.smooth is smooth
    assert ("on a switching surface" in repr(point)) is not smooth
