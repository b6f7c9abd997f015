name: WilsonCowan
iri: brainspec:WilsonCowan
model_type: neural_mass
description: >-
  Wilson-Cowan model of interacting excitatory (E) and inhibitory (I) populations: each
  variable is the fraction of cells of a population firing per unit time, driven by a sigmoid
  response function of its total input, with refractoriness r and maximum k. With
  shift_sigmoid = 1 (TVB's default) the sigmoids are shifted so that S(0) = 0 and E = I = 0 is
  a resting state without input. Network input reaches the excitatory population.
references:
  - >-
    Wilson HR, Cowan JD (1972) Excitatory and inhibitory interactions in localized
    populations of model neurons. Biophys J 12(1):1-24. doi:10.1016/S0006-3495(72)86068-5
  - >-
    Wilson HR, Cowan JD (1973) A mathematical theory of the functional dynamics of cortical and
    thalamic nervous tissue. Kybernetik 13(2):55-80. doi:10.1007/BF00288786
parameters:
  c_ee: {value: 12.0, domain: {lo: 11.0, hi: 16.0, step: 0.01}, description: "Excitatory to excitatory coupling coefficient."}
  c_ie: {value: 13.0, domain: {lo: 2.0, hi: 22.0, step: 0.01}, description: "Excitatory to inhibitory coupling coefficient."}
  c_ei: {value: 4.0, domain: {lo: 2.0, hi: 15.0, step: 0.01}, description: "Inhibitory to excitatory coupling coefficient."}
  c_ii: {value: 11.0, domain: {lo: 2.0, hi: 15.0, step: 0.01}, description: "Inhibitory to inhibitory coupling coefficient."}
  tau_e: {value: 10.0, unit: ms, domain: {lo: 0.0, hi: 150.0, step: 0.01}, description: "Membrane time constant of the excitatory population."}
  tau_i: {value: 10.0, unit: ms, domain: {lo: 0.0, hi: 150.0, step: 0.01}, description: "Membrane time constant of the inhibitory population."}
  a_e: {value: 1.2, domain: {lo: 0.0, hi: 1.4, step: 0.01}, description: "Slope of the excitatory response function."}
  b_e: {value: 2.8, domain: {lo: 1.4, hi: 6.0, step: 0.01}, description: "Position of the maximum slope of the excitatory response function."}
  c_e: {value: 1.0, domain: {lo: 1.0, hi: 20.0, step: 1.0}, description: "Amplitude of the excitatory response function."}
  theta_e: {value: 0.0, domain: {lo: 0.0, hi: 60.0, step: 0.01}, description: "Excitatory threshold."}
  a_i: {value: 1.0, domain: {lo: 0.0, hi: 2.0, step: 0.01}, description: "Slope of the inhibitory response function."}
  b_i: {value: 4.0, domain: {lo: 2.0, hi: 6.0, step: 0.01}, description: "Position of the maximum slope of the inhibitory response function."}
  theta_i: {value: 0.0, domain: {lo: 0.0, hi: 60.0, step: 0.01}, description: "Inhibitory threshold."}
  c_i: {value: 1.0, domain: {lo: 1.0, hi: 20.0, step: 1.0}, description: "Amplitude of the inhibitory response function."}
  r_e: {value: 1.0, domain: {lo: 0.5, hi: 2.0, step: 0.01}, description: "Excitatory refractory period."}
  r_i: {value: 1.0, domain: {lo: 0.5, hi: 2.0, step: 0.01}, description: "Inhibitory refractory period."}
  k_e: {value: 1.0, domain: {lo: 0.5, hi: 2.0, step: 0.01}, description: "Maximum value of the excitatory response function."}
  k_i: {value: 1.0, domain: {lo: 0.0, hi: 2.0, step: 0.01}, description: "Maximum value of the inhibitory response function."}
  P: {value: 0.0, domain: {lo: 0.0, hi: 20.0, step: 0.01}, description: "External stimulus to the excitatory population (constant; entry point of coupling)."}
  Q: {value: 0.0, domain: {lo: 0.0, hi: 20.0, step: 0.01}, description: "External stimulus to the inhibitory population (constant; entry point of coupling)."}
  alpha_e: {value: 1.0, domain: {lo: 0.0, hi: 20.0, step: 0.01}, description: "Scaling of the total input to the excitatory population."}
  alpha_i: {value: 1.0, domain: {lo: 0.0, hi: 20.0, step: 0.01}, description: "Scaling of the total input to the inhibitory population."}
  shift_sigmoid: {value: 1.0, domain: {lo: 0.0, hi: 1.0, step: 1.0}, description: "1 (default) shifts the sigmoids down so that S(0) = 0; 0 uses the plain logistic curves."}
coupling_inputs:
  c_glob:
    description: Network input to the excitatory population (TVB's coupling[0], computed from E); 0 without a network.
  local_coupling:
    description: Local coupling strength, adding local_coupling*(E + I) to the inputs of both populations.
derived_variables:
  x_e:
    equation: alpha_e*(c_ee*E - c_ei*I + P - theta_e + c_glob + local_coupling*E + local_coupling*I)
    description: Total input to the excitatory population.
  x_i:
    equation: alpha_i*(c_ie*E - c_ii*I + Q - theta_i + local_coupling*E + local_coupling*I)
    description: Total input to the inhibitory population.
  s_e:
    equation: >-
      where(shift_sigmoid > 0, c_e*(1/(1 + exp(-a_e*(x_e - b_e))) - 1/(1 + exp(a_e*b_e))),
      c_e/(1 + exp(-a_e*(x_e - b_e))))
    description: Response function of the excitatory population.
  s_i:
    equation: >-
      where(shift_sigmoid > 0, c_i*(1/(1 + exp(-a_i*(x_i - b_i))) - 1/(1 + exp(a_i*b_i))),
      c_i/(1 + exp(-a_i*(x_i - b_i))))
    description: Response function of the inhibitory population.
state_variables:
  E:
    description: Proportion of excitatory cells firing per unit time.
    equation: (-E + (k_e - r_e*E)*s_e)/tau_e
    initial_value: 0.1
    domain: {lo: 0.0, hi: 1.0}
    coupling_variable: true
  I:
    description: Proportion of inhibitory cells firing per unit time.
    equation: (-I + (k_i - r_i*I)*s_i)/tau_i
    initial_value: 0.05
    domain: {lo: 0.0, hi: 1.0}
    coupling_variable: true
    variable_of_interest: false
