"""The ground floors import only downward (see docs/architecture.md).

Every ``import`` of brainspec counts, at the top of a module, inside a function or under
``TYPE_CHECKING``: the schema is plain data, the symbolic layer reads it, the lowering turns it
into programs. What they do beyond that (run, analyse, plot, render, load) is wired by the facade,
:mod:`brainspec.api`.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import brainspec

SOURCE = Path(brainspec.__file__).parent

#: the modules below everything: errors, the memory budget, the version, the method tables
FOUNDATION = {"brainspec._version", "brainspec.errors", "brainspec.budget"}
TABLEAUX = "brainspec.integrators.tableaux"

#: each layer: its modules (a package or a module) and what they may import besides themselves
LAYERS = {
    "brainspec.schema": FOUNDATION | {TABLEAUX},
    "brainspec.symbolic": FOUNDATION | {"brainspec.schema"},
    "brainspec.lower": FOUNDATION | {"brainspec.schema", "brainspec.symbolic", TABLEAUX},
    "brainspec.integrators": {"brainspec.errors"},
}


def modules_of(layer: str) -> list[Path]:
    relative = Path(*layer.split(".")[1:])
    package = SOURCE / relative
    return sorted(package.rglob("*.py")) if package.is_dir() else [package.with_suffix(".py")]


def imported(path: Path) -> set[str]:
    """Every brainspec module ``path`` imports, wherever the import is."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return {name for name in names if name == "brainspec" or name.startswith("brainspec.")}


def within(name: str, allowed: set[str]) -> bool:
    return any(name == a or name.startswith(f"{a}.") for a in allowed)


@pytest.mark.parametrize("layer", LAYERS)
def test_a_layer_imports_only_downward(layer):
    allowed = LAYERS[layer] | {layer}
    upward = {
        f"{path.relative_to(SOURCE)}: {name}"
        for path in modules_of(layer)
        for name in imported(path)
        if not within(name, allowed)
    }
    assert not upward, "imports above the layer:\n" + "\n".join(sorted(upward))


def test_the_schema_still_does_everything_through_the_facade():
    from brainspec.schema.base import BEHAVIOUR

    methods = {
        "Dynamics": ["parsed", "scalar_form", "check_units", "render", "jacobian", "fixed_points",
                     "nullclines", "vector_field", "plot", "list_db", "from_db", "db_overview",
                     "from_yaml"],
        "SimulationExperiment": ["run", "render", "from_yaml"],
        "Network": ["from_matrices", "list_db", "from_db"],
        "Coupling": ["list_db", "from_db"],
    }  # fmt: skip
    expected = {f"{cls}.{name}" for cls, names in methods.items() for name in names}
    assert set(BEHAVIOUR) == expected
    assert all(f.__module__ == "brainspec.api" for f in BEHAVIOUR.values())
