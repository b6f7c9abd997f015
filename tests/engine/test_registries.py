"""Registries take names or objects: a backend object, an integration method object.

A backend is anything with ``NAME`` and ``simulate(plan)``; a new explicit Runge-Kutta method is
a ``Method`` with its tableau, which every backend then generates (checked here by its
convergence order and against numpy).
"""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.integrators.methods import Method, method, register
from brainspec.integrators.tableaux import Tableau
from brainspec.schema import Exploration, ExplorationAxis


@pytest.fixture(autouse=True)
def registry():
    """Each test leaves the method registry as it found it."""
    from brainspec.integrators import methods

    saved = dict(methods.METHODS), dict(methods._BY_LOWER)
    yield
    for live, kept in zip((methods.METHODS, methods._BY_LOWER), saved, strict=True):
        live.clear()
        live.update(kept)


#: Kutta's third-order method
KUTTA3 = Method(
    "Kutta3",
    tableau=Tableau(
        "Kutta3",
        3,
        ((), (F(1, 2),), (F(-1), F(2))),
        (F(1, 6), F(2, 3), F(1, 6)),
        (F(0), F(1, 2), F(1)),
    ),
)


def decay(dt: float, duration: float = 1.0, integration_method="Heun") -> SimulationExperiment:
    d = Dynamics(
        state_variables={"x": {"equation": "-a*x", "initial_value": 1.0}},
        parameters={"a": {"value": 1.0}},
    )
    exp = SimulationExperiment(dynamics=d)
    exp.integration.method = integration_method
    exp.integration.step_size, exp.integration.duration = dt, duration
    return exp


class Counting:
    """A backend object: numpy's, counting its runs."""

    NAME = "counting"

    def __init__(self):
        from brainspec.backends import numpy as numpy_backend

        self.real, self.runs = numpy_backend, 0

    def simulate(self, plan):
        self.runs += 1
        return self.real.simulate(plan)


def test_a_backend_object_runs_the_experiment_and_its_sweeps():
    backend = Counting()
    exp = decay(0.1)
    exp.explorations["a"] = Exploration(
        space=ExplorationAxis(parameter="a", explored_values=[0.5, 1, 1.5, 2, 2.5, 3]),
        chunk_size=2,
    )
    result = exp.run(backend)
    assert backend.runs == 1 + 3  # the integration, then three chunks
    np.testing.assert_array_equal(
        result.integration.data.values, decay(0.1).run("numpy").integration.data.values
    )
    assert result.integration.data.attrs["backend"] == "counting"


def test_a_backend_that_is_neither_name_nor_object_is_refused():
    with pytest.raises(SpecError, match="neither a name nor a backend object"):
        decay(0.1).run(object())


@pytest.mark.parametrize("backend", ["numpy", "numba", "llvm", "jax"])
def test_a_registered_tableau_runs_on_every_backend_with_its_order(backend):
    errors = []
    for dt in (0.1, 0.05, 0.025):
        final = decay(dt, integration_method=KUTTA3).run(backend).integration.data.values[-1, 0]
        errors.append(abs(final - np.exp(-1.0)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 3.0, atol=0.1)
    reference = decay(0.05, integration_method="Kutta3").run("numpy").integration.data.values
    got = decay(0.05, integration_method="kutta3").run(backend).integration.data.values
    np.testing.assert_allclose(got, reference, rtol=1e-12)


def test_a_method_object_is_written_by_name():
    exp = decay(0.1, integration_method=KUTTA3)
    assert exp.integration.method == "Kutta3"
    again = SimulationExperiment.from_yaml(exp.render("yaml"))
    assert again.integration.method == "Kutta3" and method("KUTTA3") == KUTTA3


@pytest.mark.parametrize(
    ("tableau", "message"),
    [
        (Tableau("Implicit", 1, ((F(1),),), (F(1),), (F(1),)), "row 0 of a has 1 entries"),
        (Tableau("BadC", 2, ((), (F(1),)), (F(1, 2), F(1, 2)), (F(0), F(1, 2))), "c\\[1\\]"),
        (Tableau("BadB", 2, ((), (F(1),)), (F(1, 2), F(1, 4)), (F(0), F(1))), "sum to 3/4"),
        (Tableau("Short", 2, ((),), (F(1, 2), F(1, 2)), (F(0), F(1))), "one entry per stage"),
    ],
)
def test_an_inconsistent_tableau_is_refused(tableau, message):
    with pytest.raises(SpecError, match=message):
        register(Method(tableau.name, tableau=tableau))
    with pytest.raises(SpecError, match="unknown integration method"):
        method(tableau.name)


def test_a_taken_name_is_refused():
    other = Tableau("Heun", 1, ((),), (F(1),), (F(0),))
    with pytest.raises(SpecError, match="'Heun' exists already"):
        register(Method("heun", tableau=other))


def test_the_kernel_key_holds_the_tableau():
    """Two definitions under one name (a registry reset in a notebook) never share a kernel."""
    from brainspec.engine.run import make_plan
    from brainspec.integrators import methods

    first = make_plan(decay(0.1, integration_method=KUTTA3)).kernel.key
    del methods.METHODS["Kutta3"], methods._BY_LOWER["kutta3"]
    ralston = Tableau(
        "Kutta3", 3, ((), (F(1, 2),), (F(0), F(3, 4))), (F(2, 9), F(1, 3), F(4, 9)),
        (F(0), F(1, 2), F(3, 4)),
    )  # fmt: skip
    second = make_plan(decay(0.1, integration_method=Method("Kutta3", tableau=ralston))).kernel.key
    assert first != second
