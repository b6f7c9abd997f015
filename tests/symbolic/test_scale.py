"""Units with scale: a model's time unit, quantities converted into one system, the report."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, UnitError
from brainspec.schema import Network
from brainspec.symbolic.run_time import run_time
from brainspec.symbolic.scale import model_time_unit, scaled_model


def _leak(tau: float, unit: str, **extra) -> Dynamics:
    return Dynamics(
        name="Leak",
        state_variables={"V": {"unit": "mV", "equation": "(E - V)/tau", "initial_value": -70.0}},
        parameters={"tau": {"value": tau, "unit": unit}, "E": {"value": -50.0, "unit": "mV"}},
        **extra,
    )


def _run(dynamics: Dynamics, duration=50.0, dt=0.1, **options) -> np.ndarray:
    exp = SimulationExperiment(dynamics=dynamics)
    exp.integration.duration, exp.integration.step_size = duration, dt
    return exp.run("numpy", **options).integration.data


def test_a_time_constant_in_seconds_acts_as_the_same_in_ms():
    ms = _run(_leak(10.0, "ms"))
    for tau, unit in ((0.01, "s"), (10000.0, "us")):
        other = _run(_leak(tau, unit, time_unit="ms"))
        np.testing.assert_allclose(other.values, ms.values, rtol=1e-12, atol=0)


def test_jansen_rit_with_its_rates_in_hertz_equals_the_database_model():
    reference = Dynamics.from_db("JansenRit")
    hertz = Dynamics.from_db("JansenRit")
    for name in ("a", "b"):  # 0.1 /ms and 0.05 /ms as 100 Hz and 50 Hz
        hertz.parameters[name].value = reference.parameters[name].value * 1000.0
        hertz.parameters[name].unit = "Hz"
    report = hertz.check_units()
    assert list(report) == [] and report.time_unit == "ms" and report.conversions
    np.testing.assert_allclose(
        _run(hertz, 200.0, 0.1).values, _run(reference, 200.0, 0.1).values, rtol=1e-12, atol=1e-12
    )


def test_consistent_models_are_lowered_from_the_very_same_expressions():
    jr = Dynamics.from_db("JansenRit")
    scaled = scaled_model(jr).parsed
    assert scaled.equations == jr.scalar_form().equations
    assert scaled_model(jr).report.conversions == []


def test_the_time_unit_is_declared_or_inferred_from_the_equations():
    assert model_time_unit(Dynamics.from_db("SpringMass")) == "s"
    assert model_time_unit(Dynamics.from_db("ReducedWongWang")) == "ms"  # 1/kHz is a ms
    assert model_time_unit(Dynamics.from_db("Generic2dOscillator")) is None  # no units
    assert model_time_unit(_leak(10.0, "ms", time_unit="s")) == "s"
    report = _leak(10.0, "ms").check_units()
    assert report.time_unit == "ms" and report.time_unit_from == "equations"
    assert _leak(10.0, "ms", time_unit="s").check_units().time_unit_from == "declared"


def test_the_springs_time_axis_is_in_seconds_with_the_notebooks_numbers(spring):
    data = _run(spring, 900.0, 1.0)
    assert data.time.attrs["units"] == "s"
    assert data.time.values[[0, -1]].tolist() == [1.0, 900.0]
    np.testing.assert_allclose(data.values[0], [1.99990000e00, -2.00000000e-04], rtol=1e-8)
    np.testing.assert_allclose(data.values[-1], [-1.82238619e00, -8.23964557e-03], rtol=1e-8)


def test_durations_given_in_another_time_scale_are_converted():
    jr = Dynamics.from_db("JansenRit")
    ms = _run(jr, 100.0, 0.1)
    exp = SimulationExperiment(dynamics=jr)
    exp.integration.time_scale = "s"
    exp.integration.duration, exp.integration.step_size = 0.1, 0.0001
    assert run_time(exp).factor == 1000.0
    seconds = exp.run("numpy").integration.data
    assert seconds.time.attrs["units"] == "ms"  # the run is in the model's time
    np.testing.assert_allclose(seconds.time.values, ms.time.values, rtol=1e-12)
    np.testing.assert_allclose(seconds.values, ms.values, rtol=1e-12, atol=1e-12)


def test_a_model_without_units_runs_in_the_experiments_time_scale():
    d = Dynamics(state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
    exp = SimulationExperiment(dynamics=d)
    exp.integration.time_scale = "s"
    exp.integration.duration, exp.integration.step_size = 1.0, 0.1
    data = exp.run("numpy").integration.data
    assert data.time.attrs["units"] == "s" and data.sizes["time"] == 10
    assert d.check_units().unchecked == ["state variable 'x'"]


def test_a_dimension_mismatch_is_refused_in_the_users_units():
    wrong = Dynamics(
        name="Leak",
        state_variables={"V": {"unit": "mV", "equation": "E - V"}},
        parameters={"tau": {"value": 10.0, "unit": "ms"}, "E": {"value": -50.0, "unit": "mV"}},
        time_unit="ms",
    )
    message = "rhs of V is in mV but dV/dt is in mV/ms (is a division by tau missing?)"
    with pytest.raises(UnitError, match=re.escape(message)):
        _run(wrong)
    with pytest.raises(UnitError, match="units='warn'"):
        wrong.validate()
    with pytest.warns(UserWarning, match="unit problems"):
        assert _run(wrong, units="warn").sizes["time"] == 500
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _run(wrong, units="off")
        wrong.validate(units="off")


def test_disagreeing_terms_are_named_with_their_units():
    d = Dynamics(
        state_variables={"V": {"unit": "mV", "equation": "(E - I)/tau"}},
        parameters={
            "tau": {"value": 10.0, "unit": "ms"},
            "E": {"value": -50.0, "unit": "mV"},
            "I": {"value": 1.0, "unit": "nA"},
        },
    )
    (problem,) = d.check_units()
    assert problem == "state variable 'V': terms of 'E - I' disagree: mV ('E') vs nA ('-I')"


def test_quantities_without_a_unit_are_listed_as_unchecked():
    jr = Dynamics.from_db("JansenRit")
    report = jr.check_units()
    without = [f"parameter '{n}'" for n, p in jr.parameters.items() if p.unit is None]
    without += [f"coupling input '{n}'" for n, c in jr.coupling_inputs.items() if c.unit is None]
    assert list(report) == [] and without
    assert set(without) <= set(report.unchecked)


def test_delays_follow_the_conduction_speeds_unit():
    weights = [[0.0, 1.0], [1.0, 0.0]]
    lengths = [[0.0, 30.0], [30.0, 0.0]]

    def delays(speed, unit):
        exp = SimulationExperiment(
            dynamics="Generic2dOscillator",
            network=Network.from_matrices(weights, lengths, conduction_speed=speed),
            coupling="Linear",
        )
        exp.network.parameters["conduction_speed"].unit = unit
        exp.integration.duration, exp.integration.step_size = 20.0, 0.1
        from brainspec.engine.run import make_plan

        return make_plan(exp).network.delays

    np.testing.assert_array_equal(delays(3.0, "m/s"), delays(3.0, "mm_per_ms"))  # 3 m/s = 3 mm/ms
    np.testing.assert_array_equal(delays(3000.0, "mm/s"), delays(3.0, "mm_per_ms"))
    assert int(delays(3.0, "mm_per_ms").max()) == 100  # 30 mm / 3 mm/ms = 10 ms = 100 steps


def test_a_model_without_units_runs_without_loading_pint():
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from brainspec import SimulationExperiment\n"
        "from brainspec.schema import Network\n"
        "e = SimulationExperiment(dynamics='Generic2dOscillator', coupling='Linear',\n"
        "    network=Network.from_matrices([[0, 1], [1, 0]], [[0, 30], [30, 0]]))\n"
        "e.integration.duration, e.integration.step_size = 10.0, 0.1\n"
        "assert e.run('numpy').integration.data.time.attrs['units'] == 'ms'\n"
        "report = e.dynamics.check_units()\n"
        "assert list(report) == [] and report.time_unit is None and report.unchecked\n"
        "assert 'pint' not in sys.modules, 'pint loaded for a model without units'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
