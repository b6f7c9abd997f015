"""The workshop's exact plot calls, checked on the artists they draw (and saved as PNGs)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.colors import to_rgba
from matplotlib.quiver import Quiver

from brainspec.schema import Range


def legend_texts(ax):
    legend = ax.get_legend()
    return [t.get_text() for t in legend.texts] if legend is not None else []


def trajectories_of(ax):
    (coll,) = [c for c in ax.collections if type(c) is LineCollection]
    return coll


def test_spring_timeseries(spring, tmp_path):
    u_0 = np.array([[-1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]])
    fig = spring.plot(
        "x", kind="timeseries", duration=900.0, dt=1.0, n_trials=3, u_0=u_0, cmap="viridis"
    )
    fig.savefig(tmp_path / "spring_timeseries.png")
    (ax,) = fig.axes
    lines = ax.get_lines()
    assert len(lines) == 3
    assert [line.get_ydata()[0] for line in lines] == [-1.0, -2.0, -3.0]
    assert all(len(line.get_xdata()) == 901 and line.get_xdata()[-1] == 900.0 for line in lines)
    cmap = plt.get_cmap("viridis")
    assert [to_rgba(line.get_color()) for line in lines] == [
        cmap(v) for v in np.linspace(0.05, 0.85, 3)
    ]
    assert legend_texts(ax) == ["$x(0) = -1$", "$x(0) = -2$", "$x(0) = -3$"]
    assert ax.get_ylabel() == "$x$ [$\\mathrm{m}$]"
    assert ax.get_xlabel() == "time [s]"  # the spring's units put its time in seconds
    # an undamped oscillation keeps its amplitude: |x| comes back to the start
    assert np.abs(lines[2].get_ydata()).max() == pytest.approx(3.0, rel=1e-3)


def test_workshop_sequence(spring, damped_spring, tmp_path, set_spring_domains):
    fig, ax = plt.subplots()
    spring.state_variables["x"].domain = Range(lo=-5, hi=5)
    spring.state_variables["v"].domain = Range(lo=-0.05, hi=0.05)
    out = spring.plot("x", "v", kind="vectorfield", ax=ax)
    assert out is fig
    (quiver,) = [c for c in ax.collections if isinstance(c, Quiver)]
    assert quiver.N == 20 * 20
    assert ax.get_xlim() == (-5.0, 5.0) and ax.get_ylim() == (-0.05, 0.05)
    assert ax.get_xlabel() == "$x$ [$\\mathrm{m}$]"
    fig.savefig(tmp_path / "spring_vectorfield.png")

    fig = spring.plot(
        "x", "v", kind="phaseplane", duration=900.0, dt=1.0, n_trajectories=4,
        show_nullclines=False,
    )  # fmt: skip
    fig.savefig(tmp_path / "spring_phaseplane.png")
    ax = fig.axes[0]
    coll = trajectories_of(ax)
    segments = coll.get_segments()
    assert len(segments) == 4
    assert all(len(s) == 901 for s in segments)
    # closed loops: energy x^2 + (v/w)^2 is kept (Heun at w dt = 0.01 loses ~1e-7 of it)
    w = 0.01
    for s in segments:
        energy = s[:, 0] ** 2 + (s[:, 1] / w) ** 2
        assert np.ptp(energy) / energy[0] < 1e-4
    assert [line.get_label() for line in ax.get_lines()] == ["center"]  # markers, no nullclines
    assert legend_texts(ax) == ["center"]
    (center,) = ax.get_lines()
    assert (center.get_xdata()[0], center.get_ydata()[0]) == (0.0, 0.0)
    assert to_rgba(center.get_markerfacecolor()) == to_rgba("white")  # open: not stable

    # the notebook reuses the workshop's domains for the damped spring
    set_spring_domains(damped_spring)
    fig, ax = plt.subplots()
    damped_spring.plot("x", "v", kind="vectorfield", ax=ax, alpha=0.35, grid_n=24, stream=True)
    stream_lines = [c for c in ax.collections if type(c) is LineCollection]
    assert len(stream_lines) == 1 and stream_lines[0].get_alpha() == 0.35
    assert len(stream_lines[0].get_segments()) > 50
    damped_spring.plot(
        "x", "v", kind="phase", ax=ax, duration=1800.0, dt=1.0, n_trials=3,
        u_0=np.array([[-2.5, 0.0], [-1.5, 0.015], [2.5, -0.01]]), cmap="plasma", lw=1.5,
    )  # fmt: skip
    fig.savefig(tmp_path / "damped_stream_phase.png")
    lines = ax.get_lines()
    assert len(lines) == 3
    assert all(line.get_linewidth() == 1.5 for line in lines)
    cmap = plt.get_cmap("plasma")
    assert [to_rgba(line.get_color()) for line in lines] == [
        cmap(v) for v in np.linspace(0.05, 0.85, 3)
    ]
    (starts,) = [c for c in ax.collections if isinstance(c, PathCollection)]
    np.testing.assert_array_equal(starts.get_offsets(), [[-2.5, 0.0], [-1.5, 0.015], [2.5, -0.01]])
    for line in lines:  # spirals into (1.5, 0)
        x, v = line.get_xdata(), line.get_ydata()
        assert len(x) == 1801
        assert abs(x[-1] - 1.5) < 0.05 and abs(v[-1]) < 5e-4
    assert len(legend_texts(ax)) == 3
    assert ax.get_xlim() == (-5.0, 5.0)  # the trajectories did not rescale the field's axes

    fig = damped_spring.plot(
        "x", "v", kind="phaseplane", duration=1800.0, dt=1.0, n_trajectories=100,
        show_nullclines=False, lw=0.1,
    )  # fmt: skip
    fig.savefig(tmp_path / "damped_phaseplane.png")
    ax = fig.axes[0]
    coll = trajectories_of(ax)
    assert len(coll.get_segments()) == 100
    assert np.all(coll.get_linewidths() == 0.1)
    ends = np.array([s[-1] for s in coll.get_segments()])
    starts = np.array([s[0] for s in coll.get_segments()])

    def radius(p):  # distance from the focus, v scaled by the frequency 0.01
        return np.hypot(p[:, 0] - 1.5, p[:, 1] / 0.01)

    assert np.all(radius(ends) < 0.02 * radius(starts))  # e^(-0.003 * 1800) = 0.0045
    assert np.all(np.abs(ends[:, 0] - 1.5) < 0.05)
    assert np.all((starts[:, 0] >= -5) & (starts[:, 0] <= 5))
    assert np.all((starts[:, 1] >= -0.05) & (starts[:, 1] <= 0.05))
    assert legend_texts(ax) == ["stable focus"]
    (marker,) = ax.get_lines()
    assert marker.get_xdata()[0] == pytest.approx(1.5) and marker.get_ydata()[0] == 0.0
    assert to_rgba(marker.get_markerfacecolor()) == to_rgba("black")  # filled: stable
    assert not any(isinstance(c, Quiver) and c.N != 400 for c in ax.collections)
    for name in ("spring_vectorfield", "spring_phaseplane", "damped_phaseplane"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000


def test_phaseplane_is_seeded(damped_spring, set_spring_domains):
    set_spring_domains(damped_spring)
    options = {"duration": 10.0, "dt": 1.0, "n_trajectories": 5, "show_nullclines": False}
    a = trajectories_of(damped_spring.plot("x", "v", kind="phaseplane", **options).axes[0])
    b = trajectories_of(damped_spring.plot("x", "v", kind="phaseplane", **options).axes[0])
    c = trajectories_of(damped_spring.plot("x", "v", kind="phaseplane", seed=7, **options).axes[0])
    np.testing.assert_array_equal(a.get_segments()[0], b.get_segments()[0])
    assert not np.array_equal(a.get_segments()[0], c.get_segments()[0])
