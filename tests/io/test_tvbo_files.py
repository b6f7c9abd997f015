"""TVB-O's coupling, experiment and continuation files, read from its wheel, and our own."""

import re

import numpy as np
import pytest
import sympy

from brainspec import SimulationExperiment, SpecError
from brainspec.analysis.continuation import run_continuation
from brainspec.schema import Continuation, Coupling
from brainspec.symbolic.parse import parse_expression

#: TVB-O 0.5.3's experiment files that are refused, and why
REFUSED = {
    # c_lre and c_ffi as one coupling input of dimension 2, each with its own weight matrix
    "EI_Tuning_FIC_EIB_Optimization.yaml": "a coupling input of dimension 2",
    # continues p, Jansen & Rit's afferent rate, on TVB's JansenRit, which calls it mu
    "JansenRit-bifurcation.yaml": "JansenRit has no parameter 'p' (did you mean 'mu'?)",
}


def _same(a: str, b: str) -> bool:
    return sympy.simplify(parse_expression(a) - parse_expression(b)) == 0


def test_every_coupling_file_loads_and_tvbs_match_ours(tvbo_files):
    files = tvbo_files("coupling_functions")
    assert len(files) == 9
    ours = set(Coupling.list_db())
    compared = 0
    for name, text in files.items():
        c = Coupling.from_yaml(text)
        assert c.extensions["delayed"] in (True, False)
        if c.name in ours and "[" not in c.pre_expression:
            reference = Coupling.from_db(c.name)
            assert _same(c.pre_expression, reference.pre_expression), name
            assert _same(c.post_expression, reference.post_expression), name
            compared += 1
    assert compared >= 6
    fast = Coupling.from_yaml(files["FastLinearCoupling.yaml"])
    assert fast.pre_expression == "x_j" and fast.extensions["local_states"] == ["S"]
    assert Coupling.model_validate(fast.to_data()) == fast  # what it kept stays with it


def test_experiment_files_load_or_are_refused_naming_why(tvbo_files):
    files = {**tvbo_files("experiments"), **tvbo_files("experiments/bifurcation")}
    assert len(files) == 9
    loaded = {}
    for name, text in files.items():
        if name in REFUSED:
            with pytest.raises(SpecError, match=re.escape(REFUSED[name])):
                SimulationExperiment.from_yaml(text)
            continue
        loaded[name] = SimulationExperiment.from_yaml(text)
    assert len(loaded) == 7
    rww = loaded["RWW_BOLD_FC_Optimization.yaml"]
    assert rww.coupling.name == "FastLinearCoupling" and rww.coupling.parameters["G"].value == 0.5
    assert rww.extensions["network.transforms"][0]["equation"]["rhs"] == "W / max(W)"
    stages = rww.extensions["optimizations"]["fc_fitting"]["stages"]
    assert [s["name"] for s in stages] == ["global_optimization", "regional_optimization"]
    jr = loaded["JR_MEG_FrequencyGradient_Optimization.yaml"]
    assert jr.integration.noise.intensity == 0.0001
    tbptt = loaded["TBPTT_JansenRit_FC_Optimization.yaml"]
    assert "[" not in tbptt.coupling.pre_expression  # x_j[0] - x_j[1] -> y1_j - y2_j
    assert "y1_j" in tbptt.coupling.pre_expression


def test_an_optimisation_naming_a_parameter_its_model_lacks_is_refused(tvbo_files):
    text = tvbo_files("experiments")["RWW_BOLD_FC_Optimization.yaml"]
    with pytest.raises(
        SpecError, match=r"FastLinearCoupling has no parameter 'Gg' \(did you mean 'G'\?\)"
    ):
        SimulationExperiment.from_yaml(
            text.replace("parameter: FastLinearCoupling.G", "parameter: FastLinearCoupling.Gg")
        )


def _hopf_points():
    """The Generic2dOscillator's Hopf points in a (TVB's defaults): trace 0 at V = 1 +- sqrt(6)/3,
    on the equilibrium W = V**3 - 3 V**2 = a - 10 V."""
    V = 1 + np.array([-1.0, 1.0]) * np.sqrt(6) / 3
    return V**3 - 3 * V**2 + 10 * V


OUR_CONTINUATION = """
name: eq_in_a
label: Equilibria of the Generic2dOscillator in a
dynamics: Generic2dOscillator
free_parameters:
  - name: a
    domain: {lo: -20, hi: 20}
ds: 0.01
ds_max: 0.1
max_steps: 2000
bothside: true
branches:
  cycles: {source_point: "hopf:all", bothside: true}
"""


def test_a_tvbo_continuation_file_finds_the_hopf_points_where_the_closed_form_puts_them():
    exp = SimulationExperiment.from_yaml(OUR_CONTINUATION)
    assert exp.extensions["continuations.eq_in_a.bothside"] is True
    result = run_continuation(exp, "eq_in_a")
    found = sorted(p.parameters["a"] for p in result.special("hopf"))
    np.testing.assert_allclose(found, _hopf_points(), rtol=1e-6)
    assert result.cycles  # the cycles born there, from "hopf:all"


def test_tvbos_own_continuation_file_finds_them_too(tvbo_files):
    text = tvbo_files("continuations")["Generic2dOscillator-bifurcation-full.yaml"]
    exp = SimulationExperiment.from_yaml(text)
    c = exp.continuations["eq_in_a_full"]
    assert (c.ds_min, c.max_steps, c.initial_state.duration) == (1e-4, 400, 2000.0)
    assert exp.extensions["continuations.eq_in_a_full.algorithm"] == "PALC"
    found = sorted(p.parameters["a"] for p in run_continuation(exp, "eq_in_a_full").special("hopf"))
    np.testing.assert_allclose(found, _hopf_points(), rtol=1e-6)


def test_continuation_from_yaml_checks_the_models_parameters():
    c = Continuation.from_yaml(OUR_CONTINUATION)
    assert c.parameter == "a" and c.cycles
    with pytest.raises(
        SpecError, match=r"Generic2dOscillator has no parameter 'aa' \(did you mean 'a'"
    ):
        Continuation.from_yaml(OUR_CONTINUATION.replace("name: a\n", "name: aa\n"))
