r"""What a driver of the compiled backends is, and the pieces every driver's text is made of.

A :class:`Driver` is a loop described once, for both printers
(:mod:`brainspec.backends.numba_source`, :mod:`brainspec.backends.llvm_source`): its array and
scalar arguments and its body, a small subset of Python (see :mod:`brainspec.backends.loops`).
The member drivers are :mod:`brainspec.backends.loops`', the network drivers
:mod:`brainspec.backends.network_loops`'; both write the kernel's functions out with
:func:`written_out` (the branch-free ``_vexp`` in vector loops).

Examples
--------
>>> indent(["x = 1", "if x:", "    y = 2"], 1)
['    x = 1', '    if x:', '        y = 2']
>>> print(written_out("def step(a):\n    return exp(a)\n", "step", ["_z0"], ["_r0"], "_s",
...                   vector=True)[-1])
_r0 = _vexp(_s0_a)
"""

from __future__ import annotations

import ast
from dataclasses import dataclass

from brainspec.backends.inline import inlined_statements
from brainspec.lower.kernel import KernelSpec, kernel_source

__all__ = ["CHUNK", "SHARE", "Array", "Driver", "indent", "vector_functions", "written_out"]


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


CHUNK = (("dt", "f64"), ("start", "i64"), ("count", "i64"), ("n_transient", "i64"))
SHARE = (("b0", "i64"), ("b1", "i64"))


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


def written_out(source: str, function: str, arguments, results, prefix, vector=False):
    """``results = function(*arguments)`` as statements (see :mod:`~brainspec.backends.inline`),
    with the branch-free exp for ``vector`` loops."""
    statements = inlined_statements(source, function, list(arguments), list(results), prefix)
    fast = _FastExp() if vector else None
    return [ast.unparse(fast.visit(s) if fast else s) for s in statements]


def indent(lines, depth: int) -> list[str]:
    """``lines`` indented by ``depth`` levels of four spaces."""
    return [" " * (4 * depth) + line for line in lines]
