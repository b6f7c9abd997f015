"""``Network(delays="interpolate")``: delayed reads by linear interpolation, on every backend.

With ``d = length / speed / dt``, ``k = floor(d)`` and ``f = d - k``, an edge reads
``(1 - f) * x(n - k) + f * x(n - k - 1)``; checked against a plain loop, across backends,
against rounding where ``d`` is whole, and for continuity in the conduction speed.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.backends.loops import driver
from brainspec.backends.registry import available
from brainspec.engine.run import make_plan
from brainspec.schema import Coupling, Network, Noise

BACKENDS = [b for b in ("numpy", "numba", "jax", "llvm") if b in available()]
TIGHT = {"rtol": 1e-12, "atol": 1e-12}

W = np.array(
    [[0.0, 0.5, 0.2, 0.0], [0.3, 0.0, 0.0, 0.7], [0.0, 1.0, 0.0, 0.4], [0.6, 0.0, 0.2, 0.0]]
)
#: tract lengths (mm) whose delays at 2.9 mm/ms and dt 0.25 are no whole numbers of steps
L = np.array(
    [[0.0, 5.3, 7.9, 0.0], [3.1, 0.0, 0.0, 1.7], [0.0, 12.2, 0.0, 0.35], [9.4, 0.0, 4.45, 0.0]]
)
#: lengths whose delays at 3 mm/ms and dt 0.25 are whole numbers of steps (exact in floats)
WHOLE = np.array(
    [[0.0, 6.0, 9.0, 0.0], [3.0, 0.0, 0.0, 1.5], [0.0, 12.0, 0.0, 0.0], [7.5, 0.0, 4.5, 0.0]]
)
DT, STEPS = 0.25, 160
OMEGA = np.array([1.0, 1.3, 0.7, 0.9])


def experiment(lengths=L, speed=2.9, delays="interpolate", method="Heun", random=False):
    """Four damped oscillators, ``x`` sent along the edges, ``c_i = 0.8 tanh(sum_j w_ij
    (x_j(t - d_ij) - x_i))``."""
    d = Dynamics(
        state_variables={
            "x": {"equation": "y", "initial_value": 1.0, "coupling_variable": True,
                  "domain": {"lo": -1.0, "hi": 1.0}},
            "y": {"equation": "-w**2*x - 0.1*y + c", "initial_value": 0.0,
                  "domain": {"lo": -0.5, "hi": 0.5}},
        },
        parameters={"w": {"value": OMEGA.tolist()}},
        coupling_inputs={"c": {}},
    )  # fmt: skip
    net = Network(weights=W.tolist(), lengths=lengths.tolist(), delays=delays)
    net.parameters["conduction_speed"].value = speed
    exp = SimulationExperiment(
        dynamics=d,
        network=net,
        coupling=Coupling(
            pre_expression="x_j - x_i", post_expression="a*tanh(gx)",
            parameters={"a": {"value": 0.8}},
        ),
    )  # fmt: skip
    integ = exp.integration
    integ.method, integ.step_size, integ.duration = method, DT, STEPS * DT
    if random:
        integ.initial_conditions, integ.seed = "random", 11
    return exp


def reference(exp, x0, y0, history=None):
    """A plain loop: the history of ``x`` as a list, each edge read by interpolation between
    the steps ``floor(d)`` and ``floor(d) + 1`` back; before step 0 the initial state, or the
    drawn ``history`` (ring layout: step ``-m`` at row ``-m % horizon``)."""
    speed = exp.network.conduction_speed
    method = exp.integration.method
    x, y = x0.copy(), y0.copy()
    past = [x.copy()]  # past[m] = x at step m

    def read(m, j):
        if m >= 0:
            return past[m][j]
        return x0[j] if history is None else history[m % history.shape[0], 0, j, 0]

    def delayed(n, i, j):
        d = L_USED[i, j] / speed / DT
        k = math.floor(d)
        f = d - k
        return (1 - f) * read(n - k, j) + f * read(n - k - 1, j)

    def field(x, y, c):
        return y, -(OMEGA**2) * x - 0.1 * y + c

    L_USED = np.asarray(exp.network.lengths)
    rows = []
    for n in range(STEPS):
        c = np.array(
            [
                0.8 * math.tanh(sum(W[i, j] * (delayed(n, i, j) - x[i]) for j in range(4)
                                    if W[i, j]))
                for i in range(4)
            ]
        )  # fmt: skip
        fx, fy = field(x, y, c)
        if method == "Euler":
            x, y = x + DT * fx, y + DT * fy
        else:  # Heun, the coupling held over both stages
            gx, gy = field(x + DT * fx, y + DT * fy, c)
            x, y = x + DT / 2 * (fx + gx), y + DT / 2 * (fy + gy)
        past.append(x.copy())
        rows.append(np.stack([x, y]))
    return np.array(rows)


def final_x(speed: float, delays: str, backend: str = "llvm") -> float:
    """The scalar the continuity checks follow: node 0's ``x`` at the end of the run."""
    data = experiment(speed=speed, delays=delays).run(backend).integration.data
    return float(data.values[-1, 0, 0])


