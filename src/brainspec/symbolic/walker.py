"""The walker of the equation grammar: whitelisted Python syntax nodes to sympy objects.

Anything outside the grammar of :mod:`brainspec.symbolic.parse` is a
:class:`~brainspec.errors.SpecError` with carets under the culprit; the limits on what is
built are :mod:`brainspec.symbolic.limits`.
"""

from __future__ import annotations

import ast
import math
import unicodedata
from functools import partial

import sympy

from brainspec.errors import SpecError, did_you_mean
from brainspec.symbolic.functions import FUNCTIONS, _mod, _piecewise, _power
from brainspec.symbolic.limits import (
    MAX_INT_DIGITS,
    Fail,
    _chain_group,
    _check_conditionals,
    _check_constants,
    _check_exp,
    _check_power,
    _small,
)
from brainspec.symbolic.source import EquationSource

_FORBIDDEN = {
    ast.Attribute: "attribute access ('.')",
    ast.Subscript: "subscripts ('[...]')",
    ast.Lambda: "lambda",
    ast.JoinedStr: "f-strings",
    ast.Starred: "starred expressions ('*')",
    ast.NamedExpr: "assignment expressions (':=')",
    ast.GeneratorExp: "generator expressions",
    **dict.fromkeys([ast.ListComp, ast.SetComp, ast.DictComp], "comprehensions"),
    **{t: f"{t.__name__.lower()}s" for t in (ast.List, ast.Tuple, ast.Set, ast.Dict, ast.Slice)},
}
_OPERATORS = {
    ast.BitXor: ("'^'", "use ** for powers"),
    ast.BitAnd: ("'&'", "use 'and' to combine conditions"),
    ast.BitOr: ("'|'", "use 'or' to combine conditions"),
    ast.MatMult: ("'@'", "use * for products"),
    ast.LShift: ("'<<'", None),
    ast.RShift: ("'>>'", None),
}
_COMPARE = {ast.Lt: sympy.Lt, ast.LtE: sympy.Le, ast.Gt: sympy.Gt, ast.GtE: sympy.Ge}
_COMPARE |= {ast.Eq: sympy.Eq, ast.NotEq: sympy.Ne}


def _is_not(node: ast.AST) -> bool:
    return isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not)


def _is_condition(node: ast.AST) -> bool:
    """Whether `node` reads as a condition: a comparison, and/or/not, or where(c, c1, c2)."""
    if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "where" and node.args[1:]:
        return _is_condition(node.args[1])
    is_bool = isinstance(node, ast.Constant) and isinstance(node.value, bool)
    return is_bool or isinstance(node, (ast.Compare, ast.BoolOp)) or _is_not(node)


