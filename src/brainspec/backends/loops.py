"""The drivers of the compiled backends, described once.

A driver is the loop that runs a kernel's ``step`` over members and time: loading a block of
members, the step of every member, recording rows or running statistics, the network's
coupling from a history with delays, the stimuli. This module describes each driver once, as a
:class:`Driver`: its arguments (arrays with their shapes, scalars) and its body, a small
subset of Python (``for ... in range``, ``if``, assignments to names and to array elements,
arithmetic on floats and integers, ``min``, ``abs``, ``float``, ``int``, conditional
expressions, the kernel's functions written out). Two small printers turn it into code:
:mod:`brainspec.backends.numba_source` (Python text for ``numba.njit``) and
:mod:`brainspec.backends.llvm_source` (LLVM IR). So a new delay read, coupling feature or
streamed observation is written here, once, for both.

The drivers (their names are :data:`DRIVERS`; each steps its members ``b0 .. b1 - 1`` of
blocks, members or batch members, so the host can split them over threads):

- ``integrate_serial`` one member at a time, its rows in scalars;
- ``integrate_block`` and ``stats_block``: blocks of :data:`BLOCK` members, members innermost
  in one local array of rows ``Z[row * BLOCK + j]`` (states, parameters, inputs, noise
  increments; for statistics Welford's mean and M2, min, max, the first non-finite step and
  its state); every access is a constant offset plus ``j`` and the step of the block's
  members is one straight-line loop calling the branch-free ``_vexp``, so LLVM vectorises it.
  The last block is padded with copies of its last member (never written out);
- ``integrate_network``: batch members, every node stepped at every step, the coupling from
  the history ring buffer (computed once per step and held over its stages), stimuli added;
- ``integrate_network_block``: the same for blocks of :data:`NETWORK_BLOCK` members that
  share the edges' delays (every sweep but one of the conduction speed), members innermost:
  the history ``H[block, node, step, row, j]`` holds a step's rows of the block's members side
  by side, so an edge's delayed read of them all is one vector load, and each member's sum
  over the edges is a scalar of its own (written out per member, in the member driver's
  order: the same numbers, bit for bit but for ``_vexp`` where the model calls ``exp``).

The arrays and the host side of these drivers are :mod:`brainspec.backends.members`'.

Examples
--------
>>> from brainspec import Dynamics
>>> from brainspec.lower.program import lower
>>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
>>> serial = driver(KernelSpec(lower(d), "Euler"), "integrate_serial")
>>> [a.name for a in serial.arrays], serial.sizes
(['X', 'P', 'C', 'W', 'out'], (('M', 'X', 1),))
>>> print(serial.body)
    for _b in range(b0, b1):
        _m0 = _b * 1
        _m = _m0
        _z0 = X[0, _m]
        for _i in range(count):
            _n = start + _i
            _t = _n * dt
            _k = _n - n_transient
            _s0_u_x = _z0
            _s0_t = _t
            _s0_dt = dt
            _s1_u_x = _s0_u_x
            _s1_t = _s0_t
            _s1_d_u_x = -_s1_u_x
            _s0_k0_u_x = _s1_d_u_x
            _s0_next_u_x = _s0_u_x + _s0_dt * _s0_k0_u_x
            _r0 = _s0_next_u_x
            _z0 = float(_r0)
            if _k >= 0:
                out[_k, 0, _m0] = _z0
        X[0, _m0] = _z0
"""

from __future__ import annotations

import ast
from dataclasses import dataclass

from brainspec.backends.inline import inlined_statements
from brainspec.lower.kernel import KernelSpec, kernel_source

__all__ = [
    "BLOCK", "DRIVERS", "ENTRY_POINTS", "NETWORK_BLOCK", "STATISTICS", "Array", "Driver", "driver",
    "vector_functions",
]  # fmt: skip

#: members per block of the block drivers (a multiple of every SIMD width)
BLOCK = 64
#: members per block of ``integrate_network_block`` (a vector of doubles on AVX-512)
NETWORK_BLOCK = 8
#: the drivers a kernel can have
DRIVERS = ("integrate_serial", "integrate_block", "stats_block", "integrate_network",
           "integrate_network_block")  # fmt: skip
