name: Roessler
iri: brainspec:Roessler
model_type: generic
description: >-
  Rössler's system, a minimal chaotic flow with a single quadratic nonlinearity: the
  trajectory spirals out in the (x, y) plane and is reinjected by the z variable. With
  a = b = 0.2, c = 5.7 it has a chaotic (spiral-type) attractor.
references:
  - >-
    Rössler OE (1976) An equation for continuous chaos. Phys Lett A 57(5):397-398.
    doi:10.1016/0375-9601(76)90101-8
parameters:
  a: {value: 0.2, domain: {lo: 0.0, hi: 0.5}, description: "Growth rate of the spiral in the (x, y) plane."}
  b: {value: 0.2, domain: {lo: 0.0, hi: 2.0}, description: "Constant input to z."}
  c: {value: 5.7, domain: {lo: 1.0, hi: 20.0}, description: "Threshold of x above which z grows."}
state_variables:
  x: {equation: -y - z, initial_value: 1.0, domain: {lo: -12.0, hi: 12.0}, description: "First coordinate."}
  y: {equation: x + a*y, initial_value: 1.0, domain: {lo: -12.0, hi: 12.0}, description: "Second coordinate."}
  z: {equation: b + z*(x - c), initial_value: 0.0, domain: {lo: 0.0, hi: 25.0}, description: "Third coordinate (reinjection)."}
