name: Epileptor
iri: brainspec:Epileptor
model_type: phenomenological
description: >-
  The Epileptor: a phenomenological model of the onset, time course and offset of epileptic
  seizures. A fast subsystem (x1, y1) produces the fast discharges, a second subsystem
  (x2, y2) the spike-and-wave events, and the slow permittivity variable z drives the
  alternation between interictal and ictal states through a saddle-node bifurcation at onset
  and a homoclinic bifurcation at offset; g is a low-pass filter coupling the two
  populations. x0 sets the excitability (the epileptogenicity of a region). This is TVB's
  formulation, in which tt rescales time and Kvf, Ks and Kf weight the network coupling on
  the very fast, slow and fast time scales; modification = 1 replaces the linear influence of
  x1 on z by a sigmoid. The local field potential is x2 - x1.
references:
  - >-
    Jirsa VK, Stacey WC, Quilichini PP, Ivanov AI, Bernard C (2014) On the nature of seizure
    dynamics. Brain 137(8):2210-2230. doi:10.1093/brain/awu133
  - >-
    Proix T, Bartolomei F, Guye M, Jirsa VK (2017) Individual brain structure and modelling
    predict seizure propagation. Brain 140(3):641-654. doi:10.1093/brain/awx004
parameters:
  a: {value: 1.0, description: "Coefficient of the cubic term in the first state variable."}
  b: {value: 3.0, description: "Coefficient of the squared term in the first state variable."}
  c: {value: 1.0, description: "Additive coefficient for the second state variable (y0 in Jirsa et al. 2014)."}
  d: {value: 5.0, description: "Coefficient of the squared term in the second state variable."}
  r:
    value: 0.00035
    domain: {lo: 0.0, hi: 0.001, step: 5.0e-05}
    description: Temporal scaling of the slow variable z (1/tau0 in Jirsa et al. 2014).
  s: {value: 4.0, description: "Linear coefficient in the third state variable."}
  x0:
    value: -1.6
    domain: {lo: -3.0, hi: -1.0, step: 0.1}
    description: Epileptogenicity parameter (excitability of the region).
  Iext:
    value: 3.1
    domain: {lo: 1.5, hi: 5.0, step: 0.1}
    description: External input current to the first population.
  slope:
    value: 0.0
    domain: {lo: -16.0, hi: 6.0, step: 0.1}
    description: Linear coefficient in the first state variable.
  Iext2:
    value: 0.45
    domain: {lo: 0.0, hi: 1.0, step: 0.05}
    description: External input current to the second population.
  tau: {value: 10.0, description: "Temporal scaling coefficient in the fifth state variable."}
  aa: {value: 6.0, description: "Linear coefficient in the fifth state variable."}
  bb: {value: 2.0, description: "Linear coefficient of the low-pass excitatory coupling in the fourth state variable."}
  Kvf:
    value: 0.0
    domain: {lo: 0.0, hi: 4.0, step: 0.5}
    description: Coupling scaling on the very fast time scale.
  Kf:
    value: 0.0
    domain: {lo: 0.0, hi: 4.0, step: 0.5}
    description: Coupling scaling on the fast time scale.
  Ks:
    value: 0.0
    domain: {lo: -4.0, hi: 4.0, step: 0.1}
    description: Permittivity coupling, from the fast time scale toward the slow one.
  tt:
    value: 1.0
    domain: {lo: 0.001, hi: 10.0, step: 0.001}
    description: Time scaling of the whole system.
  modification:
    value: 0.0
    domain: {lo: 0.0, hi: 1.0, step: 1.0}
    description: 1 for a nonlinear (sigmoid) influence of x1 on z, 0 (default) for the linear one.
coupling_inputs:
  c_pop1:
    description: Network input computed from x1 (TVB's coupling[0]); 0 without a network.
  c_pop2:
    description: Network input computed from x2 (TVB's coupling[1]); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*x1 to Iext (TVB's local_coupling).
derived_variables:
  lfp:
    equation: x2 - x1
    description: Local field potential of the Epileptor (TVB's variable of interest x2 - x1).
    record: true
  h:
    equation: >-
      where(modification > 0, x0 + 3/(1 + exp(-(x1 + 0.5)/0.1)),
      4*(x1 - x0) + where(z < 0, -0.1*z**7, 0))
    description: Influence of the fast activity on the slow variable z (linear or sigmoidal).
state_variables:
  x1:
    description: Fast excitatory variable of the first population.
    equation: >-
      tt*(y1 - z + Iext + local_coupling*x1 + Kvf*c_pop1
      + where(x1 < 0, -a*x1**2 + b*x1, slope - x2 + 0.6*(z - 4)**2)*x1)
    initial_value: -1.5
    domain: {lo: -2.0, hi: 1.0}
    coupling_variable: true
    variable_of_interest: false
  y1:
    description: Fast recovery variable of the first population.
    equation: tt*(c - d*x1**2 - y1)
    initial_value: -10.0
    domain: {lo: -20.0, hi: 2.0}
    variable_of_interest: false
  z:
    description: Slow permittivity variable.
    equation: tt*r*(h - z + Ks*c_pop1)
    initial_value: 3.5
    domain: {lo: 2.0, hi: 5.0}
  x2:
    description: Fast variable of the second population (spike-and-wave events).
    equation: tt*(-y2 + x2 - x2**3 + Iext2 + bb*g - 0.3*(z - 3.5) + Kf*c_pop2)
    initial_value: -1.0
    domain: {lo: -2.0, hi: 0.0}
    coupling_variable: true
    variable_of_interest: false
  y2:
    description: Recovery variable of the second population.
    equation: tt*(-y2 + where(x2 < -0.25, 0, aa*(x2 + 0.25)))/tau
    initial_value: 0.0
    domain: {lo: 0.0, hi: 2.0}
    variable_of_interest: false
  g:
    description: Low-pass filtered activity of the first population, driving the second.
    equation: -tt*0.01*(g - 0.1*x1)
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
    variable_of_interest: false
