"""Feedback inhibition control (FIC): each region's inhibitory weight tuned so that its
excitatory rate sits at a target, before a network is compared with data.

Deco et al. (2014, J Neurosci 34:7886, "How local excitation-inhibition ratio impacts the whole
brain dynamics") clamp the excitatory rate of every region of the reduced Wong-Wang network at
about 3 Hz by adjusting its local inhibitory weight ``J_i``: they simulate the network without
noise, compare each region's mean excitatory rate with the target, change ``J_i`` in the
direction of the error and repeat until every rate is at the target. The weights needed grow
with the network input a region receives, so they depend on the global coupling and on the
structural connectivity: FIC is a tuning step that runs again at every coupling a sweep or a
fit evaluates.

The iteration here is Deco's update, a step of every region's weight proportional to its
rate error, ``J_i <- J_i - (rate_i - target) / s_i``, accelerated by **Anderson mixing**
(Walker and Ni 2011, SIAM J Numer Anal 49:1715): each new iterate is the combination of the
last :data:`MEMORY` iterates and steps whose steps cancel best in the least-squares sense, a
multisecant quasi-Newton method that learns the network's Jacobian from the iterates
themselves. Why not a secant per region: the regions are coupled (a region's rate also falls
when its neighbours' inhibition rises), and the slope a region measures between two
iterations is mostly its neighbours' doing once its own change is small; and why not Newton:
its Jacobian would cost a run per region. The base step contracts where the gain ``s_i`` is
about the slope of the map (a probe gives it: the first iteration runs every member twice in
one batch, at ``J`` and at ``1.1 J``), and Anderson acceleration converges locally no slower
than its base iteration (Toth and Kelley 2015, SIAM J Numer Anal 53:805). On the HCP group
connectome (80 regions, ``coupling.a = 1``, runs of 1.2 s at dt 1 ms) it brings every region
within 0.01 Hz in 16 (``G`` 0.15) to 33 (``G`` 0.3) iterations, where the plain update needs
more than 50; near the edge of stability (``G`` 0.4) the target state relaxes in about a second
and longer runs are needed (with 1.2 s it stalls near 0.1 Hz). A weight changes by at most :data:`MAX_CHANGE` of itself per iteration (a step
from the high- to the low-activity branch is a jump the mixing must not extrapolate), and a
region whose run is not finite keeps its weight and halves its next step. Every member's regions update at
once; every iteration of all members is one batched run on the backend that ``"auto"`` picks
(compiled for networks), warm-started at the states the last iteration ended in, and members
that have converged leave the batch. Where the target state is unstable (strong coupling: on
the HCP connectome with ``coupling.a = 1``, ``G`` above about 0.5) no weights hold it and FIC
reports the regions it could not bring to the target.

The rate is averaged exactly over the window after the transient: the model is given one more
state variable, ``dR/dt = rate`` (the rate's running integral, integrated by the same scheme),
and the mean is ``(R(end) - R(start)) / window``, read from the first and last recorded rows,
so no trace is kept and the rate may be any derived variable (it depends on the network input,
which a trace of the states does not hold). The integral at the window's middle gives the two
halves' means: a region counts as converged when its mean is within ``tolerance`` of the
target *and* the halves agree within ``tolerance`` (the run had settled).

Examples
--------
>>> from brainspec import SimulationExperiment
>>> from brainspec.models import load_model
>>> exp = SimulationExperiment(dynamics=load_model("ReducedWongWangExcInh"),
...                            network={"number_of_nodes": 3, "weights": [[0, 1, 1], [1, 0, 0],
...                                                                       [1, 0, 0]]},
...                            coupling="Linear")
>>> exp.coupling.parameters["a"].value = 0.1
>>> exp.integration.step_size = 1.0
>>> tuned = fic(exp, duration=1000.0, transient=600.0, backend="numpy")
>>> bool(tuned.converged.all()), bool(abs(tuned.rates - 3.0).max() < 0.01)
(True, True)
>>> bool(tuned.values[0] > tuned.values[1])  # the hub receives more input: more inhibition
True
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from brainspec.errors import SpecError, did_you_mean

__all__ = ["FICResult", "fic", "fic_values"]

log = logging.getLogger(__name__)

#: the state variable FIC adds to the model: the running integral of the rate
INTEGRAL = "fic_rate_integral"
#: the relative change of the weight in the first iteration's probe
PROBE = 0.1
#: the largest relative change of a weight in one iteration
MAX_CHANGE = 0.1
#: iterates that Anderson acceleration mixes
MEMORY = 6


@dataclass
class FICResult:
    """What :func:`fic` found: per region (and member, for a batch) the tuned weight
    (``values``), the mean rate at it (``rates``), whether it converged; ``iterations`` run,
    ``history`` the largest ``|rate - target|`` after each, and the tuned ``experiment`` (a
    copy whose ``parameter`` holds one value per node; ``None`` for a batch of members).

    Arrays are ``(nodes,)`` for one experiment and ``(members, nodes)`` for a batch.
    """

    spec: object
    values: np.ndarray
    rates: np.ndarray
    converged: np.ndarray
    settled: np.ndarray
    iterations: int
    history: np.ndarray
    labels: list[str]
    experiment: object = field(default=None, repr=False)

    @property
    def error(self) -> np.ndarray:
        """``rates - target``."""
        return self.rates - self.spec.target

    def table(self):
        """A pandas DataFrame, one row per region (and member): the weight, the rate, its
        error and whether it converged.

        >>> import numpy as np
        >>> from brainspec.schema import FIC
        >>> r = FICResult(FIC(), np.array([1.0, 1.2]), np.array([3.0, 3.02]),
        ...               np.array([True, False]), np.array([True, True]), 4,
        ...               np.array([0.5, 0.02]), ["a", "b"])
        >>> r.table().round(3)  # doctest: +NORMALIZE_WHITESPACE
                J_i  rate  error  converged
        region
        a       1.0  3.00   0.00       True
        b       1.2  3.02   0.02      False
        """
        import pandas as pd

        values, rates = np.atleast_2d(self.values), np.atleast_2d(self.rates)
        members = values.shape[0]
        if self.values.ndim == 1:
            index = pd.Index(self.labels, name="region")
        else:
            index = pd.MultiIndex.from_product(
                [range(members), self.labels], names=["member", "region"]
            )
        return pd.DataFrame(
            {
                self.spec.parameter: values.ravel(),
                "rate": rates.ravel(),
                "error": (rates - self.spec.target).ravel(),
                "converged": np.atleast_2d(self.converged).ravel(),
            },
            index=index,
        )


def _spec(spec, options):
    from brainspec.schema.optimization import FIC

    if spec is None:
        return FIC(**options)
    if options:
        return spec.model_copy(update=options)
    return spec


def _tuning_experiment(experiment, spec):
    """A noise-free copy of ``experiment`` for the tuning runs: the rate's integral added as a
    state, no observations, explorations, continuations or optimisations, the initial values
    as initial conditions, FIC's duration and transient."""
    from brainspec.schema.dynamics import StateVariable

    experiment.complete()
    d = experiment.dynamics
    name = d.name or "the model"
    if spec.parameter not in d.parameters:
        raise SpecError(
            f"FIC: model '{name}' has no parameter '{spec.parameter}' to tune"
            f"{did_you_mean(spec.parameter, list(d.parameters))}",
            hint="FIC tunes a feedback inhibition weight (ReducedWongWangExcInh's J_i); name "
            "the model's own with FIC(parameter=..., rate=...)",
        )
    rates = list(d.derived_variables) + list(d.state_variables)
    if spec.rate not in rates:
        raise SpecError(
            f"FIC: model '{name}' has no derived or state variable '{spec.rate}' to read the "
            f"excitatory rate from{did_you_mean(spec.rate, rates)}",
            hint="name the excitatory rate with FIC(rate=...)",
        )
    if d.number_of_modes > 1:
        raise SpecError(f"FIC: model '{name}' has modes; FIC tunes one weight per region")
    if d.is_discrete or experiment.integration.is_adaptive:
        raise SpecError(
            f"FIC: integration method '{experiment.integration.method}' has no fixed step",
            hint="use a fixed-step method (Heun, RK4, Euler)",
        )
    out = experiment.model_copy(deep=True)
    out.explorations, out.continuations, out.optimizations = {}, {}, {}
    out.observations = {}
    out.dynamics.state_variables[INTEGRAL] = StateVariable(
        equation=spec.rate, initial_value=0.0, description="FIC: the running integral of the rate"
    )
    integ = out.integration
    integ.noise = None
    integ.initial_conditions = "initial_value"
    integ.duration, integ.transient_time = spec.duration, spec.transient
    return out


