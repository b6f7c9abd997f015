"""An experiment's observations computed piece by piece, as a run makes its rows.

:class:`ObservationStream` is what a run hands its recorded rows to (``stream(first_row,
rows)``, the engine's sink protocol): every observation read from the states takes each piece
as it comes (:mod:`brainspec.observe.kinds`: monitors keep their samples, BOLD carries the
hemodynamic state from one piece to the next), so a long run or an exploration's chunk of
members is observed without holding its trace. :meth:`~ObservationStream.finish` completes
them and computes the derived observations (FC ...) from their sources.

Mistakes in the specification (an unknown variable, a bad BOLD parameter) are raised when the
stream is made, before anything runs. An observation that fails while it is computed (a
discard longer than the run, hemodynamics that diverge) is reported in
:attr:`~ObservationStream.failures` with what to change, and the others are still computed,
unless ``strict``.

Examples
--------
>>> import numpy as np
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema.observation import Observation
>>> exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
>>> exp.observations = {"mean_of_2": Observation(kind="temporal_average", period=2.0)}
>>> stream = ObservationStream(exp, dt=1.0, n_nodes=1)
>>> rows = np.arange(1.0, 7.0)[:, None, None, None]  # x = t at t = 1 ... 6
>>> stream(0, rows[:3]); stream(3, rows[3:])  # two pieces, cut inside a window
>>> stream.finish()["mean_of_2"].values[:, 0].tolist()
[1.5, 3.5, 5.5]
"""

from __future__ import annotations

import logging

import numpy as np

from brainspec.errors import SimulationError, SpecError, did_you_mean
from brainspec.observe.context import ObservationContext
from brainspec.observe.kinds import interest_stream, kind_of

__all__ = ["ObservationStream", "order"]

log = logging.getLogger(__name__)

#: what an observation may raise while it is computed and still leave the run
_FAILURES = (SpecError, SimulationError, ArithmeticError, ValueError)


def order(observations: dict) -> list[str]:
    """Names in dependency order: every derived observation after its source. A source must
    name another observation that is a time series: one read from the states, or a derived one
    that gives a series (its kind's ``series``, e.g. ``preprocessed``)."""
    names = list(observations)
    kinds = {n: kind_of(observations[n].kind) for n in names}
    derived = [n for n in names if kinds[n].derived]
    for name in derived:
        source = observations[name].source
        if source is None:
            continue
        if source not in observations:
            others = [n for n in names if n != name]
            raise SpecError(
                f"observation '{name}': unknown source '{source}'{did_you_mean(source, others)}",
                hint=f"source names another observation ({', '.join(others) or 'none'})",
            )
        if kinds[source].derived and not getattr(kinds[source], "series", False):
            raise SpecError(
                f"observation '{name}': source '{source}' is itself derived "
                f"({observations[source].kind}) and no time series; name a time series"
            )
    placed = [n for n in names if not kinds[n].derived]
    waiting = list(derived)
    while waiting:
        ready = [n for n in waiting if _source(n, observations, kinds) in (None, *placed)]
        if not ready:
            raise SpecError(
                f"observations {', '.join(waiting)} name each other as sources in a circle",
                hint="each derived observation needs a source that does not depend on it",
            )
        placed += ready
        waiting = [n for n in waiting if n not in ready]
    return placed


def _source(name, observations, kinds):
    obs = observations[name]
    return obs.source or kinds[name].default_source(observations)


class ObservationStream:
    """Every observation of ``experiment`` for a run with step ``dt`` on ``n_nodes`` nodes
    (``states``: the state names in row order, default the lowered program's).

    Call it with ``(first_row, rows)`` for each piece of recorded rows ``(time, state, node,
    batch)``, in order; ``times`` are the run's recorded times (default ``(first_row + 1 +
    i) * dt`` with ``transient_steps`` steps before the first row). ``keep_batch`` keeps a
    ``batch`` dim of one member.
    """

    def __init__(
        self,
        experiment,
        dt: float,
        n_nodes: int,
        states=None,
        *,
        transient_steps: int = 0,
        keep_batch: bool = False,
        strict: bool = False,
    ):
        experiment.complete()
        self.observations = experiment.observations
        self.context = ObservationContext.of_run(
            experiment, dt, states, n_nodes, keep_batch=keep_batch
        )
        self.transient_steps = transient_steps
        self.strict = strict
        self.order = order(self.observations)
        self.failures: dict[str, str] = {}
        self.streams = {}
        self._default_source = None
        for name in self.order:
            obs = self.observations[name]
            kind = kind_of(obs.kind)
            if kind.derived:
                if not (obs.source or kind.default_source(self.observations)):
                    self._default_source = interest_stream(self.context)
                continue
            starter = getattr(kind, "stream", None)
            self.streams[name] = (
                starter(self.context, name, obs) if starter else _Whole(kind, name, obs)
            )

    def __call__(self, first_row: int, rows: np.ndarray, times=None) -> None:
        if times is None:
            steps = self.transient_steps + first_row + 1 + np.arange(len(rows))
            times = steps * self.context.dt
        piece = self.context.with_rows(rows, times)
        for name in list(self.streams):
            try:
                self.streams[name].feed(piece)
            except _FAILURES as err:
                self._failed(name, err)
        if self._default_source is not None:
            self._default_source.feed(piece)

    def finish(self) -> dict:
        """``name -> DataArray`` of every observation that could be computed, in the
        experiment's order (the others are in :attr:`failures`)."""
        done = {}
        for name in self.order:
            obs = self.observations[name]
            kind = kind_of(obs.kind)
            if name in self.failures:
                continue
            try:
                if not kind.derived:
                    done[name] = self.streams[name].result()
                    continue
                source = obs.source or kind.default_source(self.observations)
                if source is not None and source not in done:
                    raise SpecError(
                        f"observation '{name}': its source '{source}' could not be computed",
                        hint=f"see the reason for '{source}'",
                    )
                series = done[source] if source else self._default_source.result()
                done[name] = kind.compute(self.context, name, obs, series)
            except _FAILURES as err:
                self._failed(name, err)
        return {name: done[name] for name in self.observations if name in done}

    def _failed(self, name: str, err: Exception) -> None:
        if self.strict:
            raise err
        self.streams.pop(name, None)
        self.failures[name] = str(err)
        log.warning("observation '%s' could not be computed: %s", name, err)


class _Whole:
    """A kind without a stream: its rows are held and it is computed once at the end."""

    def __init__(self, kind, name, observation):
        self.kind, self.name, self.observation = kind, name, observation
        self.pieces = []

    def feed(self, context) -> None:
        self.pieces.append(context)

    def result(self):
        first = self.pieces[0]
        trace = np.concatenate([p.trace for p in self.pieces])
        times = np.concatenate([p.times for p in self.pieces])
        whole = first.with_rows(trace, times)
        return self.kind.compute(whole, self.name, self.observation, None)
