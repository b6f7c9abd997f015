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

Noise increments ``w_<state>`` are ``sigma * dW`` (``dW ~ N(0, dt)``), drawn on the host. The
stochastic forms are Euler-Maruyama and stochastic Heun (additive), or Heun's Stratonovich form
``X + dt/2 (f(X) + f(X1)) + 1/2 (g(X) + g(X1)) w`` with ``X1 = X + dt f(X) + g(X) w``.

Examples
--------
>>> from brainspec import Dynamics
>>> from brainspec.lower import lower
>>> d = Dynamics(state_variables={"x": {"equation": "-a*x"}}, parameters={"a": {"value": 1.0}})
>>> print(kernel_source(KernelSpec(lower(d), "Euler")))  # doctest: +NORMALIZE_WHITESPACE
# brainspec kernel: program Dynamics, method Euler, noise none
def dfun(x, a, t):
    dx = -a*x
    return (dx,)
<BLANKLINE>
def outputs(x, a, t):
    return ()
<BLANKLINE>
def step(x, a, t, dt):
    k0_x, = dfun(x, a, t)
    x_next = x + dt*k0_x
    return (x_next,)
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from fractions import Fraction

import sympy
from sympy.core.function import AppliedUndef
from sympy.printing.str import StrPrinter

from brainspec.errors import SpecError
from brainspec.lower import Program
from brainspec.lower_network import NODES, CouplingProgram, StimulusTerm

__all__ = ["NAMESPACE_NAMES", "KernelPrinter", "KernelSpec", "argument_names", "kernel_source"]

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


_RESERVED = frozenset(
    {"t", "dt", "dfun", "gfun", "step", "outputs", "coupling_pre", "coupling_post", "integrate",
     "integrate_serial", "integrate_stats", "integrate_network", "run_blocks", "scan_chunk"}
)  # fmt: skip


def _safe(name: str) -> str:
    """A user name as a code identifier that cannot clash with the namespace or our locals.

    Elements of per-mode quantities (``xi[0]``, ``A[0,1]``) become ``_v_xi__0``, ``_v_A__0_1``.
    """
    if "[" in name:
        base, index = name[:-1].split("[")
        return f"_v_{base}__{index.replace(',', '_')}"
    if (
        name in NAMESPACE_NAMES
        or name in _RESERVED
        or name.startswith(("_", "k0_", "k1_", "k2_", "k3_", "stimulus_", "u_"))
    ):
        return f"u_{name}"
    return name


