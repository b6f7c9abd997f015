"""TVB's kernel BOLD (its Bold monitor's four HRF kernels) on the same neural input as TVB."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from brainspec import SimulationExperiment, SpecError
from brainspec.observe import observe
from brainspec.observe.hrf import KERNELS, hrf
from brainspec.observe.stream import ObservationStream
from brainspec.schema.dynamics import Parameter
from brainspec.schema.observation import Observation

KINDS = list(KERNELS)


@pytest.fixture(scope="module")
def tvb_run():
    """TVB's Generic2dOscillator on 3 coupled nodes for 25 s at dt 1 ms: its Raw trace and its
    Bold monitor with each kernel, TR 500 ms."""
    pytest.importorskip("tvb.simulator.simulator", reason="tvb-library is not installed")
    from tvb.datatypes import connectivity, equations
    from tvb.simulator import coupling, integrators, models, monitors, simulator

    kernels = {
        "bold_volterra": equations.FirstOrderVolterra(),
        "bold_gamma": equations.Gamma(),
        "bold_double_exponential": equations.DoubleExponential(),
        "bold_mixture_of_gammas": equations.MixtureOfGammas(),
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        conn = connectivity.Connectivity(
            weights=np.ones((3, 3)) - np.eye(3), tract_lengths=np.zeros((3, 3)),
            region_labels=np.array(["a", "b", "c"]), centres=np.zeros((3, 3)),
            speed=np.array([3.0]),
        )  # fmt: skip
        conn.configure()
        bolds = [monitors.Bold(period=500.0, hrf_kernel=k) for k in kernels.values()]
        sim = simulator.Simulator(
            model=models.Generic2dOscillator(), connectivity=conn,
            coupling=coupling.Linear(a=np.array([0.1])),
            integrator=integrators.HeunDeterministic(dt=1.0),
            monitors=[monitors.Raw(), *bolds], simulation_length=25_000.0,
        )  # fmt: skip
        sim.configure()
        (t_raw, raw), *monitored = sim.run()
    return t_raw, raw[:, 0, :, 0], {k: m for k, m in zip(kernels, monitored, strict=True)}


def experiment(**observations):
    exp = SimulationExperiment(dynamics="Generic2dOscillator", network={"number_of_nodes": 3})
    exp.observations = observations
    return exp


def states(v):
    trace = np.zeros((len(v), 2, 3, 1))
    trace[:, 0, :, 0] = v
    return trace


def test_every_kernel_equals_tvbs_bold_monitor(tvb_run):
    t_raw, v, monitored = tvb_run
    exp = experiment(**{k: Observation(kind=k, period=500.0, expression="V") for k in KINDS})
    out = observe(exp, states(v), t_raw, 1.0)
    for kind, (t_ref, ref) in monitored.items():
        data = out[kind].data
        np.testing.assert_allclose(data["time"].values, t_ref, rtol=1e-12)
        scale = np.abs(ref).max()
        np.testing.assert_allclose(data.values, ref[:, 0, :, 0], rtol=0, atol=1e-12 * scale)
        assert "zero-filled" in data.attrs["start"]


def test_pieces_cut_inside_the_4ms_averages_give_the_same_bold(tvb_run):
    t_raw, v, _ = tvb_run
    exp = experiment(b=Observation(kind="bold_gamma", period=500.0, expression="V",
                                   parameters={"tau": Parameter(value=1.3)}))  # fmt: skip
    whole = observe(exp, states(v), t_raw, 1.0)["b"].data
    stream = ObservationStream(exp, 1.0, 3)
    for a, b in ((0, 3), (3, 1001), (1001, 17_503), (17_503, len(t_raw))):
        stream(a, states(v)[a:b])
    np.testing.assert_array_equal(stream.finish()["b"].values, whole.values)
    assert whole.attrs["parameters"] == str({"tau": 1.3, "n": 3.0, "a": 0.1})


def test_the_kernels_have_their_published_shapes():
    t = np.arange(5000) * 0.004  # s
    gamma = hrf("bold_gamma")
    assert gamma.max() == pytest.approx(0.1) and t[np.argmax(gamma)] == pytest.approx(
        2.16, abs=0.01
    )
    canonical = hrf("bold_mixture_of_gammas")  # SPM-like: a peak near 5 s, an undershoot
    assert t[np.argmax(canonical)] == pytest.approx(5.0, abs=0.1) and canonical.min() < 0
    assert hrf("bold_volterra", length_ms=1000.0).size == 250


def test_steps_and_periods_that_do_not_fit_the_4ms_averages_are_refused():
    times = np.arange(1, 101) * 0.3
    with pytest.raises(SpecError, match="must divide TVB's 4-ms averages"):
        observe(experiment(b=Observation(kind="bold_volterra", period=600.0)),
                states(np.zeros((100, 3))), times, 0.3)  # fmt: skip
    with pytest.raises(SpecError, match="must be a multiple of 4 ms"):
        observe(experiment(b=Observation(kind="bold_volterra", period=502.0)),
                states(np.zeros((100, 3))), np.arange(1, 101) * 1.0, 1.0)  # fmt: skip
    with pytest.raises(SpecError, match="unknown parameter 'tau'"):
        observe(experiment(b=Observation(kind="bold_volterra", period=500.0,
                                         parameters={"tau": Parameter(value=1.0)})),
                states(np.zeros((100, 3))), np.arange(1, 101) * 1.0, 1.0)  # fmt: skip
