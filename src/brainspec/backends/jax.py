"""The jax backend: the generated step scanned with ``jax.lax.scan``, jit-compiled, on CPU or GPU.

The kernel source of :mod:`brainspec.lower.kernel` is executed in a ``jax.numpy`` namespace,
together with a small wrapper (:data:`SCAN_WRAPPER`, shown by :func:`render_source`) that scans the
step over one chunk of time. The generated step is elementwise, so arrays of shape
``(n_nodes, n_batch)`` vectorise nodes and batch members directly (no ``vmap``).

Semantics are the numpy backend's: the same chunks
(:func:`~brainspec.lower.plan.time_chunks`), the same host-drawn noise increments in the
same order (so a seed gives the same numbers), the same recorded rows (the state after each step
past the transient). Deterministic runs agree with numpy to rounding.

Double precision is switched on only around brainspec's own tracing and execution, with the
thread-local ``jax.enable_x64(True)`` context; the user's ``jax_enable_x64`` setting is never
changed. One jitted function is kept per kernel (:attr:`KernelSpec.key`); jit itself caches the
compilations per array shape.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> d = Dynamics(state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
>>> x = float(exp.run("jax").integration.data[-1, 0])
>>> abs(x - (1 - 0.1 + 0.1**2 / 2) ** 10) < 1e-15  # Heun's growth factor per step
True
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from brainspec.backends.array_network import ArrayOps, NetworkStep, initial_history
from brainspec.lower.draws import noise_increments
from brainspec.lower.kernel import KernelSpec, kernel_source
from brainspec.lower.plan import Recorder, RunPlan, time_chunks

__all__ = [
    "NAME", "SCAN_WRAPPER", "compile_kernel", "device_memory", "namespace", "render_source",
    "simulate", "x64",
]  # fmt: skip

NAME = "jax"

#: the wrapper executed after the generated source: one chunk of steps as a ``lax.scan``
SCAN_WRAPPER = '''\
# brainspec jax wrapper: scan `step` over one chunk of time (jit-compiled once per kernel)
def scan_chunk(X, P, C, W, n0, dt, record=True):
    """X (n_states, nodes, batch), P parameters, C inputs, W noise (steps, n_noisy, nodes, batch),
    n0 the chunk's first step -> (X after the chunk, states after each step or None)."""
    shape = X.shape[1:]

    def body(carry, xs):
        n, w = xs
        nxt = step(*carry, *P, *C, n * dt, dt, *w)
        nxt = tuple(broadcast_to(asarray(v, X.dtype), shape) for v in nxt)
        return nxt, (stack(nxt) if record else None)

    steps = n0 + arange(W.shape[0])
    carry, records = lax.scan(body, tuple(X), (steps, W))
    return stack(carry), records
