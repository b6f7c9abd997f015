"""Safe parsing of equation strings into sympy expressions.

The text is read with :func:`ast.parse` and the syntax tree is walked under a whitelist, building
sympy objects directly. Nothing is ever evaluated as Python (no ``eval``, ``exec``, ``sympify``,
``parse_expr``), so an equation cannot run code, import modules or touch files.

Grammar: numbers, names, ``+ - * / **``, ``%`` (``mod``), ``//`` (``floor(a/b)``), unary ``-``
and ``+``, ``a if cond else b`` and calls of :data:`FUNCTIONS` or of the model's functions.
Conditions (in ``where``, ``piecewise`` and ``if``) are comparisons (chained ones become
``And``), ``and``/``or``/``not``, ``True``/``False`` and ``where(c, c1, c2)`` (sympy's ``ITE``).
Every name is a plain :class:`sympy.Symbol`; the one constant is ``pi``, unless declared.

``piecewise(c1, v1, ..., cn, vn, default)``: without the default (an even number of arguments)
the value is undefined where no condition holds (NaN when evaluated). ``mod`` is evaluated only
for two numbers, as sympy's rewriting of ``Mod`` does not round-trip. ``re`` and ``im`` exist
because sympy writes them (``abs(exp(x))`` becomes ``exp(re(x))``).

Limits, so that no text can hang the parser: at most 20,000 characters, 100 levels of nesting
(long ``+`` and ``*`` chains are flat), integer literals of 100 digits and constants of 1000.
sympy's automatic simplification is exponential or slow in places, so comparisons are decided
only between numbers, functions of big arguments (and ``min``/``max`` of more than 4) stay
unevaluated, a condition holds at most 2 conditional values and a constant nests at most 2
functions (``sqrt(2 + log(3))``). Every choice depends only on the arguments, so printing with
:func:`~brainspec.symbolic.printing.to_text` and parsing again gives the same expression.

Examples
--------
>>> parse_expression("-(k/m) * x")
-k*x/m
>>> parse_expression("where(v > 0, 1, 0)", known={"v"})
Piecewise((1, v > 0), (0, True))
"""

from __future__ import annotations

import ast
import math
import unicodedata
from collections.abc import Callable, Collection, Mapping

import mpmath
import sympy
from sympy.core.function import AppliedUndef

from brainspec.errors import SpecError, did_you_mean
from brainspec.symbolic.source import EquationSource

__all__ = ["FUNCTIONS", "called_functions", "free_names", "parse_expression"]

MAX_DEPTH = 64  # nesting of the syntax tree (long + and * chains count as one level)
MAX_INT_DIGITS = 100  # digits of one integer literal
MAX_DIGITS = 1000  # digits of any constant, written or computed
_MAX_EXP_ARG = math.log10(MAX_DIGITS * math.log(10))  # log10 |c| above which exp(c) is too big
_SMALL = 40  # nodes: sympy evaluates functions of bigger arguments slowly, so they stay unevaluated
_MAX_CONDITIONAL = 2  # where/if inside one condition: sympy expands them all (2**n pieces)
_MAX_NESTING = 2  # functions (and roots) nested in a constant, as in sqrt(2 + log(3))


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


def _power(base: sympy.Expr, exponent: sympy.Expr, evaluate: bool = True) -> sympy.Expr:
    """``base**exponent``; ``(b**2)**(1/2)`` stays as it is: sympy takes ~30 ms to find that."""
    slow = not exponent.is_Integer and any(
        f.is_Pow and not (f.exp.is_Rational and abs(f.exp) < 1) for f in sympy.Mul.make_args(base)
    )
    return sympy.Pow(base, exponent, evaluate=evaluate and not slow)


def _mod(a: sympy.Expr, b: sympy.Expr, evaluate: bool = True) -> sympy.Expr:
    if b == 0:
        raise ZeroDivisionError("modulo by zero")
    return sympy.Mod(a, b, evaluate=a.is_Number and b.is_Number)


def _piecewise(*args: sympy.Basic, evaluate: bool = True) -> sympy.Basic:
    pairs = [(args[i + 1], args[i]) for i in range(0, len(args) - 1, 2)]
    pairs += [(args[-1], True)] if len(args) % 2 else []
    return sympy.Piecewise(*pairs, evaluate=evaluate)


