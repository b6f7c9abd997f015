"""The traced run of a :class:`~brainspec.optimize.differentiable.Forward`: its steps in
checkpointed chunks, each observer's samples taken inside the chunk that makes them.

Every step runs one body: the model's step (with the network's inputs), then each observer's
emission (a monitor's states; a BOLD's hemodynamic step, whose state is held at the steady
state of its drive until the first recorded step, where it starts as the numpy pipeline starts
it). The steps are cut into chunks of equal length, a multiple of the block (the least common
multiple of the observers' periods) starting at step 0, so every chunk takes its samples at
the same rows: one chunk function, scanned over the chunks, itself a scan over sub-chunks of
about the square root of its length; both levels are ``jax.checkpoint``-ed, keeping of each
step only its coupling inputs (one number per node and input: the policy
``save_only_these_names``), so that recomputing a step skips the delayed reads of the history
and the sums over the edges, a network step's dearest part. A gradient then stores the carry
(state, delay history, hemodynamics) at each chunk's start and the coupling inputs of every
step, and while it goes back through one chunk, the carry at each of its sub-chunks' starts
and one sub-chunk's steps. The last chunk runs past the end (with
no noise); the samples of the transient, of windows it cuts and past the end are dropped.

Examples
--------
>>> chunking(n_steps=1000, chunk=30, block=20)
(40, 25)
"""

from __future__ import annotations

import numpy as np

__all__ = ["chunking", "divisor_near", "pad_noise", "run_segments"]


#: the name of the coupling inputs, the one thing of a step the checkpoints keep
COUPLING = "brainspec_coupling"


def chunking(n_steps: int, chunk: int, block: int) -> tuple[int, int]:
    """``(chunk length, number of chunks)``: ``chunk`` rounded to a multiple of ``block``
    (at least one block; with a block of 1, to a square, which splits into sub-chunks evenly),
    enough chunks to cover ``n_steps``.

    >>> chunking(n_steps=6000, chunk=77, block=1)
    (81, 75)
    """
    if block == 1:
        chunk = max(1, round(np.sqrt(chunk))) ** 2
    size = max(block, round(chunk / block) * block)
    return size, -(-n_steps // size)


def divisor_near(n: int, target: float) -> int:
    """The divisor of ``n`` nearest ``target``.

    >>> divisor_near(720, 26.8), divisor_near(13, 3.6)
    (24, 1)
    """
    divisors = [d for d in range(1, n + 1) if n % d == 0]
    return min(divisors, key=lambda d: (abs(d - target), d))


def pad_noise(W: np.ndarray, n_steps: int, chunk: int, block: int) -> np.ndarray:
    """The noise increments ``W`` ``(steps, ...)`` with zeros for the steps the last chunk
    runs past the end (what :func:`run_segments` takes)."""
    size, count = chunking(n_steps, chunk, block)
    return np.concatenate([W, np.zeros((count * size - n_steps, *W.shape[1:]))])


def run_segments(forward, theta, W):
    """``name -> (values, times)`` of each observer of ``forward`` for a run with the traced
    values ``theta`` and the noise increments ``W`` (:func:`pad_noise`'s, or None):
    values ``(samples, [variables,] nodes)`` (jax), times in the run's time unit (numpy)."""
    import jax
    import jax.numpy as jnp
    from jax.ad_checkpoint import checkpoint_name

    keep = jax.checkpoint_policies.save_only_these_names(COUPLING)
    plan = forward.plan
    P = forward._params(theta)
    C = jnp.asarray(plan.inputs)
    dt = plan.dt
    step = forward.scope["step"]
    network = forward._network(theta) if plan.network is not None else None
    shape = plan.batch_shape
    obs = list(forward.observers.values())
    cut = forward.truncate
    first = plan.n_transient
    size, count = chunking(plan.n_steps, forward.chunk_steps, forward.block)

    def body(carry, xs):
        X, H, hemo = carry
        n, w = xs
        if cut is not None:
            live = n % cut != 0
            X, H, hemo = jax.tree.map(
                lambda a: jnp.where(live, a, jax.lax.stop_gradient(a)), (X, H, hemo)
            )
        t = n * dt
        inputs = C
        if network is not None:
            inputs, H = network.inputs(X, H, n, t, C)
            inputs = [checkpoint_name(i, COUPLING) for i in inputs]
        X = step(*X, *P, *inputs, t, dt, *w)
        X = tuple(jnp.broadcast_to(jnp.asarray(v, jnp.float64), shape) for v in X)
        new, out = [], []
        for o, h in zip(obs, hemo, strict=True):
            h, e = o.emit(h, X, n <= first)
            new.append(h)
            out.append(e)
        return (X, H, tuple(new)), tuple(out)

    local = [o.select(np.arange(size)) for o in obs]
    sub = divisor_near(size, np.sqrt(size))

    def steps(carry, xs):
        n0, Wc = xs
        return jax.lax.scan(body, carry, (n0 + jnp.arange(sub), Wc))

    if forward.checkpoint:
        steps = jax.checkpoint(steps, policy=keep)

    def chunk(carry, xs):
        n0, Wc = xs
        parts = (n0 + sub * jnp.arange(size // sub), Wc.reshape(size // sub, sub, *Wc.shape[1:]))
        carry, out = jax.lax.scan(steps, carry, parts)
        out = [e.reshape(size, *e.shape[2:]) for e in out]
        return carry, tuple(o.reduce(r, e) for o, (r, _), e in zip(obs, local, out, strict=True))

    if forward.checkpoint:
        chunk = jax.checkpoint(chunk, policy=keep)
    if W is None:
        Wall = jnp.zeros((count, size, 0, *shape))
    else:  # padded past the end by pad_noise
        Wall = W.reshape(count, size, *W.shape[1:])
    X0 = tuple(jnp.asarray(x) for x in plan.x0)
    H0 = jnp.asarray(forward.H0) if network is not None else jnp.zeros((1,))
    carry = (X0, H0, tuple(o.rest(shape) for o in obs))
    _, outs = jax.lax.scan(chunk, carry, (size * jnp.arange(count), Wall))
    result = {}
    for key, o, (_, ends), e in zip(forward.observers, obs, local, outs, strict=True):
        ends = (ends[None, :] + size * np.arange(count)[:, None]).ravel()
        kept = np.flatnonzero(o.recorded(ends, first, plan.n_steps))
        values = e.reshape(-1, *e.shape[2:])[kept]
        result[key] = o.finish(values, o.stamps(ends[kept], dt))
    return result