'''


def namespace() -> dict:
    """The functions the generated source calls, for jax arrays (plus what the wrapper uses)."""
    import jax
    import jax.numpy as jnp
    import jax.scipy.special

    return {
        "exp": jnp.exp, "log": jnp.log, "sqrt": jnp.sqrt, "sin": jnp.sin, "cos": jnp.cos,
        "tan": jnp.tan, "tanh": jnp.tanh, "sinh": jnp.sinh, "cosh": jnp.cosh,
        "arcsin": jnp.arcsin, "arccos": jnp.arccos, "arctan": jnp.arctan,
        "arctan2": jnp.arctan2, "abs_": jnp.abs, "sign": jnp.sign, "heaviside": jnp.heaviside,
        "floor": jnp.floor, "ceil": jnp.ceil, "minimum": jnp.minimum, "maximum": jnp.maximum,
        "where": jnp.where, "logical_and": jnp.logical_and, "logical_or": jnp.logical_or,
        "logical_not": jnp.logical_not, "mod": jnp.mod, "pi": np.pi, "nan": np.nan,
        "erf": jax.scipy.special.erf, "erfc": jax.scipy.special.erfc,
        # used by SCAN_WRAPPER only
        "lax": jax.lax, "stack": jnp.stack, "arange": jnp.arange, "asarray": jnp.asarray,
        "broadcast_to": jnp.broadcast_to,
    }  # fmt: skip


def device_memory() -> int | None:
    """Half the bytes jax may allocate on its default device (a GPU's memory, as jax reports
    it), or ``None`` where it reports none (the CPU: the host's memory is the limit there).

    >>> device_memory() is None or device_memory() > 0
    True
    """
    import jax

    stats = jax.devices()[0].memory_stats() or {}
    limit = stats.get("bytes_limit")
    return int(limit) // 2 if limit else None


def x64():
    """A context in which jax computes in float64, leaving the user's global setting alone.

    ``jax.enable_x64(True)`` (a thread-local config context) where jax has it, else the older
    ``jax.experimental.enable_x64()``.
    """
    import jax

    if hasattr(jax, "enable_x64"):
        return jax.enable_x64(True)
    from jax.experimental import enable_x64

    return enable_x64()


def render_source(kernel: KernelSpec) -> str:
    """The text this backend runs for ``kernel``: the generated source, then the scan wrapper.

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> from brainspec.lower.program import lower
    >>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
    >>> text = render_source(KernelSpec(lower(d), "Euler"))
    >>> "def step(u_x, t, dt):" in text, "lax.scan(body" in text
    (True, True)
    """
    return kernel_source(kernel) + "\n\n" + SCAN_WRAPPER


_SCOPES: dict[str, dict] = {}
_JITTED: dict[str, Callable] = {}


def compile_kernel(kernel: KernelSpec) -> dict:
    """The generated functions (and ``scan_chunk``) of a kernel in the jax namespace (cached)."""
    if kernel.key not in _SCOPES:
        scope = namespace()
        code = compile(render_source(kernel), f"<brainspec jax kernel {kernel.key}>", "exec")
        exec(code, scope)  # our own generated code
        _SCOPES[kernel.key] = scope
    return _SCOPES[kernel.key]


def scan_function(kernel: KernelSpec) -> Callable:
    """The jitted ``scan_chunk`` of ``kernel`` (one per kernel key; ``record`` is static)."""
    if kernel.key not in _JITTED:
        import jax

        _JITTED[kernel.key] = jax.jit(
            compile_kernel(kernel)["scan_chunk"], static_argnames="record"
        )
    return _JITTED[kernel.key]


def _set_history(H, pos, values):
    import jax.numpy as jnp

    return H.at[pos].set(jnp.stack(values))


def _network_scan(kernel: KernelSpec) -> Callable:
    """``scan_network``: like ``scan_chunk`` with the network inputs of
    :mod:`~brainspec.backends.array_network` computed once per step, the history ring buffer
    ``H`` (horizon, n_history, nodes, batch) carried through the scan."""
    import jax
    import jax.numpy as jnp

    scope = compile_kernel(kernel)

    def scan_network(X, P, C, W, H, n0, dt, net, record=True):
        n_nodes = X.shape[1]

        def sum_into_targets(value):
            weighted = net["weights"][:, None] * value
            return jax.ops.segment_sum(weighted, net["targets"], num_segments=n_nodes)

        network = NetworkStep.of(
            ArrayOps(jnp.broadcast_to, _set_history, sum_into_targets),
            kernel,
            scope,
            targets=net["targets"],
            sources=net["sources"],
            delays=net["delays"],
            coupling_params=net["coupling_params"],
            stimulus_params=net["stimulus_params"],
            stimulus_weights=net["stimulus_weights"],
            n_nodes=n_nodes,
            horizon=H.shape[0],
            fractions=net.get("fractions"),
        )

        def body(carry, xs):
            state, hist = carry
            n, w = xs
            t = n * dt
            inputs, hist = network.inputs(state, hist, n, t, C)
            nxt = scope["step"](*state, *P, *inputs, t, dt, *w)
            nxt = tuple(jnp.broadcast_to(jnp.asarray(v, X.dtype), X.shape[1:]) for v in nxt)
            return (nxt, hist), (jnp.stack(nxt) if record else None)

        steps = n0 + jnp.arange(W.shape[0])
        (carry, hist), records = jax.lax.scan(body, (tuple(X), H), (steps, W))
        return jnp.stack(carry), hist, records

    return jax.jit(scan_network, static_argnames="record")


def _network_arrays(plan: RunPlan) -> dict:
    import jax.numpy as jnp

    net = plan.network
    return {
        "targets": jnp.asarray(net.targets),
        "sources": jnp.asarray(net.sources),
        "weights": jnp.asarray(net.weights, dtype=jnp.float64),
        "delays": jnp.asarray(net.delays),
        **({} if net.fractions is None else {"fractions": jnp.asarray(net.fractions)}),
        "coupling_params": jnp.asarray(net.coupling_params, dtype=jnp.float64),
        "stimulus_params": [jnp.asarray(p, dtype=jnp.float64) for p in net.stimulus_params],
        "stimulus_weights": jnp.asarray(net.stimulus_weights, dtype=jnp.float64),
    }


def simulate(plan: RunPlan) -> np.ndarray:
    """Integrate ``plan``; return the trace ``(n_records, n_states, n_nodes, n_batch)``."""
    if plan.network is not None:
        return _simulate_network(plan)
    scan = scan_function(plan.kernel)

    def chunk(X, P, C, W, start, dt, record):
        return scan(X, P, C, W, start, dt, record=record)

    return _run_chunks(plan, chunk, lambda jnp: jnp.asarray(plan.x0, dtype=jnp.float64))


def _simulate_network(plan: RunPlan) -> np.ndarray:
    """Integrate a coupled network (or stimulated nodes), chunk by chunk."""
    key = f"network-{plan.kernel.key}"
    if key not in _JITTED:
        _JITTED[key] = _network_scan(plan.kernel)
    scan = _JITTED[key]
    H0 = initial_history(plan)
    net = {}

    def start_state(jnp):
        net.update(_network_arrays(plan))
        return jnp.asarray(plan.x0, dtype=jnp.float64), jnp.asarray(H0, dtype=jnp.float64)

    def chunk(state, P, C, W, start, dt, record):
        X, H = state
        X, H, records = scan(X, P, C, W, H, start, dt, net, record=record)
        return (X, H), records

    return _run_chunks(plan, chunk, start_state)


def _run_chunks(plan: RunPlan, chunk: Callable, start_state: Callable) -> np.ndarray | None:
    """The chunk loop both paths share: host noise per chunk, recorded rows to the Recorder.

    ``chunk(state, P, C, W, start, dt, record) -> (state, records)`` runs one chunk on device.
    """
    import jax.numpy as jnp

    recorder = Recorder(plan)
    rng = plan.rng() if plan.sigma is not None else None
    n_noisy = 0 if plan.sigma is None else plan.sigma.shape[0]
    with x64():
        state = start_state(jnp)
        P = jnp.asarray(plan.params, dtype=jnp.float64)
        C = jnp.asarray(plan.inputs, dtype=jnp.float64)
        dt = jnp.float64(plan.dt)
        for start, count in time_chunks(plan):
            if rng is not None:
                W = noise_increments(rng, count, plan.sigma, plan.dt)
            else:
                W = np.empty((count, n_noisy, *plan.batch_shape))
            skip, out = recorder.rows(start, count)
            record = skip < count
            state, records = chunk(state, P, C, jnp.asarray(W), start, dt, record)
            if record:
                out[...] = np.asarray(records[skip:])
                recorder.done(start, skip, out)
    return recorder.trace
