"""The specification of optimisations: fields, errors, and the YAML round trip."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.schema import FreeParameter, Observation, Optimization, Target


def experiment() -> SimulationExperiment:
    d = Dynamics(
        name="Rate",
        state_variables={"x": {"equation": "(-x + tanh(c))/tau", "coupling_variable": True}},
        parameters={"tau": {"value": 10.0}},
        coupling_inputs={"c": {}},
    )
    exp = SimulationExperiment(
        dynamics=d, network={"number_of_nodes": 2, "weights": [[0, 1], [1, 0]]}, coupling="Linear"
    )
    exp.observations["fc"] = Observation(kind="functional_connectivity")
    return exp


def fit(data=None) -> Optimization:
    return Optimization(
        free_parameters={
            "coupling.a": FreeParameter(value=0.1, lo=0.0, hi=1.0),
            "tau": FreeParameter(value=10.0, transform="log"),
        },
        targets={
            "fc": Target(observation="fc", data=np.array([[1.0, 0.25], [0.25, 1.0]])
                         if data is None else data, loss="rmse", weight=2.0),
        },
        max_steps=5, population=8, seed=3,
    )  # fmt: skip


@pytest.mark.parametrize("data", [None, "hcp:group:fc", "gw:2:fc"])
def test_yaml_round_trip(data):
    exp = experiment()
    exp.optimizations["g"] = fit(data)
    text = exp.render("yaml")
    again = SimulationExperiment.from_yaml(text)
    assert again.render("yaml") == text
    assert again.optimizations["g"] == exp.optimizations["g"]
    assert again.optimizations["g"].name == "g"  # filled from its key, like explorations
    assert not again.extensions  # read as brainspec's own, not as TVB-O's optimizations
    if data is None:
        assert "- - 1.0\n" in text or "[1.0, 0.25]" in text


def test_the_transforms_map_the_search_space_onto_the_bounds():
    p = FreeParameter(value=0.3, lo=0.2, hi=0.8)
    assert p.transform == "sigmoid"
    assert p.from_search(p.to_search(0.3)) == pytest.approx(0.3, abs=1e-15)
    assert p.from_search(-1e6) == 0.2 and p.from_search(1e6) == 0.8
    q = FreeParameter(value=2.0, transform="log")
    assert q.to_search(2.0) == pytest.approx(np.log(2.0)) and q.from_search(-800.0) >= 0.0
    assert FreeParameter(value=1.0, lo=0.0).from_search(-3.0) == 0.0  # identity, clipped
    assert FreeParameter(value=1.0).transform is None


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(value=2.0, lo=0.0, hi=1.0), "value 2.0 must lie strictly between lo"),
        (dict(value=0.5, lo=1.0, hi=0.0), r"lo \(1.0\) must be below hi \(0.0\)"),
        (dict(value=0.5, lo=0.0, transform="sigmoid"), "'sigmoid' needs both lo and hi"),
        (dict(value=0.0, transform="log"), "must be positive with transform 'log'"),
        (dict(value=1.0, transform="tanh"), r"FreeParameter.transform"),
    ],
)
def test_free_parameter_errors_name_the_field(kwargs, message):
    with pytest.raises(SpecError, match=message):
        FreeParameter(**kwargs)


def test_target_errors():
    with pytest.raises(SpecError, match="Target.loss"):
        Target(observation="fc", data=[[1.0]], loss="kl")
    with pytest.raises(SpecError, match="Target.data: data holds values that are not finite"):
        Target(observation="fc", data=[[np.nan]])
    with pytest.raises(SpecError, match="Target.data: data must be a rectangular array"):
        Target(observation="fc", data=[[1.0, 2.0], [1.0]])
    with pytest.raises(SpecError, match="Target.weight"):
        Target(observation="fc", data=[[1.0]], weight=0.0)
    assert Target(observation="fc", data="hcp:101309:fc").reference == ("hcp", "101309", "fc")


def test_optimization_errors():
    with pytest.raises(SpecError, match="free_parameters is empty"):
        Optimization(free_parameters={}, targets={"fc": Target(observation="fc", data=[[1.0]])})
    with pytest.raises(SpecError, match="Optimization.method"):
        Optimization(free_parameters={"a": FreeParameter(value=1.0)},
                     targets={"fc": Target(observation="fc", data=[[1.0]])}, method="simplex")  # fmt: skip
    assert fit().population_size(2) == 8
    one = Optimization(free_parameters={"a": FreeParameter(value=1.0)},
                       targets={"fc": Target(observation="fc", data=[[1.0]])})  # fmt: skip
    assert one.population_size(1) == 4  # 4 + floor(3 ln 1)
    assert one.population_size(80) == 17  # 4 + floor(3 ln 80): a per-node parameter's nodes


def test_a_key_and_its_name_must_agree():
    exp = experiment()
    opt = fit()
    opt.name = "other"
    exp.optimizations["g"] = opt
    with pytest.raises(SpecError, match="entry 'g' has name 'other'"):
        exp.complete()
