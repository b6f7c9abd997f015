"""A 76-region delayed network (TVB's connectivity_76, Generic2dOscillator, linear coupling),
1 s of model time at dt 0.1 ms, against a vectorised numpy ring-buffer implementation of the same
arithmetic in this process. Target (issue 7): at most half its time, warm. Also printed: TVB's
published time for the same job (about 9 s on a laptop) and how the cost grows with the number of
nodes (68 -> 1000 on a generated small-world graph).
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np
from _timing import best_of, report

os.environ["BRAINSPEC_CACHE_DIR"] = tempfile.mkdtemp(prefix="brainspec-bench-")

from brainspec import Dynamics, SimulationExperiment
from brainspec.engine.run import make_plan
from brainspec.network import small_world
from brainspec.schema import Coupling, Network

DT, DURATION = 0.1, 1000.0
TVB_PUBLISHED_S = 9.0


def experiment(network):
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("Generic2dOscillator"),
        network=network,
        coupling=Coupling.from_db("Linear", parameters={"a": 0.0042}),
    )
    exp.integration.step_size = DT
    exp.integration.duration = DURATION
    for sv in exp.dynamics.state_variables.values():
        sv.initial_value = 0.1
    return exp


def numpy_ring_buffer(exp):
    """Hand-written: the same model, Heun, coupling from a ring buffer held over the stages."""
    plan = make_plan(exp)
    net = plan.network
    p = {n: plan.params[i, :, 0] for i, n in enumerate(plan.kernel.program.parameters)}
    a = exp.coupling.parameters["a"].value
    b = exp.coupling.parameters["b"].value
    n_nodes, horizon = net.n_nodes, net.horizon
    W = np.zeros((n_nodes, net.targets.size))
    W[net.targets, np.arange(net.targets.size)] = net.weights
    delays = net.delays[:, 0]

    def f(V, Wv, c):
        dV = (
            p["d"]
            * p["tau"]
            * (
                p["alpha"] * Wv
                - p["f"] * V**3
                + p["e"] * V**2
                + p["g"] * V
                + p["gamma"] * p["I"]
                + p["gamma"] * c
            )
        )
        dW = p["d"] * (p["a"] + p["b"] * V + p["c"] * V**2 - p["beta"] * Wv) / p["tau"]
        return dV, dW  # fmt: skip

    V, Wv = plan.x0[0, :, 0].copy(), plan.x0[1, :, 0].copy()
    H = np.tile(V, (horizon, 1))
    out = np.empty((plan.n_steps, 2, n_nodes))
    for n in range(plan.n_steps):
        H[n % horizon] = V
        xj = H[(n - delays) % horizon, net.sources]
        c = a * (W @ xj) + b
        k0 = f(V, Wv, c)
        k1 = f(V + DT * k0[0], Wv + DT * k0[1], c)
        V = V + DT * (0.5 * k0[0] + 0.5 * k1[0])
        Wv = Wv + DT * (0.5 * k0[1] + 0.5 * k1[1])
        out[n, 0], out[n, 1] = V, Wv
    return out


if __name__ == "__main__":
    exp = experiment(Network.from_db("connectivity_76"))
    baseline = best_of(lambda: numpy_ring_buffer(exp), repeat=1)
    reference = numpy_ring_buffer(exp)
    for backend in ("llvm", "numba", "jax", "numpy"):
        start = time.perf_counter()
        data = exp.run(backend).integration.data
        first = time.perf_counter() - start
        np.testing.assert_allclose(data.values, reference, rtol=1e-9, atol=1e-9)
        warm = best_of(lambda b=backend: exp.run(b), repeat=2)
        print(f"{backend}: first run {first:.2f} s")
        report(
            f"76 regions, 1 s at 0.1 ms, {backend} warm vs numpy ring buffer",
            warm,
            baseline,
            0.5 if backend != "numpy" else None,
        )
    for backend in ("llvm", "numba"):
        warm = best_of(lambda b=backend: exp.run(b), repeat=2)
        print(
            f"TVB's published time for this job: about {TVB_PUBLISHED_S:.0f} s; brainspec "
            f"{backend} {warm:.2f} s ({TVB_PUBLISHED_S / warm:.0f}x faster)"
        )
    for n in (68, 250, 500, 1000):
        net = small_world(n, 5, 0.1, seed=1)
        big = experiment(net)
        edges = int(np.count_nonzero(np.asarray(net.weights)))
        for backend in ("llvm", "numba"):
            big.run(backend)
            t = best_of(lambda big=big, b=backend: big.run(b), repeat=1)
            print(
                f"small world n={n:5d} ({edges} edges): {backend} {t:.2f} s "
                f"({t / (edges + n) * 1e6:.2f} us per (edge + node) per s of model time)"
            )
