"""The specification classes: construction, validation on assignment, names, JSON schema."""

from __future__ import annotations

import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.schema import (
    Equation,
    Exploration,
    ExplorationAxis,
    Function,
    Integration,
    Network,
    Parameter,
    Range,
    StateVariable,
)


def test_dict_input_fills_names_and_lhs(spring):
    assert spring.state_variables["x"].name == "x"
    assert spring.parameters["k"].name == "k"
    assert spring.state_variables["x"].equation.lhs == "Derivative(x, t)"
    assert spring.state_variables["v"].equation.rhs == "-(k/m) * x"


def test_objects_and_dicts_give_the_same_model(spring):
    objects = Dynamics(
        name="SpringMass",
        description=spring.description,
        state_variables={
            "x": StateVariable(
                description="Displacement from equilibrium",
                unit="m",
                equation=Equation(rhs="v"),
                initial_value=2.0,
            ),
            "v": StateVariable(
                description="Velocity",
                unit="m_per_s",
                equation=Equation(rhs="-(k/m) * x"),
                initial_value=0.0,
            ),
        },
        parameters={
            "k": Parameter(description="Spring stiffness", unit="N_per_m", value=0.0001),
            "m": Parameter(description="Mass", unit="kg", value=1.0),
        },
    )
    assert objects.to_data() == spring.to_data()


def test_assignment_is_validated(spring):
    with pytest.raises(SpecError, match=r"Parameter 'k'\.value: input should be a valid number"):
        spring.parameters["k"].value = "stiff"
    with pytest.raises(SpecError, match="initial_value"):
        spring.state_variables["x"].initial_value = float("nan")
    spring.state_variables["x"].domain = Range(lo=-5, hi=5)
    assert spring.state_variables["x"].domain.hi == 5.0


def test_errors_are_value_errors_naming_the_field():
    with pytest.raises(ValueError, match=r"StateVariable 'x'\.record"):
        StateVariable(name="x", record="maybe")
    with pytest.raises(SpecError, match=r"Parameter\.units: unknown field \(did you mean 'unit'"):
        Parameter(value=1.0, units="kg")


def test_a_misplaced_field_says_where_it_belongs():
    from brainspec.schema import Network

    with pytest.raises(SpecError, match=r"conduction_speed: not a field: .*parameters="):
        Network(conduction_speed=3.0)


def test_key_and_name_must_agree():
    with pytest.raises(SpecError, match="entry 'k' has name 'q'"):
        Dynamics(parameters={"k": {"name": "q", "value": 1.0}})


def test_experiment_holds_the_dynamics_object(spring):
    exp = SimulationExperiment(dynamics=spring)
    assert exp.dynamics is spring
    exp.dynamics.state_variables["x"].initial_value = -2.0
    assert spring.state_variables["x"].initial_value == -2.0


def test_experiment_defaults_match_the_reference(spring):
    exp = SimulationExperiment(dynamics=spring)
    assert exp.integration.method == "Heun"
    assert exp.integration.step_size == 0.01220703125
    assert exp.integration.time_scale is None  # the model's time unit
    assert exp.time_unit() == "s"  # the spring's units: m and m/s
    assert exp.network.parameters["conduction_speed"].value == 3.0
    assert [n.label for n in exp.network.nodes] == ["node_0"]


def test_integration_rejects_bad_values():
    with pytest.raises(SpecError, match="step_size"):
        Integration(step_size=0)
    with pytest.raises(SpecError, match="unknown integration method 'huen'"):
        Integration(method="huen")
    with pytest.raises(SpecError, match="does not match method"):
        Integration.model_validate({"method": "Euler", "number_of_stages": 2})


def test_network_node_count_must_match():
    with pytest.raises(SpecError, match="number_of_nodes is 2"):
        Network(number_of_nodes=2, nodes=[{"id": 0}])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"lo": 1, "hi": 0}, "greater than hi"),
        ({"lo": 0, "hi": 1, "n": 3, "step": 0.5}, "either n or step"),
        ({"lo": 0, "hi": 1, "n": 3, "log_scale": True}, "log_scale needs lo > 0"),
        ({"lo": 0, "hi": 1, "n": 0}, "n"),
    ],
)
def test_range_checks(kwargs, match):
    with pytest.raises(SpecError, match=match):
        Range(**kwargs)


def test_range_values():
    assert Range(lo=0, hi=1, step=0.25).values() == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert Range(lo=1e-2, hi=1e2, n=5, log_scale=True).values() == pytest.approx(
        [1e-2, 1e-1, 1.0, 1e1, 1e2]
    )


def test_exploration_axis_needs_one_target_and_one_value_source():
    with pytest.raises(SpecError, match="exactly one of parameter, state_variable or integration"):
        ExplorationAxis(explored_values=[1.0])
    with pytest.raises(SpecError, match="exactly one of parameter, state_variable or integration"):
        ExplorationAxis(parameter="m", integration="step_size", explored_values=[1.0])
    with pytest.raises(SpecError, match="exactly one of explored_values or domain"):
        ExplorationAxis(parameter="m")
    exp = Exploration(
        name="e",
        space=[
            ExplorationAxis(parameter="m", explored_values=[1, 2]),
            ExplorationAxis(state_variable="x", domain=Range(lo=0, hi=1, n=2)),
        ],
        mode="zip",
    )
    assert [a.target for a in exp.axes] == ["m", "x"]


def test_json_schema_of_every_class():
    schema = SimulationExperiment.model_json_schema()
    for name in ("Dynamics", "StateVariable", "Parameter", "Range", "Integration", "Network"):
        assert name in schema["$defs"]
    assert "state_variables" in Dynamics.model_json_schema()["properties"]
    assert Function.model_json_schema()["required"] == ["arguments", "equation"]


def test_equation_from_text_and_blank_rhs():
    assert StateVariable(equation="v").equation.rhs == "v"
    with pytest.raises(SpecError, match="rhs is empty"):
        Equation(rhs="  ")