#: the entry points of :mod:`brainspec.backends.members` and the driver each runs
ENTRY_POINTS = {
    "integrate_serial": "integrate_serial",
    "integrate": "integrate_block",
    "integrate_stats": "stats_block",
    "integrate_network": "integrate_network",
    "integrate_network_block": "integrate_network_block",
}
#: the running statistics ``stats_block`` can keep (Welford's mean and M2, min, max)
STATISTICS = ("mean", "m2", "min", "max")


@dataclass(frozen=True)
class Array:
    """An array argument: C-contiguous, ``dtype`` ``"f64"`` or ``"i64"``, its ``shape`` by
    axis (ints, or names of the driver's sizes and scalars; the first is never read)."""

    name: str
    dtype: str
    shape: tuple


@dataclass(frozen=True)
class Driver:
    """One driver: called with ``arrays`` then ``scalars`` (``(name, "f64" | "i64")``);
    ``sizes`` are ``(name, array, axis)``, the lengths the body reads from the arrays' shapes;
    ``body`` the statements (indented by four spaces, the subset of the module docstring)."""

    name: str
    arrays: tuple[Array, ...]
    scalars: tuple[tuple[str, str], ...]
    sizes: tuple[tuple[str, str, int], ...]
    body: str

    @property
    def arguments(self) -> list[str]:
        """The argument names, in order."""
        return [a.name for a in self.arrays] + [name for name, _ in self.scalars]


_CHUNK = (("dt", "f64"), ("start", "i64"), ("count", "i64"), ("n_transient", "i64"))
_SHARE = (("b0", "i64"), ("b1", "i64"))


class _FastExp(ast.NodeTransformer):
    """``exp`` calls as the branch-free ``_vexp``, and calls of the model's own functions
    (``u_<name>``, kept beside the kernel) as their ``_vec_`` copies (see
    :func:`vector_functions`), so that loops calling them vectorise."""

    def visit_Call(self, node: ast.Call) -> ast.Call:
        self.generic_visit(node)
        if isinstance(node.func, ast.Name) and node.func.id == "exp":
            node.func = ast.Name("_vexp", ast.Load())
        elif isinstance(node.func, ast.Name) and node.func.id.startswith("u_"):
            node.func = ast.Name(f"_vec_{node.func.id}", ast.Load())
        return node


def vector_functions(kernel: KernelSpec) -> str:
    """The model's own functions of ``kernel``'s source (``u_<name>``) as ``_vec_u_<name>``,
    calling ``_vexp`` and each other's copies: what the vector loops call (empty if none).

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> from brainspec.lower.program import lower
    >>> vector_functions(KernelSpec(lower(Dynamics(state_variables={"x": {"equation": "-x"}})),
    ...                             "Euler"))
    ''
    """
    tree = ast.parse(kernel_source(kernel))
    own = [f for f in tree.body if isinstance(f, ast.FunctionDef) and f.name.startswith("u_")]
    for function in own:
        function.name = f"_vec_{function.name}"
        _FastExp().visit(function)
    return "\n\n".join(ast.unparse(f) for f in own)


def _written_out(source: str, function: str, arguments, results, prefix, vector=False):
    """``results = function(*arguments)`` as statements (see :mod:`~brainspec.backends.inline`),
    with the branch-free exp for ``vector`` loops."""
    statements = inlined_statements(source, function, list(arguments), list(results), prefix)
    fast = _FastExp() if vector else None
    return [ast.unparse(fast.visit(s) if fast else s) for s in statements]


def _indent(lines, depth: int) -> list[str]:
    return [" " * (4 * depth) + line for line in lines]


