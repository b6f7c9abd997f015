"""The memory budget: sizes a user controls are checked before they are allocated.

Each guarded allocation is refused under a small ``$BRAINSPEC_MEMORY_LIMIT`` (or, where the
request is absurd, under the default budget) with a message that names what is too big, how much
it needs, the budget and a fix; and accepted under the default budget.
"""

from __future__ import annotations

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec import budget as budget_module
from brainspec.budget import (
    ENVIRONMENT,
    array_bytes,
    check_memory,
    dimensions,
    format_bytes,
    memory_limit,
)
from brainspec.engine.run import make_plan
from brainspec.explore import execute
from brainspec.explore.sweeps import members_of
from brainspec.schema import Coupling, Exploration, ExplorationAxis, Network, Range


@pytest.fixture(autouse=True)
def default_budget(monkeypatch):
    """Every test starts from the default budget, whatever the environment says."""
    monkeypatch.delenv(ENVIRONMENT, raising=False)


def decay(duration=10.0, step=0.1) -> SimulationExperiment:
    d = Dynamics(
        state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
        parameters={"a": {"value": 1.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.step_size, exp.integration.duration = step, duration
    return exp


def network(n=4, length=30.0, speed=3.0, step=0.1, duration=5.0) -> SimulationExperiment:
    d = Dynamics(
        state_variables={
            "x": {"equation": "-x + c", "coupling_variable": True, "initial_value": 0.1},
            "y": {"equation": "-y", "initial_value": 0.0},
        },
        coupling_inputs={"c": {}},
    )
    weights = np.ones((n, n)) - np.eye(n)
    exp = SimulationExperiment(
        dynamics=d,
        network=Network(weights=weights.tolist(), lengths=(weights * length).tolist()),
        coupling=Coupling(post_expression="a*gx", parameters={"a": {"value": 0.01}}),
    )
    exp.network.parameters["conduction_speed"].value = speed
    exp.integration.step_size, exp.integration.duration = step, duration
    return exp


def refused(call, *words):
    """``call()`` raises a SpecError naming the budget and each of ``words``; its message."""
    with pytest.raises(SpecError) as info:
        call()
    message = str(info.value)
    for word in ("would need", "more than the memory budget of", ENVIRONMENT, *words):
        assert word in message, (word, message)
    return message


# -- the environment variable -------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1000", 1000),
        ("512MB", 512 * 10**6),
        ("512 mb", 512 * 10**6),
        ("4 GiB", 4 * 2**30),
        ("1.5e9", 1_500_000_000),
        ("2k", 2048),
        ("0.5 TB", 5 * 10**11),
        (" 64 KiB ", 64 * 2**10),
    ],
)
def test_limit_is_read_with_units(monkeypatch, text, expected):
    monkeypatch.setenv(ENVIRONMENT, text)
    assert memory_limit() == expected


def test_limit_as_a_share_of_memory(monkeypatch):
    monkeypatch.setenv(ENVIRONMENT, "25%")
    assert memory_limit() == int(budget_module._physical_memory() * 0.25)


def test_default_limit_is_half_of_memory():
    assert memory_limit() == int(budget_module._physical_memory() * budget_module.DEFAULT_FRACTION)
    assert memory_limit() > 2**26  # any machine that runs the tests


@pytest.mark.parametrize("text", ["lots", "12 parsecs", "-5GB", "1e400", "GB", "1,5 GB"])
def test_bad_limit_names_the_variable(monkeypatch, text):
    monkeypatch.setenv(ENVIRONMENT, text)
    with pytest.raises(SpecError, match=ENVIRONMENT) as info:
        memory_limit()
    assert repr(text.strip()) in str(info.value)
    with pytest.raises(SpecError, match=ENVIRONMENT):
        check_memory(1, "anything")  # every check reads it


def test_check_memory_message(monkeypatch):
    monkeypatch.setenv(ENVIRONMENT, "1 MB")
    check_memory(10**6, "exactly the budget")
    message = refused(lambda: check_memory(3 * 10**9, "the thing", fix="a smaller thing"), "3.0 GB")
    assert message.startswith("the thing would need 3.0 GB, more than the memory budget of 1.0 MB")
    assert "hint: a smaller thing, or raise $BRAINSPEC_MEMORY_LIMIT (now 1 MB)" in message


def test_sizes_are_exact_and_readable():
    assert array_bytes((10**12, 76, 2, 10**6)) == 8 * 152 * 10**18  # no int64 overflow
    assert format_bytes(float("inf")) == "an unbounded amount"
    assert format_bytes(2.5e15) == "2.5 PB"
    assert dimensions((1, "row"), (3, "node")) == "1 row x 3 nodes"


# -- the trace of a run ---------------------------------------------------------------------


def test_huge_run_is_refused_before_compiling(monkeypatch):
    from brainspec.backends import registry

    def no_backend(*args, **kwargs):  # the budget speaks first
        raise AssertionError("a backend was chosen for a run that cannot fit")

    monkeypatch.setattr(registry, "get_backend", no_backend)
    exp = network(n=76, length=1.0, step=1e-3, duration=1e9)  # 10^12 steps x 2 x 76
    message = refused(exp.run, "the trace of the run", "1000000000000 rows", "76 nodes")
    assert "a shorter duration, a larger step_size" in message


def test_run_trace_refused_with_a_small_limit(monkeypatch):
    exp = decay(duration=100.0, step=0.01)  # 10^4 rows: 80 kB of trace, more with its copies
    monkeypatch.setenv(ENVIRONMENT, "100 kB")
    message = refused(lambda: exp.run("numpy"), "the trace of the run (10000 rows")
    assert "now 100 kB" in message
    monkeypatch.setenv(ENVIRONMENT, "1 MB")
    assert exp.run("numpy").integration.data.shape == (10000, 1)


def test_run_trace_accepted_under_the_default():
    data = decay(duration=1000.0, step=0.01).run("numpy").integration.data
    assert data.shape == (100_000, 1)


def test_backend_refuses_a_trace_it_would_allocate(monkeypatch):
    from brainspec.backends import numpy as backend

    plan = make_plan(decay(duration=100.0, step=0.01))
    monkeypatch.setenv(ENVIRONMENT, "50 kB")
    refused(lambda: backend.simulate(plan), "the trace of the run (10000 rows x 1 state variable")


def test_adaptive_trace_refused(monkeypatch):
    exp = decay(duration=100.0, step=0.01)
    exp.integration.method = "dopri5"
    monkeypatch.setenv(ENVIRONMENT, "100 kB")
    message = refused(lambda: exp.run("numpy"), "the trace of the adaptive solve (dopri5)")
    assert "a larger step_size" in message
    monkeypatch.delenv(ENVIRONMENT)
    assert exp.run("numpy").integration.data.shape == (10000, 1)


# -- delay histories --------------------------------------------------------------------------


def test_delay_history_refused(monkeypatch):
    # 300 mm at 0.003 mm/ms and dt 0.1 ms: 10^6 steps of history per node
    exp = network(n=4, length=300.0, speed=0.003, duration=1.0)
    monkeypatch.setenv(ENVIRONMENT, "10 MB")
    message = refused(
        lambda: make_plan(exp),
        "the delay history of the network (1000001 steps x 1 coupling variable x 4 nodes)",
        "32.0 MB",
    )
    assert "a larger conduction_speed (now 0.003)" in message
    assert "shorter tract lengths (the longest is 300)" in message
    monkeypatch.delenv(ENVIRONMENT)
    assert make_plan(exp).network.horizon == 1_000_001  # fits the default budget


def test_absurd_delays_refused_under_the_default():
    exp = network(n=4, length=300.0, speed=1e-300, duration=1.0)  # the delay overflows int64
    refused(lambda: make_plan(exp), "the delay history of the network")


def test_delay_history_of_a_batch_names_the_chunk(monkeypatch):
    exp = network(n=4, length=30.0, speed=3.0, duration=1.0)  # 101 steps of history
    monkeypatch.setenv(ENVIRONMENT, "1 MB")
    assert make_plan(exp, batch=10).network.horizon == 101
    message = refused(lambda: make_plan(exp, batch=1000), "x 1000 members")
    assert "chunk_size" in message


def test_network_run_accepted_under_the_default():
    data = network(n=4, length=30.0, duration=5.0).run("numpy").integration.data
    assert data.shape == (50, 2, 4)


# -- sweep domains --------------------------------------------------------------------------


def test_range_with_a_tiny_step_is_refused_before_its_values():
    domain = Range(lo=0, hi=1, step=1e-12)
    assert domain.size > 10**12
    message = refused(domain.values, "sample points of Range(lo=0, hi=1, step=1e-12)")
    assert "a larger step" in message
    refused(Range(lo=-1e308, hi=1e308, step=1e-300).values, "countless", "an unbounded amount")


def test_range_with_a_large_n_is_refused(monkeypatch):
    monkeypatch.setenv(ENVIRONMENT, "10 kB")
    refused(Range(lo=0, hi=1, n=10_000).values, "10000 sample points", "a smaller n")
    monkeypatch.delenv(ENVIRONMENT)
    assert len(Range(lo=0, hi=1, n=10_000).values()) == 10_000


def test_exploding_product_is_refused_before_any_value():
    exp = network(n=4)
    axes = [
        ExplorationAxis(parameter="coupling.a", domain=Range(lo=0, hi=1, n=10**5)),
        ExplorationAxis(parameter="network.conduction_speed", domain=Range(lo=1, hi=2, n=10**5)),
        ExplorationAxis(state_variable="x", domain=Range(lo=0, hi=1, n=10**5)),
    ]
    exp.explorations["big"] = Exploration(name="big", space=axes)
    message = refused(
        lambda: members_of(exp, exp.explorations["big"]),
        "the values of exploration 'big' (100000 coupling.a x 100000 network.conduction_speed x "
        "100000 x = 1000000000000000 members)",
    )
    assert "mode: zip" in message


def test_product_accepted_under_the_default(monkeypatch):
    exp = decay()
    grid = [
        ExplorationAxis(parameter="a", domain=Range(lo=0, hi=1, n=300)),
        ExplorationAxis(state_variable="x", domain=Range(lo=0, hi=1, step=0.01)),
    ]
    exp.explorations["grid"] = Exploration(name="grid", space=grid)
    assert members_of(exp, exp.explorations["grid"]).size == 300 * 101
    monkeypatch.setenv(ENVIRONMENT, "100 kB")  # 30300 members x 2 axes x 8 bytes
    refused(lambda: members_of(exp, exp.explorations["grid"]), "300 a x 101 x = 30300 members")


# -- an exploration's kept data -------------------------------------------------------------


def sweep(keep="trace", n=200, **options) -> SimulationExperiment:
    exp = decay(duration=10.0, step=0.01)  # 1000 rows a member
    exp.explorations["e"] = Exploration(
        name="e",
        space=ExplorationAxis(parameter="a", domain=Range(lo=0.5, hi=1.5, n=n)),
        keep=keep,
        **options,
    )
    return exp


def test_kept_traces_refused_with_a_fix(monkeypatch):
    exp = sweep()  # 200 members x 1000 rows: 1.6 MB kept, written once into the result
    monkeypatch.setenv(ENVIRONMENT, "1 MB")
    message = refused(
        lambda: execute.run_exploration(exp, "e", backend="numpy"),
        "the traces exploration 'e' keeps (200 members x 1000 rows x 1 state variable x 1 node",
        "1.6 MB",
    )
    assert "keep=['mean', 'std']" in message and "store=" in message and "subsample" in message
    # what the message suggests fits
    result = execute.run_exploration(sweep(keep=["mean", "std"]), "e", backend="numpy")
    assert result.data.shape == (200, 2, 1)
    result = execute.run_exploration(sweep(subsample=10), "e", backend="numpy")
    assert result.data.shape == (200, 100, 1)


def test_kept_traces_accepted_under_the_default():
    result = execute.run_exploration(sweep(), "e", backend="numpy")
    assert result.data.shape == (200, 1000, 1)


def test_kept_reductions_of_many_members_refused(monkeypatch):
    exp = sweep(keep=["final", "mean", "std", "min", "max", "ptp"], n=10_000)
    monkeypatch.setenv(ENVIRONMENT, "900 kB")  # the values fit (880 kB), the kept data not
    message = refused(
        lambda: execute.run_exploration(exp, "e", backend="numpy"),
        "the reductions exploration 'e' keeps (10000 members x 6 reductions",
        "960.0 kB",  # the chunks' results and the array they are gathered into
    )
    assert "fewer members" in message and "store=" in message


def test_a_store_is_not_refused_for_the_total(monkeypatch, tmp_path):
    pytest.importorskip("zarr")
    exp = sweep(n=20)
    monkeypatch.setenv(ENVIRONMENT, "150 kB")  # 20 x 1000 rows x 8 bytes = 160 kB kept
    refused(lambda: execute.run_exploration(exp, "e", backend="numpy"), "store=")
    result = execute.run_exploration(exp, "e", backend="numpy", store=tmp_path / "s.zarr")
    assert result.data.shape == (20, 1000, 1)


def test_a_chunk_of_traces_refused(monkeypatch):
    exp = sweep(keep=["dominant_frequency"], n=50, chunk_size=50)
    monkeypatch.setenv(ENVIRONMENT, "500 kB")  # 50 members x 1000 rows x 24 bytes = 1.2 MB
    message = refused(
        lambda: execute.run_exploration(exp, "e", backend="numpy"),
        "the traces dominant_frequency needs in a chunk (1000 rows x 1 state variable x 1 node "
        "x 50 members)",
    )
    assert "a smaller chunk_size" in message
    exp.explorations["e"].chunk_size = 10
    assert execute.run_exploration(exp, "e", backend="numpy").data.shape == (50, 1, 1)


def test_chunks_fit_the_budget(monkeypatch):
    exp = sweep(keep=["dominant_frequency"], n=50)  # the whole trace of each member is held
    exploration = exp.explorations["e"]
    assert execute._chunk_size(exploration, exp, execute.DEFAULT_MEMORY_BUDGET) > 50
    monkeypatch.setenv(ENVIRONMENT, "100 kB")
    size = execute._chunk_size(exploration, exp, execute.DEFAULT_MEMORY_BUDGET)
    assert 1 <= size and size * (1000 + 1 + 8) * 8 <= 100_000  # whole trace + statistics


def test_chunks_count_the_delay_history():
    exp = network(n=4, length=300.0, speed=0.3, duration=5.0)  # 10^4 steps of history
    exp.explorations["e"] = Exploration(
        name="e",
        space=ExplorationAxis(parameter="coupling.a", explored_values=[0.01, 0.02]),
        keep=["mean"],
    )
    exploration = exp.explorations["e"]
    with_delays = execute._chunk_size(exploration, exp, 2**20)
    assert with_delays * (10**4 + 1) * 4 * 8 <= 2**20
    undelayed = network(n=4, length=0.0, duration=5.0)
    assert execute._chunk_size(exploration, undelayed, 2**20) > 100 * with_delays


def test_a_long_sweep_is_cut_so_that_the_progress_bar_moves(monkeypatch, caplog):
    monkeypatch.setenv("BRAINSPEC_NUM_THREADS", "1")
    monkeypatch.setattr(execute, "CHUNK_UPDATES", 64 * 1000)  # a block's 1000 steps x 1 state
    exp = sweep()  # 200 members, traces written into the result's buffer
    with caplog.at_level("INFO", logger="brainspec.explore.execute"):
        cut = execute.run_exploration(exp, "e", backend="numpy")
    assert any("in 4 chunks of up to 64" in r.getMessage() for r in caplog.records)
    exp.explorations["e"].chunk_size = 200
    whole = execute.run_exploration(exp, "e", backend="numpy")
    np.testing.assert_array_equal(cut.data.values, whole.data.values)
    monkeypatch.setattr(execute, "CHUNK_UPDATES", 10.0)  # never less than a block a chunk
    fresh = sweep()
    assert execute._chunk_size(fresh.explorations["e"], fresh, 2**30) == 64
    # on jax a chunk is one traced call (a new size compiles again): only memory cuts it, the
    # memory limit and half a GPU's memory, not the chunk budget
    assert execute._chunk_size(fresh.explorations["e"], fresh, 2**10, backend="jax") > 200
    monkeypatch.setenv(ENVIRONMENT, "80 kB")  # 1000 rows x 8 bytes a member
    assert execute._chunk_size(fresh.explorations["e"], fresh, 2**30, backend="JAX") == 10
    monkeypatch.delenv(ENVIRONMENT)
    from brainspec.backends import jax as jax_backend

    monkeypatch.setattr(jax_backend, "device_memory", lambda: 16_000)
    assert execute._chunk_size(fresh.explorations["e"], fresh, 2**30, backend="jax") == 2
