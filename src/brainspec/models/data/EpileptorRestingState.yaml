name: EpileptorRestingState
iri: brainspec:EpileptorRestingState
model_type: phenomenological
description: >-
  The Epileptor extended with a resting-state subsystem (Courtiol et al. 2020): the six
  Epileptor variables (x1, y1, z, x2, y2, g) generate seizures, and a Generic2dOscillator-type
  pair (x_rs, y_rs) generates the background activity of a region, so that interictal resting
  state functional connectivity and seizures can be simulated in one model. The observed
  signal mixes both: p*(x2 - x1) + (1 - p)*x_rs. Coupling enters the Epileptor through x1
  (Kvf, Ks), x2 (Kf) and the resting-state subsystem through x_rs (K_rs).
references:
  - >-
    Courtiol J, Guye M, Bartolomei F, Petkoski S, Jirsa VK (2020) Dynamical mechanisms of
    interictal resting-state functional connectivity in epilepsy. J Neurosci
    40(29):5572-5588. doi:10.1523/JNEUROSCI.0905-19.2020
  - >-
    Jirsa VK, Stacey WC, Quilichini PP, Ivanov AI, Bernard C (2014) On the nature of seizure
    dynamics. Brain 137(8):2210-2230. doi:10.1093/brain/awu133
parameters:
  a: {value: 1.0, description: "Coefficient of the cubic term in x1."}
  b: {value: 3.0, description: "Coefficient of the squared term in x1."}
  c: {value: 1.0, description: "Additive coefficient for y1 (y0 in Jirsa et al. 2014)."}
  d: {value: 5.0, description: "Coefficient of the squared term in y1."}
  r:
    value: 0.00035
    domain: {lo: 0.0, hi: 0.001, step: 5.0e-05}
    description: Temporal scaling of z (1/tau0 in Jirsa et al. 2014).
  s: {value: 4.0, description: "Linear coefficient in z."}
  x0:
    value: -1.6
    domain: {lo: -3.0, hi: -1.0, step: 0.1}
    description: Epileptogenicity parameter.
  Iext:
    value: 3.1
    domain: {lo: 1.5, hi: 5.0, step: 0.1}
    description: External input current to the first population (x1, y1).
  slope:
    value: 0.0
    domain: {lo: -16.0, hi: 6.0, step: 0.1}
    description: Linear coefficient in x1.
  Iext2:
    value: 0.45
    domain: {lo: 0.0, hi: 1.0, step: 0.05}
    description: External input current to the second population (x2, y2).
  tau: {value: 10.0, description: "Temporal scaling coefficient in y2."}
  aa: {value: 6.0, description: "Linear coefficient in y2."}
  bb: {value: 2.0, description: "Linear coefficient of the low-pass excitatory coupling in x2."}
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
    description: Permittivity coupling, from the very fast time scale toward the slow one.
  tt:
    value: 1.0
    domain: {lo: 0.001, hi: 10.0, step: 0.001}
    description: Time scaling of the Epileptor.
  tau_rs:
    value: 1.0
    domain: {lo: 1.0, hi: 5.0, step: 0.01}
    description: Temporal scaling coefficient of the resting-state subsystem (x_rs, y_rs).
  I_rs:
    value: 0.0
    domain: {lo: -5.0, hi: 5.0, step: 0.01}
    description: External input current to the resting-state subsystem.
  a_rs:
    value: -2.0
    domain: {lo: -5.0, hi: 5.0, step: 0.01}
    description: Vertical shift of the configurable nullcline in y_rs.
  b_rs:
    value: -10.0
    domain: {lo: -20.0, hi: 15.0, step: 0.01}
    description: Linear coefficient of y_rs.
  d_rs:
    value: 0.02
    domain: {lo: 0.0001, hi: 1.0, step: 0.0001}
    description: Temporal scaling of the whole resting-state subsystem.
  e_rs:
    value: 3.0
    domain: {lo: -5.0, hi: 5.0, step: 0.0001}
    description: Coefficient of the squared term in x_rs.
  f_rs:
    value: 1.0
    domain: {lo: -5.0, hi: 5.0, step: 0.0001}
    description: Coefficient of the cubic term in x_rs.
  alpha_rs:
    value: 1.0
    domain: {lo: -5.0, hi: 5.0, step: 0.0001}
    description: Rate of the feedback from the slow variable y_rs to the fast variable x_rs.
  beta_rs:
    value: 1.0
    domain: {lo: -5.0, hi: 5.0, step: 0.0001}
    description: Rate of the feedback from y_rs to itself.
  gamma_rs:
    value: 1.0
    domain: {lo: -1.0, hi: 1.0, step: 0.1}
    description: Scales the input current I_rs and the long-range coupling of the resting-state subsystem.
  K_rs:
    value: 1.0
    domain: {lo: 0.0, hi: 10.0, step: 0.001}
    description: Coupling scaling of the resting-state subsystem.
  p:
    value: 0.0
    domain: {lo: -1.0, hi: 1.0, step: 0.1}
    description: Weight of the Epileptor signal in the mixed output p*(x2 - x1) + (1 - p)*x_rs.
