"""State variable boundaries (TVB's ``state_variable_boundaries``): clamped on every backend.

Boundaries are kept apart from the domain (the sampling and plotting range): every stage of a
step (the Heun predictor too, as TVB does) and every step is clamped to them, and an infinite side
is simply not clamped (no ``inf`` reaches a compiled kernel).
"""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.registry import available
from brainspec.engine.run import make_plan
from brainspec.lower.kernel import kernel_source
from brainspec.schema import Coupling, Network, Range
from brainspec.schema.experiment import Noise

BACKENDS = [b for b in ("numpy", "numba", "jax", "llvm") if b in available()]

W = np.array(
    [[0.0, 0.4, 0.1, 0.0], [0.2, 0.0, 0.3, 0.1], [0.0, 0.5, 0.0, 0.2], [0.3, 0.0, 0.1, 0.0]]
)
L = np.array(
    [[0.0, 6.0, 9.0, 0.0], [3.0, 0.0, 6.0, 3.0], [0.0, 12.0, 0.0, 6.0], [9.0, 0.0, 3.0, 0.0]]
)


def rww_network(boundaries: bool = True) -> SimulationExperiment:
    """ReducedWongWang on a small delayed network with strong noise on S."""
    d = Dynamics.from_db("ReducedWongWang")
    assert d.state_variables["S"].boundaries == Range(lo=0.0, hi=1.0)
    if not boundaries:
        d.state_variables["S"].boundaries = None
    exp = SimulationExperiment(
        dynamics=d,
        network=Network(weights=W.tolist(), lengths=L.tolist()),
        coupling=Coupling.from_db("Linear", {"a": 0.5}),
    )
    exp.integration.step_size = 0.5
    exp.integration.duration = 200.0
    exp.integration.noise = Noise(intensity=0.05, seed=11)
    return exp


@pytest.mark.parametrize("backend", BACKENDS)
def test_reduced_wong_wang_stays_within_its_boundaries(backend):
    data = rww_network().run(backend).integration.data.sel(variable="S").values
    assert data.min() >= 0.0 and data.max() <= 1.0
    assert (data == 0.0).sum() > 10  # the clamp was needed: many steps sit on the boundary


def test_without_boundaries_the_same_run_leaves_them():
    data = rww_network(boundaries=False).run("numpy").integration.data.sel(variable="S")
    assert float(data.min()) < -0.05


def test_backends_agree_with_boundaries():
    ref = rww_network().run("numpy").integration.data.values
    for backend in BACKENDS[1:]:
        np.testing.assert_allclose(
            rww_network().run(backend).integration.data.values, ref, rtol=0, atol=1e-12
        )


def boxed_oscillator(method: str = "Heun") -> SimulationExperiment:
    """x' = y, y' = -x with x kept below 1 (amplitude 1.5): the predictor leaves the box."""
    d = Dynamics(
        state_variables={
            "x": {"equation": "y", "initial_value": 0.0,
                  "boundaries": {"lo": float("-inf"), "hi": 1.0}},
            "y": {"equation": "-x", "initial_value": 1.5},
        }
    )  # fmt: skip
    exp = SimulationExperiment(dynamics=d)
    exp.integration.method = method
    exp.integration.step_size, exp.integration.duration = 0.1, 20.0
    return exp


def heun_by_hand(n_steps: int, dt: float, clamp_predictor: bool) -> np.ndarray:
    """TVB's HeunDeterministic with boundaries: the predictor and the step are clamped."""
    x, y = 0.0, 1.5
    rows = []
    for _ in range(n_steps):
        x1, y1 = x + dt * y, y + dt * (-x)
        if clamp_predictor:
            x1 = min(x1, 1.0)
        x, y = min(x + dt / 2 * (y + y1), 1.0), y + dt / 2 * (-x - x1)
        rows.append((x, y))
    return np.array(rows)


@pytest.mark.parametrize("backend", BACKENDS)
def test_heun_predictor_is_clamped_as_in_tvb(backend):
    ours = boxed_oscillator().run(backend).integration.data.values
    clamped, free = heun_by_hand(200, 0.1, True), heun_by_hand(200, 0.1, False)
    np.testing.assert_allclose(ours, clamped, rtol=0, atol=1e-12)
    assert np.abs(ours - free).max() > 1e-3  # the predictor's clamp matters here
    assert ours[:, 0].max() == 1.0


