name: Generic2dOscillator
iri: brainspec:Generic2dOscillator
model_type: phenomenological
description: >-
  TVB's generic two-dimensional oscillator: a fast variable V with a cubic nullcline and a
  slow variable W with a configurable (linear or quadratic) nullcline. Depending on its
  parameters it behaves as FitzHugh-Nagumo, Morris-Lecar-like or other planar excitable and
  oscillatory systems, and it is TVB's default node model. d scales time and tau sets the
  time-scale separation between V and W; network input is scaled by gamma and added to V.
references:
  - >-
    Sanz-Leon P, Knock SA, Spiegler A, Jirsa VK (2015) Mathematical framework for large-scale
    brain network modeling in The Virtual Brain. NeuroImage 111:385-430.
    doi:10.1016/j.neuroimage.2015.01.002
  - >-
    FitzHugh R (1961) Impulses and physiological states in theoretical models of nerve
    membrane. Biophys J 1(6):445-466. doi:10.1016/S0006-3495(61)86902-6
parameters:
  tau: {value: 1.0, domain: {lo: 1.0, hi: 5.0, step: 0.01}, description: "Time-scale separation between V and W (1: none)."}
  I: {value: 0.0, domain: {lo: -5.0, hi: 5.0, step: 0.01}, description: "Baseline shift of the cubic nullcline (external input)."}
  a: {value: -2.0, domain: {lo: -5.0, hi: 5.0, step: 0.01}, description: "Vertical shift of the configurable nullcline."}
  b: {value: -10.0, domain: {lo: -20.0, hi: 15.0, step: 0.01}, description: "Linear slope of the configurable nullcline."}
  c: {value: 0.0, domain: {lo: -10.0, hi: 10.0, step: 0.01}, description: "Parabolic term of the configurable nullcline."}
  d: {value: 0.02, domain: {lo: 0.0001, hi: 1.0, step: 0.0001}, description: "Temporal scale factor of the whole system."}
  e: {value: 3.0, domain: {lo: -5.0, hi: 5.0, step: 0.0001}, description: "Coefficient of the quadratic term of the cubic nullcline."}
  f: {value: 1.0, domain: {lo: -5.0, hi: 5.0, step: 0.0001}, description: "Coefficient of the cubic term of the cubic nullcline."}
  g: {value: 0.0, domain: {lo: -5.0, hi: 5.0, step: 0.5}, description: "Coefficient of the linear term of the cubic nullcline."}
  alpha: {value: 1.0, domain: {lo: -5.0, hi: 5.0, step: 0.0001}, description: "Rate of the feedback from the slow variable to the fast one."}
  beta: {value: 1.0, domain: {lo: -5.0, hi: 5.0, step: 0.0001}, description: "Rate of the feedback from the slow variable to itself."}
  gamma: {value: 1.0, domain: {lo: -1.0, hi: 1.0, step: 0.1}, description: "Scales the input current and the long-range coupling (negative for FitzHugh-Nagumo-like inputs)."}
coupling_inputs:
  c_glob:
    description: Network input (TVB's coupling[0], computed from V); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*V.
state_variables:
  V:
    description: Fast variable (membrane-potential-like).
    equation: d*tau*(alpha*W - f*V**3 + e*V**2 + g*V + gamma*I + gamma*c_glob + local_coupling*V)
    initial_value: 0.0
    domain: {lo: -2.0, hi: 4.0}
    coupling_variable: true
  W:
    description: Slow recovery variable.
    equation: d*(a + b*V + c*V**2 - beta*W)/tau
    initial_value: 0.0
    domain: {lo: -6.0, hi: 6.0}
    variable_of_interest: false