_SAME = "exp log sin cos tan sinh cosh tanh asin acos atan atan2 sign floor re im erf erfc"
_SAME = _SAME.split()
_RENAMED = {"arcsin": "asin", "arccos": "acos", "arctan": "atan", "arctan2": "atan2"}
_RENAMED |= {"abs": "Abs", "ceil": "ceiling", "heaviside": "Heaviside", "min": "Min", "max": "Max"}
_ARITY = {
    "atan2": (2, 2),
    "arctan2": (2, 2),
    "heaviside": (1, 2),
    "min": (2, None),
    "max": (2, None),
}

#: Built-in functions: name -> (fewest arguments, most or None, sympy builder).
FUNCTIONS: dict[str, tuple[int, int | None, Callable[..., sympy.Basic]]] = {
    name: (*_ARITY.get(name, (1, 1)), getattr(sympy, _RENAMED.get(name, name)))
    for name in [*_SAME, *_RENAMED]
} | {
    "log10": (1, 1, lambda x, evaluate=True: sympy.log(x, evaluate=evaluate) / sympy.log(10)),
    "mod": (2, 2, _mod),
    "sqrt": (1, 1, lambda x, evaluate=True: _power(x, sympy.S.Half, evaluate)),
    "where": (3, 3, lambda c, a, b, evaluate=True: _piecewise(c, a, b, evaluate=evaluate)),
    "piecewise": (2, None, _piecewise),
}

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


def parse_expression(
    text: str,
    *,
    known: Collection[str] | None = None,
    functions: Mapping[str, int] | None = None,
    where: str = "",
    allow_relational: bool = False,
) -> sympy.Basic:
    """Parse an equation string into a sympy expression, safely.

    Parameters
    ----------
    text
        The equation, e.g. ``"-(k/m) * x"``. Newlines join lines.
    known
        The names the equation may use (any other is an error); ``None`` allows every name.
    functions
        The model's functions, name -> number of arguments. A call gives an unevaluated
        ``sympy.Function(name)(*args)``; these names win over :data:`FUNCTIONS`.
    where
        Where the equation comes from, e.g. ``"state variable 'v'"``, for error messages.
    allow_relational
        Accept a condition (``x > 0``, ``a and b``) as the whole expression.

    Returns
    -------
    sympy.Basic
        The expression (or condition).

    Raises
    ------
    SpecError
        For a syntax error, unknown name or function, forbidden construct, or a constant too
        large to build; the message shows the equation with carets under the culprit.

    Examples
    --------
    >>> parse_expression("exp(-t/tau) * sin(2*pi*f*t)")
    exp(-t/tau)*sin(2*pi*f*t)
    >>> parse_expression("v if v > 0 else 0", known={"v"})
    Piecewise((v, v > 0), (0, True))
    >>> try:
    ...     parse_expression("-(k/mass) * x", known={"k", "m", "x"}, where="state variable 'v'")
    ... except SpecError as err:
    ...     print(err)
    state variable 'v': unknown name 'mass' (did you mean 'm'?)
        -(k/mass) * x
            ^^^^
    """
    source = EquationSource(text, where)
    body = source.parse().body
    _check_depth(body, source)
    walker = _Walker(source, known, functions)
    try:
        is_condition = allow_relational and _is_condition(body)
        result = walker.test(body) if is_condition else walker.value(body)
    except (RecursionError, MemoryError):
        raise SpecError(source.message("equation is too deeply nested")) from None
    _check_result(result, source)
    return result


def free_names(expr: sympy.Basic) -> set[str]:
    """Return the names of the free symbols of `expr`.

    Examples
    --------
    >>> sorted(free_names(parse_expression("-(k/m) * x + f(t)", functions={"f": 1})))
    ['k', 'm', 't', 'x']
    """
    return {s.name for s in expr.free_symbols if isinstance(s, sympy.Symbol)}


def called_functions(expr: sympy.Basic) -> set[str]:
    """Return the names of the model (undefined) functions applied in `expr`.

    Examples
    --------
    >>> called_functions(parse_expression("sigmoid(v) + exp(v)", functions={"sigmoid": 1}))
    {'sigmoid'}
    """
    return {f.func.__name__ for f in expr.atoms(AppliedUndef)}


