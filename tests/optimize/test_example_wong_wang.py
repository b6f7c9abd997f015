"""The Wong-Wang fit example runs (``--quick``) and prints the FC correlation before and after."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).parents[2] / "examples" / "fit_wong_wang_hcp.py"


def test_the_quick_example_prints_both_correlations_and_writes_its_figures(tmp_path):
    done = subprocess.run(
        [sys.executable, str(EXAMPLE), "--quick", "--out", str(tmp_path / "out")],
        capture_output=True, text=True, cwd=tmp_path, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    line = re.search(r"FC correlation before: (-?[\d.]+), after: (-?[\d.]+)", done.stdout)
    assert line is not None, done.stdout
    before, after = (float(v) for v in line.groups())
    assert -1.0 <= before <= 1.0 and -1.0 <= after <= 1.0
    assert "FIC at G = " in done.stdout and "fitted G = " in done.stdout
    for name in ("fit_wong_wang_hcp_fit.png", "fit_wong_wang_hcp_fc.png"):
        assert (tmp_path / "out" / name).stat().st_size > 10_000
