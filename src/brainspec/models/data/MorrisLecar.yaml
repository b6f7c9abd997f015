name: MorrisLecar
iri: brainspec:MorrisLecar
model_type: spiking
description: >-
  Morris-Lecar model of the barnacle giant muscle fibre: the membrane potential V with an
  instantaneous calcium current (activation m_inf), a potassium current with the slow
  activation w, and a leak. With the parameter set of Rinzel and Ermentrout (1989) used here
  the resting state loses stability in a subcritical Hopf bifurcation as the current I grows
  (oscillations at I = 90 uA/cm2).
references:
  - >-
    Morris C, Lecar H (1981) Voltage oscillations in the barnacle giant muscle fiber. Biophys J
    35(1):193-213. doi:10.1016/S0006-3495(81)84782-0
  - >-
    Rinzel J, Ermentrout GB (1989) Analysis of neural excitability and oscillations. In: Koch C,
    Segev I (eds) Methods in Neuronal Modeling. MIT Press, pp 135-169.
    doi:10.7551/mitpress/4909.003.0009
parameters:
  C: {value: 20.0, unit: uF_per_cm2, description: "Membrane capacitance."}
  g_L: {value: 2.0, unit: mS_per_cm2, description: "Leak conductance."}
  g_Ca: {value: 4.4, unit: mS_per_cm2, description: "Maximal calcium conductance."}
  g_K: {value: 8.0, unit: mS_per_cm2, description: "Maximal potassium conductance."}
  V_L: {value: -60.0, unit: mV, description: "Leak reversal potential."}
  V_Ca: {value: 120.0, unit: mV, description: "Calcium reversal potential."}
  V_K: {value: -84.0, unit: mV, description: "Potassium reversal potential."}
  V1: {value: -1.2, unit: mV, description: "Half-activation potential of the calcium current."}
  V2: {value: 18.0, unit: mV, description: "Slope of the calcium activation."}
  V3: {value: 2.0, unit: mV, description: "Half-activation potential of the potassium current."}
  V4: {value: 30.0, unit: mV, description: "Slope of the potassium activation."}
  phi: {value: 0.04, unit: per_ms, description: "Rate of the potassium activation."}
  I: {value: 90.0, unit: uA_per_cm2, domain: {lo: 0.0, hi: 300.0}, description: "External current density."}
coupling_inputs:
  c_glob:
    unit: uA_per_cm2
    description: Network input current density; 0 without a network.
derived_variables:
  m_inf: {equation: 0.5*(1 + tanh((V - V1)/V2)), unit: "1", description: "Steady-state calcium activation."}
  w_inf: {equation: 0.5*(1 + tanh((V - V3)/V4)), unit: "1", description: "Steady-state potassium activation."}
  tau_w: {equation: 1/cosh((V - V3)/(2*V4)), unit: "1", description: "Relative time constant of the potassium activation."}
state_variables:
  V:
    description: Membrane potential.
    unit: mV
    equation: (I + c_glob - g_L*(V - V_L) - g_Ca*m_inf*(V - V_Ca) - g_K*w*(V - V_K))/C
    initial_value: -60.0
    domain: {lo: -80.0, hi: 60.0}
    coupling_variable: true
  w:
    description: Potassium activation (fraction of open channels).
    unit: "1"
    equation: phi*(w_inf - w)/tau_w
    initial_value: 0.0
    domain: {lo: 0.0, hi: 1.0}
