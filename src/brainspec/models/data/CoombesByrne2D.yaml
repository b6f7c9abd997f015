name: CoombesByrne2D
iri: brainspec:CoombesByrne2D
model_type: mean_field
description: >-
  Two-dimensional Coombes-Byrne next generation neural mass: the theta-neuron mean field of
  CoombesByrne with instantaneous conductance-based synapses, whose conductance is k*pi*r, so
  that only the firing rate r and the mean membrane potential V remain. Network input adds to
  the V equation.
references:
  - >-
    Coombes S, Byrne Á (2019) Next generation neural mass models. In: Corinto F, Torcini A
    (eds) Nonlinear Dynamics in Computational Neuroscience. Springer, Cham, pp 1-16.
    doi:10.1007/978-3-319-71048-8_1
parameters:
  Delta: {value: 1.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width of the Lorentzian distribution of excitabilities."}
  v_syn: {value: -4.0, domain: {lo: -20.0, hi: 0.0, step: 0.01}, description: "Synaptic reversal potential."}
  k: {value: 1.0, domain: {lo: 0.0, hi: 5.0, step: 0.01}, description: "Local coupling strength."}
  eta: {value: 2.0, domain: {lo: -10.0, hi: 10.0, step: 0.0001}, description: "Centre of the Lorentzian distribution of excitabilities."}
coupling_inputs:
  c_glob:
    description: Network input (TVB's coupling[0], computed from r); 0 without a network.
state_variables:
  r:
    description: Population firing rate.
    equation: Delta/pi + 2*V*r - k*pi*r**2
    initial_value: 0.5
    domain: {lo: 0.0, hi: 2.0}
    boundaries: {lo: 0.0, hi: .inf}
    coupling_variable: true
  V:
    description: Mean membrane potential.
    equation: V**2 - pi**2*r**2 + eta + (v_syn - V)*k*pi*r + c_glob
    initial_value: -1.0
    domain: {lo: -2.0, hi: 1.5}
    coupling_variable: true