def test_the_plan_holds_floor_and_fraction_and_one_more_step_of_history():
    plan = make_plan(experiment())
    net = plan.network
    d = L[net.targets, net.sources] / 2.9 / DT
    np.testing.assert_array_equal(net.delays[:, 0], np.floor(d))
    np.testing.assert_allclose(net.fractions[:, 0], d - np.floor(d), rtol=0, atol=1e-15)
    assert ((0 < net.fractions) & (net.fractions < 1)).all()
    assert net.horizon == int(np.floor(d).max()) + 2 == 18
    rounded = make_plan(experiment(delays="round"))
    assert rounded.network.fractions is None and rounded.network.horizon == 18
    assert plan.kernel.delays == "interpolate" and rounded.kernel.delays == "round"
    assert plan.kernel.key != rounded.kernel.key  # every compile cache keeps them apart


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("method", ["Euler", "Heun"])
def test_every_backend_equals_the_hand_written_loop(backend, method):
    exp = experiment(method=method)
    data = exp.run(backend).integration.data.values
    np.testing.assert_allclose(data, reference(exp, np.ones(4), np.zeros(4)), **TIGHT)


def test_the_backends_agree_with_noise():
    exp = experiment()
    exp.integration.noise = Noise(intensity={"y": 0.05}, seed=3)
    runs = {b: exp.run(b).integration.data.values for b in BACKENDS}
    for backend in BACKENDS:
        np.testing.assert_allclose(runs[backend], runs["numpy"], **TIGHT)
    exp.integration.noise = None  # the noise is there
    assert np.abs(exp.run("numpy").integration.data.values - runs["numpy"]).max() > 1e-3


@pytest.mark.parametrize("random", [False, True])
def test_whole_delays_read_exactly_as_rounding(random):
    plan = make_plan(experiment(lengths=WHOLE, speed=3.0, random=random))
    assert (plan.network.fractions == 0).all()
    for backend in BACKENDS:
        runs = [
            experiment(lengths=WHOLE, speed=3.0, delays=mode, random=random)
            .run(backend)
            .integration.data.values
            for mode in ("interpolate", "round")
        ]
        np.testing.assert_array_equal(runs[0], runs[1])
    # and not so for delays between steps
    runs = [experiment(delays=mode).run("llvm").integration.data.values for mode in
            ("interpolate", "round")]  # fmt: skip
    assert np.abs(runs[0] - runs[1]).max() > 1e-3


def test_random_initial_conditions_draw_the_extra_row_of_history():
    exp = experiment(random=True)
    plan = make_plan(exp)
    horizon = plan.network.horizon
    assert plan.history.shape == (horizon, 1, 4, 1)
    rows = plan.history[-np.arange(horizon) % horizon, 0, :, 0]  # steps 0, -1, ..., -(h - 1)
    np.testing.assert_array_equal(rows[0], plan.x0[0, :, 0])
    assert len({tuple(r) for r in rows.tolist()}) == horizon  # every step its own draw
    assert ((-1.0 <= rows) & (rows <= 1.0)).all()
    # the longest edge reads the oldest row: a run from another value there differs
    expected = reference(exp, plan.x0[0, :, 0], plan.x0[1, :, 0], plan.history)
    for backend in BACKENDS:
        np.testing.assert_allclose(exp.run(backend).integration.data.values, expected, **TIGHT)
    oldest = plan.history.copy()
    oldest[-(horizon - 1) % horizon] += 0.5
    other = reference(exp, plan.x0[0, :, 0], plan.x0[1, :, 0], oldest)
    assert np.abs(other - expected).max() > 1e-6


