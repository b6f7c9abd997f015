"""An experiment as a pure jax function of its free parameters: simulation, observations, loss.

:func:`differentiable` builds, once, everything of an optimisation's run that does not depend
on its free parameters (the plan of :func:`~brainspec.engine.run.make_plan`, the noise) and
returns a :class:`Forward`, whose :meth:`~Forward.loss` maps the free parameters' values to the
weighted sum of the targets' losses, differentiable with ``jax.grad``:

- **parameters** are traced inputs: model parameters (one value, or one per node with
  ``FreeParameter(per_node=True)``; the derived parameters are recomputed from them), coupling
  and stimulus parameters, and ``network.conduction_speed``, whose delays ``d = length / speed
  / dt`` read the history by linear interpolation (``Network(delays="interpolate")``): ``k =
  floor(d)`` is a constant of the gradient, ``f = d - k`` carries it. The history is sized at
  trace time for the slowest speed the fit may reach (its ``lo``, else half its start value);
  an evaluation that needs a longer one is refused;
- **noise** is fixed: the increments the experiment's single run draws with its seed (common
  random numbers), the same in every evaluation;
- the **step** is the generated kernel of every backend, with the removable singularities of
  its rate functions rewritten (:mod:`brainspec.optimize.removable`), scanned with
  ``lax.scan``; the network inputs are :class:`~brainspec.backends.array_network.NetworkStep`'s;
- **observations** are those of :mod:`brainspec.optimize.jax_observe`, the same numbers as
  the numpy pipeline's;
- **memory**: the steps are scanned in chunks, each under ``jax.checkpoint``, so a gradient
  keeps the state at each chunk's start and recomputes one chunk at a time (memory growing
  like the square root of the number of steps at the default chunk of about ``sqrt(n)``
  steps);
- **truncation** (``truncate=K``): the gradient is cut (``stop_gradient``) every ``K`` steps,
  so that it only follows the last ``K`` steps' influence: biased, but bounded where a chaotic
  regime makes the exact gradient explode.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import FreeParameter, Observation, Optimization, Target
>>> d = Dynamics(state_variables={"x": {"equation": "k - x", "initial_value": 0.0}},
...              parameters={"k": {"value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d, observations={
...     "mean": Observation(kind="temporal_average", period=10.0)})
>>> exp.integration.step_size, exp.integration.duration = 0.1, 20.0
>>> exp.optimizations["k"] = Optimization(
...     free_parameters={"k": FreeParameter(value=1.0, lo=0.0, hi=5.0)},
...     targets={"mean": Target(observation="mean", data=[[2.0], [3.0]], loss="rmse")},
...     method="adam")
>>> forward = differentiable(exp, "k")
>>> round(forward.loss({"k": 1.0}), 6), round(forward.loss({"k": 2.9}), 6)
(1.612391, 0.446691)
"""

from __future__ import annotations

import math

import numpy as np

from brainspec.errors import SpecError
from brainspec.optimize.jax_observe import GRADIENT_LOSSES, observers

__all__ = ["Forward", "differentiable"]

SPEED = "network.conduction_speed"


def _kernel_scope(kernel):
    """The generated functions of ``kernel`` (its program made smooth) in the jax namespace,
    with :func:`~brainspec.optimize.removable.rate`."""
    import dataclasses

    from brainspec.backends.jax import namespace
    from brainspec.lower.kernel import code_name, kernel_source
    from brainspec.optimize.removable import RATE, rate, smooth_program

    program = smooth_program(kernel.program)
    taken = {*program.states, *program.parameters, *program.coupling_inputs}
    taken |= {name for name, *_ in program.functions} | {s for s, _ in program.outputs}
    if program is not kernel.program and RATE in taken:
        raise SpecError(
            f"model '{program.name}' names something '{RATE}', the name the gradient gives its "
            "smooth rate function",
            hint=f"rename '{RATE}'",
        )
    kernel = dataclasses.replace(kernel, program=program)
    scope = namespace()
    scope[code_name(RATE)] = rate
    exec(compile(kernel_source(kernel), f"<brainspec gradient kernel {kernel.key}>", "exec"), scope)
    return kernel, scope


