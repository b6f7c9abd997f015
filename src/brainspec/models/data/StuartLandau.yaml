name: StuartLandau
iri: brainspec:StuartLandau
model_type: phenomenological
description: >-
  Stuart-Landau oscillator, dz/dt = (mu + i*omega)*z - (1 + i*beta)*|z|**2*z, in real
  coordinates z = x + i*y: the normal form of a supercritical Hopf bifurcation with
  amplitude-dependent frequency (shear beta). For mu > 0 it has a stable limit cycle of
  radius sqrt(mu) and angular frequency omega - beta*mu.
references:
  - >-
    Stuart JT (1960) On the non-linear mechanics of wave disturbances in stable and unstable
    parallel flows. Part 1. J Fluid Mech 9(3):353-370. doi:10.1017/S002211206000116X
  - >-
    Kuramoto Y (1984) Chemical Oscillations, Waves, and Turbulence. Springer, Berlin.
    doi:10.1007/978-3-642-69689-3
parameters:
  mu: {value: 1.0, domain: {lo: -2.0, hi: 2.0}, description: "Bifurcation parameter (distance from the Hopf bifurcation)."}
  omega: {value: 1.0, domain: {lo: 0.0, hi: 10.0}, description: "Angular frequency at zero amplitude."}
  beta: {value: 0.0, domain: {lo: -2.0, hi: 2.0}, description: "Shear: change of frequency with amplitude."}
coupling_inputs:
  c_x: {description: "Network input to x; 0 without a network."}
  c_y: {description: "Network input to y; 0 without a network."}
state_variables:
  x: {equation: mu*x - omega*y - (x**2 + y**2)*(x - beta*y) + c_x, initial_value: 0.1, domain: {lo: -2.0, hi: 2.0}, coupling_variable: true, description: "Real part of the amplitude."}
  y: {equation: mu*y + omega*x - (x**2 + y**2)*(beta*x + y) + c_y, initial_value: 0.0, domain: {lo: -2.0, hi: 2.0}, coupling_variable: true, description: "Imaginary part of the amplitude."}
