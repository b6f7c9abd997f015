name: Chua
iri: brainspec:Chua
model_type: generic
description: >-
  Chua's circuit in dimensionless form: two capacitor voltages x, y and an inductor current z,
  with the piecewise-linear Chua diode f(x) = m1*x + (m0 - m1)*(|x + 1| - |x - 1|)/2 (slopes m0
  inside and m1 outside |x| < 1). With alpha = 15.6, beta = 28, m0 = -8/7, m1 = -5/7 it shows
  the double-scroll chaotic attractor.
references:
  - >-
    Matsumoto T (1984) A chaotic attractor from Chua's circuit. IEEE Trans Circuits Syst
    31(12):1055-1058. doi:10.1109/TCS.1984.1085459
  - >-
    Chua LO, Komuro M, Matsumoto T (1986) The double scroll family. IEEE Trans Circuits Syst
    33(11):1072-1118. doi:10.1109/TCS.1986.1085869
parameters:
  alpha: {value: 15.6, domain: {lo: 0.0, hi: 20.0}, description: "Ratio of the capacitances (scaled)."}
  beta: {value: 28.0, domain: {lo: 0.0, hi: 40.0}, description: "Scaled inverse inductance."}
  m0: {value: -1.1428571428571428, domain: {lo: -2.0, hi: 0.0}, description: "Slope of the Chua diode for |x| < 1 (-8/7)."}
  m1: {value: -0.7142857142857143, domain: {lo: -2.0, hi: 0.0}, description: "Slope of the Chua diode for |x| > 1 (-5/7)."}
functions:
  f:
    arguments: [u]
    equation: m1*u + 0.5*(m0 - m1)*(abs(u + 1) - abs(u - 1))
    description: Piecewise-linear characteristic of the Chua diode.
state_variables:
  x: {equation: alpha*(y - x - f(x)), initial_value: 0.7, domain: {lo: -3.0, hi: 3.0}, description: "Voltage across the first capacitor."}
  y: {equation: x - y + z, initial_value: 0.0, domain: {lo: -0.5, hi: 0.5}, description: "Voltage across the second capacitor."}
  z: {equation: -beta*y, initial_value: 0.0, domain: {lo: -5.0, hi: 5.0}, description: "Current through the inductor."}
