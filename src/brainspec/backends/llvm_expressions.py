"""The expression translator of the llvm backend: kernel-source expressions to LLVM IR.

:class:`_Expressions` emits the IR of one expression of the kernel source (the small Python
subset the code generator writes) at a builder's position; :func:`_define_vexp` defines the
branch-free ``exp`` it calls in the block drivers of :mod:`brainspec.backends.llvm_source`.
"""

from __future__ import annotations

import ast
import contextlib
import math

from llvmlite import ir

from brainspec.errors import SpecError

__all__ = ["LIBM"]

F64, I64, I32, I1 = ir.DoubleType(), ir.IntType(64), ir.IntType(32), ir.IntType(1)

#: namespace functions that are libm calls, by their C names
_LIBM_CALLS = {
    "tan": "tan", "tanh": "tanh", "sinh": "sinh", "cosh": "cosh", "arcsin": "asin",
    "arccos": "acos", "arctan": "atan", "arctan2": "atan2", "erf": "erf", "erfc": "erfc",
}  # fmt: skip
#: namespace functions that are LLVM intrinsics
_INTRINSICS = {
    "log": "llvm.log.f64", "sqrt": "llvm.sqrt.f64", "sin": "llvm.sin.f64",
    "cos": "llvm.cos.f64", "floor": "llvm.floor.f64", "ceil": "llvm.ceil.f64",
    "abs_": "llvm.fabs.f64",
}  # fmt: skip
#: the C functions compiled code may call (intrinsics may become libm calls too)
LIBM = (*_LIBM_CALLS.values(), "exp", "log", "sin", "cos", "pow", "fmod", "floor", "ceil")

_COMPARISONS = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "=="}
_ARITHMETIC = {ast.Add: "fadd", ast.Sub: "fsub", ast.Mult: "fmul", ast.Div: "fdiv"}


def _f(value: float) -> ir.Constant:
    return ir.Constant(F64, value)


def _i(value: int) -> ir.Constant:
    return ir.Constant(I64, value)


def _declare(module: ir.Module, name: str, args) -> ir.Function:
    """The function ``name`` of ``module`` (declared on first use)."""
    if name in module.globals:
        return module.globals[name]
    return ir.Function(module, ir.FunctionType(F64, args), name)


class _Expressions:
    """Emits the IR of kernel-source expressions at ``builder``'s position.

    Values are ``double`` or, for comparisons and logic, ``i1``; each is converted where the
    other is needed (``True`` is 1.0; a number is true when it is not 0, nan included).
    ``functions`` maps user function names to their (arguments, body expression); their calls
    are written out. ``_vexp`` is the branch-free ``exp`` (:func:`_define_vexp`, defined on
    first use), which the drivers call in loops that should vectorise.
    """

    def __init__(self, module: ir.Module, builder: ir.IRBuilder, functions: dict):
        self.module, self.b, self.functions = module, builder, functions

    def number(self, value):
        return self.b.uitofp(value, F64) if value.type == I1 else value

    def truth(self, value):
        return value if value.type == I1 else self.b.fcmp_unordered("!=", value, _f(0.0))

    def call(self, name: str, *args):
        return self.b.call(_declare(self.module, name, [F64] * len(args)), args)

    def emit(self, node: ast.expr, env: dict):
        """The value of ``node`` with the names of ``env`` bound."""
        b = self.b
        if isinstance(node, ast.Constant) and isinstance(node.value, bool):
            return ir.Constant(I1, int(node.value))
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return _f(float(node.value))
        if isinstance(node, ast.Name):
            if node.id in env:
                return env[node.id]
            if node.id in ("pi", "nan"):
                return _f(math.pi if node.id == "pi" else math.nan)
        elif isinstance(node, ast.BinOp) and isinstance(node.op, (*_ARITHMETIC, ast.Mod)):
            left, right = (self.emit(n, env) for n in (node.left, node.right))
            return self.arithmetic(node.op, left, right)
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            return self._power(self.number(self.emit(node.left, env)), node.right, env)
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return b.fneg(self.number(self.emit(node.operand, env)))
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.UAdd):
            return self.number(self.emit(node.operand, env))
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            return b.not_(self.truth(self.emit(node.operand, env)))
        elif isinstance(node, ast.Compare) and len(node.ops) == 1:
            left, right = (self.emit(n, env) for n in (node.left, node.comparators[0]))
            value = self.comparison(node.ops[0], left, right)
            if value is not None:
                return value
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            args = [self.emit(a, env) for a in node.args]
            if node.func.id in self.functions:
                names, body = self.functions[node.func.id]
                return self.emit(body, dict(zip(names, map(self.number, args), strict=True)))
            value = self._namespace(node.func.id, args)
            if value is not None:
                return value
        raise SpecError(
            f"the llvm backend cannot compile '{ast.unparse(node)}'",
            hint="run this model with backend='numba' or 'numpy'",
        )

    def arithmetic(self, op: ast.operator, left, right):
        """``left op right`` (``+ - * /`` or ``%``, Python's floored remainder) on doubles."""
        left, right = self.number(left), self.number(right)
        if isinstance(op, ast.Mod):
            return self._mod(left, right)
        return getattr(self.b, _ARITHMETIC[type(op)])(left, right)

    def comparison(self, op: ast.cmpop, left, right):
        """``left op right`` on doubles (``None`` for an operator it does not have)."""
        left, right = self.number(left), self.number(right)
        if isinstance(op, ast.NotEq):
            return self.b.fcmp_unordered("!=", left, right)
        if type(op) in _COMPARISONS:
            return self.b.fcmp_ordered(_COMPARISONS[type(op)], left, right)
        return None

    def _power(self, base, exponent: ast.expr, env: dict):
        """``base ** exponent``: a product for the integer constants numpy squares, ``powi``
        for other integer constants, else ``pow``."""
        with contextlib.suppress(ValueError, TypeError, SyntaxError):
            n = ast.literal_eval(exponent)
            if isinstance(n, (int, float)) and float(n).is_integer() and abs(n) < 2**31:
                if n == 2:
                    return self.b.fmul(base, base)
                powi = _declare(self.module, "llvm.powi.f64.i32", [F64, I32])
                return self.b.call(powi, [base, ir.Constant(I32, int(n))])
        return self.call("llvm.pow.f64", base, self.number(self.emit(exponent, env)))

    def _namespace(self, name: str, args: list):
        """A call of the backend namespace (``None`` for a name it does not have)."""
        b = self.b
        if name == "where":
            cond, yes, no = args
            if not (yes.type == no.type == I1):
                yes, no = self.number(yes), self.number(no)
            return b.select(self.truth(cond), yes, no)
        if name in ("logical_and", "logical_or"):
            left, right = map(self.truth, args)
            return b.and_(left, right) if name == "logical_and" else b.or_(left, right)
        if name == "logical_not":
            return b.not_(self.truth(args[0]))
        x = [self.number(a) for a in args]
        if name == "exp":
            return self.call("llvm.exp.f64", *x)
        if name == "_vexp":
            if name not in self.module.globals:
                _define_vexp(self.module)
            return self.call(name, *x)
        if name in _INTRINSICS:
            return self.call(_INTRINSICS[name], *x)
        if name in _LIBM_CALLS:
            return self.call(_LIBM_CALLS[name], *x)
        if name in ("minimum", "maximum"):  # nan if either is nan
            a, c = x
            keep = b.fcmp_ordered("<=" if name == "minimum" else ">=", a, c)
            return b.select(b.or_(b.fcmp_unordered("uno", a, a), keep), a, c)
        if name == "sign":
            (v,) = x
            return self._select_sign(v, _f(-1.0), _f(0.0), _f(1.0))
        if name == "heaviside":
            v, h0 = x
            return self._select_sign(v, _f(0.0), h0, _f(1.0))
        if name == "mod":
            return self._mod(*x)
        return None

    def _select_sign(self, v, below, at, above):
        """``below`` for v < 0, ``at`` for 0, ``above`` for v > 0, nan for nan."""
        b = self.b
        value = b.select(b.fcmp_ordered("==", v, _f(0.0)), at, _f(math.nan))
        value = b.select(b.fcmp_ordered(">", v, _f(0.0)), above, value)
        return b.select(b.fcmp_ordered("<", v, _f(0.0)), below, value)

    def _mod(self, a, c):
        """numpy's ``mod``: the remainder with the sign of the divisor (0 takes its sign)."""
        b = self.b
        rem = b.frem(a, c)
        differ = b.xor(b.fcmp_ordered("<", c, _f(0.0)), b.fcmp_ordered("<", rem, _f(0.0)))
        shift = b.and_(b.fcmp_unordered("!=", rem, _f(0.0)), differ)
        rem = b.select(shift, b.fadd(rem, c), rem)
        zero = self.call("llvm.copysign.f64", _f(0.0), c)
        return b.select(b.fcmp_ordered("==", rem, _f(0.0)), zero, rem)


