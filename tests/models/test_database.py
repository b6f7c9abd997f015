"""The model database: every model loads, validates, round-trips, has units, runs and is cited."""

from __future__ import annotations

import re

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.registry import available
from brainspec.models import list_models, load_model, overview

from ._evaluate import VectorField

MODELS = list_models()

#: models whose lowering (sympy CSE of the inlined transfer functions) takes minutes today

#: integration step per model for the short runs (default 0.01)
STEP = {
    "HodgkinHuxley": 0.01,
    "BalloonWindkessel": 0.01,
    "KIonEx": 0.001,
    "Epileptor3DStefanescuMcDonald": 0.01,
}


DOI = re.compile(r"(doi:|doi\.org/)?10\.\d{4,9}/\S+", re.IGNORECASE)


def test_there_are_enough_models():
    assert len(MODELS) >= 45


@pytest.mark.parametrize("name", MODELS)
def test_model_is_valid_and_cited(name):
    d = load_model(name)
    assert d.name == name
    d.validate()
    assert d.description and len(d.description) > 40
    assert d.model_type is not None
    assert d.references and all(DOI.search(r) for r in d.references), d.references
    for sv in d.state_variables.values():
        assert sv.domain is not None, sv.name
        assert sv.description, sv.name
    for p in d.parameters.values():
        assert p.description, p.name


@pytest.mark.parametrize("name", MODELS)
def test_model_round_trips_through_yaml(name):
    d = load_model(name)
    text = d.render("yaml")
    assert Dynamics.from_yaml(text).render("yaml") == text


@pytest.mark.parametrize("name", MODELS)
def test_model_units_are_consistent(name):
    assert load_model(name).check_units() == []


def _short_run(name: str, backend: str):
    d = load_model(name)
    exp = SimulationExperiment(dynamics=d)
    dt = STEP.get(name, 0.01)
    exp.integration.step_size = dt
    exp.integration.duration = 100 * dt
    data = exp.run(backend).integration.data
    assert data.shape[0] == 100
    assert np.all(np.isfinite(data.values))


@pytest.mark.parametrize("name", MODELS)
def test_model_runs_100_steps_numpy(name):
    _short_run(name, "numpy")


@pytest.mark.parametrize("backend", [b for b in available() if b != "numpy"])
@pytest.mark.parametrize("name", MODELS)
def test_model_runs_100_steps_compiled(name, backend):
    _short_run(name, backend)


@pytest.mark.parametrize("backend", [b for b in ("numba", "llvm") if b in available()])
@pytest.mark.parametrize("name", MODELS)
def test_model_sweep_in_compiled_blocks_matches_numpy(name, backend):
    """20 members over the first scalar parameter: the vectorised block drivers of numba and
    llvm (and their written-out step) give numpy's numbers for every model."""
    import importlib

    from brainspec.backends import numpy as numpy_backend
    from brainspec.engine.run import make_plan, sweepable_parameters

    engine = importlib.import_module(f"brainspec.backends.{backend}")
    exp = SimulationExperiment(dynamics=load_model(name))
    dt = STEP.get(name, 0.01)
    exp.integration.step_size, exp.integration.duration = dt, 100 * dt
    first = sweepable_parameters(exp)[0]
    base = float(np.ravel(exp.dynamics.parameters[first].value)[0])
    values = base * np.linspace(0.99, 1.01, 20) if base else np.linspace(-0.01, 0.01, 20)
    plan = make_plan(exp, parameter_values={first: values})
    assert 20 >= engine.SERIAL_BELOW  # the block drivers, not the serial one
    with np.errstate(all="ignore"):
        blocks, reference = engine.simulate(plan), numpy_backend.simulate(plan)
    np.testing.assert_array_equal(np.isfinite(blocks), np.isfinite(reference))
    finite = np.isfinite(reference)
    np.testing.assert_allclose(blocks[finite], reference[finite], rtol=1e-9, atol=1e-12)


# -- the database API ------------------------------------------------------------------------


def test_from_db_returns_a_fresh_object():
    a = Dynamics.from_db("JansenRit")
    a.parameters["A"].value = 99.0
    a.state_variables["y0"].initial_value = 5.0
    del a.parameters["B"]
    b = Dynamics.from_db("JansenRit")
    assert b.parameters["A"].value == 3.25
    assert b.state_variables["y0"].initial_value == 0.0
    assert "B" in b.parameters
    assert a is not b