class Forward:
    """The jax forward model of an optimisation (see the module docstring); made by
    :func:`differentiable`.

    Attributes
    ----------
    names
        The free parameters, in the optimisation's order.
    per_node
        The names of the per-node ones (their values are arrays of one value per node).
    seed
        The noise seed of the fixed draws.
    """

    def __init__(self, experiment, name, *, seed=None, chunk_steps=None, checkpoint=True,
                 truncate=None):  # fmt: skip
        from brainspec.optimize.fit import check, target_data

        check(experiment, name)
        self.experiment = experiment
        self.optimization = opt = experiment.optimizations[name]
        self.data = target_data(experiment, name)
        self.names = list(opt.free_parameters)
        self.per_node = [p for p in self.names if opt.free_parameters[p].per_node]
        self.checkpoint = checkpoint
        self.truncate = None if truncate is None else int(truncate)
        if self.truncate is not None and self.truncate < 1:
            raise SpecError(f"truncate must be a positive number of steps, not {truncate}")
        for key, target in opt.targets.items():
            if target.loss not in GRADIENT_LOSSES:
                raise SpecError(
                    f"optimization '{name}', target '{key}': loss '{target.loss}' has no "
                    "useful gradient",
                    hint=f"use {' or '.join(GRADIENT_LOSSES)}, or method 'cma'",
                )
        self._plan(experiment, name, seed)
        self._targets(experiment, name)
        self.chunk_steps = int(chunk_steps or max(1, round(math.sqrt(self.plan.n_steps))))
        if self.W is not None:
            from brainspec.optimize.segments import pad_noise

            self.W = pad_noise(self.W, self.plan.n_steps, self.chunk_steps, self.block)
        self._W = None
        self._jitted = {}

    # -- what is fixed ----------------------------------------------------------------------
    def _plan(self, experiment, name, seed) -> None:
        from brainspec.engine.run import make_plan, sweepable_parameters
        from brainspec.lower.draws import noise_increments

        opt = self.optimization
        d = experiment.dynamics
        model = [p for p in sweepable_parameters(experiment) if p in d.parameters]
        for p in self.per_node:
            if p not in model:
                raise SpecError(
                    f"optimization '{name}': free parameter '{p}' is per node, but only model "
                    "parameters have a value per node",
                    hint=f"set per_node=False for '{p}'",
                )
        overrides = {}
        if SPEED in self.names:
            if experiment.network.delays != "interpolate":
                raise SpecError(
                    f"optimization '{name}': free parameter '{SPEED}' has no gradient with "
                    "rounded delays",
                    hint="set Network(delays='interpolate'), whose delays read the history "
                    "linearly between steps",
                )
            speed = opt.free_parameters[SPEED]
            self.slowest = speed.lo if speed.lo is not None and speed.lo > 0 else speed.value / 2
            overrides[SPEED] = np.array([self.slowest])
        plan = make_plan(experiment, parameter_values=overrides or None)
        integ = experiment.integration
        own = integ.seed is not None or (integ.noise is not None and integ.noise.seed is not None)
        if seed is not None and not own and plan.seed is not None:
            plan.seed = int(seed)  # the seed when the experiment sets none
            plan.draw_initial()
        self.seed = plan.seed
        self.plan = plan
        self.kernel, self.scope = _kernel_scope(plan.kernel)
        self.model_index = {p: i for i, p in enumerate(plan.kernel.program.model_parameters)}
        self.W = None
        if plan.sigma is not None:
            self.W = noise_increments(plan.rng(), plan.n_steps, plan.sigma, plan.dt)
        self.noise_scale = _noise_scale(experiment, plan, self.names)
        net = plan.network
        if net is not None:
            from brainspec.backends.array_network import initial_history

            self.H0 = initial_history(plan)
            if SPEED in self.names:
                from brainspec.engine.network import delay_factor
                from brainspec.network.connectome import edges

                lengths = edges(experiment.network)[3] * delay_factor(experiment)
                self.lengths = lengths[:, None]  # d = lengths / speed / dt, as the engine's
            self.coupling_index = {
                f"coupling.{p}": i for i, p in enumerate(experiment.coupling.parameters)
            } if experiment.coupling is not None else {}  # fmt: skip
            self.stimulus_index = {}
            modes = d.number_of_modes
            for k, (key, stim) in enumerate(experiment.stimuli.items()):
                for j, p in enumerate(stim.parameters):
                    self.stimulus_index[f"stimulus.{key}.{p}"] = (k * modes, modes, j)

    def _targets(self, experiment, name) -> None:
        from brainspec.observe.derived import FunctionalConnectivity, parameters
        from brainspec.observe.kinds import kind_of

        self.fc = {}  # observation -> (source, discard, fisher_z)
        needed = []
        for key, target in self.optimization.targets.items():
            obs = experiment.observations[target.observation]
            kind = kind_of(obs.kind)
            if kind.name == "functional_connectivity":
                source = obs.source or FunctionalConnectivity().default_source(
                    experiment.observations
                )
                p = parameters(target.observation, obs, {"discard": 0.0, "fisher_z": 0.0},
                               "a functional connectivity")  # fmt: skip
                self.fc[target.observation] = (source, p["discard"], bool(p["fisher_z"]))
                needed.append(source)
            elif kind.derived:
                raise SpecError(
                    f"optimization '{name}', target '{key}': observation "
                    f"'{target.observation}' is of kind '{kind.name}', which the gradient "
                    "does not go through",
                    hint="gradient methods observe raw, subsample, temporal_average, bold, "
                    "bold_tvb and functional_connectivity of them; use method 'cma'",
                )
            else:
                needed.append(target.observation)
        self.observers = observers(experiment, self.plan, list(dict.fromkeys(needed)))
        periods = [o.period for o in self.observers.values()]
        self.block = math.lcm(*periods) if periods else 1

    # -- the traced inputs ------------------------------------------------------------------
    def _params(self, theta):
        """The plan's parameter array with the free model parameters' values, and the
        derived parameters recomputed from them."""
        import jax.numpy as jnp
        import sympy

        from brainspec.lower.kernel import KernelPrinter

        prog = self.plan.kernel.program
        rows = [jnp.asarray(r) for r in self.plan.params]
        for p, i in self.model_index.items():
            if p in theta:
                value = jnp.asarray(theta[p], dtype=jnp.float64)
                rows[i] = jnp.broadcast_to(value.reshape(-1, 1), rows[i].shape)
        if prog.derived_parameters:
            printer = KernelPrinter()
            scope = dict(self.scope)
            n_model = len(prog.model_parameters)
            for i, p in enumerate(prog.parameters[:n_model]):
                scope[printer.doprint(sympy.Symbol(p))] = rows[i]
            for j, (p, expr) in enumerate(prog.derived_parameters):
                value = eval(printer.doprint(expr), scope)  # printed from the lowered program
                rows[n_model + j] = jnp.broadcast_to(value, rows[n_model + j].shape)
                scope[printer.doprint(sympy.Symbol(p))] = rows[n_model + j]
        return jnp.stack(rows)

    def _network(self, theta):
        """The :class:`NetworkStep` of the run with the free coupling, stimulus and speed
        values."""
        import jax
        import jax.numpy as jnp

        from brainspec.backends.jax import _set_history

        net = self.plan.network
        cparams = jnp.asarray(net.coupling_params)
        for p, i in self.coupling_index.items():
            if p in theta:
                cparams = cparams.at[i].set(jnp.asarray(theta[p], dtype=jnp.float64))
        sparams = [jnp.asarray(s) for s in net.stimulus_params]
        for p, (first, modes, j) in self.stimulus_index.items():
            if p in theta:
                for k in range(first, first + modes):
                    sparams[k] = sparams[k].at[j].set(jnp.asarray(theta[p], dtype=jnp.float64))
        extra = {}
        delays = jnp.asarray(net.delays)
        if SPEED in theta:
            d = self.lengths / theta[SPEED] / self.plan.dt
            k = jnp.floor(jax.lax.stop_gradient(d))
            delays, extra["fractions"] = k.astype(jnp.int64), d - k
        elif net.fractions is not None:
            extra["fractions"] = jnp.asarray(net.fractions)
        weights = jnp.asarray(net.weights)
        targets = jnp.asarray(net.targets)

        def sum_into_targets(value):
            return jax.ops.segment_sum(weights[:, None] * value, targets, num_segments=net.n_nodes)

        from brainspec.backends.array_network import ArrayOps, NetworkStep

        return NetworkStep.of(
            ArrayOps(jnp.broadcast_to, _set_history, sum_into_targets), self.kernel, self.scope,
            targets=targets, sources=jnp.asarray(net.sources), delays=delays,
            coupling_params=cparams, stimulus_params=sparams,
            stimulus_weights=jnp.asarray(net.stimulus_weights), n_nodes=net.n_nodes,
            horizon=self.H0.shape[0], **extra,
        )  # fmt: skip

    def check_values(self, values: dict) -> None:
        """Refuse values the traced run cannot take: unknown or missing names, per-node values
        of the wrong size, a conduction speed slower than the history was sized for."""
        missing = [p for p in self.names if p not in values]
        unknown = [p for p in values if p not in self.names]
        if missing or unknown:
            raise SpecError(
                "the values name "
                + (f"no value for {', '.join(missing)}" if missing else "")
                + (" and " if missing and unknown else "")
                + (f"unknown parameters {', '.join(unknown)}" if unknown else ""),
                hint=f"give a value for each free parameter: {', '.join(self.names)}",
            )
        n = self.plan.batch_shape[0]
        for p in self.per_node:
            if np.shape(values[p]) != (n,):
                raise SpecError(
                    f"free parameter '{p}' is per node: give {n} values, not {np.size(values[p])}"
                )
        if SPEED in values:
            speed = float(values[SPEED])
            longest = float(np.floor(np.max(self.lengths) / speed / self.plan.dt)) + 2
            if longest > self.H0.shape[0]:
                raise SpecError(
                    f"{SPEED} = {speed:g} needs a delay history of "
                    f"{int(longest)} steps; the gradient's was sized for speeds down to "
                    f"{self.slowest:g} ({self.H0.shape[0]} steps)",
                    hint=f"give '{SPEED}' a lower bound lo (the slowest speed to allow)",
                )

    # -- the run ----------------------------------------------------------------------------
    def outputs(self, theta, W):
        """The targets' observations (jax arrays shaped as the numpy pipeline's) and each
        target's loss, from a run with ``theta``."""
        import jax.numpy as jnp

        from brainspec.optimize.jax_observe import connectivity, target_loss
        from brainspec.optimize.segments import run_segments

        if self.noise_scale:  # the fixed draws, scaled to the free intensities
            factor = jnp.ones(W.shape[-3])
            for p, (rows, base) in self.noise_scale.items():
                factor = factor.at[rows].set(theta[p] / base)
            W = W * factor[:, None, None]
        series = run_segments(self, theta, W)
        observed = {}
        for name, (values, _) in series.items():
            observed[name] = values[:, 0] if values.ndim == 3 and values.shape[1] == 1 else values
        for name, (source, discard, fisher_z) in self.fc.items():
            values, times = series[source]
            keep = np.flatnonzero(times >= times[0] + discard) if times.size else []
            if discard and len(keep) < 2:
                raise SpecError(f"observation '{name}': discarding {discard:g} leaves "
                                f"{len(keep)} samples", hint="a shorter discard, or a longer run")  # fmt: skip
            r = connectivity(values[keep][:, 0] if values.ndim == 3 and values.shape[1] == 1
                             else values[keep])  # fmt: skip
            if fisher_z:
                eye = np.eye(r.shape[-1], dtype=bool)
                r = jnp.where(eye, jnp.nan, jnp.arctanh(jnp.where(eye, 0.0, r)))
            observed[name] = r
        losses = {
            key: target_loss(t.loss, observed[t.observation], self.data[key])
            for key, t in self.optimization.targets.items()
        }
        return observed, losses

    def _theta(self, values: dict) -> dict:
        import jax.numpy as jnp

        self.check_values(values)
        return {p: jnp.asarray(values[p], dtype=jnp.float64) for p in self.names}

    def objective(self, theta, W):
        """``(loss, per-target losses)`` of ``theta`` (jax values), differentiable."""
        import jax.numpy as jnp

        _, losses = self.outputs(theta, W)
        weights = [t.weight for t in self.optimization.targets.values()]
        per_target = jnp.stack(list(losses.values()))
        return jnp.dot(jnp.asarray(weights), per_target), per_target

    def _call(self, what: str, values: dict):
        import jax

        from brainspec.backends.jax import x64

        with x64():
            if what not in self._jitted:
                if what == "grad":
                    fn = jax.value_and_grad(self.objective, has_aux=True)
                elif what == "loss":
                    fn = self.objective
                else:
                    fn = lambda theta, W: self.outputs(theta, W)[0]  # noqa: E731
                self._jitted[what] = jax.jit(fn)
            if self.W is not None and self._W is None:
                self._W = jax.numpy.asarray(self.W)  # on the device once
            return jax.device_get(self._jitted[what](self._theta(values), self._W))

    def loss(self, values: dict) -> float:
        """The weighted loss at ``values`` (name -> a number, or an array per node)."""
        total, _ = self._call("loss", values)
        return float(total)

    def target_losses(self, values: dict) -> dict[str, float]:
        """Each target's loss at ``values``."""
        _, per_target = self._call("loss", values)
        return dict(zip(self.optimization.targets, map(float, per_target), strict=True))

    def observations(self, values: dict) -> dict[str, np.ndarray]:
        """The targets' observations at ``values`` (numpy arrays)."""
        return {k: np.asarray(v) for k, v in self._call("observations", values).items()}

    def value_and_grad(self, values: dict):
        """``(loss, per-target losses, gradients)`` at ``values``: the gradients as a dict
        like ``values`` (per-node parameters: one derivative per node)."""
        (total, per_target), grads = self._call("grad", values)
        grads = {p: (np.asarray(g) if p in self.per_node else float(g)) for p, g in grads.items()}
        return float(total), np.asarray(per_target), grads


