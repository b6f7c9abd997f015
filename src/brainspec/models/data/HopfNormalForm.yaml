name: HopfNormalForm
iri: brainspec:HopfNormalForm
model_type: phenomenological
description: >-
  Normal form of the Hopf bifurcation in polar coordinates, dr/dt = r*(mu + l1*r**2),
  dtheta/dt = omega + b*r**2. With the first Lyapunov coefficient l1 < 0 (supercritical) a
  stable limit cycle of radius sqrt(-mu/l1) appears for mu > 0; with l1 > 0 (subcritical) an
  unstable cycle exists for mu < 0.
references:
  - >-
    Kuznetsov YA (2004) Elements of Applied Bifurcation Theory, 3rd edn. Springer, New York.
    doi:10.1007/978-1-4757-3978-7
parameters:
  mu: {value: 0.5, domain: {lo: -1.0, hi: 1.0}, description: "Bifurcation parameter."}
  l1: {value: -1.0, domain: {lo: -2.0, hi: 2.0}, description: "First Lyapunov coefficient (negative: supercritical)."}
  omega: {value: 1.0, domain: {lo: 0.0, hi: 10.0}, description: "Angular frequency at the bifurcation."}
  b: {value: 0.0, domain: {lo: -2.0, hi: 2.0}, description: "Amplitude dependence of the frequency."}
state_variables:
  r: {equation: r*(mu + l1*r**2), initial_value: 0.1, domain: {lo: 0.0, hi: 2.0}, description: "Amplitude."}
  theta: {equation: omega + b*r**2, initial_value: 0.0, domain: {lo: 0.0, hi: 6.283185307179586}, description: "Phase."}
