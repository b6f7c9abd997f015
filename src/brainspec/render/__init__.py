"""Render specifications as text: lossless YAML, a Markdown report, LaTeX equations, TVB-O's
YAML dialect (``"tvbo"``) and a JSON-LD document (``"jsonld"``).

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(name="Decay", state_variables={"x": {"equation": "-(a)*x"}},
...              parameters={"a": {"value": 0.5}})
>>> print(render(d, "yaml").splitlines()[0])
name: Decay
>>> render(d, "html")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown render format 'html'
  hint: choose one of yaml, markdown, latex, tvbo, jsonld, numpy, numba, jax, llvm
"""

from __future__ import annotations

from brainspec.backends.registry import BACKENDS
from brainspec.errors import SpecError

__all__ = ["FORMATS", "render"]

#: the formats: the specification's own, and the generated code of each backend
FORMATS = ("yaml", "markdown", "latex", "tvbo", "jsonld", *BACKENDS)


def render(spec, format: str = "yaml") -> str:
    """Render a :class:`~brainspec.schema.Dynamics` or :class:`~brainspec.schema.SimulationExperiment`."""
    fmt = format.lower()
    if fmt in ("yaml", "yml"):
        from brainspec.render.yaml import to_yaml

        return to_yaml(spec)
    if fmt in ("markdown", "md"):
        from brainspec.render.markdown import to_markdown

        return to_markdown(spec)
    if fmt in ("latex", "tex"):
        from brainspec.render.latex import equations_latex

        return equations_latex(spec)
    if fmt == "tvbo":
        from brainspec.render.tvbo import to_tvbo

        return to_tvbo(spec)
    if fmt in ("jsonld", "json-ld"):
        from brainspec.render.jsonld import to_jsonld

        return to_jsonld(spec)
    if fmt in BACKENDS:
        return kernel_text(spec, fmt)
    raise SpecError(f"unknown render format '{format}'", hint="choose one of " + ", ".join(FORMATS))


def kernel_text(spec, backend: str) -> str:
    """The generated source a backend runs for an experiment (or a model in a default experiment)."""
    from brainspec.backends.registry import get_backend
    from brainspec.engine.run import make_plan
    from brainspec.schema import Dynamics, SimulationExperiment

    experiment = SimulationExperiment(dynamics=spec) if isinstance(spec, Dynamics) else spec
    module = get_backend(backend)
    return module.render_source(make_plan(experiment).kernel)
