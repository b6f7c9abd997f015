"""Generated kernel source shared by every backend.

One Python source text per (program, method, noise, clamping) defines

- ``dfun(<states>, <parameters>, <inputs>, t)`` -> the derivatives (a tuple),
- ``gfun(...)`` -> ``g(X)`` of the noisy states (multiplicative noise only),
- ``outputs(...)`` -> the derived variables,
- ``step(<states>, <parameters>, <inputs>, t, dt, <noise increments>)`` -> the next state,

written per state variable (unrolled), with every function called by a bare name (``exp``,
``where``, ``minimum`` ...). Each backend executes the same text in its own namespace: numpy and
jax arrays (vectorised over nodes and batch members), or numba scalars inside compiled loops. So
every backend does the same arithmetic in the same order, which is why they agree to rounding.

Names: the generated text holds user text only as identifiers, each mangled by
:func:`code_name` into a namespace (``u_<name>``) that nothing generated can enter; names,
descriptions and every other string of a specification stay out of the code.

Noise increments ``w_<state>`` are ``sigma * dW`` (``dW ~ N(0, dt)``), drawn on the host. The
stochastic forms are Euler-Maruyama and stochastic Heun (additive), or Heun's Stratonovich form
``X + dt/2 (f(X) + f(X1)) + 1/2 (g(X) + g(X1)) w`` with ``X1 = X + dt f(X) + g(X) w``.

Examples
--------
>>> from brainspec import Dynamics
>>> from brainspec.lower.program import lower
>>> d = Dynamics(state_variables={"x": {"equation": "-a*x"}}, parameters={"a": {"value": 1.0}})
>>> print(kernel_source(KernelSpec(lower(d), "Euler")))  # doctest: +NORMALIZE_WHITESPACE
# brainspec kernel: method Euler, noise none
def dfun(u_x, u_a, t):
    d_u_x = -u_a*u_x
    return (d_u_x,)
<BLANKLINE>
def outputs(u_x, u_a, t):
    return ()
<BLANKLINE>
def step(u_x, u_a, t, dt):
    k0_u_x, = dfun(u_x, u_a, t)
    next_u_x = u_x + dt*k0_u_x
    return (next_u_x,)
"""

from __future__ import annotations

import keyword
import math
import re
import threading
import unicodedata
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import sympy
from sympy.core.function import AppliedUndef
from sympy.printing.str import StrPrinter

from brainspec.errors import SpecError, refuse_deep_nesting
from brainspec.lower.network import GX, NODES, CouplingProgram, StimulusTerm
from brainspec.lower.program import Program, Temporary, structure_key
from brainspec.symbolic.model import SOFT_KEYWORDS, TIME

__all__ = [
    "NAMESPACE_NAMES",
    "KernelPrinter",
    "KernelSpec",
    "argument_names",
    "code_name",
    "kernel_source",
]

#: names every backend namespace must define
NAMESPACE_NAMES = (
    "exp", "log", "sqrt", "sin", "cos", "tan", "tanh", "sinh", "cosh", "arcsin", "arccos",
    "arctan", "arctan2", "abs_", "sign", "heaviside", "floor", "ceil", "minimum", "maximum",
    "where", "logical_and", "logical_or", "logical_not", "mod", "pi", "nan", "erf", "erfc",
)  # fmt: skip

_FUNCTION_NAMES = {
    "exp": "exp", "log": "log", "sqrt": "sqrt", "sin": "sin", "cos": "cos", "tan": "tan",
    "tanh": "tanh", "sinh": "sinh", "cosh": "cosh", "asin": "arcsin", "acos": "arccos",
    "atan": "arctan", "atan2": "arctan2", "Abs": "abs_", "sign": "sign", "floor": "floor",
    "ceiling": "ceil", "Mod": "mod", "erf": "erf", "erfc": "erfc",
}  # fmt: skip


def code_name(name: str) -> str:
    """The identifier of the user name ``name`` in generated code.

    Every user name is mangled into a namespace of its own: ``x`` is ``u_x``, and an element of
    a per-mode quantity, ``xi[0]`` (``A[0,1]``), is ``u0_xi`` (``u0_1_A``). Nothing the generator
    writes itself (function and driver names, locals, the backend namespaces, Python's builtins)
    starts with ``u_`` or with ``u`` and a digit, so no user name can reach a generated one, and
    the map is one-to-one (an identifier never starts with a digit). The name is folded to
    Unicode NFKC, as Python folds identifiers. Anything that is not an identifier is refused:
    user text reaches code only as names that have been checked.

    Examples
    --------
    >>> code_name("x"), code_name("s1_x"), code_name("xi[0]"), code_name("A[0,1]")
    ('u_x', 'u_s1_x', 'u0_xi', 'u0_1_A')
    >>> code_name("x = 1; import os")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: 'x = 1; import os' cannot be a name in generated code
      hint: a name is letters, digits and _, does not start with a digit and is no Python keyword
    """
    base, index = name, ""
    match = _ELEMENT.fullmatch(name)
    if match is not None:
        base, index = match["base"], match["index"].replace(" ", "").replace(",", "_")
    base = unicodedata.normalize("NFKC", base)
    if not base.isidentifier() or keyword.iskeyword(base) or base in SOFT_KEYWORDS:
        raise SpecError(
            f"{name!r} cannot be a name in generated code",
            hint="a name is letters, digits and _, does not start with a digit and is no "
            "Python keyword",
        )
    return f"u{index}_{base}"


