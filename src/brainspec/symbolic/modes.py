"""Modes: a model whose every variable is a vector over ``number_of_modes`` modes (TVB's
``number_of_modes``, e.g. the Stefanescu-Jirsa reduced sets), written once and expanded here.

In a model with ``M = number_of_modes`` modes, state variables, derived variables and coupling
inputs have one value per mode; a parameter is a scalar (shared by the modes), a vector (a list
of ``M`` values, one per mode; per-node values of a scalar parameter are therefore read as per
mode when there are as many nodes as modes) or a matrix (``M`` lists of ``M`` values). Sweeps vary
scalar parameters only. Equations are written
elementwise, as TVB's documentation writes the equations of mode ``i``, with two functions that
mix modes:

- ``dot(a, b)`` with numpy's meaning: matrix times vector ``sum_k A[i, k] b[k]``, vector times
  matrix ``sum_k a[k] A[k, i]`` (TVB's ``numpy.dot(xi, Aik)``), vector times vector (a scalar);
- ``mode_sum(a)``: the sum of ``a`` over the modes (a scalar), e.g. TVB's coupling summed over
  the modes.

:func:`expand_modes` turns such a model into a scalar one whose names are ``xi[0]``, ``xi[1]``,
... (mode-major: all modes of the first state, then the next state) and ``A[0,1]`` for matrix
elements; everything downstream (lowering, backends, networks) works on scalars. With one mode,
``dot`` and ``mode_sum`` reduce to a product and the identity and names stay as written.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(number_of_modes=2,
...     state_variables={"x": {"equation": "-x + k*dot(A, x) + mode_sum(x)"}},
...     parameters={"k": {"value": 0.5}, "A": {"value": [[0.0, 1.0], [1.0, 0.0]]}})
>>> p = expand_modes(d.parsed(), d)
>>> p.states, p.parameters
(('x[0]', 'x[1]'), ('k', 'A[0,0]', 'A[0,1]', 'A[1,0]', 'A[1,1]'))
>>> p.equations["x[0]"]
k*(A[0,0]*x[0] + A[0,1]*x[1]) + x[1]
"""

from __future__ import annotations

import re
from dataclasses import replace
from typing import TYPE_CHECKING

import sympy
from sympy.core.function import AppliedUndef

from brainspec.errors import SpecError

if TYPE_CHECKING:
    from brainspec.schema.dynamics import Dynamics
    from brainspec.symbolic.model import ParsedDynamics

__all__ = [
    "MODE_FUNCTIONS",
    "element",
    "element_value",
    "expand_modes",
    "mode_expressions",
    "parameter_shape",
    "parameter_value",
    "per_mode",
    "state_entry",
]

#: the functions that mix modes, name -> number of arguments
MODE_FUNCTIONS = {"dot": 2, "mode_sum": 1}

_SCALAR, _VECTOR, _MATRIX = 0, 1, 2
_ELEMENT = re.compile(r"^(?P<base>[A-Za-z]\w*)\[(?P<index>\d+(?:,\d+)?)\]$")


def element(name: str) -> tuple[str, tuple[int, ...]]:
    """Split an expanded name into its base name and index.

    Examples
    --------
    >>> element("xi[2]"), element("A[0,1]"), element("tau")
    (('xi', (2,)), ('A', (0, 1)), ('tau', ()))
    """
    match = _ELEMENT.match(name)
    if match is None:
        return name, ()
    return match["base"], tuple(int(i) for i in match["index"].split(","))


def element_value(value, index: tuple[int, ...]):
    """The entry ``index`` of a parameter's value (the value itself for a scalar index).

    Examples
    --------
    >>> element_value([[1.0, 2.0], [3.0, 4.0]], (1, 0)), element_value(5.0, ())
    (3.0, 5.0)
    """
    for i in index:
        value = value[i]
    return value


def parameter_value(dynamics: Dynamics, name: str):
    """The value of parameter ``name`` of the scalar form (``g[1]``, ``A[0,1]`` or ``k``)."""
    base, index = element(name)
    return element_value(dynamics.parameters[base].value, index)


def state_entry(dynamics: Dynamics, name: str):
    """The :class:`~brainspec.schema.StateVariable` of a scalar-form state (``xi[2]`` -> xi)."""
    return dynamics.state_variables[element(name)[0]]


def parameter_shape(value, modes: int) -> int:
    """0 for a scalar parameter (or per-node values), 1 for one value per mode, 2 for a matrix."""
    if modes == 1 or not isinstance(value, list):
        return _SCALAR
    if value and all(isinstance(v, list) for v in value):
        return _MATRIX
    return _VECTOR if len(value) == modes else _SCALAR