def test_unknown_model_names_close_ones():
    with pytest.raises(SpecError, match=r"unknown model 'JansenRitt'.*did you mean 'JansenRit'"):
        Dynamics.from_db("JansenRitt")
    with pytest.raises(SpecError, match="did you mean 'Lorenz'"):
        Dynamics.from_db("lorenz")


def test_list_db_is_sorted_and_filters():
    names = Dynamics.list_db()
    assert names == sorted(names) == MODELS
    for kind in ("neural_mass", "mean_field", "phenomenological", "spiking", "generic"):
        subset = Dynamics.list_db(model_type=kind)
        assert subset and all(load_model(n).model_type == kind for n in subset)
    with pytest.raises(SpecError):
        Dynamics.list_db(model_type="neural_masss")


def test_workshop_lists():
    assert Dynamics.list_db(model_type="neural_mass")[:8] == [
        "CakanObermayer",
        "Epileptor3DStefanescuMcDonald",
        "GastSchmidtKnosche_SD",
        "GastSchmidtKnosche_SF",
        "Hopfield",
        "JansenRit",
        "JansenRit1995",
        "LarterBreakspear",
    ]
    jansen_rit = Dynamics.from_db("JansenRit")
    assert list(jansen_rit.parameters)[:8] == ["A", "B", "J", "a_1", "a_2", "a_3", "a_4", "a"]
    assert list(jansen_rit.state_variables) == ["y0", "y1", "y2", "y3", "y4", "y5"]


def test_workshop_springs_match_the_notebook(spring, damped_spring):
    for fixture in (spring, damped_spring):
        ours = Dynamics.from_db(fixture.name)
        assert ours.description == fixture.description
        for name, p in fixture.parameters.items():
            assert (ours.parameters[name].value, ours.parameters[name].unit) == (p.value, p.unit)
        for name, sv in fixture.state_variables.items():
            mine = ours.state_variables[name]
            assert (mine.unit, mine.initial_value) == (sv.unit, sv.initial_value)
        point = np.array([[1.5], [0.01]])
        np.testing.assert_allclose(
            VectorField(ours)(point), VectorField(fixture)(point), rtol=1e-15
        )


def test_overview_prints_and_renders():
    table = Dynamics.db_overview()
    assert len(table) == len(MODELS)
    text = str(table)
    lines = text.splitlines()
    assert lines[0].split() == ["name", "type", "states", "parameters", "reference"]
    jr = next(line for line in lines if line.startswith("JansenRit "))
    assert "neural_mass" in jr and "Jansen & Rit 1995" in jr
    assert table._repr_markdown_().startswith("| name | type |")
    assert overview().names() == MODELS


def test_importing_brainspec_does_not_read_the_database():
    import subprocess
    import sys

    code = (
        "import brainspec, brainspec.models as m; "
        "print(m._files.cache_info().currsize, m._file_data.cache_info().currsize)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["0", "0"]


def test_a_registered_model_is_found_by_name_like_a_database_model():
    from brainspec.models import _REGISTERED, register_model

    own = Dynamics(
        name="TestLeakyIntegrator",
        model_type="generic",
        parameters={"tau": {"value": 4.0}},
        state_variables={"x": {"equation": "(1 - x)/tau", "initial_value": 0.0}},
    )
    try:
        assert register_model(own) == "TestLeakyIntegrator"
        assert register_model(own.model_copy(deep=True)) == "TestLeakyIntegrator"
        assert "TestLeakyIntegrator" in list_models()
        assert "TestLeakyIntegrator" in list_models(model_type="generic")
        own.parameters["tau"].value = 1.0  # later edits change nothing registered
        assert Dynamics.from_db("TestLeakyIntegrator").parameters["tau"].value == 4.0
        assert "TestLeakyIntegrator" in [row["name"] for row in overview().rows]
        with pytest.raises(SpecError, match="registered with another definition"):
            register_model(own)
        exp = SimulationExperiment(
            dynamics="TestLeakyIntegrator", integration={"duration": 8.0, "step_size": 0.01}
        )
        x = exp.run(backend="numpy").integration.data.values[-1].ravel()[0]
        assert x == pytest.approx(1 - np.exp(-8.0 / 4.0), rel=1e-6)  # Heun, dt 0.01
    finally:
        _REGISTERED.pop("TestLeakyIntegrator", None)
    with pytest.raises(SpecError, match="unknown model 'TestLeakyIntegrator'"):
        Dynamics.from_db("TestLeakyIntegrator")
    with pytest.raises(SpecError, match="is in brainspec's database"):
        register_model(load_model("Lorenz"))
