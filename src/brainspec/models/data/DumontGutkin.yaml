name: DumontGutkin
iri: brainspec:DumontGutkin
model_type: mean_field
description: >-
  Dumont-Gutkin mean field of an excitatory and an inhibitory population of quadratic
  integrate-and-fire neurons (the Montbrió-Pazó-Roxin equations for each population's rate
  r and mean potential V) coupled through first-order synapses s_ab (from population b to
  population a, time constant tau_s, weight J_ab). Used to derive macroscopic phase-resetting
  curves of PING-type gamma oscillations. Network input excites both populations' synapses,
  the inhibitory one scaled by Gamma.
references:
  - >-
    Dumont G, Gutkin B (2019) Macroscopic phase resetting-curves determine oscillatory
    coherence and signal transfer in inter-coupled neural circuits. PLoS Comput Biol
    15(5):e1007019. doi:10.1371/journal.pcbi.1007019
parameters:
  I_e: {value: 0.0, domain: {lo: -10.0, hi: 10.0, step: 0.01}, description: "External homogeneous current on the excitatory population."}
  Delta_e: {value: 1.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width of the distribution of excitabilities, excitatory population."}
  eta_e: {value: -5.0, domain: {lo: -10.0, hi: 10.0, step: 0.0001}, description: "Centre of the distribution of excitabilities, excitatory population."}
  tau_e: {value: 10.0, domain: {lo: 0.0, hi: 15.0, step: 0.01}, description: "Characteristic time of the excitatory population."}
  I_i: {value: 0.0, domain: {lo: -10.0, hi: 10.0, step: 0.01}, description: "External current on the inhibitory population."}
  Delta_i: {value: 1.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width of the distribution of excitabilities, inhibitory population."}
  eta_i: {value: -5.0, domain: {lo: -10.0, hi: 10.0, step: 0.0001}, description: "Centre of the distribution of excitabilities, inhibitory population."}
  tau_i: {value: 10.0, domain: {lo: 0.0, hi: 15.0, step: 0.01}, description: "Characteristic time of the inhibitory population."}
  tau_s: {value: 1.0, domain: {lo: 0.0, hi: 15.0, step: 0.01}, description: "Synaptic time constant."}
  J_ee: {value: 0.0, domain: {lo: -25.0, hi: 25.0, step: 0.0001}, description: "Synaptic weight e to e."}
  J_ei: {value: 10.0, domain: {lo: -25.0, hi: 25.0, step: 0.0001}, description: "Synaptic weight i to e."}
  J_ie: {value: 0.0, domain: {lo: -25.0, hi: 25.0, step: 0.0001}, description: "Synaptic weight e to i."}
  J_ii: {value: 15.0, domain: {lo: -25.0, hi: 25.0, step: 0.0001}, description: "Synaptic weight i to i."}
  Gamma: {value: 5.0, domain: {lo: 0.0, hi: 10.0, step: 0.1}, description: "Ratio of the global couplings onto the inhibitory and excitatory populations, G_ie/G_ee."}
coupling_inputs:
  c_glob:
    description: Network input (TVB's coupling[0], computed from r_e); 0 without a network.
state_variables:
  r_e:
    description: Firing rate of the excitatory population.
    equation: (Delta_e/(pi*tau_e) + 2*V_e*r_e)/tau_e
    initial_value: 0.1
    domain: {lo: 0.0, hi: 2.0}
    boundaries: {lo: 0.0, hi: .inf}
    coupling_variable: true
  V_e:
    description: Mean membrane potential of the excitatory population.
    equation: (V_e**2 + eta_e - tau_e**2*pi**2*r_e**2 + tau_e*s_ee - tau_e*s_ei + I_e)/tau_e
    initial_value: -1.0
    domain: {lo: -2.0, hi: 1.5}
    coupling_variable: true
  s_ee:
    description: Synaptic activation from the excitatory to the excitatory population.
    equation: (-s_ee + J_ee*r_e + c_glob)/tau_s
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
  s_ei:
    description: Synaptic activation from the inhibitory to the excitatory population.
    equation: (-s_ei + J_ei*r_i)/tau_s
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
  r_i:
    description: Firing rate of the inhibitory population.
    equation: (Delta_i/(pi*tau_i) + 2*V_i*r_i)/tau_i
    initial_value: 0.1
    domain: {lo: 0.0, hi: 2.0}
    boundaries: {lo: 0.0, hi: .inf}
    coupling_variable: true
  V_i:
    description: Mean membrane potential of the inhibitory population.
    equation: (V_i**2 + eta_i - tau_i**2*pi**2*r_i**2 + tau_i*s_ie - tau_i*s_ii + I_i)/tau_i
    initial_value: -1.0
    domain: {lo: -2.0, hi: 1.5}
    coupling_variable: true
  s_ie:
    description: Synaptic activation from the excitatory to the inhibitory population.
    equation: (-s_ie + J_ie*r_e + Gamma*c_glob)/tau_s
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
  s_ii:
    description: Synaptic activation from the inhibitory to the inhibitory population.
    equation: (-s_ii + J_ii*r_i)/tau_s
    initial_value: 0.0
    domain: {lo: -1.0, hi: 1.0}
