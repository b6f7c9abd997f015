name: JansenRit
iri: brainspec:JansenRit
model_type: neural_mass
description: >-
  Jansen-Rit neural mass model of a cortical column, as implemented in The Virtual Brain: a
  population of pyramidal cells receives feedback from excitatory and inhibitory interneurons.
  Each population turns its mean membrane potential into a mean firing rate with a sigmoid
  (sigm) and each synapse is a second-order linear filter with gain A (excitatory) or B
  (inhibitory) and rate a or b. The state y0 is the output of the pyramidal population, y1
  and y2 are the excitatory and inhibitory postsynaptic potentials on the pyramidal cells and
  y3, y4, y5 their time derivatives; y1 - y2 is the EEG-like signal. The connectivity
  constants of the paper are written J*a_1 ... J*a_4 (C1 ... C4 in Jansen & Rit 1995) and the
  afferent input p(t) is the constant mean rate mu. Time is in ms, rates in 1/ms (TVB's
  convention; a = 0.1/ms is the paper's 100/s). With these defaults and no input from a network
  the model settles on a limit cycle in the alpha band (about 10 Hz).
references:
  - >-
    Jansen BH, Rit VG (1995) Electroencephalogram and visual evoked potential generation in a
    mathematical model of coupled cortical columns. Biol Cybern 73(4):357-366.
    doi:10.1007/BF00199471
  - >-
    Jansen BH, Zouridakis G, Brandt ME (1993) A neurophysiologically-based mathematical model
    of flash visual evoked potentials. Biol Cybern 68(3):275-283. doi:10.1007/BF00224863
  - >-
    Sanz-Leon P, Knock SA, Spiegler A, Jirsa VK (2015) Mathematical framework for large-scale
    brain network modeling in The Virtual Brain. NeuroImage 111:385-430.
    doi:10.1016/j.neuroimage.2015.01.002
parameters:
  A:
    value: 3.25
    unit: mV
    domain: {lo: 2.6, hi: 9.75, step: 0.05}
    description: Maximum amplitude of the excitatory postsynaptic potential (EPSP); average synaptic gain.
    grounding: [GO:0060079]  # excitatory postsynaptic potential
  B:
    value: 22.0
    unit: mV
    domain: {lo: 17.6, hi: 110.0, step: 0.2}
    description: Maximum amplitude of the inhibitory postsynaptic potential (IPSP); average synaptic gain.
    grounding: [GO:0060080]  # inhibitory postsynaptic potential
  J:
    value: 135.0
    domain: {lo: 65.0, hi: 1350.0, step: 1.0}
    description: Average number of synapses between the populations (C in Jansen & Rit 1995).
  a_1:
    value: 1.0
    domain: {lo: 0.5, hi: 1.5, step: 0.1}
    description: Average probability of synaptic contacts in the feedback excitatory loop (C1 = a_1*J).
  a_2:
    value: 0.8
    domain: {lo: 0.4, hi: 1.2, step: 0.1}
    description: Average probability of synaptic contacts in the slow feedback excitatory loop (C2 = a_2*J).
  a_3:
    value: 0.25
    domain: {lo: 0.125, hi: 0.375, step: 0.005}
    description: Average probability of synaptic contacts in the feedback inhibitory loop (C3 = a_3*J).
  a_4:
    value: 0.25
    domain: {lo: 0.125, hi: 0.375, step: 0.005}
    description: Average probability of synaptic contacts in the slow feedback inhibitory loop (C4 = a_4*J).
  a:
    value: 0.1
    unit: per_ms
    domain: {lo: 0.05, hi: 0.15, step: 0.01}
    description: Reciprocal of the excitatory time constant (membrane and dendritic delays).
  b:
    value: 0.05
    unit: per_ms
    domain: {lo: 0.025, hi: 0.075, step: 0.005}
    description: Reciprocal of the inhibitory time constant (membrane and dendritic delays).
  mu:
    value: 0.22
    unit: per_ms
    domain: {lo: 0.0, hi: 0.22, step: 0.01}
    description: Mean afferent firing rate p arriving at the excitatory interneurons (220 pulses/s).
  nu_max:
    value: 0.0025
    unit: per_ms
    domain: {lo: 0.00125, hi: 0.00375, step: 1.0e-05}
    description: Half of the maximum firing rate of a population (e0 in Jansen & Rit 1995).
  r:
    value: 0.56
    unit: per_mV
    domain: {lo: 0.28, hi: 0.84, step: 0.01}
    description: Steepness of the sigmoid.
  v0:
    value: 5.52
    unit: mV
    domain: {lo: 3.12, hi: 6.0, step: 0.02}
    description: Mean membrane potential at which a population fires at half its maximum rate.
  p_min:
    value: 0.12
    unit: per_ms
    domain: {lo: 0.0, hi: 0.12, step: 0.01}
    description: Lowest afferent rate of the paper's random input (not used by the deterministic equations).
  p_max:
    value: 0.32
    unit: per_ms
    domain: {lo: 0.0, hi: 0.32, step: 0.01}
    description: Highest afferent rate of the paper's random input (not used by the deterministic equations).
functions:
  sigm:
    arguments: [v]
    equation: 2*nu_max / (1 + exp(r*(v0 - v)))
    description: Sigmoid turning a mean membrane potential (mV) into a mean firing rate (1/ms).
coupling_inputs:
  c_glob:
    unit: per_ms
    description: >-
      Long-range input from the network to the excitatory interneurons (TVB's coupling[0],
      computed from y1 - y2 of the other nodes); 0 without a network.
  local_coupling:
    unit: 1/(mV*ms)
    description: Local (short-range) coupling strength, multiplying y1 - y2 of this node (TVB's local_coupling).
state_variables:
  y0:
    description: Output potential of the pyramidal population (its EPSP filter on the interneurons).
    unit: mV
    equation: y3
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
  y1:
    description: Excitatory postsynaptic potential on the pyramidal cells.
    grounding: [GO:0060079]  # excitatory postsynaptic potential
    unit: mV
    equation: y4
    initial_value: 0.0
    domain: {lo: -500.0, hi: 500.0}
    coupling_variable: true
  y2:
    description: Inhibitory postsynaptic potential on the pyramidal cells.
    grounding: [GO:0060080]  # inhibitory postsynaptic potential
    unit: mV
    equation: y5
    initial_value: 0.0
    domain: {lo: -50.0, hi: 50.0}
    coupling_variable: true
  y3:
    description: Time derivative of y0.
    unit: mV_per_ms
    equation: A*a*sigm(y1 - y2) - 2*a*y3 - a**2*y0
    initial_value: 0.0
    domain: {lo: -6.0, hi: 6.0}
  y4:
    description: Time derivative of y1.
    unit: mV_per_ms
    equation: A*a*(mu + a_2*J*sigm(a_1*J*y0) + c_glob + local_coupling*(y1 - y2)) - 2*a*y4 - a**2*y1
    initial_value: 0.0
    domain: {lo: -20.0, hi: 20.0}
    variable_of_interest: false
  y5:
    description: Time derivative of y2.
    unit: mV_per_ms
    equation: B*b*a_4*J*sigm(a_3*J*y0) - 2*b*y5 - b**2*y2
    initial_value: 0.0
    domain: {lo: -500.0, hi: 500.0}
    variable_of_interest: false
derived_variables:
  v_pyr:
    unit: mV
    equation: y1 - y2
    description: Net postsynaptic potential of the pyramidal cells, the EEG-like output.
