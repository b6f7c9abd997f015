name: ReducedSetHindmarshRose
iri: brainspec:ReducedSetHindmarshRose
model_type: mean_field
description: >-
  Stefanescu-Jirsa reduced representation of a globally coupled network of excitatory and
  inhibitory Hindmarsh-Rose neurons with Gaussian distributed input currents (mean mu,
  standard deviation sigma): the network's dynamics is projected on three modes per population,
  each mode a Hindmarsh-Rose-like burster (xi, eta, tau for the excitatory, alpha, beta, gamma
  for the inhibitory population) with mode-mixing couplings K11, K12, K21 through the matrices
  A_ik, B_ik, C_ik. The modes are written once (number_of_modes: 3) with TVB's names: each state
  variable has one value per mode, dot(xi, A_ik) is TVB's numpy.dot(xi, A_ik), i.e.
  sum_k xi[k]*A_ik[k, i], and mode_sum(c_glob) is TVB's coupling of xi summed over the modes.
  TVB computes the mode coefficients by quadrature over 1500 quantiles of the input
  distribution; for these block modes they reduce to closed forms in mu and sigma (derived
  parameters, per mode, from the per-mode constants mode_width and mode_offset), and the
  matrices A_ik, B_ik, C_ik do not depend on mu or sigma (they are parameters holding TVB's
  numbers). TVB's default corrected_d_p = True is used.
references:
  - >-
    Stefanescu RA, Jirsa VK (2008) A low dimensional description of globally coupled
    heterogeneous neural networks of excitatory and inhibitory neurons. PLoS Comput Biol
    4(11):e1000219. doi:10.1371/journal.pcbi.1000219
  - >-
    Stefanescu RA, Jirsa VK (2011) Reduced representations of heterogeneous mixed neural
    networks with synaptic coupling. Phys Rev E 83(2):026204. doi:10.1103/PhysRevE.83.026204
