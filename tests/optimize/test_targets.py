"""Targets' data: arrays, and dataset references read with brainspec.datasets.load."""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import SimulationExperiment, SpecError
from brainspec.optimize import loss, target_data
from brainspec.schema import FreeParameter, Observation, Optimization, Target

datasets = pytest.importorskip("brainspec.datasets")
needs_hcp = pytest.mark.skipif("hcp" not in datasets.list(), reason="the empirical extra")


def on(network, data) -> SimulationExperiment:
    exp = SimulationExperiment(dynamics="Generic2dOscillator", network=network, coupling="Linear")
    exp.observations["fc"] = Observation(kind="functional_connectivity")
    exp.optimizations["g"] = Optimization(
        free_parameters={"coupling.a": FreeParameter(value=0.1, lo=0.0, hi=1.0)},
        targets={"fc": Target(observation="fc", data=data)},
    )
    return exp


@needs_hcp
def test_a_dataset_reference_reads_the_groups_fc():
    hcp = datasets.load("hcp")
    data = target_data(on(hcp.network, "hcp:group:fc"), "g")["fc"]
    np.testing.assert_array_equal(data, hcp.fc.values)
    subject = target_data(on(hcp.network, "hcp:0:fc"), "g")["fc"]
    np.testing.assert_array_equal(subject, datasets.load("hcp", 0).fc.values)


@needs_hcp
def test_a_network_of_another_size_or_order_is_refused():
    with pytest.raises(SpecError, match=r"target 'fc': 'hcp:group:fc' is 80 x 80, but the "
                       r"experiment's network has 3 nodes"):  # fmt: skip
        target_data(on({"number_of_nodes": 3}, "hcp:group:fc"), "g")
    net = datasets.load("hcp").network.model_copy(deep=True)
    net.nodes[0].label, net.nodes[1].label = net.nodes[1].label, net.nodes[0].label
    with pytest.raises(SpecError, match="node 0 is 'AAL2_2' here and 'AAL2_1' there"):
        target_data(on(net, "hcp:group:fc"), "g")


def test_the_losses():
    rng = np.random.default_rng(0)
    a = np.corrcoef(rng.standard_normal((5, 40)))
    b = np.corrcoef(rng.standard_normal((5, 40)))
    upper = np.triu_indices(5, 1)
    r = np.corrcoef(a[upper], b[upper])[0, 1]
    assert loss("correlation", a, b) == pytest.approx(1 - r, abs=1e-14)
    assert loss("rmse", a, b) == pytest.approx(np.sqrt(np.mean((a - b)[upper] ** 2)), abs=1e-14)
    assert loss("correlation", a, a) == 0.0 and loss("rmse", a, a) == 0.0
    assert np.isnan(loss("rmse", np.full((5, 5), np.nan), b))  # a failed member
    assert np.isnan(loss("correlation", np.ones((5, 5)), b))  # nothing varies
    assert loss("rmse", [1.0, 2.0], [1.0, 4.0]) == pytest.approx(np.sqrt(2.0))  # not a matrix
    with pytest.raises(SpecError, match=r"shape \(3,\), its target's data \(2,\)"):
        loss("rmse", [1.0, 2.0, 3.0], [1.0, 2.0])
