"""A sparse connectome: 5,000 nodes, 1% of the links present (250,000 edges, with tract lengths),
a delayed Generic2dOscillator network with linear coupling, 100 Heun steps at dt 0.1 ms.

Baseline, in this run: the same connectome written as dense matrices (``Network.weights`` and
``lengths``, ``n x n`` nested lists), against the edge list that ``from_matrices`` keeps for a
``scipy.sparse`` input (``Network.edges``). Each runs in a fresh process; memory is the peak
resident set (``ru_maxrss``) beyond the process after ``import brainspec`` and the connectome's
own arrays (the input, dense numpy or scipy CSR). Target (issue 18): the sparse network runs
within 1 GB beyond its connectome, in time and memory proportional to its edges. Also printed:
where each one's time goes (building the network, the experiment, the run with its hash of the
specification) and, for the sparse form, the engine's delay history per the backend.

``python benchmarks/bench_sparse.py [nodes] [backend]`` (default 5000, auto).
"""

from __future__ import annotations

import json
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numpy as np
import scipy.sparse as sp
import brainspec
from brainspec import Dynamics, SimulationExperiment
from brainspec.network import from_matrices
from brainspec.schema import Coupling

form, n, backend = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def rss():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024

rng = np.random.default_rng(0)
m = n * n // 100
pairs = np.unique(rng.integers(0, n, (m, 2)), axis=0)
w = sp.csr_array((rng.random(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
lengths = w.copy()
lengths.data = rng.uniform(1.0, 60.0, w.nnz)
if form == "dense":
    w, lengths = w.toarray(), lengths.toarray()
start_rss, times = rss(), {}
t0 = time.perf_counter()
net = from_matrices(w, lengths)
times["network"] = time.perf_counter() - t0
t0 = time.perf_counter()
exp = SimulationExperiment(
    dynamics=Dynamics.from_db("Generic2dOscillator"),
    network=net,
    coupling=Coupling.from_db("Linear", parameters={"a": 0.0042}),
)
exp.integration.step_size, exp.integration.duration = 0.1, 10.0
times["experiment"] = time.perf_counter() - t0
t0 = time.perf_counter()
result = exp.run(backend=backend)
times["run"] = time.perf_counter() - t0
data = result.integration.data
from brainspec.engine.run import make_plan
plan = make_plan(exp)
history = plan.network.horizon * n * 8
print(json.dumps({"times": times, "beyond": rss() - start_rss, "edges": int(w.nnz if form != "dense" else np.count_nonzero(w)),
                  "backend": data.attrs["backend"], "rows": data.sizes["time"], "history": history,
                  "connectome": start_rss, "checksum": float(np.abs(data.values).sum())}))
"""


def measure(form: str, nodes: int, backend: str) -> dict:
    """One fresh process: ``form`` is ``dense`` or ``sparse``."""
    out = subprocess.run(
        [sys.executable, "-c", CHILD, form, str(nodes), backend],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    nodes = int(sys.argv[1]) if len(sys.argv) > 1 else 5000
    backend = sys.argv[2] if len(sys.argv) > 2 else "auto"
    sparse = measure("sparse", nodes, backend)
    dense = measure("dense", nodes, backend)
    assert sparse["checksum"] == dense["checksum"], "the two forms must give the same trace"
    print(
        f"{nodes} nodes, {sparse['edges']} edges, {sparse['rows']} steps on {sparse['backend']}; "
        "the same trace from both forms"
    )
    for name, r in (("dense ", dense), ("sparse", sparse)):
        parts = ", ".join(f"{k} {v:.2f} s" for k, v in r["times"].items())
        total = sum(r["times"].values())
        print(
            f"  {name}: {total:6.2f} s ({parts}); {r['beyond'] / 2**20:7.0f} MB beyond the "
            f"process with its connectome ({r['connectome'] / 2**20:.0f} MB)"
        )
    time_ratio = sum(sparse["times"].values()) / sum(dense["times"].values())
    memory_ratio = sparse["beyond"] / dense["beyond"]
    within = sparse["beyond"] <= 2**30
    print(f"  sparse / dense: time {time_ratio:.3f}, memory {memory_ratio:.3f}")
    print(
        f"  sparse beyond its connectome: {sparse['beyond'] / 2**20:.0f} MB "
        f"(target <= 1024 MB: {'ok' if within else 'MISSED'}); of it the backends' delay "
        f"history of every node over the longest delay: {sparse['history'] / 2**20:.1f} MB"
    )


if __name__ == "__main__":
    main()
