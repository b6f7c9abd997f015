"""A human-readable Markdown report of a model or experiment, with LaTeX equations and units.

Examples
--------
>>> from brainspec import Dynamics
>>> d = Dynamics(name="Decay", description="Exponential decay.",
...              state_variables={"x": {"equation": "-a*x", "unit": "m", "initial_value": 1.0}},
...              parameters={"a": {"value": 0.5, "unit": "per_s"}})
>>> print(to_markdown(d).splitlines()[0])
## Decay
"""

from __future__ import annotations

from brainspec.render.latex import equation_lines, symbol_latex

__all__ = ["to_markdown"]


def _cell(value) -> str:
    if value is None:
        return ""
    return str(value).replace("|", r"\|").replace("\n", " ")


def _table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _unit(text: str | None) -> str:
    from brainspec.symbolic.units import unit_latex

    latex = unit_latex(text)
    return f"${latex}$" if latex else ""


def _domain(rng) -> str:
    if rng is None:
        return ""
    text = f"[{rng.lo:g}, {rng.hi:g}]"
    if rng.n is not None:
        text += f", n={rng.n}"
    if rng.step is not None:
        text += f", step={rng.step:g}"
    if rng.log_scale:
        text += ", log"
    if rng.enforce:
        text += f", {rng.enforce}"
    return text


def _term(curie: str) -> str:
    """A CURIE as a Markdown link to its IRI (an OBO term's PURL), with its label when known.

    >>> _term("GO:0060079")
    '[GO:0060079](http://purl.obolibrary.org/obo/GO_0060079) (excitatory postsynaptic potential)'
    >>> _term("ZZ:1")
    '`ZZ:1`'
    """
    from brainspec.errors import SpecError
    from brainspec.models.ontology import iri, label

    try:
        text = f"[{curie}]({iri(curie)})"
    except SpecError:
        return f"`{curie}`"
    known = label(curie)
    return f"{text} ({known})" if known else text


def _grounding(entry) -> str:
    return ", ".join(_term(c) for c in getattr(entry, "grounding", None) or [])


def _ontology(spec) -> list[str]:
    """The paragraphs of a specification's own ontology fields (label, IRI, definition, grounding)."""
    lines = []
    if spec.label:
        lines.append(f"label: {spec.label}")
    if spec.iri:
        lines.append(f"IRI: {_term(spec.iri)}")
    if spec.grounding:
        lines.append(f"grounding: {_grounding(spec)}")
    parts = ["; ".join(lines) + "."] if lines else []
    if spec.definition:
        parts.append(f"Definition: {spec.definition}")
    return parts


def _with_grounding(header: list[str], rows: list[list], entries) -> None:
    """Add a Grounding column (only when some entry has one) and a Definition column (likewise)."""
    for field, title, cell in (
        ("grounding", "Grounding", _grounding),
        ("definition", "Definition", lambda e: e.definition),
    ):
        if any(getattr(e, field, None) for e in entries):
            header.append(title)
            for row, e in zip(rows, entries, strict=True):
                row.append(cell(e))


def _flags(sv) -> str:
    flags = []
    if sv.variable_of_interest:
        flags.append("VOI")
    if sv.record:
        flags.append("recorded")
    if sv.coupling_variable:
        flags.append("coupling")
    return ", ".join(flags)


