name: Linear
iri: brainspec:Linear
model_type: phenomenological
description: >-
  A linear node, dx/dt = gamma*x + input: the simplest network node, relaxing at the rate
  -gamma towards the input it receives. A network of such nodes is a linear system whose
  covariance can be computed analytically; the node is stable in a network when -gamma exceeds
  its (weighted) in-degree.
references:
  - >-
    Sanz Leon P, Knock SA, Woodman MM, Domide L, Mersmann J, McIntosh AR, Jirsa VK (2013) The
    Virtual Brain: a simulator of primate brain network dynamics. Front Neuroinform 7:10.
    doi:10.3389/fninf.2013.00010
parameters:
  gamma:
    value: -10.0
    domain: {lo: -100.0, hi: 0.0, step: 1.0}
    description: >-
      Damping coefficient: how quickly the node's activity relaxes; it must be larger in
      magnitude than the node's in-degree for the network to be stable.
coupling_inputs:
  c_glob:
    description: Network input (TVB's coupling[0], computed from x); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*x.
state_variables:
  x:
    description: Activity of the node.
    equation: gamma*x + c_glob + local_coupling*x
    initial_value: 0.5
    domain: {lo: -1.0, hi: 1.0}
    coupling_variable: true
