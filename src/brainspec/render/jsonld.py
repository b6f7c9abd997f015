"""A JSON-LD document of a model or an experiment: its data as linked data.

The ``@context`` maps the ontology fields onto standard vocabularies (``label`` ->
``rdfs:label``, ``definition`` -> ``skos:definition``, ``description`` ->
``dcterms:description``, ``references`` -> ``dcterms:references``), every other field
(``grounding`` included, with IRI values) onto brainspec's vocabulary
(``https://w3id.org/brainspec/vocab/``, the ``@vocab``), and declares the CURIE prefixes (GO, CL,
NCIT, UBERON, ``tvbo``, ``brainspec``: :mod:`brainspec.models.ontology`), so that
``GO:0060079`` expands to ``http://purl.obolibrary.org/obo/GO_0060079``. The document's ``@id``
is the model's (or experiment's) ``iri``; its parameters, state variables, ... are nodes of
their own (``<iri>/parameters/<name>``, or their own ``iri``). Matrices are JSON text.

Examples
--------
>>> import json
>>> from brainspec import Dynamics
>>> doc = json.loads(to_jsonld(Dynamics.from_db("JansenRit")))
>>> doc["@id"], doc["@type"], doc["@context"]["GO"]
('brainspec:JansenRit', 'Dynamics', {'@id': 'http://purl.obolibrary.org/obo/GO_', '@prefix': True})
>>> a = next(p for p in doc["parameters"] if p["name"] == "A")
>>> a["@id"], a["grounding"]
('brainspec:JansenRit/parameters/A', ['GO:0060079'])
"""

from __future__ import annotations

import json
from typing import Any

from brainspec.schema.dynamics import NAMED_FIELDS

__all__ = ["VOCAB", "context", "jsonld_data", "to_jsonld"]

#: the IRI of brainspec's vocabulary (the fields of its specifications)
VOCAB = "https://w3id.org/brainspec/vocab/"

_TYPES = {
    "parameters": "Parameter",
    "derived_parameters": "DerivedParameter",
    "functions": "Function",
    "state_variables": "StateVariable",
    "derived_variables": "DerivedVariable",
    "coupling_inputs": "CouplingInput",
}


def context() -> dict[str, Any]:
    """The ``@context``: the CURIE prefixes, the standard vocabularies and brainspec's fields."""
    from brainspec.models.ontology import prefixes

    return {
        "@version": 1.1,
        "@vocab": VOCAB,
        # "@prefix": an OBO namespace ends in "_", which JSON-LD 1.1 expands only so declared
        **{name: {"@id": base, "@prefix": True} for name, base in prefixes().items()},
        "rdfs": "http://www.w3.org/2000/01/rdf-schema#",
        "skos": "http://www.w3.org/2004/02/skos/core#",
        "dcterms": "http://purl.org/dc/terms/",
        "label": "rdfs:label",
        "definition": "skos:definition",
        "description": "dcterms:description",
        "references": "dcterms:references",
        "grounding": {"@id": f"{VOCAB}grounding", "@type": "@id"},
        **{section: {"@container": "@set"} for section in NAMED_FIELDS},
    }


def _plain(value: Any) -> Any:
    """JSON-LD values: mappings as nodes, lists of scalars as sets, nested lists as JSON text."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        if any(isinstance(v, list) for v in value):
            return json.dumps(value)
        return [_plain(v) for v in value]
    return value


def _node(data: dict[str, Any], type_: str, default_id: str | None) -> dict[str, Any]:
    node: dict[str, Any] = {}
    identifier = data.pop("iri", None) or default_id
    if identifier:
        node["@id"] = identifier
    node["@type"] = type_
    node.update(_plain(data))
    return node


def _dynamics(d) -> dict[str, Any]:
    data = d.to_data()
    data.pop("extensions", None)
    own = data.get("iri")
    for section in NAMED_FIELDS:
        entries = data.pop(section, None)
        if entries:
            data[section] = [
                _node(dict(entry), _TYPES[section], f"{own}/{section}/{name}" if own else None)
                for name, entry in entries.items()
            ]
    return _node(data, "Dynamics", None)


def jsonld_data(spec) -> dict[str, Any]:
    """The JSON-LD document of a Dynamics, a Coupling or a SimulationExperiment, as plain data."""
    from brainspec.schema import Coupling, Dynamics

    if isinstance(spec, Dynamics):
        body = _dynamics(spec)
    elif isinstance(spec, Coupling):
        data = spec.to_data()
        data.pop("extensions", None)
        own = data.get("iri")
        if isinstance(data.get("parameters"), dict):
            data["parameters"] = [
                _node(dict(e), "Parameter", f"{own}/parameters/{n}" if own else None)
                for n, e in data["parameters"].items()
            ]
        body = _node(data, "Coupling", None)
    else:
        data = spec.to_data()
        data.pop("extensions", None)
        data.pop("dynamics", None)
        data.pop("model", None)
        own = data.get("iri")
        body = _node(data, "SimulationExperiment", None)
        body["dynamics"] = _dynamics(spec.dynamics)
        if spec.coupling is not None:
            coupling = spec.coupling.to_data()
            coupling.pop("extensions", None)
            body["coupling"] = _node(coupling, "Coupling", f"{own}/coupling" if own else None)
    return {"@context": context(), **body}


def to_jsonld(spec) -> str:
    """The JSON-LD text of a specification (see the module docstring)."""
    return json.dumps(jsonld_data(spec), indent=2, ensure_ascii=False)
