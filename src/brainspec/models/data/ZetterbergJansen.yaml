name: ZetterbergJansen
iri: brainspec:ZetterbergJansen
model_type: neural_mass
description: >-
  Zetterberg-Jansen neural mass model of a cortical column with three populations: spiny
  stellate cells (v1, y1), pyramidal cells (v2, v3 and their derivatives y2, y3) and
  inhibitory interneurons (v4, v5 and y4, y5), as formulated by Spiegler et al. (2010) and
  implemented in TVB. Every synapse is a second-order linear filter with gain He or Hi and rate
  ke or ki; a sigmoid with maximum 2*e0, steepness rho_1 and threshold rho_2 turns potentials
  into rates. External inputs U, P, Q (the entry points of extrinsic input) reach the three
  populations; the network input, passed through the sigmoid, is added to them. v6 = v2 - v3
  is the pyramidal membrane potential (the EEG-like signal) and v7 = v4 - v5 that of the
  interneurons. As in TVB, the restoring term of the v5 equation uses ke**2.
references:
  - >-
    Zetterberg LH, Kristiansson L, Mossberg K (1978) Performance of a model for a local neuron
    population. Biol Cybern 31(1):15-26. doi:10.1007/BF00337367
  - >-
    Spiegler A, Kiebel SJ, Atay FM, Knösche TR (2010) Bifurcation analysis of neural mass
    models: impact of extrinsic inputs and dendritic time constants. NeuroImage
    52(3):1041-1058. doi:10.1016/j.neuroimage.2009.12.081
parameters:
  He:
    value: 3.25
    unit: mV
    domain: {lo: 2.6, hi: 9.75, step: 0.05}
    description: Maximum amplitude of the EPSP; average excitatory synaptic gain.
  Hi:
    value: 22.0
    unit: mV
    domain: {lo: 17.6, hi: 110.0, step: 0.2}
    description: Maximum amplitude of the IPSP; average inhibitory synaptic gain.
  ke:
    value: 0.1
    unit: per_ms
    domain: {lo: 0.05, hi: 0.15, step: 0.01}
    description: Reciprocal of the excitatory time constant (membrane and dendritic delays).
  ki:
    value: 0.05
    unit: per_ms
    domain: {lo: 0.025, hi: 0.075, step: 0.005}
    description: Reciprocal of the inhibitory time constant.
  e0:
    value: 0.0025
    unit: per_ms
    domain: {lo: 0.00125, hi: 0.00375, step: 1.0e-05}
    description: Half of the maximum mean firing rate of a population.
  rho_2:
    value: 6.0
    unit: mV
    domain: {lo: 3.12, hi: 10.0, step: 0.02}
    description: Firing threshold; the potential at which a population fires at half its maximum rate.
  rho_1:
    value: 0.56
    unit: per_mV
    domain: {lo: 0.28, hi: 0.84, step: 0.01}
    description: Steepness of the sigmoid.
  gamma_1:
    value: 135.0
    domain: {lo: 65.0, hi: 1350.0, step: 5.0}
    description: Average number of synapses from the pyramidal cells to the spiny stellate cells.
  gamma_2:
    value: 108.0
    domain: {lo: 0.0, hi: 200.0, step: 10.0}
    description: Average number of synapses from the spiny stellate cells to the pyramidal cells.
  gamma_3:
    value: 33.75
    domain: {lo: 0.0, hi: 200.0, step: 10.0}
    description: Connectivity constant from the pyramidal cells to the interneurons.
  gamma_4:
    value: 33.75
    domain: {lo: 0.0, hi: 200.0, step: 10.0}
    description: Connectivity constant from the interneurons to the pyramidal cells.
  gamma_5:
    value: 15.0
    domain: {lo: 0.0, hi: 100.0, step: 10.0}
    description: Connectivity constant from the interneurons to the interneurons.
  gamma_1T:
    value: 1.0
    domain: {lo: 0.0, hi: 1000.0, step: 5.0}
    description: Coupling factor of the extrinsic input to the spiny stellate population.
  gamma_2T:
    value: 1.0
    domain: {lo: 0.0, hi: 1000.0, step: 5.0}
    description: Coupling factor of the extrinsic input to the pyramidal population.
  gamma_3T:
    value: 1.0
    domain: {lo: 0.0, hi: 1000.0, step: 5.0}
    description: Coupling factor of the extrinsic input to the inhibitory population.
  P:
    value: 0.12
    unit: per_ms
    domain: {lo: 0.0, hi: 0.35, step: 0.01}
    description: Extrinsic input rate to the pyramidal population (constant; entry point of coupling).
  U:
    value: 0.12
    unit: per_ms
    domain: {lo: 0.0, hi: 0.35, step: 0.01}
    description: Extrinsic input rate to the spiny stellate population.
  Q:
    value: 0.12
    unit: per_ms
    domain: {lo: 0.0, hi: 0.35, step: 0.01}
    description: Extrinsic input rate to the interneuron population.
