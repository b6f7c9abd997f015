"""Jansen-Rit from the database, continued in mu over [-0.1, 0.6], against an independent
computation of its equilibrium curve.

At an equilibrium y3 = y4 = y5 = 0 and, from the model's equations,

    y0 = (A/a) sigm(y1 - y2),  y1 = (A/a)(mu + a_2 J sigm(a_1 J y0)),
    y2 = (B/b) a_4 J sigm(a_3 J y0),

so for every y0 in (0, 2 nu_max A / a) the equilibrium and its mu follow explicitly (sigm
inverted). The test sweeps y0, finds the folds where d mu / d y0 = 0 (a complex-step
derivative) and the Hopf points where a complex pair of the Jacobian's eigenvalues (the model's
exact Jacobian, lambdified here) crosses the imaginary axis, each refined by Brent's method.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy
from scipy import optimize

from brainspec import Dynamics
from brainspec.analysis.continuation import run_continuation

from ._helpers import experiment

INTERVAL = (-0.1, 0.6)


def closed_form(d: Dynamics):
    """``(mu(y0), state(y0))`` from the equilibrium conditions (works for complex y0)."""
    P = {k: v.value for k, v in d.parameters.items()}
    A, B, J, a, b = P["A"], P["B"], P["J"], P["a"], P["b"]
    nu, r, v0 = P["nu_max"], P["r"], P["v0"]

    def sigm(v):
        return 2 * nu / (1 + np.exp(r * (v0 - v)))

    def state(y0):
        v = v0 - np.log(2 * nu / (a * y0 / A) - 1) / r  # sigm(v) = a y0 / A
        y2 = (B / b) * P["a_4"] * J * sigm(P["a_3"] * J * y0)
        y1 = v + y2
        mu = a * y1 / A - P["a_2"] * J * sigm(P["a_1"] * J * y0)
        return mu, (y0, y1, y2, 0 * y0, 0 * y0, 0 * y0)

    return (lambda y0: state(y0)[0]), (lambda y0: state(y0)[1])


def jacobian_function(d: Dynamics):
    """The model's exact Jacobian as a function of (state, mu), every other parameter held."""
    values = {sympy.Symbol(k): v.value for k, v in d.parameters.items() if k != "mu"}
    values.update({sympy.Symbol(c): 0 for c in d.coupling_inputs})
    states = [sympy.Symbol(s) for s in d.state_variables]
    matrix = d.jacobian().xreplace(values)
    return sympy.lambdify([*states, sympy.Symbol("mu")], matrix, "numpy")


@pytest.fixture(scope="module")
def independent():
    """``(folds, hopfs)``: ``[(mu, y0)]`` of the folds and ``[(mu, y0, frequency)]`` of the
    Hopf points in the interval, computed without the continuation."""
    d = Dynamics.from_db("JansenRit")
    mu_of, state_of = closed_form(d)
    jac = jacobian_function(d)
    top = 2 * d.parameters["nu_max"].value * d.parameters["A"].value / d.parameters["a"].value
    y0 = np.linspace(1e-7, top * (1 - 1e-9), 40001)

    def slope(y):  # complex-step derivative of mu(y0)
        h = 1e-30
        return float(np.imag(mu_of(y + 1j * h)) / h)

    grid = np.array([slope(y) for y in y0])
    folds = []
    for i in np.flatnonzero(np.sign(grid[1:]) != np.sign(grid[:-1])):
        y = optimize.brentq(slope, y0[i], y0[i + 1], xtol=1e-15, rtol=1e-14)
        folds.append((float(mu_of(y)), y))

    def critical(y):  # (real part, imaginary part) of the complex pair nearest the axis
        lam = np.linalg.eigvals(np.array(jac(*state_of(y), mu_of(y)), dtype=float))
        pair = lam[lam.imag > 1e-9]
        if not pair.size:
            return np.nan, np.nan
        k = np.argmin(np.abs(pair.real))
        return pair[k].real, pair[k].imag

    coarse = y0[::20]
    re = np.array([critical(y)[0] for y in coarse])
    hopfs = []
    for i in np.flatnonzero(np.sign(re[1:]) != np.sign(re[:-1])):
        if not (np.isfinite(re[i]) and np.isfinite(re[i + 1])):
            continue
        if max(abs(re[i]), abs(re[i + 1])) > 1e-2:  # a pair appearing, not crossing
            continue
        y = optimize.brentq(lambda v: critical(v)[0], coarse[i], coarse[i + 1], xtol=1e-15)
        hopfs.append((float(mu_of(y)), y, critical(y)[1] / (2 * np.pi)))
    inside = INTERVAL[0] <= np.array([f[0] for f in folds]).min()
    assert inside
    hopfs = [h for h in hopfs if INTERVAL[0] <= h[0] <= INTERVAL[1]]
    return folds, hopfs