#: an element of a per-mode quantity: ``xi[0]``, ``A[0,1]``
_ELEMENT = re.compile(r"(?P<base>[^\[\]]+)\[(?P<index>[0-9]+(?:, ?[0-9]+)*)\]")


#: the most terms of a sum (or arguments of min, max, and, or) written as one flat chain; wider
#: ones are written as balanced groups, so that the code nests ``log(n)`` deep, not ``n``
#: (a compiler walking a chain of hundreds of terms would exhaust Python's recursion limit)
WIDE = 32


class KernelPrinter(StrPrinter):
    """Prints sympy expressions as code over the backend namespace (see the module docstring)."""

    def _print_Add(self, expr, order=None):
        terms = self._as_ordered_terms(expr, order=order)
        if len(terms) <= WIDE:
            return super()._print_Add(expr, order=order)
        size = -(-len(terms) // WIDE)  # at most WIDE groups of at most `size` terms
        groups = [
            sympy.Add(*terms[i : i + size], evaluate=False) for i in range(0, len(terms), size)
        ]
        return " + ".join(f"({self._print_Add(group, order='none')})" for group in groups)

    def _print_Symbol(self, expr):
        if isinstance(expr, Temporary):
            return expr.name
        return "t" if expr.name == TIME else code_name(expr.name)

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr))

    def _print_Integer(self, expr):
        return str(int(expr))

    def _print_Pi(self, expr):
        return "pi"

    def _print_Exp1(self, expr):
        return "exp(1.0)"

    def _print_NaN(self, expr):
        return "nan"

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        if exp == sympy.S.Half:
            return f"sqrt({self._print(base)})"
        if exp == -sympy.S.Half:
            return f"(1.0/sqrt({self._print(base)}))"
        if exp == -1:
            return f"(1.0/{self.parenthesize(base, 1000)})"
        return f"{self.parenthesize(base, 1000)}**{self.parenthesize(exp, 1000)}"

    def _print_Function(self, expr):
        name = type(expr).__name__
        if isinstance(expr, AppliedUndef):  # a user function, generated beside the kernel
            return f"{code_name(name)}({', '.join(self._print(a) for a in expr.args)})"
        if name not in _FUNCTION_NAMES:
            raise SpecError(f"cannot compile the function '{name}'", hint="inline user functions")
        return f"{_FUNCTION_NAMES[name]}({', '.join(self._print(a) for a in expr.args)})"

    _print_Abs = _print_Function
    _print_sign = _print_Function

    def _print_Heaviside(self, expr):
        h0 = expr.args[1] if len(expr.args) > 1 else sympy.S.Half
        return f"heaviside({self._print(expr.args[0])}, {self._print(h0)})"

    def _fold(self, name, args):
        """``name(name(a, b), c)``, left to right; beyond :data:`WIDE` arguments, a balanced
        tree of calls (the same value: ``name`` is associative)."""
        if len(args) > WIDE:
            half = len(args) // 2
            return f"{name}({self._fold(name, args[:half])}, {self._fold(name, args[half:])})"
        text = self._print(args[0])
        for arg in args[1:]:
            text = f"{name}({text}, {self._print(arg)})"
        return text

    def _print_Min(self, expr):
        return self._fold("minimum", expr.args)

    def _print_Max(self, expr):
        return self._fold("maximum", expr.args)

    def _print_Piecewise(self, expr):
        *pieces, (last_value, last_cond) = expr.args
        text = (
            self._print(last_value)
            if last_cond == sympy.true
            else (f"where({self._print(last_cond)}, {self._print(last_value)}, nan)")
        )
        for value, cond in reversed(pieces):
            text = f"where({self._print(cond)}, {self._print(value)}, {text})"
        return text

    def _print_Relational(self, expr):
        return f"({self._print(expr.lhs)} {expr.rel_op} {self._print(expr.rhs)})"

    def _print_And(self, expr):
        return self._fold("logical_and", expr.args)

    def _print_Or(self, expr):
        return self._fold("logical_or", expr.args)

    def _print_Not(self, expr):
        return f"logical_not({self._print(expr.args[0])})"

    def _print_BooleanTrue(self, expr):
        return "True"

    def _print_BooleanFalse(self, expr):
        return "False"


