"""The numba backend: the generated kernel compiled to vectorised loops over members.

The kernel source of :mod:`brainspec.backends.codegen` (the same text the numpy backend runs) is
put into a module (see :func:`render_source`) whose functions are compiled with ``numba.njit``,
together with drivers specialised to the model (``integrate`` writes the recorded rows,
``integrate_stats`` keeps running statistics, ``integrate_serial`` runs one member): they call
``step`` once per member and time step.

Loop layout
    Nodes and batch members are flattened into ``M`` independent members. A batch runs in
    blocks of :data:`BLOCK` members, members innermost: a block's states, parameters and
    statistics live in one local array, row by row, and the inner loop steps every member of
    the block with straight-line code (``step`` and ``dfun`` are inlined, and :func:`exp` has
    no branches), which LLVM vectorises. Blocks run on a thread pool (the kernels release the
    GIL; :func:`run_blocks`), which compiles much faster than ``prange``. A run of fewer than
    :data:`SERIAL_BELOW` members calls ``integrate_serial``, one member at a time with its
    state in scalars. Networks step every node at every step in ``integrate_network``
    (``prange`` over batch members).
Time chunks and noise
    The run goes chunk by chunk (:func:`~brainspec.integrators.plan.time_chunks`); the state is
    carried between chunks in an array and the noise of each chunk is drawn on the host with
    :func:`~brainspec.integrators.plan.noise_increments`, so a seed gives the numpy backend's
    numbers.
Caching
    Compiled modules are kept in memory by ``kernel.key``. On disk, the module text is written
    once (atomically) to ``<root>/numba/<hash of the text>.py``, where ``<root>`` is
    ``$BRAINSPEC_CACHE_DIR``, else ``$XDG_CACHE_HOME/brainspec``, else ``~/.cache/brainspec``;
    it is imported from there, so numba's own cache (``cache=True``, in ``__pycache__`` beside
    it) spares the compilation in later processes. Where the directory cannot be written, the
    module is compiled in memory instead.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.simulate import make_plan
>>> d = Dynamics(state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
>>> round(float(simulate(make_plan(exp))[-1, 0, 0, 0]), 6)  # Heun: 0.905**10
0.368541
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import math
import os
import re
import sys
import tempfile
import threading
from pathlib import Path

import numba
import numpy as np
from llvmlite import ir
from numba import njit
from numba.core import types
from numba.extending import intrinsic

from brainspec.backends.codegen import NAMESPACE_NAMES, KernelSpec, kernel_source
from brainspec.integrators.plan import Recorder, RunPlan, noise_increments, time_chunks

__all__ = [
    "BLOCK",
    "NAME",
    "SERIAL_BELOW",
    "STATISTICS",
    "cache_dir",
    "compile_kernel",
    "namespace",
    "render_source",
    "run_blocks",
    "simulate",
    "simulate_stats",
    "vexp",
]

NAME = "numba"

_scalar = njit(cache=True, error_model="numpy")


# -- exp: branch-free, so that loops over members vectorise --------------------------------------
@intrinsic
def _as_float(typingctx, bits):
    """The float64 whose IEEE bits are the int64 ``bits`` (an LLVM bitcast: it vectorises)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@intrinsic
