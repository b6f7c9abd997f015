"""TVB-O's model files (read from its wheel) and TVB-O-dialect files of our own."""

import warnings

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError

#: TVB-O 0.5.3's model files that do not load, validate and run, and why (both are TVB-O's):
KNOWN_FAILURES = {
    # J_EE (mV/ms) times the rate r_E (1/ms) is added to mu_E (mV/ms): the units disagree
    "CakanObermayer.yaml": "disagree",
    # S_i is a parameter and a derived variable at once
    "ZerlautAdaptationFirstOrder.yaml": "the name is also used by a parameter",
}


def _run(d: Dynamics, duration=10.0, dt=0.01):
    experiment = SimulationExperiment(
        dynamics=d, integration={"duration": duration, "step_size": dt}
    )
    return experiment.run(backend="numpy").integration.data.values


def test_at_least_95_percent_of_tvbos_models_load_validate_and_run(tvbo_files):
    files = tvbo_files("models")
    assert len(files) == 41  # 39 .yaml and 2 .yml
    passed, failed = [], {}
    for name, text in files.items():
        try:
            d = Dynamics.from_yaml(text)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # CakanObermayer's units, refused by the run
                d.validate(units="warn")
            values = _run(d)
            assert np.isfinite(values).all(), "not finite"
            passed.append(name)
        except SpecError as err:
            failed[name] = str(err)
    assert len(passed) / len(files) >= 0.95, failed
    assert set(failed) == set(KNOWN_FAILURES), failed
    for name, reason in KNOWN_FAILURES.items():
        assert reason in failed[name]


def test_tvbos_files_keep_their_ontology_and_their_extras(tvbo_files):
    files = tvbo_files("models")
    jr = Dynamics.from_yaml(files["JansenRit.yaml"])
    assert jr.iri == "tvbo:JansenRit"
    assert jr.parameters["A"].grounding == ["GO:0060079"]
    assert jr.parameters["A"].definition.startswith("Maximum amplitude of EPSP")
    assert jr.extensions["coupling_inputs.local_coupling.local"] is True
    text = jr.render("yaml")  # equations in canonical text
    again = Dynamics.from_yaml(text)
    assert again.render("yaml") == text
    assert again.parameters["A"].grounding == ["GO:0060079"] and again.iri == jr.iri
    assert again.parameters["J"].definition == jr.parameters["J"].definition
    assert again.extensions == jr.extensions
    e2d = Dynamics.from_yaml(files["Epileptor2D.yaml"])  # conditional derived variables
    assert e2d.derived_variables["x1cond"].equation.rhs.startswith("piecewise(x1 < 0,")
    rsfhn = Dynamics.from_yaml(files["ReducedSetFitzHughNagumo.yaml"])  # modes
    assert rsfhn.number_of_modes == 3 and "dot(xi, Aik)" in rsfhn.state_variables["xi"].equation.rhs
    rww = Dynamics.from_yaml(files["ReducedWongWangFunc.yml"])  # a function, arguments as a map
    assert rww.functions["H"].arguments == ["x"]


def test_dialect_can_be_forced_and_is_never_guessed_for_brainspecs_own_files():
    plain = "name: M\nstate_variables:\n  x: {equation: {rhs: -x}}\n"
    assert Dynamics.from_yaml(plain, dialect="tvbo") == Dynamics.from_yaml(plain)
    with pytest.raises(SpecError, match=r"valeu.*did you mean 'value'"):
        Dynamics.from_yaml("name: M\nparameters:\n  k: {valeu: 1.0}\n")
    with pytest.raises(SpecError, match="unknown dialect"):
        Dynamics.from_yaml(plain, dialect="neuroml")


def test_a_misspelt_field_of_tvbos_dialect_is_refused_with_did_you_mean():
    text = (
        "name: M\nstate_variables:\n  x: {equation: {rhs: -x}, distributon: {name: uniform}}\n"
        "coupling_inputs:\n  c: {local: true}\n"
    )
    with pytest.raises(SpecError, match=r"state_variables\.x\.distributon.*'distribution'"):
        Dynamics.from_yaml(text)


