name: GastSchmidtKnosche_SF
iri: brainspec:GastSchmidtKnosche_SF
model_type: neural_mass
description: >-
  Gast-Schmidt-Knösche mean field of a network of quadratic integrate-and-fire neurons with
  short-term adaptation (SF): the Montbrió-Pazó-Roxin firing-rate equations for the rate r
  and mean potential V, extended by spike-frequency adaptation: an adaptation current A, a second-order low-pass filter (time
  scale tau_A) of the firing rate scaled by alpha, is subtracted from the input.
  B is the rate of change of A. The model produces bursting (population bursts) through the
  slow adaptation. Network input from rates (cr) and potentials (cv) adds to the input.
references:
  - >-
    Gast R, Schmidt H, Knösche TR (2020) A mean-field description of bursting dynamics in
    spiking neural networks with short-term adaptation. Neural Comput 32(9):1615-1634.
    doi:10.1162/neco_a_01300
parameters:
  tau: {value: 1.0, domain: {lo: 0.0, hi: 15.0, step: 0.01}, description: "Characteristic (membrane) time."}
  tau_A: {value: 10.0, domain: {lo: 0.0, hi: 15.0, step: 0.01}, description: "Adaptation time scale."}
  alpha: {value: 10.0, domain: {lo: 0.0, hi: 1.0, step: 0.1}, description: "Adaptation rate (strength)."}
  I: {value: 0.0, domain: {lo: -10.0, hi: 10.0, step: 0.01}, description: "External homogeneous current."}
  Delta: {value: 2.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width of the Lorentzian distribution of excitabilities."}
  J: {value: 21.2132, domain: {lo: -25.0, hi: 25.0, step: 0.01}, description: "Synaptic weight."}
  eta: {value: 1.0, domain: {lo: -10.0, hi: 10.0, step: 0.0001}, description: "Centre of the Lorentzian distribution of excitabilities."}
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
    equation: (V**2 - pi**2*tau**2*r**2 + eta + J*tau*r + I - A + cr*c_r + cv*c_V)/tau
    initial_value: -1.0
    domain: {lo: -2.0, hi: 1.5}
    coupling_variable: true
  A:
    description: Adaptation current.
    equation: B/tau_A
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
    coupling_variable: true
    variable_of_interest: false
  B:
    description: Rate of change of A (times tau_A).
    equation: (-2*B - A + alpha*r)/tau_A
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
    coupling_variable: true
    variable_of_interest: false
