"""Held-out evaluation against the HCP subjects neurolib ships (7 subjects, 80 regions)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from brainspec import SpecError
from brainspec.datasets import group_fc, load
from brainspec.optimize.evaluate import held_out, upper_r
from brainspec.results import OptimizationResult

pytest.importorskip("brainspec.datasets.catalogue")


def fit_with_fc(fc: np.ndarray) -> OptimizationResult:
    """An OptimizationResult whose best result's FC is ``fc``."""
    history = xr.Dataset(coords={"target": ["fc"], "observation": ("target", ["fc"])})
    best = SimpleNamespace(observations={"fc": SimpleNamespace(data=xr.DataArray(fc))})
    return OptimizationResult("g", {"coupling.a": 0.1}, 0.5, history, best_result=best)


@pytest.fixture(scope="module")
def hcp():
    try:
        return load("hcp")
    except SpecError as err:  # neurolib's files are not installed
        pytest.skip(str(err))


def test_a_model_that_is_the_training_group_reaches_the_ceiling(hcp):
    train = hcp.fcs.subject.values[:4].tolist()
    group = group_fc(hcp.fcs.sel(subject=train)).values
    report = held_out(fit_with_fc(group), "hcp", test=[4, 5, 6], train=[0, 1, 2, 3])
    np.testing.assert_allclose(report["model"].values, report["ceiling"].values, rtol=1e-12)
    assert report.attrs["train"] == train
    assert report["subject"].values.tolist() == hcp.fcs.subject.values[4:].tolist()
    # the published range of single-subject FC against a group's: r about 0.5-0.8
    assert 0.4 < report.attrs["ceiling_mean"] < 0.9


def test_the_model_column_is_the_correlation_with_each_held_out_subject(hcp):
    rng = np.random.default_rng(0)
    noise = rng.standard_normal((80, 80))
    fc = np.corrcoef(rng.standard_normal((80, 400))) + 0.05 * (noise + noise.T)
    report = held_out(fit_with_fc(fc), "hcp", test=["101309"])
    expected = upper_r(fc, hcp.fcs.sel(subject="101309").values)
    assert float(report["model"][0]) == pytest.approx(expected, abs=1e-12)
    assert "101309" not in report.attrs["train"] and len(report.attrs["train"]) == 6


def test_held_out_subjects_may_not_be_trained_on(hcp):
    fc = np.eye(80)
    with pytest.raises(SpecError, match=r"subjects \['101309'\] are both held out"):
        held_out(fit_with_fc(fc), "hcp", test=[0], train=[0, 1])
    with pytest.raises(SpecError, match="has no subject 9"):
        held_out(fit_with_fc(fc), "hcp", test=[9])
    with pytest.raises(SpecError, match="the fitted FC is 3 x 3"):
        held_out(fit_with_fc(np.eye(3)), "hcp", test=[0])


def test_a_target_may_be_the_group_of_some_subjects(hcp):
    from brainspec.schema import Target

    target = Target(observation="fc", data="hcp:0,1,2:fc")
    assert target.reference == ("hcp", ["0", "1", "2"], "fc")
    three = load("hcp", [0, 1, 2])
    expected = group_fc(hcp.fcs.isel(subject=[0, 1, 2]))
    np.testing.assert_allclose(three.fc.values, expected.values, rtol=1e-12)
    assert three.subject is None and three.fcs.sizes["subject"] == 3
