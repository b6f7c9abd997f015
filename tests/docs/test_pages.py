"""Every fenced python block of the documentation (``docs/**/*.md``) and of the README runs.

A page's blocks run in order in one namespace (``__name__ == "__main__"``), in a temporary
directory, with matplotlib's Agg backend and ``BRAINSPEC_DOCS_QUICK=1`` in the environment
(pages whose science takes minutes read it to run a shortened version; the site's build runs
the full one). A block whose info string has ``title="not run`` (a SLURM cluster, TVB-O's
files) is only parsed. Pages in ``SCRIPT_PAGES`` start worker processes (a Dask LocalCluster):
their blocks are written to one script and run by a fresh interpreter, as a user would.

The reference pages must name every public name (``brainspec.__all__``,
``brainspec.schema.__all__``) and render every function and class of each subpackage's
``__all__``.
"""

from __future__ import annotations

import ast
import contextlib
import io
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
PAGES = [*sorted(p.relative_to(ROOT).as_posix() for p in DOCS.rglob("*.md")), "README.md"]
SCRIPT_PAGES = {"docs/clusters.md"}
FENCE = re.compile(r"^```(?P<info>[^`\n]*)\n(?P<body>.*?)^```[ \t]*$", re.M | re.S)


def python_blocks(text: str) -> list[tuple[int, str, bool]]:
    """``(line, source, runs)`` of each fenced python block (top level) of a page, in order."""
    blocks = []
    for match in FENCE.finditer(text):
        info = match["info"].strip()
        lang = info.split(maxsplit=1)[0].strip("{.") if info else ""
        if lang not in ("python", "py"):
            continue
        line = text.count("\n", 0, match.start()) + 2
        blocks.append((line, match["body"], 'title="not run' not in info))
    return blocks


def test_blocks_are_found():
    text = '# t\n\n```python exec="on"\nx = 1\n```\n\n```python title="not run: SLURM"\ny\n```\n'
    assert python_blocks(text) == [(4, "x = 1\n", True), (8, "y\n", False)]


@pytest.fixture
def registries():
    """The registries of one's own models and couplings, as they were before a page ran."""
    import brainspec.models
    import brainspec.network.couplings

    kept = [
        (r, dict(r))
        for r in (brainspec.models._REGISTERED, brainspec.network.couplings._REGISTERED)
    ]
    yield
    for registry, before in kept:
        registry.clear()
        registry.update(before)


@pytest.mark.parametrize("page", PAGES)
def test_page_runs(page, tmp_path, monkeypatch, registries):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    blocks = python_blocks((ROOT / page).read_text(encoding="utf-8"))
    for line, source, _ in blocks:
        ast.parse(source, filename=f"{page}:{line}")  # every block parses, run or not
    runnable = [(line, source) for line, source, runs in blocks if runs]
    if not runnable:
        return  # a page of prose (and of blocks only parsed)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("BRAINSPEC_DOCS_QUICK", "1")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    if page in SCRIPT_PAGES:
        script = tmp_path / "page.py"
        script.write_text("\n".join(source for _, source in runnable), encoding="utf-8")
        done = subprocess.run(
            [sys.executable, str(script)], capture_output=True, text=True, timeout=300
        )
        assert done.returncode == 0, done.stderr[-4000:]
        return
    namespace = {"__name__": "__main__"}
    try:
        for line, source in runnable:
            code = compile(source, f"{page}:{line}", "exec")
            with contextlib.redirect_stdout(io.StringIO()):
                exec(code, namespace)
    finally:
        plt.close("all")


def reference_targets() -> set[str]:
    names = set()
    for page in (DOCS / "reference").glob("*.md"):
        names |= set(re.findall(r"^::: ([\w.]+)", page.read_text(encoding="utf-8"), re.M))
    return names


def resolve(target: str):
    """The object a ``::: dotted.path`` entry documents (a module, or a name in one)."""
    import importlib

    parts = target.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for name in parts[cut:]:
            obj = getattr(obj, name)
        return obj
    raise ImportError(target)


def test_every_public_name_has_an_api_entry():
    """Each name of ``brainspec.__all__`` and ``brainspec.schema.__all__`` is documented by an
    entry of its own (``brainspec.load_result`` is documented where it lives,
    ``brainspec.results.load_result``: mkdocstrings reads source, and the package imports it
    lazily)."""
    import brainspec
    import brainspec.schema

    documented = {id(resolve(t)) for t in reference_targets()}
    public = [("brainspec", n) for n in brainspec.__all__ if n != "__version__"]  # a string
    public += [("brainspec.schema", n) for n in brainspec.schema.__all__]
    modules = {"brainspec": brainspec, "brainspec.schema": brainspec.schema}
    missing = [f"{m}.{n}" for m, n in public if id(getattr(modules[m], n)) not in documented]
    assert not missing, f"names without an API entry in docs/reference/: {missing}"


def subpackages(package) -> list:
    """``package`` and every package below it (griffe's static view, as mkdocstrings reads)."""
    found = [package]
    for member in package.members.values():
        if not member.is_alias and member.is_module and member.is_init_module:
            found += subpackages(member)
    return found


def public_callables(package) -> dict[str, str]:
    """The functions and classes a subpackage exports, by their canonical path: its
    ``__all__``, or where its ``__init__`` has none, its modules' (``brainspec.engine.run`` ...)."""
    if package.exports is not None:
        owners = [package]
    else:
        owners = [m for name, m in package.modules.items() if not name.startswith("_")]
    found = {}
    for owner in owners:
        for name in owner.exports or ():
            target = owner.members[name]
            if target.is_module and name in target.members:  # a function named as its module
                target = target.members[name]  # (``observe.fcd``): griffe sees the module
            target = target.final_target if target.is_alias else target
            if target.is_function or target.is_class:
                found[target.path] = f"{owner.path}.{name}"
    return found


def rendered_paths(griffe_root) -> set[str]:
    """The canonical paths of what the ``:::`` entries render: the object, and for a module
    the functions and classes of its ``__all__`` (a name that is a submodule renders as one)."""
    paths = set()
    for target in reference_targets():
        obj = (
            griffe_root[target.removeprefix("brainspec.")] if target != "brainspec" else griffe_root
        )
        obj = obj.final_target if obj.is_alias else obj
        paths.add(obj.path)
        if obj.is_module:
            for name in obj.exports or ():
                member = obj.members[name]
                member = member.final_target if member.is_alias else member
                if member.is_function or member.is_class:
                    paths.add(member.path)
    return paths


def test_every_subpackage_function_has_an_api_entry():
    """The functions and classes of each subpackage's ``__all__`` (of its modules' where the
    package has none) are rendered by an entry: their own, or their module's."""
    griffe = pytest.importorskip("griffe")
    root = griffe.load("brainspec", search_paths=[str(ROOT / "src")])
    rendered = rendered_paths(root)
    public = {}
    for package in subpackages(root)[1:]:  # brainspec itself: the test above
        public |= public_callables(package)
    missing = sorted(name for path, name in public.items() if path not in rendered)
    assert not missing, f"subpackage functions without an API entry in docs/reference/: {missing}"


def test_nav_lists_every_page():
    text = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    listed = set(re.findall(r":\s*([\w/.-]+\.md)\s*$", text, re.M))
    pages = {p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md")}
    assert pages == listed, (pages - listed, listed - pages)


def test_readme_points_to_the_site_and_keeps_its_first_commands():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    first = FENCE.search(text)["body"].splitlines()
    assert first[0].startswith("make demo ") and first[1].startswith("make test ")
    assert "make docs" in text and "build/docs/index.html" in text
