"""The model gallery (``docs/gallery/generate.py``, an mkdocs hook): a page per database model.

The site's build renders every model's figures (``make docs``); here one model's page is made,
and the gallery's index and navigation are checked to name every database model.
"""

from __future__ import annotations

import importlib.util
import re
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[2]
GENERATOR = ROOT / "docs" / "gallery" / "generate.py"


@pytest.fixture(scope="module")
def gallery():
    spec = importlib.util.spec_from_file_location("gallery_generate", GENERATOR)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # as mkdocs loads a hook (its dataclasses need it)
    spec.loader.exec_module(module)
    yield module
    sys.modules.pop(spec.name, None)


@pytest.fixture(scope="module")
def database():
    from brainspec import Dynamics

    return Dynamics.list_db()


def test_the_site_runs_the_generator():
    text = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    assert re.search(r"^hooks:\s*\n\s*- docs/gallery/generate\.py\s*$", text, re.M)
    assert not list((ROOT / "docs" / "gallery").glob("*.md"))  # generated, never committed


def test_one_page_per_database_model(gallery, database):
    config = SimpleNamespace(nav=[{"Home": "index.md"}, {"API reference": []}])
    gallery.on_config(config)
    assert list(config.nav[1]) == ["Model gallery"]  # before the API reference
    entries = config.nav[1]["Model gallery"]
    assert entries[0] == {"Overview": "gallery/index.md"}
    pages = [p for section in entries[1:] for e in next(iter(section.values())) for p in e.values()]
    assert sorted(pages) == sorted(f"gallery/{name}.md" for name in database)
    assert len(pages) == len(set(pages)) == len(database)
    index = gallery.index_page()
    assert sorted(re.findall(r"^- \[(\w+)\]\(\1\.md\)", index, re.M)) == sorted(database)
    for name in database:  # every model has a run for its figures
        run = gallery.run_of(__import__("brainspec").Dynamics.from_db(name))
        assert run.duration > 0 and 0 < run.dt <= run.duration


def test_a_model_page_is_made_quickly(gallery):
    begin = time.perf_counter()
    text, pngs = gallery.model_page("VanDerPol")
    assert time.perf_counter() - begin < 30.0
    assert text.startswith("# VanDerPol\n")
    for heading in ("## State Equations", "## Default dynamics", "## State Variables",
                    "## Parameters", "## References"):  # fmt: skip
        assert f"\n{heading}\n" in text, heading
    assert "$$ \\dot{x} = " in text and "| $\\mu$ |" in text
    assert set(pngs) == {"VanDerPol-timeseries.png", "VanDerPol-portrait.png"}
    for file, png in pngs.items():
        assert png.startswith(b"\x89PNG") and len(png) > 10_000
        assert f"(figures/{file})" in text
    assert '??? note "The YAML"' in text


def test_the_runs_show_dynamics(gallery):
    """An oscillator keeps moving; a model that settles gets runs from its domains; a map is
    iterated; a one-state map's portrait is its return map."""
    from brainspec import Dynamics

    vdp = Dynamics.from_db("VanDerPol")
    trace = gallery.trace_of(vdp)
    x = trace.states[0, :, 0]
    assert trace.course == "moves" and trace.states.shape[0] == 1
    assert (x[len(x) // 2 :].max() > 1.9) and (x[len(x) // 2 :].min() < -1.9)  # the limit cycle
    assert ((x[:-1] < 0) & (x[1:] >= 0)).sum() >= 5  # several cycles
    wilson = gallery.trace_of(Dynamics.from_db("WilsonCowan"))
    assert wilson.course == "settles" and wilson.states.shape[0] == 1 + gallery.N_STARTS
    logistic = Dynamics.from_db("LogisticMap")
    trace = gallery.trace_of(logistic)
    assert trace.times.tolist()[:3] == [0.0, 1.0, 2.0]
    figure = gallery.portrait_figure(logistic, trace, gallery.run_of(logistic))
    assert figure.axes[0].get_xlabel() == "$x_n$"
    import matplotlib.pyplot as plt

    plt.close(figure)
