"""Lowering of the network part of an experiment: coupling terms and stimuli.

A :class:`CouplingProgram` holds the coupling's pre- and post-expressions as sympy, which state
variables each coupling term reads (on the receiving side ``i`` and, delayed, on the sending side
``j``) and which coupling input of the model each term feeds. A :class:`StimulusTerm` is a
function of time added to one coupling input. Both are structure only; weights, delays and
parameter values are runtime data (see :mod:`brainspec.lower.plan`).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Coupling, Network
>>> d = Dynamics(state_variables={"x": {"equation": "-x + c", "coupling_variable": True}},
...              coupling_inputs={"c": {}})
>>> exp = SimulationExperiment(dynamics=d, network=Network(weights=[[0, 1], [1, 0]]),
...     coupling=Coupling(post_expression="a*gx", parameters={"a": {"value": 0.5}}))
>>> cp = lower_coupling(exp)
>>> cp.pre, cp.terms, cp.targets, cp.post
(x_j, (((0, 'i'), (0, 'j')),), (0,), a*gx)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import sympy

from brainspec.errors import SpecError, did_you_mean
from brainspec.lower.program import program_of, structure_key
from brainspec.symbolic.model import TIME, name_problem
from brainspec.symbolic.modes import element
from brainspec.symbolic.parse import free_names, parse_expression

__all__ = ["GX", "NODES", "CouplingProgram", "StimulusTerm", "lower_coupling", "lower_stimuli"]

#: the number of nodes, usable in a coupling's post-expression (e.g. Kuramoto's a/N)
NODES = "N"
#: the weighted sum over the sending nodes, the argument of a coupling's post-expression
GX = "gx"


@dataclass(frozen=True)
class CouplingProgram:
    """The coupling of a network (see the module docstring).

    Attributes
    ----------
    pre, pre_args
        The pre-expression and the names of its state arguments (``x_i, x_j`` or
        ``<state>_i, <state>_j``), in the order the generated ``coupling_pre`` takes them.
    terms
        Per coupling term, per pre argument: ``(state index, "i" | "j")``.
    post
        The post-expression in ``gx``, the parameters and ``N``.
    parameters
        The coupling's parameter names (runtime values).
    targets
        The coupling input (index into the program's inputs) each term feeds.
    """

    name: str
    pre: sympy.Expr
    pre_args: tuple[str, ...]
    terms: tuple[tuple[tuple[int, str], ...], ...]
    post: sympy.Expr
    parameters: tuple[str, ...]
    targets: tuple[int, ...]

    @property
    def history_states(self) -> tuple[int, ...]:
        """States read on the sending side (delayed), in order: the history buffer's rows."""
        seen: dict[int, None] = {}
        for term in self.terms:
            for state, side in term:
                if side == "j":
                    seen[state] = None
        return tuple(seen)

    @cached_property
    def key(self) -> str:
        """:func:`~brainspec.lower.structure_key` of the coupling (for compile caches)."""
        return structure_key(self)


@dataclass(frozen=True)
class StimulusTerm:
    """``expression(t, parameters)`` added, scaled per node, to coupling input ``target``."""

    name: str
    expression: sympy.Expr
    parameters: tuple[str, ...]
    target: int


def _input_indices(program, name: str, where: str) -> list[int]:
    """The program's coupling inputs that are ``name`` (one per mode in a model with modes)."""
    found = [k for k, s in enumerate(program.coupling_inputs) if element(s)[0] == name]
    if not found:
        inputs = list(dict.fromkeys(element(s)[0] for s in program.coupling_inputs))
        raise SpecError(
            f"{where}: '{name}' is not a coupling input of the model{did_you_mean(name, inputs)}",
            hint="declare it under coupling_inputs, or target one of: "
            + (", ".join(inputs) or "-"),
        )
    return found


def _check_parameter_names(where: str, names) -> None:
    for name in names:
        problem = name_problem(name)
        if problem:
            raise SpecError(f"{where}: '{name}': {problem[0]}", hint=problem[1])


def lower_coupling(experiment, program=None) -> CouplingProgram | None:
    """The coupling program of ``experiment`` (None without a coupling)."""
    coupling = experiment.coupling
    if coupling is None:
        if experiment.network.has_weights:
            raise SpecError(
                "the network has weights but the experiment has no coupling",
                hint="set experiment.coupling, e.g. Coupling(post_expression='a*gx', "
                "parameters={'a': {'value': 0.01}})",
            )
        return None
    if program is None:
        program = program_of(experiment)
    d = experiment.dynamics
    # a model with modes couples mode by mode: mode m of each term feeds mode m of its input
    modes = d.number_of_modes
    states = list(d.state_variables)
    index = {s: k for k, s in enumerate(program.states)}

    def at(state: str, mode: int) -> int:
        return index[state if modes == 1 else f"{state}[{mode}]"]

    params = list(coupling.parameters)
    _check_parameter_names("coupling.parameters", params)
    generic = {"x_i", "x_j"}  # they win over a state named x: for one variable they agree
    sided = {
        f"{s}_{side}": (s, side) for s in states for side in "ij" if f"{s}_{side}" not in generic
    }
    taken = sorted(set(params) & (generic | set(sided) | {GX}))
    if taken:
        raise SpecError(
            f"coupling.parameters: '{taken[0]}' is the name of a coupling argument "
            "(x_i, x_j, <state>_i, <state>_j and gx are the states of the two nodes and the "
            "summed input)",
            hint=f"rename the parameter, e.g. '{taken[0]}_'",
        )
    pre = parse_expression(
        coupling.pre_expression,
        known=set(params) | generic | set(sided),
        where="coupling.pre_expression",
    )
    used = free_names(pre)
    if used & generic and used & set(sided):
        raise SpecError(
            "coupling.pre_expression mixes x_i/x_j with named state variables",
            hint="write it in x_i and x_j (each coupling variable separately), or name states",
        )
    if used & set(sided):
        pre_args = tuple(sorted(used & set(sided), key=list(sided).index))
        per_term = [[sided[a] for a in pre_args]]
    else:
        cvars = [s for s in states if d.state_variables[s].coupling_variable]
        if not cvars:
            raise SpecError(
                f"Dynamics '{d.name}' has no coupling variable",
                hint="flag the state(s) sent along the edges with coupling_variable: true",
            )
        pre_args = ("x_i", "x_j")
        per_term = [[(s, "i"), (s, "j")] for s in cvars]
    terms = tuple(
        tuple((at(s, m), side) for s, side in term) for term in per_term for m in range(modes)
    )
    known_post = set(params) | {GX} | ({NODES} if NODES not in params else set())
    post = parse_expression(
        coupling.post_expression, known=known_post, where="coupling.post_expression"
    )
    inputs = list(d.coupling_inputs)
    names = coupling.targets or inputs[: len(per_term)]
    if len(names) != len(per_term):
        raise SpecError(
            f"the coupling gives {len(per_term)} term(s) but {len(names)} target(s) "
            f"({', '.join(names) or 'no coupling inputs'})",
            hint="give coupling.targets, one coupling input per coupling variable",
        )
    targets = tuple(k for n in names for k in _input_indices(program, n, "coupling.targets"))
    return CouplingProgram(
        name=coupling.name or "coupling",
        pre=pre,
        pre_args=pre_args,
        terms=terms,
        post=post,
        parameters=tuple(params),
        targets=targets,
    )


def lower_stimuli(experiment, program) -> tuple[StimulusTerm, ...]:
    """The stimuli of ``experiment`` as terms on coupling inputs."""
    out = []
    for name, stim in experiment.stimuli.items():
        where = f"stimulus '{name}'"
        _check_parameter_names(f"{where}, parameters", stim.parameters)
        expr = parse_expression(stim.expression, known=set(stim.parameters) | {TIME}, where=where)
        out += [  # a model with modes: the stimulus reaches every mode of its target
            StimulusTerm(name, expr, tuple(stim.parameters), k)
            for k in _input_indices(program, stim.target, where)
        ]
    return tuple(out)
