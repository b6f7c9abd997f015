"""The numpy backend: the reference. Vectorised over nodes and batch members, stepped in Python.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> d = Dynamics(state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
>>> x = float(exp.run("numpy").integration.data[-1, 0])
>>> abs(x - (1 - 0.1 + 0.1**2 / 2) ** 10) < 1e-15  # Heun's growth factor per step
True
"""

from __future__ import annotations

import numpy as np
import sympy

from brainspec.backends.array_network import ArrayOps, NetworkStep, initial_history
from brainspec.lower.draws import noise_increments
from brainspec.lower.kernel import KernelPrinter, kernel_source
from brainspec.lower.plan import Recorder, RunPlan, time_chunks
from brainspec.lower.program import Temporary, structure_key

__all__ = [
    "NAME",
    "compile_kernel",
    "namespace",
    "network_step",
    "render_source",
    "scalar_namespace",
    "simulate",
    "vectorised",
]

NAME = "numpy"


def namespace() -> dict:
    """The functions the generated source calls, for numpy arrays."""
    from scipy import special

    return {
        "exp": np.exp, "log": np.log, "sqrt": np.sqrt, "sin": np.sin, "cos": np.cos,
        "tan": np.tan, "tanh": np.tanh, "sinh": np.sinh, "cosh": np.cosh, "arcsin": np.arcsin,
        "arccos": np.arccos, "arctan": np.arctan, "arctan2": np.arctan2, "abs_": np.abs,
        "sign": np.sign, "heaviside": np.heaviside, "floor": np.floor, "ceil": np.ceil,
        "minimum": np.minimum, "maximum": np.maximum, "where": np.where,
        "logical_and": np.logical_and, "logical_or": np.logical_or,
        "logical_not": np.logical_not, "mod": np.mod, "pi": np.pi, "nan": np.nan,
        "erf": special.erf, "erfc": special.erfc,
    }  # fmt: skip


def _sign(x):
    return (x > 0) - (x < 0) if x == x else x


def _heaviside(x, h0):
    return h0 if x == 0 else (1.0 if x > 0 else (0.0 if x < 0 else x))


def scalar_namespace() -> dict:
    """The same names for plain Python floats (numpy's NaN rules for minimum and maximum).

    A one-member run steps in floats, several times faster than numpy on 1-element arrays; a
    float error Python raises (overflow, division by zero, math domain) sends the run back to
    the array path, whose numbers (inf, nan) the finiteness check then reports.
    """
    import math

    return {
        "exp": math.exp, "log": math.log, "sqrt": math.sqrt, "sin": math.sin, "cos": math.cos,
        "tan": math.tan, "tanh": math.tanh, "sinh": math.sinh, "cosh": math.cosh,
        "arcsin": math.asin, "arccos": math.acos, "arctan": math.atan, "arctan2": math.atan2,
        "abs_": abs, "sign": _sign, "heaviside": _heaviside, "floor": math.floor,
        "ceil": math.ceil, "minimum": lambda a, b: a if (a <= b or a != a) else b,
        "maximum": lambda a, b: a if (a >= b or a != a) else b,
        "where": lambda c, a, b: a if c else b, "logical_and": lambda a, b: bool(a and b),
        "logical_or": lambda a, b: bool(a or b), "logical_not": lambda a: not a,
        "mod": lambda a, b: a % b, "pi": math.pi, "nan": math.nan, "erf": math.erf,
        "erfc": math.erfc,
    }  # fmt: skip


_CACHE: dict[str, dict] = {}
_SCALAR_CACHE: dict[str, dict] = {}
_FUNCTIONS: dict[str, object] = {}
#: how many compiled expression functions are kept (oldest dropped first)
MAX_FUNCTIONS = 128


def vectorised(symbols, exprs):
    """``f(*values) -> tuple``: the numpy values of the sympy ``exprs`` at ``symbols = values``.

    They are printed as the kernels are (:class:`~brainspec.lower.kernel.KernelPrinter`) and
    run in the same namespace, so ``where``, ``mod``, ``heaviside``, ``min`` or a piecewise
    definition mean the same in the phase-plane analysis and the continuation as in a run;
    common subexpressions are computed once. Cached by the expressions.

    Examples
    --------
    >>> x, y = sympy.symbols("x y")
    >>> f = vectorised((x, y), [sympy.Heaviside(x - 1) * y, sympy.Mod(x, 3)])
    >>> [v.tolist() for v in f(np.array([0.0, 1.0, 4.0]), 2.0)]
    [[0.0, 1.0, 2.0], [0.0, 1.0, 1.0]]
    """
    symbols, exprs = tuple(symbols), tuple(sympy.sympify(e) for e in exprs)
    key = structure_key((symbols, exprs))
    if key not in _FUNCTIONS:
        if len(_FUNCTIONS) >= MAX_FUNCTIONS:
            _FUNCTIONS.pop(next(iter(_FUNCTIONS)))
        temps, reduced = sympy.cse(list(exprs), symbols=sympy.numbered_symbols("_e", cls=Temporary))
        printer = KernelPrinter()
        lines = [f"def f({', '.join(printer.doprint(s) for s in symbols)}):"]
        lines += [f"    {printer.doprint(t)} = {printer.doprint(e)}" for t, e in temps]
        lines.append(f"    return ({''.join(printer.doprint(e) + ', ' for e in reduced)})")
        scope = namespace()
        exec(compile("\n".join(lines), f"<brainspec numpy function {key}>", "exec"), scope)
        _FUNCTIONS[key] = scope["f"]
    return _FUNCTIONS[key]


