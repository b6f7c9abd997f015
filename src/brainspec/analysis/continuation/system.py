"""The vector field a continuation follows: one node, or every node of a coupled network.

:func:`build_system` lowers an experiment's model once: derived parameters are substituted
into the right-hand sides (so they follow the free parameters exactly), the exact Jacobian and
the exact derivatives with respect to each free model parameter are lambdified for numpy, and
the coupling (when the experiment has a network) is assembled by
:mod:`brainspec.analysis.continuation.network`. The state vector is state-major:
``x[s * n_nodes + i]`` is state ``s`` of node ``i``.

Every function takes ``x`` of shape ``(dim, *batch)`` (a trailing batch is evaluated at once,
as the collocation of cycles needs) and the free parameters' values ``p`` (one per free
parameter).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Continuation, Range
>>> d = Dynamics(state_variables={"x": {"equation": "r + x**2"}}, parameters={"r": {"value": -1.0}})
>>> exp = SimulationExperiment(dynamics=d, continuations={
...     "r": Continuation(free_parameters={"r": Range(lo=-2, hi=1)})})
>>> s = build_system(exp, exp.continuations["r"])
>>> s.f(np.array([2.0]), [-1.0]).tolist(), s.jac(np.array([2.0]), [-1.0]).tolist()
([3.0], [[4.0]])
>>> s.dfdp(np.array([2.0]), [-1.0]).tolist()
[[1.0]]
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy

from brainspec.backends.numpy import vectorised
from brainspec.errors import SpecError, did_you_mean
from brainspec.lower.derivatives import jacobian
from brainspec.symbolic.modes import parameter_value, state_entry

__all__ = ["Compiled", "System", "build_system"]


class Compiled:
    """Numpy values of several sympy expressions, stacked: ``fn(shape, *args) -> (k, *shape)``.

    Constant expressions are evaluated once; the others together, printed as the kernels are
    (:func:`brainspec.backends.numpy.vectorised`: the same meaning of ``where``, ``mod``,
    ``heaviside`` as in a run, common subexpressions shared).

    >>> x, y = sympy.symbols("x y")
    >>> Compiled((x, y), [x * y, sympy.Integer(2), x + 1])((2,), np.array([1.0, 2.0]), 3.0)
    array([[3., 6.],
           [2., 2.],
           [2., 3.]])
    """

    def __init__(self, args, exprs):
        exprs = [sympy.sympify(e) for e in exprs]
        self.size = len(exprs)
        self.constants = np.array([float(e) if e.is_number else 0.0 for e in exprs])
        self.live = [i for i, e in enumerate(exprs) if not e.is_number]
        live = [exprs[i] for i in self.live]
        self.fn = vectorised(args, live) if live else None

    def __call__(self, shape, *args) -> np.ndarray:
        out = np.empty((self.size, *shape))
        out[...] = self.constants.reshape(-1, *([1] * len(shape)))
        if self.fn is not None:
            with np.errstate(all="ignore"):
                for i, value in zip(self.live, self.fn(*args), strict=True):
                    out[i] = value
        return out


@dataclass(eq=False)
class System:
    """The field ``f(x, p)`` with its Jacobian and parameter derivatives (module docstring).

    Attributes
    ----------
    name
        The model's name.
    states
        The state variables of one node.
    n_nodes
        The number of nodes (1 without a network).
    free
        The free parameters' names (model parameters, or ``coupling.<name>``).
    p0
        The free parameters' values in the specification.
    x0
        The initial state (the state variables' initial values on every node).
    """

    name: str
    states: tuple[str, ...]
    n_nodes: int
    free: tuple[str, ...]
    p0: np.ndarray
    x0: np.ndarray
    node_f: object = field(repr=False)
    node_j: object = field(repr=False)
    node_ju: object = field(repr=False)
    node_fp: list = field(repr=False)
    params: np.ndarray = field(repr=False)
    free_rows: tuple = field(repr=False)
    coupling: object = field(default=None, repr=False)
    n_inputs: int = 0
    #: ``(key, rhs, states, parameters, inputs)``: one node's field in sympy (derived
    #: parameters inlined), for higher derivatives (:mod:`~.lyapunov`)
    symbolic: tuple | None = field(default=None, repr=False)

    @property
    def dim(self) -> int:
        """The length of the state vector."""
        return len(self.states) * self.n_nodes

    def _args(self, x, p):
        x = np.asarray(x, dtype=float)
        batch = x.shape[1:]
        m = int(np.prod(batch)) if batch else 1
        X = x.reshape(len(self.states), self.n_nodes, m)
        P = self.params[:, :, None].copy()
        cparams = self.coupling.values.copy() if self.coupling is not None else None
        for k, (where, row) in enumerate(self.free_rows):
            if where == "model":
                P[row] = p[k]
            else:
                cparams[row] = p[k]
        return X, P, cparams, batch, m

    def _inputs(self, X, cparams, derivative: bool):
        if self.coupling is None:
            return np.zeros((self.n_inputs, self.n_nodes, X.shape[2])), None
        return self.coupling.inputs(X, cparams, self.n_inputs, derivative)

    def f(self, x, p) -> np.ndarray:
        """The field, shape ``(dim, *batch)``."""
        X, P, cp, batch, _ = self._args(x, p)
        U, _ = self._inputs(X, cp, False)
        out = self.node_f(X.shape[1:], *X, *P, *U)
        return out.reshape(self.dim, *batch)

    def jac(self, x, p) -> np.ndarray:
        """The exact Jacobian ``df/dx``, shape ``(dim, dim, *batch)``."""
        X, P, cp, batch, m = self._args(x, p)
        ns, nn = len(self.states), self.n_nodes
        U, dU = self._inputs(X, cp, True)
        Jn = self.node_j(X.shape[1:], *X, *P, *U).reshape(ns, ns, nn, m)
        if nn == 1 and dU is None:
            return Jn.reshape(ns, ns, *batch)
        full = np.zeros((ns, nn, ns, nn, m))
        idx = np.arange(nn)
        full[:, idx, :, idx, :] = np.moveaxis(Jn, 2, 0)
        if dU is not None and self.n_inputs:
            Ju = self.node_ju(X.shape[1:], *X, *P, *U).reshape(ns, self.n_inputs, nn, m)
            full += np.einsum("smiM,mirkM->sirkM", Ju, dU)
        return full.reshape(self.dim, self.dim, *batch)

    def dfdp(self, x, p) -> np.ndarray:
        """``df/dp`` for each free parameter, shape ``(dim, n_free, *batch)``."""
        X, P, cp, batch, m = self._args(x, p)
        U, _ = self._inputs(X, cp, False)
        cols = []
        for k, fn in enumerate(self.node_fp):
            if fn is None:  # a coupling parameter: central difference of the whole field
                h = 1e-6 * max(1.0, abs(float(p[k])))
                up, down = np.array(p, dtype=float), np.array(p, dtype=float)
                up[k] += h
                down[k] -= h
                col = (self.f(x, up) - self.f(x, down)) / (2 * h)
                cols.append(col.reshape(self.dim, m))
                continue
            cols.append(fn(X.shape[1:], *X, *P, *U).reshape(self.dim, m))
        return np.stack(cols, axis=1).reshape(self.dim, len(self.free), *batch)

    def unpack(self, x) -> dict[str, float | np.ndarray]:
        """The state by name: floats for one node, arrays over the nodes for a network."""
        X = np.asarray(x, dtype=float).reshape(len(self.states), self.n_nodes)
        if self.n_nodes == 1:
            return {s: float(X[k, 0]) for k, s in enumerate(self.states)}
        return {s: X[k].copy() for k, s in enumerate(self.states)}

    def pack(self, state) -> np.ndarray:
        """A state vector from values by name (missing states at their initial values)."""
        X = self.x0.reshape(len(self.states), self.n_nodes).copy()
        for name, value in dict(state).items():
            if name not in self.states:
                raise SpecError(
                    f"initial_state: '{name}' is not a state variable"
                    f"{did_you_mean(name, self.states)}"
                )
            X[self.states.index(name)] = value
        return X.reshape(-1)


def _node_values(dynamics, names, n_nodes) -> np.ndarray:
    out = np.empty((len(names), n_nodes))
    for i, name in enumerate(names):
        value = np.asarray(parameter_value(dynamics, name), dtype=float)
        if value.ndim and value.shape != (n_nodes,):
            raise SpecError(
                f"parameter '{name}' has {value.size} values but the network has {n_nodes} nodes"
            )
        out[i] = value
    return out


def build_system(experiment, spec) -> System:
    """The :class:`System` of ``experiment`` for the continuation ``spec`` (module docstring)."""
    from brainspec.analysis._system import program
    from brainspec.analysis.continuation.network import network_coupling

    dynamics = experiment.dynamics
    prog = program(dynamics)
    if dynamics.is_discrete:
        raise SpecError(
            f"{dynamics.name}: continuation of maps (system_type: discrete) is not available",
            hint="it covers continuous-time systems",
        )
    if prog.uses_time:
        raise SpecError(
            f"{dynamics.name} depends on time t, so it has no equilibria to continue",
            hint="make the model autonomous (replace t by a parameter)",
        )
    if experiment.stimuli:
        raise SpecError(
            "the experiment has stimuli (inputs that vary in time), so it has no equilibria",
            hint="remove the stimuli for the continuation",
        )
    n_nodes = experiment.network.number_of_nodes or 1
    coupling = network_coupling(experiment, prog)
    cparams = coupling.names if coupling is not None else ()
    free, rows = [], []
    for name in spec.free_parameters:
        if name in prog.model_parameters:
            rows.append(("model", prog.model_parameters.index(name)))
        elif name.startswith("coupling.") and name[len("coupling.") :] in cparams:
            rows.append(("coupling", cparams.index(name[len("coupling.") :])))
        else:
            known = list(prog.model_parameters) + [f"coupling.{c}" for c in cparams]
            raise SpecError(
                f"continuation '{spec.name}': '{name}' is not a parameter of "
                f"{dynamics.name}{did_you_mean(name, known)}",
                hint="continue a model parameter (or coupling.<name> of the network's coupling)",
            )
        free.append(name)

    key = (prog.key, tuple(row[1] if row[0] == "model" else None for row in rows))
    if key not in _COMPILED:
        if len(_COMPILED) >= 32:
            _COMPILED.pop(next(iter(_COMPILED)))
        _COMPILED[key] = _compile(prog, rows)
    node_f, node_j, node_ju, node_fp, symbolic = _COMPILED[key]
    params = _node_values(dynamics, prog.model_parameters, n_nodes)
    p0 = np.array(
        [params[row[1], 0] if row[0] == "model" else coupling.values[row[1]] for row in rows]
    )
    x0 = np.array(
        [
            np.broadcast_to(np.asarray(state_entry(dynamics, s).initial_value, float), n_nodes)
            for s in prog.states
        ]
    ).reshape(-1)
    return System(
        name=dynamics.name,
        states=tuple(prog.states),
        n_nodes=n_nodes,
        free=tuple(free),
        p0=p0,
        x0=x0,
        node_f=node_f,
        node_j=node_j,
        node_ju=node_ju,
        node_fp=node_fp,
        params=params,
        free_rows=tuple(rows),
        coupling=coupling,
        n_inputs=len(prog.coupling_inputs),
        symbolic=symbolic,
    )


#: compiled node functions by (program, free model parameters), oldest dropped first
_COMPILED: dict = {}


def _compile(prog, rows):
    """``(f, F_x, F_u, [F_p per free parameter], symbolic)`` of one node, derived parameters
    inlined (``symbolic``: see :attr:`System.symbolic`)."""
    subs: dict = {}
    for name, expr in prog.derived_parameters:
        subs[sympy.Symbol(name)] = expr.xreplace(subs)
    rhs = [e.xreplace(subs) for e in prog.full_rhs]
    xs = [sympy.Symbol(s) for s in prog.states]
    ps = [sympy.Symbol(p) for p in prog.model_parameters]
    us = [sympy.Symbol(u) for u in prog.coupling_inputs]
    args = (*xs, *ps, *us)
    return (
        Compiled(args, rhs),
        Compiled(args, jacobian(rhs, xs)),
        Compiled(args, jacobian(rhs, us)) if us else None,
        [
            Compiled(args, jacobian(rhs, [ps[row[1]]])) if row[0] == "model" else None
            for row in rows
        ],
        (prog.key, tuple(rhs), tuple(xs), tuple(ps), tuple(us)),
    )
