name: ZerlautAdaptationFirstOrder
iri: brainspec:ZerlautAdaptationFirstOrder
model_type: mean_field
description: >-
  First-order mean field of a network of adaptive exponential integrate-and-fire neurons with
  conductance-based synapses (Zerlaut et al. 2018, with adaptation as in di Volo et al. 2019):
  the excitatory and inhibitory rates E and I (kHz) relax with the time scale T to the
  populations' transfer functions, semi-analytical fits of the spiking neurons' rates as
  functions of the mean, standard deviation and autocorrelation time of their membrane
  potential fluctuations (a phenomenological threshold polynomial P_e, P_i inside a
  complementary error function); W_e, W_i are the mean adaptation currents and ou_drift the
  drift of an Ornstein-Uhlenbeck noise on the external input. As in TVB, a negative
  external excitatory input is clipped to 0.
references:
  - >-
    Zerlaut Y, Chemla S, Chavane F, Destexhe A (2018) Modeling mesoscopic cortical dynamics
    using a mean-field model of conductance-based networks of adaptive exponential
    integrate-and-fire neurons. J Comput Neurosci 44(1):45-61. doi:10.1007/s10827-017-0668-2
  - >-
    di Volo M, Romagnoni A, Capone C, Destexhe A (2019) Biologically realistic mean-field models
    of conductance-based networks of spiking neurons with adaptation. Neural Comput
    31(4):653-680. doi:10.1162/neco_a_01173
  - >-
    El Boustani S, Destexhe A (2009) A master equation formalism for macroscopic modeling of
    asynchronous irregular activity states. Neural Comput 21(1):46-100.
    doi:10.1162/neco.2008.02-08-710
