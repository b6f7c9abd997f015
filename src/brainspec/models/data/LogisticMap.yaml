name: LogisticMap
iri: brainspec:LogisticMap
model_type: generic
system_type: discrete
description: >-
  Logistic map x_{n+1} = r*x_n*(1 - x_n), May's model of non-overlapping generations. For
  1 < r < 3 the fixed point 1 - 1/r is stable; period doubling leads to chaos at
  r = 3.5699...; r = 3.8 (default) is chaotic.
references:
  - >-
    May RM (1976) Simple mathematical models with very complicated dynamics. Nature
    261(5560):459-467. doi:10.1038/261459a0
parameters:
  r: {value: 3.8, domain: {lo: 0.0, hi: 4.0}, description: "Growth rate."}
state_variables:
  x: {equation: r*x*(1 - x), initial_value: 0.2, domain: {lo: 0.0, hi: 1.0}, description: "Population (fraction of the maximum)."}
