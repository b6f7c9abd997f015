name: Epileptor2D
iri: brainspec:Epileptor2D
model_type: phenomenological
description: >-
  Two-dimensional reduction of the Epileptor (TVB's Epileptor2D): the fast subsystem is
  reduced to one variable x1 (the y1 equation is slaved, y1 = c - d*x1**2) and the second
  population is dropped, leaving x1 coupled to the slow permittivity variable z. It keeps the
  Epileptor's seizure onset and offset (saddle-node and homoclinic) and is used to study
  seizure propagation through permittivity coupling (Ks) between regions. tt rescales time;
  modification = 1 makes the influence of x1 on z sigmoidal.
references:
  - >-
    Proix T, Bartolomei F, Chauvel P, Bernard C, Jirsa VK (2014) Permittivity coupling across
    brain regions determines seizure recruitment in partial epilepsy. J Neurosci
    34(45):15009-15021. doi:10.1523/JNEUROSCI.1570-14.2014
  - >-
    Jirsa VK, Stacey WC, Quilichini PP, Ivanov AI, Bernard C (2014) On the nature of seizure
    dynamics. Brain 137(8):2210-2230. doi:10.1093/brain/awu133
parameters:
  a: {value: 1.0, description: "Coefficient of the cubic term in the first state variable."}
  b: {value: 3.0, description: "Coefficient of the squared term in the first state variable."}
  c: {value: 1.0, description: "Additive coefficient (y0 in Jirsa et al. 2014)."}
  d: {value: 5.0, description: "Coefficient of the squared term of the eliminated variable y1."}
  r:
    value: 0.00035
    domain: {lo: 0.0, hi: 0.001, step: 5.0e-05}
    description: Temporal scaling of the slow variable z (1/tau0).
  x0:
    value: -1.6
    domain: {lo: -3.0, hi: -1.0, step: 0.1}
    description: Epileptogenicity parameter.
  Iext:
    value: 3.1
    domain: {lo: 1.5, hi: 5.0, step: 0.1}
    description: External input current to the first state variable.
  slope:
    value: 0.0
    domain: {lo: -16.0, hi: 6.0, step: 0.1}
    description: Linear coefficient in the first state variable.
  Kvf:
    value: 0.0
    domain: {lo: 0.0, hi: 4.0, step: 0.5}
    description: Coupling scaling on the very fast time scale.
  Ks:
    value: 0.0
    domain: {lo: -4.0, hi: 4.0, step: 0.1}
    description: Permittivity coupling, from the fast time scale toward the slow one.
  tt:
    value: 1.0
    domain: {lo: 0.001, hi: 1.0, step: 0.001}
    description: Time scaling of the whole system.
  modification:
    value: 0.0
    domain: {lo: 0.0, hi: 1.0, step: 1.0}
    description: 1 for a nonlinear (sigmoid) influence of x1 on z, 0 (default) for the linear one.
coupling_inputs:
  c_pop:
    description: Network input computed from x1 (TVB's coupling[0]); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*x1 to Iext.
derived_variables:
  h:
    equation: >-
      where(modification > 0, x0 + 3/(1 + exp(-(x1 + 0.5)/0.1)),
      4*(x1 - x0) + where(z < 0, -0.1*z**7, 0))
    description: Influence of the fast activity on the slow variable z.
state_variables:
  x1:
    description: Fast variable (the first population of the Epileptor, reduced).
    equation: >-
      tt*(c - z + Iext + local_coupling*x1 + Kvf*c_pop
      - where(x1 < 0, a*x1**2 + (d - b)*x1, -slope - 0.6*(z - 4)**2 + d*x1)*x1)
    initial_value: -1.5
    domain: {lo: -2.0, hi: 1.0}
    coupling_variable: true
  z:
    description: Slow permittivity variable.
    equation: tt*r*(h - z + Ks*c_pop)
    initial_value: 3.5
    domain: {lo: 2.0, hi: 5.0}
    variable_of_interest: false
