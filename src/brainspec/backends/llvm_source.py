"""The LLVM IR of the llvm backend: the generated kernel source compiled to drivers.

:func:`render_module` turns the kernel source of :mod:`brainspec.lower.kernel` (the text
every backend runs) into one LLVM module. The step is written out
(:func:`~brainspec.backends.inline.inlined_statements`) and each of its statements, a small
subset of Python (arithmetic, comparisons, calls of the backend namespace and of user
functions), becomes straight-line IR; no Python type inference is involved, which is why this
backend compiles in tens of milliseconds where numba takes about a second.

The module defines the drivers of :mod:`brainspec.backends.members`: ``integrate_network``
(:func:`_network_driver`) for networks, and three with one signature for the rest::

    void integrate_serial / integrate_block / stats_block(
        double* X, double* P, double* C, double* W, double* out_or_S, i64 M, double dt,
        i64 start, i64 count, i64 n_transient, i64* F, i64* G, i64 b0, i64 b1)

``integrate_serial`` steps members ``b0 .. b1 - 1`` one at a time with libm's ``exp``;
``integrate_block`` and ``stats_block`` step blocks ``b0 .. b1 - 1`` of :data:`BLOCK` members,
members innermost in a local array of rows (``Z[row * BLOCK + j]``: states, parameters,
inputs, noise increments, and for statistics Welford's mean and M2, min, max, the first
non-finite step and its state), calling the branch-free exp
(:func:`~brainspec.backends.llvm_expressions._define_vexp`, the same arithmetic as
:func:`brainspec.backends.numba.vexp`) so that LLVM vectorises the loop over a block's
members. The last block is padded with copies of its last member, never written out.

This module builds the drivers; the IR of each expression of the step comes from
:mod:`brainspec.backends.llvm_expressions`.

Semantics are numpy's: IEEE division (inf and nan, no exceptions), ``minimum``/``maximum``
propagate nan, ``mod`` is the floored remainder, ``sign``/``heaviside`` give nan for nan.

Examples
--------
>>> from brainspec import Dynamics
>>> from brainspec.lower.program import lower
>>> from brainspec.lower.kernel import KernelSpec
>>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
>>> text = str(render_module(KernelSpec(lower(d), "Euler")))
>>> [f'define void @"{name}"' in text for name in DRIVERS]  # no network: not the last
[True, True, True, False]
"""

from __future__ import annotations

import ast
import contextlib
import math

from llvmlite import ir

from brainspec.backends.inline import inlined_statements
from brainspec.backends.llvm_expressions import (
    F64,
    I64,
    LIBM,
    _define_vexp,
    _Expressions,
    _f,
    _i,
)
from brainspec.backends.members import STATISTICS
from brainspec.errors import refuse_deep_nesting
from brainspec.lower.kernel import KernelSpec, kernel_source

__all__ = ["BLOCK", "DRIVERS", "LIBM", "render_module"]

#: members per block of the block drivers (a multiple of every SIMD width)
BLOCK = 64
#: the drivers a module can define
DRIVERS = ("integrate_serial", "integrate_block", "stats_block", "integrate_network")


@contextlib.contextmanager
def _loop(b: ir.IRBuilder, start, stop):
    """``for i in range(start, stop)``: yields ``i`` with the builder inside the body."""
    before = b.block
    head, body, done = (b.append_basic_block(n) for n in ("head", "body", "done"))
    b.branch(head)
    b.position_at_end(head)
    i = b.phi(I64)
    i.add_incoming(start, before)
    b.cbranch(b.icmp_signed("<", i, stop), body, done)
    b.position_at_end(body)
    yield i
    i.add_incoming(b.add(i, _i(1)), b.block)
    b.branch(head)
    b.position_at_end(done)


def _user_functions(source: str) -> dict:
    """The one-expression functions of the kernel source: name -> (arguments, expression)."""
    return {
        node.name: ([a.arg for a in node.args.args], node.body[0].value)
        for node in ast.parse(source).body
        if isinstance(node, ast.FunctionDef)
        and len(node.body) == 1
        and isinstance(node.body[0], ast.Return)
    }


