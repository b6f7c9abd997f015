"""Every branch from the start: a continuation starts from every equilibrium at the start of
its interval (and at the model's value), and a start on a branch already traced is skipped,
so branches that meet at a fold are one curve, drawn once (issue 15)."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics
from brainspec.analysis.continuation import run_continuation
from brainspec.analysis.fixedpoints import fixed_points

from ._helpers import experiment, model
from .test_jansen_rit import closed_form

STABLE = ("stable node", "stable focus")


@pytest.fixture(scope="module")
def jansen_rit():
    d = Dynamics.from_db("JansenRit")
    d.parameters["mu"].value = 0.0  # the equilibria at the interval's start only (one search)
    return d, run_continuation(experiment(d, {"mu": (0.0, 0.6)}, ds=0.01, ds_max=0.5), "mu")


def test_jansen_rit_has_the_fold_of_the_lower_branch_and_the_hopf_point(jansen_rit):
    _, res = jansen_rit
    [fold] = res.special("fold")
    [hopf] = res.special("hopf")
    assert fold.parameters["mu"] == pytest.approx(0.111789, abs=1e-5)
    assert hopf.parameters["mu"] == pytest.approx(0.516065, abs=1e-5)
    assert hopf.criticality == "supercritical" and hopf.lyapunov < 0
    assert fold.branch != hopf.branch  # the S is cut at mu = 0: two pieces


def test_jansen_rit_branches_start_at_every_equilibrium_at_mu_zero(jansen_rit):
    d, res = jansen_rit
    lower, upper = res.equilibria  # the fold's branch first: it starts at the lowest state
    at_zero = sorted(fp.state["y0"] for fp in fixed_points(d, fixed={"mu": 0.0}))
    assert len(at_zero) == 3  # lower (stable), middle and upper (saddles)
    # the lower and middle equilibria at mu = 0 are the two ends of one branch through the fold
    assert lower.mu.values[[0, -1]] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert sorted(lower.y0.values[[0, -1]]) == pytest.approx(at_zero[:2], rel=1e-9)
    assert lower.mu.values.max() == pytest.approx(0.111789, abs=1e-5)
    assert list(lower.label.values).count("fold") == 1
    # the upper one starts the branch that runs to the end of the interval through the Hopf point
    assert upper.mu.values[0] == pytest.approx(0.0, abs=1e-12)
    assert upper.y0.values[0] == pytest.approx(at_zero[2], rel=1e-9)
    assert upper.mu.values[-1] == pytest.approx(0.6)
    assert list(upper.label.values).count("hopf") == 1
    # both on the closed-form equilibrium curve; the stable lower half, unstable middle
    mu_of, _ = closed_form(d)
    for br in (lower, upper):
        np.testing.assert_allclose(mu_of(br.y0.values), br.mu.values, rtol=1e-9, atol=1e-12)
    stable = np.isin(lower.stability.values, STABLE)
    assert stable[lower.y0.values < 0.0196].all() and not stable[lower.y0.values > 0.021].any()


def test_jansen_rit_no_curve_is_drawn_twice(jansen_rit):
    _, res = jansen_rit
    lower, upper = res.equilibria
    # no point of one branch lies on the other (they are apart in y0 wherever mu overlaps)
    for mu, y0 in zip(upper.mu.values, upper.y0.values, strict=True):
        if mu <= lower.mu.values.max():
            assert np.min(np.abs(lower.y0.values - y0)) > 1e-3
    # and each branch passes each parameter value at most as often as the S has sheets there
    for br, sheets in ((lower, 2), (upper, 1)):
        crossings = np.sum(np.diff(np.sign(br.mu.values - 0.05)) != 0)
        assert crossings == sheets


def test_an_explicit_initial_state_follows_one_branch_as_before():
    d = Dynamics.from_db("JansenRit")
    exp = experiment(d, {"mu": (0.0, 0.6)}, ds=0.01, ds_max=0.5, initial_state="newton")
    res = run_continuation(exp, "mu")
    [br] = res.equilibria  # from the model's mu = 0.22: the upper branch only
    assert res.special("fold") == [] and len(res.special("hopf")) == 1
    assert br.mu.values[[0, -1]].tolist() == pytest.approx([0.0, 0.6])


def test_a_branch_met_only_at_the_models_value_is_found_too():
    # x = 3 for every r, and x = ±sqrt(r) for r > 0: at the interval's start (r = -1) only
    # x = 3 exists; the parabola's two halves are found at the model's value r = 0.5, and
    # meet at the fold at r = 0 (one branch, not two)
    d = model("Two", {"x": "(x**2 - r)*(x - 3)"}, {"r": 0.5})
    d.state_variables["x"].domain = {"lo": -5, "hi": 5}
    res = run_continuation(experiment(d, {"r": (-1.0, 1.0)}, ds=0.05, ds_max=0.1), "r")
    line, parabola = sorted(res.equilibria, key=lambda b: float(b.x.max()), reverse=True)
    np.testing.assert_allclose(line.x.values, 3.0, rtol=1e-12)
    np.testing.assert_allclose(parabola.x.values**2, parabola.r.values, atol=1e-10)
    assert [parabola.x.values.min(), parabola.x.values.max()] == pytest.approx([-1.0, 1.0])
    [fold] = res.special("fold")
    assert abs(fold.parameters["r"]) < 1e-10 and fold.branch == parabola.attrs["branch"]
