name: Thomas
iri: brainspec:Thomas
model_type: generic
description: >-
  Thomas' cyclically symmetric attractor, x' = sin(y) - b*x (and cyclic permutations): a
  feedback-circuit system with dissipation b. For b = 0.208186 it is chaotic; as b -> 0 it
  becomes "labyrinth chaos", a conservative chaotic walk through a lattice of fixed points.
references:
  - >-
    Thomas R (1999) Deterministic chaos seen in terms of feedback circuits: analysis,
    synthesis, "labyrinth chaos". Int J Bifurcat Chaos 9(10):1889-1905.
    doi:10.1142/S0218127499001383
parameters:
  b: {value: 0.208186, domain: {lo: 0.0, hi: 1.0}, description: "Dissipation."}
state_variables:
  x: {equation: sin(y) - b*x, initial_value: 0.1, domain: {lo: -5.0, hi: 5.0}, description: "First coordinate."}
  y: {equation: sin(z) - b*y, initial_value: 0.0, domain: {lo: -5.0, hi: 5.0}, description: "Second coordinate."}
  z: {equation: sin(x) - b*z, initial_value: 0.0, domain: {lo: -5.0, hi: 5.0}, description: "Third coordinate."}