def _members(kernel: KernelSpec, name: str, lanes: int, kept) -> Driver:
    """``integrate_serial`` (``lanes`` 1), ``integrate_block`` or ``stats_block`` (``kept``
    statistics; ``None``: record the rows)."""
    prog = kernel.program
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w = len(kernel.noise_states)
    w0 = n + n_p + n_c  # first noise row
    a0 = w0 + n_w  # statistics: mean rows, then M2, min, max; then F and G
    f0 = a0 + 4 * n
    stats = kept is not None
    n_rows = f0 + 2 if stats else a0
    one = lanes == 1
    member = "_m0" if one else "_m0 + _j"

    def z(row: int) -> str:
        return f"_z{row}" if one else (f"Z[{row * lanes} + _j]" if row else "Z[_j]")

    def lanes_of(count: str, body: list[str]) -> list[str]:
        return body if one else [f"for _j in range({count}):", *_indent(body, 1)]

    def rows(count: int, first: int, line) -> list[str]:
        """``line(at, q)`` for the ``count`` rows from ``first``, ``at(k)`` being the row ``k``
        rows after the current one: written out in scalars (one lane), else a loop over ``q``
        (a short loop inside the loop over lanes: LLVM unrolls it and vectorises the lanes)."""
        if one:
            return [
                text for r in range(count) for text in line(lambda k, r=r: z(first + r + k), str(r))
            ]

        def at(k: int) -> str:
            return f"Z[({first + k} + _q) * {lanes} + _j]" if first + k else f"Z[_q * {lanes} + _j]"

        return [f"for _q in range({count}):", *_indent(line(at, "_q"), 1)] if count else []

    def copies(count: int, first: int, line) -> list[str]:
        """``line(z, q)``, a copy between row ``q`` of an array and ``z``, its row in the
        block, for the ``count`` rows from ``first`` and the block's ``_nj`` members: rows
        outer, members inner, so each row's members are one contiguous copy (LLVM makes it a
        ``memcpy``). Members outer would vectorise over a count known only at run time, with
        checks and remainder loops that triple the time LLVM takes to compile the driver."""
        if one:
            return rows(count, first, lambda at, q: line(at(0), q))
        z_row = f"Z[({first} + _q) * {lanes} + _j]" if first else f"Z[_q * {lanes} + _j]"
        loop = ["for _j in range(_nj):", *_indent(line(z_row, "_q"), 1)]
        return [f"for _q in range({count}):", *_indent(loop, 1)] if count else []

    source = kernel_source(kernel)
    arguments = [z(r) for r in range(w0)] + ["_t", "dt"] + [z(w0 + q) for q in range(n_w)]
    step = _written_out(source, "step", arguments, [f"_r{q}" for q in range(n)], "_s",
                        vector=not one)  # fmt: skip

    load = [f"_m = {'_m0' if one else '_m0 + min(_j, _nj - 1)'}"]
    for array, first, count in (("X", 0, n), ("P", n, n_p), ("C", n + n_p, n_c)):
        load += rows(count, first, lambda at, q, a=array: [f"{at(0)} = {a}[{q}, _m]"])
    store = copies(n, 0, lambda z, q: [f"X[{q}, {member}] = {z}"])
    if stats:
        for i in range(4):
            load += rows(n, a0 + i * n, lambda at, q, i=i: [f"{at(0)} = S[{i}, {q}, _m]"])
            store += copies(n, a0 + i * n, lambda z, q, i=i: [f"S[{i}, {q}, {member}] = {z}"])
        load += [f"{z(f0)} = float(F[_m]) if F[_m] >= 0 else inf  # inf: finite so far",
                 f"{z(f0 + 1)} = float(G[_m])"]  # fmt: skip
        store += lanes_of("_nj", [f"F[{member}] = int({z(f0)}) if {z(f0)} < inf else -1",
                                  f"G[{member}] = int({z(f0 + 1)})"])  # fmt: skip

        def update(at, q: str) -> list[str]:
            """Welford's step, min, max and the first non-finite step of state ``q``."""
            mean, m2, lo, hi = (at(a0 + i * n) for i in range(4))
            lines = [f"_x = {at(0)}"]
            if "mean" in kept:
                lines += [f"_d = _x - {mean}", f"_a = {mean} + _d * _w", f"{mean} = _a"]
                lines += [f"{m2} = {m2} + _d * (_x - _a)"] if "m2" in kept else []
            lines += [f"_v = {lo}", f"{lo} = _x if _x < _v else _v"] if "min" in kept else []
            lines += [f"_v = {hi}", f"{hi} = _x if _x > _v else _v"] if "max" in kept else []
            return [  # the first non-finite step as a running min (a select: it vectorises)
                *lines,
                "_f = inf if abs(_x) < inf else float(_k)",
                f"{z(f0 + 1)} = float({q}) if _f < {z(f0)} else {z(f0 + 1)}",
                f"{z(f0)} = min({z(f0)}, _f)",
            ]

        record = ["_w = 1.0 / (_k + 1)  # the weight of step _k in the running mean"]
        record += lanes_of(str(lanes), rows(n, 0, update))
    else:
        record = copies(n, 0, lambda z, q: [f"out[_k, {q}, {member}] = {z}"])

    noise = copies(n_w, w0, lambda z, q: [f"{z} = W[_i, {q}, {member}]"])
    body = [
        *([f"Z = zeros({n_rows * lanes})"] if not one else []),
        "for _b in range(b0, b1):",
        f"    _m0 = _b * {lanes}",
        *([] if one else [f"    _nj = min({lanes}, M - _m0)"]),
        *_indent(lanes_of(str(lanes), load), 1),
        "    for _i in range(count):",
        "        _n = start + _i",
        "        _t = _n * dt",
        "        _k = _n - n_transient",
        *_indent(noise, 2),
        *_indent(lanes_of(str(lanes), [*step, *(f"{z(q)} = float(_r{q})" for q in range(n))]), 2),
        "        if _k >= 0:",
        *_indent(record, 3),
        *_indent(store, 1),
    ]
    result = Array("S", "f64", (4, n, "M")) if stats else Array("out", "f64", ("count", n, "M"))
    flags = (Array("F", "i64", ("M",)), Array("G", "i64", ("M",))) if stats else ()
    arrays = (
        Array("X", "f64", (n, "M")),
        Array("P", "f64", (n_p, "M")),
        Array("C", "f64", (n_c, "M")),
        Array("W", "f64", ("count", n_w, "M")),
        result,
        *flags,
    )
    return Driver(name, arrays, (*_CHUNK, *_SHARE), (("M", "X", 1),), "\n".join(_indent(body, 1)))


