"""One kernel key from everything that shapes a kernel; a changed model is never a stale kernel.

Reproduction 2 of the trust issue: the key left out the bodies of user functions that are not
inlined, so editing ``f(q) = q + ...`` into ``f(q) = 3*q + ...`` returned the first model's
numbers on every backend (the ordinary edit-and-rerun loop of a notebook).
"""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.engine.run import make_plan
from brainspec.schema import Coupling, Network, Noise, Stimulus

#: a body too long to be inlined (more than ``SMALL_FUNCTION_OPS`` operations)
BODY = "q + 0.1*sin(q) + 0.01*cos(2*q) - 0.001*q**3 + tanh(q/3)"


def base() -> SimulationExperiment:
    """A two-node network with every part that shapes a kernel."""
    d = Dynamics(
        name="Parts",
        state_variables={
            "x": {
                "equation": "-a*x + f(y) + drive + c",
                "initial_value": 0.3,
                "coupling_variable": True,
                "domain": {"lo": -5.0, "hi": 5.0, "enforce": "clamp"},
            },
            "y": {"equation": "x - b*y + I", "initial_value": 0.1},
        },
        parameters={"a": {"value": 1.0}, "b": {"value": 0.5}},
        derived_parameters={"a2": {"equation": "2*a"}},
        derived_variables={"drive": {"equation": "a2*y"}},
        functions={"f": {"arguments": ["q"], "equation": BODY}},
        coupling_inputs={"c": {}, "I": {}},
    )
    exp = SimulationExperiment(
        dynamics=d,
        network=Network(weights=[[0.0, 1.0], [0.5, 0.0]]),
        coupling=Coupling(
            pre_expression="x_j - x_i", post_expression="k*gx", parameters={"k": {"value": 0.1}}
        ),
    )
    exp.coupling.targets = ["c"]
    exp.stimuli["s"] = Stimulus(
        target="I", expression="amp*sin(t)", parameters={"amp": {"value": 1}}
    )
    exp.integration.noise = Noise(intensity=0.01, seed=1)
    exp.integration.step_size, exp.integration.duration = 0.05, 1.0
    return exp


def _set(path: str, value):
    """An edit that sets the attribute at dotted ``path`` of the experiment."""

    def edit(exp):
        *parents, last = path.split(".")
        obj = exp
        for part in parents:
            obj = obj[part] if isinstance(obj, dict) else getattr(obj, part)
        if isinstance(obj, dict):
            obj[last] = value
        else:
            setattr(obj, last, value)

    return edit


STRUCTURAL_EDITS = {
    "equation": _set("dynamics.state_variables.x.equation", "-a*x + f(y) + drive + c + 0.5"),
    "equation-term": _set("dynamics.state_variables.y.equation", "x - b*y*y + I"),
    "function-body": _set("dynamics.functions.f.equation", "3*" + BODY),
    "derived-variable": _set("dynamics.derived_variables.drive.equation", "a2*y*y"),
    "derived-parameter": _set("dynamics.derived_parameters.a2.equation", "3*a"),
    "coupling-pre": _set("coupling.pre_expression", "x_j"),
    "coupling-post": _set("coupling.post_expression", "k*tanh(gx)"),
    "coupling-target": _set("coupling.targets", ["I"]),
    "noise-kind": _set("integration.noise.expression", "x"),
    "noise-states": _set("integration.noise.targets", ["y"]),
    "no-noise": _set("integration.noise", None),
    "method": _set("integration.method", "RK4"),
    "clamp-bounds": _set("dynamics.state_variables.x.domain", {"lo": -4.0, "hi": 5.0, "enforce": "clamp"}),
    "no-clamp": _set("dynamics.state_variables.x.domain", None),
    "stimulus": _set("stimuli.s.expression", "amp*cos(t)"),
    "modes": _set("dynamics.number_of_modes", 2),
    "coupling-input": _set("dynamics.state_variables.y.equation", "x - b*y"),
}  # fmt: skip

VALUE_EDITS = {
    "parameter": _set("dynamics.parameters.a.value", 2.0),
    "initial-value": _set("dynamics.state_variables.y.initial_value", 0.2),
    "description": _set("dynamics.description", "an edited description"),
    "name": _set("dynamics.name", "Renamed"),
    "coupling-parameter": _set("coupling.parameters.k.value", 0.2),
    "noise-intensity": _set("integration.noise.intensity", 0.02),
    "seed": _set("integration.noise.seed", 2),
    "step": _set("integration.step_size", 0.025),
    "weights": _set("network.weights", [[0.0, 2.0], [0.5, 0.0]]),
}


