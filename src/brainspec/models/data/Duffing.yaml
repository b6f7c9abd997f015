name: Duffing
iri: brainspec:Duffing
model_type: generic
autonomous: false
description: >-
  Forced Duffing oscillator, x'' + delta*x' + alpha*x + beta*x**3 = gamma*cos(omega*t), in
  first-order form: a damped oscillator with a cubic (hardening or, with alpha < 0, double-well)
  restoring force, driven periodically. The defaults (double well, delta = 0.3,
  gamma = 0.5, omega = 1.2) give a chaotic response. Time t enters the forcing, so the system
  is not autonomous.
references:
  - >-
    Kovacic I, Brennan MJ (eds) (2011) The Duffing Equation: Nonlinear Oscillators and their
    Behaviour. Wiley, Chichester. doi:10.1002/9780470977859
  - >-
    Guckenheimer J, Holmes P (1983) Nonlinear Oscillations, Dynamical Systems, and
    Bifurcations of Vector Fields. Springer, New York. doi:10.1007/978-1-4612-1140-2
parameters:
  delta: {value: 0.3, domain: {lo: 0.0, hi: 1.0}, description: "Damping coefficient."}
  alpha: {value: -1.0, domain: {lo: -2.0, hi: 2.0}, description: "Linear stiffness (negative: double well)."}
  beta: {value: 1.0, domain: {lo: 0.0, hi: 5.0}, description: "Cubic stiffness."}
  gamma: {value: 0.5, domain: {lo: 0.0, hi: 2.0}, description: "Amplitude of the periodic forcing."}
  omega: {value: 1.2, domain: {lo: 0.0, hi: 5.0}, description: "Angular frequency of the forcing."}
state_variables:
  x: {equation: y, initial_value: 1.0, domain: {lo: -2.0, hi: 2.0}, description: "Position."}
  y: {equation: -delta*y - alpha*x - beta*x**3 + gamma*cos(omega*t), initial_value: 0.0, domain: {lo: -2.0, hi: 2.0}, description: "Velocity."}
