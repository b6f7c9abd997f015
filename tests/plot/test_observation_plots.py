"""The figures of observations: labelled, ordered by hemisphere, with colour bars and units."""

from __future__ import annotations

import numpy as np
import xarray as xr

from brainspec.observe.fcd import fcd
from brainspec.plot.observations import hemisphere_order, plot_fcd, plot_matrix, plot_series


def test_hemisphere_order_from_labels_or_centres():
    assert hemisphere_order(["rA", "lA", "rB", "lB"]) == [1, 3, 0, 2]
    assert hemisphere_order(["a", "b", "c"], centres=[[5, 0, 0], [-5, 0, 0], [1, 0, 0]]) == [
        1, 0, 2
    ]  # fmt: skip
    assert hemisphere_order(["a", "b"]) == [0, 1]


def test_a_matrix_is_drawn_in_hemisphere_order_with_its_labels():
    labels = ["rA", "lA", "rB", "lB"]
    values = np.arange(16.0).reshape(4, 4) / 16
    fc = xr.DataArray(values, dims=("node", "node_"), coords={"node": labels, "node_": labels})
    ax = plot_matrix(fc, title="FC")
    shown = ax.images[0].get_array()
    np.testing.assert_array_equal(shown, values[np.ix_([1, 3, 0, 2], [1, 3, 0, 2])])
    assert [t.get_text() for t in ax.get_xticklabels()] == ["lA", "lB", "rA", "rB"]
    assert len(ax.figure.axes) == 2 and ax.get_title() == "FC"  # the matrix and its colour bar


def test_fcd_and_series_figures():
    t = (np.arange(600) + 1) * 2000.0  # a TR of 2 s, in ms
    x = xr.DataArray(np.random.default_rng(0).standard_normal((600, 5)), dims=("time", "node"),
                     coords={"time": t, "node": list("abcde")}, name="bold",
                     attrs={"units": "%"})  # fmt: skip
    x["time"].attrs["units"] = "ms"
    left, right = plot_fcd(fcd(x, window=60_000.0, step=10_000.0))
    assert left.get_xlabel() == "window centre [s]" and right.patches
    ax = plot_series(x, nodes=["b", 3])
    assert [line.get_label() for line in ax.lines] == ["b", "d"]
    assert ax.get_ylabel() == "bold [%]" and ax.lines[0].get_xdata()[0] == 2.0


def test_every_kind_of_observation_plots_itself():
    import pytest

    from brainspec import Dynamics, SimulationExperiment
    from brainspec.errors import SpecError
    from brainspec.observe import observe
    from brainspec.schema.dynamics import Parameter
    from brainspec.schema.observation import Observation

    exp = SimulationExperiment(
        dynamics=Dynamics(state_variables={"x": {"equation": "-x"}, "y": {"equation": "-y"}}),
        network={"number_of_nodes": 3},
    )
    exp.observations = {
        "sub": Observation(period=10.0, variables=["x", "y"]),
        "bold": Observation(kind="bold", period=500.0, expression="x + 1",
                            parameters={"warmup": Parameter(value=0.0)}),
        "fc": Observation(kind="functional_connectivity", source="sub"),
        "fcd": Observation(kind="fcd", source="sub", parameters={
            "window": Parameter(value=2000.0), "step": Parameter(value=1000.0)}),
        "psd": Observation(kind="spectrum", source="sub"),
    }  # fmt: skip
    rng = np.random.default_rng(0)
    trace = rng.standard_normal((20_000, 2, 3, 1)).cumsum(axis=0) * 0.01
    out = observe(exp, trace, np.arange(1, 20_001) * 1.0, dt=1.0)
    assert len(out["sub"].plot().axes) == 2  # a panel per variable
    assert out["bold"].plot().axes[0].get_ylabel() == "bold [%]"
    assert len(out["fc"].plot().axes) == 2  # the matrix (its first variable) and its colour bar
    fig = out["fcd"].plot()
    assert fig.axes[0].get_xlabel() == "window centre [s]" and len(fig.axes) == 3
    assert out["psd"].plot().axes[0].get_xlabel() == "frequency [Hz]"
    with pytest.raises(SpecError, match="two axes"):
        out["fcd"].plot(ax=fig.axes[0])
