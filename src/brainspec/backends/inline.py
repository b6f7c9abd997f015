"""Writing out a call of a generated kernel function as straight-line statements.

The compiled block drivers (numba's and llvm's) step every member of a block in one loop whose
body must hold no calls, so that LLVM vectorises it. :func:`inlined_statements` turns
``results = step(*arguments)`` into the statements of ``step``'s body and of the kernel functions
it assigns from (``dfun``, ``gfun``), each with its arguments bound to fresh locals
(``_i<n>_<name>``) and its locals renamed. Calls inside expressions (user functions, the
namespace's ``exp`` ...) stay calls.

Examples
--------
>>> source = '''
... def dfun(x, a, t):
...     dx = -a*x
...     return (dx,)
... def step(x, a, t, dt):
...     k0_x, = dfun(x, a, t)
...     x_next = x + dt*k0_x
...     return (x_next,)
... '''
>>> for statement in inlined_statements(source, "step", ["X0", "A", "T", "0.1"], ["r"]):
...     print(ast.unparse(statement))
_i0_x = X0
_i0_a = A
_i0_t = T
_i0_dt = 0.1
_i1_x = _i0_x
_i1_a = _i0_a
_i1_t = _i0_t
_i1_dx = -_i1_a * _i1_x
_i0_k0_x = _i1_dx
_i0_x_next = _i0_x + _i0_dt * _i0_k0_x
r = _i0_x_next
"""

from __future__ import annotations

import ast
import copy
import itertools

__all__ = ["inlined_statements"]


class _Renamed(ast.NodeTransformer):
    """Renames the names of ``mapping`` (the arguments and locals of an inlined function)."""

    def __init__(self, mapping: dict[str, str]):
        self.mapping = mapping

    def visit_Name(self, node: ast.Name) -> ast.Name:
        return ast.copy_location(ast.Name(self.mapping.get(node.id, node.id), node.ctx), node)

    def __call__(self, node: ast.AST) -> ast.AST:
        """A renamed copy of ``node`` (the function's own tree is left as it is)."""
        return self.visit(copy.deepcopy(node))


def inlined_statements(
    source: str, function: str, arguments: list[str], results: list[str], prefix: str = "_i"
) -> list[ast.stmt]:
    """The statements (ast) of ``results = function(*arguments)`` written out, for the functions
    of ``source`` (see the module docstring); the locals are named ``<prefix><n>_<name>`` (a
    prefix of its own for each call written out into one function)."""
    functions = {
        node.name: node for node in ast.parse(source).body if isinstance(node, ast.FunctionDef)
    }
    fresh = itertools.count()

    def expand(name: str, values: list[ast.expr], targets: list[str]) -> list[ast.stmt]:
        fn = functions[name]
        local_prefix = f"{prefix}{next(fresh)}_"
        local = [a.arg for a in fn.args.args]
        local += [
            n.id for n in ast.walk(fn) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)
        ]
        rename = _Renamed({n: local_prefix + n for n in local})
        out: list[ast.stmt] = [
            ast.Assign([ast.Name(local_prefix + a.arg, ast.Store())], value, lineno=0)
            for a, value in zip(fn.args.args, values, strict=True)
        ]
        for node in fn.body:
            if isinstance(node, ast.Return):
                returned = node.value.elts if isinstance(node.value, ast.Tuple) else [node.value]
                out += [
                    ast.Assign([ast.Name(t, ast.Store())], rename(v), lineno=0)
                    for t, v in zip(targets, returned, strict=True)
                ]
            elif (
                isinstance(node, ast.Assign)
                and isinstance(node.value, ast.Call)
                and getattr(node.value.func, "id", None) in functions
            ):
                (target,) = node.targets
                names = target.elts if isinstance(target, ast.Tuple) else [target]
                out += expand(
                    node.value.func.id,
                    [rename(a) for a in node.value.args],
                    [local_prefix + n.id for n in names],
                )
            else:
                out.append(rename(node))
        return out

    values = [ast.parse(a, mode="eval").body for a in arguments]
    return expand(function, values, results)