@dataclass(frozen=True)
class KernelSpec:
    """What one kernel is generated for: the program and the structural run options.

    ``method`` is a fixed-step method name (see :mod:`brainspec.integrators.methods`) or ``"map"``
    for discrete systems; ``noise`` is ``"none"``, ``"additive"`` or ``"multiplicative"`` and
    ``noise_states`` the indices of the noisy states; ``clamp`` holds ``(state index, lo, hi)``.
    ``delays`` is how a network's coupling reads its delayed states (``"round"`` or
    ``"interpolate"``, :attr:`brainspec.schema.Network.delays`): the compiled drivers differ.
    """

    program: Program
    method: str
    noise: str = "none"
    noise_states: tuple[int, ...] = ()
    clamp: tuple[tuple[int, float, float], ...] = ()
    coupling: CouplingProgram | None = None
    stimuli: tuple[StimulusTerm, ...] = ()
    delays: str = "round"

    @cached_property
    def key(self) -> str:
        """:func:`~brainspec.lower.structure_key` of everything the kernel is made from: the
        program (all equations, user functions, derived quantities), the method and its
        tableau, noise, clamps, coupling and stimuli. Every compile cache keys by it."""
        from brainspec.integrators.methods import METHODS

        return structure_key(self, METHODS.get(self.method))


def argument_names(program: Program) -> list[str]:
    """The leading arguments of every generated function: states, parameters, inputs, ``t``."""
    names = [*program.states, *program.parameters, *program.coupling_inputs]
    return [code_name(n) for n in names] + ["t"]


def _tuple(items: list[str]) -> str:
    return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"


def _function(name: str, args: list[str], body: list[str], results: list[str]) -> list[str]:
    return [
        f"def {name}({', '.join(args)}):",
        *(f"    {b}" for b in body),
        f"    return {_tuple(results)}",
        "",
    ]


def _combination(coefficients, names: list[str]) -> str:
    terms = []
    for c, n in zip(coefficients, names, strict=False):
        c = Fraction(c)
        if c == 0:
            continue
        terms.append(n if c == 1 else f"{float(c)!r}*{n}")
    return terms[0] if len(terms) == 1 else "(" + " + ".join(terms) + ")"


#: kernel key -> its source: a driver of each backend prints it several times
_SOURCES: dict[str, str] = {}
_SOURCES_KEPT = 256
_SOURCES_LOCK = threading.Lock()


@refuse_deep_nesting
def kernel_source(spec: KernelSpec) -> str:
    """The generated source for ``spec`` (see the module docstring), printed once per kernel
    key (the last :data:`_SOURCES_KEPT` are kept)."""
    source = _SOURCES.get(spec.key)
    if source is None:
        source = _printed_kernel(spec)
        with _SOURCES_LOCK:  # threads (a Dask worker's) write one at a time
            while len(_SOURCES) >= _SOURCES_KEPT:
                _SOURCES.pop(next(iter(_SOURCES)))  # the oldest
            _SOURCES[spec.key] = source
    return source