class _Window:
    """The sink of one tuning run: the integral at the window's first, middle and last
    recorded rows, and the final state."""

    def __init__(self, n_records: int, column: int):
        self.middle = (n_records - 1) // 2
        self.last_row = n_records - 1
        self.column = column
        self.first = self.mid = self.last = self.state = None

    def __call__(self, first_row: int, rows: np.ndarray) -> None:
        stop = first_row + len(rows)
        if first_row == 0:
            self.first = rows[0, self.column].copy()
        if first_row <= self.middle < stop:
            self.mid = rows[self.middle - first_row, self.column].copy()
        if stop - 1 == self.last_row:
            self.last = rows[-1, self.column].copy()
            self.state = rows[-1].copy()


def _measure(tuning, values, weights, x0, backend, spec):
    """One batched, noise-free run: ``(rate, settled, final state)`` per node and member, at
    the parameter ``values`` (``(members,)`` or ``(members, nodes)`` each) and ``weights``
    ``(members, nodes)``."""
    from brainspec.backends.registry import get_backend
    from brainspec.engine.run import make_plan

    members = weights.shape[0]
    plan = make_plan(tuning, parameter_values={**values, spec.parameter: weights}, batch=members)
    column = plan.kernel.program.states.index(INTEGRAL)
    if x0 is not None:
        plan.x0 = x0.copy()
    plan.x0[column] = 0.0
    plan.sink = window = _Window(plan.n_records, column)
    get_backend(backend, plan=plan).simulate(plan)
    dt = plan.dt
    span = (window.last_row * dt, window.middle * dt, (window.last_row - window.middle) * dt)
    with np.errstate(all="ignore"):
        rate = ((window.last - window.first) / span[0]).T
        first_half = ((window.mid - window.first) / span[1]).T
        second_half = ((window.last - window.mid) / span[2]).T
    settled = np.abs(first_half - second_half) < spec.tolerance
    return rate, settled, window.state


