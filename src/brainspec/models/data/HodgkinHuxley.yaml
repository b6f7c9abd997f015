name: HodgkinHuxley
iri: brainspec:HodgkinHuxley
model_type: spiking
description: >-
  Hodgkin-Huxley model of the squid giant axon: the membrane potential V (mV) with sodium,
  potassium and leak currents, the sodium activation m and inactivation h and the potassium
  activation n following first-order kinetics with voltage-dependent rates (per ms). Written
  in the modern convention, with the resting potential near -65 mV (Hodgkin and Huxley's
  1952 paper measured V as the displacement from rest, depolarisation negative). With no input
  the axon rests; a constant current I_ext = 10 uA/cm2 makes it fire repetitively.
references:
  - >-
    Hodgkin AL, Huxley AF (1952) A quantitative description of membrane current and its
    application to conduction and excitation in nerve. J Physiol 117(4):500-544.
    doi:10.1113/jphysiol.1952.sp004764
  - >-
    Gerstner W, Kistler WM, Naud R, Paninski L (2014) Neuronal Dynamics: From Single Neurons to
    Networks and Models of Cognition. Cambridge University Press. doi:10.1017/CBO9781107447615
parameters:
  C_m: {value: 1.0, unit: uF_per_cm2, description: "Membrane capacitance."}
  g_Na: {value: 120.0, unit: mS_per_cm2, description: "Maximal sodium conductance."}
  g_K: {value: 36.0, unit: mS_per_cm2, description: "Maximal potassium conductance."}
  g_L: {value: 0.3, unit: mS_per_cm2, description: "Leak conductance."}
  E_Na: {value: 50.0, unit: mV, description: "Sodium reversal potential."}
  E_K: {value: -77.0, unit: mV, description: "Potassium reversal potential."}
  E_L: {value: -54.387, unit: mV, description: "Leak reversal potential."}
  I_ext: {value: 0.0, unit: uA_per_cm2, domain: {lo: 0.0, hi: 20.0}, description: "External current density."}
coupling_inputs:
  c_glob:
    unit: uA_per_cm2
    description: Network input current density; 0 without a network.
functions:
  alpha_m: {arguments: [u], equation: 0.1*(u + 40)/(1 - exp(-(u + 40)/10)), description: "Opening rate of m (1/ms) at the potential u (mV)."}
  beta_m: {arguments: [u], equation: 4*exp(-(u + 65)/18), description: "Closing rate of m (1/ms)."}
  alpha_h: {arguments: [u], equation: 0.07*exp(-(u + 65)/20), description: "Opening rate of h (1/ms)."}
  beta_h: {arguments: [u], equation: 1/(1 + exp(-(u + 35)/10)), description: "Closing rate of h (1/ms)."}
  alpha_n: {arguments: [u], equation: 0.01*(u + 55)/(1 - exp(-(u + 55)/10)), description: "Opening rate of n (1/ms)."}
  beta_n: {arguments: [u], equation: 0.125*exp(-(u + 65)/80), description: "Closing rate of n (1/ms)."}
state_variables:
  V:
    description: Membrane potential.
    unit: mV
    equation: (I_ext + c_glob - g_Na*m**3*h*(V - E_Na) - g_K*n**4*(V - E_K) - g_L*(V - E_L))/C_m
    initial_value: -65.0
    domain: {lo: -80.0, hi: 40.0}
    coupling_variable: true
  m:
    description: Sodium activation.
    equation: alpha_m(V)*(1 - m) - beta_m(V)*m
    initial_value: 0.0529
    domain: {lo: 0.0, hi: 1.0}
  h:
    description: Sodium inactivation.
    equation: alpha_h(V)*(1 - h) - beta_h(V)*h
    initial_value: 0.5961
    domain: {lo: 0.0, hi: 1.0}
  n:
    description: Potassium activation.
    equation: alpha_n(V)*(1 - n) - beta_n(V)*n
    initial_value: 0.3177
    domain: {lo: 0.0, hi: 1.0}
