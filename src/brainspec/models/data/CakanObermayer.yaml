name: CakanObermayer
iri: brainspec:CakanObermayer
model_type: neural_mass
description: >-
  Adaptive linear-nonlinear (aLN) cascade mean field of coupled excitatory (E) and inhibitory
  (I) populations of adaptive exponential integrate-and-fire neurons (Augustin et al. 2017),
  the node model of Cakan and Obermayer's whole-brain studies and of neurolib. Each
  population's mean input current is low-pass filtered (mufe, mufi), the excitatory rate is
  reduced by the mean adaptation current IA, and the four synaptic mean variables s_ab (the
  fraction of active synapses from population b onto population a) follow the presynaptic
  rates with time constants tau_se, tau_si. Parameter names and defaults are neurolib's.
  SIMPLIFICATION: the full aLN reads the steady-state rate Phi(mu, sigma), the mean potential
  and the filter time constant from tables precomputed from the Fokker-Planck equation, and
  tracks the input variance with four more synaptic variables; those tables cannot be
  written as equations. Here the rate is a logistic function of the effective mean input
  (threshold mu_th = (VT - EL)*gL/C, width s_phi, maximum r_max), the input variance is held at
  the external value, the filter time constant is the membrane time constant C/gL and the mean
  potential is EL + (C/gL)*mu (at most VT). Rates are in kHz, currents in mV/ms (divided by C).
references:
  - >-
    Cakan C, Obermayer K (2020) Biophysically grounded mean-field models of neural populations
    under electrical stimulation. PLoS Comput Biol 16(4):e1007822.
    doi:10.1371/journal.pcbi.1007822
  - >-
    Augustin M, Ladenbauer J, Baumann F, Obermayer K (2017) Low-dimensional spike rate models
    derived from networks of adaptive integrate-and-fire neurons: comparison and
    implementation. PLoS Comput Biol 13(6):e1005545. doi:10.1371/journal.pcbi.1005545
  - >-
    Cakan C, Jajcay N, Obermayer K (2023) neurolib: a simulation framework for whole-brain
    neural mass modeling. Cogn Neurodyn 17:1132-1152. doi:10.1007/s11571-021-09742-5
parameters:
  mue_ext_mean: {value: 0.4, unit: mV_per_ms, domain: {lo: 0.0, hi: 4.0}, description: "Mean external input current to E (divided by C)."}
  mui_ext_mean: {value: 0.3, unit: mV_per_ms, domain: {lo: 0.0, hi: 4.0}, description: "Mean external input current to I (divided by C)."}
  Ke: {value: 800.0, description: "Number of excitatory inputs per neuron."}
  Ki: {value: 200.0, description: "Number of inhibitory inputs per neuron."}
  tau_se: {value: 2.0, unit: ms, description: "Synaptic time constant of the excitatory synapses (EE = IE)."}
  tau_si: {value: 5.0, unit: ms, description: "Synaptic time constant of the inhibitory synapses (EI = II)."}
  cee: {value: 0.3, description: "Efficacy of the E to E synapses (fraction of active synapses per spike)."}
  cie: {value: 0.3, description: "Efficacy of the E to I synapses (AMPA)."}
  cei: {value: 0.5, description: "Efficacy of the I to E synapses (GABA)."}
  cii: {value: 0.5, description: "Efficacy of the I to I synapses."}
  Jee_max: {value: 2.43, unit: mV_per_ms, description: "Maximum E to E synaptic current (divided by C)."}
  Jie_max: {value: 2.6, unit: mV_per_ms, description: "Maximum E to I synaptic current."}
  Jei_max: {value: -3.3, unit: mV_per_ms, description: "Maximum I to E synaptic current."}
  Jii_max: {value: -1.64, unit: mV_per_ms, description: "Maximum I to I synaptic current."}
  a: {value: 0.0, unit: nS, domain: {lo: 0.0, hi: 40.0}, description: "Subthreshold adaptation conductance (15 nS in adaptive regimes)."}
  b: {value: 0.0, unit: pA, domain: {lo: 0.0, hi: 100.0}, description: "Spike-triggered adaptation increment (40 pA in adaptive regimes)."}
  EA: {value: -80.0, unit: mV, description: "Reversal potential of the adaptation current."}
  tauA: {value: 200.0, unit: ms, description: "Time constant of the adaptation current."}
  C: {value: 200.0, unit: pF, description: "Membrane capacitance."}
  gL: {value: 10.0, unit: nS, description: "Leak conductance."}
  EL: {value: -65.0, unit: mV, description: "Leak reversal potential."}
  VT: {value: -50.0, unit: mV, description: "Threshold potential of the exponential integrate-and-fire neurons."}
  c_gl: {value: 0.3, description: "Efficacy of the long-range excitatory synapses."}
  Ke_gl: {value: 250.0, description: "Number of long-range excitatory inputs per neuron from each area."}
  r_max: {value: 0.1, unit: kHz, description: "Maximum rate of the logistic surrogate of the transfer function."}
  s_phi: {value: 0.25, unit: mV_per_ms, description: "Width of the logistic surrogate of the transfer function."}