#: an edge's reads for interpolated delays: the step before its delayed one, and its fraction
_INTERPOLATED_READ = ("_prev = _row - 1 if _row > 0 else L - 1", "_f = fractions[_e, _b]")


def _network(kernel: KernelSpec) -> Driver:
    """``integrate_network``: batch members ``b0 .. b1 - 1``, every node at every step; with
    ``kernel.delays == "interpolate"`` an edge reads ``(1 - f) * H[n - k] + f * H[n - k - 1]``
    (``fractions`` ``f``, an argument only then)."""
    prog, cp = kernel.program, kernel.coupling
    interpolate = kernel.delays == "interpolate"
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w = len(kernel.noise_states)
    rows = cp.history_states if cp is not None else ()
    source = kernel_source(kernel)

    def local(name: str, row: int) -> str:  # (rows, N) arrays of one member, flat
        return f"{name}[{row} * N + _node]" if row else f"{name}[_node]"

    def per_node(loop: list[str]) -> list[str]:
        return ["for _node in range(N):", *_indent(loop, 1)]

    n_cp = len(cp.parameters) if cp is not None else 0
    n_sp = sum(len(stim.parameters) for stim in kernel.stimuli)
    body = [
        f"_X = empty({n} * N)",
        f"_Y = empty({n} * N)",
        f"_C = empty({max(n_c, 1)} * N)",
        "for _b in range(b0, b1):",
        *_indent(per_node([f"{local('_X', q)} = X[{q}, _node, _b]" for q in range(n)]), 1),
        *(f"    _cp{i} = CP[{i}, _b]" for i in range(n_cp)),  # a member's coupling and
        *(f"    _sp{i} = SP[{i}, _b]" for i in range(n_sp)),  # stimulus parameters
        "    for _i in range(count):",
        "        _n = start + _i",
        "        _t = _n * dt",
        "        _pos = _n % L",
    ]
    fill = [f"H[_b, {r}, _node, _pos] = {local('_X', q)}" for r, q in enumerate(rows)]
    fill += [f"{local('_C', k)} = C[{k}, _node, _b]" for k in range(n_c)]
    body += _indent(per_node(fill), 2) if fill else []
    if cp is not None:
        parameters = [f"_cp{i}" for i in range(n_cp)]
        nodes = [] if "N" in cp.parameters else ["float(N)"]

        def delayed(q: int) -> str:
            now = f"H[_b, {rows.index(q)}, _j, _row]"
            if not interpolate:
                return now
            return f"(1.0 - _f) * {now} + _f * H[_b, {rows.index(q)}, _j, _prev]"

        for number, (term, target) in enumerate(zip(cp.terms, cp.targets, strict=True)):
            values = [local("_X", q) if side == "i" else delayed(q) for q, side in term]
            pre = _written_out(source, "coupling_pre", [*values, *parameters], ["_pre"],
                               f"_p{number}_")  # fmt: skip
            post = _written_out(source, "coupling_post", ["_acc", *parameters, *nodes],
                                ["_post"], f"_q{number}_")  # fmt: skip
            gather = [
                "_j = sources[_e]",
                "_row = _pos - delays[_e, _b]  # (n - delay) % L, as 0 <= delay < L",
                "_row = _row + L if _row < 0 else _row",
                *(_INTERPOLATED_READ if interpolate else ()),
                *pre,
                "_acc = _acc + weights[_e] * _pre",
            ]
            slot = local("_C", target)
            edges = ["_acc = 0.0", "for _e in range(indptr[_node], indptr[_node + 1]):"]
            body += _indent(per_node([*edges, *_indent(gather, 1), *post,
                                      f"{slot} = {slot} + _post"]), 2)  # fmt: skip
    offset = 0
    for k, stim in enumerate(kernel.stimuli):
        parameters = [f"_sp{offset + i}" for i in range(len(stim.parameters))]
        offset += len(stim.parameters)
        body += _indent(_written_out(source, f"stimulus_{k}", ["_t", *parameters], [f"_v{k}"],
                                     f"_u{k}_"), 2)  # fmt: skip
        slot = local("_C", stim.target)
        body += _indent(per_node([f"{slot} = {slot} + _v{k} * SW[{k}, _node]"]), 2)
    arguments = [local("_X", q) for q in range(n)] + [f"P[{q}, _node, _b]" for q in range(n_p)]
    arguments += [local("_C", k) for k in range(n_c)] + ["_t", "dt"]
    arguments += [f"W[_i, {q}, _node, _b]" for q in range(n_w)]
    step = _written_out(source, "step", arguments, [f"_r{q}" for q in range(n)], "_s")
    body += _indent(per_node([*step, *(f"{local('_Y', q)} = float(_r{q})" for q in range(n))]), 2)
    advance = [f"{local('_X', q)} = {local('_Y', q)}" for q in range(n)]
    advance += [
        "if _k >= 0:",
        *(f"    out[_k, {q}, _node, _b] = {local('_X', q)}" for q in range(n)),
    ]
    body += ["        _k = _n - n_transient", *_indent(per_node(advance), 2)]
    body += _indent(per_node([f"X[{q}, _node, _b] = {local('_X', q)}" for q in range(n)]), 1)
    arrays = (
        Array("X", "f64", (n, "N", "B")),
        Array("P", "f64", (n_p, "N", "B")),
        Array("C", "f64", (n_c, "N", "B")),
        Array("W", "f64", ("count", n_w, "N", "B")),
        Array("H", "f64", ("B", max(len(rows), 1), "N", "L")),
        Array("out", "f64", ("count", n, "N", "B")),
        Array("sources", "i64", ("E",)),
        Array("weights", "f64", ("E",)),
        Array("delays", "i64", ("E", "B")),
        *([Array("fractions", "f64", ("E", "B"))] if interpolate else []),
        Array("indptr", "i64", ("N",)),
        Array("CP", "f64", (n_cp, "B")),
        Array("SP", "f64", (offset, "B")),
        Array("SW", "f64", (len(kernel.stimuli), "N")),
    )
    sizes = (("N", "X", 1), ("B", "X", 2), ("L", "H", 3))
    return Driver("integrate_network", arrays, (*_CHUNK, *_SHARE), sizes,
                  "\n".join(_indent(body, 1)))  # fmt: skip


