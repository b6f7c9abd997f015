name: MontbrioPazoRoxin
iri: brainspec:MontbrioPazoRoxin
model_type: mean_field
description: >-
  Montbrió-Pazó-Roxin firing-rate equations: the exact macroscopic description, in the limit
  of infinitely many neurons, of a network of all-to-all coupled quadratic integrate-and-fire
  neurons whose excitabilities follow a Lorentzian distribution (centre eta, half-width
  Delta). The population firing rate r and mean membrane potential V obey two ODEs; J is the
  synaptic weight, I an external current and tau the membrane time constant. Network input
  from the rates (cr) and potentials (cv) of other regions adds to the input current. Gamma
  (the half-width of a distribution of synaptic weights) is kept for compatibility with TVB,
  whose equations do not use it.
references:
  - >-
    Montbrió E, Pazó D, Roxin A (2015) Macroscopic description for networks of spiking
    neurons. Phys Rev X 5(2):021028. doi:10.1103/PhysRevX.5.021028
parameters:
  tau: {value: 1.0, domain: {lo: 0.001, hi: 15.0, step: 0.01}, description: "Characteristic (membrane) time."}
  I: {value: 0.0, domain: {lo: -10.0, hi: 10.0, step: 0.01}, description: "External current."}
  Delta: {value: 1.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width of the Lorentzian distribution of excitabilities."}
  J: {value: 15.0, domain: {lo: -25.0, hi: 25.0, step: 0.0001}, description: "Mean synaptic weight."}
  eta: {value: -5.0, domain: {lo: -10.0, hi: 10.0, step: 0.0001}, description: "Centre of the Lorentzian distribution of excitabilities."}
  Gamma: {value: 0.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width of the synaptic weight distribution (not used by TVB's equations)."}
  cr: {value: 1.0, domain: {lo: 0.0, hi: 1.0, step: 0.1}, description: "Weight of the coupling through the rate r."}
  cv: {value: 0.0, domain: {lo: 0.0, hi: 1.0, step: 0.1}, description: "Weight of the coupling through the potential V."}
coupling_inputs:
  c_r:
    description: Network input computed from r (TVB's coupling[0]); 0 without a network.
  c_V:
    description: Network input computed from V (TVB's coupling[1]); 0 without a network.
state_variables:
  r:
    description: Population firing rate.
    equation: (Delta/(pi*tau) + 2*V*r)/tau
    initial_value: 0.5
    domain: {lo: 0.0, hi: 2.0}
    boundaries: {lo: 0.0, hi: .inf}
    coupling_variable: true
  V:
    description: Mean membrane potential.
    equation: (V**2 - pi**2*tau**2*r**2 + eta + J*tau*r + I + cr*c_r + cv*c_V)/tau
    initial_value: -1.0
    domain: {lo: -2.0, hi: 1.5}
    coupling_variable: true
