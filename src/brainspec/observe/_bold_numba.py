"""The Balloon-Windkessel loop compiled with numba (optional): each region on its own numbers.

The step and the signal are :func:`brainspec.observe.bold.heun_step` and
:func:`~brainspec.observe.bold.signal`, the functions the numpy loop calls on arrays, compiled
into this loop (``register_jitable``), so the scheme is written once. A long run
at a small step costs nanoseconds per step and region instead of the numpy loop's microseconds
per step.
"""

from __future__ import annotations

import numpy as np

from brainspec.observe.bold import heun_step, signal

__all__ = ["integrate"]

_KERNEL = None


def _build():
    import numba
    from numba.extending import register_jitable

    for function in (heun_step, signal):  # the plain functions stay what Python callers get
        register_jitable(function)

    @numba.njit(error_model="numpy")
    def kernel(z, h, take, n_rows, p, state, z_prev):  # pragma: no cover - compiled
        members, n = z.shape
        out = np.empty((members, n_rows))
        for m in range(members):
            inv_ts, inv_tf, inv_to = 1.0 / p[0, m], 1.0 / p[1, m], 1.0 / p[2, m]
            inv_a, inv_e0, log_e = 1.0 / p[3, m], 1.0 / p[4, m], np.log(1.0 - p[4, m])
            v0, k1, k2, k3 = p[5, m], p[6, m], p[7, m], p[8, m]
            s, f, v, q = state[0, m], state[1, m], state[2, m], state[3, m]
            zp = z_prev[m]
            slot = 0
            for i in range(n):
                zn = z[m, i]
                s, f, v, q = heun_step(s, f, v, q, zp, zn, h, inv_ts, inv_tf, inv_to, inv_a,
                                       inv_e0, log_e)  # fmt: skip
                if take[i]:
                    out[m, slot] = signal(v, q, v0, k1, k2, k3)
                    slot += 1
                zp = zn
            state[0, m], state[1, m], state[2, m], state[3, m] = s, f, v, q
            z_prev[m] = zp
        return out

    return kernel


def integrate(z, h: float, take, params: dict, state: np.ndarray, z_prev: np.ndarray):
    """BOLD rows ``(n_rows, *shape)`` for ``z`` ``(n, *shape)`` (``h`` in seconds), starting
    from ``state`` ``(4, *shape)`` (s, f, v, q) and the previous drive ``z_prev``, both updated
    in place."""
    global _KERNEL
    if _KERNEL is None:
        _KERNEL = _build()
    shape = state.shape[1:]
    members = int(np.prod(shape, dtype=np.int64)) if shape else 1
    zz = np.broadcast_to(z, (z.shape[0], *shape)).reshape(z.shape[0], -1)
    zz = np.ascontiguousarray(zz.T)  # (member, time): each region's series is contiguous
    names = ("tau_s", "tau_f", "tau_o", "alpha", "E0", "V0", "k1", "k2", "k3")
    p = np.empty((len(names), members))
    for row, name in enumerate(names):
        p[row] = np.broadcast_to(params[name], shape).reshape(-1)
    flat_state = state.reshape(4, members)  # views: the kernel updates them in place
    flat_prev = z_prev.reshape(members)
    out = _KERNEL(zz, float(h), np.ascontiguousarray(take), int(take.sum()), p, flat_state,
                  flat_prev)  # fmt: skip
    return np.ascontiguousarray(out.T).reshape(-1, *shape)