def _compile_scalar(kernel) -> dict:
    if kernel.key not in _SCALAR_CACHE:
        scope = scalar_namespace()
        code = compile(kernel_source(kernel), f"<brainspec scalar kernel {kernel.key}>", "exec")
        exec(code, scope)  # our own generated code
        _SCALAR_CACHE[kernel.key] = scope
    return _SCALAR_CACHE[kernel.key]


def _simulate_scalar(plan: RunPlan) -> np.ndarray | None:
    """One member, no network: the generated step on Python floats (raises ArithmeticError or
    ValueError where numpy would give inf or nan)."""
    step = _compile_scalar(plan.kernel)["step"]
    X = tuple(float(v) for v in plan.x0.ravel())
    rest = [float(v) for v in plan.params.ravel()] + [float(v) for v in plan.inputs.ravel()]
    recorder = Recorder(plan)
    rng = plan.rng() if plan.sigma is not None else None
    dt = plan.dt
    for start, count in time_chunks(plan):
        skip, out = recorder.rows(start, count)
        W = (
            noise_increments(rng, count, plan.sigma, dt).reshape(count, -1).tolist()
            if rng
            else None
        )
        rows = []
        for i in range(count):
            X = step(*X, *rest, (start + i) * dt, dt, *(W[i] if W else ()))
            rows.append(X)
        out[...] = np.array(rows[skip:], dtype=float).reshape(out.shape)
        recorder.done(start, skip, out)
    return recorder.trace


def render_source(kernel) -> str:
    """The source the numpy backend executes: the generated kernel, stepped by :func:`simulate`."""
    header = (
        "# numpy backend: every name below is a numpy ufunc; arrays are (nodes, batch).\n"
        "# simulate() calls step() once per time step and records the state after it.\n"
    )
    return header + kernel_source(kernel)


def compile_kernel(kernel) -> dict:
    """The generated functions of a kernel spec, executed in the numpy namespace (cached)."""
    if kernel.key not in _CACHE:
        scope = namespace()
        exec(
            compile(kernel_source(kernel), f"<brainspec numpy kernel {kernel.key}>", "exec"),
            scope,
        )
        _CACHE[kernel.key] = scope
    return _CACHE[kernel.key]


def _set_history(H: np.ndarray, pos: int, values: list[np.ndarray]) -> np.ndarray:
    for r, v in enumerate(values):
        H[pos, r] = v
    return H


def network_step(plan: RunPlan, scope: dict) -> NetworkStep:
    """The coupling and stimuli of ``plan`` for numpy arrays (the edges summed per target by a
    sparse matrix product); see :mod:`brainspec.backends.array_network`."""
    from scipy import sparse

    net = plan.network
    # S @ (pre values per edge): S sums each target's incoming edges, weighted
    S = sparse.csr_matrix(
        (net.weights, (net.targets, np.arange(net.targets.size))),
        shape=(net.n_nodes, net.targets.size),
    )
    return NetworkStep.of(
        ArrayOps(np.broadcast_to, _set_history, S.__matmul__),
        plan.kernel,
        scope,
        targets=net.targets,
        sources=net.sources,
        delays=net.delays,
        coupling_params=net.coupling_params,
        stimulus_params=net.stimulus_params,
        stimulus_weights=net.stimulus_weights,
        n_nodes=net.n_nodes,
        horizon=net.horizon,
        fractions=net.fractions,
    )


def simulate(plan: RunPlan) -> np.ndarray | None:
    """Integrate ``plan``; return the trace ``(n_records, n_states, n_nodes, n_batch)`` (or
    None when ``plan.sink`` received the rows chunk by chunk)."""
    if plan.network is None and plan.x0.size == plan.x0.shape[0]:
        try:
            return _simulate_scalar(plan)
        except (ArithmeticError, ValueError):
            pass  # the array path below gives numpy's inf and nan
    scope = compile_kernel(plan.kernel)
    step = scope["step"]
    n_states = plan.x0.shape[0]
    X = [plan.x0[i].astype(float, copy=True) for i in range(n_states)]
    params = list(plan.params)
    base = inputs = list(plan.inputs)
    network = network_step(plan, scope) if plan.network is not None else None
    H = initial_history(plan) if network is not None else None
    recorder = Recorder(plan)
    rng = plan.rng() if plan.sigma is not None else None
    dt = plan.dt
    with np.errstate(all="ignore"):
        for start, count in time_chunks(plan):
            skip, out = recorder.rows(start, count)
            W = noise_increments(rng, count, plan.sigma, dt) if rng is not None else None
            for i in range(count):
                n = start + i
                noise = W[i] if W is not None else ()
                if network is not None:
                    inputs, H = network.inputs(X, H, n, n * dt, base)
                X = step(*X, *params, *inputs, n * dt, dt, *noise)
                if i >= skip:
                    for s in range(n_states):
                        out[i - skip, s] = X[s]
            recorder.done(start, skip, out)
    return recorder.trace
