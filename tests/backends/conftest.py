"""Fixtures of the backend tests: the compiled backends, each checked against numpy."""

from __future__ import annotations

import importlib

import pytest

#: the backends that compile the generated kernel into loops over members
COMPILED = ("numba", "llvm")


@pytest.fixture(params=COMPILED)
def engine(request):
    """Each compiled backend module in turn."""
    return importlib.import_module(f"brainspec.backends.{request.param}")