def test_code_is_mapped_by_name_or_refused_never_executed():
    base = "name: M\nstate_variables:\n  x: {equation: {rhs: f(x)}}\noutput: {}\n"
    mapped = base + "functions:\n  f: {arguments: {x: {}}, source_code: 'jnp.tanh(x)'}\n"
    assert Dynamics.from_yaml(mapped).functions["f"].equation.rhs == "tanh(x)"
    refused = base + "functions:\n  f: {arguments: {x: {}}, source_code: \"__import__('os')\"}\n"
    with pytest.raises(SpecError, match="functions.f: the function is given as code"):
        Dynamics.from_yaml(refused)
    called = (
        base + "functions:\n  f: {arguments: {x: {}}, callable: {module: tvboptim.x, name: g}}\n"
    )
    with pytest.raises(SpecError, match="never executes"):
        Dynamics.from_yaml(called)


# -- TVB-O-dialect files of our own, written from TVB's equations and values -----------------
JANSEN_RIT = """
name: JansenRit
iri: tvbo:JansenRit
model_type: neural_mass
label: Jansen-Rit
parameters:
  A: {value: 3.25, unit: Millivolt, domain: {lo: 2.6, hi: 9.75, step: 0.05},
      definition: Excitatory synaptic gain, grounding: [GO:0060079]}
  B: {value: 22.0, unit: Millivolt, domain: {lo: 17.6, hi: 110.0, step: 0.2},
      definition: Inhibitory synaptic gain, grounding: [GO:0060080]}
  a: {value: 0.1, unit: Per_millisecond}
  b: {value: 0.05, unit: Per_millisecond}
  v0: {value: 5.52, unit: Millivolt}
  nu_max: {value: 0.0025, unit: Per_millisecond}
  r: {value: 0.56, unit: Per_millivolt}
  J: {value: 135.0}
  a_1: {value: 1.0}
  a_2: {value: 0.8}
  a_3: {value: 0.25}
  a_4: {value: 0.25}
  mu: {value: 0.22, unit: Per_millisecond}
derived_variables:
  s_pyr: {equation: {lhs: s_pyr, rhs: 2*nu_max/(1 + exp(r*(v0 - y1 + y2))), latex: false},
          conditional: false}
  s_exc: {equation: {lhs: s_exc, rhs: 2*nu_max/(1 + exp(r*(v0 - a_1*J*y0))), latex: false},
          conditional: false}
  s_inh: {equation: {lhs: s_inh, rhs: 2*nu_max/(1 + exp(r*(v0 - a_3*J*y0))), latex: false},
          conditional: false}
coupling_inputs:
  c_glob: {}
  local_coupling: {local: true}
state_variables:
  y0: {equation: {lhs: 'Derivative(y0, t)', rhs: y3}, initial_value: 0.1}
  y1: {equation: {lhs: 'Derivative(y1, t)', rhs: y4}, initial_value: 0.2, coupling_variable: true}
  y2: {equation: {lhs: 'Derivative(y2, t)', rhs: y5}, initial_value: 0.1, coupling_variable: true}
  y3: {equation: {rhs: A*a*s_pyr - 2*a*y3 - a**2*y0}, initial_value: 0.0}
  y4: {equation: {rhs: A*a*(mu + a_2*J*s_exc + c_glob + local_coupling*(y1 - y2)) - 2*a*y4 - a**2*y1},
       initial_value: 0.0}
  y5: {equation: {rhs: B*b*a_4*J*s_inh - 2*b*y5 - b**2*y2}, initial_value: 0.0,
       distribution: {name: uniform}}
number_of_modes: 1
"""

GENERIC_2D = """
name: Generic2dOscillator
iri: tvbo:Generic2dOscillator
model_type: phenomenological
parameters:
  tau: {value: 1.0, domain: {lo: 1.0, hi: 5.0, step: 0.01}, definition: time-scale separation}
  I: {value: 0.0}
  a: {value: -2.0, domain: {lo: -5.0, hi: 5.0, step: 0.01}}
  b: {value: -10.0}
  c: {value: 0.0}
  d: {value: 0.02}
  e: {value: 3.0}
  f: {value: 1.0}
  g: {value: 0.0}
  alpha: {value: 1.0}
  beta: {value: 1.0}
  gamma: {value: 1.0}
coupling_inputs:
  c_glob: {}
  local_coupling: {local: true}
state_variables:
  V:
    equation: {lhs: 'Derivative(V, t)', latex: false,
               rhs: d*tau*(alpha*W - f*V**3 + e*V**2 + g*V + gamma*I + gamma*c_glob + local_coupling*V)}
    domain: {lo: -2.0, hi: 4.0}
    initial_value: 0.5
    coupling_variable: true
  W:
    equation: {lhs: 'Derivative(W, t)', rhs: d*(a + b*V + c*V**2 - beta*W)/tau, latex: false}
    domain: {lo: -6.0, hi: 6.0}
    initial_value: -0.3
"""

