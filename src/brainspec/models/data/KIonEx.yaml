name: KIonEx
iri: brainspec:KIonEx
model_type: mean_field
description: >-
  KIonEx, the potassium ion-exchange mean field of Bandyopadhyay, Rabuffo et al.: the exact
  mean field of a population of conductance-based neurons whose membrane potential dynamics is
  approximated by two parabolas (left and right of Vstar, curvatures R_minus and R_plus),
  driven by ion exchange between the neurons, the extracellular space and a bath. State
  variables are a Lorentzian width x (proportional to the firing rate, r = R_minus*x/pi), the
  mean membrane potential V, the potassium gating variable n, the intracellular potassium
  change DKi and the glial/bath buffering Kg. Sodium and potassium concentrations follow
  from DKi and Kg by conservation; the Na/K pump, leak and voltage-gated currents use Nernst
  potentials (26.64*log of concentration ratios, in mV). The fixed biophysical constants of
  TVB's implementation are parameters here (Cnap ... Cl_o0).
references:
  - >-
    Bandyopadhyay A, Rabuffo G, Calabrese C, Gudibanda K, Depannemaecker D, Ivanov A,
    Bernard C, Jirsa VK, Petkoski S (2023) Mean-field approximation of network of biophysical
    neurons driven by conductance-based ion exchange. bioRxiv. doi:10.1101/2021.10.29.466427
  - >-
    Depannemaecker D, Ivanov A, Lillo D, Spek L, Bernard C, Jirsa V (2022) A unified physiological
    framework of transitions between seizures, sustained ictal activity and depolarization
    block at the single neuron level. J Comput Neurosci 50(1):33-49.
    doi:10.1007/s10827-022-00811-1
parameters:
  E: {value: 0.0, unit: mV, domain: {lo: -80.0, hi: 0.0, step: 0.5}, description: "Reversal potential of the synaptic input."}
  K_bath: {value: 5.5, unit: mM, domain: {lo: 3.0, hi: 40.0, step: 0.25}, description: "Potassium concentration in the bath."}
  J: {value: 0.1, domain: {lo: 0.001, hi: 40.0, step: 0.01}, description: "Mean synaptic weight."}
  eta: {value: 0.0, domain: {lo: -10.0, hi: 10.0, step: 0.1}, description: "Mean of the heterogeneous input (noise) distribution."}
  Delta: {value: 1.0, domain: {lo: 0.0, hi: 10.0, step: 0.01}, description: "Half-width at half-maximum of the heterogeneous input distribution."}
  c_minus: {value: -40.0, unit: mV, domain: {lo: -100.0, hi: -10.0, step: 0.5}, description: "x-coordinate (potential) of the vertex of the left parabola."}
  R_minus: {value: 0.5, domain: {lo: 0.0001, hi: 5.0, step: 0.01}, description: "Curvature of the left parabola."}
  c_plus: {value: -20.0, unit: mV, domain: {lo: -80.0, hi: 0.0, step: 0.5}, description: "x-coordinate (potential) of the vertex of the right parabola."}
  R_plus: {value: -0.5, domain: {lo: -5.0, hi: -0.0001, step: 0.01}, description: "Curvature of the right parabola."}
  Vstar: {value: -31.0, unit: mV, domain: {lo: -55.0, hi: -15.0, step: 0.5}, description: "Potential where the two parabolas meet."}
  Cm: {value: 1.0, domain: {lo: 0.5, hi: 1.5, step: 0.1}, description: "Membrane capacitance."}
  tau_n: {value: 4.0, domain: {lo: 2.0, hi: 6.0, step: 0.5}, description: "Time constant of the potassium gating variable."}
  gamma: {value: 0.04, domain: {lo: 0.02, hi: 0.06, step: 0.005}, description: "Conversion factor from current to concentration change."}
  epsilon: {value: 0.001, domain: {lo: 0.0005, hi: 0.0015, step: 0.0001}, description: "Diffusion rate of potassium towards the bath."}
  Cnap: {value: 21.0, unit: mM, description: "Intracellular sodium at half-activation of the Na/K pump (fixed in TVB)."}
  DCnap: {value: 2.0, unit: mM, description: "Width of the sodium dependence of the pump (fixed in TVB)."}
  Ckp: {value: 5.5, unit: mM, description: "Extracellular potassium at half-activation of the pump (fixed in TVB)."}
  DCkp: {value: 1.0, unit: mM, description: "Width of the potassium dependence of the pump (fixed in TVB)."}
  Cmna: {value: -24.0, unit: mV, description: "Half-activation potential of the sodium channels (fixed in TVB)."}
  DCmna: {value: 12.0, unit: mV, description: "Slope of the sodium activation (fixed in TVB)."}
  Chn: {value: 0.4, description: "Half-inactivation value of n for the sodium inactivation (fixed in TVB)."}
  DChn: {value: -8.0, description: "Slope of the sodium inactivation (fixed in TVB)."}
  Cnk: {value: -19.0, unit: mV, description: "Half-activation potential of the potassium channels (fixed in TVB)."}
  DCnk: {value: 18.0, unit: mV, description: "Slope of the potassium activation (fixed in TVB)."}
  g_Cl: {value: 7.5, description: "Chloride leak conductance (fixed in TVB)."}
  g_Na: {value: 40.0, description: "Maximal sodium conductance (fixed in TVB)."}
  g_K: {value: 22.0, description: "Maximal potassium conductance (fixed in TVB)."}
  g_Nal: {value: 0.02, description: "Sodium leak conductance (fixed in TVB)."}
  g_Kl: {value: 0.12, description: "Potassium leak conductance (fixed in TVB)."}
  rho: {value: 250.0, description: "Maximal Na/K pump current (fixed in TVB)."}
  w_i: {value: 2160.0, description: "Intracellular volume (fixed in TVB)."}
  w_o: {value: 720.0, description: "Extracellular volume (fixed in TVB)."}
  Na_i0: {value: 16.0, unit: mM, description: "Resting intracellular sodium concentration (fixed in TVB)."}
  Na_o0: {value: 138.0, unit: mM, description: "Resting extracellular sodium concentration (fixed in TVB)."}
  K_i0: {value: 130.0, unit: mM, description: "Resting intracellular potassium concentration (fixed in TVB)."}
  K_o0: {value: 4.8, unit: mM, description: "Resting extracellular potassium concentration (fixed in TVB)."}
  Cl_i0: {value: 5.0, unit: mM, description: "Intracellular chloride concentration (fixed in TVB)."}
  Cl_o0: {value: 112.0, unit: mM, description: "Extracellular chloride concentration (fixed in TVB)."}
