"""Conversions between brainspec's specifications and other simulators' objects.

:mod:`brainspec.interop.tvb` converts The Virtual Brain's models,
:mod:`brainspec.interop.tvb_network` its couplings and connectivities and
:mod:`brainspec.interop.tvb_simulator` a whole TVB ``Simulator`` (integrator,
noise, monitors, initial conditions); the schema's ``from_tvb``/``to_tvb`` methods
(``Dynamics.from_tvb``, ``Coupling.from_tvb``, ``Network.from_tvb``,
``SimulationExperiment.from_tvb`` and their ``to_tvb``) call them. tvb-library is imported
only when a conversion runs.

Examples
--------
>>> from brainspec.interop import dynamics_from_tvb
>>> from tvb.simulator import models
>>> dynamics_from_tvb(models.JansenRit()).name
'JansenRit'
"""

from brainspec.interop.tvb import dynamics_from_tvb, dynamics_to_tvb
from brainspec.interop.tvb_network import (
    coupling_from_tvb,
    coupling_to_tvb,
    network_from_tvb,
    network_to_tvb,
)
from brainspec.interop.tvb_simulator import experiment_from_tvb, experiment_to_tvb

__all__ = [
    "coupling_from_tvb",
    "coupling_to_tvb",
    "dynamics_from_tvb",
    "dynamics_to_tvb",
    "experiment_from_tvb",
    "experiment_to_tvb",
    "network_from_tvb",
    "network_to_tvb",
]
