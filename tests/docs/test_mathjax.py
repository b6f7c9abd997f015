"""The site's MathJax is served from the site (``docs/hooks/mathjax.py``): no page needs the
network to render its equations."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HOOK = ROOT / "docs" / "hooks" / "mathjax.py"


@pytest.fixture(scope="module")
def hook():
    spec = importlib.util.spec_from_file_location("mathjax_hook", HOOK)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    yield module
    sys.modules.pop(spec.name, None)


def test_the_site_loads_mathjax_from_itself(hook):
    text = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    assert re.search(r"^hooks:\n(\s+- .*\n)*\s+- docs/hooks/mathjax\.py\b", text, re.M)
    scripts = re.search(r"^extra_javascript:\n((?:\s+- .*\n)+)", text, re.M)[1]
    assert re.findall(r"- (\S+)", scripts) == [f"{hook.SITE_DIR}/{hook.COMPONENT}"]
    assert "://" not in scripts
    assert "django-static-mathjax" in (ROOT / "pyproject.toml").read_text(encoding="utf-8")


def test_the_hook_adds_mathjax_and_what_it_loads(hook, tmp_path):
    pytest.importorskip("mathjax")
    from mkdocs.config.defaults import MkDocsConfig
    from mkdocs.structure.files import Files

    config = MkDocsConfig()
    docs, site = tmp_path / "docs", tmp_path / "site"
    docs.mkdir()
    config.load_dict(
        {"site_name": "t", "docs_dir": str(docs), "site_dir": str(site), "hooks": [str(HOOK)]}
    )
    assert config.validate() == ([], [])
    files = config.plugins.on_files(Files([]), config=config)  # as mkdocs runs the hook
    uris = {f.src_uri for f in files}
    component = files.get_file_from_path(f"{hook.SITE_DIR}/{hook.COMPONENT}")
    source = Path(component.abs_src_path).read_text(encoding="utf-8")
    assert 'VERSION="3.' in source.replace(" ", "")  # MathJax 3's component, the CDN's major
    fonts = {u for u in uris if u.startswith(f"{hook.SITE_DIR}/output/chtml/fonts/woff-v2/")}
    assert f"{hook.SITE_DIR}/output/chtml/fonts/woff-v2/MathJax_Main-Regular.woff" in fonts
    assert len(fonts) > 20
    assert f"{hook.SITE_DIR}/input/tex/extensions/ams.js" in uris  # autoloaded TeX packages
    assert all(Path(f.abs_src_path).is_file() for f in files)
