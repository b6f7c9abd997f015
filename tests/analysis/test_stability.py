"""The classification of equilibria by their eigenvalues, and the search's guarantees."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from brainspec import Dynamics
from brainspec.analysis import STABILITIES, classify, fixed_points


@pytest.mark.parametrize(
    ("eigenvalues", "expected"),
    [
        ([-1.0, -3.0], "stable node"),
        ([-1.0, -1.0], "stable node"),
        ([-0.1 + 2j, -0.1 - 2j], "stable focus"),
        ([1.0, 2.0], "unstable node"),
        ([0.1 + 1j, 0.1 - 1j], "unstable focus"),
        ([-1.0, 2.0], "saddle"),
        ([-8 / 3, -22.8, 11.8], "saddle"),
        ([-13.85, 0.094 + 10.2j, 0.094 - 10.2j], "saddle"),
        ([0.01j, -0.01j], "center"),
        ([0.0, -1.0], "non-hyperbolic"),
        ([0.0, 0.0], "non-hyperbolic"),
        ([1j, -1j, -1.0], "non-hyperbolic"),
    ],
)
def test_classify(eigenvalues, expected):
    assert classify(eigenvalues) == expected
    assert expected in STABILITIES


def test_classify_tolerance_is_relative():
    assert classify([1e-12 + 1j, 1e-12 - 1j]) == "center"
    assert classify([1e-6 + 1j, 1e-6 - 1j]) == "unstable focus"
    assert classify([1e-12, -1.0]) == "non-hyperbolic"
    # a defective (Jordan) stable node: numerically split eigenvalues are still a node
    J = np.array([[-1.0, 1.0], [0.0, -1.0]])
    assert classify(np.linalg.eigvals(J), scale=np.linalg.norm(J)) == "stable node"


def test_classify_matches_the_trace_determinant_plane():
    rng = np.random.default_rng(1)
    for _ in range(200):
        J = rng.normal(size=(2, 2))
        tr, det = np.trace(J), np.linalg.det(J)
        got = classify(np.linalg.eigvals(J), scale=np.linalg.norm(J))
        if det < 0:
            assert got == "saddle"
        elif tr**2 < 4 * det:
            assert got == ("stable focus" if tr < 0 else "unstable focus")
        else:
            assert got == ("stable node" if tr < 0 else "unstable node")


def _bracketing_cells(xs, ys, f):
    """The grid cells with both signs of each component of ``f`` on their corners (each holds
    at least one root; a cell holding several may lead to any of them)."""
    for a in range(len(xs) - 1):
        for b in range(len(ys) - 1):
            X, Y = np.meshgrid(xs[a : a + 2], ys[b : b + 2])
            if all(F_k.min() <= 0 <= F_k.max() for F_k in f(X, Y)):
                yield (xs[a], xs[a + 1]), (ys[b], ys[b + 1])


@settings(max_examples=25, deadline=None)
@example(c=-2.2747960287229972e-307, half_width=10.0, grid_n=7)  # a root on a grid line
@given(
    c=st.floats(-0.95, 0.95),
    half_width=st.floats(0.5, 12.0),
    grid_n=st.one_of(st.none(), st.integers(3, 30)),
)
def test_cosine_roots_none_missed_none_twice(c, half_width, grid_n):
    """Every root the grid brackets is found (with the default grid: every root), none twice."""
    d = Dynamics(state_variables={"x": {"equation": "cos(x) - y"}, "y": {"equation": f"y - {c!r}"}})
    points = fixed_points(d, domain={"x": (-half_width, half_width), "y": (-1, 1)}, grid_n=grid_n)
    a = math.acos(c)
    roots = sorted(
        r
        for k in range(-3, 4)
        for r in (a + 2 * math.pi * k, -a + 2 * math.pi * k)
        if abs(r) <= half_width
    )
    got = [p.state["x"] for p in points]
    assert all(p.state["y"] == pytest.approx(c) for p in points)
    assert all(min(abs(x - r) for r in roots) < 1e-9 for x in got)  # only true roots
    assert all(b - a > 1e-6 for a, b in itertools.pairwise(got))  # none twice
    if grid_n is None:
        assert got == pytest.approx(roots, abs=1e-9)  # the default grid misses none
    else:
        xs, ys = np.linspace(-half_width, half_width, grid_n), np.linspace(-1, 1, grid_n)
        field = lambda X, Y: (np.cos(X) - Y, Y - c)  # noqa: E731
        for (x0, x1), (y0, y1) in _bracketing_cells(xs, ys, field):
            inside = [r for r in roots if x0 <= r <= x1 and y0 <= c <= y1]
            if inside:
                assert any(min(abs(x - r) for x in got) < 1e-9 for r in inside), (
                    f"no root found in the bracketing cell x in [{x0}, {x1}]"
                )
    # at x = a + 2 pi k, -sin x < 0: a saddle; at -a + 2 pi k: an unstable node
    for p in points:
        s = math.sin(p.state["x"])
        assert p.stability == ("saddle" if s > 0 else "unstable node")
