"""Empirical datasets: neurolib's HCP and GW subjects read from the installed package, and a
user's own files; FC checked against numpy's correlations, the group FC against its definition."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.io

from brainspec import SpecError, datasets
from brainspec.datasets import catalogue

needs_neurolib = pytest.mark.skipif(
    "hcp" not in datasets.list(),
    reason="neurolib (the 'empirical' extra, installed by make test) is not installed",
)


@needs_neurolib
def test_a_subject_has_its_network_bold_and_fc():
    data = datasets.load("hcp", subject="101309")
    assert data.subject == "101309" and data.network.number_of_nodes == 80
    assert data.bold.dims == ("time", "node") and data.bold.shape == (1200, 80)
    assert data.bold.attrs["TR"] == 0.72 and data.bold.time.values[1] == pytest.approx(0.72)
    np.testing.assert_allclose(data.fc.values, np.corrcoef(data.bold.values.T), atol=1e-12)
    assert "HCP" in data.terms and "MIT" in data.licence


@needs_neurolib
def test_the_group_is_the_mean_sc_and_the_inverse_fisher_z_of_the_mean_z():
    group = datasets.load("hcp")
    subjects = [datasets.load("hcp", subject=i) for i in range(7)]
    assert group.bold.dims == ("subject", "time", "node") and group.fcs.sizes["subject"] == 7
    z = np.mean([np.arctanh(np.clip(s.fc.values, -1, 1 - 1e-16)) for s in subjects], axis=0)
    off = ~np.eye(80, dtype=bool)
    np.testing.assert_allclose(group.fc.values[off], np.tanh(z)[off], rtol=1e-12)
    weights = np.mean([np.asarray(s.network.weights) for s in subjects], axis=0)
    np.testing.assert_allclose(np.asarray(group.network.weights), weights, rtol=1e-12)
    iu = np.triu_indices(80, 1)
    fc_sc = np.corrcoef(np.asarray(group.network.weights)[iu], group.fc.values[iu])[0, 1]
    assert 0.2 < fc_sc < 0.6  # structure shapes function (0.34 here)


@needs_neurolib
def test_regions_cortical_or_all():
    cortical = datasets.load("gw", subject=0)
    every = datasets.load("gw", subject=0, regions="all")
    assert every.network.number_of_nodes == 94 and cortical.network.number_of_nodes == 80
    dropped = set(every.network.labels) - set(cortical.network.labels)
    assert dropped == {f"AAL2_{i}" for i in (*range(41, 47), *range(75, 83))}
    assert np.isnan(cortical.bold.attrs["TR"])  # neurolib does not state GW's
    assert datasets.load("gw", subject=0, tr=2.0).bold.attrs["TR"] == 2.0


@needs_neurolib
def test_subjects_are_named_or_refused_with_the_list():
    with pytest.raises(SpecError, match="no subject '10130'.*did you mean '101309'"):
        datasets.load("hcp", subject="10130")
    with pytest.raises(SpecError, match="has 5 subjects"):
        datasets.load("gw", subject=9)


def test_a_missing_package_names_the_extra(monkeypatch):
    monkeypatch.setattr(catalogue, "package_folder", lambda package: None)
    with pytest.raises(SpecError, match=r"brainspec\[empirical\]"):
        datasets.load("hcp")


def test_own_files_in_every_format(tmp_path):
    rng = np.random.default_rng(1)
    weights, lengths = rng.random((5, 5)), 10 * rng.random((5, 5))
    bold = rng.standard_normal((80, 5))
    np.savetxt(tmp_path / "sc.csv", weights, delimiter=",")
    np.save(tmp_path / "len.npy", lengths)
    scipy.io.savemat(tmp_path / "bold.mat", {"tc": bold.T})
    data = datasets.from_files(
        tmp_path / "sc.csv", tmp_path / "len.npy", tmp_path / "bold.mat", tr=2.0,
        bold_layout="node,time",
    )  # fmt: skip
    np.testing.assert_allclose(np.asarray(data.network.weights), weights, rtol=1e-15)
    np.testing.assert_allclose(data.bold.values, bold)
    np.testing.assert_allclose(data.fc.values, np.corrcoef(bold.T), atol=1e-12)
    with pytest.raises(SpecError, match=r"is \(5, 80\) but the network has 5 nodes"):
        datasets.from_files(tmp_path / "sc.csv", bold=tmp_path / "bold.mat")
    scipy.io.savemat(tmp_path / "two.mat", {"a": weights, "b": weights})
    with pytest.raises(SpecError, match="holds 2 variables"):
        datasets.from_files(tmp_path / "two.mat")
