"""The ontology terms of the database and the CURIE prefixes (``ontology_terms.yaml``).

A grounding is a CURIE (``GO:0060079``) of an ontology term; :func:`iri` expands it to the term's
IRI (for OBO ontologies its PURL), :func:`label` gives the label the table records for it (each
checked by hand against the ontology, see the file's header). Database models are identified as
``brainspec:<Name>`` (:func:`model_iri`); TVB-O's files use ``tvbo:<Name>``.

Examples
--------
>>> iri("GO:0060079")
'http://purl.obolibrary.org/obo/GO_0060079'
>>> label("GO:0060079")
'excitatory postsynaptic potential'
>>> model_iri("JansenRit"), iri("brainspec:JansenRit")
('brainspec:JansenRit', 'https://w3id.org/brainspec/JansenRit')
>>> iri("XYZ:1")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown CURIE prefix 'XYZ' in 'XYZ:1'
  hint: known prefixes: CL, GO, NCIT, UBERON, brainspec, tvbo
"""

from __future__ import annotations

import functools
from importlib import resources

from brainspec.errors import SpecError

__all__ = ["iri", "label", "model_iri", "prefixes", "terms"]


@functools.cache
def _table() -> dict:
    from brainspec.io.yaml import load_yaml

    text = resources.files("brainspec.models").joinpath("ontology_terms.yaml").read_text("utf-8")
    return load_yaml(text, "ontology_terms.yaml")[0]


def prefixes() -> dict[str, str]:
    """``{prefix: IRI it stands for}`` (a copy)."""
    return dict(_table()["prefixes"])


def terms() -> dict[str, str]:
    """``{CURIE: label}`` of every term the database grounds in (a copy)."""
    return dict(_table()["terms"])


def iri(curie: str) -> str:
    """The full IRI of a CURIE (a full IRI stays as it is)."""
    if curie.startswith(("http://", "https://", "urn:")):
        return curie
    prefix, _, local = curie.partition(":")
    known = _table()["prefixes"]
    if prefix not in known:
        raise SpecError(
            f"unknown CURIE prefix '{prefix}' in '{curie}'",
            hint="known prefixes: " + ", ".join(sorted(known)),
        )
    return known[prefix] + local


def label(curie: str) -> str | None:
    """The label of a term of the table, or None for a term it does not list."""
    return _table()["terms"].get(curie)


def model_iri(name: str) -> str:
    """The IRI of a database model: ``brainspec:<name>``."""
    return f"brainspec:{name}"
