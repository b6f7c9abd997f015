"""The coupling of a network at an equilibrium: every node's coupling inputs and their Jacobian.

Delays do not matter at an equilibrium (every node's history is its present state), so node
``i`` receives, on the coupling input of each coupling term,

.. math:: u_i = \\mathrm{post}\\Big(\\sum_j w_{ij}\\, \\mathrm{pre}(x_i, x_j)\\Big),

with the experiment's pre- and post-expressions (any state of either side, see
:func:`brainspec.lower.network.lower_coupling`). The Jacobian ``du_i / dx_k`` is assembled
exactly from the symbolic derivatives of ``pre`` (in each argument) and ``post`` (in ``gx``).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Coupling, Network
>>> d = Dynamics(state_variables={"x": {"equation": "-x + c", "coupling_variable": True}},
...              coupling_inputs={"c": {}})
>>> exp = SimulationExperiment(dynamics=d, network=Network(weights=[[0, 1], [2, 0]]),
...     coupling=Coupling(post_expression="a*gx", parameters={"a": {"value": 0.5}}))
>>> nc = network_coupling(exp)
>>> X = np.array([[[1.0], [3.0]]])  # (states, nodes, batch)
>>> U, dU = nc.inputs(X, nc.values, 1, True)
>>> U[0, :, 0].tolist(), dU[0, :, 0, :, 0].tolist()
([1.5, 1.0], [[0.0, 0.5], [1.0, 0.0]])
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy

from brainspec.analysis.continuation.system import Compiled

__all__ = ["NetworkCoupling", "network_coupling"]


@dataclass(eq=False)
class NetworkCoupling:
    """The coupling terms of one network (see the module docstring).

    Attributes
    ----------
    names
        The coupling's parameter names.
    values
        Their values, shape ``(n_parameters,)``.
    """

    names: tuple[str, ...]
    values: np.ndarray
    n_nodes: int
    targets: np.ndarray = field(repr=False)
    sources: np.ndarray = field(repr=False)
    weights: np.ndarray = field(repr=False)
    terms: tuple = field(repr=False)
    input_of_term: tuple = field(repr=False)
    pre: object = field(repr=False)
    dpre: object = field(repr=False)
    post: object = field(repr=False)
    dpost: object = field(repr=False)
    extra: tuple = field(repr=False)

    def _sum(self, values: np.ndarray) -> np.ndarray:
        """``gx_i = sum over the edges into i of w * values`` for values ``(edges, m)``."""
        out = np.zeros((self.n_nodes, values.shape[1]))
        np.add.at(out, self.targets, self.weights[:, None] * values)
        return out

    def inputs(self, X: np.ndarray, cparams, n_inputs: int, derivative: bool):
        """``(U, dU)``: the inputs ``(n_inputs, nodes, m)`` from the states ``X`` ``(states,
        nodes, m)``, and (when ``derivative``) ``dU[input, i, state, k, m] = du_i / dx_k``."""
        ns, nn, m = X.shape
        U = np.zeros((n_inputs, nn, m))
        dU = np.zeros((n_inputs, nn, ns, nn, m)) if derivative else None
        cp = [float(c) for c in cparams]
        with np.errstate(all="ignore"):
            for term, target in zip(self.terms, self.input_of_term, strict=True):
                args = [X[s][self.targets if side == "i" else self.sources] for s, side in term]
                shape = args[0].shape
                gx = self._sum(self.pre(shape, *args, *cp)[0])
                U[target] += self.post(gx.shape, gx, *cp, *self.extra)[0]
                if not derivative:
                    continue
                slope = self.dpost(gx.shape, gx, *cp, *self.extra)[0]
                dpre = self.dpre(shape, *args, *cp)
                part = np.zeros((nn, ns, nn, m))
                for a, (s, side) in enumerate(term):
                    cols = self.targets if side == "i" else self.sources
                    view = part[:, s]  # (nodes i, nodes k, m)
                    np.add.at(view, (self.targets, cols), self.weights[:, None] * dpre[a])
                dU[target] += slope[:, None, None, :] * part
        return U, dU


def network_coupling(experiment, program=None) -> NetworkCoupling | None:
    """The :class:`NetworkCoupling` of ``experiment`` (``None`` without a coupling)."""
    from brainspec.engine.network import network_arrays
    from brainspec.lower.network import NODES, lower_coupling
    from brainspec.lower.program import program_of

    program = program or program_of(experiment)
    cp = lower_coupling(experiment, program)
    if cp is None:
        return None
    net = network_arrays(experiment, cp, 1, experiment.integration.step_size)
    pre_args = [sympy.Symbol(a) for a in cp.pre_args]
    params = [sympy.Symbol(p) for p in cp.parameters]
    gx = sympy.Symbol("gx")
    extra_syms = [] if NODES in cp.parameters else [sympy.Symbol(NODES)]
    post_args = (gx, *params, *extra_syms)
    return NetworkCoupling(
        names=tuple(cp.parameters),
        values=np.asarray(net.coupling_params[:, 0], dtype=float),
        n_nodes=net.n_nodes,
        targets=net.targets,
        sources=net.sources,
        weights=np.asarray(net.weights, dtype=float),
        terms=cp.terms,
        input_of_term=cp.targets,
        pre=Compiled((*pre_args, *params), [cp.pre]),
        dpre=Compiled((*pre_args, *params), [cp.pre.diff(a) for a in pre_args]),
        post=Compiled(post_args, [cp.post]),
        dpost=Compiled(post_args, [cp.post.diff(gx)]),
        extra=() if NODES in cp.parameters else (float(net.n_nodes),),
    )
