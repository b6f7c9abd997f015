name: ReducedSetFitzHughNagumo
iri: brainspec:ReducedSetFitzHughNagumo
model_type: mean_field
description: >-
  Stefanescu-Jirsa reduced representation of a globally coupled network of excitatory and
  inhibitory FitzHugh-Nagumo neurons whose input currents are Gaussian distributed (mean mu,
  standard deviation sigma): the network's dynamics is projected on three modes per population,
  each mode a FitzHugh-Nagumo-like oscillator (xi, eta for the excitatory, alpha, beta for the
  inhibitory population) with mode-mixing couplings K11, K12, K21 through the matrices Aik,
  Bik, Cik. The modes are written once (number_of_modes: 3) with TVB's names: each state
  variable has one value per mode, dot(xi, Aik) is TVB's numpy.dot(xi, Aik), i.e.
  sum_k xi[k]*Aik[k, i], and mode_sum(c_glob) is TVB's coupling of xi summed over the modes.
  TVB computes the mode coefficients by quadrature over 1500 quantiles of the input
  distribution; for these block modes they reduce to closed forms in mu and sigma (derived
  parameters, per mode, from the per-mode constants mode_width and mode_offset), and the
  matrices Aik, Bik, Cik do not depend on mu or sigma (they are parameters holding TVB's
  numbers).
references:
  - >-
    Stefanescu RA, Jirsa VK (2008) A low dimensional description of globally coupled
    heterogeneous neural networks of excitatory and inhibitory neurons. PLoS Comput Biol
    4(11):e1000219. doi:10.1371/journal.pcbi.1000219
  - >-
    Jirsa VK, Stefanescu RA (2011) Neural population modes capture biologically realistic large
    scale network dynamics. Bull Math Biol 73(2):325-343. doi:10.1007/s11538-010-9573-9
number_of_modes: 3
parameters:
  tau: {value: 3.0, domain: {lo: 1.5, hi: 4.5, step: 0.01}, description: "Time-scale separation between the fast and slow variables."}
  a: {value: 0.45, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Offset of the recovery nullcline of the FitzHugh-Nagumo neurons."}
  b: {value: 0.9, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Slope of the recovery nullcline of the FitzHugh-Nagumo neurons."}
  K11: {value: 0.5, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Internal coupling, excitatory to excitatory."}
  K12: {value: 0.15, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Internal coupling, inhibitory to excitatory."}
  K21: {value: 0.15, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Internal coupling, excitatory to inhibitory."}
  sigma: {value: 0.35, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Standard deviation of the Gaussian distribution of the neurons' input currents."}
  mu: {value: 0.0, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Mean of the Gaussian distribution of the neurons' input currents."}
  Aik: {value: [[0.33281658111902224, 0.18525241779532714, 0.33281658111902407], [0.5984537933538552, 0.33311144470274784, 0.5984537933538584], [0.33281658111902046, 0.18525241779532614, 0.33281658111902224]], description: "Mode mixing, excitatory to excitatory (TVB's Aik, used as dot(xi, Aik))."}
  Bik: {value: [[0.33281658111902224, 0.5984537933538552, 0.33281658111902046], [0.18525241779532714, 0.33311144470274784, 0.18525241779532614], [0.33281658111902407, 0.5984537933538584, 0.33281658111902224]], description: "Mode mixing, inhibitory to excitatory (TVB's Bik)."}
  Cik: {value: [[0.33281658111902224, 0.18525241779532714, 0.33281658111902407], [0.5984537933538552, 0.33311144470274784, 0.5984537933538584], [0.33281658111902046, 0.18525241779532614, 0.33281658111902224]], description: "Mode mixing, excitatory to inhibitory (TVB's Cik)."}
  mode_width: {value: [2.778476419912561, 0.8608442344869545, 2.778476419912592], description: "Per mode: the integral of the unnormalised block mode squared over the standard-normal quantile grid, i.e. the width of mode m's block of the input distribution in units of sigma (TVB's trapezoidal quadrature over nv = nu = 1500 quantiles)."}
  mode_offset: {value: [-3.033148827134954, 0.0, 3.0331488271349967], description: "Per mode: (z_hi**2 - z_lo**2)/(2*sqrt(mode_width)) of the block in standard-normal units (the same quadrature); the mean input current of mode m is sqrt(sigma)*(mu*sqrt(mode_width) + sigma*mode_offset)."}
derived_parameters:
  e_i: {equation: "1/(sigma*mode_width)", description: "Per mode: projection of the cubic term on the excitatory mode (the integral of V**4)."}
  f_i: {equation: "1/(sigma*mode_width)", description: "Per mode: projection of the cubic term on the inhibitory mode (the integral of U**4)."}
  m_i: {equation: "a*sqrt(sigma*mode_width)", description: "Per mode: a times the integral of the excitatory mode."}
  n_i: {equation: "a*sqrt(sigma*mode_width)", description: "Per mode: a times the integral of the inhibitory mode."}
  IE_i: {equation: "sqrt(sigma)*(mu*sqrt(mode_width) + sigma*mode_offset)", description: "Per mode: mean input current projected on the excitatory mode."}
  II_i: {equation: "sqrt(sigma)*(mu*sqrt(mode_width) + sigma*mode_offset)", description: "Per mode: mean input current projected on the inhibitory mode."}
coupling_inputs:
  c_glob:
    description: Network input, TVB's coupling of xi, per mode (the equations use its sum over the modes); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*xi to every mode of both populations.
state_variables:
  xi:
    description: Fast (membrane potential) variable of the excitatory modes.
    equation: tau*(xi - e_i*xi**3/3 - eta) + K11*(dot(xi, Aik) - xi) - K12*(dot(alpha, Bik) - xi) + tau*(IE_i + mode_sum(c_glob) + local_coupling*xi)
    initial_value: 0.0
    domain: {lo: -4.0, hi: 4.0}
    coupling_variable: true
  eta:
    description: Slow (recovery) variable of the excitatory modes.
    equation: (xi - b*eta + m_i)/tau
    initial_value: 0.0
    domain: {lo: -3.0, hi: 3.0}
    variable_of_interest: false
  alpha:
    description: Fast variable of the inhibitory modes.
    equation: tau*(alpha - f_i*alpha**3/3 - beta) + K21*(dot(xi, Cik) - alpha) + tau*(II_i + mode_sum(c_glob) + local_coupling*xi)
    initial_value: 0.0
    domain: {lo: -4.0, hi: 4.0}
  beta:
    description: Slow variable of the inhibitory modes.
    equation: (alpha - b*beta + n_i)/tau
    initial_value: 0.0
    domain: {lo: -3.0, hi: 3.0}
    variable_of_interest: false
