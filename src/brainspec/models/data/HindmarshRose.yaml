name: HindmarshRose
iri: brainspec:HindmarshRose
model_type: spiking
description: >-
  Hindmarsh-Rose neuron: a fast two-variable spiking subsystem (membrane potential x and
  recovery y) modulated by a slow adaptation current z, producing spiking, square-wave
  bursting and chaotic bursting. With the classic parameters (r = 0.006, s = 4, x_R = -1.6)
  and I = 3 it bursts.
references:
  - >-
    Hindmarsh JL, Rose RM (1984) A model of neuronal bursting using three coupled first order
    differential equations. Proc R Soc Lond B 221(1222):87-102. doi:10.1098/rspb.1984.0024
parameters:
  a: {value: 1.0, description: "Coefficient of the cubic term of x."}
  b: {value: 3.0, description: "Coefficient of the quadratic term of x."}
  c: {value: 1.0, description: "Constant term of y."}
  d: {value: 5.0, description: "Coefficient of the quadratic term in y."}
  r: {value: 0.006, domain: {lo: 0.0, hi: 0.01}, description: "Time scale of the slow adaptation current."}
  s: {value: 4.0, description: "Strength of the adaptation."}
  x_R: {value: -1.6, description: "Resting potential of the adaptation."}
  I: {value: 3.0, domain: {lo: 0.0, hi: 5.0}, description: "External current."}
coupling_inputs:
  c_glob:
    description: Network input current; 0 without a network.
state_variables:
  x: {equation: y - a*x**3 + b*x**2 - z + I + c_glob, initial_value: -1.6, domain: {lo: -2.0, hi: 2.0}, coupling_variable: true, description: "Membrane potential."}
  y: {equation: c - d*x**2 - y, initial_value: -10.0, domain: {lo: -15.0, hi: 1.0}, description: "Recovery (spiking) variable."}
  z: {equation: r*(s*(x - x_R) - z), initial_value: 2.0, domain: {lo: 1.0, hi: 4.0}, description: "Slow adaptation current."}
