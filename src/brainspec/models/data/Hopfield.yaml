name: Hopfield
iri: brainspec:Hopfield
model_type: neural_mass
description: >-
  Hopfield's continuous (graded-response) neural network node as implemented in TVB: the
  activity x relaxes with time constant taux towards its network input, and the threshold
  theta is either static (dynamic = 0: TVB integrates theta with the same right-hand side as
  x) or dynamic (dynamic = 1: theta relaxes with the slower time constant tauT towards its own
  network input). The nonlinearity of the network (the sigmoid of the inputs and their
  thresholds) lives in the coupling function, so the node itself is linear.
references:
  - >-
    Hopfield JJ (1984) Neurons with graded response have collective computational properties
    like those of two-state neurons. Proc Natl Acad Sci USA 81(10):3088-3092.
    doi:10.1073/pnas.81.10.3088
  - >-
    Hopfield JJ (1982) Neural networks and physical systems with emergent collective
    computational abilities. Proc Natl Acad Sci USA 79(8):2554-2558.
    doi:10.1073/pnas.79.8.2554
parameters:
  taux:
    value: 1.0
    domain: {lo: 0.01, hi: 100.0, step: 0.01}
    description: Fast time scale of the activity x.
  tauT:
    value: 5.0
    domain: {lo: 0.01, hi: 100.0, step: 0.01}
    description: Slow time scale of the threshold theta (dynamic mode).
  dynamic:
    value: 0.0
    domain: {lo: 0.0, hi: 1.0, step: 1.0}
    description: 0 for a static threshold, 1 for a dynamic threshold theta.
coupling_inputs:
  c_glob:
    description: Network input to x (TVB's coupling[0], computed from x); 0 without a network.
  c_theta:
    description: Network input to theta in the dynamic mode (TVB's coupling[1]); 0 without a network.
state_variables:
  x:
    description: Activity (mean membrane potential) of the node.
    equation: (-x + c_glob)/taux
    initial_value: 0.5
    domain: {lo: -1.0, hi: 2.0}
    coupling_variable: true
  theta:
    description: Threshold of the node.
    equation: where(dynamic > 0, (-theta + c_theta)/tauT, (-x + c_glob)/taux)
    initial_value: 0.5
    domain: {lo: 0.0, hi: 1.0}
    variable_of_interest: false