derived_parameters:
  taum: {equation: C/gL, unit: ms, description: "Membrane time constant (also the input filter time constant here)."}
  mu_th: {equation: (VT - EL)/taum, unit: mV_per_ms, description: "Mean input at which the surrogate transfer function is half-maximal."}
functions:
  phi:
    arguments: [mu]
    equation: r_max/(1 + exp(-(mu - mu_th)/s_phi))
    description: Logistic surrogate of the aLN steady-state rate Phi(mu, sigma) (kHz).
coupling_inputs:
  c_glob:
    unit: kHz
    description: Rate input from other areas (the weighted sum of their excitatory rates); 0 without a network.
derived_variables:
  mue: {equation: Jee_max*seem + Jei_max*seim + mue_ext_mean, unit: mV_per_ms, description: "Mean input current to E."}
  mui: {equation: Jie_max*siem + Jii_max*siim + mui_ext_mean, unit: mV_per_ms, description: "Mean input current to I."}
  rate_e: {equation: phi(mufe - IA/C), unit: kHz, description: "Firing rate of the excitatory population.", record: true}
  rate_i: {equation: phi(mufi), unit: kHz, description: "Firing rate of the inhibitory population.", record: true}
  Vmean_e: {equation: 'min(EL + taum*(mufe - IA/C), VT)', unit: mV, description: "Mean membrane potential of the excitatory neurons (surrogate)."}
  z1ee: {equation: cee*Ke*tau_se*rate_e + c_gl*Ke_gl*tau_se*c_glob, description: "Drive of the E to E synapses."}
  z1ei: {equation: cei*Ki*tau_si*rate_i, description: "Drive of the I to E synapses."}
  z1ie: {equation: cie*Ke*tau_se*rate_e, description: "Drive of the E to I synapses."}
  z1ii: {equation: cii*Ki*tau_si*rate_i, description: "Drive of the I to I synapses."}
state_variables:
  mufe: {equation: (mue - mufe)/taum, unit: mV_per_ms, initial_value: 0.5, domain: {lo: -2.0, hi: 4.0}, coupling_variable: true, description: "Filtered mean input current of the excitatory population."}
  mufi: {equation: (mui - mufi)/taum, unit: mV_per_ms, initial_value: 0.5, domain: {lo: -2.0, hi: 4.0}, description: "Filtered mean input current of the inhibitory population."}
  IA: {equation: (a*(Vmean_e - EA) - IA + tauA*b*rate_e)/tauA, unit: pA, initial_value: 0.0, domain: {lo: 0.0, hi: 200.0}, description: "Mean adaptation current of the excitatory population."}
  seem: {equation: ((1 - seem)*z1ee - seem)/tau_se, unit: "1", initial_value: 0.05, domain: {lo: 0.0, hi: 1.0}, variable_of_interest: false, description: "Mean fraction of active E to E synapses."}
  seim: {equation: ((1 - seim)*z1ei - seim)/tau_si, unit: "1", initial_value: 0.05, domain: {lo: 0.0, hi: 1.0}, variable_of_interest: false, description: "Mean fraction of active I to E synapses."}
  siem: {equation: ((1 - siem)*z1ie - siem)/tau_se, unit: "1", initial_value: 0.05, domain: {lo: 0.0, hi: 1.0}, variable_of_interest: false, description: "Mean fraction of active E to I synapses."}
  siim: {equation: ((1 - siim)*z1ii - siim)/tau_si, unit: "1", initial_value: 0.05, domain: {lo: 0.0, hi: 1.0}, variable_of_interest: false, description: "Mean fraction of active I to I synapses."}
