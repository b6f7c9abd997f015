name: CoombesByrne
iri: brainspec:CoombesByrne
model_type: mean_field
description: >-
  Coombes-Byrne "next generation" neural mass: the exact mean-field of a population of theta
  (quadratic integrate-and-fire) neurons with Lorentzian excitabilities (centre eta, width
  Delta), written for the firing rate r and mean potential V, with conductance-based synapses
  whose conductance g follows the population rate through an alpha-function synapse (second
  order, rate alpha, with its derivative written q). k is the local coupling strength and
  v_syn the synaptic reversal potential. Network input adds to the V equation.
references:
  - >-
    Coombes S, Byrne Á (2019) Next generation neural mass models. In: Corinto F, Torcini A
    (eds) Nonlinear Dynamics in Computational Neuroscience. Springer, Cham, pp 1-16.
    doi:10.1007/978-3-319-71048-8_1
  - >-
    Byrne Á, Brookes MJ, Coombes S (2017) A mean field model for movement induced changes in
    the beta rhythm. J Comput Neurosci 43(2):143-158. doi:10.1007/s10827-017-0655-7
parameters:
  Delta: {value: 0.5, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width of the Lorentzian distribution of excitabilities."}
  alpha: {value: 0.95, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Rate of the alpha-function synapse."}
  v_syn: {value: -10.0, domain: {lo: -20.0, hi: 0.0, step: 0.01}, description: "Synaptic reversal potential."}
  k: {value: 1.0, domain: {lo: 0.0, hi: 5.0, step: 0.01}, description: "Local coupling strength."}
  eta: {value: 20.0, domain: {lo: -10.0, hi: 10.0, step: 0.0001}, description: "Centre of the Lorentzian distribution of excitabilities."}
coupling_inputs:
  c_glob:
    description: Network input (TVB's coupling[0], computed from r); 0 without a network.
state_variables:
  r:
    description: Population firing rate.
    equation: Delta/pi + 2*V*r - g*r
    initial_value: 0.5
    domain: {lo: 0.0, hi: 6.0}
    boundaries: {lo: 0.0, hi: .inf}
    coupling_variable: true
  V:
    description: Mean membrane potential.
    equation: V**2 - pi**2*r**2 + eta + (v_syn - V)*g + c_glob
    initial_value: 0.0
    domain: {lo: -10.0, hi: 10.0}
    coupling_variable: true
  g:
    description: Synaptic conductance.
    equation: alpha*q
    initial_value: 1.5
    domain: {lo: 1.0, hi: 2.0}
    coupling_variable: true
    variable_of_interest: false
  q:
    description: Rate of change of the synaptic conductance (divided by alpha).
    equation: alpha*(k*pi*r - g - 2*q)
    initial_value: 0.0
    domain: {lo: -0.5, hi: 0.7}
    coupling_variable: true
    variable_of_interest: false
