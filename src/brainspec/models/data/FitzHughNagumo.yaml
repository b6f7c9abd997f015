name: FitzHughNagumo
iri: brainspec:FitzHughNagumo
model_type: spiking
description: >-
  FitzHugh-Nagumo model, a two-variable caricature of the Hodgkin-Huxley neuron: a fast
  voltage-like variable v with a cubic nullcline and a slow linear recovery variable w. With
  the classic parameters (a = 0.7, b = 0.8, tau = 12.5) the resting state loses stability in a
  Hopf bifurcation as the input current I increases, and the model fires periodically
  (I = 0.5 by default).
references:
  - >-
    FitzHugh R (1961) Impulses and physiological states in theoretical models of nerve
    membrane. Biophys J 1(6):445-466. doi:10.1016/S0006-3495(61)86902-6
  - >-
    Nagumo J, Arimoto S, Yoshizawa S (1962) An active pulse transmission line simulating nerve
    axon. Proc IRE 50(10):2061-2070. doi:10.1109/JRPROC.1962.288235
parameters:
  a: {value: 0.7, domain: {lo: 0.0, hi: 1.5}, description: "Offset of the recovery nullcline."}
  b: {value: 0.8, domain: {lo: 0.0, hi: 1.0}, description: "Slope parameter of the recovery nullcline."}
  tau: {value: 12.5, domain: {lo: 1.0, hi: 100.0}, description: "Time scale of the recovery variable."}
  I: {value: 0.5, domain: {lo: 0.0, hi: 2.0}, description: "External stimulus current."}
coupling_inputs:
  c_glob:
    description: Network input current; 0 without a network.
state_variables:
  v: {equation: v - v**3/3 - w + I + c_glob, initial_value: -1.0, domain: {lo: -2.5, hi: 2.5}, coupling_variable: true, description: "Membrane potential (fast variable)."}
  w: {equation: (v + a - b*w)/tau, initial_value: -0.5, domain: {lo: -1.0, hi: 2.0}, description: "Recovery variable (slow)."}