def _start(experiment, spec, given, members, n_nodes):
    """The weights to start from, ``(members, nodes)``: given as a parameter value, else the
    experiment's (one value or one per node)."""
    from brainspec.engine.run import _values

    if spec.parameter in given:  # (members,) or (members, nodes)
        start = np.asarray(given[spec.parameter], dtype=float)
        if start.ndim < 2:
            start = np.repeat(np.atleast_1d(start)[:, None], n_nodes, axis=1)
    else:  # one value, or one per node
        value = experiment.dynamics.parameters[spec.parameter].value
        start = _values(f"parameter '{spec.parameter}'", value, n_nodes)
    return np.broadcast_to(start, (members, n_nodes)).astype(float)


def _members(given) -> int:
    sizes = {np.atleast_1d(np.asarray(v)).shape[0] for v in given.values()}
    if len(sizes) > 1:
        raise SpecError(
            f"FIC: the parameter values have different numbers of members ({sorted(sizes)})",
            hint="give every parameter one value per member (or a (members, nodes) array)",
        )
    return sizes.pop() if sizes else 1


class _Search:
    """The search of every member and region, arrays ``(members, nodes)``: the weights ``J``,
    the rate there, the gain (slope) of the base step, and per member the last
    :data:`MEMORY` iterates and steps Anderson acceleration mixes; ``state`` ``(n_states,
    nodes, members)`` holds the final states the next run starts from."""

    def __init__(self, J, rate, settled, slope, state, spec, floor):
        self.J, self.rate, self.settled, self.slope, self.state = J, rate, settled, slope, state
        self.spec, self.floor = spec, floor
        self.past: list[list] = [[] for _ in range(J.shape[0])]

    def done(self, at=slice(None)) -> np.ndarray:
        return (np.abs(self.rate[at] - self.spec.target) < self.spec.tolerance) & self.settled[at]

    def error(self) -> float:
        return float(np.nanmax(np.abs(self.rate - self.spec.target)))

    def propose(self, at) -> np.ndarray:
        """The next weights of the members ``at``: the base step ``-(rate - target) / slope``
        mixed with the last ones (Anderson), each region's change at most :data:`MAX_CHANGE`
        of its weight."""
        out = np.empty((len(at), self.J.shape[1]))
        for row, k in enumerate(at):
            J = self.J[k]
            f = -np.where(np.isfinite(self.rate[k]), self.rate[k] - self.spec.target, 0.0)
            f = f / self.slope[k]
            past = self.past[k]
            past.append((J.copy(), f))
            del past[:-MEMORY]
            new = J + f
            if len(past) > 1:  # the combination of the last steps that cancels the step best
                dF = np.diff(np.array([p[1] for p in past]), axis=0).T
                dJ = np.diff(np.array([p[0] for p in past]), axis=0).T
                gamma = np.linalg.lstsq(dF, f, rcond=None)[0]
                new = new - (dJ + dF) @ gamma
            cap = np.maximum(MAX_CHANGE * np.abs(J), MAX_CHANGE * (np.abs(J) < 1e-3))
            out[row] = np.maximum(J + np.clip(new - J, -cap, cap), self.floor)
        return out

    def update(self, at, trial, rate, settled, state) -> None:
        """Take the run at ``trial`` of the members ``at``; a region whose run was not
        finite keeps its weights and its gain doubles (the next step is half as long)."""
        bad = ~np.isfinite(rate)
        self.slope[at] = np.where(bad, 2 * self.slope[at], self.slope[at])
        self.J[at] = np.where(bad, self.J[at], trial)
        self.rate[at] = np.where(bad, self.rate[at], rate)
        self.settled[at] = np.where(bad, self.settled[at], settled)
        self.state[..., at] = np.where(bad.T[None], self.state[..., at], state)


