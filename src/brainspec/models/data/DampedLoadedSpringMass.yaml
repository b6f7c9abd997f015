name: DampedLoadedSpringMass
iri: brainspec:DampedLoadedSpringMass
model_type: generic
description: Spring-mass oscillator with damping and a constant load.
references:
  - >-
    Strogatz SH (2015) Nonlinear Dynamics and Chaos: With Applications to Physics, Biology,
    Chemistry, and Engineering, 2nd edn. CRC Press, Boca Raton. doi:10.1201/9780429492563
parameters:
  k:
    value: 0.0001
    description: Spring stiffness
    unit: N_per_m
  m:
    value: 1.0
    description: Mass
    unit: kg
  c:
    value: 0.006
    description: Damping coefficient
    unit: kg_per_s
  g_eff:
    value: 0.00015
    description: Constant effective load
    unit: m_per_s2
state_variables:
  x:
    description: Displacement from equilibrium
    equation: v
    unit: m
    initial_value: 2.0
    domain: {lo: -2.0, hi: 4.0}
  v:
    description: Velocity
    equation: -(k/m) * x - (c/m) * v + g_eff
    unit: m_per_s
    initial_value: 0.0
    domain: {lo: -0.02, hi: 0.02}