derived_parameters:
  Heke: {equation: He*ke, unit: mV_per_ms, description: "Excitatory gain times rate."}
  Hiki: {equation: Hi*ki, unit: mV_per_ms, description: "Inhibitory gain times rate."}
  ke_2: {equation: 2*ke, unit: per_ms, description: "Twice the excitatory rate."}
  ki_2: {equation: 2*ki, unit: per_ms, description: "Twice the inhibitory rate."}
  keke: {equation: ke**2, unit: 1/ms**2, description: "Square of the excitatory rate."}
  kiki: {equation: ki**2, unit: 1/ms**2, description: "Square of the inhibitory rate."}
functions:
  sigma_fun:
    arguments: [sv]
    equation: 2*e0/(1 + exp(rho_1*(rho_2 - sv)))
    description: Sigmoid turning a mean membrane potential (mV) into a firing rate (1/ms).
coupling_inputs:
  c_glob:
    unit: mV
    description: Network input (TVB's coupling[0], computed from v6), passed through the sigmoid; 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*v6 to the network input.
derived_variables:
  coupled_input:
    equation: sigma_fun(c_glob + local_coupling*v6)
    description: Rate of the network input after the sigmoid.
state_variables:
  v1:
    description: Mean potential of the spiny stellate cells.
    unit: mV
    equation: y1
    initial_value: 0.0
    domain: {lo: -100.0, hi: 100.0}
    variable_of_interest: false
  y1:
    description: Time derivative of v1.
    unit: mV_per_ms
    equation: Heke*(gamma_1*sigma_fun(v2 - v3) + gamma_1T*(U + coupled_input)) - ke_2*y1 - keke*v1
    initial_value: 0.0
    domain: {lo: -500.0, hi: 500.0}
    variable_of_interest: false
  v2:
    description: Excitatory postsynaptic potential on the pyramidal cells.
    unit: mV
    equation: y2
    initial_value: 0.0
    domain: {lo: -100.0, hi: 50.0}
  y2:
    description: Time derivative of v2.
    unit: mV_per_ms
    equation: Heke*(gamma_2*sigma_fun(v1) + gamma_2T*(P + coupled_input)) - ke_2*y2 - keke*v2
    initial_value: 0.0
    domain: {lo: -100.0, hi: 6.0}
    variable_of_interest: false
  v3:
    description: Inhibitory postsynaptic potential on the pyramidal cells.
    unit: mV
    equation: y3
    initial_value: 0.0
    domain: {lo: -100.0, hi: 6.0}
  y3:
    description: Time derivative of v3.
    unit: mV_per_ms
    equation: Hiki*gamma_4*sigma_fun(v4 - v5) - ki_2*y3 - kiki*v3
    initial_value: 0.0
    domain: {lo: -100.0, hi: 6.0}
    variable_of_interest: false
  v4:
    description: Excitatory postsynaptic potential on the interneurons.
    unit: mV
    equation: y4
    initial_value: 0.0
    domain: {lo: -100.0, hi: 20.0}
  y4:
    description: Time derivative of v4.
    unit: mV_per_ms
    equation: Heke*(gamma_3*sigma_fun(v2 - v3) + gamma_3T*(Q + coupled_input)) - ke_2*y4 - keke*v4
    initial_value: 0.0
    domain: {lo: -100.0, hi: 20.0}
    variable_of_interest: false
  v5:
    description: Inhibitory postsynaptic potential on the interneurons.
    unit: mV
    equation: y5
    initial_value: 0.0
    domain: {lo: -100.0, hi: 20.0}
  y5:
    description: Time derivative of v5.
    unit: mV_per_ms
    equation: Hiki*gamma_5*sigma_fun(v4 - v5) - ki_2*y5 - keke*v5
    initial_value: 0.0
    domain: {lo: -500.0, hi: 500.0}
    variable_of_interest: false
  v6:
    description: Membrane potential of the pyramidal cells, v2 - v3 (the EEG-like signal).
    unit: mV
    equation: y2 - y3
    initial_value: 0.0
    domain: {lo: -100.0, hi: 20.0}
    coupling_variable: true
  v7:
    description: Membrane potential of the interneurons, v4 - v5.
    unit: mV
    equation: y4 - y5
    initial_value: 0.0
    domain: {lo: -100.0, hi: 20.0}
