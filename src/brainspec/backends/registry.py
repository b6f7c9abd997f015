"""Backends by name: ``numpy`` (reference), ``numba`` (compiled CPU loops), ``jax`` (GPU, vmap)
and ``llvm`` (the same loops written as LLVM IR and compiled by llvmlite in tens of
milliseconds, where numba takes about a second).

A backend is an object with a ``NAME`` and ``simulate(plan) -> trace`` (each module here is
one; :class:`Backend`); Python callers may pass such an object wherever a backend name goes
(``experiment.run(backend=...)``), e.g. to instrument or replace a backend.

``"auto"`` picks llvm when llvmlite is installed, else numba, else jax, and numpy for small
jobs (no compilation to wait for) and where nothing else is installed. The result's attrs say
which ran. The line between small and large is where a compilation costs about what a run on
numpy would: numpy steps a single member in Python floats at roughly 1.3 microseconds per state
update, so :data:`SMALL_JOB` updates take it about llvm's compile of a single member's driver
(0.1 s), and :data:`SMALL_NUMBA_JOB` a fraction of numba's first compile (about a second, then
kept in its disk cache).

Examples
--------
>>> get_backend("numpy").NAME
'numpy'
>>> get_backend("fortran")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown backend 'fortran'
  hint: choose one of auto, numpy, numba, jax, llvm
"""

from __future__ import annotations

import functools
import importlib
import importlib.util
from typing import Protocol

import numpy as np

from brainspec.errors import SpecError
from brainspec.integrators.methods import method

__all__ = ["BACKENDS", "SMALL_JOB", "SMALL_NUMBA_JOB", "Backend", "available", "get_backend"]

BACKENDS = ("numpy", "numba", "jax", "llvm")
#: the library each backend needs
_LIBRARIES = {"numpy": "numpy", "numba": "numba", "jax": "jax", "llvm": "llvmlite"}
#: below this many state updates (steps x states x nodes x members), auto picks numpy over llvm
SMALL_JOB = 50_000
#: ... and over numba (where llvmlite is missing)
SMALL_NUMBA_JOB = 200_000


class Backend(Protocol):
    """What the engine needs of a backend: its name, and a run of a
    :class:`~brainspec.lower.plan.RunPlan` into a trace ``(n_records, n_states, n_nodes,
    n_batch)``. Compiled backends also offer ``simulate_stats`` and ``render_source``."""

    NAME: str

    def simulate(self, plan) -> np.ndarray: ...


@functools.lru_cache(maxsize=1)
def available() -> tuple[str, ...]:
    """The backends whose libraries are installed (looked up once per process: ``auto``
    asks on every run)."""
    return tuple(b for b in BACKENDS if importlib.util.find_spec(_LIBRARIES[b]) is not None)


def get_backend(name: str | Backend = "auto", *, plan=None, adaptive: str | None = None):
    """The backend module for ``name`` (``"auto"`` chooses by the size of ``plan``; for an
    adaptive method, the first installed of the backends that solve it: numpy's scipy solvers,
    or jax's diffrax for ``tsit5``), or ``name`` itself when it is a :class:`Backend` object.

    >>> import brainspec.backends.numpy as numpy_backend
    >>> get_backend(numpy_backend) is numpy_backend
    True
    >>> get_backend(42)
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: backend 42 is neither a name nor a backend object
      hint: give one of auto, numpy, numba, jax, llvm, or an object with NAME and simulate(plan)
    """
    if not isinstance(name, str) and name is not None:
        if isinstance(getattr(name, "NAME", None), str) and callable(
            getattr(name, "simulate", None)
        ):
            return name
        raise SpecError(
            f"backend {name!r} is neither a name nor a backend object",
            hint="give one of auto, " + ", ".join(BACKENDS) + ", or an object with NAME and "
            "simulate(plan)",
        )
    key = (name or "auto").lower()
    if key == "auto":
        installed = available()
        work = 0 if plan is None else plan.n_steps * plan.x0.size
        if adaptive:
            solvers = method(adaptive).solvers
            key = next((b for b in solvers if b in installed), solvers[0])
        elif "llvm" in installed:
            key = "llvm" if work >= SMALL_JOB else "numpy"
        elif work < SMALL_NUMBA_JOB:
            key = "numpy"
        else:
            key = next((b for b in ("numba", "jax") if b in installed), "numpy")
    if key not in BACKENDS:
        raise SpecError(
            f"unknown backend '{name}'", hint="choose one of auto, " + ", ".join(BACKENDS)
        )
    if key not in available():
        raise SpecError(
            f"backend '{key}' is not installed",
            hint=f"pip install 'brainspec[{key}]' or choose one of " + ", ".join(available()),
        )
    return importlib.import_module(f"brainspec.backends.{key}")