def _network_block(kernel: KernelSpec) -> Driver:
    """``integrate_network_block``: blocks ``b0 .. b1 - 1`` of :data:`NETWORK_BLOCK` members
    that share the edges' ``delays`` (and ``fractions``), members innermost: ``X``, ``P``,
    ``C``, ``W``, ``CP``, ``SP`` padded to ``M`` members (a multiple of the block), the history
    ``H[block, node, step, row, j]``, so an edge's delayed read of the block's members is one
    vector load. Each member's sum over the edges is a scalar of its own, in
    ``integrate_network``'s order (the same numbers, but for ``_vexp`` where the model calls
    ``exp``); a node's coupling, step and record follow one another (a node's step reads only
    its own coupling; the sums read the history); ``out`` has the ``B`` members only."""
    prog, cp = kernel.program, kernel.coupling
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w, lanes = len(kernel.noise_states), NETWORK_BLOCK
    rows = cp.history_states if cp is not None else ()
    terms = list(zip(cp.terms, cp.targets, strict=True)) if cp is not None else []
    source = kernel_source(kernel)
    m = "_m0 + _j"

    def out(source_name, arguments, results, prefix):
        return _written_out(source, source_name, arguments, results, prefix, vector=True)

    def lanes_of(body: list[str], count=str(lanes)) -> list[str]:
        return [f"for _j in range({count}):", *_indent(body, 1)] if body else []

    def lane(name: str, row: int) -> str:  # a (rows, lanes) local array
        return f"{name}[{row * lanes} + _j]" if row else f"{name}[_j]"

    n_cp = len(cp.parameters) if cp is not None else 0
    parameters = [f"CP[{i}, {m}]" for i in range(n_cp)]
    stimuli, offset = [], 0
    for k, stim in enumerate(kernel.stimuli):
        arguments = ["_t", *(f"SP[{offset + i}, {m}]" for i in range(len(stim.parameters)))]
        offset += len(stim.parameters)
        stimuli += out(f"stimulus_{k}", arguments, [f"_v{k}"], f"_u{k}_")
        stimuli.append(f"{lane('_U', k)} = _v{k}")
    gather = ["_src = sources[_e]", "_row = _pos - delays[_e]  # (n - delay) % L",
              "_row = _row + L if _row < 0 else _row", "_w = weights[_e]"]  # fmt: skip
    if kernel.delays == "interpolate":
        gather += [_INTERPOLATED_READ[0], "_f = fractions[_e]"]
    zero, edge, sums, post = [], [], [], []  # each lane's sum in scalars, written out
    nodes = [] if cp is None or "N" in cp.parameters else ["float(N)"]
    for number, (term, _) in enumerate(terms):
        for j in range(lanes):

            def delayed(q: int, j=j) -> str:
                now = f"H[_b, _src, _row, {rows.index(q)}, {j}]"
                if kernel.delays != "interpolate":
                    return now
                return f"(1.0 - _f) * {now} + _f * H[_b, _src, _prev, {rows.index(q)}, {j}]"

            values = [f"X[{q}, _node, _m0 + {j}]" if i == "i" else delayed(q) for q, i in term]
            values += [f"CP[{i}, _m0 + {j}]" for i in range(n_cp)]
            acc = f"_a{number}_{j}"
            edge += out("coupling_pre", values, [f"_pre{number}_{j}"], f"_p{number}_{j}_")
            edge.append(f"{acc} = {acc} + _w * _pre{number}_{j}")
            zero.append(f"{acc} = 0.0")
            sums.append(f"_A[{number * lanes + j}] = {acc}")
        post += out("coupling_post", [lane("_A", number), *parameters, *nodes],
                    [f"_post{number}"], f"_q{number}_")  # fmt: skip
    inputs = [f"{lane('_G', k)} = C[{k}, _node, {m}]" for k in range(n_c)]
    inputs += [f"{lane('_G', t)} = {lane('_G', t)} + _post{i}" for i, (_, t) in enumerate(terms)]
    inputs += [f"{lane('_G', s.target)} = {lane('_G', s.target)} + {lane('_U', k)} * SW[{k}, _node]"
               for k, s in enumerate(kernel.stimuli)]  # fmt: skip
    arguments = [f"X[{q}, _node, {m}]" for q in range(n)]
    arguments += [f"P[{q}, _node, {m}]" for q in range(n_p)]
    arguments += [lane("_G", k) for k in range(n_c)] + ["_t", "dt"]
    arguments += [f"W[_i, {q}, _node, {m}]" for q in range(n_w)]
    step = out("step", arguments, [f"_r{q}" for q in range(n)], "_s")
    step += [f"X[{q}, _node, {m}] = float(_r{q})" for q in range(n)]
    node = [
        *zero,
        *(["for _e in range(indptr[_node], indptr[_node + 1]):", *_indent([*gather, *edge], 1)]
          if terms else []),
        *sums,
        *lanes_of([*post, *inputs, *step]),
        "if _k >= 0:",
        *_indent(lanes_of([f"out[_k, {q}, _node, {m}] = X[{q}, _node, {m}]" for q in range(n)],
                          "_nj"), 1),
    ]  # fmt: skip
    fill = [f"H[_b, _node, _pos, {r}, _j] = X[{q}, _node, {m}]" for r, q in enumerate(rows)]
    body = [
        *(f"{name} = empty({size * lanes})"
          for name, size in (("_A", len(terms)), ("_G", n_c), ("_U", len(kernel.stimuli))) if size),
        "for _b in range(b0, b1):",
        f"    _m0 = _b * {lanes}",
        f"    _nj = min({lanes}, B - _m0)",
        "    for _i in range(count):",
        "        _n = start + _i",
        "        _t = _n * dt",
        "        _pos = _n % L",
        "        _k = _n - n_transient",
        *_indent(["for _node in range(N):", *_indent(lanes_of(fill), 1)] if fill else [], 2),
        *_indent(lanes_of(stimuli), 2),
        *_indent(["for _node in range(N):", *_indent(node, 1)], 2),
    ]  # fmt: skip
    arrays = (
        Array("X", "f64", (n, "N", "M")),
        Array("P", "f64", (n_p, "N", "M")),
        Array("C", "f64", (n_c, "N", "M")),
        Array("W", "f64", ("count", n_w, "N", "M")),
        Array("H", "f64", ("K", "N", "L", max(len(rows), 1), lanes)),
        Array("out", "f64", ("count", n, "N", "B")),
        Array("sources", "i64", ("E",)),
        Array("weights", "f64", ("E",)),
        Array("delays", "i64", ("E",)),
        *([Array("fractions", "f64", ("E",))] if kernel.delays == "interpolate" else []),
        Array("indptr", "i64", ("N",)),
        Array("CP", "f64", (n_cp, "M")),
        Array("SP", "f64", (offset, "M")),
        Array("SW", "f64", (len(kernel.stimuli), "N")),
    )
    sizes = (("N", "X", 1), ("M", "X", 2), ("L", "H", 2), ("B", "out", 3))
    return Driver("integrate_network_block", arrays, (*_CHUNK, *_SHARE), sizes,
                  "\n".join(_indent(body, 1)))  # fmt: skip


_DRIVERS: dict[tuple, Driver] = {}
#: how many drivers are kept (oldest dropped first)
MAX_DRIVERS = 64


def driver(kernel: KernelSpec, name: str, statistics=STATISTICS) -> Driver:
    """The :class:`Driver` ``name`` (one of :data:`DRIVERS`) of ``kernel``; ``stats_block``
    keeps the ``statistics`` (a subset of :data:`STATISTICS`). Kept by the kernel's key."""
    kept = tuple(s for s in STATISTICS if s in statistics) if name == "stats_block" else None
    key = (kernel.key, name, kept)
    if key not in _DRIVERS:
        if name == "integrate_network":
            spec = _network(kernel)
        elif name == "integrate_network_block":
            spec = _network_block(kernel)
        elif name in ("integrate_serial", "integrate_block", "stats_block"):
            spec = _members(kernel, name, 1 if name == "integrate_serial" else BLOCK, kept)
        else:
            raise ValueError(f"unknown driver {name!r}; the drivers are {DRIVERS}")
        if len(_DRIVERS) >= MAX_DRIVERS:
            _DRIVERS.pop(next(iter(_DRIVERS)))
        _DRIVERS[key] = spec
    return _DRIVERS[key]