def _driver(module, name, kernel: KernelSpec, source: str, lanes: int, kept) -> None:
    """Define the driver ``name`` (see the module docstring): ``lanes`` members per block
    (1: ``integrate_serial``), running statistics ``kept`` (``None``: record the trace)."""
    prog = kernel.program
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w = len(kernel.noise_states)
    w0 = n + n_p + n_c  # first noise row
    a0 = w0 + n_w  # with statistics: mean rows, then M2, min, max; then F and G
    f0 = a0 + 4 * n
    stats = kept is not None
    n_rows = f0 + 2 if stats else a0
    ptr, iptr = F64.as_pointer(), I64.as_pointer()
    signature = [ptr] * 5 + [I64, F64, I64, I64, I64, iptr, iptr, I64, I64]
    fn = ir.Function(module, ir.FunctionType(ir.VoidType(), signature), name)
    X, P, C, W, out, M, dt, start, count, n_transient, Fp, Gp, b0, b1 = fn.args
    for arg in (X, P, C, W, out, Fp, Gp):
        arg.add_attribute("noalias")
    b = ir.IRBuilder(fn.append_basic_block("entry"))
    Z = b.alloca(F64, size=n_rows * lanes, name="Z")
    with _loop(b, _i(0), _i(n_rows * lanes)) as r:  # zeros: padded lanes get no noise rows
        b.store(_f(0.0), b.gep(Z, [r]))
    emit = _Expressions(module, b, _user_functions(source), vector=lanes > 1)
    arguments = [f"_z{r}" for r in range(w0)] + ["_t", "_dt"] + [f"_z{w0 + q}" for q in range(n_w)]
    step = inlined_statements(source, "step", arguments, [f"_r{q}" for q in range(n)])

    def z(row: int, j):
        return b.gep(Z, [b.add(_i(row * lanes), j)])

    def at(array, row, m):  # array[row, m] of an (rows, M) array
        return b.gep(array, [b.add(b.mul(row if isinstance(row, ir.Value) else _i(row), M), m)])

    def record_step(j, k):
        """The statistics of lane ``j`` after recorded step ``k``."""
        w = b.fdiv(_f(1.0), b.sitofp(b.add(k, _i(1)), F64))
        for q in range(n):
            x = b.load(z(q, j))
            if "mean" in kept:
                mean = b.load(z(a0 + q, j))
                d = b.fsub(x, mean)
                avg = b.fadd(mean, b.fmul(d, w))
                b.store(avg, z(a0 + q, j))
                if "m2" in kept:
                    m2 = z(a0 + n + q, j)
                    b.store(b.fadd(b.load(m2), b.fmul(d, b.fsub(x, avg))), m2)
            for stat, row, op in (("min", a0 + 2 * n + q, "<"), ("max", a0 + 3 * n + q, ">")):
                if stat in kept:
                    v = b.load(z(row, j))
                    b.store(b.select(b.fcmp_ordered(op, x, v), x, v), z(row, j))
            finite = b.fcmp_ordered("<", emit.call("llvm.fabs.f64", x), _f(math.inf))
            f = b.select(finite, _f(math.inf), b.sitofp(k, F64))
            first = b.load(z(f0, j))
            earlier = b.fcmp_ordered("<", f, first)
            b.store(b.select(earlier, _f(float(q)), b.load(z(f0 + 1, j))), z(f0 + 1, j))
            b.store(b.select(earlier, f, first), z(f0, j))

    with _loop(b, b0, b1) as block:
        m0 = b.mul(block, _i(lanes))
        left = b.sub(M, m0)
        nj = b.select(b.icmp_signed("<", left, _i(lanes)), left, _i(lanes))
        with _loop(b, _i(0), _i(lanes)) as j:  # load the block (padded with its last member)
            m = b.add(m0, b.select(b.icmp_signed("<", j, nj), j, b.sub(nj, _i(1))))
            for array, first, rows in ((X, 0, n), (P, n, n_p), (C, n + n_p, n_c)):
                for r in range(rows):
                    b.store(b.load(at(array, r, m)), z(first + r, j))
            if stats:
                for r in range(4 * n):
                    b.store(b.load(at(out, r, m)), z(a0 + r, j))
                bad = b.load(b.gep(Fp, [m]))
                seen = b.select(b.icmp_signed(">=", bad, _i(0)), b.sitofp(bad, F64), _f(math.inf))
                b.store(seen, z(f0, j))
                b.store(b.sitofp(b.load(b.gep(Gp, [m])), F64), z(f0 + 1, j))
        with _loop(b, _i(0), count) as i:
            step_n = b.add(start, i)
            t = b.fmul(b.sitofp(step_n, F64), dt)
            k = b.sub(step_n, n_transient)
            for q in range(n_w):
                with _loop(b, _i(0), nj) as j:
                    row = b.add(b.mul(i, _i(n_w)), _i(q))
                    b.store(b.load(at(W, row, b.add(m0, j))), z(w0 + q, j))
            with _loop(b, _i(0), _i(lanes)) as j:  # the step of every member of the block
                env = {f"_z{r}": b.load(z(r, j)) for r in range(a0)} | {"_t": t, "_dt": dt}
                for statement in step:
                    (target,) = statement.targets
                    env[target.id] = emit.emit(statement.value, env)
                for q in range(n):
                    b.store(emit.number(env[f"_r{q}"]), z(q, j))
            with b.if_then(b.icmp_signed(">=", k, _i(0))):
                if stats:
                    with _loop(b, _i(0), _i(lanes)) as j:
                        record_step(j, k)
                else:
                    with _loop(b, _i(0), nj) as j:
                        for q in range(n):
                            row = b.add(b.mul(k, _i(n)), _i(q))
                            b.store(b.load(z(q, j)), at(out, row, b.add(m0, j)))
        with _loop(b, _i(0), nj) as j:  # write the block back
            m = b.add(m0, j)
            for q in range(n):
                b.store(b.load(z(q, j)), at(X, q, m))
            if stats:
                for r in range(4 * n):
                    b.store(b.load(z(a0 + r, j)), at(out, r, m))
                bad = b.load(z(f0, j))
                kept_bad = b.fcmp_ordered("<", bad, _f(math.inf))
                b.store(b.select(kept_bad, b.fptosi(bad, I64), _i(-1)), b.gep(Fp, [m]))
                b.store(b.fptosi(b.load(z(f0 + 1, j)), I64), b.gep(Gp, [m]))
    b.ret_void()


