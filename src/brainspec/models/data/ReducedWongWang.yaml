name: ReducedWongWang
iri: brainspec:ReducedWongWang
model_type: mean_field
description: >-
  Reduced Wong-Wang model: the dynamic mean-field reduction of a spiking network with NMDA
  synapses to a single variable, the average fraction S of open NMDA channels of an
  excitatory population. The population rate H(x) is Abbott and Chance's transfer function
  of the total input current x, fitted to the spiking network; recurrent excitation (w*J_N)
  and network input (J_N times the coupling) add to the external input I_o. Used by Deco et
  al. (2013) to model resting-state functional connectivity. Rates are in kHz (per ms), as in
  TVB: a = 0.27/pC is the paper's 270 (V nC)^-1 for currents in nA.
references:
  - >-
    Wong KF, Wang XJ (2006) A recurrent network mechanism of time integration in perceptual
    decisions. J Neurosci 26(4):1314-1328. doi:10.1523/JNEUROSCI.3733-05.2006
  - >-
    Deco G, Ponce-Alvarez A, Mantini D, Romani GL, Hagmann P, Corbetta M (2013) Resting-state
    functional connectivity emerges from structurally and dynamically shaped slow linear
    fluctuations. J Neurosci 33(27):11239-11252. doi:10.1523/JNEUROSCI.1091-13.2013
parameters:
  a: {value: 0.27, unit: 1/pC, domain: {lo: 0.0, hi: 0.27, step: 0.01}, description: "Input gain of the transfer function."}
  b: {value: 0.108, unit: kHz, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Input shift of the transfer function."}
  d: {value: 154.0, unit: ms, domain: {lo: 0.0, hi: 200.0, step: 0.01}, description: "Curvature parameter of the transfer function."}
  gamma: {value: 0.641, unit: "1", domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Kinetic parameter of the NMDA gating."}
  tau_s: {value: 100.0, unit: ms, domain: {lo: 50.0, hi: 150.0, step: 1.0}, description: "NMDA decay time constant."}
  w: {value: 0.6, unit: "1", domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Weight of the excitatory recurrence."}
  J_N: {value: 0.2609, unit: nA, domain: {lo: 0.2609, hi: 0.5, step: 0.001}, description: "Excitatory recurrence (NMDA synaptic coupling)."}
  I_o: {value: 0.33, unit: nA, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Effective external input current."}
  sigma_noise: {value: 1.0e-09, unit: nA, domain: {lo: 0.0, hi: 0.005, step: 0.0001}, description: "Noise amplitude, for stochastic integration (not used by the deterministic equations)."}
coupling_inputs:
  c_glob:
    unit: "1"
    description: Network input (TVB's coupling[0], computed from S of the other nodes); 0 without a network.
  local_coupling:
    unit: "1"
    description: Local coupling strength, adding local_coupling*S to the network input.
derived_variables:
  x:
    unit: nA
    equation: w*J_N*S + I_o + J_N*c_glob + J_N*local_coupling*S
    description: Total input current to the population.
  H:
    unit: kHz
    equation: (a*x - b)/(1 - exp(-d*(a*x - b)))
    description: Population firing rate (Abbott-Chance transfer function).
state_variables:
  S:
    description: Average fraction of open NMDA channels (synaptic gating variable).
    unit: "1"
    equation: -S/tau_s + (1 - S)*H*gamma
    initial_value: 0.1
    domain: {lo: 0.0, hi: 1.0}
    boundaries: {lo: 0.0, hi: 1.0}
    coupling_variable: true
