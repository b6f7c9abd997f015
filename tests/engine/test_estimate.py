"""``experiment.estimate()``: steps, members and memory counted exactly (by hand here, from the
sizes of the job), seconds from a calibration run, and ``brainspec run --dry-run``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment
from brainspec.cli import main
from brainspec.lower.plan import CHUNK_ELEMENTS
from brainspec.schema import Coupling, Exploration, ExplorationAxis, Network, Noise

DT = 0.1


def two_states(record_y: bool = True) -> Dynamics:
    return Dynamics(
        name="TwoStates",
        state_variables={
            "x": {"equation": "-a*x + y + c", "initial_value": 1.0, "coupling_variable": True},
            "y": {"equation": "-y", "initial_value": 0.5, "record": record_y},
        },
        parameters={"a": {"value": 1.0}},
        coupling_inputs={"c": {}},
    )


def experiment(duration: float = 50.0, **options) -> SimulationExperiment:
    exp = SimulationExperiment(dynamics=two_states(options.pop("record_y", True)))
    exp.integration.step_size, exp.integration.duration = DT, duration
    for key, value in options.items():
        setattr(exp.integration, key, value)
    return exp


def chunk_steps(n_steps: int, numbers_per_step: int) -> int:
    """The steps of one time chunk (RunPlan.chunk_steps, written out)."""
    return min(n_steps, CHUNK_ELEMENTS // numbers_per_step)


def test_a_single_run_counts_its_trace_and_times():
    cost = experiment(transient_time=10.0).estimate("numpy")
    rows = 400  # 500 steps, 100 of them transient
    assert (cost.steps, cost.members) == (500, 1)
    assert cost.integration.steps == 500
    assert cost.memory_bytes == rows * 2 * 8 + rows * 8
    assert cost.explorations == {}
    assert cost.integration.backend == "numpy"
    assert math.isfinite(cost.seconds) and cost.seconds > 0
    assert cost.compile_seconds >= 0


def test_unrecorded_states_noise_and_a_delayed_network_are_counted():
    exp = experiment(record_y=False)
    exp.integration.noise = Noise(intensity={"x": 0.1}, seed=1)
    exp.network = Network.from_matrices(
        weights=[[0.0, 1.0, 0.5], [1.0, 0.0, 0.0], [0.2, 0.3, 0.0]],
        lengths=[[0.0, 6.0, 3.0], [6.0, 0.0, 0.0], [1.5, 12.0, 0.0]],
    )
    exp.coupling = Coupling.from_db("Linear")
    cost = exp.estimate("numpy")
    steps, nodes = 500, 3
    chunk = chunk_steps(steps, 2 * nodes)
    trace = steps * 1 * nodes * 8 + steps * 8  # x only, and the times
    scratch = chunk * 2 * nodes * 8  # the Recorder's chunk of both states
    noise = chunk * 1 * nodes * 8  # x is noisy
    horizon = round(12.0 / 3.0 / DT) + 1  # the longest delay in steps, plus one
    history = horizon * 1 * nodes * 8 + 5 * 8  # x's history; one delay per edge (5 edges)
    assert cost.memory_bytes == trace + scratch + noise + history


def test_an_exploration_counts_its_members_traces_and_reductions():
    exp = experiment()
    exp.explorations["grid"] = Exploration(
        space=[ExplorationAxis(parameter="a", explored_values=[0.5, 1.0, 2.0]),
               ExplorationAxis(state_variable="y", explored_values=[0.0, 1.0])],
        keep="trace", subsample=2,
    )  # fmt: skip
    exp.explorations["means"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=[0.5, 1.0, 2.0, 4.0]),
        keep=["mean", "ptp", "final"], replicates=2, chunk_size=3,
    )  # fmt: skip
    cost = exp.estimate("numpy")
    grid, means = cost.explorations["grid"], cost.explorations["means"]
    assert (grid.members, grid.steps, grid.chunks) == (6, 500, 1)
    assert (means.members, means.steps, means.chunks) == (8, 500, 3)
    rows = 250  # every second row of 500
    # the kept traces, their times, the Recorder's chunk (subsample 2: the rows are copied)
    assert grid.memory_bytes == 6 * rows * 2 * 8 + rows * 8 + 500 * 2 * 6 * 8
    # three reductions per member and state, gathered from the chunks (two copies), and a
    # chunk of 3 members' rows
    assert means.memory_bytes == 8 * 3 * 2 * 16 + 500 * 2 * 3 * 8
    assert cost.members == 1 + 6 + 8
    assert cost.steps == 500 * (1 + 6 + 8)
    assert cost.memory_bytes == sum(job.memory_bytes for job in cost.jobs)
    assert cost.seconds == pytest.approx(sum(job.seconds for job in cost.jobs))
    assert all(math.isfinite(job.seconds) and job.seconds > 0 for job in cost.jobs)


def test_auto_picks_the_backend_the_run_uses():
    exp = experiment(duration=5.0)
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=list(np.linspace(0.1, 1, 5))),
        keep=["final"],
    )
    cost = exp.estimate()
    assert cost.integration.backend == exp.run().integration.data.attrs["backend"]


def test_the_estimate_is_printed_per_job_and_in_all():
    exp = experiment()
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=[1.0, 2.0]), keep="trace"
    )
    text = str(exp.estimate("numpy"))
    assert text.splitlines()[0].startswith("integration: 500 steps x 1 member, 12.0 kB")
    assert text.splitlines()[1].startswith("exploration a: 500 steps x 2 members, 20.0 kB")
    assert text.splitlines()[2].startswith("in all: 1500 member-steps, 3 members, 32.0 kB")


def test_run_dry_run_prints_the_estimate_and_runs_nothing(tmp_path, capsys):
    path = tmp_path / "exp.yaml"
    path.write_text(experiment().render("yaml"))
    out = tmp_path / "result.nc"
    assert main(["run", str(path), "--dry-run", "-o", str(out), "--backend", "numpy"]) == 0
    printed = capsys.readouterr().out
    assert "TwoStates: an estimate, nothing run" in printed
    assert "integration: 500 steps x 1 member, 12.0 kB, about " in printed
    assert "in all: 500 member-steps, 1 member, 12.0 kB" in printed
    assert not out.exists()
