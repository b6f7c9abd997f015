name: LotkaVolterra
iri: brainspec:LotkaVolterra
model_type: generic
description: >-
  Lotka-Volterra predator-prey model: prey x grow at rate alpha and are eaten at rate beta*y;
  predators y grow at rate delta*x and die at rate gamma. The orbits are closed around the
  coexistence point (gamma/delta, alpha/beta): the quantity
  delta*x - gamma*log(x) + beta*y - alpha*log(y) is conserved.
references:
  - >-
    Lotka AJ (1920) Analytical note on certain rhythmic relations in organic systems. Proc Natl
    Acad Sci USA 6(7):410-415. doi:10.1073/pnas.6.7.410
  - >-
    Volterra V (1926) Fluctuations in the abundance of a species considered mathematically.
    Nature 118:558-560. doi:10.1038/118558a0
parameters:
  alpha: {value: 1.1, domain: {lo: 0.0, hi: 3.0}, description: "Growth rate of the prey."}
  beta: {value: 0.4, domain: {lo: 0.0, hi: 2.0}, description: "Predation rate."}
  delta: {value: 0.1, domain: {lo: 0.0, hi: 1.0}, description: "Growth of the predators per prey eaten."}
  gamma: {value: 0.4, domain: {lo: 0.0, hi: 2.0}, description: "Death rate of the predators."}
derived_variables:
  V:
    equation: delta*x - gamma*log(x) + beta*y - alpha*log(y)
    description: The conserved quantity (first integral) of the flow.
state_variables:
  x: {equation: alpha*x - beta*x*y, initial_value: 10.0, domain: {lo: 0.1, hi: 20.0}, description: "Prey population."}
  y: {equation: delta*x*y - gamma*y, initial_value: 10.0, domain: {lo: 0.1, hi: 20.0}, description: "Predator population."}