def test_the_final_state_is_continuous_in_the_conduction_speed():
    # at 2.9 mm/ms every fraction is at least 0.02 from a whole step: the run is smooth there
    speed, h = 2.9, 1e-4
    slopes = []
    for step in (h, h / 2):
        up, down = final_x(speed + step, "interpolate"), final_x(speed - step, "interpolate")
        slopes.append((up - down) / (2 * step))
    assert abs(slopes[0]) > 1e-3
    assert abs(slopes[0] - slopes[1]) < 1e-4 * abs(slopes[0])  # central differences, O(h^2)
    # where an edge's delay crosses a half step rounding jumps, interpolation does not
    d = L[2, 1] / DT  # the edge 1 -> 2 at speed v: d / v steps
    crossing = d / (int(d / speed) + 0.5)  # d / v = k + 1/2
    eps = 1e-7
    jumps = {
        mode: abs(final_x(crossing * (1 + eps), mode) - final_x(crossing * (1 - eps), mode))
        for mode in ("round", "interpolate")
    }
    assert jumps["round"] > 1e-4
    assert jumps["interpolate"] < 100 * eps * crossing * abs(slopes[0]) + 1e-12


@pytest.mark.parametrize("backend", [b for b in ("numpy", "llvm") if b in BACKENDS])
def test_a_sweep_over_the_speed_interpolates_per_member(backend):
    from brainspec.schema import Exploration, ExplorationAxis

    exp = experiment()
    speeds = [2.3, 2.9, 4.1]  # a member's delays and fractions are its own
    exp.explorations["v"] = Exploration(
        space=ExplorationAxis(parameter="network.conduction_speed", explored_values=speeds)
    )
    sweep = exp.run(backend).explorations["v"].data
    for v in speeds:
        expected = experiment(speed=v).run(backend).integration.data.values
        got = sweep.sel({"network.conduction_speed": v}).values
        np.testing.assert_allclose(got, expected, **TIGHT)


def test_the_compiled_driver_reads_fractions_only_when_it_interpolates():
    interpolated = driver(make_plan(experiment()).kernel, "integrate_network")
    rounded = driver(make_plan(experiment(delays="round")).kernel, "integrate_network")
    assert "fractions" in interpolated.arguments and "fractions[_e, _b]" in interpolated.body
    assert "fractions" not in rounded.arguments and "fractions" not in rounded.body
    assert "_prev" not in rounded.body


def test_yaml_keeps_interpolate_and_says_nothing_for_rounding():
    exp = experiment()
    text = exp.render("yaml")
    assert "delays: interpolate" in text
    back = SimulationExperiment.from_yaml(text)
    assert back.network.delays == "interpolate" and back.render("yaml") == text
    assert "delays:" not in experiment(delays="round").render("yaml")
    with pytest.raises(SpecError, match=r"Network.delays: input should be 'round' or"):
        Network(delays="nearest")


def test_tvb_refuses_or_warns():
    exp = experiment()
    with pytest.raises(SpecError, match=r"(?s)network.delays is 'interpolate'.*rounds.*hint"):
        exp.to_tvb()
    with pytest.warns(UserWarning, match="TVB rounds every delay"):
        exp.network.to_tvb()
    with pytest.warns(UserWarning, match="TVB-O's simulations on TVB round"):
        text = exp.render("tvbo")
    assert SimulationExperiment.from_yaml(text).network.delays == "interpolate"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        experiment(delays="round").network.to_tvb()  # rounding converts without a word


def test_jax_differentiates_the_read_in_the_conduction_speed():
    """The jax path traces the fractions: ``d(final x)/d(speed)`` by ``jax.grad`` through the
    scan, against central differences of whole runs on another backend."""
    import jax
    import jax.numpy as jnp

    from brainspec.backends import jax as jax_backend
    from brainspec.backends.array_network import initial_history

    plan = make_plan(experiment())
    scan = jax_backend._network_scan(plan.kernel)
    with jax_backend.x64():
        net = jax_backend._network_arrays(plan)
        lengths = jnp.asarray(L[plan.network.targets, plan.network.sources])[:, None]
        start = [jnp.asarray(a) for a in (plan.x0, plan.params, plan.inputs)]
        H, noise = jnp.asarray(initial_history(plan)), jnp.zeros((STEPS, 0, 4, 1))

        def final(speed):
            d = lengths / speed / DT
            k = jax.lax.stop_gradient(jnp.floor(d))
            arrays = dict(net, delays=k.astype(jnp.int64), fractions=d - k)
            X, _, _ = scan(start[0], *start[1:], noise, H, 0, DT, arrays, record=False)
            return X[0, 0, 0]

        assert float(final(2.9)) == pytest.approx(final_x(2.9, "interpolate"), abs=1e-12)
        slope = float(jax.grad(final)(2.9))
    h = 1e-4
    fd = (final_x(2.9 + h, "interpolate") - final_x(2.9 - h, "interpolate")) / (2 * h)
    assert abs(slope) > 1e-3 and slope == pytest.approx(fd, rel=1e-6)
