"""Cycles from a time integration, and where families of cycles end (issue 15).

The model with a saddle-node on an invariant circle (SNIC): in polar coordinates
``r' = r (1 - r^2)``, ``theta' = m - r sin(theta)``. The unit circle attracts; on it
``theta' = m - sin(theta)``: for ``m > 1`` a cycle of period ``2 pi / sqrt(m^2 - 1)`` (no Hopf
point anywhere: the origin is an unstable focus for every m), for ``m < 1`` a node and a
saddle on the circle, born at the fold ``m = 1`` at ``(0, 1)``, where the period diverges.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.analysis.continuation import run_continuation
from brainspec.analysis.continuation.ends import END_LABELS
from brainspec.schema.continuation import Continuation, TimeIntegration

from ._helpers import experiment, model

SNIC = {"x": "x*(1 - x**2 - y**2) - y*(m - y)", "y": "y*(1 - x**2 - y**2) + x*(m - y)"}


def snic(m: float = 1.5) -> Dynamics:
    d = model("SNIC", SNIC, {"m": m})
    d.state_variables["x"].initial_value = 0.3
    return d


def period_by_integration(f, x0, duration: float, level_index: int, level: float) -> float:
    """The period from the last two upward crossings of ``x[level_index] = level`` (DOP853)."""

    def crossing(t, x):
        return x[level_index] - level

    crossing.direction = 1
    sol = solve_ivp(f, (0, duration), x0, method="DOP853", rtol=1e-12, atol=1e-12, events=crossing)
    times = sol.t_events[0]
    return float(times[-1] - times[-2])


@pytest.fixture(scope="module")
def snic_result():
    spec = {"initial_state": TimeIntegration(duration=100.0), "cycles": True}
    return run_continuation(experiment(snic(), {"m": (0.5, 2.0)}, ds=0.02, ds_max=0.1, **spec), "m")


def test_the_cycle_starts_from_the_integration_without_a_hopf_point(snic_result):
    res = snic_result
    assert res.special("hopf") == []
    [cyc] = res.cycles
    m, T = cyc.m.values, cyc.period.values
    np.testing.assert_allclose(T, 2 * np.pi / np.sqrt(m**2 - 1), rtol=1e-8)
    start = int(np.argmin(np.abs(m - 1.5)))
    assert m[start] == pytest.approx(1.5, abs=1e-12)  # the integrated orbit, corrected

    def f(t, z):
        x, y = z
        r2 = x * x + y * y
        return [x * (1 - r2) - y * (1.5 - y), y * (1 - r2) + x * (1.5 - y)]

    independent = period_by_integration(f, [0.3, 0.0], 200.0, 0, 0.0)
    assert T[start] == pytest.approx(independent, rel=1e-9)
    radius = np.hypot(cyc.orbit.values[..., 0], cyc.orbit.values[..., 1])
    np.testing.assert_allclose(radius, 1.0, atol=1e-5)  # every orbit is the unit circle
    assert set(cyc.stability.values) == {"stable"}


def test_the_family_ends_at_the_snic(snic_result):
    [cyc] = snic_result.cycles
    assert cyc.attrs["end_labels"] == "snic; interval"
    assert END_LABELS["snic"] in cyc.attrs["ends"]
    [fold] = snic_result.special("fold")
    assert fold.parameters["m"] == pytest.approx(1.0, abs=1e-10)
    assert fold.state == pytest.approx({"x": 0.0, "y": 1.0}, abs=1e-8)
    assert cyc.m.values[0] == pytest.approx(1.0, abs=1e-2)  # the period diverges there
    assert cyc.period.values[0] > 20 * cyc.period.values[np.argmin(np.abs(cyc.m.values - 1.5))]
    assert cyc.m.values[-1] == pytest.approx(2.0)
    assert sorted(t.get_text() for t in snic_result.plot("y").axes[0].texts) == ["LP", "SNIC"]


def test_jansen_rit_alpha_cycles_from_an_integration():
    d = Dynamics.from_db("JansenRit")  # mu = 0.22: the alpha rhythm
    spec = {"initial_state": {"method": "time_integration", "duration": 2000.0}, "cycles": True}
    res = run_continuation(experiment(d, {"mu": (0.0, 0.6)}, ds=0.01, ds_max=1.0, **spec), "mu")
    [cyc] = res.cycles  # the family of the Hopf point is this one: not traced again
    assert cyc.attrs["end_labels"] == "snic; hopf"
    [fold] = [sp for sp in res.special("fold") if sp.parameters["mu"] > 0.1]
    [hopf] = res.special("hopf")
    assert cyc.mu.values[0] == pytest.approx(fold.parameters["mu"], abs=1e-3)
    assert cyc.mu.values[-1] == pytest.approx(hopf.parameters["mu"], abs=5e-3)
    assert cyc.period.values[-1] == pytest.approx(1 / hopf.frequency, rel=1e-2)
    start = int(np.argmin(np.abs(cyc.mu.values - 0.22)))
    assert cyc.mu.values[start] == pytest.approx(0.22, abs=1e-12)
    s = SimulationExperiment(dynamics=d)
    from brainspec.analysis.continuation.system import build_system

    system = build_system(s, Continuation(free_parameters={"mu": {"lo": 0, "hi": 1}}))
    x0 = cyc.orbit.values[start, 0]  # from the cycle: the independent run needs no transient
    level = 0.5 * (cyc.y1_max.values[start] + cyc.y1_min.values[start])
    T = period_by_integration(lambda t, x: system.f(x, [0.22]), x0, 1500.0, 1, level)
    assert cyc.period.values[start] == pytest.approx(T, rel=1e-7)
    assert set(cyc.stability.values) == {"stable"}


def test_an_integration_that_settles_on_an_equilibrium_starts_its_branch():
    d = model("SaddleNode", {"x": "r + x**2"}, {"r": -1.0})
    d.state_variables["x"].initial_value = 0.5  # flows to the stable x = -1
    spec = {"initial_state": {"method": "time_integration", "duration": 50.0}, "cycles": True}
    res = run_continuation(experiment(d, {"r": (-2.0, 1.0)}, ds_max=0.2, **spec), "r")
    [br] = res.equilibria
    assert res.cycles == [] and [sp.kind for sp in res.special_points] == ["fold"]
    assert br.r.min() == pytest.approx(-2.0)


def test_a_homoclinic_end():
    # Bogdanov-Takens: x' = y, y' = b1 - x + x^2 - x y; the cycles of the Hopf point at b1 = 0
    # grow until they collide with the saddle (x, y) = ((1 + sqrt(1 - 4 b1)) / 2, 0)
    d = model("BT", {"x": "y", "y": "b1 - x + x**2 - x*y"}, {"b1": 0.1})
    res = run_continuation(
        experiment(d, {"b1": (-0.5, 0.5)}, ds=0.01, ds_max=0.05, cycles=True), "b1"
    )
    [cyc] = res.cycles
    assert cyc.attrs["end_labels"] == "hopf; homoclinic"
    assert END_LABELS["homoclinic"] in cyc.attrs["ends"]
    b1 = cyc.b1.values[-1]
    saddle = np.array([(1 + np.sqrt(1 - 4 * b1)) / 2, 0.0])
    orbit = cyc.orbit.values[-1]
    assert np.min(np.linalg.norm(orbit - saddle, axis=1)) < 2e-2
    assert cyc.period.values[-1] > 20 * cyc.period.values[0]
    assert res.special("fold_of_cycles") == []  # no turning points made of rounding
    texts = [t.get_text() for t in res.plot("x").axes[0].texts]
    assert sorted(texts) == ["H (super)", "HOM", "LP"]


def test_time_integration_errors_name_the_field():
    with pytest.raises(SpecError, match=r"initial_state.*time_integration"):
        Continuation(free_parameters={"m": {"lo": 0, "hi": 1}}, initial_state={"method": "euler"})
    with pytest.raises(SpecError, match="initial_state.*duration"):
        Continuation(
            free_parameters={"m": {"lo": 0, "hi": 1}},
            initial_state={"method": "time_integration", "duration": -1},
        )
    d = Dynamics.from_db("JansenRit")
    spec = {"initial_state": TimeIntegration(duration=60.0), "cycles": True}
    short = experiment(d, {"mu": (0.0, 0.6)}, **spec)
    with pytest.raises(SpecError, match="(?s)settled neither.*integrate longer"):
        run_continuation(short, "mu")


def test_time_integration_round_trips_through_yaml():
    exp = experiment(snic(), {"m": (0.5, 2.0)}, initial_state=TimeIntegration(duration=80.0))
    text = exp.render("yaml")
    assert "method: time_integration" in text and "duration: 80" in text
    back = SimulationExperiment.from_yaml(text)
    assert back.continuations["m"].initial_state == TimeIntegration(duration=80.0)
