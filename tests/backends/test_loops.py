"""The drivers are described once (backends.loops) and printed for numba and for LLVM.

The description is Python, so plain Python is the reference of both printers: a driver run by
the Python interpreter, by numba and by the LLVM translation gives the same numbers.
"""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.backends import llvm, llvm_source, numba_source
from brainspec.backends.loops import DRIVERS, ENTRY_POINTS, Array, Driver, driver
from brainspec.engine.run import make_plan
from brainspec.errors import SpecError

#: integer and float semantics the printers must share with Python
PROBE = Driver(
    "probe",
    (Array("A", "f64", (2, "M")), Array("I", "i64", ("M",))),
    (("x", "f64"), ("k", "i64")),
    (("M", "A", 1),),
    """\
    Z = zeros(3)
    T = empty(2 * M)
    _acc = 0.0
    for _q in range(M):
        _r = (k - 7 * _q) % 5
        _s = (_q - k) % -3
        _m = min(_q, k - _q)
        _n = max(_q, 2) - -_q
        _f = int(-2.7 * (_q + 1)) if _q % 2 == 0 else int(2.7 * _q)
        T[_q] = _r / 4
        T[M + _q] = float(_s)
        Z[_q % 3] += x * _q
        _acc = _acc + abs(x - _q) if _q > 1 else _acc - 1.0
        if _r >= 2:
            A[0, _q] = T[_q] + min(x, float(_q)) + max(-x, 0.5)
        else:
            A[0, _q] = T[M + _q] - inf if _q > 100 else Z[_q % 3]
        A[1, _q] = _acc + _n * 0.5
        I[_q] = _m * 1000 + _f * 10 + _s""",
)


def _python(spec: Driver, scope: dict):
    """``spec`` as a Python function (the numba printer's text, not compiled)."""
    namespace = {"_njit": lambda **options: lambda f: f, "_JIT": {}, **scope}
    exec("\n".join(numba_source._printed(spec)), namespace)
    return namespace[f"_{spec.name}"]


def _numba(spec: Driver, scope: dict):
    import numba

    namespace = {"_njit": numba.njit, "_JIT": {"error_model": "numpy"}, **scope}
    exec("\n".join(numba_source._printed(spec)), namespace)
    return namespace[f"_{spec.name}"]


def _llvm(spec: Driver):
    from llvmlite import ir

    module = ir.Module(name="probe")
    llvm_source._Translator(module, spec, {})
    return llvm._caller(spec, llvm._compile(str(module), spec))


_ARRAYS = {"inf": np.inf, "zeros": np.zeros, "empty": np.empty}


def test_the_printers_do_what_python_does():
    results = []
    for compiled in (_python(PROBE, _ARRAYS), _numba(PROBE, _ARRAYS), _llvm(PROBE)):
        floats, integers = np.zeros((2, 9)), np.zeros(9, dtype=np.int64)
        compiled(floats, integers, 1.25, 4)
        results.append((floats, integers))
    (want_f, want_i), *others = results
    assert np.unique(want_i).size > 5  # the probe exercises several branches
    for got_f, got_i in others:
        np.testing.assert_array_equal(got_f, want_f)
        np.testing.assert_array_equal(got_i, want_i)


def _jansen_rit(members: int):
    d = Dynamics.from_db("JansenRit")
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = 0.1, 5.0
    exp.integration.noise = {"intensity": {"y1": 0.01}, "seed": 3}
    values = {"mu": np.linspace(0.1, 0.3, members)} if members > 1 else None
    return make_plan(exp, parameter_values=values)


@pytest.mark.parametrize("name", ["integrate_serial", "integrate_block", "stats_block"])
def test_a_kernels_drivers_run_as_python_equal_both_compiled_backends(name):
    """The generated drivers of a noisy Jansen-Rit sweep, run by Python in numba's scalar
    namespace, against the numba and llvm backends' compiled entry points."""
    from brainspec.backends import numba as nb
    from brainspec.backends.numba import namespace, vexp

    plan = _jansen_rit(70)
    spec = driver(plan.kernel, name)
    python = _python(spec, {**namespace(), "_vexp": vexp, **_ARRAYS})
    entry = {v: k for k, v in ENTRY_POINTS.items()}[name]
    M = 70
    X0 = np.ascontiguousarray(plan.x0.reshape(plan.x0.shape[0], M))
    P = np.ascontiguousarray(plan.params.reshape(plan.params.shape[0], M))
    C = np.ascontiguousarray(plan.inputs.reshape(plan.inputs.shape[0], M))
    W = np.random.default_rng(1).normal(0, 0.003, (20, len(plan.kernel.noise_states), M))

    def run(call, python_driver: bool):
        X = X0.copy()
        if name == "stats_block":
            S = np.zeros((4, X.shape[0], M))
            S[2], S[3] = np.inf, -np.inf
            outs = (S, np.full(M, -1, dtype=np.int64), np.zeros(M, dtype=np.int64))
        else:
            outs = (np.zeros((20, X.shape[0], M)),)
        if python_driver:
            blocks = 1 if name == "integrate_serial" else -(-M // 64)
            call(X, P, C, W, *outs, 0.1, 0, 20, 5, 0, M if name == "integrate_serial" else blocks)
        else:
            call(X, P, C, W, 0.1, 0, 20, 5, *outs)
        return X, outs

    want = run(python, True)
    for backend in (nb, llvm):
        got = run(backend.compile_kernel(plan.kernel)[entry], False)
        np.testing.assert_allclose(got[0], want[0], rtol=1e-12, atol=1e-14)
        for g, w in zip(got[1], want[1], strict=True):
            np.testing.assert_allclose(g, w, rtol=1e-12, atol=1e-14)


def test_unknown_drivers_and_statements_are_refused():
    with pytest.raises(ValueError, match="the drivers are"):
        driver(_jansen_rit(1).kernel, "integrate_everything")
    assert set(DRIVERS) == {"integrate_serial", "integrate_block", "stats_block",
                            "integrate_network", "integrate_network_block"}  # fmt: skip
    odd = Driver("odd", (), (), (), "    while True:\n        pass")
    with pytest.raises(SpecError, match="cannot compile 'while True"):
        _llvm(odd)


def test_the_models_own_functions_vectorise_in_the_block_loops():
    """Zerlaut's transfer functions stay functions beside the kernel: the block loop calls their
    copies with the branch-free exp, so the loop over members still vectorises."""
    import re

    exp = SimulationExperiment(dynamics=Dynamics.from_db("ZerlautAdaptationFirstOrder"))
    exp.integration.step_size, exp.integration.duration = 0.01, 0.5
    plan = make_plan(exp)
    block, serial = (driver(plan.kernel, n).body for n in ("integrate_block", "integrate_serial"))
    assert "_vec_u_" in block and not re.search(r"(?<!_vec_)\bu_\w+\(", block)
    assert "_vec_" not in serial  # one member at a time: libm's exp, the scalar functions
    module = str(llvm.compile_kernel(plan.kernel)["integrate"].driver.module)
    assert re.search(r"<\d+ x double>", module)
