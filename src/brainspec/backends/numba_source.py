"""The source of the generated numba module: the kernel functions and the drivers.

:func:`render_source` writes, for one :class:`~brainspec.lower.kernel.KernelSpec`, the
module that :mod:`brainspec.backends.numba` imports and numba compiles: the kernel functions of
:mod:`brainspec.lower.kernel`, ``integrate_serial`` (one member, scalars),
``integrate`` and ``integrate_stats`` (members innermost in blocks of :data:`BLOCK`, on threads,
with the step written out in the loop over a block's members and calling the branch-free
:func:`~brainspec.backends.numba.vexp`; see :func:`~brainspec.backends.inline.inlined_call`) and, for networks,
``integrate_network``. Its names come from :mod:`brainspec.backends.numba`,
which this module does not import.

Examples
--------
>>> from brainspec import Dynamics
>>> from brainspec.lower.program import lower
>>> text = render_source(KernelSpec(lower(Dynamics(state_variables={"x": {"equation": "-x"}})),
...                                 "Euler"))
>>> "def integrate_serial(X, P, C, W, dt, start, count, n_transient, out):" in text
True
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import numba

from brainspec.backends.inline import inlined_call
from brainspec.backends.members import STATISTICS
from brainspec.lower.kernel import NAMESPACE_NAMES, KernelSpec, kernel_source

__all__ = ["BLOCK", "STATISTICS", "render_source"]

#: members per block of the block kernels (a multiple of every SIMD width)
BLOCK = 64


def _backend_stamp() -> str:
    """Identifies numba's version and the backend's two files (this one writes the module, the
    other defines what it calls): stale kernels must not outlive a change to either."""
    digest = hashlib.sha256()
    for path in (Path(__file__), Path(__file__).with_name("numba.py")):
        try:
            digest.update(path.read_bytes())
        except OSError:  # pragma: no cover - zipped installs
            pass
    return f"numba {numba.__version__}, backend {digest.hexdigest()[:12]}"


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


def _still_called(vector_source: str, code: str) -> str:
    """The functions of ``vector_source`` that ``code`` calls, with those they call."""
    chunks = {
        re.match(r"def (\w+)", c)[1]: c
        for c in re.split(r"^(?=def )", vector_source, flags=re.MULTILINE)[1:]
    }
    needed, todo = set(), [code]
    while todo:
        text = todo.pop()
        for name, chunk in chunks.items():
            if name not in needed and re.search(rf"\b{name}\(", text):
                needed.add(name)
                todo.append(chunk)
    return "".join(chunk for name, chunk in chunks.items() if name in needed)


#: CPython calls a function with more positional arguments than this through ``*args``
#: (CALL_FUNCTION_EX), which numba cannot inline
_MOST_INLINED_ARGUMENTS = 30


def _decorate_vector_kernel(text: str) -> str:
    """``@_njit(**_INLINE)`` on each function of the vector kernel, numba-inlined so that the
    block loops vectorise; a function of more than :data:`_MOST_INLINED_ARGUMENTS` arguments
    can only be called, so it gets ``@_njit(**_JIT)`` (LLVM may still inline it)."""

    def decorate(match: re.Match) -> str:
        arguments = [a for a in match["args"].split(",") if a.strip()]
        jit = "_INLINE" if len(arguments) <= _MOST_INLINED_ARGUMENTS else "_JIT"
        return f"@_njit(**{jit})\n{match[0]}"

    return re.sub(r"^def \w+\((?P<args>[^)]*)\):", decorate, text, flags=re.MULTILINE)


def _names(kernel: KernelSpec) -> tuple[list[str], list[str], list[str], int]:
    """Local names of the states, parameters and inputs, and the number of noisy states."""
    prog = kernel.program
    return (
        [f"_s{i}" for i in range(len(prog.states))],
        [f"_p{i}" for i in range(len(prog.parameters))],
        [f"_c{i}" for i in range(len(prog.coupling_inputs))],
        len(kernel.noise_states),
    )


def _serial_driver(kernel: KernelSpec, source: str) -> list[str]:
    """``integrate_serial``: member by member, each member's state in scalars (for one member),
    with the step of ``source`` written out (one function to compile, not three)."""
    states, params, inputs, n_noisy = _names(kernel)
    noise = [f"W[_i, {j}, _m]" for j in range(n_noisy)]
    step = inlined_call(source, "step", [*states, *params, *inputs, "_n * dt", "dt", *noise],
                        [f"_r{i}" for i in range(len(states))])  # fmt: skip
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
        *(f"            {statement}" for statement in step),
        *(f"            {s} = float(_r{i})" for i, s in enumerate(states)),
        "            _k = _n - n_transient",
        "            if _k >= 0:",
        *(f"                out[_k, {i}, _m] = {s}" for i, s in enumerate(states)),
        *(f"        X[{i}, _m] = {s}" for i, s in enumerate(states)),
        "",
    ]


def _block_driver(
    kernel: KernelSpec, vector_source: str, stats: bool, kept=STATISTICS
) -> list[str]:
    """``_integrate_block`` (rows) or ``_stats_block`` (statistics), and their entry points,
    with the step of ``vector_source`` (see :func:`_vector_kernel`) written out in the loop.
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
    call = [*(z(r) for r in range(w0)), "_t", "dt", *(z(w0 + r) for r in range(n_noisy))]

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
            f"            {z(f0)} = F[_m] if F[_m] >= 0 else _np.inf  # inf: finite so far",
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
    step = inlined_call(vector_source, "_vec_step", call, results)
    lines += [
        "            for _j in range(_B):  # the step of every member of the block, inlined",
        *(f"                {statement}" for statement in step),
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
            # the first non-finite step as a running min (a select and a min: it vectorises)
            "                        _f = _np.inf if abs(_x) < _np.inf else _k",
            f"                        {z(f0 + 1)} = _q if _f < {z(f0)} else {z(f0 + 1)}",
            f"                        {z(f0)} = min({z(f0)}, _f)",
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
            f"            F[_m0 + _j] = int({z(f0)}) if {z(f0)} < _np.inf else -1",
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
        '    """Networks: ``X`` (n_states, N, B), ``H`` (B, n_history, N, horizon) the ring buffer',
        "    of the coupling variables (kept between chunks); coupling from the history, computed",
        '    once per step and held over its stages; then every node steps."""',
        "    _N = X.shape[1]",
        "    _L = H.shape[3]",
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
    lines += [f"            H[_b, {r}, :, _pos] = _X[{s}, :]" for r, s in enumerate(rows)]
    lines += [f"            _C[{k}, :] = C[{k}, :, _b]" for k in range(n_inputs)]
    if cp is not None:
        cpar = [f"CP[{i}, _b]" for i in range(len(cp.parameters))]
        nodes = [] if "N" in cp.parameters else ["float(_N)"]
        for term, target in zip(cp.terms, cp.targets, strict=True):
            args = [
                f"_X[{s}, _node]" if side == "i" else f"H[_b, {rows.index(s)}, _j, _row]"
                for s, side in term
            ]
            lines += [
                "            for _node in range(_N):",
                "                _acc = 0.0",
                "                for _e in range(indptr[_node], indptr[_node + 1]):",
                "                    _j = sources[_e]",
                "                    _row = _pos - delays[_e, _b]  # (n - delay) % L",
                "                    _row = _row + _L if _row < 0 else _row",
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
    >>> from brainspec.lower.program import lower
    >>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
    >>> text = render_source(KernelSpec(lower(d), "Euler"))
    >>> "def integrate(X, P, C, W, dt, start, count, n_transient, out):" in text
    True
    """
    names = ", ".join(NAMESPACE_NAMES)
    network = kernel.coupling is not None or bool(kernel.stimuli)
    header = [
        f'"""brainspec numba kernel: method {kernel.method}, noise {kernel.noise} (generated by '
        f'brainspec.backends.numba; do not edit)."""',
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
        '_INLINE = {**_JIT, "inline": "always"}  # user functions in the block loops: they vectorise',
        "",
    ]
    source = kernel_source(kernel)
    body = re.sub(r"^def ", "@_njit(**_JIT)\ndef ", source, flags=re.MULTILINE)
    vector_source = _vector_kernel(source)
    blocks = _block_driver(kernel, vector_source, stats=False)
    blocks += _block_driver(kernel, vector_source, stats=True, kept=statistics)
    vector = [
        "# -- for the block drivers: the functions their written-out step still calls, with",
        "# the branch-free exp (vexp), so that the loop over a block's members vectorises",
        _decorate_vector_kernel(_still_called(vector_source, "\n".join(blocks))),
    ]
    drivers = [*_serial_driver(kernel, source), *vector, *blocks]
    if network:
        drivers += _network_driver(kernel)
    return "\n".join([*header, body, *drivers]).rstrip() + "\n"
