name: EpileptorCodim3
iri: brainspec:EpileptorCodim3
model_type: phenomenological
description: >-
  Fast-slow bursters in the unfolding of the degenerate Takens-Bogdanov singularity of
  codimension 3 (Saggio et al. 2017). The fast subsystem (x, y) is the unfolding with
  parameters (mu2, mu1, nu) on a sphere of radius R; the slow variable z moves them along an
  arc of a great circle from the onset point (mu2_start, mu1_start, nu_start) towards the offset
  point (mu2_stop, mu1_stop, nu_stop), so that the sequence of bifurcations crossed sets the
  class of the burster (default: class c2s, saddle-node onset and saddle-homoclinic offset).
  The slow variable switches direction when the distance of the fast state from the resting
  state xs exceeds dstar. E and F are the orthonormal directions of the arc. As in TVB, the
  arguments of the trigonometric and cube-root expressions are real and Cardano's formula is
  evaluated as a complex number.
references:
  - >-
    Saggio ML, Spiegler A, Bernard C, Jirsa VK (2017) Fast-slow bursters in the unfolding of
    a high codimension singularity and the ultra-slow transitions of classes. J Math Neurosci
    7:7. doi:10.1186/s13408-017-0050-8
parameters:
  mu1_start:
    value: -0.02285
    domain: {lo: -1.0, hi: 1.0}
    description: mu1 at the start point of the path (onset), default for class c2s.
  mu2_start:
    value: 0.3448
    domain: {lo: -1.0, hi: 1.0}
    description: mu2 at the start point of the path (onset), default for class c2s.
  nu_start:
    value: 0.2014
    domain: {lo: -1.0, hi: 1.0}
    description: nu at the start point of the path (onset), default for class c2s.
  mu1_stop:
    value: -0.07465
    domain: {lo: -1.0, hi: 1.0}
    description: mu1 at the end point of the path (offset), default for class c2s.
  mu2_stop:
    value: 0.3351
    domain: {lo: -1.0, hi: 1.0}
    description: mu2 at the end point of the path (offset), default for class c2s.
  nu_stop:
    value: 0.2053
    domain: {lo: -1.0, hi: 1.0}
    description: nu at the end point of the path (offset), default for class c2s.
  b:
    value: 1.0
    description: Unfolding type of the degenerate Takens-Bogdanov bifurcation (1 = focus type).
  R:
    value: 0.4
    domain: {lo: 0.0, hi: 2.5}
    description: Radius of the sphere in the unfolding.
  c:
    value: 0.001
    domain: {lo: 0.0, hi: 0.01}
    description: Speed of the slow variable.
  dstar:
    value: 0.3
    domain: {lo: -0.1, hi: 0.5}
    description: Threshold for the inversion of the slow variable.
  Ks:
    value: 0.0
    description: Slow permittivity coupling strength (0, no coupling, by default).
  N:
    value: 1.0
    domain: {lo: 1.0, hi: 3.0, step: 1.0}
    description: The branch (1, 2 or 3) of the resting state xs.
  modification:
    value: 1.0
    domain: {lo: 0.0, hi: 1.0, step: 1.0}
    description: 1 (default) adds 0.1*(z - 0.5)**7 to stabilise the slow variable for negative dstar; 0 omits it.