def dynamics_markdown(d, level: int = 2) -> str:
    """The report of one model, its title at heading ``level``."""
    h = "#" * level
    hs = "#" * (level + 1)
    system = "discrete map" if d.is_discrete else "continuous"
    parts = [f"{h} {d.name}"]
    if d.description:
        parts.append(d.description)
    parts += _ontology(d)
    summary = (
        f"autonomous: {d.autonomous}; modes: {d.number_of_modes}; "
        f"state variables: {len(d.state_variables)}; parameters: {len(d.parameters)}."
    )
    if d.model_type or d.is_discrete:
        summary = f"type: {d.model_type or 'generic'} ({system}); " + summary
    parts.append(summary)
    parts.append(f"{hs} State Equations")
    parts.append("\n".join(f"$$ {lhs} = {rhs} $$" for lhs, rhs in equation_lines(d)))
    rows = [
        [
            f"${symbol_latex(n)}$",
            sv.initial_value,
            _unit(sv.unit),
            f"{sv.equation_type} (order {sv.equation_order})",
            _domain(sv.domain),
            _flags(sv),
            sv.description,
        ]
        for n, sv in d.state_variables.items()
    ]
    header = ["Variable", "Initial Value", "Unit", "Equation", "Domain / Sampling", "Flags"]
    if any(sv.boundaries is not None for sv in d.state_variables.values()):
        header.insert(5, "Boundaries (clamped)")  # only a model with boundaries has the column
        for row, sv in zip(rows, d.state_variables.values(), strict=True):
            row.insert(5, _domain(sv.boundaries))
    header.append("Description")
    _with_grounding(header, rows, list(d.state_variables.values()))
    parts += [f"{hs} State Variables", _table(header, rows)]
    if d.parameters:
        rows = [
            [
                f"${symbol_latex(n)}$",
                p.value,
                p.default,
                _unit(p.unit),
                _domain(p.domain),
                "node-wise" if isinstance(p.value, list) else "",
                p.description,
            ]
            for n, p in d.parameters.items()
        ]
        header = ["Parameter", "Value", "Default", "Unit", "Domain / Sampling", "Flags"]
        header.append("Description")
        _with_grounding(header, rows, list(d.parameters.values()))
        parts += [f"{hs} Parameters", _table(header, rows)]
    for title, entries in (
        ("Derived Parameters", d.derived_parameters),
        ("Derived Variables", d.derived_variables),
    ):
        if entries:
            rows = [
                [f"${symbol_latex(n)}$", _unit(e.unit), e.description] for n, e in entries.items()
            ]
            parts += [f"{hs} {title}", _table(["Name", "Unit", "Description"], rows)]
    if d.functions:
        rows = [[f"`{n}({', '.join(f.arguments)})`", f.description] for n, f in d.functions.items()]
        parts += [f"{hs} Functions", _table(["Function", "Description"], rows)]
    if d.coupling_inputs:
        rows = [
            [f"${symbol_latex(n)}$", _unit(c.unit), c.description]
            for n, c in d.coupling_inputs.items()
        ]
        parts += [f"{hs} Coupling Inputs", _table(["Input", "Unit", "Description"], rows)]
    if d.references:
        parts += [f"{hs} References", "\n".join(f"- {r}" for r in d.references)]
    return "\n\n".join(parts) + "\n"


def experiment_markdown(exp) -> str:
    """The report of an experiment: its model, integration, network, noise and sweeps."""
    exp.complete()
    integ = exp.integration
    parts = [f"# Simulation experiment {exp.id}: {exp.dynamics.name}"]
    if exp.description:
        parts.append(exp.description)
    parts += _ontology(exp)
    unit = integ.time_scale or exp.time_unit()
    rows = [
        ["method", integ.method],
        ["step size", f"{integ.step_size:g} {unit}"],
        ["duration", f"{integ.duration:g} {unit}"],
        ["transient", f"{integ.transient_time:g} {unit}"],
    ]
    if integ.is_adaptive:
        rows += [["abs_tol", f"{integ.abs_tol:g}"], ["rel_tol", f"{integ.rel_tol:g}"]]
    if integ.noise is not None:
        noise = integ.noise
        kind = f"multiplicative ({integ.calculus})" if noise.expression else "additive"
        if noise.ntau:
            kind += f", coloured (ntau {noise.ntau:g} {unit})"
        rows.append(["noise", f"{kind}, intensity {noise.intensity}, seed {noise.seed}"])
    if integ.initial_conditions == "random":
        rows.append(["initial conditions", "random, uniform in each state's domain"])
    parts += ["## Integration", _table(["Setting", "Value"], rows)]
    net = exp.network
    speed = net.parameters.get("conduction_speed")
    rows = [["nodes", net.number_of_nodes]]
    if net.edges is not None:
        rows.append(["edges", f"{net.edges.number_of_edges} (an edge list)"])
    if speed is not None:
        rows.append(["conduction speed", f"{speed.value} {speed.unit or ''}".strip()])
    parts += ["## Network", _table(["Setting", "Value"], rows)]
    if exp.coupling is not None:
        c = exp.coupling
        parts += [
            "## Coupling",
            f"{c.name or 'custom'}: pre `{c.pre_expression}`, post `{c.post_expression}`",
        ]
    if exp.explorations:
        rows = [
            [name, e.mode, "; ".join(f"{a.target}: {len(a.values())} values" for a in e.axes)]
            for name, e in exp.explorations.items()
        ]
        parts += ["## Explorations", _table(["Name", "Mode", "Axes"], rows)]
    parts.append(dynamics_markdown(exp.dynamics, level=2))
    return "\n\n".join(parts)


def to_markdown(spec) -> str:
    """Markdown report of a Dynamics or SimulationExperiment."""
    from brainspec.schema import Dynamics

    if isinstance(spec, Dynamics):
        return dynamics_markdown(spec)
    return experiment_markdown(spec)
