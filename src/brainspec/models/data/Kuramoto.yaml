name: Kuramoto
iri: brainspec:Kuramoto
model_type: phase_oscillator
description: >-
  Kuramoto phase oscillator: a phase theta advancing at the natural angular frequency omega,
  pulled by the network through its coupling (in TVB the Kuramoto coupling function computes
  the mean of sin(theta_j - theta_i) over the connections). TVB adds local coupling as
  sin(local_coupling*theta), which vanishes without local connectivity (and is why theta is
  given no unit: that term is a pure number).
references:
  - >-
    Kuramoto Y (1975) Self-entrainment of a population of coupled non-linear oscillators. In:
    Araki H (ed) International Symposium on Mathematical Problems in Theoretical Physics.
    Lecture Notes in Physics 39:420-422. doi:10.1007/BFb0013365
  - >-
    Cabral J, Hugues E, Sporns O, Deco G (2011) Role of local network oscillations in
    resting-state functional connectivity. NeuroImage 57(1):130-139.
    doi:10.1016/j.neuroimage.2011.04.010
parameters:
  omega:
    value: 1.0
    unit: rad/ms
    domain: {lo: 0.01, hi: 200.0, step: 0.1}
    description: Natural angular frequency of the oscillator.
coupling_inputs:
  c_glob:
    unit: rad/ms
    description: Network input (TVB's coupling[0], computed from theta); 0 without a network.
  local_coupling:
    description: Local coupling strength (TVB adds sin(local_coupling*theta)).
state_variables:
  theta:
    description: Phase of the oscillator.
    equation: omega + c_glob + sin(local_coupling*theta)
    initial_value: 0.0
    domain: {lo: 0.0, hi: 6.283185307179586}
    coupling_variable: true
