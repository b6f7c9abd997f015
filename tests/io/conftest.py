"""TVB-O's published wheel, read (never installed, never imported) by the tests of its dialect.

``make test`` downloads it into ``.cache/tvbo`` (``pip download tvbo==0.5.3 --no-deps``); its
files are EUPL-licensed and stay in the wheel: the tests read them from it with ``zipfile``.
"""

import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
WHEEL = ROOT / ".cache" / "tvbo" / "tvbo-0.5.3-py3-none-any.whl"
DATABASE = "tvbo/database/"


@pytest.fixture(scope="session")
def tvbo_wheel():
    """The wheel as a ZipFile (the tests skip when ``make test`` could not download it)."""
    if not WHEEL.is_file():
        pytest.skip(
            f"TVB-O's wheel is not at {WHEEL}: run `make tvbo-wheel` "
            "(pip download tvbo==0.5.3 --no-deps -d .cache/tvbo) with network access"
        )
    with zipfile.ZipFile(WHEEL) as wheel:
        yield wheel


@pytest.fixture(scope="session")
def tvbo_files(tvbo_wheel):
    """``tvbo_files(folder)``: ``{file name: text}`` of the YAML files directly in
    ``tvbo/database/<folder>/`` of the wheel."""

    def files(folder: str) -> dict[str, str]:
        prefix = f"{DATABASE}{folder}/"
        return {
            name[len(prefix) :]: tvbo_wheel.read(name).decode("utf-8")
            for name in sorted(tvbo_wheel.namelist())
            if name.startswith(prefix)
            and "/" not in name[len(prefix) :]
            and name.endswith((".yaml", ".yml"))
        }

    return files
