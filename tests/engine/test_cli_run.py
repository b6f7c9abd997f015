"""`brainspec run` on the command line."""

from __future__ import annotations

import numpy as np

from brainspec import SimulationExperiment, load_result
from brainspec.cli import main


def test_run_writes_a_result(tmp_path, spring, capsys):
    exp = SimulationExperiment(dynamics=spring)
    exp.integration.duration, exp.integration.step_size = 900.0, 1.0
    path = tmp_path / "exp.yaml"
    path.write_text(exp.render("yaml"))
    out = tmp_path / "result.nc"
    assert main(["run", str(path), "-o", str(out), "--backend", "numpy"]) == 0
    assert "900 steps on numpy" in capsys.readouterr().out
    loaded = load_result(out)
    np.testing.assert_allclose(loaded.integration.data.values[0], [1.9999, -2e-4], rtol=1e-12)
