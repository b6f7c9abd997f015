"""observe() on a synthetic experiment and trace."""

from __future__ import annotations

import matplotlib.figure
import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.errors import SpecError
from brainspec.observe import (
    ObservationResult,
    bold_signal,
    functional_connectivity,
    observe,
    subsample,
)
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation

DT = 1.0  # ms


def _experiment(observations, n_nodes=3):
    exp = SimulationExperiment(
        dynamics=Dynamics(state_variables={"x": {"equation": "-x"}, "y": {"equation": "-y"}}),
        network={"number_of_nodes": n_nodes},
    )
    exp.observations = observations
    return exp


def _trace(n=12_000, n_nodes=3, n_batch=1):
    """x_i(t): slow sinusoids with node-specific phases; y = -x / 2 (ms time axis)."""
    times = (np.arange(n) + 1) * DT
    phase = np.linspace(0, 2.5, n_nodes)[:, None]
    member = np.arange(n_batch)[None, :] * 0.3
    x = 0.4 + 0.3 * np.sin(2 * np.pi * times[:, None, None] / 4000.0 + phase + member)
    trace = np.stack([x, -0.5 * x], axis=1)  # (time, state, node, batch)
    return trace, times


#: these traces are seconds long: no BOLD warm-up (tests of the warm-up are in test_bold_start)
NO_WARMUP = {"warmup": Parameter(value=0.0)}


def _standard():
    return {
        "bold": Observation(
            imaging_modality="BOLD", period=500.0, expression="x", parameters=NO_WARMUP
        ),
        "fc": Observation(kind="functional_connectivity", source="bold"),
        "sub": Observation(period=2.0, variables=["x"]),
    }


def test_observe_gives_the_documented_dims_and_values():
    exp = _experiment(_standard())
    trace, times = _trace()
    out = observe(exp, trace, times, DT)
    assert list(out) == ["bold", "fc", "sub"]
    assert all(isinstance(r, ObservationResult) for r in out.values())

    sub = out["sub"].data
    assert sub.dims == ("time", "node")
    assert sub.coords["node"].values.tolist() == ["node_0", "node_1", "node_2"]
    t_ref, x_ref = subsample(trace[:, 0, :, 0], times, 2.0, DT)
    assert np.array_equal(sub.coords["time"].values, t_ref) and np.array_equal(sub.values, x_ref)

    bold = out["bold"].data
    assert bold.dims == ("time", "node")
    t_bold, y_bold = bold_signal(trace[:, 0, :, 0], DT, 500.0, times=times, start="steady")
    assert np.array_equal(bold.coords["time"].values, t_bold)
    assert np.allclose(bold.values, y_bold, atol=1e-12)
    assert bold.shape == (24, 3) and bold.attrs["units"] == "%"

    fc = out["fc"].data
    assert fc.dims == ("node", "node_")
    assert np.allclose(fc.values, functional_connectivity(bold).values)
    assert np.allclose(np.diag(fc.values), 1.0)


def test_several_variables_keep_a_variable_dim_and_one_node_keeps_node():
    exp = _experiment(
        {"avg": Observation(kind="temporal_average", period=4.0), "all": Observation()},
        n_nodes=1,
    )
    trace, times = _trace(n=40, n_nodes=1)
    out = observe(exp, trace, times, DT)
    avg = out["avg"].data
    assert avg.dims == ("time", "variable", "node")
    assert avg.coords["variable"].values.tolist() == ["x", "y"]
    assert np.allclose(avg.values[0, :, 0], trace[:4, :, 0, 0].mean(axis=0))
    assert avg.coords["time"].values[0] == 2.0  # window (0, 4] stamped at its centre
    assert out["all"].data.dims == ("time", "variable", "node") and out["all"].data.shape == (
        40,
        2,
        1,
    )


def test_variables_of_interest_are_the_default():
    exp = _experiment({"raw": Observation()})
    exp.dynamics.state_variables["y"].variable_of_interest = False
    trace, times = _trace(n=10)
    data = observe(exp, trace, times, DT)["raw"].data
    assert data.dims == ("time", "node") and np.array_equal(data.values, trace[:, 0, :, 0])


