"""brainspec: dynamical systems and whole-brain network models written as metadata.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> spring = Dynamics(
...     name="SpringMass",
...     state_variables={"x": {"equation": {"rhs": "v"}, "initial_value": 2.0},
...                      "v": {"equation": {"rhs": "-(k/m) * x"}}},
...     parameters={"k": {"value": 0.0001}, "m": {"value": 1.0}},
... )
>>> SimulationExperiment(dynamics=spring).dynamics is spring
True
"""

import brainspec.api  # noqa: F401  (the facade: what the schema's classes do beyond data)
from brainspec._version import __version__
from brainspec.errors import SimulationError, SpecError, UnitError
from brainspec.schema import Dynamics, SimulationExperiment

__all__ = [
    "Dynamics",
    "SimulationError",
    "SimulationExperiment",
    "SpecError",
    "UnitError",
    "__version__",
    "load_result",
]


def __getattr__(name: str):
    # load_result needs xarray: imported on first use, so `import brainspec` stays light
    if name == "load_result":
        from brainspec.results import load_result

        return load_result
    raise AttributeError(f"module 'brainspec' has no attribute {name!r}")
