name: SupHopf
iri: brainspec:SupHopf
model_type: phenomenological
description: >-
  Normal form of a supercritical Hopf bifurcation (Stuart-Landau oscillator) in Cartesian
  coordinates, used by Deco et al. (2017) for whole-brain models of resting-state
  fluctuations: for a < 0 the node has a stable focus (noise-driven fluctuations), for a > 0 a
  stable limit cycle of radius sqrt(a) at angular frequency omega. Each coordinate receives
  its own network input.
references:
  - >-
    Deco G, Kringelbach ML, Jirsa VK, Ritter P (2017) The dynamics of resting fluctuations in
    the brain: metastability and its dynamical cortical core. Sci Rep 7:3095.
    doi:10.1038/s41598-017-03073-5
  - >-
    Kuznetsov YA (2004) Elements of Applied Bifurcation Theory, 3rd edn. Springer, New York.
    doi:10.1007/978-1-4757-3978-7
parameters:
  a: {value: -0.5, domain: {lo: -10.0, hi: 10.0, step: 0.01}, description: "Local bifurcation parameter."}
  omega: {value: 1.0, unit: rad/ms, domain: {lo: 0.05, hi: 630.0, step: 0.01}, description: "Angular frequency of the oscillation."}
coupling_inputs:
  c_x:
    description: Network input to x (TVB's coupling[0], computed from x); 0 without a network.
  c_y:
    description: Network input to y (TVB's coupling[1], computed from y); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*x.
state_variables:
  x:
    description: Real part of the complex amplitude.
    equation: (a - x**2 - y**2)*x - omega*y + c_x + local_coupling*x
    initial_value: 0.1
    domain: {lo: -5.0, hi: 5.0}
    coupling_variable: true
  y:
    description: Imaginary part of the complex amplitude.
    equation: (a - x**2 - y**2)*y + omega*x + c_y
    initial_value: 0.0
    domain: {lo: -5.0, hi: 5.0}
    coupling_variable: true
    variable_of_interest: false
