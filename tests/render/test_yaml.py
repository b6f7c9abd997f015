"""YAML rendering matches the workshop notebook and round-trips losslessly."""

from __future__ import annotations

import textwrap
from pathlib import Path

from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis, Noise, Range

HERE = Path(__file__).parent


def test_spring_yaml_is_the_notebook_text(spring):
    assert spring.render("yaml") == (HERE / "notebook_spring.yaml").read_text()


def test_experiment_yaml_is_the_notebook_text(spring):
    """The notebook's text but one word: its ``time_scale: ms`` is ``s`` here, because the
    spring's units (m, m/s) put its time in seconds (tvbo wrote ms whatever the model)."""
    exp = SimulationExperiment(dynamics=spring)
    exp.integration.duration = 900.0
    exp.integration.step_size = 1.0
    expected = "id: 1\nmodel: SpringMass\ndynamics:\n"
    expected += textwrap.indent((HERE / "notebook_spring.yaml").read_text(), "  ")
    expected += (HERE / "notebook_experiment_tail.yaml").read_text()
    assert exp.render("yaml") == expected


def test_damped_spring_canonical_rhs(damped_spring):
    text = damped_spring.render("yaml")
    assert "rhs: g_eff - c*v/m - k*x/m" in text


def test_round_trip_dynamics(damped_spring):
    text = damped_spring.render("yaml")
    again = Dynamics.from_yaml(text)
    assert again.render("yaml") == text


def test_round_trip_experiment_with_everything(damped_spring):
    damped_spring.state_variables["x"].domain = Range(lo=-5, hi=5, enforce="clamp")
    damped_spring.model_type = "phenomenological"
    damped_spring.references = ["A. Author (2020). A spring. doi:10/xyz"]
    exp = SimulationExperiment(dynamics=damped_spring)
    exp.integration.method = "RK4"
    exp.integration.noise = Noise(intensity={"v": 0.01}, seed=3)
    exp.explorations["mass_sweep"] = Exploration(
        space=ExplorationAxis(parameter="m", explored_values=[0.5, 1.0, 2.0])
    )
    text = exp.render("yaml")
    again = SimulationExperiment.from_yaml(text)
    assert again.render("yaml") == text
    assert again.explorations["mass_sweep"].name == "mass_sweep"
    assert again.integration.noise.intensity == {"v": 0.01}
    assert "number_of_stages: 4" in text


def test_round_trip_through_a_file(tmp_path, spring):
    path = tmp_path / "spring.yaml"
    path.write_text(spring.render("yaml"))
    assert Dynamics.from_yaml(path).render("yaml") == spring.render("yaml")
    assert Dynamics.from_yaml(str(path)).name == "SpringMass"


def test_functions_and_derived_quantities_round_trip():
    d = Dynamics(
        name="Sig",
        state_variables={"y": {"equation": "S(y) - y/tau + where(y > 0, 1, 0)"}},
        parameters={"tau": {"value": 2.0}, "r": {"value": 0.56}},
        derived_parameters={"rate": {"equation": "1/tau"}},
        derived_variables={"z": {"equation": "rate*y"}},
        functions={"S": {"arguments": ["u"], "equation": "1/(1 + exp(-r*u))"}},
    )
    text = d.render("yaml")
    assert Dynamics.from_yaml(text).render("yaml") == text
