"""Ontology metadata of a specification: ``iri``, ``label``, ``definition``, ``grounding``.

Models, their parameters and state variables, couplings and experiments may say what they are
in the terms of an ontology (TVB-O writes them so): ``iri`` is the object's own identifier (a
CURIE such as ``tvbo:JansenRit`` or a full IRI), ``label`` a human-readable name, ``definition``
a longer text than ``description``, and ``grounding`` a list of CURIEs of ontology terms the
object stands for (``GO:0060079``, "excitatory postsynaptic potential"). Only their form is
checked here; :mod:`brainspec.render.jsonld` expands them to IRIs and
``brainspec/models/ontology_terms.yaml`` lists the terms the database uses with their labels.

Examples
--------
>>> from brainspec.schema import Parameter
>>> Parameter(value=3.25, grounding=["GO:0060079"]).grounding
['GO:0060079']
>>> Parameter(value=3.25, grounding=["excitatory"])
Traceback (most recent call last):
...
brainspec.errors.SpecError: Parameter.grounding[0]: 'excitatory' is not a CURIE
  hint: write PREFIX:ID, e.g. GO:0060079
"""

from __future__ import annotations

import re
from typing import Annotated

from pydantic import AfterValidator

from brainspec.errors import SpecError

__all__ = ["CURIE", "Curie", "Iri"]

#: a compact IRI: a prefix, a colon and a local identifier without spaces
CURIE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]*:[^\s]+$")


def _curie(value: str) -> str:
    if not CURIE.match(value):
        raise SpecError(f"{value!r} is not a CURIE", hint="write PREFIX:ID, e.g. GO:0060079")
    return value


def _iri(value: str) -> str:
    if not value.strip() or any(c.isspace() for c in value):
        raise SpecError(
            f"{value!r} is not an IRI",
            hint="write a CURIE such as tvbo:JansenRit or a full IRI without spaces",
        )
    return value


#: a CURIE such as ``GO:0060079`` (checked for its form)
Curie = Annotated[str, AfterValidator(_curie)]
#: an IRI or a CURIE without spaces
Iri = Annotated[str, AfterValidator(_iri)]
