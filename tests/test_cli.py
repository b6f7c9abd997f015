"""The brainspec command line."""

from __future__ import annotations

import subprocess
import sys

from brainspec.cli import main


def test_validate_and_render(tmp_path, spring, capsys):
    path = tmp_path / "spring.yaml"
    path.write_text(spring.render("yaml"))
    assert main(["validate", str(path)]) == 0
    assert "SpringMass: valid (2 state variables, 2 parameters)" in capsys.readouterr().out
    assert main(["render", str(path), "--format", "markdown"]) == 0
    assert r"\dot{x} = v" in capsys.readouterr().out
    assert main(["render", str(path)]) == 0
    assert capsys.readouterr().out == spring.render("yaml")


def test_validate_reports_errors(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(
        "name: Bad\nstate_variables:\n  x: {equation: {rhs: -(k/mass)*x}}\n"
        "parameters:\n  k: {value: 1.0}\n  m: {value: 1.0}\n"
    )
    assert main(["validate", str(path)]) == 1
    err = capsys.readouterr().err
    assert "unknown name 'mass'" in err and "did you mean 'm'" in err


def test_unit_problems_fail_validation_unless_told_otherwise(tmp_path, capsys):
    path = tmp_path / "units.yaml"
    path.write_text(
        "name: U\nstate_variables:\n  x: {unit: mV, equation: {rhs: -x}}\n"
        "parameters:\n  tau: {value: 10.0, unit: ms}\ntime_unit: ms\n"
    )
    assert main(["validate", str(path)]) == 1
    out = capsys.readouterr().out
    assert "U: unit problems" in out
    assert "rhs of x is in mV but dx/dt is in mV/ms (is a division by tau missing?)" in out
    assert main(["validate", str(path), "--units", "warn"]) == 0
    assert "unit problem" in capsys.readouterr().out
    assert main(["validate", str(path), "--units", "off"]) == 0
    assert "unit problem" not in capsys.readouterr().out


def test_console_script_is_installed(tmp_path, spring):
    path = tmp_path / "spring.yaml"
    path.write_text(spring.render("yaml"))
    out = subprocess.run(
        [sys.executable, "-m", "brainspec.cli", "validate", str(path)],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "valid" in out.stdout


def test_models_lists_the_database(capsys):
    assert main(["models"]) == 0
    out = capsys.readouterr().out
    assert "JansenRit" in out and "SpringMass" in out and "neural_mass" in out
