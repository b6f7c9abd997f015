"""Ontology fields (iri, label, definition, grounding): kept, shown, checked against the table."""

import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.models import list_models
from brainspec.models.ontology import iri, label, prefixes, terms
from brainspec.schema import Coupling


def test_every_database_model_has_its_iri_and_only_groundings_of_the_table():
    known = terms()
    for name in list_models():
        d = Dynamics.from_db(name)
        assert d.iri == f"brainspec:{name}"
        entries = [d, *d.parameters.values(), *d.state_variables.values()]
        for entry in entries:
            for curie in entry.grounding:
                assert curie in known, f"{name}: {curie} is not in ontology_terms.yaml"


def test_the_table_holds_the_labels_its_terms_claim():
    assert label("GO:0060079") == "excitatory postsynaptic potential"
    assert label("GO:0060080") == "inhibitory postsynaptic potential"
    assert label("CL:0000598") == "pyramidal neuron"
    for curie in terms():
        prefix = curie.split(":")[0]
        assert prefix in prefixes()
        assert iri(curie).startswith("http://purl.obolibrary.org/obo/")
    jr = Dynamics.from_db("JansenRit")
    assert jr.parameters["A"].grounding == ["GO:0060079"]
    assert jr.parameters["B"].grounding == ["GO:0060080"]


def test_ontology_fields_survive_yaml_round_trips():
    d = Dynamics(
        name="Decay",
        iri="tvbo:Decay",
        label="Exponential decay",
        definition="A first-order linear decay.",
        grounding=["NCIT:C25295"],
        parameters={
            "a": {
                "value": 0.5,
                "definition": "The rate.",
                "grounding": ["GO:0060079"],
                "iri": "x:a",
            }
        },
        state_variables={"x": {"equation": "-a*x", "label": "x", "grounding": ["CL:0000598"]}},
    )
    again = Dynamics.from_yaml(d.render("yaml"))
    assert again == d
    c = Coupling(name="Linear", iri="tvbo:Linear", grounding=["GO:0007268"], definition="linear")
    assert Coupling.model_validate(c.to_data()) == c
    exp = SimulationExperiment(dynamics=d, iri="brainspec:exp1", label="one run")
    back = SimulationExperiment.from_yaml(exp.render("yaml"))
    assert (back.iri, back.label, back.dynamics.iri) == ("brainspec:exp1", "one run", "tvbo:Decay")


def test_a_grounding_must_be_a_curie():
    with pytest.raises(SpecError, match="'EPSP' is not a CURIE"):
        Dynamics(grounding=["EPSP"])


def test_the_markdown_report_links_groundings_to_their_purls():
    text = Dynamics.from_db("JansenRit").render("markdown")
    assert "[GO:0060079](http://purl.obolibrary.org/obo/GO_0060079)" in text
    assert "excitatory postsynaptic potential" in text
    assert "IRI: [brainspec:JansenRit](https://w3id.org/brainspec/JansenRit)" in text


def test_tvbos_groundings_are_kept_even_outside_the_table(tvbo_files):
    jr = Dynamics.from_yaml(tvbo_files("models")["JansenRit.yaml"])
    assert jr.state_variables["y1"].grounding == ["CL:0000099", "GO:0060076", "GO:0060079"]
    assert "[CL:0000099](http://purl.obolibrary.org/obo/CL_0000099) (interneuron)" in jr.render(
        "markdown"
    )
