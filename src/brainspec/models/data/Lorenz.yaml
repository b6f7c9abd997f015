name: Lorenz
iri: brainspec:Lorenz
model_type: generic
description: >-
  Lorenz's three-mode truncation of Rayleigh-Bénard convection: x is the intensity of the
  convective motion, y and z the horizontal and vertical temperature variations. For the
  classic parameters (sigma = 10, rho = 28, beta = 8/3) the flow is chaotic on the Lorenz
  attractor; for rho > 1 it has the fixed points (+-sqrt(beta*(rho - 1)), +-sqrt(beta*(rho - 1)),
  rho - 1) besides the origin.
references:
  - >-
    Lorenz EN (1963) Deterministic nonperiodic flow. J Atmos Sci 20(2):130-141.
    doi:10.1175/1520-0469(1963)020<0130:DNF>2.0.CO;2
parameters:
  sigma: {value: 10.0, domain: {lo: 0.0, hi: 20.0}, description: "Prandtl number."}
  rho: {value: 28.0, domain: {lo: 0.0, hi: 100.0}, description: "Rayleigh number relative to its critical value."}
  beta: {value: 2.6666666666666665, domain: {lo: 0.0, hi: 5.0}, description: "Geometric factor (8/3)."}
state_variables:
  x: {equation: sigma*(y - x), initial_value: 1.0, domain: {lo: -20.0, hi: 20.0}, description: "Intensity of the convective motion."}
  y: {equation: x*(rho - z) - y, initial_value: 1.0, domain: {lo: -30.0, hi: 30.0}, description: "Temperature difference between ascending and descending currents."}
  z: {equation: x*y - beta*z, initial_value: 1.0, domain: {lo: 0.0, hi: 50.0}, description: "Distortion of the vertical temperature profile."}
