"""The limits of the equation parser: what no text may exceed, so that none can hang it.

The syntax tree's depth is checked before anything is built, the constants while they are
built (sympy evaluates huge or deeply nested ones exactly, which can take forever) and the
result once it is built (nothing infinite, complex or beyond a double). The numbers are
described in :mod:`brainspec.symbolic.parse`.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable
from typing import NoReturn

import mpmath
import sympy

from brainspec.errors import SpecError
from brainspec.symbolic.source import EquationSource

MAX_DEPTH = 64  # nesting of the syntax tree (long + and * chains count as one level)
MAX_INT_DIGITS = 100  # digits of one integer literal
MAX_DIGITS = 1000  # digits of any constant, written or computed
_MAX_EXP_ARG = math.log10(MAX_DIGITS * math.log(10))  # log10 |c| above which exp(c) is too big
_SMALL = 40  # nodes: sympy evaluates functions of bigger arguments slowly, so they stay unevaluated
_MAX_CONDITIONAL = 2  # where/if inside one condition: sympy expands them all (2**n pieces)
_MAX_NESTING = 2  # functions (and roots) nested in a constant, as in sqrt(2 + log(3))

#: raises the SpecError of a message (and hint) at the node being built
Fail = Callable[..., NoReturn]


def _small(*args: sympy.Basic) -> bool:
    """Whether `args` have at most _SMALL nodes in all (counting stops there)."""
    budget = _SMALL
    for arg in args:
        for _ in sympy.preorder_traversal(arg):
            budget -= 1
            if budget < 0:
                return False
    return True


def _nesting(expr: sympy.Basic) -> int:
    """How deeply functions and roots nest in `expr` (sums, products, integer powers are free)."""
    if not expr.args:
        return 0
    free = expr.is_Add or expr.is_Mul or (expr.is_Pow and expr.exp.is_Integer)
    return max(map(_nesting, expr.args)) + (not free)


def _chain_group(node: ast.AST) -> int:
    """1 for ``+ -``, 2 for ``* /``, else 0: a chain of one group is built flat."""
    if isinstance(node, ast.BinOp):
        if isinstance(node.op, (ast.Add, ast.Sub)):
            return 1
        if isinstance(node.op, (ast.Mult, ast.Div)):
            return 2
    return 0


def _check_depth(root: ast.AST, source: EquationSource) -> None:
    """Refuse trees nested deeper than MAX_DEPTH (iteratively: this cannot overflow)."""
    stack = [(root, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            msg = f"equation is too deeply nested (more than {MAX_DEPTH} levels)"
            raise SpecError(source.message(msg, *source.span(node)))
        group = _chain_group(node)
        for child in ast.iter_child_nodes(node):
            if not isinstance(child, (ast.expr, ast.keyword)):
                continue  # contexts, operators; comprehensions and lambdas are refused anyway
            flat = group and child is getattr(node, "left", None) and _chain_group(child) == group
            stack.append((child, depth if flat else depth + 1))


def _check_conditionals(fail: Fail, cond: sympy.Basic) -> None:
    """Refuse a whole condition with more where/if inside than sympy expands quickly."""
    count = sum(isinstance(sub, sympy.Piecewise) for sub in sympy.preorder_traversal(cond))
    if count > _MAX_CONDITIONAL:
        msg = f"more than {_MAX_CONDITIONAL} conditional values (where, if) in one condition"
        fail(msg, hint="compute them in derived variables")


def _check_power(fail: Fail, base: sympy.Expr, exponent: sympy.Expr) -> None:
    """Refuse ``c1 ** c2`` whose exact value would be huge (it would take forever)."""
    _check_constants(fail, base, exponent)
    if base == 0:
        if exponent.is_extended_negative:
            fail("division by zero (0 to a negative power)")
        return
    size, magnitude = _log10_abs(exponent), _log10_abs(base)
    if size == -math.inf:
        return
    digits = max([abs(magnitude or 0.0)] + [_digits(r) for r in base.atoms(sympy.Rational)])
    if size is None or magnitude is None or size > 3 or 10**size * digits > MAX_DIGITS:
        fail(f"constant power too large (more than {MAX_DIGITS} digits)")


def _check_constants(fail: Fail, *args: sympy.Expr) -> None:
    """Refuse constants on which sympy's exact evaluation would take forever."""
    for arg in args:
        if arg.is_number and not arg.is_Number:
            if _nesting(arg) >= _MAX_NESTING:  # sympy simplifies deep ones exponentially slowly
                msg = f"constant expression nested too deeply (at most {_MAX_NESTING} functions)"
                fail(msg, hint="compute it as a parameter value")
            size = _log10_abs(arg)
            if size is None or size > MAX_DIGITS:
                fail(f"constant too large (more than {MAX_DIGITS} digits)")


def _check_exp(fail: Fail, arg: sympy.Expr) -> None:
    """Refuse ``exp(c)`` of a constant too large: exp(n*log(2)) is 2**n, computed exactly."""
    if arg.is_number:
        size = _log10_abs(arg)
        if size is None or size > _MAX_EXP_ARG:
            fail(f"constant too large (more than {MAX_DIGITS} digits)")


def _digits(number: sympy.Rational) -> float:
    return max(math.log10(abs(number.p) or 1), math.log10(number.q))


def _log10_abs(value: sympy.Expr) -> float | None:
    """log10 of ``|value|`` for a constant (-inf for zero), or None when it cannot be told."""
    if value.is_Rational:
        return -math.inf if value == 0 else math.log10(abs(value.p)) - math.log10(value.q)
    try:
        parts = value.evalf(15).as_real_imag()
        size = mpmath.hypot(*[mpmath.mpf(sympy.Float(p)._mpf_) for p in parts])
    except Exception:  # evalf fails in many ways; the constant is then refused
        return None
    if not mpmath.isfinite(size):
        return None
    return -math.inf if size == 0 else float(mpmath.log10(size))


_BAD_ATOMS = {
    sympy.zoo: "is infinite or undefined (division by zero?)",
    sympy.oo: "is infinite",
    -sympy.oo: "is infinite",
    sympy.nan: "is undefined (NaN)",
    sympy.I: "is complex-valued (square root or logarithm of a negative constant?)",
}


def _check_result(expr: sympy.Basic, source: EquationSource) -> None:
    """Refuse results that cannot be simulated or written back as text."""
    for sub in sympy.preorder_traversal(expr):
        if sub in _BAD_ATOMS:
            raise SpecError(source.message(f"the expression {_BAD_ATOMS[sub]}"))
        if isinstance(sub, sympy.Float):
            double = float(sub)
            if not math.isfinite(double) or sympy.Float(double)._mpf_ != sub._mpf_:
                raise SpecError(source.message("a constant is outside the range of a double"))
        elif isinstance(sub, sympy.Rational) and _digits(sub) > MAX_DIGITS:
            raise SpecError(source.message(f"a constant has more than {MAX_DIGITS} digits"))