def test_kernel_clamps_only_the_finite_side():
    exp = boxed_oscillator()
    source = kernel_source(make_plan(exp).kernel)
    assert "minimum(" in source and "maximum(" not in source and "inf" not in source
    exp.dynamics.state_variables["x"].boundaries = Range(lo=float("-inf"), hi=float("inf"))
    assert make_plan(exp).kernel.clamp == ()  # infinite on both sides: nothing to clamp


@pytest.mark.parametrize("backend", BACKENDS)
def test_one_sided_boundary_runs_on_every_backend(backend):
    d = Dynamics(
        state_variables={
            "r": {"equation": "-0.5", "initial_value": 0.3,
                  "boundaries": {"lo": 0.0, "hi": float("inf")}},
        }
    )  # fmt: skip
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.1, 2.0
    r = exp.run(backend).integration.data.sel(variable="r").values
    np.testing.assert_allclose(r[:5], [0.25, 0.2, 0.15, 0.1, 0.05], atol=1e-12)
    assert r[6:].tolist() == [0.0] * (len(r) - 6)


def test_boundaries_take_precedence_over_a_clamping_domain():
    d = Dynamics(
        state_variables={
            "x": {"equation": "-x", "domain": {"lo": -1.0, "hi": 1.0, "enforce": "clamp"},
                  "boundaries": {"lo": 0.0, "hi": 2.0}},
            "y": {"equation": "-y", "domain": {"lo": -1.0, "hi": 1.0, "enforce": "clamp"}},
        }
    )  # fmt: skip
    assert make_plan(SimulationExperiment(dynamics=d)).kernel.clamp == (
        (0, 0.0, 2.0),
        (1, -1.0, 1.0),
    )


def test_boundaries_round_trip_through_yaml():
    exp = SimulationExperiment(dynamics="KIonEx")
    text = exp.render("yaml")
    assert "boundaries: {lo: -500.0, hi: .inf}" in text or "hi: .inf" in text
    again = SimulationExperiment.from_yaml(text)
    assert again.render("yaml") == text
    assert again.dynamics.state_variables["V"].boundaries == Range(lo=-500.0, hi=float("inf"))


def test_boundaries_are_an_interval_only():
    with pytest.raises(SpecError, match="boundaries: an interval, not samples"):
        Dynamics(
            state_variables={"x": {"equation": "-x", "boundaries": {"lo": 0, "hi": 1, "step": 0.1}}}
        )


def test_markdown_shows_the_boundaries():
    text = Dynamics.from_db("ReducedWongWang").render("markdown")
    assert "Boundaries (clamped)" in text and "| [0, 1] | [0, 1] |" in text
    assert "Boundaries" not in Dynamics.from_db("JansenRit").render("markdown")


TVB_BOUNDARIES = {
    "CoombesByrne": {"r": (0, np.inf)},
    "CoombesByrne2D": {"r": (0, np.inf)},
    "DecoBalancedExcInh": {"S_e": (0, 1), "S_i": (0, 1)},
    "DumontGutkin": {"r_e": (0, np.inf), "r_i": (0, np.inf)},
    "GastSchmidtKnosche_SD": {"r": (0, np.inf)},
    "GastSchmidtKnosche_SF": {"r": (0, np.inf)},
    "KIonEx": {
        "x": (0, np.inf), "V": (-500, np.inf), "n": (0, np.inf), "DKi": (-100, np.inf),
        "Kg": (-100, np.inf),
    },
    "MontbrioPazoRoxin": {"r": (0, np.inf)},
    "ReducedWongWang": {"S": (0, 1)},
    "ReducedWongWangExcInh": {"S_e": (0, 1), "S_i": (0, 1)},
    "ZerlautAdaptationFirstOrder": {"E": (0, np.inf), "I": (0, np.inf)},
    "ZerlautAdaptationSecondOrder": {"E": (0, np.inf), "I": (0, np.inf)},
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(TVB_BOUNDARIES))
def test_database_models_have_tvbs_boundaries(name):
    d = Dynamics.from_db(name)
    found = {
        s: (sv.boundaries.lo, sv.boundaries.hi)
        for s, sv in d.state_variables.items()
        if sv.boundaries is not None
    }
    assert found == TVB_BOUNDARIES[name]