def _noise_scale(experiment, plan, names) -> dict:
    """``name -> (rows of the noise increments, the intensity they were drawn with)`` of the
    free noise intensities (:func:`~brainspec.engine.run.noise_parameters`): the draws are
    fixed, so an intensity scales its rows."""
    from brainspec.engine.noise import noise_parameters
    from brainspec.symbolic.modes import element

    out = {}
    states = plan.kernel.program.states
    for p, targets in noise_parameters(experiment).items():
        if p not in names:
            continue
        rows = [r for r, i in enumerate(plan.kernel.noise_states)
                if element(states[i])[0] in targets]  # fmt: skip
        if not rows or plan.kernel.noise != "additive" or plan.ntau > 0:
            raise SpecError(
                f"free parameter '{p}': the gradient scales additive white noise drawn with a "
                "nonzero intensity",
                hint="start from a nonzero intensity; for multiplicative or coloured noise use "
                "method 'cma'",
            )
        out[p] = (np.array(rows), float(plan.sigma[rows[0], 0, 0]))
    return out


def differentiable(experiment, name: str, *, seed: int | None = None,
                   chunk_steps: int | None = None, checkpoint: bool = True,
                   truncate: int | None = None) -> Forward:  # fmt: skip
    """The jax forward model of optimisation ``name`` of ``experiment`` (a :class:`Forward`;
    see the module docstring).

    ``seed`` is the noise seed of the fixed draws when the experiment sets none (default: a
    fresh one; the seed drawn with is :attr:`Forward.seed`); ``chunk_steps`` the steps per
    checkpointed chunk (default about the square root of the number of steps; rounded to
    whole sampling periods); ``checkpoint=False`` keeps every step for the gradient instead
    (memory linear in the steps, and on a CPU no faster); ``truncate=K`` cuts the gradient
    every ``K`` steps (for chaotic regimes).
    """
    return Forward(experiment, name, seed=seed, chunk_steps=chunk_steps, checkpoint=checkpoint,
                   truncate=truncate)  # fmt: skip
