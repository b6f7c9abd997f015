name: LarterBreakspear
iri: brainspec:LarterBreakspear
model_type: neural_mass
description: >-
  Larter-Breakspear model of a cortical region: a population of pyramidal cells with mean
  membrane potential V and a population of inhibitory interneurons (Z), with voltage- and
  ligand-gated Na, K and Ca channels whose open fractions are sigmoids (m_Na, m_K, m_Ca) of V;
  W is the fraction of open K channels. Firing rates QV and QZ are sigmoids of the mean
  potentials. C balances local and long-range excitatory coupling (through AMPA and NMDA
  receptors), which reaches the pyramidal cells through the channels. Quantities are in TVB's
  dimensionless units (potentials scaled so that the Nernst potentials are of order one).
references:
  - >-
    Breakspear M, Terry JR, Friston KJ (2003) Modulation of excitatory synaptic coupling
    facilitates synchronization and complex dynamics in a biophysical model of neuronal
    dynamics. Network 14(4):703-732. doi:10.1088/0954-898X_14_4_305
  - >-
    Larter R, Speelman B, Worth RM (1999) A coupled ordinary differential equation lattice
    model for the simulation of epileptic seizures. Chaos 9(3):795-804. doi:10.1063/1.166453
parameters:
  gCa: {value: 1.1, domain: {lo: 0.9, hi: 1.5, step: 0.1}, description: "Conductance of the population of Ca channels."}
  gK: {value: 2.0, domain: {lo: 1.95, hi: 2.05, step: 0.025}, description: "Conductance of the population of K channels."}
  gL: {value: 0.5, domain: {lo: 0.45, hi: 0.55, step: 0.05}, description: "Conductance of the population of leak channels."}
  phi: {value: 0.7, domain: {lo: 0.3, hi: 0.9, step: 0.1}, description: "Temperature scaling factor."}
  gNa: {value: 6.7, domain: {lo: 0.0, hi: 10.0, step: 0.1}, description: "Conductance of the population of Na channels."}
  TK: {value: 0.0, domain: {lo: 0.0, hi: 0.0001, step: 1.0e-05}, description: "Threshold value for K channels."}
  TCa: {value: -0.01, domain: {lo: -0.02, hi: -0.01, step: 0.0025}, description: "Threshold value for Ca channels."}
  TNa: {value: 0.3, domain: {lo: 0.25, hi: 0.3, step: 0.025}, description: "Threshold value for Na channels."}
  VCa: {value: 1.0, domain: {lo: 0.9, hi: 1.1, step: 0.05}, description: "Ca Nernst potential."}
  VK: {value: -0.7, domain: {lo: -0.8, hi: 1.0, step: 0.1}, description: "K Nernst potential."}
  VL: {value: -0.5, domain: {lo: -0.7, hi: -0.4, step: 0.1}, description: "Nernst potential of the leak channels."}
  VNa: {value: 0.53, domain: {lo: 0.51, hi: 0.55, step: 0.01}, description: "Na Nernst potential."}
  d_K: {value: 0.3, domain: {lo: 0.1, hi: 0.4, step: 0.1}, description: "Spread (variance) of the K channel threshold."}
  tau_K: {value: 1.0, domain: {lo: 1.0, hi: 10.0, step: 1.0}, description: "Relaxation time constant of the K channels."}
  d_Na: {value: 0.15, domain: {lo: 0.1, hi: 0.2, step: 0.05}, description: "Spread of the Na channel threshold."}
  d_Ca: {value: 0.15, domain: {lo: 0.1, hi: 0.2, step: 0.05}, description: "Spread of the Ca channel threshold."}
  aei: {value: 2.0, domain: {lo: 0.1, hi: 2.0, step: 0.1}, description: "Excitatory-to-inhibitory synaptic strength."}
  aie: {value: 2.0, domain: {lo: 0.5, hi: 2.0, step: 0.1}, description: "Inhibitory-to-excitatory synaptic strength."}
  b: {value: 0.1, domain: {lo: 0.0001, hi: 1.0, step: 0.0001}, description: "Time constant scaling factor of the inhibitory population."}
  C: {value: 0.1, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Strength of the long-range excitatory coupling relative to the local one."}
  ane: {value: 1.0, domain: {lo: 0.4, hi: 1.0, step: 0.05}, description: "Non-specific-to-excitatory synaptic strength."}
  ani: {value: 0.4, domain: {lo: 0.3, hi: 0.5, step: 0.05}, description: "Non-specific-to-inhibitory synaptic strength."}
  aee: {value: 0.4, domain: {lo: 0.0, hi: 0.6, step: 0.05}, description: "Excitatory-to-excitatory synaptic strength."}
  Iext: {value: 0.3, domain: {lo: 0.165, hi: 0.3, step: 0.005}, description: "Subcortical (non-specific, thalamic) input strength."}
  rNMDA: {value: 0.25, domain: {lo: 0.2, hi: 0.3, step: 0.05}, description: "Ratio of NMDA to AMPA receptors."}
  VT: {value: 0.0, domain: {lo: 0.0, hi: 0.7, step: 0.01}, description: "Mean threshold potential of the excitatory neurons."}
  d_V: {value: 0.65, domain: {lo: 0.49, hi: 0.7, step: 0.01}, description: "Spread of the excitatory threshold."}
  ZT: {value: 0.0, domain: {lo: 0.0, hi: 0.1, step: 0.005}, description: "Mean threshold potential of the inhibitory neurons."}
  d_Z: {value: 0.7, domain: {lo: 0.001, hi: 0.75, step: 0.05}, description: "Spread of the inhibitory threshold."}
  QV_max: {value: 1.0, domain: {lo: 0.1, hi: 1.0, step: 0.001}, description: "Maximal firing rate of the excitatory population."}
  QZ_max: {value: 1.0, domain: {lo: 0.1, hi: 1.0, step: 0.001}, description: "Maximal firing rate of the inhibitory population."}
  t_scale: {value: 1.0, domain: {lo: 0.1, hi: 1.0, step: 0.001}, description: "Time scale factor."}
coupling_inputs:
  c_glob:
    description: Long-range excitatory input (TVB's coupling[0], computed from V); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*QV to the local excitation.
derived_variables:
  m_Ca: {equation: 0.5*(1 + tanh((V - TCa)/d_Ca)), description: "Fraction of open Ca channels."}
  m_Na: {equation: 0.5*(1 + tanh((V - TNa)/d_Na)), description: "Fraction of open Na channels."}
  m_K: {equation: 0.5*(1 + tanh((V - TK)/d_K)), description: "Fraction of open K channels at equilibrium."}
  QV: {equation: 0.5*QV_max*(1 + tanh((V - VT)/d_V)), description: "Firing rate of the excitatory population."}
  QZ: {equation: 0.5*QZ_max*(1 + tanh((Z - ZT)/d_Z)), description: "Firing rate of the inhibitory population."}
state_variables:
  V:
    description: Mean membrane potential of the pyramidal cells.
    equation: >-
      t_scale*(-(gCa + (1 - C)*rNMDA*aee*(QV + local_coupling*QV) + C*rNMDA*aee*c_glob)*m_Ca*(V - VCa)
      - gK*W*(V - VK) - gL*(V - VL)
      - (gNa*m_Na + (1 - C)*aee*(QV + local_coupling*QV) + C*aee*c_glob)*(V - VNa)
      - aie*Z*QZ + ane*Iext)
    initial_value: 0.0
    domain: {lo: -1.5, hi: 1.5}
    coupling_variable: true
  W:
    description: Fraction of open potassium channels.
    equation: t_scale*phi*(m_K - W)/tau_K
    initial_value: 0.0
    domain: {lo: -1.5, hi: 1.5}
    variable_of_interest: false
  Z:
    description: Mean membrane potential of the inhibitory interneurons.
    equation: t_scale*b*(ani*Iext + aei*V*QV)
    initial_value: 0.0
    domain: {lo: -1.5, hi: 1.5}
    variable_of_interest: false
