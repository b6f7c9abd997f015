"""User text in generated code: only checked, mangled identifiers, never free text.

The regression tests of the trust issue's first three reproductions (a model's name that runs
Python, a user name overwritten by an integrator's intermediate, look-alike Unicode names), and a
property test: models whose names are drawn from the shapes the generator uses for its own
identifiers (``s1_x``, ``k0_x``, ``next_x``, ``d_u_x``, ``_t0``, builtins, the backends' namespace
names...) give, on every backend, the numbers of the same model with plain names on numpy.
"""

from __future__ import annotations

import unicodedata

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.lower.kernel import KernelSpec, kernel_source
from brainspec.lower.program import lower
from brainspec.schema import Noise

BACKENDS = ("numpy", "numba", "llvm", "jax")

#: names shaped like the generator's own identifiers, Python's builtins and the backends'
#: namespaces, and look-alike Unicode (``𝑥`` and ``ﬁ`` fold to ``x`` and ``fi``)
GENERATED_SHAPES = [
    "s1_x", "s2_x", "s3_x", "k0_x", "k1_x", "k0_u_x", "g0_x", "dx", "d_x", "d_u_x", "w_x",
    "w_u_x", "next_x", "next_u_x", "u_x", "u0_x", "u_u_x", "_t0", "_t1", "_", "x_", "o_x",
    "f_x", "range", "max", "min", "float", "abs", "len", "print", "X", "P", "C", "W", "dt", "count",
    "start", "out", "dfun", "gfun", "step", "outputs", "integrate", "integrate_serial", "exp",
    "where", "sqrt", "np", "jnp", "math", "numba", "_njit", "_JIT", "_B", "gx", "nodes", "sigma",
    "x", "y", "𝑥", "ﬁ", "ℌ", "µ",
]  # fmt: skip

#: the plain names each role of :func:`model` takes in the reference
PLAIN = ["xa", "xb", "pa", "pb", "pc", "fn", "arg", "dv"]


