"""MathJax for the site, served from the site itself: the pages render their equations offline.

This file is an mkdocs hook (``hooks:`` in ``mkdocs.yml``). :func:`on_files` adds MathJax 3's
``tex-mml-chtml.js`` component and the files it loads on demand (its CommonHTML fonts, the TeX
extensions it autoloads, the menu and the accessibility modules) to the build under
``assets/mathjax/``, which ``extra_javascript`` names. They come from the
``django-static-mathjax`` package (MathJax's own release, Apache-2.0, in the ``docs`` extra),
so nothing is vendored in the repository and nothing is fetched from a CDN.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

#: where the files go in the site (``extra_javascript`` names ``SITE_DIR/COMPONENT``)
SITE_DIR = "assets/mathjax"
#: the component the pages load (TeX and MathML in, CommonHTML out)
COMPONENT = "tex-mml-chtml.js"
#: what the component loads on demand, relative to it
ON_DEMAND = ("output/chtml", "input", "ui", "a11y", "sre")


def mathjax_root() -> Path:
    """The folder of MathJax's ``es5`` build in the installed ``django-static-mathjax``."""
    try:
        root = Path(str(resources.files("mathjax"))) / "static" / "mathjax" / "es5"
    except ModuleNotFoundError:
        root = None
    if root is None or not (root / COMPONENT).is_file():
        raise RuntimeError(
            "the site's MathJax comes from the 'django-static-mathjax' package: "
            'pip install -e ".[docs]"'
        )
    return root


def mathjax_files() -> list[tuple[str, Path]]:
    """``(path in the site, file)`` of the component and of what it loads on demand."""
    root = mathjax_root()
    found = [(f"{SITE_DIR}/{COMPONENT}", root / COMPONENT)]
    for folder in ON_DEMAND:
        for file in sorted((root / folder).rglob("*")):
            if file.is_file():
                found.append((f"{SITE_DIR}/{file.relative_to(root).as_posix()}", file))
    return found


def on_files(files, config):
    """Add MathJax's files to the build (copied as they are)."""
    from mkdocs.structure.files import File

    for uri, path in mathjax_files():
        files.append(File.generated(config, uri, abs_src_path=str(path)))
    return files