def _as_bits(typingctx, value):
    """The IEEE bits of the float64 ``value`` as an int64 (an LLVM bitcast: it vectorises)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


_INV_LN2 = 1.44269504088896338700e00
_LN2_HI, _LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10  # hi + lo = ln 2
_SHIFT = 6755399441055744.0  # 1.5 * 2**52: adding it rounds to an integer, kept in the low bits
_P1, _P2, _P3 = 1.66666666666666019037e-01, -2.77777777770155933842e-03, 6.61375632143793436117e-05
_P4, _P5 = -1.65339022054652515390e-06, 4.13813679705723846039e-08


@_scalar
def vexp(x):
    """``exp(x)`` for float64, within 1 ulp, with no branches (so a loop calling it vectorises).

    libm's ``exp`` is a scalar call that stops LLVM from vectorising a loop over members; this
    one is straight-line arithmetic (the block drivers' copy of the kernel calls it; one member
    at a time, libm's is faster). Method: Cody & Waite's range reduction, ``x = k ln2 + r``
    with ``k = round(x / ln2)``, ``|r| <= ln2 / 2`` and ``ln 2`` split into a part exact in
    products with ``k`` and a small rest; then ``exp(r) = 1 + 2r / (2 - R(r))`` (written as
    ``1 - ((lo - r c / (2 - c)) - hi)``, ``c = r - r**2 R(r**2)``) with the degree-5 Remez
    polynomial ``R`` and the constants of fdlibm's ``e_exp.c`` (Sun Microsystems, freely
    distributable). ``2**k`` is built from its bits, as two factors ``2**(k//2) * 2**(k - k//2)``
    so that results near overflow need no intermediate infinity and subnormal results round
    once. Beyond the range, the argument is held at -746 or 710 (giving 0 and inf); nan stays
    nan. Measured: at most 0.9 ulp from the exact value; about 90% of results equal libm's.
    """
    xc = x if x < 710.0 else 710.0
    xc = xc if xc > -746.0 else -746.0  # nan becomes 710 here and is given back at the end
    shifted = xc * _INV_LN2 + _SHIFT
    kf = shifted - _SHIFT  # round(x / ln2), ties to even
    k = _as_bits(shifted) - _as_bits(_SHIFT)
    hi = xc - kf * _LN2_HI
    lo = kf * _LN2_LO
    r = hi - lo
    rr = r * r
    c = r - rr * (_P1 + rr * (_P2 + rr * (_P3 + rr * (_P4 + rr * _P5))))
    y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi)
    half = k >> 1
    result = (y * _as_float((half + 1023) << 52)) * _as_float((k - half + 1023) << 52)
    return result if x == x else x + x


# -- the rest of the scalar namespace: numpy semantics on floats ---------------------------------
# math's functions compile faster than numpy's ufuncs and, under error_model="numpy", give the
# same values and the same nan for arguments out of their domain (log(-1), sqrt(-1), asin(2)).
exp, log, sqrt, sin, cos, tan = math.exp, math.log, math.sqrt, math.sin, math.cos, math.tan
tanh, sinh, cosh, arcsin, arccos = math.tanh, math.sinh, math.cosh, math.asin, math.acos
arctan, arctan2 = math.atan, math.atan2
floor, ceil, mod = np.floor, np.ceil, np.mod  # floats (math.floor gives ints), Python's mod sign
pi, nan = np.pi, np.nan
erf, erfc = math.erf, math.erfc


@_scalar
def abs_(x):
    """``abs(x)``."""
    return abs(x)


@_scalar
def sign(x):
    """numpy's ``sign``: -1, 0 or 1 (as floats), nan for nan."""
    if x > 0:
        return 1.0
    if x < 0:
        return -1.0
    if x == 0:
        return 0.0
    return np.nan


@_scalar
def heaviside(x, h0):
    """numpy's ``heaviside``: 0 below zero, ``h0`` at zero, 1 above, nan for nan."""
    if x < 0:
        return 0.0
    if x > 0:
        return 1.0
    if x == 0:
        return float(h0)
    return np.nan


@_scalar
def minimum(a, b):
    """numpy's ``minimum`` (nan if either is nan)."""
    return a if (a != a or a <= b) else b


@_scalar
def maximum(a, b):
    """numpy's ``maximum`` (nan if either is nan)."""
    return a if (a != a or a >= b) else b


@_scalar
def where(condition, a, b):
    """``a`` where ``condition`` holds, else ``b``."""
    return a if condition else b


@_scalar
def logical_and(a, b):
    """``a and b`` as a bool."""
    return bool(a) and bool(b)


@_scalar
def logical_or(a, b):
    """``a or b`` as a bool."""
    return bool(a) or bool(b)


@_scalar
def logical_not(a):
    """``not a``."""
    return not a


def namespace() -> dict:
    """The functions the generated source calls, for scalars inside compiled code."""
    scope = globals()
    return {name: scope[name] for name in NAMESPACE_NAMES}


# -- running blocks of members on threads ----------------------------------------------------------
#: members per block of the block kernels (a multiple of every SIMD width)
BLOCK = 64
#: batches of fewer members run ``integrate_serial`` (a block would be mostly padding)
SERIAL_BELOW = 16
#: the running statistics ``integrate_stats`` can keep (Welford's mean and M2, min, max)
STATISTICS = ("mean", "m2", "min", "max")

_POOL: dict = {}  # threads -> ThreadPoolExecutor, made on first use, dropped in forked children
_POOL_LOCK = threading.Lock()


def _pool(workers: int):
    """The module's thread pool of ``workers`` threads (started as they are needed)."""
    with _POOL_LOCK:
        if workers not in _POOL:
            from concurrent.futures import ThreadPoolExecutor

            for old in _POOL.values():
                old.shutdown(wait=False)
            _POOL.clear()
            _POOL[workers] = ThreadPoolExecutor(workers, thread_name_prefix="brainspec-numba")
        return _POOL[workers]


os.register_at_fork(after_in_child=_POOL.clear)  # a child has none of the parent's threads


def run_blocks(kernel, members: int, *args) -> None:
    """Run ``kernel(*args, b0, b1)`` over all ``ceil(members / BLOCK)`` blocks of members.

    The blocks are split into at most ``numba.config.NUMBA_NUM_THREADS`` contiguous shares;
    the calling thread runs the first and a thread pool the others (the kernels release the
    GIL). Every share is waited for; then the first error raised by any share is raised.
    """
    threads = max(1, int(numba.config.NUMBA_NUM_THREADS))
    n_blocks = -(-members // BLOCK)
    shares = max(1, min(threads, n_blocks))
    edges = [n_blocks * i // shares for i in range(shares + 1)]
    if shares == 1:
        kernel(*args, 0, n_blocks)
        return
    from concurrent.futures import wait

    pool = _pool(threads - 1)
    futures = [pool.submit(kernel, *args, edges[i], edges[i + 1]) for i in range(1, shares)]
    try:
        kernel(*args, edges[0], edges[1])
    finally:
        wait(futures)  # no thread may still write into the arrays when this returns
    for future in futures:
        future.result()


# -- the generated module ----------------------------------------------------------------------
def _backend_stamp() -> str:
    """Identifies this file and numba's version (stale kernels must not outlive a change here)."""
    try:
        text = Path(__file__).read_bytes()
    except OSError:  # pragma: no cover - zipped installs
        text = b""
    return f"numba {numba.__version__}, backend {hashlib.sha256(text).hexdigest()[:12]}"


#: kernel functions the drivers of single members use only (no copy for the block drivers)
_NOT_STEPPED = re.compile(r"outputs|coupling_pre|coupling_post|stimulus_\d+")


def _vector_kernel(source: str) -> str:
    """The functions ``step`` needs, renamed ``_vec_<name>`` and calling :func:`vexp` for
    ``exp``, for the block drivers (user names cannot start with ``_``; see codegen)."""
    chunks = re.split(r"^(?=def )", source, flags=re.MULTILINE)[1:]
    chunks = [c for c in chunks if not _NOT_STEPPED.fullmatch(re.match(r"def (\w+)", c)[1])]
    names = [re.match(r"def (\w+)", c)[1] for c in chunks]
    text = "".join(chunks)
    for name in names:
        text = re.sub(rf"\b{name}\(", f"_vec_{name}(", text)
    return re.sub(r"\bexp\(", "_vexp(", text)


def _names(kernel: KernelSpec) -> tuple[list[str], list[str], list[str], int]:
    """Local names of the states, parameters and inputs, and the number of noisy states."""
    prog = kernel.program
    return (
        [f"_s{i}" for i in range(len(prog.states))],
        [f"_p{i}" for i in range(len(prog.parameters))],
        [f"_c{i}" for i in range(len(prog.coupling_inputs))],
        len(kernel.noise_states),
    )


def _serial_driver(kernel: KernelSpec) -> list[str]:
    """``integrate_serial``: member by member, each member's state in scalars (for one member)."""
    states, params, inputs, n_noisy = _names(kernel)
    noise = [f"W[_i, {j}, _m]" for j in range(n_noisy)]
    results = [f"_r{i}" for i in range(len(states))]
    unpack = ", ".join(results) + ("," if len(results) == 1 else "")
    call = ", ".join([*states, *params, *inputs, "_n * dt", "dt", *noise])
    return [
        "@_njit(**_JIT)",
        "def integrate_serial(X, P, C, W, dt, start, count, n_transient, out):",
        '    """``integrate`` member by member, without threads or blocks (for one member)."""',
        "    for _m in range(X.shape[1]):",
        *(f"        {s} = X[{i}, _m]" for i, s in enumerate(states)),
        *(f"        {p} = P[{i}, _m]" for i, p in enumerate(params)),
        *(f"        {c} = C[{i}, _m]" for i, c in enumerate(inputs)),
        "        for _i in range(count):",
        "            _n = start + _i",
        f"            {unpack} = step({call})",
        *(f"            {s} = float({r})" for s, r in zip(states, results, strict=True)),
        "            _k = _n - n_transient",
        "            if _k >= 0:",
        *(f"                out[_k, {i}, _m] = {s}" for i, s in enumerate(states)),
        *(f"        X[{i}, _m] = {s}" for i, s in enumerate(states)),
        "",
    ]


def _block_driver(kernel: KernelSpec, stats: bool, kept=STATISTICS) -> list[str]:
    """``_integrate_block`` (rows) or ``_stats_block`` (statistics), and their entry points.
    With ``stats``, only the statistics ``kept`` are updated at each step (the others keep the
    values they come in with), so a sweep pays for what it asks.

    The block kernel integrates blocks ``b0 .. b1 - 1`` of ``BLOCK`` members. A block's rows
    (states, parameters, inputs and noise increments; with ``stats`` also the mean, M2, min and
    max of each state, and the first non-finite step and state) are ``Z[row * _B + j]`` of one
    local array: every access is a constant offset plus ``j``, the block size is a compile-time
    constant and the loop over ``j`` is straight-line, so LLVM vectorises the step. The work
    that differs between steps or members (noise, recording, statistics) has loops of its own.
    """
    states, params, inputs, n_noisy = _names(kernel)
    n, n_p, n_c = len(states), len(params), len(inputs)
    w0 = n + n_p + n_c  # first noise row
    a0 = w0 + n_noisy  # with stats: first mean row, then M2, min, max, and F, G
    f0 = a0 + 4 * n
    n_rows = f0 + 2 if stats else a0

    def z(row: int | str) -> str:
        return f"Z[{row} * _B + _j]" if row else "Z[_j]"

    name, entry = (
        ("_stats_block", "integrate_stats") if stats else ("_integrate_block", "integrate")
    )
    args = f"X, P, C, W, dt, start, count, n_transient, {'S, F, G' if stats else 'out'}"
    legend = [f"X {0}-{n - 1}"]
    for label, lo, hi in (("P", n, n + n_p), ("C", n + n_p, w0), ("W", w0, a0)):
        legend += [f"{label} {lo}-{hi - 1}"] if hi > lo else []
    if stats:
        legend += [f"S {a0}-{f0 - 1} (S[i, q] in row {a0} + {n} i + q)", f"F {f0}", f"G {f0 + 1}"]
    results = [f"_r{i}" for i in range(n)]
    unpack = ", ".join(results) + ("," if n == 1 else "")
    call = [*(z(r) for r in range(w0)), "_t", "dt", *(z(w0 + r) for r in range(n_noisy))]
    call_lines = [
        "                    " + ", ".join(call[i : i + 4]) + "," for i in range(0, len(call), 4)
    ]

    def load(array: str, first: int, count: int) -> list[str]:
        if not count:
            return []
        return [
            f"            for _q in range({count}):",
            f"                {z(f'({first} + _q)' if first else '_q')} = {array}[_q, _m]",
        ]

    lines = [
        "@_njit(nogil=True, **_JIT)",
        f"def {name}({args}, b0, b1):",
        f'    """Blocks ``b0 .. b1 - 1`` of ``{entry}``, ``_B`` members each, members innermost.',
        "",
        "    ``Z[row * _B + j]`` holds row ``row`` of the block's member ``j``; rows:",
        f"    {', '.join(legend)}.",
        "    The last block is padded with copies of its last member (never written out).",
        '    """',
        "    _M = X.shape[1]",
        f"    Z = _np.zeros({n_rows} * _B)",
        "    for _b in range(b0, b1):",
        "        _m0 = _b * _B",
        "        _nj = min(_B, _M - _m0)",
        "        for _j in range(_B):",
        "            _m = _m0 + min(_j, _nj - 1)",
        *load("X", 0, n),
        *load("P", n, n_p),
        *load("C", n + n_p, n_c),
    ]
    if stats:
        lines += [
            f"            for _q in range({4 * n}):",
            f"                {z(f'({a0} + _q)')} = S[_q // {n}, _q % {n}, _m]",
            f"            {z(f0)} = F[_m]",
            f"            {z(f0 + 1)} = G[_m]",
        ]
    lines += [
        "        for _i in range(count):",
        "            _n = start + _i",
        "            _t = _n * dt",
        "            _k = _n - n_transient",
    ]
    if n_noisy:
        lines += [
            f"            for _q in range({n_noisy}):",
            "                for _j in range(_nj):",
            f"                    {z(f'({w0} + _q)')} = W[_i, _q, _m0 + _j]",
        ]
    lines += [
        "            for _j in range(_B):",
        f"                {unpack} = _vec_step(",
        *call_lines,
        "                )",
        *(f"                {z(r)} = {res}" for r, res in enumerate(results)),
        "            if _k >= 0:",
    ]
    if stats:
        mean, m2, lo, hi = (z(f"({a0 + i * n} + _q)") for i in range(4))
        welford = [
            f"                        _d = _x - {mean}",
            f"                        _a = {mean} + _d * _w",
            f"                        {mean} = _a",
            *([f"                        {m2} = {m2} + _d * (_x - _a)"] if "m2" in kept else []),
        ]
        lines += [
            *(
                ["                _w = 1.0 / (_k + 1)  # the weight of step _k in the running mean"]
                if "mean" in kept
                else []
            ),
            f"                for _q in range({n}):",
            "                    for _j in range(_B):",
            f"                        _x = {z('_q')}",
            *(welford if "mean" in kept else []),
            *(
                [
                    f"                        _v = {lo}",
                    f"                        {lo} = _x if _x < _v else _v",
                ]
                if "min" in kept
                else []
            ),
            *(
                [
                    f"                        _v = {hi}",
                    f"                        {hi} = _x if _x > _v else _v",
                ]
                if "max" in kept
                else []
            ),
            f"                        _bad = ({z(f0)} < 0) & (not abs(_x) < _np.inf)",
            f"                        {z(f0)} = _k if _bad else {z(f0)}",
            f"                        {z(f0 + 1)} = _q if _bad else {z(f0 + 1)}",
        ]
    else:
        lines += [
            f"                for _q in range({n}):",
            "                    for _j in range(_nj):",
            f"                        out[_k, _q, _m0 + _j] = {z('_q')}",
        ]
    lines += [
        "        for _j in range(_nj):",
        f"            for _q in range({n}):",
        f"                X[_q, _m0 + _j] = {z('_q')}",
    ]
    if stats:
        lines += [
            f"            for _q in range({4 * n}):",
            f"                S[_q // {n}, _q % {n}, _m0 + _j] = {z(f'({a0} + _q)')}",
            f"            F[_m0 + _j] = int({z(f0)})",
            f"            G[_m0 + _j] = int({z(f0 + 1)})",
        ]
    doc = (
        [
            '    """Running statistics of the recorded steps per member and state (Welford\'s',
            "    mean in S[0] and M2 in S[1], the min in S[2], the max in S[3]); ``F`` notes the",
            "    first recorded step where a member became non-finite (``-1``: none yet) and ``G``",
            '    the state. Arguments as for ``integrate``, with ``S, F, G`` for ``out``."""',
        ]
        if stats
        else [
            '    """Steps ``start .. start + count - 1`` of every member, in blocks on threads.',
            "",
            "    ``X`` (n_states, M) is the current state, updated in place; ``P``",
            "    (n_parameters, M), ``C`` (n_inputs, M) and ``W`` (count, n_noisy, M), the chunk's",
            "    noise increments.",
            "    The state after step ``n >= n_transient`` goes to ``out[n - n_transient]``.",
            '    """',
        ]
    )
    lines += [
        "",
        "",
        f"def {entry}({args}):",
        *doc,
        f"    _run_blocks({name}, X.shape[1], {args})",
        "",
    ]
    return lines


def _network_driver(kernel: KernelSpec) -> list[str]:
    """``integrate_network``: members in parallel, time inside, every node coupled per step."""
    prog, cp = kernel.program, kernel.coupling
    n_states, n_params = len(prog.states), len(prog.parameters)
    n_inputs = len(prog.coupling_inputs)
    lines = [
        "@_njit(parallel=True, **_JIT)",
        "def integrate_network(X, P, C, W, H, dt, start, count, n_transient, out, sources, weights,",
        "                      delays, indptr, CP, SP, SW):",
        '    """Networks: ``X`` (n_states, N, B), ``H`` (B, horizon, n_history, N) the ring buffer',
        "    of the coupling variables (kept between chunks); coupling from the history, computed",
        '    once per step and held over its stages; then every node steps."""',
        "    _N = X.shape[1]",
        "    _L = H.shape[1]",
        "    for _b in _prange(X.shape[2]):",
        "        _X = X[:, :, _b].copy()",
        "        _Y = _X.copy()",
        f"        _C = _np.empty(({max(n_inputs, 1)}, _N))",
        "        for _i in range(count):",
        "            _n = start + _i",
        "            _t = _n * dt",
        "            _pos = _n % _L",
    ]
    rows = cp.history_states if cp is not None else ()
    lines += [f"            H[_b, _pos, {r}, :] = _X[{s}, :]" for r, s in enumerate(rows)]
    lines += [f"            _C[{k}, :] = C[{k}, :, _b]" for k in range(n_inputs)]
    if cp is not None:
        cpar = [f"CP[{i}, _b]" for i in range(len(cp.parameters))]
        nodes = [] if "N" in cp.parameters else ["float(_N)"]
        for term, target in zip(cp.terms, cp.targets, strict=True):
            args = [
                f"_X[{s}, _node]" if side == "i" else f"H[_b, _row, {rows.index(s)}, _j]"
                for s, side in term
            ]
            lines += [
                "            for _node in range(_N):",
                "                _acc = 0.0",
                "                for _e in range(indptr[_node], indptr[_node + 1]):",
                "                    _j = sources[_e]",
                "                    _row = (_n - delays[_e, _b]) % _L",
                f"                    _acc += weights[_e] * coupling_pre({', '.join(args + cpar)})",
                f"                _C[{target}, _node] += coupling_post({', '.join(['_acc', *cpar, *nodes])})",
            ]
    offset = 0
    for k, stim in enumerate(kernel.stimuli):
        spar = [f"SP[{offset + i}, _b]" for i in range(len(stim.parameters))]
        offset += len(stim.parameters)
        lines += [
            f"            _v = stimulus_{k}({', '.join(['_t', *spar])})",
            f"            _C[{stim.target}, :] += _v * SW[{k}, :]",
        ]
    states = [f"_X[{i}, _node]" for i in range(n_states)]
    params = [f"P[{i}, _node, _b]" for i in range(n_params)]
    inputs = [f"_C[{k}, _node]" for k in range(n_inputs)]
    noise = [f"W[_i, {j}, _node, _b]" for j in range(len(kernel.noise_states))]
    results = [f"_r{i}" for i in range(n_states)]
    unpack = ", ".join(results) + ("," if n_states == 1 else "")
    lines += [
        "            for _node in range(_N):",
        f"                {unpack} = step({', '.join([*states, *params, *inputs, '_t', 'dt', *noise])})",
        *(f"                _Y[{i}, _node] = float({r})" for i, r in enumerate(results)),
        "            _X, _Y = _Y, _X",
        "            _k = _n - n_transient",
        "            if _k >= 0:",
        "                out[_k, :, :, _b] = _X",
        "        X[:, :, _b] = _X",
        "",
    ]
    return lines


def render_source(kernel: KernelSpec, statistics=STATISTICS) -> str:
    """The full generated numba module for ``kernel``: the kernel functions and the drivers
    (``integrate_stats`` keeping the running ``statistics``, a subset of :data:`STATISTICS`).

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> from brainspec.lower import lower
    >>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
    >>> text = render_source(KernelSpec(lower(d), "Euler"))
    >>> "def integrate(X, P, C, W, dt, start, count, n_transient, out):" in text
    True
    """
    prog = kernel.program
    names = ", ".join(NAMESPACE_NAMES)
    network = kernel.coupling is not None or bool(kernel.stimuli)
    header = [
        f'"""brainspec numba kernel: program {prog.name}, method {kernel.method}, noise '
        f'{kernel.noise} (generated by brainspec.backends.numba; do not edit)."""',
        f"# {_backend_stamp()}",
        "import numpy as _np",
        "from numba import njit as _njit",
        *(["from numba import prange as _prange"] if network else []),
        "",
        f"from brainspec.backends.numba import {names}  # noqa: F401",
        "from brainspec.backends.numba import run_blocks as _run_blocks",
        "from brainspec.backends.numba import vexp as _vexp",
        "",
        f"_B = {BLOCK}  # members per block (brainspec.backends.numba.BLOCK)",
        "# numba caches functions defined in files only",
        '_JIT = {"cache": "__file__" in globals(), "error_model": "numpy"}',
        '_INLINE = {**_JIT, "inline": "always"}  # into the block drivers, so that loops vectorise',
        "",
    ]
    source = kernel_source(kernel)
    body = re.sub(r"^def ", "@_njit(**_JIT)\ndef ", source, flags=re.MULTILINE)
    vector = [
        "# -- for the block drivers: the step again, inlined, with the branch-free exp (vexp),",
        "# so that the loop over a block's members vectorises",
        re.sub(r"^def ", "@_njit(**_INLINE)\ndef ", _vector_kernel(source), flags=re.MULTILINE),
    ]
    drivers = [*_serial_driver(kernel), *vector, *_block_driver(kernel, stats=False)]
    drivers += _block_driver(kernel, stats=True, kept=statistics)
    if network:
        drivers += _network_driver(kernel)
    return "\n".join([*header, body, *drivers]).rstrip() + "\n"


def cache_dir() -> Path:
    """Where generated modules are written: ``<root>/numba`` (see the module docstring)."""
    root = os.environ.get("BRAINSPEC_CACHE_DIR")
    if not root:
        base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
        root = Path(base) / "brainspec"
    return Path(root) / "numba"


def _write_once(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` unless it holds it already, atomically (temp file + rename)."""
    with contextlib.suppress(OSError, UnicodeDecodeError):
        if path.read_text(encoding="utf-8") == text:
            return  # unchanged, so numba's cache (stamped by the file's mtime) stays valid
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}-", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _load(text: str) -> dict:
    """Import the module ``text`` from the disk cache (or, failing that, from memory)."""
    name = f"brainspec_numba_{hashlib.sha256(text.encode()).hexdigest()[:32]}"
    if name in sys.modules:
        return vars(sys.modules[name])
    path = cache_dir() / f"{name}.py"
    try:
        _write_once(path, text)
    except OSError:
        scope = {"__name__": name}
        exec(compile(text, f"<brainspec numba {name}>", "exec"), scope)  # our generated code
        return scope
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return vars(module)


_CACHE: dict[str, dict] = {}


def compile_kernel(kernel: KernelSpec, statistics=STATISTICS) -> dict:
    """The generated module's namespace for ``kernel`` (``integrate``, ``step``, ``dfun`` ...;
    ``integrate_stats`` keeping ``statistics``).

    Functions compile on their first call (or load from numba's disk cache).
    """
    statistics = tuple(s for s in STATISTICS if s in statistics)
    key = f"{kernel.key}:{','.join(statistics)}"
    if key not in _CACHE:
        _CACHE[key] = _load(render_source(kernel, statistics))
    return _CACHE[key]


def _flat(values: np.ndarray, members: int) -> np.ndarray:
    """``(n, n_nodes, n_batch)`` as a C-contiguous float64 ``(n, members)`` array."""
    return np.ascontiguousarray(values, dtype=np.float64).reshape(values.shape[0], members)


def _simulate_network(plan: RunPlan) -> np.ndarray:
    """Integrate a coupled network (or stimulated nodes) with ``integrate_network``."""
    net = plan.network
    integrate = compile_kernel(plan.kernel)["integrate_network"]
    f64 = np.float64
    X = np.ascontiguousarray(plan.x0, dtype=f64).copy()
    P = np.ascontiguousarray(plan.params, dtype=f64)
    C = np.ascontiguousarray(plan.inputs, dtype=f64)
    rows = plan.kernel.coupling.history_states if plan.kernel.coupling is not None else ()
    batch = plan.batch_shape[1]
    H = np.empty((batch, net.horizon, max(len(rows), 1), net.n_nodes))
    for r, s in enumerate(rows):
        H[:, :, r, :] = plan.x0[s].T[:, None, :]  # history before 0: the initial state
    SP = np.concatenate([*net.stimulus_params, np.zeros((0, batch))])
    SW = np.ascontiguousarray(net.stimulus_weights, dtype=f64).reshape(-1, net.n_nodes)
    recorder = Recorder(plan)
    rng = plan.rng() if plan.sigma is not None else None
    W = np.zeros((0, 0, net.n_nodes, batch))
    dt = float(plan.dt)
    for start, count in time_chunks(plan):
        skip, out = recorder.rows(start, count)
        if rng is not None:
            W = np.ascontiguousarray(noise_increments(rng, count, plan.sigma, dt), dtype=f64)
        integrate(
            X,
            P,
            C,
            W,
            H,
            dt,
            int(start),
            int(count),
            int(start + skip),  # the driver writes step n to out[n - start - skip]
            out,
            net.sources,
            np.ascontiguousarray(net.weights, dtype=f64),
            net.delays,
            net.indptr,
            np.ascontiguousarray(net.coupling_params, dtype=f64),
            np.ascontiguousarray(SP, dtype=f64),
            SW,
        )
        recorder.done(start, skip, out)
    return recorder.trace


def simulate_stats(plan: RunPlan, statistics=STATISTICS) -> dict[str, np.ndarray]:
    """Integrate ``plan`` keeping only running statistics of the recorded steps, in the kernel.

    Returns ``mean``, ``m2`` (sum of squared deviations), ``min``, ``max`` and ``final``, each
    ``(n_states, n_nodes, n_batch)``, and ``bad_row`` / ``bad_state`` per member (``-1``: finite).
    Only the ``statistics`` asked for are computed (``m2`` needs ``mean``); the others come back
    as their starting values (0, inf, -inf).
    """
    unknown = set(statistics) - set(STATISTICS)
    if unknown or ("m2" in statistics and "mean" not in statistics):
        raise ValueError(f"statistics must be a subset of {STATISTICS} (m2 with mean)")
    if plan.network is not None:
        raise ValueError("networks keep their statistics through plan.sink")
    n_states = plan.x0.shape[0]
    members = int(np.prod(plan.batch_shape))
    integrate = compile_kernel(plan.kernel, statistics)["integrate_stats"]
    X = _flat(plan.x0, members).copy()
    P, C = _flat(plan.params, members), _flat(plan.inputs, members)
    S = np.zeros((4, n_states, members))
    S[2], S[3] = np.inf, -np.inf
    F, G = np.full(members, -1, dtype=np.int64), np.zeros(members, dtype=np.int64)
    rng = plan.rng() if plan.sigma is not None else None
    W = np.zeros((0, 0, members))
    dt = float(plan.dt)
    for start, count in time_chunks(plan):
        if rng is not None:
            W = noise_increments(rng, count, plan.sigma, dt)
            W = np.ascontiguousarray(W, dtype=np.float64).reshape(count, -1, members)
        integrate(X, P, C, W, dt, int(start), int(count), int(plan.n_transient), S, F, G)
    shape = (n_states, *plan.batch_shape)
    out = {k: S[i].reshape(shape) for i, k in enumerate(("mean", "m2", "min", "max"))}
    out["final"] = X.reshape(shape)
    out["bad_row"], out["bad_state"] = F.reshape(plan.batch_shape), G.reshape(plan.batch_shape)
    return out


def simulate(plan: RunPlan) -> np.ndarray:
    """Integrate ``plan``; return the trace ``(n_records, n_states, n_nodes, n_batch)``."""
    if plan.network is not None:
        return _simulate_network(plan)
    n_states = plan.x0.shape[0]
    members = int(np.prod(plan.batch_shape))
    integrate = compile_kernel(plan.kernel)[
        "integrate" if members >= SERIAL_BELOW else "integrate_serial"
    ]
    X = _flat(plan.x0, members).copy()
    P, C = _flat(plan.params, members), _flat(plan.inputs, members)
    recorder = Recorder(plan)
    rng = plan.rng() if plan.sigma is not None else None
    W = np.zeros((0, 0, members))
    dt = float(plan.dt)
    for start, count in time_chunks(plan):
        skip, out = recorder.rows(start, count)
        if rng is not None:
            W = noise_increments(rng, count, plan.sigma, dt)
            W = np.ascontiguousarray(W, dtype=np.float64).reshape(count, -1, members)
        rows = out.reshape(len(out), n_states, members)  # a view: out is C-contiguous
        integrate(X, P, C, W, dt, int(start), int(count), int(start + skip), rows)
        recorder.done(start, skip, out)
    return recorder.trace