parameters:
  g_L: {value: 10.0, unit: nS, domain: {lo: 0.1, hi: 100.0, step: 0.1}, description: "Leak conductance."}
  E_L_e: {value: -65.0, unit: mV, domain: {lo: -90.0, hi: -60.0, step: 0.1}, description: "Leak reversal potential of the excitatory neurons."}
  E_L_i: {value: -65.0, unit: mV, domain: {lo: -90.0, hi: -60.0, step: 0.1}, description: "Leak reversal potential of the inhibitory neurons."}
  C_m: {value: 200.0, unit: pF, domain: {lo: 10.0, hi: 500.0, step: 10.0}, description: "Membrane capacitance."}
  b_e: {value: 60.0, unit: pA, domain: {lo: 0.0, hi: 150.0, step: 1.0}, description: "Spike-triggered adaptation increment of the excitatory neurons."}
  a_e: {value: 4.0, unit: nS, domain: {lo: 0.0, hi: 20.0, step: 0.1}, description: "Subthreshold adaptation conductance of the excitatory neurons."}
  b_i: {value: 0.0, unit: pA, domain: {lo: 0.0, hi: 100.0, step: 0.1}, description: "Spike-triggered adaptation increment of the inhibitory neurons."}
  a_i: {value: 0.0, unit: nS, domain: {lo: 0.0, hi: 20.0, step: 0.1}, description: "Subthreshold adaptation conductance of the inhibitory neurons."}
  tau_w_e: {value: 500.0, unit: ms, domain: {lo: 1.0, hi: 1000.0, step: 1.0}, description: "Adaptation time constant of the excitatory neurons."}
  tau_w_i: {value: 1.0, unit: ms, domain: {lo: 1.0, hi: 1000.0, step: 1.0}, description: "Adaptation time constant of the inhibitory neurons."}
  E_e: {value: 0.0, unit: mV, domain: {lo: -20.0, hi: 20.0, step: 0.01}, description: "Excitatory reversal potential."}
  E_i: {value: -80.0, unit: mV, domain: {lo: -100.0, hi: -60.0, step: 1.0}, description: "Inhibitory reversal potential."}
  Q_e: {value: 1.5, unit: nS, domain: {lo: 0.0, hi: 5.0, step: 0.1}, description: "Excitatory quantal conductance."}
  Q_i: {value: 5.0, unit: nS, domain: {lo: 0.0, hi: 10.0, step: 0.1}, description: "Inhibitory quantal conductance."}
  tau_e: {value: 5.0, unit: ms, domain: {lo: 1.0, hi: 10.0, step: 1.0}, description: "Excitatory synaptic decay time."}
  tau_i: {value: 5.0, unit: ms, domain: {lo: 0.5, hi: 10.0, step: 0.01}, description: "Inhibitory synaptic decay time."}
  N_tot: {value: 10000.0, domain: {lo: 1000.0, hi: 50000.0, step: 1000.0}, description: "Number of cells."}
  p_connect_e: {value: 0.05, domain: {lo: 0.001, hi: 0.2, step: 0.001}, description: "Connection probability from excitatory neurons."}
  p_connect_i: {value: 0.05, domain: {lo: 0.001, hi: 0.2, step: 0.001}, description: "Connection probability from inhibitory neurons."}
  g: {value: 0.2, domain: {lo: 0.01, hi: 0.4, step: 0.01}, description: "Fraction of inhibitory cells."}
  K_ext_e: {value: 400.0, domain: {lo: 0.0, hi: 10000.0, step: 1.0}, description: "Number of excitatory connections from the external population."}
  K_ext_i: {value: 0.0, domain: {lo: 0.0, hi: 10000.0, step: 1.0}, description: "Number of inhibitory connections from the external population."}
  T: {value: 20.0, unit: ms, domain: {lo: 1.0, hi: 20.0, step: 0.1}, description: "Time scale of the description of the network activity (Markov time bin)."}
  external_input_ex_ex: {value: 0.0, domain: {lo: 0.0, hi: 0.1, step: 0.001}, description: "External excitatory drive to the excitatory population (kHz)."}
  external_input_ex_in: {value: 0.0, domain: {lo: 0.0, hi: 0.1, step: 0.001}, description: "External inhibitory drive to the excitatory population (kHz)."}
  external_input_in_ex: {value: 0.0, domain: {lo: 0.0, hi: 0.1, step: 0.001}, description: "External excitatory drive to the inhibitory population (kHz)."}
  external_input_in_in: {value: 0.0, domain: {lo: 0.0, hi: 0.1, step: 0.001}, description: "External inhibitory drive to the inhibitory population (kHz)."}
  tau_OU: {value: 5.0, unit: ms, domain: {lo: 0.1, hi: 10.0, step: 0.01}, description: "Time constant of the Ornstein-Uhlenbeck noise drift."}
  weight_noise: {value: 10.5, domain: {lo: 0.0, hi: 50.0, step: 1.0}, description: "Weight of the noise drift in the excitatory external input."}
  P_e0: {value: -0.04983106, description: "Coefficient 0 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e1: {value: 0.005063550882777035, description: "Coefficient 1 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e2: {value: -0.023470121807314552, description: "Coefficient 2 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e3: {value: 0.0022951513725067503, description: "Coefficient 3 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e4: {value: -0.0004105302652029825, description: "Coefficient 4 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e5: {value: 0.010547051343547399, description: "Coefficient 5 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e6: {value: -0.03659252821136933, description: "Coefficient 6 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e7: {value: 0.007437487505797858, description: "Coefficient 7 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e8: {value: 0.001265064721846073, description: "Coefficient 8 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_e9: {value: -0.04072161294490446, description: "Coefficient 9 of the polynomial of the phenomenological threshold of the excitatory neurons (V)."}
  P_i0: {value: -0.05149122024209484, description: "Coefficient 0 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i1: {value: 0.004003689190271077, description: "Coefficient 1 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i2: {value: -0.008352013668528155, description: "Coefficient 2 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i3: {value: 0.0002414237992765705, description: "Coefficient 3 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i4: {value: -0.0005070645080016026, description: "Coefficient 4 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i5: {value: 0.0014345394104282397, description: "Coefficient 5 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i6: {value: -0.014686689498949967, description: "Coefficient 6 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i7: {value: 0.004502706285435741, description: "Coefficient 7 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i8: {value: 0.0028472190352532454, description: "Coefficient 8 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
  P_i9: {value: -0.015357804594594548, description: "Coefficient 9 of the polynomial of the phenomenological threshold of the inhibitory neurons (V)."}
functions:
  fe_tot:
    arguments: [Fe, Fe_ext]
    equation: (Fe + 1e-06)*(1 - g)*p_connect_e*N_tot + Fe_ext*K_ext_e
    description: Total excitatory input rate to a neuron (kHz times the number of synapses).
  fi_tot:
    arguments: [Fi, Fi_ext]
    equation: (Fi + 1e-06)*g*p_connect_i*N_tot + Fi_ext*K_ext_i
    description: Total inhibitory input rate to a neuron.
  muG:
    arguments: [fe, fi]
    equation: g_L + Q_e*tau_e*fe + Q_i*tau_i*fi
    description: Mean total conductance.
  muV:
    arguments: [fe, fi, W, EL]
    equation: (Q_e*tau_e*fe*E_e + Q_i*tau_i*fi*E_i + g_L*EL - W)/muG(fe, fi)
    description: Mean membrane potential.
  Ue:
    arguments: [fe, fi, W, EL]
    equation: Q_e/muG(fe, fi)*(E_e - muV(fe, fi, W, EL))
    description: Amplitude of the excitatory postsynaptic potential.
  Ui:
    arguments: [fe, fi, W, EL]
    equation: Q_i/muG(fe, fi)*(E_i - muV(fe, fi, W, EL))
    description: Amplitude of the inhibitory postsynaptic potential.
  sV:
    arguments: [fe, fi, W, EL]
    equation: >-
      sqrt(fe*(Ue(fe, fi, W, EL)*tau_e)**2/(2*(tau_e + C_m/muG(fe, fi)))
      + fi*(Ui(fe, fi, W, EL)*tau_i)**2/(2*(tau_i + C_m/muG(fe, fi))))
    description: Standard deviation of the membrane potential fluctuations.
  TV:
    arguments: [fe, fi, W, EL]
    equation: >-
      (fe*(Ue(fe, fi, W, EL)*tau_e)**2 + fi*(Ui(fe, fi, W, EL)*tau_i)**2)
      /(fe*(Ue(fe, fi, W, EL)*tau_e)**2/(tau_e + C_m/muG(fe, fi))
      + fi*(Ui(fe, fi, W, EL)*tau_i)**2/(tau_i + C_m/muG(fe, fi)))
    description: Autocorrelation time of the membrane potential fluctuations.
  threshold:
    arguments: [mV, sv, TvN, p0, p1, p2, p3, p4, p5, p6, p7, p8, p9]
    equation: >-
      p0 + p1*(mV + 60)/10 + p2*(sv - 4)/6 + p3*(TvN - 0.5) + p4*((mV + 60)/10)**2
      + p5*((sv - 4)/6)**2 + p6*(TvN - 0.5)**2 + p7*(mV + 60)/10*(sv - 4)/6
      + p8*(mV + 60)/10*(TvN - 0.5) + p9*(sv - 4)/6*(TvN - 0.5)
    description: >-
      Phenomenological threshold (V) as a second-order polynomial of the normalised mean
      potential, fluctuation amplitude and autocorrelation time (Zerlaut et al. 2018).
  TF_e:
    arguments: [fe, fi, W]
    equation: >-
      erfc((1000*threshold(muV(fe, fi, W, E_L_e), sV(fe, fi, W, E_L_e), TV(fe, fi, W, E_L_e)*g_L/C_m,
      P_e0, P_e1, P_e2, P_e3, P_e4, P_e5, P_e6, P_e7, P_e8, P_e9) - muV(fe, fi, W, E_L_e))
      /(sqrt(2)*sV(fe, fi, W, E_L_e)))/(2*TV(fe, fi, W, E_L_e))
    description: Transfer function of the excitatory population (kHz) for total input rates fe, fi.
  TF_i:
    arguments: [fe, fi, W]
    equation: >-
      erfc((1000*threshold(muV(fe, fi, W, E_L_i), sV(fe, fi, W, E_L_i), TV(fe, fi, W, E_L_i)*g_L/C_m,
      P_i0, P_i1, P_i2, P_i3, P_i4, P_i5, P_i6, P_i7, P_i8, P_i9) - muV(fe, fi, W, E_L_i))
      /(sqrt(2)*sV(fe, fi, W, E_L_i)))/(2*TV(fe, fi, W, E_L_i))
    description: Transfer function of the inhibitory population (kHz).
coupling_inputs:
  c_glob:
    description: Excitatory rate input from the network (TVB's coupling[0], computed from E, in kHz); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*E (local_coupling*I) to the external excitatory (inhibitory) input.
derived_variables:
  Fe_ext:
    equation: where((c_glob + local_coupling*E + weight_noise*ou_drift)*K_ext_e < 0, 0, c_glob + local_coupling*E + weight_noise*ou_drift)
    description: External excitatory input rate (network, local and noise), clipped at 0.
  Fi_ext:
    equation: local_coupling*I
    description: External inhibitory input rate.
  fe_e: {equation: 'fe_tot(E, Fe_ext + external_input_ex_ex)', description: "Total excitatory input to the excitatory neurons."}
  fi_e: {equation: 'fi_tot(I, Fi_ext + external_input_ex_in)', description: "Total inhibitory input to the excitatory neurons."}
  fe_i: {equation: 'fe_tot(E, Fe_ext + external_input_in_ex)', description: "Total excitatory input to the inhibitory neurons."}
  fi_i: {equation: 'fi_tot(I, Fi_ext + external_input_in_in)', description: "Total inhibitory input to the inhibitory neurons."}
state_variables:
  E:
    description: Mean firing rate of the excitatory population (kHz).
    equation: (TF_e(fe_e, fi_e, W_e) - E)/T
    initial_value: 0.01
    domain: {lo: 0.001, hi: 0.25}
    boundaries: {lo: 0.0, hi: .inf}
    coupling_variable: true
  I:
    description: Mean firing rate of the inhibitory population (kHz).
    equation: (TF_i(fe_i, fi_i, W_i) - I)/T
    initial_value: 0.02
    domain: {lo: 0.001, hi: 0.25}
    boundaries: {lo: 0.0, hi: .inf}
    variable_of_interest: false
  W_e:
    description: Mean adaptation current of the excitatory population (pA).
    equation: -W_e/tau_w_e + b_e*E + a_e*(muV(fe_e, fi_e, W_e, E_L_e) - E_L_e)/tau_w_e
    initial_value: 50.0
    domain: {lo: 0.0, hi: 200.0}
    variable_of_interest: false
  W_i:
    description: Mean adaptation current of the inhibitory population (pA).
    equation: -W_i/tau_w_i + b_i*I + a_i*(muV(fe_i, fi_i, W_i, E_L_i) - E_L_i)/tau_w_i
    initial_value: 0.0
    domain: {lo: 0.0, hi: 0.0}
    variable_of_interest: false
  ou_drift:
    description: Drift of the Ornstein-Uhlenbeck noise on the external input (noise is added to it by the integrator).
    equation: -ou_drift/tau_OU
    initial_value: 0.0
    domain: {lo: 0.0, hi: 0.0}
    variable_of_interest: false
