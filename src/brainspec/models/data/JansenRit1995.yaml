name: JansenRit1995
iri: brainspec:JansenRit1995
model_type: neural_mass
description: >-
  The original formulation of Jansen and Rit (1995) of their cortical column model: a
  pyramidal population with excitatory and inhibitory interneuron feedback, each synapse a
  second-order linear filter (impulse response A*a*t*exp(-a*t) or B*b*t*exp(-b*t)) and each
  population converting potential to rate with the sigmoid Sigm(v) = 2*e0/(1 + exp(r*(v0 - v))).
  The connectivity constants are C1 = C, C2 = 0.8*C, C3 = C4 = 0.25*C (derived parameters)
  and the afferent input p is a pulse density; y1 - y2 is the EEG-like output. The paper's
  standard values are used (A = 3.25 mV, B = 22 mV, a = 100/s, b = 50/s, v0 = 6 mV,
  e0 = 2.5/s, r = 0.56/mV, C = 135) with the mean of its input range, p = 220 pulses/s
  (p ranges over 120-320/s); rates are written per ms (a = 0.1/ms) so that the model runs
  with time in ms like TVB's models. With these values it produces the alpha rhythm (about
  11 Hz). c_glob is the input from other columns (the paper's K*y(t - delay)).
references:
  - >-
    Jansen BH, Rit VG (1995) Electroencephalogram and visual evoked potential generation in a
    mathematical model of coupled cortical columns. Biol Cybern 73(4):357-366.
    doi:10.1007/BF00199471
  - >-
    Lopes da Silva FH, Hoeks A, Smits H, Zetterberg LH (1974) Model of brain rhythmic activity:
    the alpha-rhythm of the thalamus. Kybernetik 15(1):27-37. doi:10.1007/BF00270757
parameters:
  A: {value: 3.25, unit: mV, domain: {lo: 2.0, hi: 10.0}, description: "Maximum amplitude of the EPSP.", grounding: [GO:0060079]}
  B: {value: 22.0, unit: mV, domain: {lo: 10.0, hi: 110.0}, description: "Maximum amplitude of the IPSP.", grounding: [GO:0060080]}
  a: {value: 0.1, unit: per_ms, domain: {lo: 0.05, hi: 0.15}, description: "Reciprocal of the excitatory time constant (100/s)."}
  b: {value: 0.05, unit: per_ms, domain: {lo: 0.025, hi: 0.075}, description: "Reciprocal of the inhibitory time constant (50/s)."}
  C: {value: 135.0, domain: {lo: 68.0, hi: 1350.0}, description: "Lumped connectivity constant (average number of synapses)."}
  e0: {value: 0.0025, unit: per_ms, description: "Half of the maximum firing rate (2.5/s)."}
  v0: {value: 6.0, unit: mV, description: "Potential at which half of the maximum firing rate is reached."}
  r: {value: 0.56, unit: per_mV, description: "Steepness of the sigmoid."}
  p: {value: 0.22, unit: per_ms, domain: {lo: 0.12, hi: 0.32}, description: "Afferent pulse density (220/s, the mean of the paper's 120-320/s)."}
derived_parameters:
  C1: {equation: C, description: "Pyramidal to excitatory interneuron connectivity."}
  C2: {equation: 0.8*C, description: "Excitatory interneuron to pyramidal connectivity."}
  C3: {equation: 0.25*C, description: "Pyramidal to inhibitory interneuron connectivity."}
  C4: {equation: 0.25*C, description: "Inhibitory interneuron to pyramidal connectivity."}
functions:
  Sigm:
    arguments: [v]
    equation: 2*e0/(1 + exp(r*(v0 - v)))
    description: Sigmoid turning an average membrane potential (mV) into a pulse density (1/ms).
coupling_inputs:
  c_glob:
    unit: per_ms
    description: Input from other columns to the pyramidal cells' excitatory input (0 for a single column).
derived_variables:
  v_pyr: {equation: y1 - y2, unit: mV, description: "Net postsynaptic potential of the pyramidal cells (EEG-like output)."}
state_variables:
  y0: {equation: y3, unit: mV, initial_value: 0.0, domain: {lo: -1.0, hi: 1.0}, description: "Output of the pyramidal population (its EPSP on the interneurons)."}
  y1: {equation: y4, unit: mV, initial_value: 0.0, domain: {lo: -20.0, hi: 40.0}, coupling_variable: true, description: "EPSP of the excitatory interneurons on the pyramidal cells."}
  y2: {equation: y5, unit: mV, initial_value: 0.0, domain: {lo: -10.0, hi: 40.0}, coupling_variable: true, description: "IPSP of the inhibitory interneurons on the pyramidal cells."}
  y3: {equation: A*a*Sigm(y1 - y2) - 2*a*y3 - a**2*y0, unit: mV_per_ms, initial_value: 0.0, domain: {lo: -6.0, hi: 6.0}, variable_of_interest: false, description: "Time derivative of y0."}
  y4: {equation: A*a*(p + C2*Sigm(C1*y0) + c_glob) - 2*a*y4 - a**2*y1, unit: mV_per_ms, initial_value: 0.0, domain: {lo: -20.0, hi: 20.0}, variable_of_interest: false, description: "Time derivative of y1."}
  y5: {equation: B*b*C4*Sigm(C3*y0) - 2*b*y5 - b**2*y2, unit: mV_per_ms, initial_value: 0.0, domain: {lo: -20.0, hi: 20.0}, variable_of_interest: false, description: "Time derivative of y2."}
