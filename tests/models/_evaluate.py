"""Evaluate a model's vector field vectorised, without a backend (for comparisons)."""

from __future__ import annotations

import numpy as np

from brainspec.backends.numpy import namespace
from brainspec.engine.run import _derived_parameters
from brainspec.lower.kernel import KernelSpec, kernel_source
from brainspec.lower.program import lower
from brainspec.symbolic.modes import parameter_value


class VectorField:
    """``f(states, inputs, t)`` of a Dynamics, in numpy, over any number of points.

    ``states`` is ``(n_states, n_points)``; ``inputs`` maps coupling input names to arrays or
    scalars (missing ones are 0); ``overrides`` replaces parameter values.
    """

    def __init__(self, dynamics, overrides: dict | None = None):
        self.dynamics = dynamics
        self.program = lower(dynamics)
        scope = namespace()
        exec(compile(kernel_source(KernelSpec(self.program, "Euler")), "<test>", "exec"), scope)
        self._dfun = scope["dfun"]
        self._outputs = scope["outputs"]
        self.overrides = dict(overrides or {})

    def parameters(self, n: int) -> np.ndarray:
        prog = self.program
        params = np.empty((len(prog.parameters), n))
        for i, name in enumerate(prog.model_parameters):
            value = self.overrides.get(name, parameter_value(self.dynamics, name))
            params[i] = np.broadcast_to(np.asarray(value, dtype=float), (n,))
        _derived_parameters(prog, params)
        return params

    def _args(self, states, inputs, t):
        states = np.asarray(states, dtype=float)
        n = states.shape[1]
        inputs = dict(inputs or {})
        unknown = set(inputs) - set(self.program.coupling_inputs)
        assert not unknown, f"unknown coupling inputs {unknown}"
        ins = [
            np.broadcast_to(np.asarray(inputs.get(name, 0.0), dtype=float), (n,))
            for name in self.program.coupling_inputs
        ]
        return [*states, *self.parameters(n), *ins, t]

    def __call__(self, states, inputs=None, t=0.0) -> np.ndarray:
        with np.errstate(all="ignore"):
            out = self._dfun(*self._args(states, inputs, t))
        n = np.asarray(states).shape[1]
        return np.array([np.broadcast_to(np.asarray(o, dtype=float), (n,)) for o in out])

    def outputs(self, states, inputs=None, t=0.0) -> dict[str, np.ndarray]:
        with np.errstate(all="ignore"):
            out = self._outputs(*self._args(states, inputs, t))
        names = [name for name, _ in self.program.outputs]
        return dict(zip(names, out, strict=True))


def random_states(dynamics, n: int, rng: np.random.Generator) -> np.ndarray:
    """``(n_states, n)`` points drawn uniformly in each state variable's domain (one row per
    state of the scalar form: every mode of a state drawn independently)."""
    rows = []
    for sv in dynamics.state_variables.values():
        lo, hi = (sv.domain.lo, sv.domain.hi) if sv.domain is not None else (-1.0, 1.0)
        rows += [rng.uniform(lo, hi, n) for _ in range(dynamics.number_of_modes)]
    return np.array(rows)