class _Walker:
    """Turns whitelisted syntax nodes into sympy objects; anything else is an error."""

    def __init__(self, source: EquationSource, known, functions):
        self.source = source
        # Python folds identifiers to NFKC ("𝑥" is read as "x"): names are looked up folded
        self.known = None if known is None else {_folded(k): k for k in known}
        self.functions = {_folded(k): (k, n) for k, n in (functions or {}).items()}

    def fail(self, node: ast.AST, message: str, hint: str | None = None):
        raise SpecError(self.source.message(message, *self.source.span(node)), hint=hint)

    def at(self, node: ast.AST) -> Fail:
        """:meth:`fail` at `node`, for the checks of :mod:`brainspec.symbolic.limits`."""
        return partial(self.fail, node)

    def value(self, node: ast.AST) -> sympy.Expr:
        return self._guarded(self._value, node)

    def condition(self, node: ast.AST) -> sympy.Basic:
        return self._guarded(self._condition, node)

    def test(self, node: ast.AST) -> sympy.Basic:
        """A whole condition: sympy expands every where/if inside it, so allow only a few."""
        cond = self.condition(node)
        _check_conditionals(self.at(node), cond)
        return cond

    def _guarded(self, build, node: ast.AST) -> sympy.Basic:
        try:
            return build(node)
        except (SpecError, RecursionError, MemoryError):
            raise
        except Exception as err:  # sympy refused to build it
            self.fail(node, f"cannot build this expression ({err})")

    def _value(self, node: ast.AST) -> sympy.Expr:
        if isinstance(node, ast.Constant):
            return self.number(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.BinOp):
            return self.binop(node)
        if isinstance(node, ast.UnaryOp) and not isinstance(node.op, ast.Not):
            if isinstance(node.op, ast.Invert):
                self.fail(node, "'~' is not allowed", hint="use 'not' to negate a condition")
            operand = self.value(node.operand)
            return -operand if isinstance(node.op, ast.USub) else operand
        if isinstance(node, ast.IfExp):
            cond = self.test(node.test)
            pieces = (cond, self.value(node.body), self.value(node.orelse))
            return _piecewise(*pieces, evaluate=_small(cond))
        if isinstance(node, ast.Call):
            return self.call(node)
        if isinstance(node, (ast.Compare, ast.BoolOp)) or _is_not(node):
            what = "a comparison" if isinstance(node, ast.Compare) else "a condition"
            self.fail(node, f"{what} is not a value", hint="use where(condition, a, b)")
        self.forbidden(node)

    def forbidden(self, node: ast.AST):
        if isinstance(node, ast.Attribute):
            known = node.attr in FUNCTIONS or node.attr in self.functions
            hint = f"write {node.attr}(...)" if known else None
            self.fail(node, "attribute access ('.') is not allowed", hint=hint)
        what = _FORBIDDEN.get(type(node), type(node).__name__)
        self.fail(node, f"{what} not allowed in an equation")

    def number(self, node: ast.Constant) -> sympy.Number:
        value = node.value
        if isinstance(value, bool):
            self.fail(node, f"{value} can only be used as a condition")
        if isinstance(value, int):
            if abs(value) >= 10**MAX_INT_DIGITS:
                self.fail(node, f"integer literal has more than {MAX_INT_DIGITS} digits")
            return sympy.Integer(value)
        if isinstance(value, float):
            if not math.isfinite(value):
                self.fail(node, "number is too large (it overflows to infinity)")
            return sympy.Float(value)
        kind = {complex: "complex numbers", str: "strings", bytes: "bytes"}.get(type(value))
        self.fail(node, f"{kind or repr(value)} not allowed in an equation")

    def name(self, node: ast.Name) -> sympy.Expr:
        name = node.id
        if self.known is None:
            return sympy.pi if name == "pi" else sympy.Symbol(name)
        if name in self.known:
            return sympy.Symbol(self.known[name])
        if name == "pi":
            return sympy.pi
        is_function = name in self.functions or name in FUNCTIONS
        hint = f"'{name}' is a function: call it as {name}(...)" if is_function else None
        self.fail(node, f"unknown name '{name}'{did_you_mean(name, self.known)}", hint=hint)

    def binop(self, node: ast.BinOp) -> sympy.Expr:
        if group := _chain_group(node):
            return self.chain(node, group)
        if not isinstance(node.op, (ast.Pow, ast.Mod, ast.FloorDiv)):
            symbol, hint = _OPERATORS.get(type(node.op), (type(node.op).__name__, None))
            self.fail(node, f"operator {symbol} is not allowed", hint=hint)
        left, right = self.value(node.left), self.value(node.right)
        if isinstance(node.op, ast.Pow):
            if left.is_number and right.is_number:
                _check_power(self.at(node), left, right)
            return _power(left, right)
        _check_constants(self.at(node), left, right)
        if right == 0:
            self.fail(node.right, "division by zero")
        if isinstance(node.op, ast.Mod):
            return _mod(left, right)
        return sympy.floor(left / right, evaluate=_small(left, right))

    def chain(self, node: ast.BinOp, group: int) -> sympy.Expr:
        """Build ``a + b - c ...`` or ``a * b / c ...`` as one Add or Mul, without recursion."""
        rights = []
        while _chain_group(node) == group:
            rights.append((node.op, node.right))
            node = node.left
        terms = [self.value(node)]
        for op, right in reversed(rights):
            term = self.value(right)
            if isinstance(op, ast.Div):
                if term == 0:
                    self.fail(right, "division by zero")
                term = sympy.Pow(term, -1)
            terms.append(-term if isinstance(op, ast.Sub) else term)
        return sympy.Add(*terms) if group == 1 else sympy.Mul(*terms)

    def call(self, node: ast.Call, condition: bool = False) -> sympy.Basic:
        if not isinstance(node.func, ast.Name):
            if isinstance(node.func, ast.Attribute):
                self.forbidden(node.func)
            self.fail(node.func, "only named functions can be called")
        name, args, count = node.func.id, node.args, len(node.args)
        for kw in node.keywords:
            what = "'**' unpacking" if kw.arg is None else "keyword arguments"
            self.fail(kw, f"{what} not allowed", hint=f"pass arguments by position: {name}(...)")
        for arg in args:
            if isinstance(arg, ast.Starred):
                self.fail(arg, "starred arguments ('*') are not allowed")
        if name in self.functions:
            declared, arity = self.functions[name]
            if count != arity:
                self.fail(node, f"function '{declared}' takes {_args(arity)}, got {count}")
            return sympy.Function(declared)(*[self.value(a) for a in args])
        if name not in FUNCTIONS:
            if (self.known is not None and name in self.known) or name == "pi":
                self.fail(node.func, f"'{name}' is not a function")
            names = sorted({*FUNCTIONS, *(k for k, _ in self.functions.values())})
            close = did_you_mean(name, names)
            self.fail(
                node.func, f"unknown function '{name}'{close}", hint=f"known: {', '.join(names)}"
            )
        low, high, build = FUNCTIONS[name]
        if count < low or (high is not None and count > high):
            expected = _args(low) if low == high else f"{low} or {_args(high)}"
            expected = f"at least {_args(low)}" if high is None else expected
            self.fail(node, f"function '{name}' takes {expected}, got {count}")
        if name == "where" and condition:  # where(c, c1, c2) as a condition: ITE
            return sympy.ITE(*[self.condition(a) for a in args])
        if name in ("where", "piecewise"):  # big conditions make sympy's Piecewise slow
            conds = {0} if name == "where" else set(range(0, count - 1, 2))
            values = [self.test(a) if i in conds else self.value(a) for i, a in enumerate(args)]
            return build(*values, evaluate=_small(*[values[i] for i in conds]))
        values = [self.value(a) for a in args]
        _check_constants(self.at(node), *values)
        if name == "exp":
            _check_exp(self.at(node), values[0])
        evaluate = _small(*values) and (name not in ("min", "max") or count <= 4)
        return build(*values, evaluate=evaluate)

    def _condition(self, node: ast.AST) -> sympy.Basic:
        if isinstance(node, ast.Compare):
            values = [self.value(node.left), *[self.value(c) for c in node.comparators]]
            _check_constants(self.at(node), *values)
            parts = []
            for op, lhs, rhs in zip(node.ops, values, values[1:], strict=False):
                if type(op) not in _COMPARE:
                    self.fail(node, f"operator '{type(op).__name__}' is not allowed")
                # deciding a comparison of non-numbers is slow in sympy (ms each): only numbers
                decide = lhs.is_number and rhs.is_number
                parts.append(_COMPARE[type(op)](lhs, rhs, evaluate=decide))
            return sympy.And(*parts)
        if isinstance(node, ast.BoolOp):
            combine = sympy.And if isinstance(node.op, ast.And) else sympy.Or
            return combine(*[self.condition(v) for v in node.values])
        if _is_not(node):
            return sympy.Not(self.condition(node.operand))
        if isinstance(node, ast.Constant) and isinstance(node.value, bool):
            return sympy.true if node.value else sympy.false
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "where":
            if "where" not in self.functions:
                return self.call(node, condition=True)
        if isinstance(node, (ast.Name, ast.BinOp, ast.UnaryOp, ast.Call, ast.Constant, ast.IfExp)):
            self.fail(node, "a condition is expected here", hint="compare a value, e.g. x > 0")
        self.forbidden(node)


def _folded(name: str) -> str:
    """``name`` as Python reads it in source: folded to Unicode NFKC."""
    return unicodedata.normalize("NFKC", name)


def _args(count: int) -> str:
    return f"{count} argument{'s' if count != 1 else ''}"
