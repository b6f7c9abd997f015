"""Observations fed piece by piece equal those of the whole trace at once."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import xarray as xr

from brainspec import Dynamics, SimulationExperiment
from brainspec.errors import SpecError
from brainspec.observe import KINDS, observe, register
from brainspec.observe.stream import ObservationStream
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation

DT = 0.5


def experiment(n_nodes=3):
    exp = SimulationExperiment(
        dynamics=Dynamics(state_variables={"x": {"equation": "-x"}, "y": {"equation": "-y"}}),
        network={"number_of_nodes": n_nodes},
    )
    exp.observations = {
        "raw": Observation(kind="raw"),
        "sub": Observation(period=1.5, variables=["x", "y"]),
        "avg": Observation(kind="temporal_average", period=3.5),
        "bold": Observation(
            kind="bold",
            period=50.0,
            expression="x + 0.5",
            parameters={"warmup": Parameter(value=0.0)},
        ),
        "fc": Observation(kind="functional_connectivity", source="sub"),
        "fc_bold": Observation(kind="functional_connectivity"),
    }
    return exp


def trace(n=2000, n_nodes=3, batch=2, seed=0):
    rng = np.random.default_rng(seed)
    values = np.cumsum(rng.standard_normal((n, 2, n_nodes, batch)), axis=0) * 0.05
    return values, (np.arange(n) + 1) * DT


@pytest.mark.parametrize("cuts", [[1], [7, 8, 700], list(range(0, 2000, 333))])
def test_pieces_give_the_observations_of_the_whole_trace(cuts):
    exp = experiment()
    values, times = trace()
    whole = observe(exp, values, times, DT)
    stream = ObservationStream(exp, DT, n_nodes=3)
    edges = [0, *[c for c in cuts if 0 < c < len(times)], len(times)]
    for a, b in itertools.pairwise(edges):
        stream(a, values[a:b])
    pieces = stream.finish()
    assert list(pieces) == list(whole) and not stream.failures
    for name, result in whole.items():
        xr.testing.assert_identical(pieces[name], result.data)


def test_a_transient_shifts_the_times_of_the_rows():
    exp = experiment()
    exp.observations = {"sub": Observation(period=1.0)}
    values, _ = trace(n=10)
    stream = ObservationStream(exp, DT, n_nodes=3, transient_steps=4)
    stream(0, values)
    assert stream.finish()["sub"]["time"].values.tolist() == [3.0, 4.0, 5.0, 6.0, 7.0]


class Peak:
    """A kind without a stream: computed once on the whole trace."""

    name = "test_peak"
    needs_period = False
    derived = False

    def compute(self, context, name, observation, source=None):
        _, picked = context.pick(name, context.interest[:1])
        return context.label(name, picked.max(axis=0, keepdims=True)[:, 0], ["time", "node"],
                             context.times[-1:], {})  # fmt: skip


def test_a_kind_without_a_stream_sees_the_whole_trace():
    register(Peak())
    try:
        exp = experiment()
        exp.observations = {"peak": Observation(kind="test_peak")}
        values, _times = trace()
        stream = ObservationStream(exp, DT, n_nodes=3)
        stream(0, values[:5])
        stream(5, values[5:])
        np.testing.assert_array_equal(stream.finish()["peak"].values[0], values[:, 0].max(axis=0))
    finally:
        KINDS.pop("test_peak")


def test_a_failure_is_reported_or_raised_when_strict():
    exp = experiment()
    exp.observations["fc"].parameters = {"discard": Parameter(value=1e6)}
    values, times = trace()
    stream = ObservationStream(exp, DT, n_nodes=3)
    stream(0, values)
    done = stream.finish()
    assert "fc" not in done and "fc_bold" in done
    assert "leaves 0 of" in stream.failures["fc"] and "shorter discard" in stream.failures["fc"]
    with pytest.raises(SpecError, match="discarding"):
        observe(exp, values, times, DT)


def test_a_derived_observation_of_a_failed_source_fails_with_it():
    exp = experiment()
    exp.observations["bold"].expression = "-50*(x + 10)"  # drives the hemodynamics negative
    values, _ = trace()
    stream = ObservationStream(exp, DT, n_nodes=3)
    stream(0, values)
    done = stream.finish()
    assert "no hemodynamic steady state" in stream.failures["bold"]
    assert "source 'bold' could not be computed" in stream.failures["fc_bold"]
    assert {"raw", "sub", "avg", "fc"} == set(done)


def test_mistakes_in_the_specification_are_raised_before_any_row():
    exp = experiment()
    exp.observations["sub"].variables = ["x", "z"]
    with pytest.raises(SpecError, match="unknown variable 'z'"):
        ObservationStream(exp, DT, n_nodes=3)
    exp = experiment()
    exp.observations["bold"].parameters = {"tau_0": Parameter(value=1.0)}
    with pytest.raises(SpecError, match="observation 'bold': unknown BOLD parameter 'tau_0'"):
        ObservationStream(exp, DT, n_nodes=3)
