# The ontology terms brainspec's database grounds its models in, and the CURIE prefixes.
#
# Each term is written with the label its ontology gives it (rdfs:label), checked by hand against
# the ontology's own term pages (QuickGO / AmiGO for GO, the OLS page of CL) in December 2026:
#   GO (Gene Ontology, CC BY 4.0): http://geneontology.org, terms at http://purl.obolibrary.org/obo/GO_<id>
#   CL (Cell Ontology, CC BY 4.0): http://obofoundry.org/ontology/cl, terms at http://purl.obolibrary.org/obo/CL_<id>
# Tests (tests/io/test_tvbo_ontology.py) check that every grounding of the database is listed here,
# so a CURIE enters the database only with its label written next to it.
#
# Identifiers of brainspec's own objects (a database model's `iri`) use the prefix `brainspec:`
# (https://w3id.org/brainspec/, brainspec's namespace; the IRI of the database model JansenRit is
# brainspec:JansenRit). TVB-O's files use `tvbo:` (https://w3id.org/tvbo/, TVB-O's namespace).
prefixes:
  GO: http://purl.obolibrary.org/obo/GO_
  CL: http://purl.obolibrary.org/obo/CL_
  NCIT: http://purl.obolibrary.org/obo/NCIT_
  UBERON: http://purl.obolibrary.org/obo/UBERON_
  tvbo: https://w3id.org/tvbo/
  brainspec: https://w3id.org/brainspec/
terms:
  GO:0007268: chemical synaptic transmission
  GO:0060076: excitatory synapse
  GO:0060077: inhibitory synapse
  GO:0060079: excitatory postsynaptic potential
  GO:0060080: inhibitory postsynaptic potential
  GO:0099536: synaptic signaling
  CL:0000099: interneuron
  CL:0000598: pyramidal neuron
