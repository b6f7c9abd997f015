"""brainspec's parts import only downward (see docs/architecture.md).

Every ``import`` of brainspec counts: at the top of a module, inside a function or under
``TYPE_CHECKING``. A part is a package (``brainspec.schema``) or a top-level module
(``brainspec.runner``); :data:`ORDER` lists them from the ground floor up, and each may import
only the parts before it. What the schema's classes and the results do beyond data (run,
analyse, plot, render, load) is wired by the facade, :mod:`brainspec.api`, near the top.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import brainspec

SOURCE = Path(brainspec.__file__).parent

#: the parts of brainspec, from the ground floor up (docs/architecture.md draws the same picture)
ORDER = [
    "errors", "_version", "budget", "cache",  # leaves
    "integrators",  # the method tableaux
    "schema",  # plain, validated data
    "symbolic", "io",  # equations parsed; YAML read and written
    "lower",  # programs, kernels, run plans
    "results",  # labelled results and their files
    "network", "models",  # connectomes and couplings; the model database
    "backends",  # numpy, numba, llvm, jax
    "engine",  # one integration: plan, backend, trace
    "observe", "render", "explore", "analysis",  # what is computed from runs and models
    "datasets",  # empirical data (SC, BOLD, FC) to compare runs with
    "optimize",  # fitting: searches whose generations run as explorations
    "archive",  # whole results in files (NetCDF groups, Zarr) and back
    "interop",  # other simulators' objects (TVB's) in and out
    "runner",  # a whole experiment
    "plot",  # figures
    "api",  # the facade
    "cli", "__init__",  # entry points
]  # fmt: skip


def part_of(path: Path) -> str:
    """``schema`` for ``schema/base.py``, ``runner`` for ``runner.py``."""
    return path.relative_to(SOURCE).with_suffix("").parts[0]


def imported_parts(path: Path) -> dict[str, int]:
    """The parts of brainspec that ``path`` imports, each with the line of its first import."""
    found: dict[str, int] = {}
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        else:
            continue
        for name in names:
            if name.startswith("brainspec."):
                found.setdefault(name.split(".")[1], node.lineno)
    return found


def test_every_part_is_in_the_order():
    parts = {part_of(path) for path in SOURCE.rglob("*.py")}
    assert parts == set(ORDER)


@pytest.mark.parametrize("part", ORDER)
def test_a_part_imports_only_parts_below_it(part):
    below = set(ORDER[: ORDER.index(part)]) | {part}
    upward = [
        f"{path.relative_to(SOURCE)}:{line} imports brainspec.{name}"
        for path in sorted(SOURCE.rglob("*.py"))
        if part_of(path) == part
        for name, line in imported_parts(path).items()
        if name not in below
    ]
    assert not upward, "\n".join(upward)


def test_the_specification_and_result_classes_act_through_the_facade():
    from brainspec.schema.base import BEHAVIOUR

    methods = {
        "Dynamics": ["parsed", "scalar_form", "check_units", "check_run_units", "render", "jacobian", "fixed_points",
                     "nullclines", "vector_field", "plot", "list_db", "from_db", "db_overview",
                     "from_yaml", "from_tvb", "to_tvb"],
        "SimulationExperiment": ["run", "estimate", "render", "from_yaml", "from_tvb", "to_tvb", "time_unit"],
        "Network": ["from_matrices", "list_db", "from_db", "from_tvb", "to_tvb"],
        "Coupling": ["list_db", "from_db", "from_tvb", "to_tvb", "from_yaml"],
        "Continuation": ["from_yaml"],
        "FIC": ["tune"],
        "Observation": ["kind"],
        "IntegrationResult": ["plot"],
        "ExplorationResult": ["plot"],
        "ContinuationResult": ["plot"],
        "OptimizationResult": ["plot"],
        "ExperimentResult": ["save"],
        "ObservationResult": ["plot"],
    }  # fmt: skip
    expected = {f"{cls}.{name}" for cls, names in methods.items() for name in names}
    expected.add("load_result")  # a function of brainspec.results
    assert set(BEHAVIOUR) == expected
    assert all(f.__module__ == "brainspec.api" for f in BEHAVIOUR.values())