def key_after(edit) -> str:
    exp = base()
    edit(exp)
    return make_plan(exp).kernel.key


@pytest.fixture(scope="module")
def base_key() -> str:
    return make_plan(base()).kernel.key


@pytest.mark.parametrize("part", STRUCTURAL_EDITS)
def test_each_part_of_a_model_keys_its_kernel(part, base_key):
    assert key_after(STRUCTURAL_EDITS[part]) != base_key


def test_every_structural_edit_gives_a_kernel_of_its_own():
    keys = [key_after(edit) for edit in STRUCTURAL_EDITS.values()]
    assert len(set(keys)) == len(keys)


@pytest.mark.parametrize("part", VALUE_EDITS)
def test_values_and_prose_reuse_the_kernel(part, base_key):
    """Values are arguments of the kernel, prose is never in it: the same compiled code."""
    assert key_after(VALUE_EDITS[part]) == base_key


HASH_SEED_PROGRAM = """
import hashlib, sys
sys.path.insert(0, sys.argv[1])
from test_kernel_key import base
from brainspec import Dynamics, SimulationExperiment
from brainspec.backends.llvm import render_source
from brainspec.engine.run import make_plan
from brainspec.lower.kernel import kernel_source

switches = Dynamics(system_type="discrete", state_variables={
    "x": {"equation": "x + 0.25", "initial_value": -2.5},
    "m": {"equation": "mod(x, 0.75) + 10*mod(x, -0.75) + 100*(x % 2)"},
    "w": {"equation": "where(x > -1 and x < 1, 1, where(not x >= 0 or x == 0.5, 2, 3))"},
    "s": {"equation": "sign(x) + 10*heaviside(x) + 100*heaviside(x, 0.25) + min(x, 1, m)"}})
for exp in (base(), SimulationExperiment(dynamics=switches),
            SimulationExperiment(dynamics=Dynamics.from_db("JansenRit"))):
    kernel = make_plan(exp).kernel
    text = kernel_source(kernel) + render_source(kernel)
    print(kernel.key, hashlib.sha256(text.encode()).hexdigest())
"""


def test_the_kernel_is_the_same_in_every_process(base_key):
    """Key, kernel text and LLVM IR do not follow Python's per-process string hashing (sympy
    keeps terms in hash order): every process, every Dask worker, compiles the same kernel and
    gets the same rounding."""
    import os
    import subprocess
    import sys

    here = str(__import__("pathlib").Path(__file__).parent)
    outputs = set()
    for seed in ("0", "1", "2"):
        out = subprocess.run(
            [sys.executable, "-c", HASH_SEED_PROGRAM, here],
            capture_output=True,
            text=True,
            check=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
        )
        outputs.add(out.stdout)
    assert len(outputs) == 1
    assert outputs.pop().split()[0] == base_key


def decay_with(body: str) -> SimulationExperiment:
    d = Dynamics(
        state_variables={"x": {"equation": "-f(x)", "initial_value": 1.0}},
        functions={"f": {"arguments": ["q"], "equation": body}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.01, 1.0
    return exp


@pytest.mark.parametrize("backend", ["numpy", "numba", "llvm", "jax"])
def test_editing_a_function_body_gives_the_new_numbers(backend):
    """Reproduction 2, in one process as in a notebook: run, edit the body, run again."""
    one = "q + 0.1*sin(q)*cos(q) + 0.01*q**3 - 0.001*q**5"
    first = decay_with(one).run(backend).integration.data.values[-1].ravel()
    second = decay_with("3*q + 0.1*sin(q)*cos(q) + 0.01*q**3 - 0.001*q**5")
    second = second.run(backend).integration.data.values[-1].ravel()
    reference = decay_with("3*q + 0.1*sin(q)*cos(q) + 0.01*q**3 - 0.001*q**5").run("numpy")
    np.testing.assert_allclose(second, reference.integration.data.values[-1].ravel(), rtol=1e-12)
    assert abs(second[0] - first[0]) > 0.1  # a three times faster decay
