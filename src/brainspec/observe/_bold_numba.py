"""The Balloon-Windkessel loop compiled with numba (optional), regions split over threads.

The step and the signal are :func:`brainspec.observe.bold.heun_step` and
:func:`~brainspec.observe.bold.signal`, the functions the numpy loop calls on arrays, compiled
into this loop (``register_jitable``), so the scheme is written once. The loop runs time
outermost and the regions (nodes x members, contiguous in the drive) innermost, so the drive is
read as it lies, without a transposed copy; the regions are split into contiguous shares run on
the backends' thread pool (the kernel releases the GIL). A long run at a small step costs tens of
nanoseconds per step and region (its exp and log) instead of the numpy loop's microseconds per
step.
"""

from __future__ import annotations

import numpy as np

from brainspec.observe.bold import heun_step, signal, step_constants

__all__ = ["integrate"]

_KERNEL = None


def _build():
    import numba
    from numba.extending import register_jitable

    for function in (heun_step, signal):  # the plain functions stay what Python callers get
        register_jitable(function)

    @numba.njit(error_model="numpy", nogil=True)
    def kernel(z, h, take, c, state, z_prev, out, m0, m1):  # pragma: no cover - compiled
        slot = 0
        for i in range(z.shape[0]):
            for m in range(m0, m1):
                s, f, v, q = heun_step(state[0, m], state[1, m], state[2, m], state[3, m],
                                       z_prev[m], z[i, m], h, c[0, m], c[1, m], c[2, m],
                                       c[3, m], c[4, m], c[5, m])  # fmt: skip
                state[0, m], state[1, m], state[2, m], state[3, m] = s, f, v, q
                z_prev[m] = z[i, m]
                if take[i]:
                    out[slot, m] = signal(v, q, c[6, m], c[7, m], c[8, m], c[9, m])
            if take[i]:
                slot += 1

    return kernel


def integrate(z, h: float, take, params: dict, state: np.ndarray, z_prev: np.ndarray):
    """BOLD rows ``(n_rows, *shape)`` for ``z`` ``(n, *shape)`` (``h`` in seconds), starting
    from ``state`` ``(4, *shape)`` (s, f, v, q) and the previous drive ``z_prev``, both updated
    in place."""
    from brainspec.backends.members import run_blocks, worker_threads

    global _KERNEL
    if _KERNEL is None:
        _KERNEL = _build()
    shape = state.shape[1:]
    members = int(np.prod(shape, dtype=np.int64)) if shape else 1
    regions = np.ascontiguousarray(np.broadcast_to(z, (z.shape[0], *shape)))
    regions = regions.reshape(z.shape[0], members)  # (time, region): a view of the drive
    rows = (*step_constants(params), *(params[k] for k in ("V0", "k1", "k2", "k3")))
    c = np.empty((len(rows), members))  # per region: heun_step's constants, then signal's
    for row, value in enumerate(rows):
        c[row] = np.broadcast_to(value, shape).reshape(-1)
    take = np.ascontiguousarray(take)
    out = np.empty((int(take.sum()), members))
    flat_state = state.reshape(4, members)  # views: the kernel updates them in place
    flat_prev = z_prev.reshape(members)
    threads = worker_threads() if members >= 64 else 1
    run_blocks(_KERNEL, members, regions, float(h), take, c, flat_state, flat_prev, out,
               block=1, threads=threads)  # fmt: skip
    return out.reshape(-1, *shape)
