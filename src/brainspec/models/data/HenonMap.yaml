name: HenonMap
iri: brainspec:HenonMap
model_type: generic
system_type: discrete
description: >-
  Hénon map x_{n+1} = 1 - a*x_n**2 + y_n, y_{n+1} = b*x_n: a two-dimensional invertible map
  with a strange attractor for a = 1.4, b = 0.3. Its fixed points are
  x* = (-(1 - b) +- sqrt((1 - b)**2 + 4*a))/(2*a), y* = b*x*, both saddles for the defaults.
references:
  - >-
    Hénon M (1976) A two-dimensional mapping with a strange attractor. Commun Math Phys
    50(1):69-77. doi:10.1007/BF01608556
parameters:
  a: {value: 1.4, domain: {lo: 0.0, hi: 1.5}, description: "Nonlinearity."}
  b: {value: 0.3, domain: {lo: -1.0, hi: 1.0}, description: "Contraction (the Jacobian determinant is -b)."}
state_variables:
  x: {equation: 1 - a*x**2 + y, initial_value: 0.0, domain: {lo: -1.5, hi: 1.5}, description: "First coordinate."}
  y: {equation: b*x, initial_value: 0.0, domain: {lo: -0.45, hi: 0.45}, description: "Second coordinate."}
