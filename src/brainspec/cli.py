"""The ``brainspec`` command.

``brainspec validate FILE.yaml`` checks a model or experiment, units included (exit status 1 on problems, with the
message); ``brainspec render FILE.yaml --format markdown`` prints it as YAML, Markdown or LaTeX;
``brainspec run EXPERIMENT.yaml -o result.nc [--backend numba]`` runs it and saves the result
(``--dry-run``: prints what the run would cost, its steps, members, memory and seconds, instead);
``brainspec models`` prints the model database.

Examples
--------
>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "decay.yaml"
>>> _ = path.write_text("name: Decay\\nstate_variables:\\n  x: {equation: {rhs: -x}}\\n")
>>> main(["validate", str(path)])
Decay: valid (1 state variable, 0 parameters)
0
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from brainspec.errors import SpecError
from brainspec.io.yaml import load_any

__all__ = ["main"]


def _validate(args) -> int:
    spec = load_any(Path(args.file))
    dynamics = getattr(spec, "dynamics", spec)
    dynamics.validate(units="off")
    problems = dynamics.check_units() if args.units != "off" else []
    n_sv, n_p = len(dynamics.state_variables), len(dynamics.parameters)
    plural = "s" if n_sv != 1 else ""
    verdict = "unit problems" if problems and args.units == "error" else "valid"
    print(f"{dynamics.name}: {verdict} ({n_sv} state variable{plural}, {n_p} parameters)")
    for problem in problems:
        print(f"unit problem: {problem}")
    return 1 if problems and args.units == "error" else 0


def _render(args) -> int:
    print(load_any(Path(args.file)).render(args.format), end="")
    return 0


def _run(args) -> int:
    from brainspec.schema import SimulationExperiment

    spec = load_any(Path(args.file))
    experiment = (
        spec if isinstance(spec, SimulationExperiment) else SimulationExperiment(dynamics=spec)
    )
    if args.dry_run:
        print(f"{experiment.dynamics.name}: an estimate, nothing run")
        print(experiment.estimate(args.backend))
        return 0
    result = experiment.run(args.backend, progress=args.progress)
    data = result.integration.data
    print(f"{experiment.dynamics.name}: {data.sizes['time']} steps on {data.attrs['backend']}")
    if args.output:
        print(f"wrote {result.save(args.output)}")
    return 0


def _models(args) -> int:
    from brainspec.models import overview

    print(overview())
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="brainspec", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("validate", help="check a model or experiment YAML file")
    p.add_argument("file")
    p.add_argument(
        "--units",
        choices=["error", "warn", "off"],
        default="error",
        help="unit problems fail the check (error, the default), are only printed (warn) or "
        "are not checked (off)",
    )
    p.set_defaults(func=_validate)
    p = sub.add_parser("render", help="print a model or experiment as yaml, markdown or latex")
    p.add_argument("file")
    p.add_argument("--format", "-f", default="yaml", choices=["yaml", "markdown", "latex"])
    p.set_defaults(func=_render)
    p = sub.add_parser("models", help="list the model database")
    p.set_defaults(func=_models)
    p = sub.add_parser("run", help="run an experiment (or a model with default settings)")
    p.add_argument("file")
    p.add_argument("--output", "-o", help="write the result here (.nc or .zarr)")
    p.add_argument("--backend", "-b", default="auto", help="auto, numpy, numba, jax or llvm")
    p.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="show a progress bar (default: on a terminal, for long runs)",
    )
    p.add_argument(
        "--dry-run",
        action="store_true",
        help="print the steps, members, memory and seconds the run would take (from a short "
        "calibration run) instead of running it",
    )
    p.set_defaults(func=_run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    args = _parser().parse_args(argv)
    try:
        return args.func(args)
    except SpecError as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # e.g. `brainspec models | head`
        sys.stdout = open(os.devnull, "w")
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
