name: ReducedWongWangExcInh
iri: brainspec:ReducedWongWangExcInh
model_type: mean_field
description: >-
  Reduced Wong-Wang model with an excitatory and an inhibitory population (Deco et al. 2014):
  S_e and S_i are the average NMDA and GABA gating variables. Each population's rate is
  Abbott and Chance's transfer function H of its total input current, fitted to a spiking
  network; the local feedback inhibition J_i can be tuned (feedback inhibition control) to
  keep the excitatory rate near 3 Hz. Network input reaches the excitatory population (and,
  scaled by lamda, the inhibitory one). Rates are in Hz and time in ms, as in TVB.
references:
  - >-
    Deco G, Ponce-Alvarez A, Hagmann P, Romani GL, Mantini D, Corbetta M (2014) How local
    excitation-inhibition ratio impacts the whole brain dynamics. J Neurosci
    34(23):7886-7898. doi:10.1523/JNEUROSCI.5068-13.2014
  - >-
    Wong KF, Wang XJ (2006) A recurrent network mechanism of time integration in perceptual
    decisions. J Neurosci 26(4):1314-1328. doi:10.1523/JNEUROSCI.3733-05.2006
parameters:
  a_e: {value: 310.0, unit: 1/nC, domain: {lo: 0.0, hi: 500.0, step: 1.0}, description: "Excitatory input gain, fitted to the spiking network."}
  b_e: {value: 125.0, unit: Hz, domain: {lo: 0.0, hi: 200.0, step: 1.0}, description: "Excitatory input shift, fitted to the spiking network."}
  d_e: {value: 0.16, unit: s, domain: {lo: 0.0, hi: 0.2, step: 0.001}, description: "Excitatory curvature parameter, fitted to the spiking network."}
  gamma_e: {value: 0.000641, domain: {lo: 0.0, hi: 0.001, step: 1.0e-05}, description: "Excitatory kinetic parameter (0.641 per ms per kHz of rate: rates are in Hz here)."}
  tau_e: {value: 100.0, unit: ms, domain: {lo: 50.0, hi: 150.0, step: 1.0}, description: "Excitatory NMDA decay time constant."}
  w_p: {value: 1.4, domain: {lo: 0.0, hi: 2.0, step: 0.01}, description: "Excitatory population recurrence weight."}
  J_N: {value: 0.15, unit: nA, domain: {lo: 0.001, hi: 0.5, step: 0.001}, description: "NMDA synaptic coupling current."}
  W_e: {value: 1.0, domain: {lo: 0.0, hi: 2.0, step: 0.01}, description: "Scaling of the external input to the excitatory population."}
  a_i: {value: 615.0, unit: 1/nC, domain: {lo: 0.0, hi: 1000.0, step: 1.0}, description: "Inhibitory input gain, fitted to the spiking network."}
  b_i: {value: 177.0, unit: Hz, domain: {lo: 0.0, hi: 200.0, step: 1.0}, description: "Inhibitory input shift, fitted to the spiking network."}
  d_i: {value: 0.087, unit: s, domain: {lo: 0.0, hi: 0.2, step: 0.001}, description: "Inhibitory curvature parameter, fitted to the spiking network."}
  gamma_i: {value: 0.001, domain: {lo: 0.0, hi: 0.002, step: 1.0e-05}, description: "Inhibitory kinetic parameter (rates in Hz)."}
  tau_i: {value: 10.0, unit: ms, domain: {lo: 5.0, hi: 100.0, step: 1.0}, description: "Inhibitory (GABA) decay time constant."}
  J_i: {value: 1.0, unit: nA, domain: {lo: 0.001, hi: 2.0, step: 0.001}, description: "Local inhibitory (feedback inhibition) current."}
  W_i: {value: 0.7, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Scaling of the external input to the inhibitory population."}
  I_o: {value: 0.382, unit: nA, domain: {lo: 0.0, hi: 1.0, step: 0.001}, description: "Effective external input current."}
  I_ext: {value: 0.0, unit: nA, domain: {lo: 0.0, hi: 1.0, step: 0.001}, description: "Effective external stimulus current."}
  G: {value: 2.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Global coupling scaling."}
  lamda: {value: 0.0, domain: {lo: 0.0, hi: 1.0, step: 0.01}, description: "Scaling of the global coupling onto the inhibitory population (lambda in the paper; lamda because lambda is reserved)."}
coupling_inputs:
  c_glob:
    description: Network input (TVB's coupling[0], computed from S_e of the other nodes); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*S_e to the network input.
derived_variables:
  coupling:
    unit: nA
    equation: G*J_N*(c_glob + local_coupling*S_e)
    description: Long-range excitatory current.
  I_e:
    equation: W_e*I_o + w_p*J_N*S_e - J_i*S_i + coupling + I_ext
    description: Total input current to the excitatory population (nA).
  I_i:
    equation: W_i*I_o + J_N*S_e - S_i + lamda*coupling
    description: Total input current to the inhibitory population (nA; the inhibitory self-coupling is 1 nA).
  x_e:
    equation: a_e*I_e - b_e
    description: Argument of the excitatory transfer function (Hz).
  H_e:
    equation: x_e/(1 - exp(-d_e*x_e))
    description: Firing rate of the excitatory population (Hz).
  x_i:
    equation: a_i*I_i - b_i
    description: Argument of the inhibitory transfer function (Hz).
  H_i:
    equation: x_i/(1 - exp(-d_i*x_i))
    description: Firing rate of the inhibitory population (Hz).
state_variables:
  S_e:
    description: Average excitatory (NMDA) synaptic gating variable.
    equation: -S_e/tau_e + (1 - S_e)*H_e*gamma_e
    initial_value: 0.1
    domain: {lo: 0.0, hi: 1.0}
    boundaries: {lo: 0.0, hi: 1.0}
    coupling_variable: true
  S_i:
    description: Average inhibitory (GABA) synaptic gating variable.
    equation: -S_i/tau_i + H_i*gamma_i
    initial_value: 0.05
    domain: {lo: 0.0, hi: 1.0}
    boundaries: {lo: 0.0, hi: 1.0}
