"""Fixed points, their eigenvalues and stability, against known answers."""

from __future__ import annotations

import math
import threading
import warnings

import numpy as np
import pytest
import sympy

from brainspec import Dynamics, SpecError
from brainspec.analysis import fixed_points, jacobian
from brainspec.analysis import fixedpoints as fp_module
from brainspec.schema import Range


def model(equations: dict[str, str], parameters: dict[str, float] | None = None, **fields):
    return Dynamics(
        state_variables={k: {"equation": v} for k, v in equations.items()},
        parameters={k: {"value": v} for k, v in (parameters or {}).items()},
        **fields,
    )


def coords(points, *names):
    return [tuple(p.state[n] for n in names) for p in points]


SPRING_BOX = {"x": (-5, 5), "v": (-0.05, 0.05)}


@pytest.mark.parametrize("method", ["auto", "newton"])
def test_damped_spring_single_stable_focus(damped_spring, method):
    points = fixed_points(damped_spring, domain=SPRING_BOX, method=method)
    assert len(points) == 1
    (p,) = points
    k, m, c, g = 0.0001, 1.0, 0.006, 0.00015
    assert p.state["x"] == pytest.approx(m * g / k, rel=1e-12)  # 1.5
    assert p.state["v"] == pytest.approx(0.0, abs=1e-15)
    expected = np.linalg.eigvals(np.array([[0.0, 1.0], [-k / m, -c / m]]))
    np.testing.assert_allclose(
        np.sort_complex(p.eigenvalues), np.sort_complex(expected), rtol=1e-10
    )
    assert p.stability == "stable focus"
    assert p.stable
    assert p.method == ("symbolic" if method == "auto" else "newton")
    assert isinstance(p.eigenvalues, np.ndarray) and p.eigenvalues.dtype.kind == "c"


def test_method_through_the_dynamics_method(damped_spring):
    damped_spring.state_variables["x"].domain = Range(lo=-5, hi=5)
    damped_spring.state_variables["v"].domain = Range(lo=-0.05, hi=0.05)
    (p,) = damped_spring.fixed_points()
    assert p.state == {"x": pytest.approx(1.5), "v": pytest.approx(0.0)}
    # a domain that excludes 1.5 excludes the equilibrium
    assert damped_spring.fixed_points(domain={"x": Range(lo=-1, hi=1)}) == []


@pytest.mark.parametrize("method", ["auto", "newton"])
def test_bistable_two_stable_nodes_and_a_saddle(method):
    d = model({"x": "x - x**3", "y": "-y"})
    points = fixed_points(d, domain={"x": (-2, 2), "y": (-1, 1)}, method=method)
    assert coords(points, "x", "y") == [
        pytest.approx((-1.0, 0.0)),
        pytest.approx((0.0, 0.0), abs=1e-14),
        pytest.approx((1.0, 0.0)),
    ]
    assert [p.stability for p in points] == ["stable node", "saddle", "stable node"]
    np.testing.assert_allclose(np.sort(points[0].eigenvalues.real), [-2.0, -1.0])
    np.testing.assert_allclose(np.sort(points[1].eigenvalues.real), [-1.0, 1.0])


@pytest.mark.parametrize("mu", [0.3, 1.0, 1.9])
@pytest.mark.parametrize("method", ["auto", "newton"])
def test_van_der_pol_unstable_focus(mu, method):
    d = model({"x": "y", "y": "mu*(1 - x**2)*y - x"}, {"mu": mu})
    (p,) = fixed_points(d, domain={"x": (-3, 3), "y": (-3, 3)}, method=method)
    assert coords([p], "x", "y") == [pytest.approx((0.0, 0.0), abs=1e-12)]
    lam = sympy.Symbol("l")
    roots = [complex(r) for r in sympy.Poly(lam**2 - mu * lam + 1, lam).nroots()]
    np.testing.assert_allclose(np.sort_complex(p.eigenvalues), np.sort_complex(roots), rtol=1e-10)
    assert p.stability == "unstable focus"


def test_undamped_spring_center(spring):
    (p,) = fixed_points(spring, domain=SPRING_BOX)
    assert p.state == {"x": 0.0, "v": 0.0}
    assert p.stability == "center"
    np.testing.assert_allclose(p.eigenvalues, [0.01j, -0.01j], atol=1e-15)
    (q,) = fixed_points(spring, domain=SPRING_BOX, method="newton")
    assert q.stability == "center"


@pytest.mark.parametrize("method", ["auto", "newton"])
def test_degenerate_equilibrium_is_non_hyperbolic(method):
    d = model({"x": "x**2", "y": "-y"})
    (p,) = fixed_points(d, domain={"x": (-2, 2), "y": (-1, 1)}, method=method)
    assert coords([p], "x", "y") == [pytest.approx((0.0, 0.0), abs=1e-7)]
    assert p.stability == "non-hyperbolic"
    assert not p.stable


