"""Expressions between TVB-O's spelling (sympy's printer) and brainspec's grammar.

TVB-O writes expressions as sympy prints them: ``Piecewise((a, x < 0), (b, True))``, ``Abs(x)``,
``Heaviside(x)``, ``Max(a, b)``, and a mode-weighted sum as ``mode_dot(xi, Aik)``. brainspec's
grammar (:mod:`brainspec.symbolic.parse`) spells them ``piecewise(x < 0, a, b)``, ``abs(x)``,
``heaviside(x)``, ``max(a, b)``, ``dot(xi, Aik)``. The text is only parsed with :mod:`ast` (never
evaluated) and rewritten when it holds one of these names; any other text is left as it is.

Examples
--------
>>> from_tvbo("Piecewise((a*x**2, x < 0), (d*x, True)) + Abs(y)")
'piecewise(x < 0, a * x ** 2, d * x) + abs(y)'
>>> to_tvbo("piecewise(x < 0, a * x ** 2, d * x) + abs(y)")
'Piecewise((a * x ** 2, x < 0), (d * x, True)) + Abs(y)'
>>> from_tvbo("y3 - y4")
'y3 - y4'
"""

from __future__ import annotations

import ast
import re

__all__ = ["from_tvbo", "is_sympy_spelling", "to_tvbo"]

#: sympy's function names as TVB-O writes them, and brainspec's
_TO_OURS = {
    "Abs": "abs",
    "Heaviside": "heaviside",
    "Max": "max",
    "Min": "min",
    "mode_dot": "dot",
    "atan2": "arctan2",
}
_TO_THEIRS = {v: k for k, v in _TO_OURS.items()}
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _has(text: str, names) -> bool:
    return any(w in names for w in _WORD.findall(text))


class _Ours(ast.NodeTransformer):
    def visit_Call(self, node: ast.Call):
        self.generic_visit(node)
        if not isinstance(node.func, ast.Name):
            return node
        name = node.func.id
        if name == "Piecewise" and all(
            isinstance(a, ast.Tuple) and len(a.elts) == 2 for a in node.args
        ):
            args: list[ast.expr] = []
            default = None
            for pair in node.args:
                value, condition = pair.elts
                if isinstance(condition, ast.Constant) and condition.value is True:
                    default = value
                    break
                args += [condition, value]
            if default is None:
                default = ast.Name("nan", ast.Load())
            return ast.Call(ast.Name("piecewise", ast.Load()), [*args, default], [])
        if name in _TO_OURS:
            node.func = ast.Name(_TO_OURS[name], ast.Load())
        return node


class _Theirs(ast.NodeTransformer):
    def visit_Call(self, node: ast.Call):
        self.generic_visit(node)
        if not isinstance(node.func, ast.Name):
            return node
        name = node.func.id
        if name in ("piecewise", "where") and len(node.args) >= 2:
            args = list(node.args)
            if name == "where" and len(args) == 3:
                args = [args[0], args[1], args[2]]
            pairs = [
                ast.Tuple([args[i + 1], args[i]], ast.Load()) for i in range(0, len(args) - 1, 2)
            ]
            if len(args) % 2:
                pairs.append(ast.Tuple([args[-1], ast.Constant(True)], ast.Load()))
            return ast.Call(ast.Name("Piecewise", ast.Load()), pairs, [])
        if name in _TO_THEIRS:
            node.func = ast.Name(_TO_THEIRS[name], ast.Load())
        return node


def _rewrite(text: str, names, transformer) -> str:
    if not isinstance(text, str) or not _has(text, names):
        return text
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError:
        return text  # the parser of the model says what is wrong, with a caret
    return ast.unparse(ast.fix_missing_locations(transformer().visit(tree)))


def from_tvbo(text: str) -> str:
    """An expression of TVB-O's in brainspec's spelling (see the module docstring)."""
    return _rewrite(text, {"Piecewise", *_TO_OURS}, _Ours)


def to_tvbo(text: str) -> str:
    """An expression of brainspec's in TVB-O's (sympy's) spelling."""
    return _rewrite(text, {"piecewise", "where", *_TO_THEIRS}, _Theirs)


def is_sympy_spelling(text) -> bool:
    """Whether an expression uses a name only sympy's printer (TVB-O) writes.

    >>> is_sympy_spelling("Abs(x) - 1"), is_sympy_spelling("abs(x) - 1")
    (True, False)
    """
    return isinstance(text, str) and _has(text, {"Piecewise", *_TO_OURS} - {"atan2"})
