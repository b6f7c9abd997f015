"""First Lyapunov coefficients of Hopf points (issue 15).

Normalisation (see :mod:`brainspec.analysis.continuation.lyapunov`): ``<p, q> = 1``,
``<q, q> = 1/2``, so that the Hopf normal form ``dz/dt = (mu + i omega) z + c |z|^2 z``,
written in ``z = x + i y``, has ``l1 = Re(c) / omega`` (Kuznetsov's ``<q, q> = 1`` gives twice
that). The quadratic terms' contribution is checked against the planar formula of
Guckenheimer and Holmes (eq. 3.4.11: their ``a`` is ``omega l1`` in this normalisation),
evaluated here with sympy, and the finite differences used for networks against the exact
derivatives on Jansen-Rit.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy

from brainspec import Dynamics, SimulationExperiment
from brainspec.analysis.continuation import run_continuation
from brainspec.analysis.continuation.lyapunov import criticality, first_lyapunov, multilinear
from brainspec.analysis.continuation.system import build_system
from brainspec.schema import Continuation, Coupling, Network, Range

from ._helpers import experiment, model


def normal_form(omega: float, c: complex):
    """``dz/dt = (mu + i omega) z + c |z|^2 z`` in ``x, y``."""
    a, b = c.real, c.imag
    return model(
        "HopfNormalForm",
        {
            "x": "mu*x - w*y + (a*x - b*y)*(x**2 + y**2)",
            "y": "w*x + mu*y + (b*x + a*y)*(x**2 + y**2)",
        },
        {"mu": -0.5, "w": omega, "a": a, "b": b},
    )


def system_of(d, parameter="mu"):
    spec = Continuation(free_parameters={parameter: Range(lo=-1, hi=1)})
    return build_system(SimulationExperiment(dynamics=d), spec)


@pytest.mark.parametrize(
    ("omega", "c"), [(1.0, -1 + 0.5j), (2.5, 0.7 - 2j), (0.5, 3 + 1j), (2.0, -0.25 - 1j)]
)
def test_normal_form_l1_is_re_c_over_omega(omega, c):
    s = system_of(normal_form(omega, c))
    l1 = first_lyapunov(s, np.zeros(2), np.array([0.0]))
    assert l1 == pytest.approx(c.real / omega, rel=1e-13, abs=1e-15)
    assert criticality(l1) == ("supercritical" if c.real < 0 else "subcritical")


@pytest.mark.parametrize(("omega", "c"), [(1.0, -1 + 0.5j), (2.5, 0.7 - 2j)])
def test_hopf_points_of_a_continuation_carry_l1(omega, c):
    res = run_continuation(experiment(normal_form(omega, c), {"mu": (-0.5, 0.5)}, ds_max=0.1), "mu")
    [hopf] = res.special("hopf")
    assert abs(hopf.parameters["mu"]) < 1e-10
    assert hopf.lyapunov == pytest.approx(c.real / omega, rel=1e-12)
    expected = "supercritical" if c.real < 0 else "subcritical"
    assert hopf.criticality == expected
    assert f"l1={hopf.lyapunov:.6g}, {expected}" in repr(hopf)


def guckenheimer_holmes(f, g, x, y, omega: float) -> float:
    """``a`` of x' = -omega y + f, y' = omega x + g at the origin (GH eq. 3.4.11)."""

    def d(h, *v):
        return float(sympy.diff(h, *v).subs({x: 0, y: 0}))

    cubic = d(f, x, x, x) + d(f, x, y, y) + d(g, x, x, y) + d(g, y, y, y)
    quadratic = (
        d(f, x, y) * (d(f, x, x) + d(f, y, y))
        - d(g, x, y) * (d(g, x, x) + d(g, y, y))
        - d(f, x, x) * d(g, x, x)
        + d(f, y, y) * d(g, y, y)
    )
    return cubic / 16 + quadratic / (16 * omega)


@pytest.mark.parametrize("omega", [1.0, 1.7])
def test_quadratic_terms_against_the_planar_formula(omega):
    x, y = sympy.symbols("x y")
    f = 0.8 * x**2 - 1.3 * x * y + 0.4 * y**2 + 0.2 * x**3 - 0.5 * x * y**2 + 0.1 * y**3
    g = -0.6 * x**2 + 0.9 * x * y + 1.1 * y**2 + 0.3 * x**2 * y - 0.7 * y**3 + 0.25 * x**3
    d = model(
        "Planar",
        {"x": f"mu*x - w*y + {sympy.sstr(f)}", "y": f"w*x + mu*y + {sympy.sstr(g)}"},
        {"mu": 0.0, "w": omega},
    )
    l1 = first_lyapunov(system_of(d), np.zeros(2), np.array([0.0]))
    a = guckenheimer_holmes(f, g, x, y, omega)
    assert abs(a) > 0.05  # the quadratic terms matter here
    assert l1 == pytest.approx(a / omega, rel=1e-12)


def test_bogdanov_takens_hopf_points_of_either_sign():
    # x' = y, y' = b1 - x + x^2 + s x y: the Hopf point at b1 = 0 has l1 = s/8 (GH's formula
    # after x, -y); supercritical for s = -1, subcritical for s = +1
    for s, expected in ((-1, "supercritical"), (1, "subcritical")):
        d = model("BT", {"x": "y", "y": f"b1 - x + x**2 + ({s})*x*y"}, {"b1": 0.1})
        res = run_continuation(experiment(d, {"b1": (-0.1, 0.2)}, ds_max=0.05), "b1")
        [hopf] = res.special("hopf")
        assert hopf.lyapunov == pytest.approx(s / 8, rel=1e-10)
        assert hopf.criticality == expected
        fig = res.plot("x")
        assert f"H ({expected[: -len('critical')]})" in [t.get_text() for t in fig.axes[0].texts]


def test_jansen_rit_finite_differences_match_the_exact_derivatives():
    d = Dynamics.from_db("JansenRit")
    exp = experiment(d, {"mu": (0.4, 0.6)}, ds=0.01, ds_max=0.5, initial_state="newton")
    [hopf] = run_continuation(exp, "mu").special("hopf")
    assert hopf.parameters["mu"] == pytest.approx(0.516065, abs=1e-6)
    assert hopf.criticality == "supercritical" and hopf.lyapunov < 0
    s = build_system(exp, exp.continuations["mu"])
    x = np.array([hopf.state[k] for k in s.states])
    p = np.array([hopf.parameters["mu"]])

    class Differences:  # the same field, without its symbolic form: the network path
        symbolic, n_nodes, coupling = None, 1, None
        jac = staticmethod(s.jac)

    rng = np.random.default_rng(7)
    u, v, w = rng.normal(size=(3, 6)) + 1j * rng.normal(size=(3, 6))
    for vectors, tol in (((u, v), 1e-5), ((u, v, w), 1e-4)):
        exact = multilinear(s, x, p, *vectors)
        fd = multilinear(Differences(), x, p, *vectors)
        assert np.max(np.abs(fd - exact)) <= tol * np.max(np.abs(exact))
    assert first_lyapunov(Differences(), x, p) == pytest.approx(hopf.lyapunov, rel=1e-6)
    assert first_lyapunov(s, x, p) == hopf.lyapunov


def test_network_hopf_points_by_finite_differences():
    # two identical nodes coupled through x (c = a x_other): the synchronous subspace is
    # invariant, and the in-phase Hopf point is the Hopf point of one node with a x folded in.
    # In the network's coordinates the critical eigenvector is (q, q) / sqrt(2), so with the
    # same normalisation <q, q> = 1/2 the network's l1 is half the node's (the same sign)
    a = 0.3
    x_rhs = "mu*x - 2*y + 0.5*x**2 - x*y - (x**2 + y**2)*x"
    y_rhs = "2*x + mu*y + x*y - (x**2 + y**2)*y"
    d = Dynamics(
        name="Pair",
        state_variables={
            "x": {"equation": f"{x_rhs} + c", "coupling_variable": True},
            "y": {"equation": y_rhs},
        },
        parameters={"mu": {"value": -1.0}},
        coupling_inputs={"c": {}},
    )
    spec = Continuation(free_parameters={"mu": Range(lo=-1, hi=1)}, ds=0.02, ds_max=0.1)
    spec.initial_state = {"x": 0.0, "y": 0.0}
    net = SimulationExperiment(
        dynamics=d,
        network=Network(weights=[[0.0, 1.0], [1.0, 0.0]]),
        coupling=Coupling(post_expression="a*gx", parameters={"a": {"value": a}}),
        continuations={"net": spec},
    )
    in_phase = min(run_continuation(net, "net").special("hopf"), key=lambda h: h.parameters["mu"])
    assert in_phase.parameters["mu"] == pytest.approx(-a / 2, abs=1e-10)  # trace 2 mu + a = 0
    folded = model("Folded", {"x": f"{x_rhs} + {a}*x", "y": y_rhs}, {"mu": -1.0})
    [one] = run_continuation(experiment(folded, {"mu": (-1, 1)}, ds_max=0.1), "mu").special("hopf")
    assert one.parameters["mu"] == pytest.approx(in_phase.parameters["mu"], abs=1e-10)
    assert in_phase.lyapunov == pytest.approx(one.lyapunov / 2, rel=1e-5)  # differences
    assert in_phase.criticality == one.criticality == "supercritical"