def _python_mod(b: ir.IRBuilder, a, n):
    """``a % n`` for integers as Python has it (never negative for ``n > 0``)."""
    r = b.srem(a, n)
    return b.select(b.icmp_signed("<", r, _i(0)), b.add(r, n), r)


def _network_driver(module, kernel: KernelSpec, source: str) -> None:
    """Define ``integrate_network`` (see :mod:`brainspec.backends.members` for its arrays):
    members ``b0 .. b1 - 1`` one after the other, every node stepped at every step, with the
    coupling from the history ring buffer (computed once per step and held over the stages)
    and the stimuli added to the inputs."""
    prog, cp = kernel.program, kernel.coupling
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w = len(kernel.noise_states)
    rows = cp.history_states if cp is not None else ()
    n_h = max(len(rows), 1)
    ptr, iptr = F64.as_pointer(), I64.as_pointer()
    signature = [ptr] * 6 + [iptr, ptr, iptr, iptr, ptr, ptr, ptr] + [I64] * 3 + [F64]
    signature += [I64] * 5
    fn = ir.Function(module, ir.FunctionType(ir.VoidType(), signature), "integrate_network")
    (X, P, C, W, H, out, sources, weights, delays, indptr, CP, SP, SW,
     N, B, L, dt, start, count, n_transient, b0, b1) = fn.args  # fmt: skip
    for arg in fn.args[:13]:
        arg.add_attribute("noalias")
    b = ir.IRBuilder(fn.append_basic_block("entry"))
    local_x = b.alloca(F64, size=b.mul(N, _i(n)), name="X_local")
    local_y = b.alloca(F64, size=b.mul(N, _i(n)), name="Y_local")
    local_c = b.alloca(F64, size=b.mul(N, _i(max(n_c, 1))), name="C_local")
    acc = b.alloca(F64, name="acc")
    functions = _user_functions(source)
    emit = _Expressions(module, b, functions, vector=False)
    arguments = [f"_z{r}" for r in range(n + n_p + n_c)] + ["_t", "_dt"]
    arguments += [f"_w{q}" for q in range(n_w)]
    step = inlined_statements(source, "step", arguments, [f"_r{q}" for q in range(n)])
    n_f = b.sitofp(N, F64)

    def flat(*index_and_sizes):
        """The flat index of ``(i0, i1, ...)`` in an array of sizes ``(_, s1, s2, ...)``."""
        (index, *rest) = index_and_sizes
        for i, size in zip(rest[::2], rest[1::2], strict=True):
            index = b.add(b.mul(index, size if isinstance(size, ir.Value) else _i(size)),
                          i if isinstance(i, ir.Value) else _i(i))  # fmt: skip
        return index

    def per_node(array, row, node, member):  # array[row, node, member] of (rows, N, B)
        return b.gep(array, [flat(_i(row), node, N, member, B)])

    def local(array, row, node):  # (rows, N) of one member
        return b.gep(array, [flat(_i(row), node, N)])

    def call(name: str, values: list):
        names, body = functions[name]
        return emit.emit(body, dict(zip(names, map(emit.number, values), strict=True)))

    with _loop(b, b0, b1) as member:
        with _loop(b, _i(0), N) as node:
            for q in range(n):
                b.store(b.load(per_node(X, q, node, member)), local(local_x, q, node))
        cpar = (
            [b.load(b.gep(CP, [flat(_i(k), member, B)])) for k in range(len(cp.parameters))]
            if cp
            else []
        )
        with _loop(b, _i(0), count) as i:
            step_n = b.add(start, i)
            t = b.fmul(b.sitofp(step_n, F64), dt)
            pos = _python_mod(b, step_n, L)
            with _loop(b, _i(0), N) as node:
                for r, q in enumerate(rows):
                    slot = b.gep(H, [flat(member, _i(r), n_h, node, N, pos, L)])
                    b.store(b.load(local(local_x, q, node)), slot)
                for k in range(n_c):
                    b.store(b.load(per_node(C, k, node, member)), local(local_c, k, node))
            for term, target in zip(cp.terms, cp.targets, strict=True) if cp else ():
                with _loop(b, _i(0), N) as node:
                    b.store(_f(0.0), acc)
                    first = b.load(b.gep(indptr, [node]))
                    last = b.load(b.gep(indptr, [b.add(node, _i(1))]))
                    with _loop(b, first, last) as e:
                        j = b.load(b.gep(sources, [e]))
                        delay = b.load(b.gep(delays, [flat(e, member, B)]))
                        row = b.sub(pos, delay)  # (n - delay) % L, as 0 <= delay < L
                        row = b.select(b.icmp_signed("<", row, _i(0)), b.add(row, L), row)
                        values = [
                            b.load(local(local_x, q, node))
                            if side == "i"
                            else b.load(
                                b.gep(H, [flat(member, _i(rows.index(q)), n_h, j, N, row, L)])
                            )
                            for q, side in term
                        ]
                        pre = call("coupling_pre", [*values, *cpar])
                        weight = b.load(b.gep(weights, [e]))
                        b.store(b.fadd(b.load(acc), b.fmul(weight, pre)), acc)
                    nodes = [] if "N" in cp.parameters else [n_f]
                    post = call("coupling_post", [b.load(acc), *cpar, *nodes])
                    slot = local(local_c, target, node)
                    b.store(b.fadd(b.load(slot), post), slot)
            offset = 0
            for k, stim in enumerate(kernel.stimuli):
                spar = [b.load(b.gep(SP, [flat(_i(offset + m), member, B)]))
                        for m in range(len(stim.parameters))]  # fmt: skip
                offset += len(stim.parameters)
                value = call(f"stimulus_{k}", [t, *spar])
                with _loop(b, _i(0), N) as node:
                    slot = local(local_c, stim.target, node)
                    weight = b.load(b.gep(SW, [flat(_i(k), node, N)]))
                    b.store(b.fadd(b.load(slot), b.fmul(value, weight)), slot)
            with _loop(b, _i(0), N) as node:  # every node steps
                env = {f"_z{q}": b.load(local(local_x, q, node)) for q in range(n)}
                env |= {f"_z{n + q}": b.load(per_node(P, q, node, member)) for q in range(n_p)}
                env |= {f"_z{n + n_p + q}": b.load(local(local_c, q, node)) for q in range(n_c)}
                for q in range(n_w):
                    noise = b.gep(W, [flat(i, _i(q), n_w, node, N, member, B)])
                    env[f"_w{q}"] = b.load(noise)
                env |= {"_t": t, "_dt": dt}
                for statement in step:
                    (target,) = statement.targets
                    env[target.id] = emit.emit(statement.value, env)
                for q in range(n):
                    b.store(emit.number(env[f"_r{q}"]), local(local_y, q, node))
            k = b.sub(step_n, n_transient)
            recorded = b.icmp_signed(">=", k, _i(0))
            with _loop(b, _i(0), N) as node:
                for q in range(n):
                    value = b.load(local(local_y, q, node))
                    b.store(value, local(local_x, q, node))
                    with b.if_then(recorded):
                        b.store(value, b.gep(out, [flat(k, _i(q), n, node, N, member, B)]))
        with _loop(b, _i(0), N) as node:
            for q in range(n):
                b.store(b.load(local(local_x, q, node)), per_node(X, q, node, member))
    b.ret_void()


@refuse_deep_nesting
def render_module(kernel: KernelSpec, drivers=None, statistics=STATISTICS) -> ir.Module:
    """The LLVM module of ``kernel``'s ``drivers`` (``stats_block`` keeping ``statistics``);
    by default ``integrate_network`` for networks and stimuli, else the other three."""
    network = kernel.coupling is not None or bool(kernel.stimuli)
    if drivers is None:
        drivers = ("integrate_network",) if network else DRIVERS[:3]
    source = kernel_source(kernel)
    module = ir.Module(name=f"brainspec kernel {kernel.key}")
    kept = tuple(s for s in STATISTICS if s in statistics)
    if {"integrate_block", "stats_block"} & set(drivers):
        _define_vexp(module)
    for name in drivers:
        if name not in DRIVERS:
            raise ValueError(f"unknown driver {name!r}; the drivers are {DRIVERS}")
        if name == "integrate_network":
            _network_driver(module, kernel, source)
            continue
        lanes = 1 if name == "integrate_serial" else BLOCK
        _driver(module, name, kernel, source, lanes, kept if name == "stats_block" else None)
    return module
