name: EpileptorCodim3SlowMod
iri: brainspec:EpileptorCodim3SlowMod
model_type: phenomenological
description: >-
  EpileptorCodim3 with ultra-slow modulation of the path (Saggio et al. 2017): the start and
  end points of the arc travelled by the slow variable z on the unfolding sphere of the
  degenerate Takens-Bogdanov singularity move themselves, on great circles, with the
  ultra-slow variables uA (start point, from A_in to A_end) and uB (end point, from B_in to
  B_end) growing at the constant rates cA and cB. The burster therefore changes class slowly,
  as seen in recordings of status epilepticus. G, H and L, M are the orthonormal directions of
  the two ultra-slow great circles; E, F those of the current arc (computed with |A| = R and
  (A x B) x A = |A|**2 (B - (B.E) E), exact identities for these great circles).
references:
  - >-
    Saggio ML, Spiegler A, Bernard C, Jirsa VK (2017) Fast-slow bursters in the unfolding of
    a high codimension singularity and the ultra-slow transitions of classes. J Math Neurosci
    7:7. doi:10.1186/s13408-017-0050-8
parameters:
  mu1_Ain:
    value: 0.05494
    domain: {lo: -1.0, hi: 1.0}
    description: mu1 of the initial start point (bursting onset, at uA = 0).
  mu2_Ain:
    value: 0.2731
    domain: {lo: -1.0, hi: 1.0}
    description: mu2 of the initial start point.
  nu_Ain:
    value: 0.287
    domain: {lo: -1.0, hi: 1.0}
    description: nu of the initial start point.
  mu1_Bin:
    value: -0.0461
    domain: {lo: -1.0, hi: 1.0}
    description: mu1 of the initial end point (bursting offset, at uB = 0).
  mu2_Bin:
    value: 0.243
    domain: {lo: -1.0, hi: 1.0}
    description: mu2 of the initial end point.
  nu_Bin:
    value: 0.3144
    domain: {lo: -1.0, hi: 1.0}
    description: nu of the initial end point.
  mu1_Aend:
    value: 0.06485
    domain: {lo: -1.0, hi: 1.0}
    description: mu1 of the point towards which the start point moves.
  mu2_Aend:
    value: 0.07337
    domain: {lo: -1.0, hi: 1.0}
    description: mu2 of the point towards which the start point moves.
  nu_Aend:
    value: -0.3878
    domain: {lo: -1.0, hi: 1.0}
    description: nu of the point towards which the start point moves.
  mu1_Bend:
    value: 0.03676
    domain: {lo: -1.0, hi: 1.0}
    description: mu1 of the point towards which the end point moves.
  mu2_Bend:
    value: -0.02792
    domain: {lo: -1.0, hi: 1.0}
    description: mu2 of the point towards which the end point moves.
  nu_Bend:
    value: -0.3973
    domain: {lo: -1.0, hi: 1.0}
    description: nu of the point towards which the end point moves.
  b:
    value: 1.0
    description: Unfolding type of the degenerate Takens-Bogdanov bifurcation (1 = focus type).
  R:
    value: 0.4
    domain: {lo: 0.0, hi: 2.5}
    description: Radius of the sphere in the unfolding.
  c:
    value: 0.002
    domain: {lo: 0.0, hi: 0.01}
    description: Speed of the slow variable.
  cA:
    value: 0.0001
    domain: {lo: 0.0, hi: 0.001}
    description: Speed of the ultra-slow transition of the start point.
  cB:
    value: 0.00012
    domain: {lo: 0.0, hi: 0.001}
    description: Speed of the ultra-slow transition of the end point.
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
  G_norm:
    equation: sqrt(mu2_Ain**2 + mu1_Ain**2 + nu_Ain**2)
    description: Length of the point Ain = (mu2, -mu1, nu).
  G_0: {equation: 'mu2_Ain/G_norm', description: "Unit vector towards Ain, component (0)."}
  G_1: {equation: '-mu1_Ain/G_norm', description: "Unit vector towards Ain, component (1)."}
  G_2: {equation: 'nu_Ain/G_norm', description: "Unit vector towards Ain, component (2)."}
  Hc_0: {equation: '(-mu1_Ain)*(nu_Aend) - (nu_Ain)*(-mu1_Aend)', description: "Ain x Aend, component (0)."}
  Hc_1: {equation: '(nu_Ain)*(mu2_Aend) - (mu2_Ain)*(nu_Aend)', description: "Ain x Aend, component (1)."}
  Hc_2: {equation: '(mu2_Ain)*(-mu1_Aend) - (-mu1_Ain)*(mu2_Aend)', description: "Ain x Aend, component (2)."}
  Hu_0: {equation: '(Hc_1)*(nu_Ain) - (Hc_2)*(-mu1_Ain)', description: "(Ain x Aend) x Ain, component (0)."}
  Hu_1: {equation: '(Hc_2)*(mu2_Ain) - (Hc_0)*(nu_Ain)', description: "(Ain x Aend) x Ain, component (1)."}
  Hu_2: {equation: '(Hc_0)*(-mu1_Ain) - (Hc_1)*(mu2_Ain)', description: "(Ain x Aend) x Ain, component (2)."}
  H_norm: {equation: 'sqrt(Hu_0**2 + Hu_1**2 + Hu_2**2)', description: "Length of (Ain x Aend) x Ain."}
  H_0: {equation: 'Hu_0/H_norm', description: "Unit vector along the ultra-slow great circle of Ain, component (0)."}
  H_1: {equation: 'Hu_1/H_norm', description: "Unit vector along the ultra-slow great circle of Ain, component (1)."}
  H_2: {equation: 'Hu_2/H_norm', description: "Unit vector along the ultra-slow great circle of Ain, component (2)."}
  L_norm:
    equation: sqrt(mu2_Bin**2 + mu1_Bin**2 + nu_Bin**2)
    description: Length of the point Bin = (mu2, -mu1, nu).
  L_0: {equation: 'mu2_Bin/L_norm', description: "Unit vector towards Bin, component (0)."}
  L_1: {equation: '-mu1_Bin/L_norm', description: "Unit vector towards Bin, component (1)."}
  L_2: {equation: 'nu_Bin/L_norm', description: "Unit vector towards Bin, component (2)."}
  Mc_0: {equation: '(-mu1_Bin)*(nu_Bend) - (nu_Bin)*(-mu1_Bend)', description: "Bin x Bend, component (0)."}
  Mc_1: {equation: '(nu_Bin)*(mu2_Bend) - (mu2_Bin)*(nu_Bend)', description: "Bin x Bend, component (1)."}
  Mc_2: {equation: '(mu2_Bin)*(-mu1_Bend) - (-mu1_Bin)*(mu2_Bend)', description: "Bin x Bend, component (2)."}
  Mu_0: {equation: '(Mc_1)*(nu_Bin) - (Mc_2)*(-mu1_Bin)', description: "(Bin x Bend) x Bin, component (0)."}
  Mu_1: {equation: '(Mc_2)*(mu2_Bin) - (Mc_0)*(nu_Bin)', description: "(Bin x Bend) x Bin, component (1)."}
  Mu_2: {equation: '(Mc_0)*(-mu1_Bin) - (Mc_1)*(mu2_Bin)', description: "(Bin x Bend) x Bin, component (2)."}
  M_norm: {equation: 'sqrt(Mu_0**2 + Mu_1**2 + Mu_2**2)', description: "Length of (Bin x Bend) x Bin."}
  M_0: {equation: 'Mu_0/M_norm', description: "Unit vector along the ultra-slow great circle of Bin, component (0)."}
  M_1: {equation: 'Mu_1/M_norm', description: "Unit vector along the ultra-slow great circle of Bin, component (1)."}
  M_2: {equation: 'Mu_2/M_norm', description: "Unit vector along the ultra-slow great circle of Bin, component (2)."}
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
  E_0: {equation: 'G_0*cos(uA) + H_0*sin(uA)', description: "Unit vector towards the current start point A = R*E, component 0."}
  E_1: {equation: 'G_1*cos(uA) + H_1*sin(uA)', description: "Unit vector towards the current start point, component 1."}
  E_2: {equation: 'G_2*cos(uA) + H_2*sin(uA)', description: "Unit vector towards the current start point, component 2."}
  bE:
    equation: (L_0*cos(uB) + M_0*sin(uB))*E_0 + (L_1*cos(uB) + M_1*sin(uB))*E_1 + (L_2*cos(uB) + M_2*sin(uB))*E_2
    description: Projection of the current end point B (divided by R) on E.
  w_0: {equation: 'L_0*cos(uB) + M_0*sin(uB) - bE*E_0', description: "Component 0 of B/R - (B/R . E) E, proportional to (A x B) x A."}
  w_1: {equation: 'L_1*cos(uB) + M_1*sin(uB) - bE*E_1', description: "Component 1 of B/R - (B/R . E) E."}
  w_2: {equation: 'L_2*cos(uB) + M_2*sin(uB) - bE*E_2', description: "Component 2 of B/R - (B/R . E) E."}
  w_len: {equation: 'sqrt(w_0**2 + w_1**2 + w_2**2)', description: "Length of w."}
  F_0: {equation: 'w_0/w_len', description: "Unit vector along the current arc, (A x B) x A normalised, component 0."}
  F_1: {equation: 'w_1/w_len', description: "Unit vector along the current arc, component 1."}
  F_2: {equation: 'w_2/w_len', description: "Unit vector along the current arc, component 2."}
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
    domain: {lo: 0.0, hi: 0.1}
  uA:
    description: Ultra-slow variable moving the start point of the path.
    equation: cA
    initial_value: 0.0
    domain: {lo: 0.0, hi: 0.0}
    variable_of_interest: false
  uB:
    description: Ultra-slow variable moving the end point of the path.
    equation: cB
    initial_value: 0.0
    domain: {lo: 0.0, hi: 0.0}
    variable_of_interest: false
