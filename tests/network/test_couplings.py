"""TVB's coupling functions: expressions parse and agree with TVB's formulas at random points."""

from __future__ import annotations

import math
import zlib

import numpy as np
import pytest
import sympy

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.lower.network import NODES, lower_coupling
from brainspec.network import COUPLINGS, coupling_from_db, list_couplings, ring
from brainspec.symbolic.parse import free_names, parse_expression

TVB_NAMES = [
    "Difference",
    "HyperbolicTangent",
    "Kuramoto",
    "Linear",
    "PreSigmoidal",
    "Scaling",
    "Sigmoidal",
    "SigmoidalJansenRit",
]

#: TVB's defaults (tvb/simulator/coupling.py)
TVB_DEFAULTS = {
    "Linear": {"a": 0.00390625, "b": 0.0},
    "Scaling": {"a": 0.00390625},
    "HyperbolicTangent": {"a": 1.0, "b": 1.0, "midpoint": 0.0, "sigma": 1.0},
    "Sigmoidal": {"cmin": -1.0, "cmax": 1.0, "midpoint": 0.0, "a": 1.0, "sigma": 230.0},
    "SigmoidalJansenRit": {"cmin": 0.0, "cmax": 0.005, "midpoint": 6.0, "r": 0.56, "a": 1.0},
    "PreSigmoidal": {"H": 0.5, "Q": 1.0, "G": 60.0, "P": 1.0, "theta": 0.5},
    "Difference": {"a": 0.1},
    "Kuramoto": {"a": 1.0},
}


def reference_pre(name, p, xi, xj, y1j=None, y2j=None):
    """TVB's pre-summation functions, written out by hand."""
    return {
        "Linear": lambda: xj,
        "Scaling": lambda: xj,
        "HyperbolicTangent": lambda: (
            p["a"] * (1 + math.tanh((p["b"] * xj - p["midpoint"]) / p["sigma"]))
        ),
        "Sigmoidal": lambda: xj,
        "SigmoidalJansenRit": lambda: (
            p["cmin"]
            + (p["cmax"] - p["cmin"]) / (1.0 + math.exp(p["r"] * (p["midpoint"] - (y1j - y2j))))
        ),
        "PreSigmoidal": lambda: p["H"] * (p["Q"] + math.tanh(p["G"] * (p["P"] * xj - p["theta"]))),
        "Difference": lambda: xj - xi,
        "Kuramoto": lambda: math.sin(xj - xi),
    }[name]()


def reference_post(name, p, gx, n):
    return {
        "Linear": lambda: p["a"] * gx + p["b"],
        "Scaling": lambda: p["a"] * gx,
        "HyperbolicTangent": lambda: gx,
        "Sigmoidal": lambda: (
            p["cmin"]
            + (p["cmax"] - p["cmin"])
            / (1.0 + math.exp(-p["a"] * ((gx - p["midpoint"]) / p["sigma"])))
        ),
        "SigmoidalJansenRit": lambda: p["a"] * gx,
        "PreSigmoidal": lambda: gx,
        "Difference": lambda: p["a"] * gx,
        "Kuramoto": lambda: p["a"] / n * gx,
    }[name]()


def evaluate(expr, values, exact=False):
    """The expression at ``values``: substituted into sympy (``exact``) or through lambdify."""
    if exact:
        return float(expr.evalf(subs={sympy.Symbol(k): v for k, v in values.items()}))
    names = sorted(free_names(expr))
    return float(
        sympy.lambdify([sympy.Symbol(k) for k in names], expr, "math")(*(values[k] for k in names))
    )


def test_the_eight_tvb_couplings():
    assert list_couplings() == TVB_NAMES == sorted(COUPLINGS)


@pytest.mark.parametrize("name", TVB_NAMES)
def test_defaults_are_tvbs(name):
    c = coupling_from_db(name)
    assert c.name == name
    assert {k: p.value for k, p in c.parameters.items()} == TVB_DEFAULTS[name]
    for key, param in c.parameters.items():
        assert param.name == key and param.default == param.value and param.description
    assert "TVB" in c.description


@pytest.mark.parametrize("name", TVB_NAMES)
def test_expressions_parse_and_match_the_formulas(name):
    c = coupling_from_db(name)
    params = set(c.parameters)
    sided = {"y1_j", "y2_j", "y1_i", "y2_i"} if name == "SigmoidalJansenRit" else {"x_i", "x_j"}
    pre = parse_expression(c.pre_expression, known=params | sided)
    post = parse_expression(c.post_expression, known=params | {"gx", NODES})
    assert free_names(post) <= params | {"gx", NODES}
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    for point in range(40):
        p = {
            k: float(v * rng.uniform(0.5, 1.5) + rng.normal(0, 0.1))
            for k, v in TVB_DEFAULTS[name].items()
        }
        if "sigma" in p:
            p["sigma"] = abs(p["sigma"]) + 0.1
        xi, xj, y1, y2 = rng.normal(0, 2, size=4)
        gx, n = float(rng.normal(0, 5)), int(rng.integers(2, 100))
        values = {**p, "x_i": xi, "x_j": xj, "y1_j": y1, "y2_j": y2, "gx": gx, NODES: n}
        expected_pre = reference_pre(name, p, xi, xj, y1, y2)
        exact = point < 3
        assert evaluate(pre, values, exact) == pytest.approx(expected_pre, rel=1e-12, abs=1e-14)
        expected_post = reference_post(name, p, gx, n)
        assert evaluate(post, values, exact) == pytest.approx(expected_post, rel=1e-12, abs=1e-14)


