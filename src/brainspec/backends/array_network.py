"""The per-step network inputs of the array backends (numpy, jax), written once for both.

Every step the coupling variables go into a history ring buffer ``H`` of shape ``(horizon,
n_history, nodes, batch)``; each coupling term gathers its arguments per edge (a state read on
the receiving side ``i`` now, one read on the sending side ``j`` delayed from ``H``), applies
``coupling_pre``, sums each target's incoming edges weighted, applies ``coupling_post`` and adds
the result to its coupling input; then the stimuli are added. What differs between the
backends is in :class:`ArrayOps`: how ``H`` is written (numpy in place, jax functionally) and
how the edges are summed (numpy a sparse matrix product, jax a ``segment_sum``).

Examples
--------
>>> import numpy as np
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.backends import numpy as numpy_backend
>>> from brainspec.engine.run import make_plan
>>> from brainspec.schema import Coupling, Network
>>> d = Dynamics(state_variables={"x": {"equation": "-x + c", "coupling_variable": True}},
...              coupling_inputs={"c": {}})
>>> exp = SimulationExperiment(dynamics=d, network=Network(weights=[[0, 1], [2, 0]]),
...     coupling=Coupling(post_expression="a*gx", parameters={"a": {"value": 0.5}}))
>>> plan = make_plan(exp)
>>> step = numpy_backend.network_step(plan, numpy_backend.compile_kernel(plan.kernel))
>>> X = [np.array([[1.0], [3.0]])]  # one state, (nodes, batch)
>>> inputs, H = step.inputs(X, initial_history(plan), 0, 0.0, list(plan.inputs))
>>> inputs[0][:, 0].tolist()  # 0.5 * (1 * x_1, 2 * x_0)
[1.5, 1.0]
>>> H[0, 0, :, 0].tolist()  # the history now holds step 0's coupling variable
[1.0, 3.0]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from brainspec.lower.kernel import KernelSpec
from brainspec.lower.network import NODES
from brainspec.lower.plan import RunPlan

__all__ = ["ArrayOps", "NetworkStep", "initial_history"]


@dataclass(frozen=True, slots=True)
class ArrayOps:
    """The array operations the network step needs from a backend.

    Attributes
    ----------
    broadcast_to
        ``broadcast_to(array, shape)`` (``numpy.broadcast_to``, ``jax.numpy.broadcast_to``).
    set_history
        ``set_history(H, pos, values) -> H``: the history with ``H[pos, r] = values[r]``
        (numpy writes in place, jax returns ``H.at[pos].set(...)``).
    sum_into_targets
        ``(edges, batch) -> (nodes, batch)``: each target's incoming edge values, weighted and
        summed.
    """

    broadcast_to: Callable
    set_history: Callable
    sum_into_targets: Callable


@dataclass(frozen=True, slots=True)
class NetworkStep:
    """The coupling and stimuli of one run, as arrays shaped for ``(nodes, batch)``.

    Build it with :meth:`of`; :meth:`inputs` gives one step's coupling inputs.
    """

    ops: ArrayOps
    terms: tuple  # per coupling term: ((state, side), ...)
    term_inputs: tuple  # the coupling input each term adds to
    history_states: tuple  # the states kept in the history, in its row order
    rows: dict  # state -> its row of the history
    pre: Callable | None
    post: Callable | None
    coupling_params: tuple  # each (1, batch)
    post_extra: tuple  # the number of nodes, unless N is a coupling parameter
    #: per stimulus: (input, function of t and its parameters, parameters (1, batch), weights)
    stimuli: tuple
    targets: object  # (edges,)
    offsets: object  # (edges, batch): where each edge's source and member sit in a history row
    row_size: int  # the numbers of one history row (nodes x batch)
    step_size: int  # the numbers of one step of history (rows x nodes x batch)
    delays: object  # (edges, batch), in steps
    horizon: int
    fractions: object = None  # (edges, batch): interpolated reads (None: rounded delays)

    @classmethod
    def of(
        cls,
        ops: ArrayOps,
        kernel: KernelSpec,
        scope: dict,
        *,
        targets,
        sources,
        delays,
        coupling_params,
        stimulus_params: Sequence,
        stimulus_weights,
        n_nodes: int,
        horizon: int,
        fractions=None,
    ) -> NetworkStep:
        """The step of ``kernel``'s coupling and stimuli, with the generated functions of
        ``scope`` and the network arrays of :class:`~brainspec.lower.plan.NetworkArrays`
        (as numpy or jax arrays). With ``fractions`` ``f`` (edges, batch) an edge of delay
        ``k`` reads ``(1 - f) * H[n - k] + f * H[n - k - 1]`` (plain arithmetic: jax traces
        it, and differentiates it in ``f``)."""
        cp = kernel.coupling
        rows = cp.history_states if cp is not None else ()
        batch = delays.shape[1]
        stimuli = tuple(
            (
                stim.target,
                scope[f"stimulus_{k}"],
                tuple(p[None, :] for p in stimulus_params[k]),
                stimulus_weights[k][:, None],
            )
            for k, stim in enumerate(kernel.stimuli)
        )
        return cls(
            ops=ops,
            terms=cp.terms if cp is not None else (),
            term_inputs=cp.targets if cp is not None else (),
            history_states=rows,
            rows={s: r for r, s in enumerate(rows)},
            pre=scope.get("coupling_pre"),
            post=scope.get("coupling_post"),
            coupling_params=tuple(c[None, :] for c in coupling_params),
            post_extra=() if cp is None or NODES in cp.parameters else (float(n_nodes),),
            stimuli=stimuli,
            targets=targets,
            offsets=sources[:, None] * batch + np.arange(batch)[None, :],
            row_size=n_nodes * batch,
            step_size=max(len(rows), 1) * n_nodes * batch,
            delays=delays,
            horizon=horizon,
            fractions=fractions,
        )

    def inputs(self, state: Sequence, H, n, t, base: Sequence) -> tuple[list, object]:
        """``(inputs, H)``: the coupling inputs at step ``n`` (time ``t``) from the states
        ``state`` (each ``(nodes, batch)``) and the history ``H``, which gets step ``n``'s
        coupling variables; ``base`` are the inputs without the network."""
        inputs = list(base)
        if self.history_states:
            H = self.ops.set_history(H, n % self.horizon, [state[s] for s in self.history_states])
        if self.terms:
            past = (n - self.delays) % self.horizon  # (edges, batch)
            cparams = self.coupling_params
            for term, target in zip(self.terms, self.term_inputs, strict=True):
                args = [
                    state[s][self.targets] if side == "i" else self._delayed(H, past, s)
                    for s, side in term
                ]
                value = self.ops.broadcast_to(self.pre(*args, *cparams), args[0].shape)
                gx = self.ops.sum_into_targets(value)
                inputs[target] = inputs[target] + self.post(gx, *cparams, *self.post_extra)
        for target, stimulus, params, weights in self.stimuli:
            inputs[target] = inputs[target] + stimulus(t, *params) * weights
        return inputs, H

    def _delayed(self, H, past, s):
        """State ``s`` of each edge's source at its delay (``past``: the ring positions of
        ``n - k``), interpolated with the step before when there are fractions. One gather
        from the flat history (``H[past, row, source, member]`` as one index), which jax
        differentiates and recomputes much faster than a gather by four index arrays."""
        flat = H.reshape(-1)
        offsets = self.offsets + self.rows[s] * self.row_size
        now = flat[past * self.step_size + offsets]
        if self.fractions is None:
            return now
        before = flat[((past - 1) % self.horizon) * self.step_size + offsets]
        return (1.0 - self.fractions) * now + self.fractions * before


def initial_history(plan: RunPlan) -> np.ndarray:
    """The history buffer before step 0: every row holds the initial state of its coupling
    variable (at least one row, so that a backend can carry it even without a coupling), or
    the plan's drawn ``history`` (random initial conditions)."""
    cp = plan.kernel.coupling
    rows = cp.history_states if cp is not None else ()
    if getattr(plan, "history", None) is not None:
        return np.array(plan.history, dtype=float)
    H = np.zeros((plan.network.horizon, max(len(rows), 1), *plan.batch_shape))
    for r, s in enumerate(rows):
        H[:, r] = plan.x0[s][None]
    return H