# -- the branch-free exp -------------------------------------------------------------------------
_INV_LN2 = 1.44269504088896338700e00
_LN2_HI, _LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10
_SHIFT = 6755399441055744.0  # 1.5 * 2**52
_P = (1.66666666666666019037e-01, -2.77777777770155933842e-03, 6.61375632143793436117e-05,
      -1.65339022054652515390e-06, 4.13813679705723846039e-08)  # fmt: skip


def _define_vexp(module: ir.Module) -> None:
    """``_vexp``: numba's :func:`~brainspec.backends.numba.vexp` (Cody-Waite reduction and
    fdlibm's Remez constants, within 1 ulp), operation for operation, inlined where it is called
    so that loops calling it vectorise."""
    fn = ir.Function(module, ir.FunctionType(F64, [F64]), "_vexp")
    fn.linkage = "internal"
    fn.attributes.add("alwaysinline")
    b = ir.IRBuilder(fn.append_basic_block())
    (x,) = fn.args
    xc = b.select(b.fcmp_ordered("<", x, _f(710.0)), x, _f(710.0))
    xc = b.select(b.fcmp_ordered(">", xc, _f(-746.0)), xc, _f(-746.0))
    shifted = b.fadd(b.fmul(xc, _f(_INV_LN2)), _f(_SHIFT))
    kf = b.fsub(shifted, _f(_SHIFT))
    k = b.sub(b.bitcast(shifted, I64), b.bitcast(_f(_SHIFT), I64))
    hi = b.fsub(xc, b.fmul(kf, _f(_LN2_HI)))
    lo = b.fmul(kf, _f(_LN2_LO))
    r = b.fsub(hi, lo)
    rr = b.fmul(r, r)
    poly = _f(_P[4])
    for coefficient in reversed(_P[:4]):
        poly = b.fadd(_f(coefficient), b.fmul(rr, poly))
    c = b.fsub(r, b.fmul(rr, poly))
    y = b.fsub(_f(1.0), b.fsub(b.fsub(lo, b.fdiv(b.fmul(r, c), b.fsub(_f(2.0), c))), hi))
    half = b.ashr(k, _i(1))
    first = b.bitcast(b.shl(b.add(half, _i(1023)), _i(52)), F64)
    second = b.bitcast(b.shl(b.add(b.sub(k, half), _i(1023)), _i(52)), F64)
    result = b.fmul(b.fmul(y, first), second)
    b.ret(b.select(b.fcmp_ordered("==", x, x), result, b.fadd(x, x)))