def test_sigmoidal_jansen_rit_reads_y1_and_y2():
    c = coupling_from_db("SigmoidalJansenRit")
    assert "y1_j - y2_j" in c.pre_expression
    exp = SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"), network=ring(4), coupling=c)
    program = lower_coupling(exp)
    assert program.terms == (((1, "j"), (2, "j")),)  # one term from y1 and y2 of the sender
    assert program.pre_args == ("y1_j", "y2_j")


def test_kuramoto_uses_the_reserved_number_of_nodes():
    c = coupling_from_db("Kuramoto")
    assert "N" not in c.parameters
    exp = SimulationExperiment(dynamics=Dynamics.from_db("Kuramoto"), network=ring(5), coupling=c)
    program = lower_coupling(exp)
    assert sympy.Symbol(NODES) in program.post.free_symbols


def test_overrides_keep_the_default():
    c = coupling_from_db("Sigmoidal", {"sigma": 10, "a": 2.0})
    assert c.parameters["sigma"].value == 10.0 and c.parameters["sigma"].default == 230.0
    assert c.parameters["a"].value == 2.0
    assert coupling_from_db("Sigmoidal").parameters["sigma"].value == 230.0  # a fresh copy


def test_unknown_names():
    with pytest.raises(
        SpecError, match=r"coupling 'Sigmoidal' has no parameter 'sigm' \(did you mean 'sigma'\?\)"
    ):
        coupling_from_db("Sigmoidal", {"sigm": 1.0})
    with pytest.raises(
        SpecError, match=r"unknown coupling 'Kuramato' \(did you mean 'Kuramoto'\?\)"
    ):
        coupling_from_db("Kuramato")
    with pytest.raises(SpecError, match="must be a finite number"):
        coupling_from_db("Linear", {"a": float("nan")})
    with pytest.raises(SpecError, match="must be a finite number"):
        coupling_from_db("Linear", {"a": "strong"})


def test_difference_coupling_on_a_delayed_ring_by_hand():
    """x' = c + s on ring(4): the delayed sender is still at x = 0, so c_i = -2 a x_i."""
    d = Dynamics(
        state_variables={"x": {"equation": "c + s", "coupling_variable": True}},
        parameters={"s": {"value": [0.0, 1.0, 2.0, 3.0]}},
        coupling_inputs={"c": {}},
    )
    exp = SimulationExperiment(
        dynamics=d,
        network=ring(4, spacing=3.0),
        coupling=coupling_from_db("Difference", {"a": 0.5}),
    )
    exp.integration.method, exp.integration.step_size, exp.integration.duration = "Euler", 0.1, 0.5
    data = np.asarray(exp.run(backend="numpy").integration.data)[:, 0, :]
    s, x, expected = np.array([0.0, 1.0, 2.0, 3.0]), np.zeros(4), []
    for _ in range(5):  # delays are 10 and 14 steps: every sender is still at its initial 0
        x = x + 0.1 * (s + 0.5 * 2 * (0.0 - x))
        expected.append(x)
    assert np.allclose(data, expected, rtol=1e-12, atol=1e-15)


def test_a_registered_coupling_is_found_by_name_and_runs_like_the_object():
    from brainspec.network import register_coupling
    from brainspec.network.couplings import _REGISTERED
    from brainspec.schema import Coupling

    own = Coupling(
        name="TestCubicDifference",
        pre_expression="(x_j - x_i)**3",
        post_expression="a*gx",
        parameters={"a": {"value": 0.05}},
    )
    try:
        assert register_coupling(own) == "TestCubicDifference"
        assert register_coupling(own.model_copy(deep=True)) == "TestCubicDifference"
        assert "TestCubicDifference" in list_couplings()
        own.parameters["a"].value = 9.0  # later edits change nothing registered
        found = coupling_from_db("TestCubicDifference", {"a": 0.2})
        assert found.parameters["a"].value == 0.2 and found.pre_expression == own.pre_expression
        with pytest.raises(SpecError, match="registered with another definition"):
            register_coupling(own)
        with pytest.raises(SpecError, match="has no parameter 'b'"):
            coupling_from_db("TestCubicDifference", {"b": 1.0})

        model = Dynamics(
            state_variables={"x": {"equation": "-x + c_glob", "coupling_variable": True}},
            coupling_inputs={"c_glob": {}},
        )
        network = ring(6, k=1).model_copy(update={"initial_values": None})
        kwargs = {"integration": {"duration": 5.0, "step_size": 0.1}, "network": network}
        by_name = SimulationExperiment(dynamics=model, coupling="TestCubicDifference", **kwargs)
        by_object = SimulationExperiment(
            dynamics=model, coupling=coupling_from_db("TestCubicDifference"), **kwargs
        )
        assert by_name.coupling == by_object.coupling
        a = by_name.run(backend="numpy").integration.data.values
        b = by_object.run(backend="numpy").integration.data.values
        np.testing.assert_array_equal(a, b)
    finally:
        _REGISTERED.pop("TestCubicDifference", None)
    with pytest.raises(SpecError, match="unknown coupling 'TestCubicDifference'"):
        SimulationExperiment(dynamics=model, coupling="TestCubicDifference")


def test_tvb_names_cannot_be_registered_again():
    from brainspec.network import register_coupling
    from brainspec.schema import Coupling

    with pytest.raises(SpecError, match="one of TVB's coupling functions"):
        register_coupling(Coupling(name="Kuramoto", post_expression="gx"))
    with pytest.raises(SpecError, match="needs a name"):
        register_coupling(Coupling(post_expression="gx"))