class KernelPrinter(StrPrinter):
    """Prints sympy expressions as code over the backend namespace (see the module docstring)."""

    def _print_Symbol(self, expr):
        return expr.name if expr.name.startswith("_t") or expr.name == "t" else _safe(expr.name)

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
            return f"{_safe(name)}({', '.join(self._print(a) for a in expr.args)})"
        if name not in _FUNCTION_NAMES:
            raise SpecError(f"cannot compile the function '{name}'", hint="inline user functions")
        return f"{_FUNCTION_NAMES[name]}({', '.join(self._print(a) for a in expr.args)})"

    _print_Abs = _print_Function
    _print_sign = _print_Function

    def _print_Heaviside(self, expr):
        h0 = expr.args[1] if len(expr.args) > 1 else sympy.S.Half
        return f"heaviside({self._print(expr.args[0])}, {self._print(h0)})"

    def _fold(self, name, args):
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

    ``method`` is a fixed-step method name (see :mod:`brainspec.integrators.tableaux`) or ``"map"``
    for discrete systems; ``noise`` is ``"none"``, ``"additive"`` or ``"multiplicative"`` and
    ``noise_states`` the indices of the noisy states; ``clamp`` holds ``(state index, lo, hi)``.
    """

    program: Program
    method: str
    noise: str = "none"
    noise_states: tuple[int, ...] = ()
    clamp: tuple[tuple[int, float, float], ...] = ()
    coupling: CouplingProgram | None = None
    stimuli: tuple[StimulusTerm, ...] = ()

    @property
    def key(self) -> str:
        """Identifies the generated source (for compile caches)."""
        net = self.coupling.key if self.coupling is not None else "-"
        stim = hashlib.sha256(repr(self.stimuli).encode()).hexdigest()[:12] if self.stimuli else "-"
        return (
            f"{self.program.key}-{self.method}-{self.noise}-{self.noise_states}-{self.clamp}"
            f"-{net}-{stim}"
        )


def argument_names(program: Program) -> list[str]:
    """The leading arguments of every generated function: states, parameters, inputs, ``t``."""
    names = [*program.states, *program.parameters, *program.coupling_inputs]
    return [_safe(n) for n in names] + ["t"]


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


def kernel_source(spec: KernelSpec) -> str:
    """The generated source for ``spec`` (see the module docstring)."""
    from brainspec.integrators.tableaux import tableau

    prog = spec.program
    printer = KernelPrinter()
    args = argument_names(prog)
    states = [_safe(s) for s in prog.states]
    temps = [f"{printer.doprint(sym)} = {printer.doprint(e)}" for sym, e in prog.assignments]
    lines = [f"# brainspec kernel: program {prog.name}, method {spec.method}, noise {spec.noise}"]
    for name, fargs, body in prog.functions:
        lines += _scalar_function(
            _safe(name), [printer.doprint(a) for a in fargs], printer.doprint(body)
        )
    dnames = [f"d{s}" for s in states]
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
    onames = [f"o_{_safe(n)}" for n, _ in prog.outputs]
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
        return [
            f"{name} = minimum(maximum({name}, {lo!r}), {hi!r})"
            for i, lo, hi in spec.clamp
            if i == index
        ]

    step_args = [*args, "dt", *(f"w_{s}" for s in noisy)]
    body: list[str] = []
    if spec.method == "map":
        body.append(f"{_tuple([f'f_{s}' for s in states])[1:-1]} = {call('dfun', states, 't')}")
        if spec.noise == "multiplicative" and noisy:
            body.append(f"{', '.join(f'g0_{s}' for s in noisy)}, = {call('gfun', states, 't')}")
        for i, s in enumerate(states):
            body.append(f"{s}_next = f_{s}{noise_term(s, ['g0'])}")
            body += clamp(f"{s}_next", i)
    else:
        tab = tableau(spec.method)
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
            body.append(f"{s}_next = {s} + dt*{combo}{noise_term(s, g_names)}")
            body += clamp(f"{s}_next", j)
    lines += _function("step", step_args, body, [f"{s}_next" for s in states])
    lines += _network_functions(spec, printer)
    return "\n".join(lines).rstrip() + "\n"


def _network_functions(spec: KernelSpec, printer: KernelPrinter) -> list[str]:
    """``coupling_pre``, ``coupling_post`` and ``stimulus_<k>`` for networks and stimuli."""
    lines: list[str] = []
    cp = spec.coupling
    if cp is not None:
        params = [_safe(p) for p in cp.parameters]
        pre_args = [_safe(a) for a in cp.pre_args]
        lines += _scalar_function("coupling_pre", [*pre_args, *params], printer.doprint(cp.pre))
        nodes = [] if NODES in cp.parameters else [NODES]
        lines += _scalar_function(
            "coupling_post", ["gx", *params, *nodes], printer.doprint(cp.post)
        )
    for k, stim in enumerate(spec.stimuli):
        args = ["t", *(_safe(p) for p in stim.parameters)]
        lines += _scalar_function(f"stimulus_{k}", args, printer.doprint(stim.expression))
    return lines


def _scalar_function(name: str, args: list[str], expression: str) -> list[str]:
    # "+ 0.0" makes a constant expression a float (numba types the function by its return)
    return [f"def {name}({', '.join(args)}):", f"    return {expression} + 0.0", ""]