def test_transcendental_two_roots_by_newton():
    d = model({"x": "cos(x) - y", "y": "y - 0.5"})
    points = fixed_points(d, domain={"x": (-2, 2), "y": (-1, 1)})
    assert [p.method for p in points] == ["newton", "newton"]
    assert coords(points, "x", "y") == [
        pytest.approx((-math.pi / 3, 0.5), rel=1e-12),
        pytest.approx((math.pi / 3, 0.5), rel=1e-12),
    ]
    # J = [[-sin x, -1], [0, 1]]: eigenvalues -sin(x) and 1
    assert [p.stability for p in points] == ["unstable node", "saddle"]


@pytest.mark.parametrize("grid_n", [3, 5, 8, 41])
def test_transcendental_none_missed_none_twice(grid_n):
    d = model({"x": "cos(x) - y", "y": "y - 0.5"})
    points = fixed_points(d, domain={"x": (-7, 7), "y": (-1, 1)}, grid_n=grid_n)
    a = math.pi / 3
    expected = [-2 * math.pi + a, -a, a, 2 * math.pi - a]  # 2*pi + a = 7.33 is outside
    xs = sorted(p.state["x"] for p in points)
    assert xs == pytest.approx(expected, rel=1e-12)


def test_search_finds_close_roots_the_grid_brackets():
    # two equilibria 0.02 apart, both inside one cell of a 5-point grid
    d = model({"x": "sin(x) * (x - 0.52) * (x - 0.5) * 100 - y", "y": "y"})
    points = fixed_points(d, domain={"x": (-1, 1), "y": (-1, 1)}, grid_n=5)
    assert sorted(p.state["x"] for p in points) == pytest.approx([0.0, 0.5, 0.52], abs=1e-12)


def test_lorenz_three_states_all_solved():
    sigma, rho, beta = 10.0, 28.0, 8.0 / 3.0
    d = model(
        {"x": "sigma*(y - x)", "y": "x*(rho - z) - y", "z": "x*y - beta*z"},
        {"sigma": sigma, "rho": rho, "beta": beta},
    )
    box = {"x": (-20, 20), "y": (-20, 20), "z": (-5, 50)}
    r = math.sqrt(beta * (rho - 1))
    expected = [(-r, -r, rho - 1), (0.0, 0.0, 0.0), (r, r, rho - 1)]
    for method in ("auto", "newton"):
        points = fixed_points(d, domain=box, method=method)
        assert len(points) == 3, method
        for got, want in zip(coords(points, "x", "y", "z"), expected, strict=True):
            assert got == pytest.approx(want, rel=1e-10, abs=1e-12)
        assert all(p.eigenvalues.shape == (3,) for p in points)
        assert all(p.stability == "saddle" for p in points)  # the origin, and two saddle-foci
    origin = points[1]
    np.testing.assert_allclose(
        np.sort(origin.eigenvalues.real),
        np.sort([-beta, (-(sigma + 1) - math.sqrt((sigma + 1) ** 2 + 4 * sigma * (rho - 1))) / 2,
                 (-(sigma + 1) + math.sqrt((sigma + 1) ** 2 + 4 * sigma * (rho - 1))) / 2]),
        rtol=1e-10,
    )  # fmt: skip


def test_slice_of_a_bigger_model():
    d = model(
        {"x": "sigma*(y - x)", "y": "x*(rho - z) - y", "z": "x*y - beta*z"},
        {"sigma": 10.0, "rho": 28.0, "beta": 8 / 3},
    )
    box = {"x": (-20, 20), "y": (-20, 20)}
    (p,) = fixed_points(d, domain=box, fixed={"z": 0.0})
    assert p.state == {"x": 0.0, "y": 0.0, "z": 0.0}
    assert p.solved == ("x", "y")
    assert p.eigenvalues.shape == (2,) and p.jacobian.shape == (2, 2)
    # on the slice z = rho - 1 through Lorenz's C+, y = x is a line of equilibria
    with pytest.warns(RuntimeWarning, match="not isolated"):
        fixed_points(d, domain=box, fixed={"z": 27.0})


def test_slice_through_a_fixed_point_of_the_whole_model():
    d = model({"x": "-x + z", "y": "-2*y + x*z", "z": "1 - z"})
    (whole,) = fixed_points(d, domain={"x": (-3, 3), "y": (-3, 3), "z": (-3, 3)})
    assert whole.state == {"x": 1.0, "y": 0.5, "z": 1.0}
    (p,) = fixed_points(d, domain={"x": (-3, 3), "y": (-3, 3)}, fixed={"z": whole.state["z"]})
    assert p.state == whole.state
    assert p.stability == "stable node"
    np.testing.assert_allclose(np.sort(p.eigenvalues.real), [-2.0, -1.0])
    with pytest.raises(SpecError, match="every state is fixed"):
        fixed_points(d, fixed=whole)


def test_fixed_parameters_override_the_model(damped_spring):
    (p,) = fixed_points(damped_spring, domain=SPRING_BOX, fixed={"g_eff": 0.0002})
    assert p.state["x"] == pytest.approx(2.0)