number_of_modes: 3
parameters:
  r: {value: 0.006, domain: {lo: 0.0, hi: 0.1, step: 0.0005}, description: "Time scale of the adaptation (slow) variable."}
  a: {value: 1.0, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Coefficient of the cubic term of the Hindmarsh-Rose neurons."}
  b: {value: 3.0, domain: {lo: 0.0, hi: 3.0, step: 0.01}, description: "Coefficient of the quadratic term of the Hindmarsh-Rose neurons."}
  c: {value: 1.0, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Constant term of the recovery variable of the Hindmarsh-Rose neurons."}
  d: {value: 5.0, domain: {lo: 2.5, hi: 7.5, step: 0.01}, description: "Coefficient of the quadratic term of the recovery variable."}
  s: {value: 4.0, domain: {lo: 2.0, hi: 6.0, step: 0.01}, description: "Strength of the adaptation feedback."}
  xo: {value: -1.6, domain: {lo: -2.4, hi: -0.8, step: 0.01}, description: "Leftmost equilibrium point of x (resting potential of the adaptation)."}
  K11: {value: 0.5, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Internal coupling, excitatory to excitatory."}
  K12: {value: 0.1, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Internal coupling, inhibitory to excitatory."}
  K21: {value: 0.15, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Internal coupling, excitatory to inhibitory."}
  sigma: {value: 0.3, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Standard deviation of the Gaussian distribution of the neurons' input currents."}
  mu: {value: 3.3, domain: {lo: 1.1, hi: 3.3, step: 0.01}, description: "Mean of the Gaussian distribution of the neurons' input currents."}
  A_ik: {value: [[0.33281658111902224, 0.18525241779532714, 0.33281658111902407], [0.5984537933538552, 0.33311144470274784, 0.5984537933538584], [0.33281658111902046, 0.18525241779532614, 0.33281658111902224]], description: "Mode mixing, excitatory to excitatory (TVB's A_ik, used as dot(xi, A_ik))."}
  B_ik: {value: [[0.33281658111902224, 0.5984537933538552, 0.33281658111902046], [0.18525241779532714, 0.33311144470274784, 0.18525241779532614], [0.33281658111902407, 0.5984537933538584, 0.33281658111902224]], description: "Mode mixing, inhibitory to excitatory (TVB's B_ik)."}
  C_ik: {value: [[0.33281658111902224, 0.18525241779532714, 0.33281658111902407], [0.5984537933538552, 0.33311144470274784, 0.5984537933538584], [0.33281658111902046, 0.18525241779532614, 0.33281658111902224]], description: "Mode mixing, excitatory to inhibitory (TVB's C_ik)."}
  mode_width: {value: [2.778476419912561, 0.8608442344869545, 2.778476419912592], description: "Per mode: the integral of the unnormalised block mode squared over the standard-normal quantile grid, i.e. the width of mode m's block of the input distribution in units of sigma (TVB's trapezoidal quadrature over nv = nu = 1500 quantiles)."}
  mode_offset: {value: [-3.033148827134954, 0.0, 3.0331488271349967], description: "Per mode: (z_hi**2 - z_lo**2)/(2*sqrt(mode_width)) of the block in standard-normal units (the same quadrature); the mean input current of mode m is sqrt(sigma)*(mu*sqrt(mode_width) + sigma*mode_offset)."}
derived_parameters:
  a_i: {equation: "a/(sigma*mode_width)", description: "Per mode: a times the integral of V**4."}
  e_i: {equation: "a/(sigma*mode_width)", description: "Per mode: a times the integral of U**4."}
  b_i: {equation: "b/sqrt(sigma*mode_width)", description: "Per mode: b times the integral of V**3."}
  f_i: {equation: "b/sqrt(sigma*mode_width)", description: "Per mode: b times the integral of U**3."}
  c_i: {equation: "c*sqrt(sigma*mode_width)", description: "Per mode: c times the integral of V."}
  h_i: {equation: "c*sqrt(sigma*mode_width)", description: "Per mode: c times the integral of U."}
  d_i: {equation: "d/sqrt(sigma*mode_width)", description: "Per mode: d times the integral of V**3 (TVB's corrected_d_p)."}
  p_i: {equation: "d/sqrt(sigma*mode_width)", description: "Per mode: d times the integral of U**3 (TVB's corrected_d_p)."}
  m_i: {equation: "r*s*xo*sqrt(sigma*mode_width)", description: "Per mode: r*s*xo times the integral of V."}
  n_i: {equation: "r*s*xo*sqrt(sigma*mode_width)", description: "Per mode: r*s*xo times the integral of U."}
  IE_i: {equation: "sqrt(sigma)*(mu*sqrt(mode_width) + sigma*mode_offset)", description: "Per mode: mean input current projected on the excitatory mode."}
  II_i: {equation: "sqrt(sigma)*(mu*sqrt(mode_width) + sigma*mode_offset)", description: "Per mode: mean input current projected on the inhibitory mode."}
coupling_inputs:
  c_glob:
    description: Network input, TVB's coupling of xi, per mode (the equations use its sum over the modes); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*xi to every mode of both populations.
state_variables:
  xi:
    description: Membrane potential variable of the excitatory modes.
    equation: eta - a_i*xi**3 + b_i*xi**2 - tau + K11*(dot(xi, A_ik) - xi) - K12*(dot(alpha, B_ik) - xi) + IE_i + mode_sum(c_glob) + local_coupling*xi
    initial_value: 0.0
    domain: {lo: -4.0, hi: 4.0}
    coupling_variable: true
  eta:
    description: Recovery variable of the excitatory modes.
    equation: c_i - d_i*xi**2 - eta
    initial_value: -2.5
    domain: {lo: -25.0, hi: 20.0}
  tau:
    description: Adaptation variable of the excitatory modes.
    equation: r*s*xi - r*tau - m_i
    initial_value: 4.0
    domain: {lo: 2.0, hi: 10.0}
  alpha:
    description: Membrane potential variable of the inhibitory modes.
    equation: beta - e_i*alpha**3 + f_i*alpha**2 - gamma + K21*(dot(xi, C_ik) - alpha) + II_i + mode_sum(c_glob) + local_coupling*xi
    initial_value: 0.0
    domain: {lo: -4.0, hi: 4.0}
    variable_of_interest: false
  beta:
    description: Recovery variable of the inhibitory modes.
    equation: h_i - p_i*alpha**2 - beta
    initial_value: 0.0
    domain: {lo: -20.0, hi: 20.0}
    variable_of_interest: false
  gamma:
    description: Adaptation variable of the inhibitory modes.
    equation: r*s*alpha - r*gamma - n_i
    initial_value: 4.0
    domain: {lo: 2.0, hi: 10.0}
    variable_of_interest: false
