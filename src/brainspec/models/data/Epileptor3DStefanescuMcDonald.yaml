name: Epileptor3DStefanescuMcDonald
iri: brainspec:Epileptor3DStefanescuMcDonald
model_type: neural_mass
description: >-
  Three-dimensional Epileptor: the first (fast discharge) population of the Epileptor, x1 and
  y1, driven by the slow permittivity variable z, without the second (spike-and-wave)
  population and the filter g. It keeps the Epileptor's bursting route (saddle-node onset,
  homoclinic offset of the fast subsystem as z sweeps) in three variables. The name follows
  the legacy TVB ontology, in which this three-variable Epileptor is attributed to Stefanescu
  and McDonald; no publication under that name could be identified, so the equations are those
  of the cited Epileptor (Jirsa et al. 2014) restricted to (x1, y1, z), with its parameter
  names and values.
references:
  - >-
    Jirsa VK, Stacey WC, Quilichini PP, Ivanov AI, Bernard C (2014) On the nature of seizure
    dynamics. Brain 137(8):2210-2230. doi:10.1093/brain/awu133
  - >-
    El Houssaini K, Bernard C, Jirsa VK (2020) The Epileptor model: a systematic mathematical
    analysis linked to the dynamics of seizures, refractory status epilepticus, and
    depolarization block. eNeuro 7(2):ENEURO.0485-18.2019. doi:10.1523/ENEURO.0485-18.2019
parameters:
  a: {value: 1.0, description: "Coefficient of the cubic term in x1."}
  b: {value: 3.0, description: "Coefficient of the squared term in x1."}
  c: {value: 1.0, description: "Additive coefficient for y1 (y0 in Jirsa et al. 2014)."}
  d: {value: 5.0, description: "Coefficient of the squared term in y1."}
  r: {value: 0.00035, domain: {lo: 0.0, hi: 0.001}, description: "Temporal scaling of z (1/tau0)."}
  s: {value: 4.0, description: "Linear coefficient of x1 in the z equation."}
  x0: {value: -1.6, domain: {lo: -3.0, hi: -1.0}, description: "Epileptogenicity parameter."}
  Iext: {value: 3.1, domain: {lo: 1.5, hi: 5.0}, description: "External input current."}
  Ks: {value: 0.0, domain: {lo: -4.0, hi: 4.0}, description: "Permittivity coupling from the network to z."}
  Kvf: {value: 0.0, domain: {lo: 0.0, hi: 4.0}, description: "Coupling of the network to x1."}
coupling_inputs:
  c_glob:
    description: Network input computed from x1; 0 without a network.
state_variables:
  x1:
    equation: y1 - z + Iext + Kvf*c_glob + where(x1 < 0, -a*x1**2 + b*x1, 0.6*(z - 4)**2)*x1
    initial_value: -1.5
    domain: {lo: -2.0, hi: 1.0}
    coupling_variable: true
    description: Fast excitatory variable.
  y1:
    equation: c - d*x1**2 - y1
    initial_value: -10.0
    domain: {lo: -20.0, hi: 2.0}
    variable_of_interest: false
    description: Fast recovery variable.
  z:
    equation: r*(s*(x1 - x0) - z + where(z < 0, -0.1*z**7, 0) + Ks*c_glob)
    initial_value: 3.5
    domain: {lo: 2.0, hi: 5.0}
    description: Slow permittivity variable.