def test_default_box_around_the_initial_value():
    d = Dynamics(state_variables={"x": {"equation": "3 - x", "initial_value": 2.0}})
    (p,) = fixed_points(d)  # box 2 +- 4 holds 3
    assert p.state["x"] == pytest.approx(3.0)
    d = Dynamics(state_variables={"x": {"equation": "3 - x"}})  # box 0 +- 1 does not
    assert fixed_points(d) == []


def test_symbolic_bounded_by_time_falls_back_to_newton(monkeypatch):
    """A solve that does not end within the timeout is abandoned, not waited for: it is still
    running when the answer (from Newton) comes back."""
    release, finished = threading.Event(), threading.Event()

    def slow(*args, **kwargs):
        release.wait(60)
        finished.set()

    monkeypatch.setattr(fp_module.sympy, "solve", slow)
    fp_module._SOLVED.clear()
    d = model({"x": "x - x**3 + 0.001", "y": "-y"})
    try:
        points = fixed_points(d, domain={"x": (-2, 2), "y": (-1, 1)}, timeout=0.2)
        assert not finished.is_set()
    finally:
        release.set()
    assert len(points) == 3 and {p.method for p in points} == {"newton"}


def test_symbolic_method_refuses_transcendental():
    d = model({"x": "exp(x) - 2", "y": "-y"})
    with pytest.raises(SpecError, match="symbolically"):
        fixed_points(d, method="symbolic")
    (p,) = fixed_points(d, domain={"x": (-1, 2)})
    assert p.state["x"] == pytest.approx(math.log(2))


def test_rational_rhs_solved_symbolically_without_poles():
    d = model({"x": "(x**2 - 1)/(x - 1)", "y": "-y"})  # x + 1 except at the pole x = 1
    points = fixed_points(d, domain={"x": (-3, 3), "y": (-1, 1)})
    assert coords(points, "x", "y") == [pytest.approx((-1.0, 0.0))]
    assert points[0].method == "symbolic"


def test_errors_name_the_problem():
    d = model({"x": "-x + t"}, autonomous=False)
    with pytest.raises(SpecError, match="depends on time"):
        fixed_points(d)
    assert len(fixed_points(d, fixed={"t": 0.5})) == 1
    with pytest.raises(SpecError, match="did you mean 'x'"):
        fixed_points(model({"x": "-x", "xy": "-xy"}), fixed={"xx": 1.0})
    with pytest.raises(SpecError, match="0 everywhere"):
        fixed_points(model({"x": "0", "y": "-y"}))
    with pytest.raises(SpecError, match="discrete"):
        fixed_points(model({"x": "0.5*x"}, system_type="discrete"))
    with pytest.raises(SpecError, match="unknown method"):
        fixed_points(model({"x": "-x"}), method="bisection")


def test_jacobian_symbolic_and_numeric(damped_spring):
    J = jacobian(damped_spring)
    k, m, c = sympy.symbols("k m c")
    assert J == sympy.Matrix([[0, 1], [-k / m, -c / m]])
    assert damped_spring.jacobian(k=2, m=1) == sympy.Matrix([[0, 1], [-2, -c]])
    value = damped_spring.jacobian(at={"x": 1.5, "v": 0.0})
    np.testing.assert_allclose(value, [[0.0, 1.0], [-1e-4, -0.006]])
    np.testing.assert_allclose(damped_spring.jacobian(at={"x": 0.0}, c=0.0), [[0, 1], [-1e-4, 0]])
    d = model({"x": "x - x**3", "y": "x*y"})
    np.testing.assert_allclose(jacobian(d, at={"x": 2.0, "y": 3.0}), [[-11.0, 0.0], [3.0, 2.0]])
    with pytest.raises(SpecError, match="not a state"):
        jacobian(d, at={"z": 0.0})


def test_no_warnings_for_ordinary_models(damped_spring):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fixed_points(damped_spring, domain=SPRING_BOX, method="newton")
        fixed_points(
            model({"x": "cos(x) - y", "y": "y - 0.5"}), domain={"x": (-7, 7), "y": (-1, 1)}
        )


def test_many_states_search_from_sobol_points():
    """Ten states, three equilibria (x0 in -1, 0, 1; the others follow x0): too many for a grid."""
    names = [f"x{i}" for i in range(10)]
    equations = {"x0": "x0 - x0**3"} | {n: f"-{n} + 0.5*x0" for n in names[1:]}
    d = Dynamics(
        state_variables={n: {"equation": e, "domain": {"lo": -2.0, "hi": 2.0}}
                         for n, e in equations.items()}
    )  # fmt: skip
    points = fixed_points(d, method="newton")
    assert [round(p.state["x0"], 12) for p in points] == [-1.0, 0.0, 1.0]
    for p in points:
        assert all(p.state[n] == pytest.approx(0.5 * p.state["x0"], abs=1e-12) for n in names[1:])
    assert [p.stability for p in points] == ["stable node", "saddle", "stable node"]
