"""The typed specification: plain, validated data that users edit and that serialises losslessly.

Examples
--------
>>> from brainspec.schema import Exploration, ExplorationAxis, Range
>>> Range(lo=-5, hi=5).hi
5.0
"""

from brainspec.schema.base import SpecModel
from brainspec.schema.continuation import Continuation, TimeIntegration
from brainspec.schema.dynamics import (
    CouplingInput,
    DerivedParameter,
    DerivedVariable,
    Dynamics,
    Equation,
    Function,
    Parameter,
    Range,
    StateVariable,
)
from brainspec.schema.edges import EdgeList
from brainspec.schema.experiment import Integration, Noise, SimulationExperiment
from brainspec.schema.exploration import Exploration, ExplorationAxis
from brainspec.schema.network import Coupling, Network, Node, Stimulus
from brainspec.schema.observation import Observation
from brainspec.schema.optimization import FIC, FreeParameter, Optimization, Target

__all__ = [
    "FIC",
    "Continuation",
    "Coupling",
    "CouplingInput",
    "DerivedParameter",
    "DerivedVariable",
    "Dynamics",
    "EdgeList",
    "Equation",
    "Exploration",
    "ExplorationAxis",
    "FreeParameter",
    "Function",
    "Integration",
    "Network",
    "Node",
    "Noise",
    "Observation",
    "Optimization",
    "Parameter",
    "Range",
    "SimulationExperiment",
    "SpecModel",
    "StateVariable",
    "Stimulus",
    "Target",
    "TimeIntegration",
]