derived_parameters:
  A_norm:
    equation: sqrt(mu2_start**2 + mu1_start**2 + nu_start**2)
    description: Length of the start point (mu2, -mu1, nu).
  E_0: {equation: mu2_start/A_norm, description: "First component of the unit vector towards the start point."}
  E_1: {equation: -mu1_start/A_norm, description: "Second component of the unit vector towards the start point."}
  E_2: {equation: nu_start/A_norm, description: "Third component of the unit vector towards the start point."}
  C_0:
    equation: (-mu1_start)*nu_stop - nu_start*(-mu1_stop)
    description: First component of the cross product of the start and end points.
  C_1:
    equation: nu_start*mu2_stop - mu2_start*nu_stop
    description: Second component of the cross product of the start and end points.
  C_2:
    equation: mu2_start*(-mu1_stop) - (-mu1_start)*mu2_stop
    description: Third component of the cross product of the start and end points.
  Fu_0: {equation: C_1*nu_start - C_2*(-mu1_start), description: "First component of (start x end) x start."}
  Fu_1: {equation: C_2*mu2_start - C_0*nu_start, description: "Second component of (start x end) x start."}
  Fu_2: {equation: C_0*(-mu1_start) - C_1*mu2_start, description: "Third component of (start x end) x start."}
  F_norm: {equation: sqrt(Fu_0**2 + Fu_1**2 + Fu_2**2), description: "Length of (start x end) x start."}
  F_0: {equation: Fu_0/F_norm, description: "First component of the unit vector along the arc."}
  F_1: {equation: Fu_1/F_norm, description: "Second component of the unit vector along the arc."}
  F_2: {equation: Fu_2/F_norm, description: "Third component of the unit vector along the arc."}
  k_re:
    equation: where(N == 1, 1, -0.5)
    description: Real coefficient of the cube roots in the resting state xs on branch N.
  k_im:
    equation: where(N == 1, 0, where(N == 2, -sqrt(3)/2, sqrt(3)/2))
    description: Imaginary coefficient of the cube roots in the resting state xs on branch N.
functions:
  cbrt_re:
    arguments: [w]
    equation: where(w >= 0, 1, 0.5)*abs(w)**(1/3)
    description: Real part of the principal complex cube root of a real number w.
  cbrt_im:
    arguments: [w]
    equation: where(w >= 0, 0, sqrt(3)/2)*abs(w)**(1/3)
    description: Imaginary part of the principal complex cube root of a real number w.
coupling_inputs:
  c_glob:
    description: Network input computed from x (TVB's coupling[0]), acting on z through Ks; 0 without a network.
derived_variables:
  mu2:
    equation: R*(E_0*cos(z) + F_0*sin(z))
    description: Unfolding parameter mu2 on the path.
  mu1:
    equation: -R*(E_1*cos(z) + F_1*sin(z))
    description: Unfolding parameter mu1 on the path.
  nu:
    equation: R*(E_2*cos(z) + F_2*sin(z))
    description: Unfolding parameter nu on the path.
  D:
    equation: mu1**2/4 - mu2**3/27
    description: Discriminant of the cubic x**3 - mu2*x - mu1 (Cardano's formula).
  theta:
    equation: arctan2(sqrt(abs(D)), mu1/2)/3
    description: >-
      For D < 0, the argument of the principal cube root of u = mu1/2 + sqrt(D) (whose
      modulus is sqrt(mu2/3)).
  u:
    equation: mu1/2 + sqrt(abs(D))
    description: For D >= 0, the real number u = mu1/2 + sqrt(D) of Cardano's formula.
  v:
    equation: mu1/2 - sqrt(abs(D))
    description: For D >= 0, the real number v = mu1/2 - sqrt(D) of Cardano's formula.
  xs:
    equation: >-
      where(D < 0, 2*sqrt(mu2/3)*(k_re*cos(theta) + k_im*sin(theta)),
      k_re*(cbrt_re(u) + cbrt_re(v)) + k_im*(cbrt_im(u) - cbrt_im(v)))
    description: >-
      The resting state on branch N: the real part of Cardano's root, cbrt(u) + cbrt(v) for
      N = 1 and -(1/2)(1 -+ i sqrt(3)) cbrt(u) - (1/2)(1 +- i sqrt(3)) cbrt(v) for N = 2, 3,
      with principal complex cube roots (as in TVB), written in real arithmetic.
state_variables:
  x:
    description: Fast variable of the burster.
    equation: -y
    initial_value: 0.5
    domain: {lo: 0.4, hi: 0.6}
    coupling_variable: true
  y:
    description: Second fast variable of the burster.
    equation: x**3 - mu2*x - mu1 - y*(nu + b*x + x**2)
    initial_value: 0.0
    domain: {lo: -0.1, hi: 0.1}
    variable_of_interest: false
  z:
    description: Slow variable moving the fast subsystem along a path on the unfolding sphere.
    equation: -c*(sqrt((x - xs)**2 + y**2) - dstar + modification*0.1*(z - 0.5)**7 + Ks*c_glob)
    initial_value: 0.05
    domain: {lo: 0.0, hi: 0.15}
