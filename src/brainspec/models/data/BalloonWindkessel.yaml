name: BalloonWindkessel
iri: brainspec:BalloonWindkessel
model_type: phenomenological
description: >-
  Balloon-Windkessel model of the haemodynamic response (Friston et al. 2000, after Buxton et
  al. 1998): neuronal activity u induces a vasodilatory signal s that increases the blood
  inflow f; the venous volume v (the balloon) and deoxyhaemoglobin content q follow with the
  transit time tau, the outflow being v**(1/alpha) (Grubb's exponent) and the oxygen
  extraction E(f) = 1 - (1 - E0)**(1/f). The BOLD signal is a nonlinear function of v and q.
  Time is in seconds (kappa, gamma per s). Under constant input u the model settles to
  s = 0, f = 1 + u/gamma, v = f**alpha, q = v*E(f)/E0. Neural input enters through u
  (a parameter) or the coupling input c_glob.
references:
  - >-
    Friston KJ, Mechelli A, Turner R, Price CJ (2000) Nonlinear responses in fMRI: the Balloon
    model, Volterra kernels, and other hemodynamics. NeuroImage 12(4):466-477.
    doi:10.1006/nimg.2000.0630
  - >-
    Buxton RB, Wong EC, Frank LR (1998) Dynamics of blood flow and oxygenation changes during
    brain activation: the balloon model. Magn Reson Med 39(6):855-864.
    doi:10.1002/mrm.1910390602
parameters:
  kappa: {value: 0.65, unit: per_s, description: "Rate of signal decay."}
  gamma: {value: 0.41, unit: per_s, description: "Rate of flow-dependent elimination."}
  tau: {value: 0.98, unit: s, description: "Haemodynamic transit time."}
  alpha: {value: 0.32, description: "Grubb's exponent (stiffness of the balloon)."}
  E0: {value: 0.34, description: "Resting oxygen extraction fraction."}
  V0: {value: 0.02, description: "Resting venous blood volume fraction."}
  u: {value: 0.0, domain: {lo: 0.0, hi: 2.0}, description: "Constant neuronal activity driving the response."}
derived_parameters:
  k1: {equation: 7*E0, description: "BOLD coefficient of the intravascular signal."}
  k2: {equation: "2.0", description: "BOLD coefficient of the intra/extravascular ratio."}
  k3: {equation: 2*E0 - 0.2, description: "BOLD coefficient of the extravascular signal."}
coupling_inputs:
  c_glob:
    description: Neuronal activity from a network, added to u; 0 without a network.
derived_variables:
  BOLD:
    equation: V0*(k1*(1 - q) + k2*(1 - q/v) + k3*(1 - v))
    description: BOLD signal change.
    record: true
state_variables:
  s: {equation: u + c_glob - kappa*s - gamma*(f - 1), initial_value: 0.0, domain: {lo: -1.0, hi: 1.0}, description: "Vasodilatory signal."}
  f: {equation: s, initial_value: 1.0, domain: {lo: 0.5, hi: 2.0}, description: "Normalised blood inflow."}
  v: {equation: (f - v**(1/alpha))/tau, initial_value: 1.0, domain: {lo: 0.5, hi: 2.0}, description: "Normalised venous volume."}
  q: {equation: (f*(1 - (1 - E0)**(1/f))/E0 - v**(1/alpha)*q/v)/tau, initial_value: 1.0, domain: {lo: 0.5, hi: 2.0}, description: "Normalised deoxyhaemoglobin content."}
