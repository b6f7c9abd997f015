"""Shared fixtures."""

from __future__ import annotations

import importlib
import os

import pytest
from hypothesis import settings

from brainspec import Dynamics

# The same examples on every run: a clean clone (CI) has no example database, so random draws
# differ per run, and one draw in many of test_random_expressions_round_trip once made sympy
# take 22 GB (the worker was killed for memory). Property tests explore with
# HYPOTHESIS_PROFILE=explore.
settings.register_profile("deterministic", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "deterministic"))

#: the backends that compile the generated kernel into loops over members
COMPILED = ("numba", "llvm")


@pytest.fixture(params=COMPILED)
def engine(request):
    """Each compiled backend module in turn (each is checked against numpy)."""
    return importlib.import_module(f"brainspec.backends.{request.param}")


@pytest.fixture
def spring() -> Dynamics:
    """The workshop's undamped spring, exactly as the notebook writes it."""
    return Dynamics(
        name="SpringMass",
        description="Undamped spring-mass oscillator in first-order form.",
        state_variables={
            "x": {
                "description": "Displacement from equilibrium",
                "unit": "m",
                "equation": {"rhs": "v"},
                "initial_value": 2.0,
            },
            "v": {
                "description": "Velocity",
                "unit": "m_per_s",
                "equation": {"rhs": "-(k/m) * x"},
                "initial_value": 0.0,
            },
        },
        parameters={
            "k": {"description": "Spring stiffness", "unit": "N_per_m", "value": 0.0001},
            "m": {"description": "Mass", "unit": "kg", "value": 1.0},
        },
    )


@pytest.fixture
def damped_spring() -> Dynamics:
    """The workshop's damped and loaded spring."""
    return Dynamics(
        name="DampedLoadedSpringMass",
        description="Spring-mass oscillator with damping and a constant load.",
        state_variables={
            "x": {
                "description": "Displacement from equilibrium",
                "unit": "m",
                "equation": {"rhs": "v"},
                "initial_value": 2.0,
            },
            "v": {
                "description": "Velocity",
                "unit": "m_per_s",
                "equation": {"rhs": "-(k/m) * x - (c/m) * v + g_eff"},
                "initial_value": 0.0,
            },
        },
        parameters={
            "k": {"description": "Spring stiffness", "unit": "N_per_m", "value": 0.0001},
            "m": {"description": "Mass", "unit": "kg", "value": 1.0},
            "c": {"description": "Damping coefficient", "unit": "kg_per_s", "value": 0.006},
            "g_eff": {
                "description": "Constant effective load",
                "unit": "m_per_s2",
                "value": 0.00015,
            },
        },
    )