def model(names: list[str], noisy: bool) -> SimulationExperiment:
    """Two states, three parameters, a user function and a derived variable, named ``names``
    (in the order of :data:`PLAIN`)."""
    s0, s1, p0, p1, p2, fn, arg, dv = names
    d = Dynamics(
        name="Names",
        state_variables={
            s0: {"equation": f"-{p0}*{s0} + {dv}", "initial_value": 1.0},
            s1: {"equation": f"-{p2}*{s1} + 0.1*{fn}({s0})", "initial_value": 0.5},
        },
        parameters={p0: {"value": 0.7}, p1: {"value": 0.3}, p2: {"value": 1.1}},
        functions={fn: {"arguments": [arg], "equation": f"{arg}*{arg} + 1"}},
        derived_variables={dv: {"equation": f"{p1}*{s1}"}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.05, 2.0
    if noisy:
        exp.integration.noise = Noise(intensity=0.01, seed=7)
    return exp


def distinct(names: list[str]) -> bool:
    """Whether ``names`` stay distinct after Unicode folding, as Python reads them."""
    folded = [unicodedata.normalize("NFKC", n) for n in names]
    return len(set(folded)) == len(folded)


ROLE_NAMES = st.lists(
    st.sampled_from(GENERATED_SHAPES) | st.from_regex(r"[a-z_][a-z0-9_]{0,5}", fullmatch=True),
    min_size=len(PLAIN),
    max_size=len(PLAIN),
).filter(lambda names: distinct(names) and all(n.isidentifier() for n in names))


def _valid(names: list[str]) -> bool:
    try:
        model(names, noisy=False).dynamics.validate()
    except SpecError:
        return False  # a keyword, `t`, a mode function: refused with a message (tested below)
    return True


@pytest.fixture(scope="module")
def references():
    """The plain-named model's final state on numpy, without and with noise."""
    return {noisy: _final(model(PLAIN, noisy), "numpy") for noisy in (False, True)}


def _final(exp, backend) -> np.ndarray:
    return exp.run(backend).integration.data.values[-1].ravel()


@pytest.mark.parametrize("backend", BACKENDS)
@settings(
    max_examples=6,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.filter_too_much],
)
@given(names=ROLE_NAMES.filter(_valid), noisy=st.booleans())
def test_names_shaped_like_generated_ones_change_no_number(backend, names, noisy, references):
    got = _final(model(names, noisy), backend)
    np.testing.assert_allclose(got, references[noisy], rtol=1e-12, atol=1e-14)


def test_every_generated_shape_at_once_on_every_backend(references):
    """The names most likely to collide, all in one model, on each backend."""
    names = ["s1_x", "next_s1_x", "k0_s1_x", "dt", "W", "where", "exp", "d_k0_s1_x"]
    for backend in BACKENDS:
        got = _final(model(names, noisy=True), backend)
        np.testing.assert_allclose(got, references[True], rtol=1e-12, atol=1e-14, err_msg=backend)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_parameter_named_like_a_stage_is_not_overwritten(backend):
    """Reproduction 3: ``dx/dt = -s1_x*x`` with ``s1_x = 0`` stays at its initial value."""
    d = Dynamics(
        state_variables={"x": {"equation": "-s1_x*x", "initial_value": 1.0}},
        parameters={"s1_x": {"value": 0.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.method = "RK4"
    exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    np.testing.assert_array_equal(_final(exp, backend), [1.0])


HOSTILE_TEXT = [
    "X\nimport os; os.system('touch {marker}')\n#",
    '"""\nopen("{marker}", "w")\n"""',
    "x}}; open('{marker}', 'w'); {{",
    "\\\nopen('{marker}', 'w')",
    "\r\nopen('{marker}', 'w')\r\n#",
    "\u2028open('{marker}', 'w')",
]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("text", HOSTILE_TEXT, ids=range(len(HOSTILE_TEXT)))
def test_spec_text_never_runs(backend, text, tmp_path):
    """Reproduction 1: names, descriptions, labels and units of a model stay out of the code."""
    marker = tmp_path / "ran"
    payload = text.format(marker=marker)
    d = Dynamics(
        name=payload,
        description=payload,
        references=[payload],
        state_variables={
            "x": {"equation": "-a*x", "initial_value": 1.0, "description": payload},
        },
        parameters={"a": {"value": 1.0, "description": payload, "label": payload}},
    )
    exp = SimulationExperiment(dynamics=d, description=payload)
    exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    result = _final(exp, backend)
    assert not marker.exists()
    assert result[0] == pytest.approx(0.905**10, rel=1e-12)  # Heun: 1 - dt + dt**2/2 a step
    source = kernel_source(KernelSpec(lower(d), "Heun"))
    assert str(marker) not in source and "ran" not in source


@pytest.mark.parametrize(
    ("field", "name", "message"),
    [
        ("parameters", "lambda", "parameter 'lambda': is a Python keyword"),
        ("parameters", "match", "parameter 'match': is a Python soft keyword"),
        ("parameters", "type", "parameter 'type': is a Python soft keyword"),
        ("state_variables", "class", "state variable 'class': is a Python keyword"),
        ("parameters", "t", "parameter 't': is reserved for time"),
        ("parameters", "a b", "parameter 'a b': is not a valid name"),
        ("parameters", "x;import os", "parameter 'x;import os': is not a valid name"),
        ("parameters", "1x", "parameter '1x': is not a valid name"),
    ],
)
def test_names_that_cannot_be_identifiers_are_refused(field, name, message):
    entry = {"value": 1.0} if field == "parameters" else {"equation": "-x"}
    sections = {"state_variables": {"x": {"equation": "-x"}}}
    sections.setdefault(field, {})[name] = entry
    with pytest.raises(SpecError, match=message):
        Dynamics(**sections).validate()


def test_function_arguments_are_checked_too():
    d = Dynamics(
        state_variables={"x": {"equation": "f(x)"}},
        functions={"f": {"arguments": ["yield"], "equation": "-1"}},
    )
    with pytest.raises(SpecError, match="function 'f', argument 'yield': is a Python keyword"):
        d.validate()


def test_names_must_differ_after_unicode_folding():
    d = Dynamics(
        state_variables={"x": {"equation": "-𝑥*x"}},
        parameters={"𝑥": {"value": 1.0}},
    )
    with pytest.raises(SpecError, match="Python reads both as 'x'"):
        d.validate()


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_look_alike_name_is_the_name_it_folds_to(backend):
    """``ﬁ`` is ``fi`` to Python: declared as ``ﬁ``, read as ``fi`` in an equation, one name."""
    d = Dynamics(
        state_variables={"x": {"equation": "-fi*x", "initial_value": 1.0}},
        parameters={"ﬁ": {"value": 2.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 1.0
    assert _final(exp, backend)[0] == pytest.approx((1 - 0.02 + 0.0002) ** 100, rel=1e-12)


@pytest.mark.parametrize("shape", ["sum", "nested"])
def test_hundreds_of_where_terms_compile(shape):
    """A long piecewise definition: no RecursionError anywhere from the parser to the kernels
    (a sum of 400 terms; ``where`` nested 60 deep, within the parser's 64 levels)."""
    if shape == "sum":
        terms = " + ".join(f"where(x > {i / 400}, {i % 7 + 1}, 0)" for i in range(400))
    else:
        terms = "0"
        for i in range(60):
            terms = f"where(x > {i / 60}, {i % 7 + 1}, {terms})"
    d = Dynamics(state_variables={"x": {"equation": f"-x + 1e-4*({terms})", "initial_value": 0.5}})
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.1, 0.2
    finals = {b: _final(exp, b) for b in BACKENDS}
    for backend in BACKENDS[1:]:
        np.testing.assert_allclose(finals[backend], finals["numpy"], rtol=1e-13, err_msg=backend)
    assert 0.4 < finals["numpy"][0] < 0.5


def test_too_deep_nesting_is_a_spec_error():
    terms = "0"
    for i in range(150):
        terms = f"where(x > {i}, 1, {terms})"
    d = Dynamics(state_variables={"x": {"equation": terms}})
    with pytest.raises(SpecError, match="state variable 'x': equation is too deeply nested"):
        d.validate()


def test_analysis_with_names_of_numpy_functions():
    """Fixed points and Jacobians (sympy's lambdify) with states named like numpy functions."""
    from brainspec.analysis import fixed_points

    d = Dynamics(
        state_variables={
            "exp": {"equation": "sin - 2*exp", "domain": {"lo": -5, "hi": 5}},
            "sin": {"equation": "1 - sin", "domain": {"lo": -5, "hi": 5}},
        },
    )
    for method in ("symbolic", "newton"):
        (point,) = fixed_points(d, method=method)
        assert point.state == pytest.approx({"exp": 0.5, "sin": 1.0}), method
        assert sorted(point.eigenvalues.real) == pytest.approx([-2.0, -1.0]), method


@pytest.mark.parametrize("backend", ["numba", "llvm"])
def test_spec_text_never_runs_from_a_yaml_file_or_a_saved_result(backend, tmp_path):
    """Reproduction 1 as users meet it: ``brainspec run exp.yaml`` on a file someone sent, and
    ``load_result(f).experiment.run()`` on a result someone saved."""
    from brainspec.cli import main
    from brainspec.results import load_result

    marker = tmp_path / "ran"
    payload = HOSTILE_TEXT[0].format(marker=marker)
    d = Dynamics(
        name=payload,
        description=payload,
        state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
        parameters={"a": {"value": 1.0, "description": payload}},
    )
    exp = SimulationExperiment(dynamics=d, description=payload)
    exp.integration.step_size, exp.integration.duration = 0.1, 1.0
    spec = tmp_path / "exp.yaml"
    spec.write_text(exp.render("yaml"))
    saved = tmp_path / "result.nc"
    assert main(["run", str(spec), "--backend", backend, "--output", str(saved)]) == 0
    again = load_result(saved).experiment.run(backend)
    assert not marker.exists()
    assert again.integration.data.values[-1].ravel()[0] == pytest.approx(0.905**10, rel=1e-12)


@pytest.mark.parametrize("name", ["x_i", "x_j", "v_j", "gx"])
def test_a_coupling_parameter_cannot_take_the_name_of_a_coupling_argument(name):
    """``x_j`` as a coupling parameter would be two arguments of one name in the kernel."""
    from brainspec.schema import Coupling, Network

    d = Dynamics(
        state_variables={
            "x": {"equation": "-x + c", "coupling_variable": True},
            "v": {"equation": "-v"},
        },
        coupling_inputs={"c": {}},
    )
    exp = SimulationExperiment(
        dynamics=d,
        network=Network(weights=[[0.0, 1.0], [1.0, 0.0]]),
        coupling=Coupling(post_expression="gx", parameters={name: {"value": 0.1}}),
    )
    with pytest.raises(SpecError, match=f"coupling.parameters: '{name}' is the name of a coupling"):
        exp.run("numpy")


@pytest.mark.parametrize("name", ["s1_x", "next_x", "W", "N", "x", "c", "dfun"])
def test_coupling_parameters_shaped_like_generated_names(name):
    from brainspec.schema import Coupling, Network

    def final(parameter):
        d = Dynamics(
            state_variables={"x": {"equation": "-x + c", "coupling_variable": True}},
            coupling_inputs={"c": {}},
        )
        d.state_variables["x"].initial_value = 1.0
        exp = SimulationExperiment(
            dynamics=d,
            network=Network(weights=[[0.0, 1.0], [0.5, 0.0]]),
            coupling=Coupling(
                pre_expression="x_j - x_i",
                post_expression=f"{parameter}*gx",
                parameters={parameter: {"value": 0.3}},
            ),
        )
        exp.integration.step_size, exp.integration.duration = 0.1, 2.0
        return {b: _final(exp, b) for b in BACKENDS}

    plain, shaped = final("k"), final(name)
    for backend in BACKENDS:
        np.testing.assert_allclose(shaped[backend], plain["numpy"], rtol=1e-12, err_msg=backend)
