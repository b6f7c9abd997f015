"""The LLVM printer of the drivers: the module the llvm backend compiles.

:func:`render_module` translates the drivers of :mod:`brainspec.backends.loops` (described
once, as a small subset of Python) into one LLVM module; the kernel's step is already written
out in them, and each of its expressions becomes straight-line IR
(:mod:`brainspec.backends.llvm_expressions`). No Python type inference is involved: a value is
a ``double``, an ``i64`` (integer constants, sizes, loop counters, integer arrays and what is
computed from them alone) or an ``i1`` (comparisons), which is why this backend compiles in
tens of milliseconds where numba takes about a second.

A driver becomes ``void <name>(<array pointers>, <scalars>, <sizes>)``: the arguments as
:class:`~brainspec.backends.driver_spec.Driver` lists them, then its sizes (``i64``). Arrays are
C-contiguous, indexed by their declared shapes; a name assigned once is an SSA value, one
assigned again a stack slot (promoted to registers by LLVM); ``for ... in range`` is a loop
with a counter, ``zeros``/``empty`` a local array on the stack.

Semantics are numpy's: IEEE division (inf and nan, no exceptions), ``minimum``/``maximum``
propagate nan, ``mod`` is the floored remainder, ``sign``/``heaviside`` give nan for nan;
integer ``%`` and ``//`` are Python's.

Examples
--------
>>> from brainspec import Dynamics
>>> from brainspec.lower.program import lower
>>> from brainspec.lower.kernel import KernelSpec
>>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
>>> text = str(render_module(KernelSpec(lower(d), "Euler")))
>>> [f'define void @"{name}"' in text for name in DRIVERS]  # no network: not the last two
[True, True, True, False, False]
"""

from __future__ import annotations

import ast
import contextlib
import math
from collections import Counter

from llvmlite import ir

from brainspec.backends.llvm_expressions import (
    F64,
    I64,
    LIBM,
    _Expressions,
    _f,
    _i,
)
from brainspec.backends.loops import DRIVERS, STATISTICS, Driver, driver, vector_functions
from brainspec.errors import SpecError, refuse_deep_nesting
from brainspec.lower.kernel import KernelSpec, kernel_source

__all__ = ["DRIVERS", "LIBM", "render_module"]

_TYPES = {"f64": F64, "i64": I64}
_INTEGER = {ast.Add: "add", ast.Sub: "sub", ast.Mult: "mul"}
_BUILTINS = ("float", "int", "abs", "min", "max")
_ICMP = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!="}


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


def _assigned_again(tree: ast.AST) -> set[str]:
    """The names a function body assigns more than once (or augments): they need a slot."""
    counts = Counter()
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign):
            counts.update(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AugAssign) and isinstance(node.target, ast.Name):
            counts[node.target.id] += 2
    return {name for name, count in counts.items() if count > 1}


