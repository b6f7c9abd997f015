"""The traced run of a :class:`~brainspec.optimize.differentiable.Forward`: its steps in
checkpointed chunks, each observer's samples taken inside the chunk that makes them.

The run is cut, by static step numbers, into the transient (integrated, nothing emitted) and
the recorded steps; the recorded ones into a head (the first recorded step, where each BOLD's
hemodynamics start at the steady state of its drive, up to the first multiple of the block:
the least common multiple of the observers' periods), whole chunks of a multiple of the block
scanned under one ``lax.scan``, and a tail. Chunks that start on a multiple of the block take
their samples at the same rows, so one function serves all of them; every chunk is a
``jax.checkpoint``, so the gradient stores only the carry (state, delay history,
hemodynamics) at each chunk's start and the chunk's samples.

Examples
--------
>>> pieces(0, 10, 4, block=1)
[(0, 8, 4), (8, 10, 0)]
>>> pieces(3, 20, 6, block=3, head=True)
[(3, 6, 0), (6, 18, 6), (18, 20, 0)]
"""

from __future__ import annotations

import numpy as np

__all__ = ["pieces", "run_segments"]


def pieces(start: int, stop: int, chunk: int, block: int, head: bool = False):
    """``(start, stop, chunk length)`` of the pieces that cover ``start .. stop`` (the
    non-empty ones): the head up to the first multiple of ``block`` after ``start`` (at least
    one step with ``head``), whole chunks of ``chunk`` steps rounded to a multiple of
    ``block`` (``chunk length`` its size; 0 for a piece run whole), the rest."""
    size = max(block, round(chunk / block) * block)
    first = min(stop, -(-(start + 1) // block) * block) if head or block > 1 else start
    body = first + (stop - first) // size * size
    out = [(start, first, 0), (first, body, size), (body, stop, 0)]
    return [p for p in out if p[1] > p[0]]


def run_segments(forward, theta, W):
    """``name -> (values, times)`` of each observer of ``forward`` for a run with the traced
    values ``theta`` and the noise increments ``W`` (``(steps, noisy, nodes, 1)`` or None):
    values ``(samples, [variables,] nodes)`` (jax), times in the run's time unit (numpy)."""
    import jax
    import jax.numpy as jnp

    plan = forward.plan
    P = forward._params(theta)
    C = jnp.asarray(plan.inputs)
    dt = plan.dt
    step = forward.scope["step"]
    network = forward._network(theta) if plan.network is not None else None
    shape = plan.batch_shape
    obs = list(forward.observers.values())
    cut = forward.truncate

    def advance(X, H, n, w):
        t = n * dt
        inputs = C
        if network is not None:
            inputs, H = network.inputs(X, H, n, t, C)
        nxt = step(*X, *P, *inputs, t, dt, *w)
        return tuple(jnp.broadcast_to(jnp.asarray(v, jnp.float64), shape) for v in nxt), H

    def emit(X, hemo):
        new, out = [], []
        for o, h in zip(obs, hemo, strict=True):
            h, e = o.emit(h, X)
            new.append(h)
            out.append(e)
        return tuple(new), tuple(out)

    def body(emitting):
        def one(carry, xs):
            X, H, hemo = carry
            n, w = xs
            if cut is not None:
                keep = n % cut != 0
                X, H, hemo = jax.tree.map(
                    lambda a: jnp.where(keep, a, jax.lax.stop_gradient(a)), (X, H, hemo)
                )
            X, H = advance(X, H, n, w)
            if not emitting:
                return (X, H, hemo), None
            hemo, out = emit(X, hemo)
            return (X, H, hemo), out

        return one

    def noise(a, b):
        return () if W is None else W[a:b]

    def steps_of(n0, count, Wp):
        xs_w = jnp.zeros((count, 0)) if W is None else Wp
        return n0 + jnp.arange(count), xs_w

    def piece(count, rows, init):
        """The function of one chunk of ``count`` steps: ``rows`` per observer (None: no
        samples), ``init``: its first step starts the hemodynamics."""

        def run(carry, n0, Wp):
            steps, xs_w = steps_of(n0, count, Wp)
            outs = None
            if init:
                X, H, _ = carry
                X, H = advance(X, H, steps[0], xs_w[0])
                hemo, first = emit(X, tuple(o.start(X) for o in obs))
                carry = (X, H, hemo)
                steps, xs_w = steps[1:], xs_w[1:]
            carry, outs = jax.lax.scan(body(rows is not None), carry, (steps, xs_w))
            if rows is None:
                return carry, None
            if init:
                outs = tuple(jnp.concatenate([f[None], o]) for f, o in zip(first, outs))
            return carry, tuple(o.reduce(r, e) for o, r, e in zip(obs, rows, outs, strict=True))

        return jax.checkpoint(run) if forward.checkpoint else run

    values = [[] for _ in obs]
    times = [[] for _ in obs]

    def span(carry, start, stop, emitting, init=False):
        block = forward.block if emitting else 1
        for a, b, size in pieces(start, stop, forward.chunk_steps, block, init):
            if size == 0:
                selected = [o.select(np.arange(a, b)) for o in obs] if emitting else None
                rows = None if selected is None else [s[0] for s in selected]
                fn = piece(b - a, rows, init and a == start)
                carry, outs = fn(carry, a, None if W is None else jnp.asarray(noise(a, b)))
                if emitting:
                    for i, (o, s, e) in enumerate(zip(obs, selected, outs, strict=True)):
                        values[i].append(e)
                        times[i].append(o.stamps(s[1], dt))
                continue
            stop_body, count = b, (b - a) // size
            first = [o.select(np.arange(a, a + size)) for o in obs] if emitting else None
            rows = None if first is None else [s[0] for s in first]
            fn = piece(size, rows, False)
            starts = a + size * jnp.arange(count)
            Wb = None
            if W is not None:
                Wb = jnp.asarray(W[a:stop_body]).reshape(count, size, *W.shape[1:])

            def chunk(c, xs, fn=fn):
                n0, Wp = xs
                return fn(c, n0, Wp)

            carry, outs = jax.lax.scan(chunk, carry, (starts, Wb if Wb is not None
                                                      else jnp.zeros((count, 0))))  # fmt: skip
            if emitting:
                for i, (o, e) in enumerate(zip(obs, outs, strict=True)):
                    values[i].append(e.reshape(-1, *e.shape[2:]))
                    ends = [o.select(np.arange(s, s + size))[1] for s in range(a, stop_body, size)]
                    times[i].append(o.stamps(np.concatenate(ends), dt))
        return carry

    X0 = tuple(jnp.asarray(x) for x in plan.x0)
    H0 = jnp.asarray(forward.H0) if network is not None else jnp.zeros((1,))
    carry = (X0, H0, tuple(() for _ in obs))
    carry = span(carry, 0, plan.n_transient, False)
    span(carry, plan.n_transient, plan.n_steps, bool(obs), init=True)
    out = {}
    for o, v, t in zip(obs, values, times, strict=True):
        v = jnp.concatenate(v) if v else jnp.zeros((0,))
        t = np.concatenate(t) if t else np.zeros(0)
        out[o.name] = o.finish(v, t)
    return out