REDUCED_WONG_WANG = """
name: ReducedWongWang
iri: tvbo:ReducedWongWang
model_type: mean_field
parameters:
  a: {value: 0.27, unit: per_pC}
  b: {value: 0.108, unit: Kilohertz}
  d: {value: 154.0, unit: Millisecond}
  gamma: {value: 0.641}
  tau_s: {value: 100.0, unit: Millisecond}
  w: {value: 0.6}
  J_N: {value: 0.2609, unit: Nanoampere}
  I_o: {value: 0.33, unit: Nanoampere}
functions:
  H:
    definition: Abbott and Chance's transfer function of the input current
    arguments: {x: {}}
    equation: {lhs: H(x), rhs: (a*x - b)/(1 - exp(-d*(a*x - b)))}
derived_variables:
  x: {equation: {lhs: x, rhs: w*J_N*S + I_o + J_N*c_glob + J_N*local_coupling*S}, conditional: false}
coupling_inputs:
  c_glob: {}
  local_coupling: {local: true}
state_variables:
  S:
    equation: {lhs: 'Derivative(S, t)', rhs: -S/tau_s + (1 - S)*H(x)*gamma}
    domain: {lo: 0.0, hi: 1.0, enforce: clamp}
    initial_value: 0.25
    coupling_variable: true
"""


@pytest.mark.parametrize("text", [JANSEN_RIT, GENERIC_2D, REDUCED_WONG_WANG])
def test_our_tvbo_files_run_equal_to_the_database_models(text):
    ours = Dynamics.from_yaml(text)
    assert ours.iri.startswith("tvbo:")
    ours.validate()
    reference = Dynamics.from_db(ours.name)
    for name, sv in ours.state_variables.items():
        reference.state_variables[name].initial_value = sv.initial_value
    a, b = _run(ours, duration=200.0, dt=0.05), _run(reference, duration=200.0, dt=0.05)
    assert a.shape == b.shape
    assert np.abs(a - b).max() > 0 or np.ptp(b) > 0  # something happened
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12)


SHAPES = """
name: Shapes
iri: tvbo:Shapes
model_type: generic
number_of_modes: 3
parameters:
  k: {value: 2.0, unit: Per_millisecond, domain: {lo: 0.0, hi: 4.0, step: 0.5}}
  w: {value: [0.5, 1.0, 1.5]}
derived_parameters:
  k2: {equation: {lhs: k2, rhs: k**2}, description: derived from k}
functions:
  f: {arguments: {u: {}}, equation: {lhs: f(u), rhs: tanh(u)}, definition: a squashing function}
state_variables:
  x:
    equation: {lhs: 'Derivative(x, t)', rhs: -k*x + w*f(y) + c_glob}
    domain: {lo: -1.0, hi: 1.0, enforce: clamp}
    initial_value: 0.5
    coupling_variable: true
    noise: {intensity: 0.01}
  y:
    equation: {lhs: 'Derivative(y, t)', rhs: -k2*y + Abs(x)}
    initial_value: 0.1
coupling_inputs:
  c_glob: {}
"""


def test_models_of_every_shape_load_validate_and_run():
    d = Dynamics.from_yaml(SHAPES)
    d.validate()
    assert d.number_of_modes == 3 and d.state_variables["x"].domain.enforce == "clamp"
    assert d.extensions["state_variables.x.noise"] == {"intensity": 0.01}
    assert d.functions["f"].arguments == ["u"] and d.derived_parameters["k2"].equation.rhs == "k**2"
    values = _run(d, duration=5.0, dt=0.01)
    assert np.isfinite(values).all() and values.shape[-1] == 3  # modes
    assert np.abs(values).max() <= 1.0 + 1e-12  # x clamped into its domain