def test_fc_defaults_to_the_first_bold_then_to_the_raw_states():
    trace, times = _trace()
    with_bold = {
        "b": Observation(
            imaging_modality="BOLD", period=1000.0, expression="y", parameters=NO_WARMUP
        ),
        "fc": Observation(kind="functional_connectivity"),
    }
    out = observe(_experiment(with_bold), trace, times, DT)
    assert out["fc"].data.attrs["source"] == "b"
    assert np.allclose(out["fc"].data.values, functional_connectivity(out["b"].data).values)

    raw_fc = observe(
        _experiment({"fc": Observation(kind="functional_connectivity")}), trace, times, DT
    )
    fc = raw_fc["fc"].data
    assert fc.dims == ("variable", "node", "node_") and fc.attrs["source"] == "raw"
    assert np.allclose(fc.values[0], np.corrcoef(trace[:, 0, :, 0].T), atol=1e-12)


def test_fc_discard_parameter_and_batch_dim():
    obs = _standard()
    obs["fc"] = Observation(
        kind="functional_connectivity",
        source="bold",
        parameters={"discard": Parameter(value=4000.0)},
    )
    trace, times = _trace(n_batch=2)
    out = observe(_experiment(obs), trace, times, DT)
    assert out["bold"].data.dims == ("time", "node", "batch")
    assert out["fc"].data.dims == ("node", "node_", "batch")
    assert out["fc"].data.attrs["n_samples"] == 24 - 8
    kept = out["bold"].data.values[8:, :, 1]
    assert np.allclose(out["fc"].data.values[:, :, 1], np.corrcoef(kept.T), atol=1e-12)


def test_bold_parameters_are_passed_through():
    obs = {
        "bold": Observation(
            imaging_modality="BOLD",
            period=500.0,
            expression="2*x",
            parameters={"tau_o": Parameter(value=[0.9, 1.0, 1.1]), **NO_WARMUP},
        )
    }
    trace, times = _trace(n=3000)
    data = observe(_experiment(obs), trace, times, DT)["bold"].data
    z = 2 * trace[:, 0, :, 0]
    _, y = bold_signal(z, DT, 500.0, tau_o=np.array([0.9, 1.0, 1.1]), start="steady")
    assert np.allclose(data.values, y, atol=1e-12)


@pytest.mark.parametrize(
    ("observations", "message"),
    [
        (
            {"s": Observation(period=2.0, variables=["xx"])},
            r"unknown variable 'xx' \(did you mean 'x'",
        ),
        (
            {
                "b": Observation(imaging_modality="BOLD", period=500.0),
                "fc": Observation(kind="functional_connectivity", source="bodl"),
            },
            r"unknown source 'bodl' \(did you mean 'b",
        ),
        (
            {"b": Observation(imaging_modality="BOLD", period=500.0, expression="x + z")},
            "unknown name 'z'",
        ),
        (
            {
                "b": Observation(
                    imaging_modality="BOLD",
                    period=500.0,
                    parameters={"tau_x": Parameter(value=1.0)},
                )
            },
            "tau_x",
        ),
        ({"s": Observation(period=2.5)}, "whole number of steps"),
        (
            {
                "b": Observation(imaging_modality="BOLD", period=500.0, parameters=NO_WARMUP),
                "f": Observation(
                    kind="functional_connectivity", parameters={"skip": Parameter(value=1.0)}
                ),
            },
            "unknown parameter 'skip'",
        ),
    ],
)
def test_errors_name_what_is_unknown(observations, message):
    trace, times = _trace(n=1000)
    with pytest.raises(SpecError, match=message):
        observe(_experiment(observations), trace, times, DT)


def test_plots_are_figures():
    obs = _standard()
    obs["both"] = Observation(period=10.0)
    out = observe(_experiment(obs), *_trace(), DT)
    fig = out["bold"].plot()
    assert isinstance(fig, matplotlib.figure.Figure) and len(fig.axes[0].lines) == 3
    fig = out["fc"].plot()
    assert len(fig.axes) == 2  # the heatmap and its colourbar
    assert len(out["both"].plot().axes) == 2  # one panel per variable