def _tune(experiment, spec, given, backend):
    tuning = _tuning_experiment(experiment, spec)
    n_nodes = tuning.network.number_of_nodes
    given = {k: np.asarray(v, dtype=float) for k, v in (given or {}).items()}
    members = _members(given)
    J = _start(experiment, spec, given, members, n_nodes)
    values = {k: v for k, v in given.items() if k != spec.parameter}
    domain = experiment.dynamics.parameters[spec.parameter].domain
    floor = domain.lo if domain is not None and np.isfinite(domain.lo) else -np.inf

    def run(index, weights, x0):
        sub = {k: v[index] for k, v in values.items()}
        return _measure(tuning, sub, weights, x0, backend, spec)

    # the probe: every member at J and at (1 + PROBE) J, in one batch, for the first slope
    everyone = np.arange(members)
    probe = J * (1 + PROBE) + np.where(J == 0, PROBE, 0.0)
    rate, settled, state = run(np.tile(everyone, 2), np.concatenate([J, probe]), None)
    with np.errstate(all="ignore"):
        slope = (rate[members:] - rate[:members]) / (probe - J)
    slope = np.where(np.isfinite(slope) & (slope < 0), slope, np.nan)
    for row in slope:  # a region whose probe said nothing: its member's median slope
        row[np.isnan(row)] = np.nanmedian(row) if np.isfinite(row).any() else -1.0
    search = _Search(J, rate[:members], settled[:members], slope, state[..., :members], spec,
                     floor)  # fmt: skip
    history = [search.error()]
    done = search.done().all(axis=1)
    iterations = 1
    while not done.all() and iterations < spec.max_iterations:
        active = np.flatnonzero(~done)
        trial = search.propose(active)
        search.update(active, trial, *run(active, trial, search.state[..., active]))
        iterations += 1
        done[active] = search.done(active).all(axis=1)
        history.append(search.error())
        log.debug("FIC: iteration %d, largest |rate - target| %.3g, %d members left",
                  iterations, history[-1], int((~done).sum()))  # fmt: skip
    converged = search.done()
    if not converged.all():
        log.warning(
            "FIC: %d of %d regions (in %d of %d members) are not within %g of the target %g "
            "after %d iterations (largest error %.3g)",
            int((~converged).sum()), converged.size, int((~converged.all(axis=1)).sum()),
            members, spec.tolerance, spec.target, iterations, history[-1],
        )  # fmt: skip
    labels = [n.label or str(n.id) for n in experiment.network.nodes]
    return search.J, search.rate, converged, search.settled, iterations, np.array(history), labels