class _Translator(_Expressions):
    """Emits one :class:`~brainspec.backends.driver_spec.Driver` as an LLVM function."""

    def __init__(self, module: ir.Module, spec: Driver, functions: dict):
        arrays, scalars = spec.arrays, spec.scalars
        signature = [F64.as_pointer() if a.dtype == "f64" else I64.as_pointer() for a in arrays]
        signature += [_TYPES[kind] for _, kind in scalars] + [I64] * len(spec.sizes)
        fn = ir.Function(module, ir.FunctionType(ir.VoidType(), signature), spec.name)
        entry = fn.append_basic_block("entry")
        super().__init__(module, ir.IRBuilder(fn.append_basic_block("body")), functions)
        self.slots_at = ir.IRBuilder(entry)  # stack slots go to the entry block
        names = [a.name for a in arrays] + [n for n, _ in scalars] + [n for n, *_ in spec.sizes]
        self.values = dict(zip(names, fn.args, strict=True))
        for array in arrays:
            self.values[array.name].add_attribute("noalias")
        self.arrays = {a.name: (a.dtype, a.shape) for a in arrays}
        tree = ast.parse(f"def {spec.name}():\n{spec.body}")
        self.again = _assigned_again(tree)
        self.slots: dict[str, ir.AllocaInstr] = {}
        self.statements(tree.body[0].body)
        self.b.ret_void()
        self.slots_at.branch(fn.blocks[1])

    # -- values -----------------------------------------------------------------------------
    def number(self, value):
        if isinstance(value, ir.Constant) and value.type == I64:
            return _f(float(value.constant))
        if value.type == I64:
            return self.b.sitofp(value, F64)
        return super().number(value)

    def emit(self, node: ast.expr, env=None):
        b = self.b
        if isinstance(node, ast.Constant) and type(node.value) is int:
            return _i(node.value)
        if isinstance(node, ast.Name) and not (env and node.id in env):
            if node.id in self.slots:
                return b.load(self.slots[node.id])
            if node.id in self.values:
                return self.values[node.id]
            if node.id == "inf":
                return _f(math.inf)
        if isinstance(node, ast.Subscript):
            return b.load(self.element(node))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            value = self.emit(node.operand, env)
            if value.type == I64:
                return _i(-value.constant) if isinstance(value, ir.Constant) else b.neg(value)
            return b.fneg(self.number(value))
        if isinstance(node, ast.IfExp):
            test, yes, no = (self.emit(n, env) for n in (node.test, node.body, node.orelse))
            if yes.type != no.type:
                yes, no = self.number(yes), self.number(no)
            return b.select(self.truth(test), yes, no)
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) in _BUILTINS:
            return self.builtin(node.func.id, [self.emit(a, env) for a in node.args])
        return super().emit(node, env or {})

    def arithmetic(self, op: ast.operator, left, right):
        """``left op right``; on two ``i64`` values as Python has it (``/`` gives a double,
        ``%`` is floored)."""
        if not left.type == right.type == I64:
            return super().arithmetic(op, left, right)
        b = self.b
        if type(op) in _INTEGER:
            return getattr(b, _INTEGER[type(op)])(left, right)
        if isinstance(op, ast.Div):
            return b.fdiv(self.number(left), self.number(right))
        r = b.srem(left, right)  # % : the remainder with the divisor's sign
        differ = b.xor(b.icmp_signed("<", r, _i(0)), b.icmp_signed("<", right, _i(0)))
        return b.select(b.and_(b.icmp_signed("!=", r, _i(0)), differ), b.add(r, right), r)

    def comparison(self, op: ast.cmpop, left, right):
        if left.type == right.type == I64 and type(op) in _ICMP:
            return self.b.icmp_signed(_ICMP[type(op)], left, right)
        return super().comparison(op, left, right)

    def builtin(self, name: str, values: list):
        """Python's ``float``, ``int``, ``abs``, ``min`` and ``max`` of the ``values``."""
        b = self.b
        if name == "float":
            return self.number(values[0])
        if name == "int":
            (v,) = values
            return v if v.type == I64 else b.fptosi(self.number(v), I64)
        if name == "abs":
            return self.call("llvm.fabs.f64", self.number(values[0]))
        a, c = values  # min and max: the first unless the second is beyond it
        if a.type == c.type == I64:
            return b.select(b.icmp_signed("<" if name == "min" else ">", c, a), c, a)
        a, c = self.number(a), self.number(c)
        return b.select(b.fcmp_ordered("<" if name == "min" else ">", c, a), c, a)

    def element(self, node: ast.Subscript):
        """The address of ``array[i, j, ...]`` (C order, the array's declared shape)."""
        name = node.value.id
        _, shape = self.arrays[name]
        index = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
        flat = self.emit(index[0])
        for size, i in zip(shape[1:], index[1:], strict=True):
            size = _i(size) if isinstance(size, int) else self.values[size]
            flat = self.b.add(self.b.mul(flat, size), self.emit(i))
        return self.b.gep(self.values[name], [flat])

    def refused(self, node) -> SpecError:
        return SpecError(
            f"the llvm backend cannot compile '{ast.unparse(node)}'",
            hint="run this model with backend='numba' or 'numpy'",
        )

    # -- statements ---------------------------------------------------------------------------
    def statements(self, nodes: list[ast.stmt]) -> None:
        for node in nodes:
            self.statement(node)

    def statement(self, node: ast.stmt) -> None:
        b = self.b
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
            return  # a docstring
        if isinstance(node, ast.AugAssign):
            value = ast.BinOp(ast.Name(node.target.id, ast.Load())
                              if isinstance(node.target, ast.Name) else node.target,
                              node.op, node.value)  # fmt: skip
            node = ast.Assign([node.target], value)
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            (target,) = node.targets
            call = node.value
            if (isinstance(target, ast.Name) and isinstance(call, ast.Call)
                    and getattr(call.func, "id", None) in ("zeros", "empty")):  # fmt: skip
                self.local_array(target.id, call)
            elif isinstance(target, ast.Subscript):
                value = self.emit(node.value)
                dtype, _ = self.arrays[target.value.id]
                value = self.number(value) if dtype == "f64" else value
                b.store(value, self.element(target))
            elif isinstance(target, ast.Name):
                self.assign(target.id, self.emit(node.value))
            else:
                raise self.refused(node)
        elif (
            isinstance(node, ast.For)
            and isinstance(node.target, ast.Name)
            and isinstance(node.iter, ast.Call)
            and getattr(node.iter.func, "id", None) == "range"
        ):
            bounds = [self.emit(a) for a in node.iter.args]
            start, stop = (_i(0), *bounds) if len(bounds) == 1 else bounds
            with _loop(b, start, stop) as i:
                self.values[node.target.id] = i
                self.statements(node.body)
        elif isinstance(node, ast.If):
            test = self.truth(self.emit(node.test))
            if node.orelse:
                with b.if_else(test) as (then, otherwise):
                    with then:
                        self.statements(node.body)
                    with otherwise:
                        self.statements(node.orelse)
            else:
                with b.if_then(test):
                    self.statements(node.body)
        else:
            raise self.refused(node)

    def assign(self, name: str, value) -> None:
        """``name = value``: an SSA value, or a store to the name's slot when it is assigned
        again (the slot's type is the first value's; floats stay floats)."""
        if name not in self.again:
            self.values[name] = value
            return
        if name not in self.slots:
            self.slots[name] = self.slots_at.alloca(value.type, name=name)
        slot = self.slots[name]
        kind = slot.type.pointee
        if kind == F64:
            value = self.number(value)
        elif kind != value.type:
            raise SpecError(f"the llvm backend: '{name}' changes type ({kind} -> {value.type})")
        self.b.store(value, slot)

    def local_array(self, name: str, call: ast.Call) -> None:
        """``name = zeros(n)`` or ``empty(n)``: a local array of doubles on the stack, made in
        the entry block (so its size may depend on the arguments only)."""
        body, self.b = self.b, self.slots_at
        try:
            array = self.b.alloca(F64, size=self.emit(call.args[0]), name=name)
        finally:
            self.b = body
        size = array.operands[0]
        if call.func.id == "zeros":
            with _loop(self.b, _i(0), size) as r:
                self.b.store(_f(0.0), self.b.gep(array, [r]))
        self.values[name] = array
        self.arrays[name] = ("f64", (None,))


@refuse_deep_nesting
def render_module(kernel: KernelSpec, drivers=None, statistics=STATISTICS) -> ir.Module:
    """The LLVM module of ``kernel``'s ``drivers`` (``stats_block`` keeping ``statistics``);
    by default ``integrate_network`` for networks and stimuli, else the other three."""
    network = kernel.coupling is not None or bool(kernel.stimuli)
    if drivers is None:
        drivers = ("integrate_network",) if network else DRIVERS[:3]
    functions = _user_functions(kernel_source(kernel) + "\n" + vector_functions(kernel))
    module = ir.Module(name=f"brainspec kernel {kernel.key}")
    for name in drivers:
        _Translator(module, driver(kernel, name, statistics), functions)
    return module