def _is_not(node: ast.AST) -> bool:
    return isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not)


def _is_condition(node: ast.AST) -> bool:
    """Whether `node` reads as a condition: a comparison, and/or/not, or where(c, c1, c2)."""
    if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "where" and node.args[1:]:
        return _is_condition(node.args[1])
    is_bool = isinstance(node, ast.Constant) and isinstance(node.value, bool)
    return is_bool or isinstance(node, (ast.Compare, ast.BoolOp)) or _is_not(node)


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


class _Walker:
    """Turns whitelisted syntax nodes into sympy objects; anything else is an error."""

    def __init__(self, source: EquationSource, known, functions):
        self.source = source
        # Python folds identifiers to NFKC ("𝑥" is read as "x"): names are looked up folded
        self.known = None if known is None else {_folded(k): k for k in known}
        self.functions = {_folded(k): (k, n) for k, n in (functions or {}).items()}

    def fail(self, node: ast.AST, message: str, hint: str | None = None):
        raise SpecError(self.source.message(message, *self.source.span(node)), hint=hint)

    def value(self, node: ast.AST) -> sympy.Expr:
        return self._guarded(self._value, node)

    def condition(self, node: ast.AST) -> sympy.Basic:
        return self._guarded(self._condition, node)

    def test(self, node: ast.AST) -> sympy.Basic:
        """A whole condition: sympy expands every where/if inside it, so allow only a few."""
        cond = self.condition(node)
        count = sum(isinstance(sub, sympy.Piecewise) for sub in sympy.preorder_traversal(cond))
        if count > _MAX_CONDITIONAL:
            msg = f"more than {_MAX_CONDITIONAL} conditional values (where, if) in one condition"
            self.fail(node, msg, hint="compute them in derived variables")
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
                self.check_power(node, left, right)
            return _power(left, right)
        self.check_constants(node, left, right)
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

    def check_power(self, node: ast.AST, base: sympy.Expr, exponent: sympy.Expr) -> None:
        """Refuse ``c1 ** c2`` whose exact value would be huge (it would take forever)."""
        self.check_constants(node, base, exponent)
        if base == 0:
            if exponent.is_extended_negative:
                self.fail(node, "division by zero (0 to a negative power)")
            return
        size, magnitude = _log10_abs(exponent), _log10_abs(base)
        if size == -math.inf:
            return
        digits = max([abs(magnitude or 0.0)] + [_digits(r) for r in base.atoms(sympy.Rational)])
        if size is None or magnitude is None or size > 3 or 10**size * digits > MAX_DIGITS:
            self.fail(node, f"constant power too large (more than {MAX_DIGITS} digits)")

    def check_constants(self, node: ast.AST, *args: sympy.Expr) -> None:
        """Refuse constants on which sympy's exact evaluation would take forever."""
        for arg in args:
            if arg.is_number and not arg.is_Number:
                if _nesting(arg) >= _MAX_NESTING:  # sympy simplifies deep ones exponentially slowly
                    msg = (
                        f"constant expression nested too deeply (at most {_MAX_NESTING} functions)"
                    )
                    self.fail(node, msg, hint="compute it as a parameter value")
                size = _log10_abs(arg)
                if size is None or size > MAX_DIGITS:
                    self.fail(node, f"constant too large (more than {MAX_DIGITS} digits)")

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
        self.check_constants(node, *values)
        if name == "exp" and values[0].is_number:  # exp(n*log(2)) is 2**n, computed exactly
            size = _log10_abs(values[0])
            if size is None or size > _MAX_EXP_ARG:
                self.fail(node, f"constant too large (more than {MAX_DIGITS} digits)")
        evaluate = _small(*values) and (name not in ("min", "max") or count <= 4)
        return build(*values, evaluate=evaluate)

    def _condition(self, node: ast.AST) -> sympy.Basic:
        if isinstance(node, ast.Compare):
            values = [self.value(node.left), *[self.value(c) for c in node.comparators]]
            self.check_constants(node, *values)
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