derived_parameters:
  beta: {equation: w_i/w_o, description: "Ratio of intracellular to extracellular volume."}
coupling_inputs:
  c_glob:
    description: Network input (TVB's coupling[0], computed from x); 0 without a network.
functions:
  m_inf:
    arguments: [v]
    equation: 1/(1 + exp((Cmna - v)/DCmna))
    description: Steady-state activation of the sodium channels.
  n_inf:
    arguments: [v]
    equation: 1/(1 + exp((Cnk - v)/DCnk))
    description: Steady-state activation of the potassium channels.
  h_of:
    arguments: [n_]
    equation: 1.1 - 1/(1 + exp(-8*(n_ - 0.4)))
    description: Sodium inactivation as a function of the potassium gating (h = 1.1 - sigmoid(n)).
derived_variables:
  K_i: {equation: K_i0 + DKi, description: "Intracellular potassium concentration (mM)."}
  Na_i: {equation: Na_i0 - DKi, description: "Intracellular sodium concentration (mM); DNa_i = -DKi."}
  Na_o: {equation: Na_o0 + beta*DKi, description: "Extracellular sodium concentration (mM); DNa_o = -beta*DNa_i = beta*DKi."}
  K_o: {equation: K_o0 - beta*DKi + Kg, description: "Extracellular potassium concentration (mM)."}
  I_K: {equation: (g_Kl + g_K*n)*(V - 26.64*log(K_o/K_i)), description: "Potassium current."}
  I_Na: {equation: (g_Nal + g_Na*m_inf(V)*h_of(n))*(V - 26.64*log(Na_o/Na_i)), description: "Sodium current."}
  I_Cl: {equation: g_Cl*(V + 26.64*log(Cl_o0/Cl_i0)), description: "Chloride current."}
  I_pump: {equation: rho*(1/(1 + exp((Cnap - Na_i)/DCnap)))*(1/(1 + exp((Ckp - K_o)/DCkp))), description: "Na/K pump current."}
  r: {equation: R_minus*x/pi, description: "Population firing rate."}
  Vdot: {equation: -(I_Na + I_K + I_Cl + I_pump)/Cm, description: "Rate of change of the potential from the ionic currents."}
state_variables:
  x:
    description: Width of the Lorentzian distribution of membrane potentials (proportional to the firing rate).
    equation: >-
      where(V <= Vstar, Delta + 2*R_minus*(V - c_minus)*x - J*r*x,
      Delta + 2*R_plus*(V - c_plus)*x - J*r*x)
    initial_value: 0.1
    domain: {lo: 0.0, hi: 1.0}
    boundaries: {lo: 0.0, hi: .inf}
    coupling_variable: true
  V:
    description: Mean membrane potential.
    unit: mV
    equation: >-
      where(V <= Vstar, Vdot - R_minus*x**2 + eta + R_minus/pi*c_glob*(E - V),
      Vdot - R_plus*x**2 + eta + R_minus/pi*c_glob*(E - V))
    initial_value: -70.0
    domain: {lo: -90.0, hi: 10.0}
    boundaries: {lo: -500.0, hi: .inf}
  n:
    description: Potassium gating variable.
    equation: (n_inf(V) - n)/tau_n
    initial_value: 0.05
    domain: {lo: 0.0, hi: 1.0}
    boundaries: {lo: 0.0, hi: .inf}
  DKi:
    description: Change of the intracellular potassium concentration.
    unit: mM
    equation: -(gamma/w_i)*(I_K - 2*I_pump)
    initial_value: -5.0
    domain: {lo: -10.0, hi: 0.0}
    boundaries: {lo: -100.0, hi: .inf}
  Kg:
    description: Potassium buffered by the glia and bath.
    unit: mM
    equation: epsilon*(K_bath - K_o)
    initial_value: -10.0
    domain: {lo: -20.0, hi: -5.0}
    boundaries: {lo: -100.0, hi: .inf}
