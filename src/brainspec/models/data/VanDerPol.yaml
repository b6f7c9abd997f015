name: VanDerPol
iri: brainspec:VanDerPol
model_type: generic
description: >-
  Van der Pol oscillator, x'' - mu*(1 - x**2)*x' + x = 0, in first-order form: a
  self-sustained oscillator with nonlinear damping (negative for |x| < 1, positive outside).
  For every mu > 0 it has a unique stable limit cycle, nearly circular with amplitude 2 for
  small mu and a relaxation oscillation for large mu.
references:
  - >-
    van der Pol B (1926) On "relaxation-oscillations". Lond Edinb Dubl Phil Mag J Sci
    2(11):978-992. doi:10.1080/14786442608564127
parameters:
  mu: {value: 1.0, domain: {lo: 0.0, hi: 10.0}, description: "Strength of the nonlinear damping."}
state_variables:
  x: {equation: y, initial_value: 0.5, domain: {lo: -3.0, hi: 3.0}, description: "Position."}
  y: {equation: mu*(1 - x**2)*y - x, initial_value: 0.0, domain: {lo: -5.0, hi: 5.0}, description: "Velocity."}