coupling_inputs:
  c_pop1:
    description: Network input computed from x1 (TVB's coupling[0]); 0 without a network.
  c_pop2:
    description: Network input computed from x2 (TVB's coupling[1]); 0 without a network.
  c_pop3:
    description: Network input computed from x_rs (TVB's coupling[2]); 0 without a network.
  local_coupling:
    description: Local coupling strength (multiplies x1 in the x1 equation and x_rs in the x_rs equation).
derived_variables:
  output:
    equation: p*(x2 - x1) + (1 - p)*x_rs
    description: Mixed signal of the Epileptor and the resting-state subsystem.
    record: true
state_variables:
  x1:
    description: Fast excitatory variable of the first Epileptor population.
    equation: >-
      tt*(y1 - z + Iext + local_coupling*x1 + Kvf*c_pop1
      + where(x1 < 0, -a*x1**2 + b*x1, slope - x2 + 0.6*(z - 4)**2)*x1)
    initial_value: -1.6
    domain: {lo: -1.8, hi: -1.4}
    coupling_variable: true
    variable_of_interest: false
  y1:
    description: Fast recovery variable of the first population.
    equation: tt*(c - d*x1**2 - y1)
    initial_value: -12.0
    domain: {lo: -15.0, hi: -10.0}
    variable_of_interest: false
  z:
    description: Slow permittivity variable.
    equation: tt*r*(4*(x1 - x0) - z + where(z < 0, -0.1*z**7, 0) + Ks*c_pop1)
    initial_value: 3.8
    domain: {lo: 3.6, hi: 4.0}
  x2:
    description: Fast variable of the second population.
    equation: tt*(-y2 + x2 - x2**3 + Iext2 + bb*g - 0.3*(z - 3.5) + Kf*c_pop2)
    initial_value: -1.0
    domain: {lo: -1.1, hi: -0.9}
    coupling_variable: true
    variable_of_interest: false
  y2:
    description: Recovery variable of the second population.
    equation: tt*(-y2 + where(x2 < -0.25, 0, aa*(x2 + 0.25)))/tau
    initial_value: 0.005
    domain: {lo: 0.001, hi: 0.01}
    variable_of_interest: false
  g:
    description: Low-pass filtered activity of the first population.
    equation: -tt*0.01*(g - 0.1*x1)
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
    variable_of_interest: false
  x_rs:
    description: Fast variable of the resting-state subsystem.
    equation: >-
      d_rs*tau_rs*(alpha_rs*y_rs - f_rs*x_rs**3 + e_rs*x_rs**2 + gamma_rs*I_rs
      + gamma_rs*K_rs*c_pop3 + local_coupling*x_rs)
    initial_value: 1.0
    domain: {lo: -2.0, hi: 4.0}
    coupling_variable: true
  y_rs:
    description: Slow variable of the resting-state subsystem.
    equation: d_rs*(a_rs + b_rs*x_rs - beta_rs*y_rs)/tau_rs
    initial_value: 0.0
    domain: {lo: -6.0, hi: 6.0}
    variable_of_interest: false
