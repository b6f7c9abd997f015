"""render("jsonld"): a JSON-LD document that a standard library parses and expands to IRIs."""

import json

import pytest

from brainspec import Dynamics, SimulationExperiment

pytestmark = pytest.mark.filterwarnings("ignore:ConjunctiveGraph is deprecated:DeprecationWarning")
rdflib = pytest.importorskip("rdflib", reason="rdflib (the test extra) reads JSON-LD")
RDF = rdflib.RDF
VOCAB = "https://w3id.org/brainspec/vocab/"
OBO = "http://purl.obolibrary.org/obo/"


def _graph(text: str):
    return rdflib.Graph().parse(data=text, format="json-ld")


def test_a_database_model_expands_to_full_iris():
    g = _graph(Dynamics.from_db("JansenRit").render("jsonld"))
    model = rdflib.URIRef("https://w3id.org/brainspec/JansenRit")
    assert (model, RDF.type, rdflib.URIRef(VOCAB + "Dynamics")) in g
    a = rdflib.URIRef("https://w3id.org/brainspec/JansenRit/parameters/A")
    assert (model, rdflib.URIRef(VOCAB + "parameters"), a) in g
    assert (a, rdflib.URIRef(VOCAB + "grounding"), rdflib.URIRef(OBO + "GO_0060079")) in g
    assert (a, rdflib.URIRef(VOCAB + "value"), rdflib.Literal(3.25)) in g
    for s, p, o in g:  # every IRI is absolute: no CURIE is left unexpanded
        for term in (s, p, o):
            if isinstance(term, rdflib.URIRef):
                assert str(term).startswith(("http://", "https://")), term


def test_tvbos_model_keeps_its_iri_label_and_definitions(tvbo_files):
    d = Dynamics.from_yaml(tvbo_files("models")["JansenRit1995.yaml"])
    doc = json.loads(d.render("jsonld"))
    assert doc["@id"] == "tvbo:JansenRit1995"
    g = _graph(json.dumps(doc))
    model = rdflib.URIRef("https://w3id.org/tvbo/JansenRit1995")
    assert (model, rdflib.RDFS.label, rdflib.Literal(d.label)) in g
    jr = Dynamics.from_yaml(tvbo_files("models")["JansenRit.yaml"])
    g = _graph(jr.render("jsonld"))
    b = rdflib.URIRef("https://w3id.org/tvbo/JansenRit/parameters/B")
    assert (b, rdflib.SKOS.definition, rdflib.Literal(jr.parameters["B"].definition)) in g
    y1 = rdflib.URIRef("https://w3id.org/tvbo/JansenRit/state_variables/y1")
    assert (y1, rdflib.URIRef(VOCAB + "grounding"), rdflib.URIRef(OBO + "CL_0000099")) in g


def test_an_experiment_document_holds_its_model_and_coupling():
    exp = SimulationExperiment(
        dynamics="JansenRit",
        coupling="SigmoidalJansenRit",
        iri="brainspec:experiments/jr1",
        label="Jansen-Rit, one node",
    )
    g = _graph(exp.render("jsonld"))
    me = rdflib.URIRef("https://w3id.org/brainspec/experiments/jr1")
    assert (me, RDF.type, rdflib.URIRef(VOCAB + "SimulationExperiment")) in g
    assert (
        me,
        rdflib.URIRef(VOCAB + "dynamics"),
        rdflib.URIRef("https://w3id.org/brainspec/JansenRit"),
    ) in g
    assert (me, rdflib.RDFS.label, rdflib.Literal("Jansen-Rit, one node")) in g


def test_a_coupling_document(tvbo_files):
    from brainspec.render import render
    from brainspec.schema import Coupling

    c = Coupling.from_yaml(tvbo_files("coupling_functions")["Linear.yaml"])
    c.iri = "tvbo:Linear"
    g = _graph(render(c, "jsonld"))
    a = rdflib.URIRef("https://w3id.org/tvbo/Linear/parameters/a")
    assert (a, rdflib.URIRef(VOCAB + "value"), rdflib.Literal(0.00390625)) in g