@pytest.fixture(scope="module")
def continued():
    d = Dynamics.from_db("JansenRit")
    return run_continuation(experiment(d, {"mu": INTERVAL}, ds=0.01, ds_max=0.5), "mu")


def test_independent_computation_finds_the_s_shape(independent):
    folds, hopfs = independent
    assert len(folds) == 2 and len(hopfs) == 1
    assert sorted(f[0] for f in folds) == pytest.approx([-0.013817, 0.111789], abs=1e-6)
    assert hopfs[0][0] == pytest.approx(0.516065, abs=1e-6)


def test_folds_match_the_independent_computation(continued, independent):
    folds, _ = independent
    found = sorted((sp.parameters["mu"], sp.state["y0"]) for sp in continued.special("fold"))
    assert len(found) == len(folds) == 2
    for (mu, y0), (mu_ref, y0_ref) in zip(found, sorted(folds), strict=True):
        assert mu == pytest.approx(mu_ref, rel=1e-5)
        assert y0 == pytest.approx(y0_ref, rel=1e-5)
        assert mu == pytest.approx(mu_ref, rel=1e-9)  # in fact to the solver's tolerance


def test_hopf_matches_the_independent_computation(continued, independent):
    _, hopfs = independent
    [hopf] = continued.special("hopf")
    [(mu_ref, y0_ref, f_ref)] = hopfs
    assert hopf.parameters["mu"] == pytest.approx(mu_ref, rel=1e-5)
    assert hopf.parameters["mu"] == pytest.approx(mu_ref, rel=1e-9)
    assert hopf.state["y0"] == pytest.approx(y0_ref, rel=1e-9)
    assert hopf.frequency == pytest.approx(f_ref, rel=1e-9)
    assert 0.009 < hopf.frequency < 0.013  # per ms: the alpha band (about 11 Hz)


def test_branch_lies_on_the_closed_form_curve(continued):
    mu_of, _ = closed_form(Dynamics.from_db("JansenRit"))
    [br] = continued.equilibria
    np.testing.assert_allclose(mu_of(br.y0.values), br.mu.values, rtol=1e-9, atol=1e-12)
    assert br.mu.values[[0, -1]].tolist() == pytest.approx([-0.1, 0.6])
    stable = np.isin(br.stability.values, ("stable node", "stable focus"))
    lower = br.y0.values < 0.0196  # below the fold at mu = 0.1118
    upper = br.y0.values > 0.1315  # beyond the Hopf point
    assert stable[lower].all() and stable[upper].all()
    assert not stable[~lower & ~upper & (br.label.values == "")].any()


def test_cycles_from_the_hopf_point(tmp_path):
    d = Dynamics.from_db("JansenRit")
    exp = experiment(d, {"mu": INTERVAL}, ds=0.01, ds_max=1.0, cycles=True)
    res = run_continuation(exp, "mu")
    [hopf] = res.special("hopf")
    [cyc] = res.cycles
    assert cyc.period.values[0] == pytest.approx(1 / hopf.frequency, rel=1e-12)
    assert cyc.period.values[1] == pytest.approx(1 / hopf.frequency, rel=1e-3)
    # the alpha cycles are stable down to the saddle-node on the invariant circle at the
    # lower fold, where their period grows without bound
    assert set(cyc.stability.values[1:]) == {"stable"}
    assert "period grew" in cyc.attrs["ends"]
    assert cyc.attrs["end_labels"] == "hopf; snic"  # a saddle-node on an invariant circle
    [low_fold] = [sp for sp in res.special("fold") if sp.parameters["mu"] > 0]
    assert cyc.mu.values[-1] == pytest.approx(low_fold.parameters["mu"], abs=1e-3)
    assert np.all(cyc.y0_max.values >= cyc.y0_min.values)
    np.testing.assert_allclose(cyc.multipliers.values[1:40, 0], 1.0, atol=1e-4)
    fig = res.plot("y0")
    path = tmp_path / "jr.png"
    fig.savefig(path)
    assert path.stat().st_size > 10_000
    styles = {ln.get_linestyle() for ln in fig.axes[0].get_lines()}
    assert {"-", "--"} <= styles
    assert sorted(t.get_text() for t in fig.axes[0].texts) == ["H (super)", "LP", "LP", "SNIC"]
