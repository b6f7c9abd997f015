"""The registry of observation kinds: a kind of one's own, given by name or as an object."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.errors import SpecError
from brainspec.observe import KINDS, kind_of, observe, register
from brainspec.schema.observation import Observation


class NodeVariance:
    """A derived kind: the variance over time of each node of its source."""

    name = "test_node_variance"
    needs_period = False
    derived = True

    def default_source(self, observations):
        return next((n for n, o in observations.items() if o.kind == "subsample"), None)

    def compute(self, context, name, observation, source):
        out = source.var("time")
        out.attrs = {"kind": self.name, "source": source.name}
        return out.rename(name)


class Squared:
    """A kind read from the states: the square of the first variable of interest."""

    name = "test_squared"
    needs_period = True
    derived = False

    def compute(self, context, name, observation, source=None):
        _, picked = context.pick(name, context.interest[:1])
        return context.label(name, picked[:, 0] ** 2, ["time", "node"], context.times, {})


@pytest.fixture
def registered():
    kinds = [NodeVariance(), Squared()]
    for kind in kinds:
        register(kind)
    yield kinds
    for kind in kinds:
        KINDS.pop(kind.name)


def _experiment(observations):
    exp = SimulationExperiment(
        dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}),
        network={"number_of_nodes": 2},
    )
    exp.observations = observations
    return exp


def _trace(n=400):
    times = np.arange(1, n + 1) * 1.0
    x = np.stack([np.sin(times / 20.0), 3 * np.cos(times / 7.0)], axis=1)
    return x[:, None, :], times


def test_a_registered_kind_is_computed_after_its_source(registered):
    trace, times = _trace()
    exp = _experiment(
        {
            "var": Observation(kind="test_node_variance"),  # before its source, on purpose
            "sub": Observation(period=2.0),
            "sq": Observation(kind="test_squared", period=1.0),
        }
    )
    out = observe(exp, trace, times, dt=1.0)
    assert list(out) == ["var", "sub", "sq"]
    expected = trace[1::2, 0].var(axis=0)  # the subsample of every 2nd step
    np.testing.assert_allclose(out["var"].data.values, expected, rtol=1e-12)
    assert out["var"].data.attrs["source"] == "sub"
    np.testing.assert_allclose(out["sq"].data.values, trace[:, 0] ** 2)


def test_without_a_default_source_a_derived_kind_reads_the_raw_states(registered):
    trace, times = _trace()
    out = observe(_experiment({"var": Observation(kind="test_node_variance")}), trace, times, 1.0)
    np.testing.assert_allclose(out["var"].data.values, trace[:, 0].var(axis=0), rtol=1e-12)
    assert out["var"].data.attrs["source"] == "raw"


def test_a_kind_object_is_registered_by_the_observation_and_named_in_yaml():
    kind = Squared()
    kind.name = "test_squared_object"
    try:
        obs = Observation(kind=kind, period=1.0)
        assert obs.kind == "test_squared_object" and kind_of(obs.kind) is kind
        exp = _experiment({"sq": obs})
        again = SimulationExperiment.from_yaml(exp.render("yaml"))
        assert again.observations["sq"].kind == "test_squared_object"
        with pytest.raises(SpecError, match="needs a period"):
            Observation(kind="test_squared_object")
    finally:
        KINDS.pop("test_squared_object")


def test_a_taken_name_and_an_incomplete_kind_are_refused(registered):
    other = Squared()
    with pytest.raises(SpecError, match="'test_squared' is taken by Squared"):
        register(other)
    assert register(registered[1]) == "test_squared"  # the same object again is fine
    incomplete = NodeVariance()
    incomplete.name = "test_incomplete"
    incomplete.default_source = None
    with pytest.raises(SpecError, match="and default_source"):
        register(incomplete)
    assert "test_incomplete" not in KINDS


def test_an_unknown_kind_names_the_registered_ones():
    with pytest.raises(SpecError, match="unknown observation kind 'functional_conectivity'") as e:
        Observation(kind="functional_conectivity")
    assert "did you mean 'functional_connectivity'" in str(e.value)
    assert "brainspec.observe.register adds one" in str(e.value)


def test_a_derived_source_must_be_a_time_series(registered):
    trace, times = _trace()
    exp = _experiment(
        {
            "fc": Observation(kind="functional_connectivity"),
            "var": Observation(kind="test_node_variance", source="fc"),
        }
    )
    with pytest.raises(SpecError, match="source 'fc' is itself derived"):
        observe(exp, trace, times, dt=1.0)