def _printed_kernel(spec: KernelSpec) -> str:
    from brainspec.integrators.methods import method

    prog = spec.program
    printer = KernelPrinter()
    args = argument_names(prog)
    states = [code_name(s) for s in prog.states]
    temps = [f"{printer.doprint(sym)} = {printer.doprint(e)}" for sym, e in prog.assignments]
    lines = [f"# brainspec kernel: method {spec.method}, noise {spec.noise}"]
    for name, fargs, body in prog.functions:
        lines += _scalar_function(
            code_name(name), [printer.doprint(a) for a in fargs], printer.doprint(body)
        )
    dnames = [f"d_{s}" for s in states]
    body = temps + [
        f"{n} = {printer.doprint(e)}" for n, e in zip(dnames, prog.derivatives, strict=True)
    ]
    lines += _function("dfun", args, body, dnames)
    noisy = [states[i] for i in spec.noise_states]
    if spec.noise == "multiplicative":
        gnames = [f"g_{s}" for s in noisy]
        gexprs = [prog.noise[i] for i in spec.noise_states]
        body = temps + [f"{n} = {printer.doprint(e)}" for n, e in zip(gnames, gexprs, strict=True)]
        lines += _function("gfun", args, body, gnames)
    onames = [f"o_{code_name(n)}" for n, _ in prog.outputs]
    body = (temps if onames else []) + [
        f"{n} = {printer.doprint(e)}" for n, (_, e) in zip(onames, prog.outputs, strict=True)
    ]
    lines += _function("outputs", args, body, onames)

    rest = args[len(states) :]  # parameters, inputs, t

    def call(fn: str, state_names: list[str], time: str) -> str:
        return f"{fn}({', '.join(state_names + rest[:-1] + [time])})"

    def noise_term(state: str, g_names: list[str] | None) -> str:
        if state not in noisy:
            return ""
        if spec.noise == "additive":
            return f" + w_{state}"
        return (
            f" + {g_names[0]}_{state}*w_{state}"
            if len(g_names) == 1
            else (f" + 0.5*({' + '.join(f'{g}_{state}' for g in g_names)})*w_{state}")
        )

    def clamp(name: str, index: int) -> list[str]:
        out = []  # only the finite sides: an infinite bound is no clamp (and no `inf` literal)
        for i, lo, hi in spec.clamp:
            if i != index:
                continue
            value = name
            if math.isfinite(lo):
                value = f"maximum({value}, {lo!r})"
            if math.isfinite(hi):
                value = f"minimum({value}, {hi!r})"
            if value != name:
                out.append(f"{name} = {value}")
        return out

    step_args = [*args, "dt", *(f"w_{s}" for s in noisy)]
    body: list[str] = []
    if spec.method == "map":
        body.append(f"{_tuple([f'f_{s}' for s in states])[1:-1]} = {call('dfun', states, 't')}")
        if spec.noise == "multiplicative" and noisy:
            body.append(f"{', '.join(f'g0_{s}' for s in noisy)}, = {call('gfun', states, 't')}")
        for i, s in enumerate(states):
            body.append(f"next_{s} = f_{s}{noise_term(s, ['g0'])}")
            body += clamp(f"next_{s}", i)
    else:
        tab = method(spec.method).tableau
        if tab is None:
            raise SpecError(
                f"'{spec.method}' is an adaptive method: it has no fixed-step kernel",
                hint="adaptive methods run through brainspec.engine.adaptive",
            )
        if spec.noise != "none" and not tab.stochastic:
            raise SpecError(
                f"integration method '{spec.method}' has no stochastic form",
                hint="use Heun (stochastic Heun) or Euler (Euler-Maruyama) with noise",
            )
        stage_states = [states]
        for i in range(tab.stages):
            cur = stage_states[i]
            time = (
                "t"
                if tab.c[i] == 0
                else ("t + dt" if tab.c[i] == 1 else f"t + {float(tab.c[i])!r}*dt")
            )
            body.append(f"{', '.join(f'k{i}_{s}' for s in states)}, = {call('dfun', cur, time)}")
            if spec.noise == "multiplicative" and noisy and i < 2:
                body.append(f"{', '.join(f'g{i}_{s}' for s in noisy)}, = {call('gfun', cur, time)}")
            if i + 1 < tab.stages:
                nxt = [f"s{i + 1}_{s}" for s in states]
                for j, (s, n) in enumerate(zip(states, nxt, strict=True)):
                    combo = _combination(tab.a[i + 1], [f"k{m}_{s}" for m in range(i + 1)])
                    body.append(f"{n} = {s} + dt*{combo}{noise_term(s, ['g0'])}")
                    body += clamp(n, j)
                stage_states.append(nxt)
        g_names = ["g0", "g1"] if tab.stages > 1 else ["g0"]
        for j, s in enumerate(states):
            combo = _combination(tab.b, [f"k{m}_{s}" for m in range(tab.stages)])
            body.append(f"next_{s} = {s} + dt*{combo}{noise_term(s, g_names)}")
            body += clamp(f"next_{s}", j)
    lines += _function("step", step_args, body, [f"next_{s}" for s in states])
    lines += _network_functions(spec, printer)
    return "\n".join(lines).rstrip() + "\n"


def _network_functions(spec: KernelSpec, printer: KernelPrinter) -> list[str]:
    """``coupling_pre``, ``coupling_post`` and ``stimulus_<k>`` for networks and stimuli."""
    lines: list[str] = []
    cp = spec.coupling
    if cp is not None:
        params = [code_name(p) for p in cp.parameters]
        pre_args = [code_name(a) for a in cp.pre_args]
        lines += _scalar_function("coupling_pre", [*pre_args, *params], printer.doprint(cp.pre))
        nodes = [] if NODES in cp.parameters else [code_name(NODES)]
        lines += _scalar_function(
            "coupling_post", [code_name(GX), *params, *nodes], printer.doprint(cp.post)
        )
    for k, stim in enumerate(spec.stimuli):
        args = ["t", *(code_name(p) for p in stim.parameters)]
        lines += _scalar_function(f"stimulus_{k}", args, printer.doprint(stim.expression))
    return lines


def _scalar_function(name: str, args: list[str], expression: str) -> list[str]:
    # "+ 0.0" makes a constant expression a float (numba types the function by its return)
    return [f"def {name}({', '.join(args)}):", f"    return {expression} + 0.0", ""]