def fic(experiment, spec=None, *, parameter_values=None, backend: str = "auto", **options):
    """Tune ``experiment``'s inhibitory weights by feedback inhibition control; returns a
    :class:`FICResult`, per region (see the module docstring for the method).

    ``spec`` is a :class:`~brainspec.schema.FIC` (or give its fields as keywords: ``target``,
    ``tolerance``, ``max_iterations``, ``duration``, ``transient``, ``parameter``, ``rate``).
    The experiment's noise is ignored and its initial values are the initial conditions;
    everything else (network, delays, coupling, step, parameters) is the experiment's. The
    search starts at the weights the experiment holds (one value or one per node). With
    ``parameter_values`` (names as exploration axes name them, ``(members,)`` or ``(members,
    nodes)`` arrays), every member is tuned, all in one batched run per iteration, and the
    result's arrays are ``(members, nodes)``; given a value of the tuned parameter itself,
    each member starts there. The experiment itself is not changed.

    Examples
    --------
    >>> from brainspec import SimulationExperiment
    >>> from brainspec.models import load_model
    >>> exp = SimulationExperiment(dynamics=load_model("ReducedWongWangExcInh"),
    ...                            network={"number_of_nodes": 2, "weights": [[0, 1], [1, 0]]},
    ...                            coupling="Linear")
    >>> exp.integration.step_size = 1.0
    >>> tuned = fic(exp, duration=1000.0, transient=600.0, backend="numpy")
    >>> tuned.iterations < 10, bool(tuned.converged.all())
    (True, True)
    >>> J = tuned.experiment.dynamics.parameters["J_i"].value
    >>> len(J), exp.dynamics.parameters["J_i"].value
    (2, 1.0)
    """
    spec = _spec(spec, options)
    J, rate, converged, settled, iterations, history, labels = _tune(
        experiment, spec, parameter_values, backend
    )
    tuned = None
    if parameter_values is None:
        J, rate, converged, settled = J[0], rate[0], converged[0], settled[0]
        tuned = experiment.model_copy(deep=True)
        tuned.dynamics.parameters[spec.parameter].value = J.tolist()
    return FICResult(spec, J, rate, converged, settled, iterations, history, labels, tuned)


def fic_values(experiment, parameter_values=None, spec=None, *, backend: str = "auto"):
    """The tuned weights of every member: ``{parameter: (members, nodes) array}``, for the
    members ``parameter_values`` describe (names as exploration axes name them, ``(members,)``
    or ``(members, nodes)`` arrays; none: the experiment itself, one member), ready to be
    passed on with them as a run's parameter values. ``spec`` is a
    :class:`~brainspec.schema.FIC` (default ``FIC()``). One batched run per iteration for all
    members (:func:`fic`); members that do not converge are logged as a warning and keep the
    weights they reached.

    Examples
    --------
    >>> import numpy as np
    >>> from brainspec import SimulationExperiment
    >>> from brainspec.models import load_model
    >>> from brainspec.schema import FIC
    >>> exp = SimulationExperiment(dynamics=load_model("ReducedWongWangExcInh"),
    ...                            network={"number_of_nodes": 2, "weights": [[0, 1], [1, 0]]},
    ...                            coupling="Linear")
    >>> exp.integration.step_size = 1.0
    >>> J = fic_values(exp, {"G": np.array([1.0, 3.0])}, FIC(duration=1000, transient=600),
    ...                backend="numpy")["J_i"]
    >>> J.shape, bool(J[1].mean() > J[0].mean())  # more coupling, more inhibition
    ((2, 2), True)
    """
    spec = _spec(spec, {})
    J = _tune(experiment, spec, parameter_values or {}, backend)[0]
    return {spec.parameter: J}
