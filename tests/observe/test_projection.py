"""EEG and MEG through region lead fields, against TVB's projection monitors on the same run."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from brainspec import SimulationExperiment, SpecError
from brainspec.observe import observe
from brainspec.observe.projection import region_lead_field, regional_gain
from brainspec.schema import Network, Observation

pytest.importorskip("tvb_data", reason="the named lead fields come with tvb-data")


@pytest.fixture(scope="module")
def tvb_run():
    """TVB's Generic2dOscillator on connectivity_76: its Raw trace and its EEG, MEG and iEEG
    monitors (without their default observation noise) every 1 ms; the iEEG monitor, without
    a projection matrix, computes the point-dipole gain of tvb-data's 588 contacts."""
    pytest.importorskip("tvb.simulator.simulator", reason="tvb-library is not installed")
    from tvb.datatypes import connectivity, region_mapping, sensors
    from tvb.simulator import coupling, integrators, models, monitors, simulator

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        conn = connectivity.Connectivity.from_file("connectivity_76.zip")
        conn.configure()
        eeg = monitors.EEG.from_file(period=1.0, obsnoise=None)
        meg = monitors.MEG.from_file(period=1.0, obsnoise=None)
        seeg = monitors.iEEG(
            sensors=sensors.SensorsInternal.from_file("seeg_588.txt"),
            region_mapping=region_mapping.RegionMapping.from_file("regionMapping_16k_76.txt"),
            period=1.0, obsnoise=None,
        )  # fmt: skip
        sim = simulator.Simulator(
            model=models.Generic2dOscillator(), connectivity=conn,
            coupling=coupling.Linear(a=np.array([0.01])),
            integrator=integrators.HeunDeterministic(dt=0.1),
            monitors=(monitors.Raw(), eeg, meg, seeg), simulation_length=100.0,
        )  # fmt: skip
        sim.configure()
        (t_raw, raw), *monitored = sim.run()
    names = ("EEG", "MEG", "SEEG")
    return (
        t_raw,
        raw[:, 0, :, 0],
        {k: (t, x[:, 0, :, 0]) for k, (t, x) in zip(names, monitored, strict=True)},
    )


def observed(trace, times, **observations):
    exp = SimulationExperiment(
        dynamics="Generic2dOscillator", network=Network.from_db("connectivity_76")
    )
    exp.observations = observations
    states = np.zeros((len(times), 2, 76))
    states[:, 0] = trace  # V, the variable of interest
    return observe(exp, states, times, 0.1)


@pytest.mark.parametrize("modality", ["EEG", "MEG", "SEEG"])
def test_eeg_meg_and_seeg_equal_tvbs_monitors_on_the_same_trace(tvb_run, modality):
    t_raw, v, monitored = tvb_run
    t_ref, ref = monitored[modality]
    obs = Observation(imaging_modality=modality, period=1.0, expression="V")
    out = observed(v, t_raw, sensors=obs)["sensors"].data
    assert out.dims == ("time", "sensor") and out.attrs["kind"] == modality.lower()
    np.testing.assert_allclose(out["time"].values, t_ref, rtol=1e-12)
    usable = np.isfinite(out.values).all(axis=0)
    assert usable.sum() == out.sizes["sensor"] - len(out.attrs["unusable_sensors"])
    np.testing.assert_allclose(out.values[:, usable], ref[:, usable], rtol=1e-10,
                               atol=1e-12 * np.abs(ref).max())  # fmt: skip


def test_the_region_gain_sums_each_regions_vertex_columns():
    from pathlib import Path

    import tvb_data

    root = Path(tvb_data.__file__).parent
    surface = np.load(root / "projectionMatrix" / "projection_eeg_65_surface_16k.npy")
    mapping = np.loadtxt(root / "regionMapping" / "regionMapping_16k_76.txt", dtype=int)
    lead = region_lead_field("tvb-data:eeg_65", 76)
    for region in (0, 37, 75):
        expected = surface[:, mapping == region].sum(axis=1)
        finite = np.isfinite(expected)
        np.testing.assert_allclose(lead.gain[finite, region], expected[finite], rtol=1e-12)
    assert lead.labels[:3] == ["Fp1", "Fp2", "F4"] and lead.unusable.sum() == 2
    np.testing.assert_array_equal(regional_gain(np.eye(3), np.array([1, 1, 0]), 2),
                                  [[0, 1], [0, 1], [1, 0]])  # fmt: skip


def test_a_lead_field_of_ones_own_an_average_reference_and_observation_noise(tmp_path):
    rng = np.random.default_rng(0)
    gain = rng.standard_normal((5, 76))
    path = tmp_path / "contacts.txt"
    path.write_text("\n".join(f"c{i} " + " ".join(map(str, row)) for i, row in enumerate(gain)))
    times = (np.arange(200) + 1) * 0.1
    v = rng.standard_normal((200, 76))
    common = {"imaging_modality": "SEEG", "period": 1.0, "expression": "V", "lead_field": str(path)}
    plain = Observation(**common)
    referenced = Observation(**common, parameters={"reference": {"value": 1.0}})
    noisy = Observation(**common, parameters={"noise": {"value": 0.5}, "seed": {"value": 3}})
    out = observed(v, times, plain=plain, referenced=referenced, noisy=noisy)
    expected = v.reshape(20, 10, 76).mean(axis=1) @ gain.T
    assert out["plain"].data["sensor"].values.tolist() == ["c0", "c1", "c2", "c3", "c4"]
    np.testing.assert_allclose(out["plain"].data.values, expected, rtol=1e-12)
    np.testing.assert_allclose(out["referenced"].data.values,
                               expected - expected.mean(axis=1, keepdims=True), rtol=1e-12)  # fmt: skip
    residual = out["noisy"].data.values - expected
    assert 0.4 < residual.std() < 0.6 and abs(residual.mean()) < 0.1
    again = observed(v, times, noisy=noisy)["noisy"].data.values
    np.testing.assert_array_equal(again, out["noisy"].data.values)  # the seed fixes the noise


def test_mistakes_name_the_lead_field_and_the_fix(tmp_path):
    times = (np.arange(20) + 1) * 0.1
    v = np.zeros((20, 76))
    with pytest.raises(SpecError, match="orientations for 76 or 192 regions, not 68"):
        exp = SimulationExperiment(dynamics="Generic2dOscillator", network={"number_of_nodes": 68})
        exp.observations = {"s": Observation(imaging_modality="SEEG", period=1.0)}
        observe(exp, np.zeros((20, 2, 68)), times, 0.1)
    with pytest.raises(SpecError, match=r"no such file \(did you mean 'tvb-data:eeg_65'"):
        observed(v, times, s=Observation(imaging_modality="EEG", period=1.0,
                                         lead_field="tvb-data:eeg65"))  # fmt: skip
    np.save(tmp_path / "small.npy", np.ones((3, 10)))
    with pytest.raises(SpecError, match="10 columns but the network 76 regions"):
        observed(v, times, s=Observation(imaging_modality="MEG", period=1.0,
                                         lead_field=str(tmp_path / "small.npy")))  # fmt: skip
    with pytest.raises(SpecError, match="imaging_modality 'PET' is not supported"):
        Observation(imaging_modality="PET", period=1.0)