def _name(base: str, index: tuple[int, ...], modes: int) -> str:
    if modes == 1:
        return base
    return f"{base}[{','.join(str(i) for i in index)}]"


def per_mode(names, modes: int) -> list[str]:
    """The scalar form's names of per-mode quantities ``names``, mode-major.

    Examples
    --------
    >>> per_mode(["x", "y"], 2), per_mode(["x"], 1)
    (['x[0]', 'x[1]', 'y[0]', 'y[1]'], ['x'])
    """
    return [_name(n, (i,), modes) for n in names for i in range(modes)]


def uses_modes(parsed: ParsedDynamics) -> bool:
    """True when an expression calls ``dot`` or ``mode_sum``."""
    exprs = [
        *parsed.equations.values(),
        *parsed.derived_variables.values(),
        *parsed.derived_parameters.values(),
        *(body for _, body in parsed.functions.values()),
    ]
    return any(f.func.__name__ in MODE_FUNCTIONS for e in exprs for f in e.atoms(AppliedUndef))


def expand_modes(parsed: ParsedDynamics, dynamics: Dynamics) -> ParsedDynamics:
    """The scalar form of a model with modes (see the module docstring).

    Raises
    ------
    brainspec.SpecError
        For a matrix used outside ``dot``, a matrix or vector of the wrong size, ``dot`` of two
        matrices, or a user function whose body reads a per-mode quantity.
    """
    modes = dynamics.number_of_modes
    if modes == 1 and not uses_modes(parsed):
        return parsed
    return _Expander(parsed, dynamics).run()


def mode_expressions(dynamics: Dynamics, expr: sympy.Basic, where: str) -> list[sympy.Basic]:
    """``expr`` (in the model's names) for each mode, in the scalar form's names.

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> d = Dynamics(number_of_modes=2, state_variables={"x": {"equation": "-x"}})
    >>> mode_expressions(d, sympy.Symbol("x") ** 2, "noise")
    [x[0]**2, x[1]**2]
    """
    expander = _Expander(dynamics.parsed(), dynamics)
    expander.where = where
    return [expander.at(expr, i) for i in range(dynamics.number_of_modes)]


