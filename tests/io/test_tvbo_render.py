"""render("tvbo") writes TVB-O's dialect; reading it back gives the same specification."""

import pytest

from brainspec import Dynamics
from brainspec.models import list_models
from brainspec.render import render


@pytest.mark.parametrize("name", list_models())
def test_database_models_come_back_from_tvbos_dialect(name):
    d = Dynamics.from_db(name)
    again = Dynamics.from_yaml(d.render("tvbo"))
    assert again.render("yaml") == d.render("yaml")
    assert again.iri == d.iri


def test_tvbos_dialect_spells_expressions_as_sympy_does():
    d = Dynamics(
        name="M",
        state_variables={
            "x": {"equation": "piecewise(x < 0, -x, abs(y))"},
            "y": {"equation": "-y"},
        },
        functions={"f": {"arguments": ["u"], "equation": "u**2"}},
    )
    text = d.render("tvbo")
    assert "Piecewise((-x, x < 0), (Abs(y), True))" in text
    assert "arguments:\n      u: {}" in text
    assert (
        Dynamics.from_yaml(text).state_variables["x"].equation.rhs == "piecewise(x < 0, -x, abs(y))"
    )


def test_tvbos_own_files_come_back_with_what_they_kept(tvbo_files):
    ok = 0
    for name, text in tvbo_files("models").items():
        try:
            d = Dynamics.from_yaml(text)
            d.validate(units="off")
        except Exception:
            continue  # ZerlautAdaptationFirstOrder (see test_tvbo_models.KNOWN_FAILURES)
        again = Dynamics.from_yaml(d.render("tvbo"))
        assert again.render("yaml") == d.render("yaml"), name
        assert again.extensions == d.extensions, name
        ok += 1
    assert ok == 40  # CakanObermayer too: its units are not checked here


def test_tvbos_experiments_and_couplings_come_back(tvbo_files):
    from brainspec import SimulationExperiment
    from brainspec.schema import Coupling

    files = {**tvbo_files("experiments"), **tvbo_files("experiments/bifurcation")}
    files.update(tvbo_files("continuations"))
    back = 0
    for name, text in files.items():
        try:
            exp = SimulationExperiment.from_yaml(text)
            canonical = exp.render("yaml")  # validates the model
        except Exception:
            continue  # the two refused files; Stimulation_Bayesian_Inference's partial model
        again = SimulationExperiment.from_yaml(exp.render("tvbo"))
        assert again.render("yaml") == canonical, name
        back += 1
    assert back == 8
    for name, text in tvbo_files("coupling_functions").items():
        c = Coupling.from_yaml(text)
        assert Coupling.from_yaml(render(c, "tvbo")) == c, name
