"""Sparse connectomes: ``scipy.sparse`` input and the edge list form (``Network.edges``).

A sparse network must run bit for bit like the dense one it stands for (same edges in the same
order, so the same sums), round-trip through YAML as an edge list, and reach the engine's
arrays without anything of size ``n x n``.
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
import scipy.sparse as sp

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.registry import available
from brainspec.engine.run import make_plan, sweepable_parameters
from brainspec.network import (
    delays_in_steps,
    edges,
    from_bids,
    from_csv,
    from_matrices,
    from_npz,
    from_tvb_zip,
)
from brainspec.schema import Coupling, EdgeList, Network

N = 24


def connectome(n: int = N, density: float = 0.15, seed: int = 3):
    """A random directed connectome: CSR weights with an explicit zero and no self-loops, and
    lengths (mm) at the same entries."""
    rng = np.random.default_rng(seed)
    w = sp.random_array((n, n), density=density, rng=rng, format="coo")
    loop = w.row == w.col
    w = sp.csr_array((w.data[~loop], (w.row[~loop], w.col[~loop])), shape=(n, n))
    lengths = w.copy()
    lengths.data = rng.uniform(1.0, 40.0, lengths.nnz)
    w.data[0] = 0.0  # a stored zero: no edge, as in the dense matrix
    return w, lengths


def experiment(network: Network, duration: float = 20.0) -> SimulationExperiment:
    """Two-state oscillators with a delayed, nonlinear difference coupling."""
    d = Dynamics(
        state_variables={
            "x": {"equation": "y", "initial_value": 0.3, "coupling_variable": True},
            "y": {"equation": "-x - 0.2*y + c", "initial_value": 0.0},
        },
        coupling_inputs={"c": {}},
    )
    exp = SimulationExperiment(
        dynamics=d,
        network=network,
        coupling=Coupling(
            pre_expression="x_j - x_i",
            post_expression="a*tanh(gx)",
            parameters={"a": {"value": 0.5}},
        ),
    )
    exp.integration.step_size = 0.1
    exp.integration.duration = duration
    return exp


def trace(network: Network, backend: str) -> np.ndarray:
    return experiment(network).run(backend=backend).integration.data.values


def edge_form(w, lengths, order) -> Network:
    """The same connectome written by hand as an edge list, edges in the given order."""
    coo = w.tocoo()
    keep = coo.data != 0
    rows, cols = coo.row[keep][order], coo.col[keep][order]
    return Network(
        number_of_nodes=w.shape[0],
        edges=EdgeList(
            sources=cols.tolist(),
            targets=rows.tolist(),
            weights=coo.data[keep][order].tolist(),
            lengths=np.asarray(lengths[rows, cols]).ravel().tolist(),
        ),
    )


@pytest.mark.parametrize("backend", [b for b in ("numpy", "numba") if b in available()])
def test_sparse_network_runs_bit_for_bit_like_the_dense_one(backend):
    w, lengths = connectome()
    dense = from_matrices(w.toarray(), lengths.toarray())
    sparse = from_matrices(w, lengths)
    shuffled = edge_form(w, lengths, np.random.default_rng(0).permutation(w.nnz - 1))
    assert dense.edges is None and sparse.weights is None and sparse.edges is not None
    reference = trace(dense, backend)
    assert np.ptp(reference[:, 0]) > 0.1 and np.ptp(reference[-1, 0]) > 1e-3  # x moves, unevenly
    delays = make_plan(experiment(sparse)).network.delays
    assert delays.max() >= 10 and len(np.unique(delays)) > 5  # the delays matter
    for network in (sparse, shuffled):
        assert np.array_equal(trace(network, backend), reference)


def test_edges_of_the_edge_form_equal_those_of_the_dense_form():
    w, lengths = connectome()
    dense = edges(from_matrices(w.toarray(), lengths.toarray()))
    for network in (from_matrices(w, lengths), edge_form(w, lengths, np.arange(w.nnz - 1)[::-1])):
        for ours, theirs in zip(edges(network), dense, strict=True):
            assert ours.dtype == theirs.dtype and np.array_equal(ours, theirs)
    net = from_matrices(w, lengths)
    np.testing.assert_array_equal(net.weight_matrix(), w.toarray())
    np.testing.assert_array_equal(net.length_matrix() != 0, w.toarray() != 0)
    assert net.has_weights and net.has_lengths and not from_matrices(w).has_lengths


@pytest.mark.parametrize("kind", ["csr", "csc", "coo", "lil", "dok"])
def test_from_matrices_keeps_every_scipy_format_sparse(kind):
    w, lengths = connectome(n=7, density=0.4)
    given = w.asformat(kind)
    net = from_matrices(given, lengths.asformat(kind), labels=list("abcdefg"), zero_diagonal=True)
    assert net.weights is None and net.lengths is None and net.labels[0] == "a"
    dense = from_matrices(w.toarray(), lengths.toarray())
    for ours, theirs in zip(edges(net), edges(dense), strict=True):
        assert np.array_equal(ours, theirs)


def test_duplicates_of_a_coo_matrix_are_summed_and_the_diagonal_dropped():
    w = sp.coo_array(([1.0, 2.0, 5.0, 3.0], ([0, 0, 1, 2], [1, 1, 1, 0])), shape=(3, 3))
    net = from_matrices(w, zero_diagonal=True)
    assert net.edges.to_data() == {"sources": [1, 0], "targets": [0, 2], "weights": [3.0, 3.0]}
    # dense lengths with sparse weights: read at the edges only
    lengths = np.arange(9.0).reshape(3, 3)
    assert from_matrices(w, lengths).edges.lengths == [1.0, 4.0, 6.0]  # [0][1], [1][1], [2][0]


def test_dense_input_becomes_an_edge_list_on_request():
    w, lengths = connectome(n=6, density=0.5)
    net = from_matrices(w.toarray(), lengths.toarray(), sparse=True)
    assert net.edges.to_data() == from_matrices(w, lengths).edges.to_data()
    assert from_matrices(w, sparse=False).weights == w.toarray().tolist()


def test_yaml_keeps_the_edge_list_and_round_trips():
    w, lengths = connectome(n=8, density=0.3)
    exp = experiment(from_matrices(w, lengths))
    text = exp.render("yaml")
    assert "  edges:\n    sources: [" in text and "weights: [[" not in text
    back = SimulationExperiment.from_yaml(text)
    assert back.network.edges == exp.network.edges and back.network.weights is None
    assert back.render("yaml") == text
    assert np.array_equal(
        back.run(backend="numpy").integration.data.values, trace(exp.network, "numpy")
    )
    hand = Network.model_validate(
        {"number_of_nodes": 3, "edges": {"sources": [2], "targets": [0], "weights": [0.5]}}
    )
    assert hand.weight_matrix()[0].tolist() == [0.0, 0.0, 0.5]


def test_consumers_read_either_form():
    w, lengths = connectome(n=6, density=0.5)
    sparse, dense = from_matrices(w, lengths), from_matrices(w.toarray(), lengths.toarray())
    ours, theirs = sparse.to_tvb(), dense.to_tvb()
    edge = w.toarray() != 0  # the edge list keeps no length where the weight is 0
    assert np.array_equal(ours.weights, theirs.weights)
    assert np.array_equal(ours.tract_lengths, theirs.tract_lengths * edge)
    assert np.array_equal(delays_in_steps(sparse, 0.1), delays_in_steps(dense, 0.1) * edge)
    report = experiment(sparse).render("markdown")
    assert f"| edges | {w.nnz - 1} (an edge list) |" in report
    assert "network.conduction_speed" in sweepable_parameters(experiment(sparse))


def test_loaders_read_sparse_input(tmp_path):
    w, lengths = connectome(n=9, density=0.3)
    sp.save_npz(tmp_path / "w.npz", w)
    sp.save_npz(tmp_path / "l.npz", lengths.tocoo(), compressed=False)
    net = from_npz(tmp_path / "w.npz", lengths_path=tmp_path / "l.npz")
    assert net.edges.to_data() == from_matrices(w, lengths).edges.to_data()
    assert from_npz(tmp_path / "w.npz").edges.lengths is None
    np.savez(tmp_path / "dense.npz", lengths=lengths.toarray())
    assert from_npz(tmp_path / "w.npz", lengths_path=tmp_path / "dense.npz").has_lengths
    np.savez(tmp_path / "centres.npz", centres=np.ones((9, 3)))
    with pytest.raises(SpecError, match="no 'lengths' array") as err:
        from_npz(tmp_path / "w.npz", lengths_path=tmp_path / "centres.npz")
    assert err.value.hint
    np.savetxt(tmp_path / "w.csv", w.toarray(), delimiter=",")
    assert from_csv(tmp_path / "w.csv", sparse=True).edges.weights == net.edges.weights
    np.savetxt(tmp_path / "sub-1_meas-count_relmat.dense.tsv", w.toarray(), delimiter="\t")
    bids = from_bids(tmp_path / "sub-1_meas-count_relmat.dense.tsv", sparse=True)
    assert bids.edges.sources == net.edges.sources


def test_tvb_zip_as_an_edge_list(tmp_path):
    import zipfile

    w, lengths = connectome(n=5, density=0.5)
    path = tmp_path / "c.zip"
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("weights.txt", "\n".join(" ".join(map(str, r)) for r in w.toarray()))
        archive.writestr(
            "tract_lengths.txt", "\n".join(" ".join(map(str, r)) for r in lengths.toarray())
        )
    net = from_tvb_zip(path, sparse=True)
    assert net.edges.to_data() == from_matrices(w, lengths).edges.to_data()


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ({"weights": [[0, 1], [1, 0]], "edges": {"sources": [1], "targets": [0], "weights": [1]}},
         "both matrices"),
        ({"edges": {"sources": [1], "targets": [0], "weights": [1]}}, "needs number_of_nodes"),
        ({"number_of_nodes": 2, "edges": {"sources": [2], "targets": [0], "weights": [1]}},
         r"edges.sources\[0\] is 2 but the network has 2 nodes"),
        ({"number_of_nodes": 2, "edges": {"sources": [1], "targets": [-1], "weights": [1]}},
         r"targets\[0\] is -1; node indices are >= 0"),
        ({"number_of_nodes": 2, "edges": {"sources": [1], "targets": [0], "weights": [1],
                                          "lengths": [-3]}}, r"lengths\[0\] is negative"),
        ({"number_of_nodes": 2, "edges": {"sources": [1], "targets": [0], "weights": [np.nan]}},
         r"weights\[0\] is nan"),
        ({"number_of_nodes": 2, "edges": {"sources": [1, 0], "targets": [0], "weights": [1]}},
         "different lengths"),
        ({"number_of_nodes": 2, "edges": {"sources": [1, 1], "targets": [0, 0],
                                          "weights": [1, 2]}}, "both run from node 1 to node 0"),
    ],
)  # fmt: skip
def test_bad_edge_lists_are_refused_with_a_hint(spec, message):
    with pytest.raises(SpecError, match=message) as err:
        Network(**spec)
    assert "\n  hint: " in str(err.value)


def test_bad_sparse_matrices_are_refused_with_a_hint():
    w = sp.csr_array(np.array([[0.0, 1.0], [2.0, 0.0]]))
    bad_lengths = sp.csr_array(np.array([[0.0, -4.0], [3.0, 0.0]]))
    with pytest.raises(SpecError, match=r"l.npz: lengths\[0\]\[1\] is negative \(-4.0\)"):
        from_matrices(w, bad_lengths, origin={"lengths": "l.npz"})
    nan = sp.csr_array(np.array([[0.0, np.nan], [2.0, 0.0]]))
    with pytest.raises(SpecError, match=r"weights\[0\]\[1\] is nan") as err:
        from_matrices(nan)
    assert err.value.hint
    with pytest.raises(SpecError, match="square") as err:
        from_matrices(sp.csr_array(np.ones((2, 3))))
    assert err.value.hint
    with pytest.raises(SpecError, match="lengths has shape"):
        from_matrices(w, sp.csr_array(np.ones((3, 3))))
    with pytest.raises(SpecError, match="complex"):
        from_matrices(sp.csr_array(np.array([[0, 1j], [1, 0]])))


def _plan_peak(n: int, edges_per_node: int) -> float:
    rng = np.random.default_rng(1)
    m = n * edges_per_node
    pairs = np.unique(rng.integers(0, n, (m, 2)), axis=0)
    w = sp.csr_array((rng.random(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    lengths = w.copy()
    lengths.data = rng.uniform(1.0, 30.0, w.nnz)
    exp = experiment(Network(number_of_nodes=1), duration=1.0)  # compiled outside the count
    make_plan(exp)
    tracemalloc.start()
    try:
        exp.network = from_matrices(w, lengths)
        plan = make_plan(exp)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert plan.network.targets.size == w.nnz
    return peak


def test_a_large_sparse_plan_allocates_in_proportion_to_its_edges():
    n = 2000  # 1% of the links: 40,000 edges
    peak = _plan_peak(n, 20)
    assert peak < n * n * 8 / 2  # half of one dense float64 matrix
    # four times the nodes with the same edges: 16x the n^2 numbers (512 MB of float64), but
    # only the per-node arrays and Node objects more (about 0.6 kB a node)
    assert _plan_peak(4 * n, 5) < 2 * peak