class _Expander:
    def __init__(self, parsed: ParsedDynamics, dynamics: Dynamics):
        self.parsed, self.d, self.m = parsed, dynamics, dynamics.number_of_modes
        self.title = f"Dynamics '{dynamics.name}'"
        self.shapes: dict[str, int] = {}
        for name, p in dynamics.parameters.items():
            self.shapes[name] = self._checked_shape(name, p.value)
        per_mode = (*parsed.states, *parsed.derived_variables, *parsed.coupling_inputs)
        self.shapes.update(dict.fromkeys(per_mode, _VECTOR if self.m > 1 else _SCALAR))
        for name, e in parsed.derived_parameters.items():
            self.where = f"derived parameter '{name}'"
            self.shapes[name] = self.shape(e)
        self.where = ""

    def error(self, message: str, hint: str | None = None) -> SpecError:
        return SpecError(f"{self.title}, {self.where}: {message}", hint=hint)

    def _checked_shape(self, name: str, value) -> int:
        shape = parameter_shape(value, self.m)
        if shape == _MATRIX and (len(value) != self.m or any(len(r) != self.m for r in value)):
            rows = "x".join(str(n) for n in (len(value), len(value[0])))
            raise SpecError(
                f"{self.title}, parameter '{name}': a matrix over the modes must be "
                f"{self.m}x{self.m} (number_of_modes), got {rows}"
            )
        return shape

    # -- shapes and elements --------------------------------------------------------------------
    def shape(self, e: sympy.Basic) -> int:
        if isinstance(e, sympy.Symbol):
            return self.shapes.get(e.name, _SCALAR)
        if isinstance(e, AppliedUndef) and e.func.__name__ == "mode_sum":
            return _SCALAR
        if isinstance(e, AppliedUndef) and e.func.__name__ == "dot":
            a, b = (self.shape(x) for x in e.args)
            if _MATRIX in (a, b) and a == b:
                raise self.error("dot of two matrices is not supported", "multiply by a vector")
            return _SCALAR if (a, b) == (_VECTOR, _VECTOR) or _SCALAR in (a, b) else _VECTOR
        shapes = [self.shape(a) for a in e.args]
        if _MATRIX in shapes:
            raise self.error(
                "a matrix over the modes can only be used inside dot()",
                "write dot(A, x) for sum_k A[i,k] x[k]",
            )
        return max(shapes, default=_SCALAR)

    def at(self, e: sympy.Basic, i: int) -> sympy.Basic:
        """``e`` for mode ``i`` (scalar expressions are the same for every mode)."""
        if isinstance(e, sympy.Symbol):
            shape = self.shapes.get(e.name, _SCALAR)
            if shape == _MATRIX:
                raise self.error(
                    f"the matrix '{e.name}' can only be used inside dot()",
                    f"write dot({e.name}, x) for sum_k {e.name}[i,k] x[k]",
                )
            return sympy.Symbol(_name(e.name, (i,), self.m)) if shape == _VECTOR else e
        if not e.args:
            return e
        if isinstance(e, AppliedUndef) and e.func.__name__ == "mode_sum":
            (a,) = e.args
            return sympy.Add(*[self.at(a, k) for k in range(self.m)])
        if isinstance(e, AppliedUndef) and e.func.__name__ == "dot":
            return self.dot(*e.args, i)
        return e.func(*[self.at(a, i) for a in e.args])

    def dot(self, a: sympy.Basic, b: sympy.Basic, i: int) -> sympy.Basic:
        sa, sb = self.shape(a), self.shape(b)
        ks = range(self.m)
        if sa == _MATRIX:
            return sympy.Add(*[self.entry(a, i, k) * self.at(b, k) for k in ks])
        if sb == _MATRIX:
            return sympy.Add(*[self.at(a, k) * self.entry(b, k, i) for k in ks])
        if (sa, sb) == (_VECTOR, _VECTOR):
            return sympy.Add(*[self.at(a, k) * self.at(b, k) for k in ks])
        return self.at(a, i) * self.at(b, i)

    def entry(self, matrix: sympy.Basic, i: int, k: int) -> sympy.Symbol:
        if not isinstance(matrix, sympy.Symbol):
            raise self.error("dot() takes a matrix parameter by name", "name the matrix")
        return sympy.Symbol(_name(matrix.name, (i, k), self.m))

    def expand(self, name: str, e: sympy.Basic, where: str) -> dict[str, sympy.Basic]:
        """``name -> expr`` per mode (a per-mode quantity) or once (a scalar)."""
        self.where = where
        if self.shapes.get(name, _SCALAR) == _SCALAR:
            return {name: self.at(e, 0)}
        return {_name(name, (i,), self.m): self.at(e, i) for i in range(self.m)}

    # -- the whole model ------------------------------------------------------------------------
    def run(self) -> ParsedDynamics:
        p, m = self.parsed, self.m
        for name, (_, body) in p.functions.items():
            self.where = f"function '{name}'"
            mode_names = sorted(
                s.name for s in body.free_symbols if self.shapes.get(s.name, _SCALAR) != _SCALAR
            )
            if mode_names:
                raise self.error(
                    f"the body reads the per-mode quantity '{mode_names[0]}'",
                    "pass it as an argument: functions are applied mode by mode",
                )
            if any(f.func.__name__ in MODE_FUNCTIONS for f in body.atoms(AppliedUndef)):
                raise self.error("dot() and mode_sum() cannot be used in functions")
        parameters: list[str] = []
        for name in p.parameters:
            shape = self.shapes[name]
            if shape == _SCALAR:
                parameters.append(name)
            elif shape == _VECTOR:
                parameters += [_name(name, (i,), m) for i in range(m)]
            else:
                parameters += [_name(name, (i, k), m) for i in range(m) for k in range(m)]
        derived_params: dict[str, sympy.Basic] = {}
        for name, e in p.derived_parameters.items():
            derived_params.update(self.expand(name, e, f"derived parameter '{name}'"))
        derived_vars: dict[str, sympy.Basic] = {}
        for name, e in p.derived_variables.items():
            derived_vars.update(self.expand(name, e, f"derived variable '{name}'"))
        equations: dict[str, sympy.Basic] = {}
        for name, e in p.equations.items():
            self.where = f"state variable '{name}'"
            self.shape(e)
            equations.update({_name(name, (i,), m): self.at(e, i) for i in range(m)})

        return replace(
            p,
            states=tuple(per_mode(p.states, m)),
            parameters=tuple(parameters),
            coupling_inputs=tuple(per_mode(p.coupling_inputs, m)),
            derived_parameters=derived_params,
            derived_variables=derived_vars,
            equations=equations,
        )
