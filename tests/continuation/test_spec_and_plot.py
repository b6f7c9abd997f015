"""The specification side: YAML round trips, running through the experiment, the starts, the
errors, and the diagrams (result.plot and Dynamics.plot(kind="bifurcation"))."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.analysis.continuation import ContinuationResult, run_continuation
from brainspec.schema import Continuation, Range, Stimulus

from ._helpers import experiment, model

HOPF = {"x": "mu*x - y - x*(x**2 + y**2)", "y": "x + mu*y - y*(x**2 + y**2)"}


def saddle_node(**fields):
    return model("SaddleNode", {"x": "r + x**2"}, {"r": -1.0}, **fields)


def test_yaml_round_trip_and_the_same_result():
    d = model("Hopf", HOPF, {"mu": -0.5})
    spec = Continuation(
        free_parameters={"mu": Range(lo=-1, hi=0.3)},
        ds=0.02,
        ds_min=1e-5,
        ds_max=0.1,
        max_steps=500,
        initial_state={"x": 0.1, "y": 0.0},
        cycles=True,
    )
    exp = SimulationExperiment(dynamics=d, continuations={"hopf": spec})
    text = exp.render("yaml")
    assert "continuations:" in text and "free_parameters:" in text
    back = SimulationExperiment.from_yaml(text)
    assert back.continuations["hopf"].to_data() == exp.continuations["hopf"].to_data()
    assert back.continuations["hopf"] == spec and back.continuations["hopf"].name == "hopf"
    assert back.render("yaml") == text  # the equations print canonically: a fixed point
    a, b = run_continuation(exp, "hopf"), run_continuation(back, "hopf")
    assert [sp.kind for sp in a.special_points] == [sp.kind for sp in b.special_points] == ["hopf"]
    assert a.special_points[0].parameters == b.special_points[0].parameters
    np.testing.assert_array_equal(a.cycles[0].period.values, b.cycles[0].period.values)


def test_run_experiment_stores_the_continuations():
    exp = experiment(saddle_node(), {"r": (-2.0, 1.0)}, ds_max=0.2, initial_state={"x": -1.0})
    exp.integration.step_size, exp.integration.duration = 0.01, 0.1
    exp.dynamics.state_variables["x"].initial_value = -1.0
    result = exp.run("numpy")
    res = result.continuations["r"]
    assert isinstance(res, ContinuationResult) and res.name == "r"
    assert [sp.kind for sp in res.special_points] == ["fold"]
    assert "1 equilibrium branch" in repr(res) and "fold: 1" in repr(res)


@pytest.mark.parametrize("start", ["newton", "fixed_points", "integration", {"x": 3.0}])
def test_every_kind_of_start_finds_the_branch(start):
    d = saddle_node()
    d.state_variables["x"].initial_value = -0.8
    d.state_variables["x"].domain = Range(lo=-3, hi=3)
    exp = experiment(d, {"r": (-2.0, 1.0)}, ds_max=0.2, initial_state=start)
    exp.integration.duration = 20.0
    res = run_continuation(exp, "r")
    [br] = res.equilibria  # both equilibria at r = -1 lie on the one branch
    [fold] = res.special_points
    assert abs(fold.parameters["r"]) < 1e-10
    assert br.r.min() == pytest.approx(-2.0)


def test_a_parameter_outside_the_interval_starts_at_its_end():
    exp = experiment(saddle_node(), {"r": (-3.0, -2.0)}, ds_max=0.2, initial_state={"x": -1.5})
    [br] = run_continuation(exp, "r").equilibria
    assert br.r.max() == pytest.approx(-2.0) and br.r.min() == pytest.approx(-3.0)
    assert br.x.values.max() < 0  # only the stable half: the fold is outside


def test_max_steps_ends_a_branch():
    exp = experiment(
        saddle_node(),
        {"r": (-2.0, 1.0)},
        ds=0.01,
        ds_max=0.01,
        max_steps=5,
        initial_state={"x": -1.0},
    )
    [br] = run_continuation(exp, "r").equilibria
    assert br.attrs["ends"] == "max_steps reached; max_steps reached"
    assert br.sizes["point"] == 11


def test_errors_name_what_is_wrong():
    exp = experiment(saddle_node(), {"r": (-2.0, 1.0)})
    with pytest.raises(SpecError, match="no continuation 'q'"):
        run_continuation(exp, "q")
    bad = experiment(saddle_node(), {"rr": (-2.0, 1.0)})
    with pytest.raises(SpecError, match="'rr' is not a parameter.*did you mean 'r'"):
        run_continuation(bad, "rr")
    forced = model("T", {"x": "r + x**2 + sin(t)"}, {"r": -1.0}, autonomous=False)
    timed = experiment(forced, {"r": (-2, 1)})
    with pytest.raises(SpecError, match="depends on time"):
        run_continuation(timed, "r")
    none = experiment(model("N", {"x": "r + x**2"}, {"r": 1.0}), {"r": (0.5, 2.0)})
    with pytest.raises(SpecError, match="no equilibrium found"):
        run_continuation(none, "r")
    d = Dynamics(
        state_variables={"x": {"equation": "r - x + c"}},
        parameters={"r": {"value": 0.0}},
        coupling_inputs={"c": {}},
    )
    stim = experiment(d, {"r": (-1, 1)})
    stim.stimuli = {"s": Stimulus(expression="sin(t)", target="c")}
    with pytest.raises(SpecError, match="stimuli"):
        run_continuation(stim, "r")


def test_result_plot_draws_the_diagram(tmp_path):
    d = model("Hopf", HOPF, {"mu": -0.5})
    res = run_continuation(experiment(d, {"mu": (-0.5, 0.5)}, ds_max=0.1, cycles=True), "mu")
    fig = res.plot("x")
    ax = fig.axes[0]
    styles = [ln.get_linestyle() for ln in ax.get_lines() if len(ln.get_xdata()) > 1]
    assert styles.count("-") >= 3 and styles.count("--") == 1  # eq. stable/unstable, max, min
    assert [t.get_text() for t in ax.texts] == ["H (super)"]
    assert ax.get_xlabel() == "$\\mu$" and ax.get_ylabel() == "$x$"
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["stable equilibria", "unstable equilibria", "stable cycles (max, min)"]
    path = tmp_path / "hopf.png"
    fig.savefig(path)
    assert path.stat().st_size > 5_000
    with pytest.raises(SpecError, match="cannot plot 'z'"):
        res.plot("z")


def test_dynamics_plot_bifurcation():
    d = model("Hopf", HOPF, {"mu": -0.5})
    fig = d.plot(
        "y",
        kind="bifurcation",
        parameter="mu",
        interval=(-0.5, 0.5),
        ds_max=0.1,
        cycles=True,
        title="Hopf normal form",
    )
    ax = fig.axes[0]
    assert ax.get_title() == "Hopf normal form" and ax.get_ylabel() == "$y$"
    assert [t.get_text() for t in ax.texts] == ["H (super)"]
    envelope = [ln for ln in ax.get_lines() if ln.get_color() == "C1"]
    assert max(np.max(ln.get_ydata()) for ln in envelope) == pytest.approx(np.sqrt(0.5))
    with pytest.raises(SpecError, match="continuation"):
        d.plot("x", kind="bifurcation")
    with pytest.raises(SpecError, match="no domain"):
        d.plot("x", kind="bifurcation", parameter="mu")
