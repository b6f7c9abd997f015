"""The random numbers of a run: noise increments (white, or TVB's coloured noise), the members'
streams of a sweep, and random initial conditions, so that every backend draws the same numbers
and a member's draws do not depend on how the sweep is cut into chunks.

Examples
--------
>>> w = noise_increments(np.random.default_rng(1), 4, np.ones((1, 1, 2)), dt=0.01)
>>> w.shape
(4, 1, 1, 2)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["INITIAL_KEY", "ColouredNoise", "MemberStreams", "RandomStart", "noise_increments"]

#: the spawn key that keeps the draws of random initial conditions apart from the noise streams
INITIAL_KEY = 0x1C


@dataclass
class RandomStart:
    """Random initial conditions (TVB's default): each state uniform in ``[lo, hi]`` (its
    domain), per node and member, then clamped to ``clamp`` (``(state, lo, hi)``, the kernel's
    clamps). With a delayed network (``horizon > 1``) every row of the history is an
    independent draw as well; ``history_states`` are the states the history holds.

    The generators follow the noise's policy (:meth:`~brainspec.lower.plan.RunPlan.rng`), on
    streams of their own (``SeedSequence(seed, spawn_key=(INITIAL_KEY, ...))``): a single run
    one stream; an exploration's members each their own (``independent``) or, with
    ``common_noise``, the single run's draws (a replicate ``r > 0`` its own). A member's draws
    do not depend on chunking.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> start = RandomStart(np.array([0.0]), np.array([1.0]), (), (), 1)
    >>> plan = SimpleNamespace(seed=7, member_seeds=None, x0=np.zeros((1, 3, 1)))
    >>> x0, history = start.draw(plan)
    >>> x0.shape, history is None, bool(((0 <= x0) & (x0 <= 1)).all())
    ((1, 3, 1), True, True)
    """

    lo: np.ndarray
    hi: np.ndarray
    clamp: tuple[tuple[int, float, float], ...]
    history_states: tuple[int, ...]
    horizon: int

    def _generator(self, seed, *key: int) -> np.random.Generator:
        sequence = np.random.SeedSequence(seed, spawn_key=(INITIAL_KEY, *key))
        return np.random.default_rng(sequence)

    def draw(self, plan) -> tuple[np.ndarray, np.ndarray | None]:
        """``(x0, history)`` for ``plan``: ``x0`` ``(n_states, n_nodes, n_batch)``; the history
        in the ring-buffer layout ``(horizon, n_history, n_nodes, n_batch)`` of the array
        backends (the row of step ``-k`` at ``horizon - k``), or None without delays."""
        n_states, n_nodes, batch = plan.x0.shape
        shape = (self.horizon, n_states, n_nodes)
        u = np.empty((*shape, batch))
        members = getattr(plan, "member_seeds", None)
        if members is None:
            u[...] = self._generator(plan.seed).random((*shape, batch))
        elif not plan.common_noise:
            for b, m in enumerate(members):
                u[..., b] = self._generator(plan.seed, 0, int(m)).random(shape)
        else:
            replicates = plan.replicates
            if replicates is None:
                replicates = np.zeros(batch, dtype=np.int64)
            for r in dict.fromkeys(np.asarray(replicates).tolist()):
                gen = self._generator(plan.seed) if r == 0 else self._generator(plan.seed, 1, r)
                u[..., np.asarray(replicates) == r] = gen.random(shape)[..., None]
        lo, hi = self.lo[None, :, None, None], self.hi[None, :, None, None]
        values = lo + (hi - lo) * u  # (horizon, n_states, n_nodes, batch); row k: time -k dt
        for i, a, b in self.clamp:
            values[:, i] = np.minimum(np.maximum(values[:, i], a), b)
        x0 = values[0].copy()
        if self.horizon <= 1 or not self.history_states:
            return x0, None
        rows = (-np.arange(self.horizon)) % self.horizon  # ring position of step -k
        history = np.empty((self.horizon, len(self.history_states), n_nodes, batch))
        history[rows] = values[:, list(self.history_states)]
        return x0, history


class MemberStreams:
    """The normal draws of a batch of members; ``standard_normal`` fills the last axis.

    Independent (the default): one generator per member, seeded by ``(seed, member)``.
    ``common``: every member gets the draws of one generator seeded by ``seed``, the stream a
    single run with that seed draws (common random numbers); with ``substeps`` k, each step's
    draw is the normalised sum of k draws of a grid k times finer, so that members whose step is
    k times the finest step follow the same Brownian path as those at the finest step.

    Examples
    --------
    >>> a = MemberStreams(3, [0, 1]).standard_normal((2, 2))
    >>> b = MemberStreams(3, [1]).standard_normal((2, 1))
    >>> bool((a[:, 1] == b[:, 0]).all())
    True
    >>> c = MemberStreams(3, [0, 1], common=True).standard_normal((2, 2))
    >>> bool((c[:, 0] == c[:, 1]).all() and (c[:, 0] == np.random.default_rng(3)
    ...      .standard_normal(2)).all())
    True
    """

    def __init__(
        self, seed: int | None, members, *, common: bool = False, substeps: int = 1,
        replicates=None,
    ):  # fmt: skip
        self.common = common
        self.substeps = int(substeps)
        if common:  # one stream per replicate: 0 is the single run's, r the (seed, r) stream
            replicates = (
                np.zeros(len(members), dtype=np.int64) if replicates is None else replicates
            )
            self.replicates = np.asarray(replicates, dtype=np.int64)
            self.generators = {
                int(r): np.random.default_rng(seed if r == 0 else [int(seed or 0), int(r)])
                for r in dict.fromkeys(self.replicates.tolist())
            }
        else:
            self.generators = [np.random.default_rng([int(seed or 0), int(m)]) for m in members]

    def standard_normal(self, shape: tuple[int, ...]) -> np.ndarray:
        """Normal draws of ``shape``; the last axis is the batch member."""
        out = np.empty(shape)
        if not self.common:
            for b, gen in enumerate(self.generators):
                out[..., b] = gen.standard_normal(shape[:-1])
            return out
        k = self.substeps
        for r, gen in self.generators.items():
            draws = gen.standard_normal((shape[0], k, *shape[1:-1]))
            shared = draws[:, 0] if k == 1 else draws.sum(axis=1) / np.sqrt(k)
            out[..., self.replicates == r] = shared[..., None]
        return out


class ColouredNoise:
    r"""The Virtual Brain's coloured (exponentially correlated) noise, drawn chunk by chunk.

    With correlation time ``ntau`` and step ``dt`` (the same time unit), ``E = exp(-dt/ntau)``;
    ``eta`` starts as a standard normal draw and each step becomes
    ``eta <- E*eta + sqrt(1 - E**2)*z`` (``z`` standard normal), a stationary AR(1) sequence of
    unit variance and correlation ``E**k`` at a lag of ``k`` steps. The increment of a step is
    ``sigma * dt * sqrt(1/ntau) * eta`` (TVB's ``Noise.coloured`` times ``gfun``; the first
    step uses the updated ``eta``). ``eta`` is carried from one call to the next, so a run in
    chunks draws the same numbers as a run in one piece.

    This is not the textbook Ornstein-Uhlenbeck forcing of the same white-noise limit: an OU
    forcing ``xi`` with correlation time ``ntau`` whose integral tends to ``sigma dW`` has
    variance ``sigma**2 / (2 ntau)``; TVB's ``sigma * sqrt(1/ntau) * eta`` has variance
    ``sigma**2 / ntau``, twice that (its long-time limit is white noise of intensity
    ``sqrt(2) sigma``), and ``E`` is the exact one-step decay only on the step grid. As
    ``ntau -> 0`` the increments grow like ``dt/sqrt(ntau)``: ``ntau = 0`` means white noise
    (``sigma * sqrt(dt) * z``), not the limit of coloured noise.

    ``draws`` is a generator or :class:`MemberStreams` (its ``standard_normal`` fills the
    batch member on the last axis); ``shape`` is the shape of ``sigma``.

    Examples
    --------
    >>> sigma = np.ones((1, 1, 1))
    >>> one = ColouredNoise(np.random.default_rng(0), 1.0, 0.1, sigma.shape)
    >>> whole = noise_increments(one, 6, sigma, 0.1)
    >>> two = ColouredNoise(np.random.default_rng(0), 1.0, 0.1, sigma.shape)
    >>> parts = np.concatenate([noise_increments(two, 2, sigma, 0.1),
    ...                         noise_increments(two, 4, sigma, 0.1)])
    >>> bool((whole == parts).all())
    True
    """

    def __init__(self, draws, ntau: float, dt: float, shape: tuple[int, ...]):
        self.draws = draws
        self.ntau, self.dt = float(ntau), float(dt)
        self.decay = float(np.exp(-self.dt / self.ntau))
        self.kick = float(np.sqrt(1.0 - self.decay**2))
        self.scale = self.dt * float(np.sqrt(1.0 / self.ntau))
        self.eta = draws.standard_normal((1, *shape))[0]  # TVB's starting eta

    def increments(self, n_steps: int, sigma: np.ndarray, dt: float) -> np.ndarray:
        """``sigma * dt * sqrt(1/ntau) * eta`` for the next ``n_steps`` steps."""
        if abs(dt - self.dt) > 1e-12 * self.dt:
            raise ValueError(f"coloured noise was set up for dt = {self.dt}, not {dt}")
        from scipy.signal import lfilter

        z = self.draws.standard_normal((n_steps, *sigma.shape))
        # eta[n] = kick*z[n] + decay*eta[n-1], from the eta the last chunk ended with
        eta, _ = lfilter([self.kick], [1.0, -self.decay], z, axis=0, zi=self.decay * self.eta[None])
        if n_steps:
            self.eta = eta[-1].copy()
        eta *= self.scale
        eta *= sigma
        return eta


def noise_increments(
    rng: np.random.Generator | MemberStreams | ColouredNoise,
    n_steps: int,
    sigma: np.ndarray,
    dt: float,
):
    """``sigma * dW`` for ``n_steps`` steps, ``dW ~ N(0, dt)``; shape ``(n_steps, *sigma.shape)``.

    With a :class:`ColouredNoise` (``plan.rng()`` of a plan with ``ntau > 0``) the increments
    are its coloured ones instead, continuing the sequence of the previous call.
    """
    if isinstance(rng, ColouredNoise):
        return rng.increments(n_steps, sigma, dt)
    z = rng.standard_normal((n_steps, *sigma.shape))
    z *= np.sqrt(dt)
    z *= sigma
    return z
