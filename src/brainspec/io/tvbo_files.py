"""TVB-O's coupling, continuation and experiment files read as brainspec specifications.

The companion of :mod:`brainspec.io.tvbo` (models). What maps onto brainspec's spec is
translated; what has no place here but harms nothing is kept in ``extensions`` by its dotted path
(an experiment's ``functions``, ``observations`` pipelines, ``optimizations``/``optimization``
with their ``stages``, ``explorations`` of other tools, ``execution``, a network's BIDS
references and ``transforms``, a continuation's solver settings); what cannot mean anything here
is a :class:`~brainspec.SpecError` naming the field.

- Couplings: ``pre_expression``/``post_expression`` are ``{rhs: ...}`` mappings (``rhs:
  local_states`` is the plain ``x_j``); ``x_j[k]`` (the k-th coupling variable) becomes
  ``<variable>_j`` once the model is known; ``delayed``, ``sparse``, ``local_states`` are kept.
- Experiments: ``dynamics`` (or ``local_dynamics``, ``model``) inline or by name (brainspec's
  database model of that name); the coupling nested in ``network.coupling`` (one, keyed by its
  name); ``integration.noise`` with ``parameters.sigma``; ``continuations``.
- Continuations: ``free_parameters`` as a list of ``{name, domain}``; ``branches`` started from
  ``hopf:all`` continue the cycles born at the Hopf points (``cycles: true``). A continued
  parameter the model lacks is a SpecError with a did-you-mean.

Examples
--------
>>> from brainspec import SimulationExperiment
>>> exp = SimulationExperiment.from_yaml('''
... dynamics: Generic2dOscillator
... name: eq_in_a
... free_parameters: [{name: a, domain: {lo: -5, hi: 5}}]
... bothside: true
... branches: {po: {source_point: "hopf:all"}}
... ''')
>>> c = exp.continuations["eq_in_a"]
>>> c.parameter, c.free_parameters["a"].hi, c.cycles, exp.extensions["continuations.eq_in_a.bothside"]
('a', 5.0, True, True)
>>> SimulationExperiment.from_yaml('''
... dynamics: JansenRit
... name: eq_in_p
... free_parameters: [{name: p, domain: {lo: 0, hi: 0.5}}]
... ''')
Traceback (most recent call last):
...
brainspec.errors.SpecError: <text>:4: continuations.eq_in_p.free_parameters: JansenRit has no parameter 'p' (did you mean 'mu'?)
  hint: continue one of JansenRit's parameters: A, B, J, a, a_1, a_2, a_3, a_4, b, mu, nu_max, p_max, p_min, r, v0
"""

from __future__ import annotations

import re
from typing import Any

from brainspec.errors import SpecError, did_you_mean
from brainspec.io.tvbo import _at, _field, _Reader, dynamics_data, is_tvbo
from brainspec.io.tvbo_expressions import from_tvbo
from brainspec.schema.base import SpecModel

__all__ = [
    "SYNONYMS",
    "continuation_data",
    "coupling_data",
    "experiment_data",
    "is_tvbo_coupling",
    "is_tvbo_experiment",
]

_COUPLING_MAPPED = {
    "name", "label", "description", "iri", "definition", "grounding", "parameters",
    "pre_expression", "post_expression", "targets", "extensions",
}  # fmt: skip
_COUPLING_KEPT = {"sparse", "delayed", "local_states", "incoming_states", "keys", "symbol"}
_CONTINUATION_MAPPED = {
    "name", "free_parameters", "ds", "ds_min", "ds_max", "max_steps", "initial_state",
    "cycles", "codim2",
}  # fmt: skip
_CONTINUATION_KEPT = {
    "label", "description", "dynamics", "algorithm", "newton_tol", "newton_max_iterations",
    "detect_bifurcation", "detect_fold", "nev", "tol_stability", "n_inversion",
    "max_bisection_steps", "bothside", "options", "branches", "software", "execution",
    "source_point", "delta_p", "discretization", "continuation",
}  # fmt: skip
_EXPERIMENT_MAPPED = {
    "id", "description", "dynamics", "integration", "network", "coupling", "stimuli",
    "observations", "explorations", "continuations", "iri", "label", "definition",
    "grounding", "extensions",
}  # fmt: skip
_EXPERIMENT_KEPT = {
    "functions", "optimizations", "optimization", "algorithms", "execution", "events",
    "inferences", "references", "software", "name", "model_type",
}  # fmt: skip
_INTEGRATION_MAPPED = {
    "method", "step_size", "duration", "transient_time", "noise", "abs_tol", "rel_tol",
    "time_scale", "delayed", "seed", "initial_conditions",
}  # fmt: skip
_NETWORK_MAPPED = {
    "number_of_nodes", "parameters", "weights", "lengths", "edges", "nodes", "source", "centres",
    "distance_unit", "time_unit", "delays",
}  # fmt: skip
_INDEXED = re.compile(r"\b(x_[ij])\[(\d+)\]")
#: sections of an experiment whose settings an optimisation may free (``noise.sigma``)
_OTHER_OWNERS = {"noise", "integration", "network", "observations", "stimulus", "events"}
#: parameters of a paper's model under the name TVB's model gives them (Jansen & Rit 1995 write
#: the afferent rate p and the connectivity constant C; TVB's JansenRit: mu and J)
SYNONYMS: dict[str, dict[str, str]] = {"JansenRit": {"p": "mu", "C": "J"}}


def is_tvbo_coupling(data: Any) -> bool:
    """Whether a coupling document is TVB-O's: its expressions are ``{rhs: ...}`` mappings, or it
    has ``delayed``, ``sparse`` or ``local_states``.

    >>> is_tvbo_coupling({"name": "L", "post_expression": {"rhs": "a*gx"}})
    True
    """
    if not isinstance(data, dict):
        return False
    if _COUPLING_KEPT & set(data):
        return True
    return any(isinstance(data.get(k), dict) for k in ("pre_expression", "post_expression"))


def is_tvbo_experiment(data: Any) -> bool:
    """Whether an experiment document is TVB-O's (or a standalone continuation file of it).

    >>> is_tvbo_experiment({"dynamics": "JansenRit", "free_parameters": [{"name": "mu"}]})
    True
    """
    if not isinstance(data, dict):
        return False
    own = {"optimizations"} if _brainspecs("optimizations", data.get("optimizations")) else set()
    if {"local_dynamics", "free_parameters"} & set(data) or (
        _EXPERIMENT_KEPT - {"name"} - own
    ) & set(data):
        return True
    if "model" in data and "dynamics" not in data and isinstance(data["model"], dict):
        return True
    network = data.get("network")
    if isinstance(network, dict) and {
        "coupling", "bids_dir", "transforms", "normalization", "dynamics", "structural_measures",
    } & set(network):  # fmt: skip
        return True
    if is_tvbo_coupling(data.get("coupling")):
        return True
    continuations = data.get("continuations")
    if isinstance(continuations, dict) and any(
        isinstance(c, dict) and isinstance(c.get("free_parameters"), list)
        for c in continuations.values()
    ):
        return True
    return isinstance(data.get("dynamics"), dict) and is_tvbo(data["dynamics"])


class _Files(_Reader):
    """A TVB-O coupling, continuation or experiment document translated."""

    def known(self, path: tuple, data: dict, mapped: set, kept: set) -> dict:
        """The mapped fields of ``data``; kept ones go to ``extensions``, others are refused."""
        out = {}
        for key, value in data.items():
            if key in mapped:
                out[key] = value
            elif key in kept:
                self.keep((*path, key), value)
            else:
                self.refuse(path, key, mapped | kept)
        return out

    def coupling(self, data: dict, path: tuple = ()) -> dict:
        out = self.known(path, data, _COUPLING_MAPPED, _COUPLING_KEPT)
        for key in ("pre_expression", "post_expression"):
            value = out.get(key)
            if isinstance(value, dict):
                value = value.get("rhs")
            if value is not None:
                value = from_tvbo(str(value))
                out[key] = "x_j" if value.strip() == "local_states" else value
        if isinstance(out.get("parameters"), dict):
            out["parameters"] = {
                n: self.entry("parameters", n, e) for n, e in out["parameters"].items()
            }
        return out

    def continuation(self, name: str, data: dict, path: tuple, dynamics) -> dict:
        out = self.known(path, data, _CONTINUATION_MAPPED, _CONTINUATION_KEPT)
        out.setdefault("name", name)
        free = out.get("free_parameters")
        if isinstance(free, list):
            mapped = {}
            for i, item in enumerate(free):
                if not isinstance(item, dict) or "name" not in item:
                    raise SpecError(
                        f"{_at(self.where, (*path, 'free_parameters', i), self.lines)}: "
                        f"{_field((*path, 'free_parameters', i))}: expected {{name, domain}}",
                        hint="write - {name: a, domain: {lo: -5, hi: 5}}",
                    )
                mapped[item["name"]] = self.domain(
                    item.get("domain"), (*path, "free_parameters", i, "domain")
                )
            out["free_parameters"] = mapped
        start = out.get("initial_state")
        if isinstance(start, dict) and start.get("method") == "time_integration":
            extra = {k: v for k, v in start.items() if k not in ("method", "duration")}
            for key, value in extra.items():
                self.keep((*path, "initial_state", key), value)
            out["initial_state"] = {k: start[k] for k in ("method", "duration") if k in start}
        branches = data.get("branches")
        if isinstance(branches, dict) and any(
            isinstance(b, dict) and str(b.get("source_point", "")).startswith("hopf")
            for b in branches.values()
        ):
            out.setdefault("cycles", True)
        if dynamics is not None:
            for parameter in out.get("free_parameters") or {}:
                if parameter not in dynamics.parameters:
                    names = sorted(dynamics.parameters)
                    close = did_you_mean(parameter, names)
                    synonym = SYNONYMS.get(dynamics.name, {}).get(parameter)
                    if not close and synonym in dynamics.parameters:
                        close = f" (did you mean '{synonym}'?)"
                    raise SpecError(
                        f"{_at(self.where, (*path, 'free_parameters'), self.lines)}: "
                        f"{_field((*path, 'free_parameters'))}: {dynamics.name} has no parameter "
                        f"'{parameter}'{close}",
                        hint=f"continue one of {dynamics.name}'s parameters: " + ", ".join(names),
                    )
        return out

    def check_free(self, path: tuple, value: Any, owners: dict[str, dict]) -> None:
        """Every ``Owner.parameter`` an optimisation or exploration names must exist: the
        model's or the coupling's (``ReducedWongWang.w``, ``FastLinearCoupling.G``)."""
        if isinstance(value, dict):
            for key, item in value.items():
                if path[-1] == "space" or (key.count(".") == 1 and isinstance(item, dict)):
                    self.check_name((*path, key), key, owners)
                self.check_free((*path, key), item, owners)
        elif isinstance(value, list):
            for i, item in enumerate(value):
                if isinstance(item, dict) and isinstance(item.get("parameter"), str):
                    self.check_name((*path, i, "parameter"), item["parameter"], owners)
                self.check_free((*path, i), item, owners)

    def check_name(self, path: tuple, name: str, owners: dict[str, dict]) -> None:
        owner, _, parameter = name.rpartition(".")
        if not owner or not owners or owner in _OTHER_OWNERS:
            return
        where = f"{_at(self.where, path, self.lines)}: {_field(path)}"
        if owner not in owners:
            raise SpecError(
                f"{where}: '{name}' names '{owner}', which is neither the model nor the coupling"
                f"{did_you_mean(owner, owners)}",
                hint="write <model or coupling name>.<parameter>: " + ", ".join(owners),
            )
        if parameter not in owners[owner]:
            raise SpecError(
                f"{where}: {owner} has no parameter '{parameter}'"
                f"{did_you_mean(parameter, owners[owner])}",
                hint=f"{owner}'s parameters: " + ", ".join(sorted(owners[owner])),
            )

    def dynamics(self, value: Any):
        """The model of an experiment: inline (TVB-O's or brainspec's data) or by name."""
        from brainspec.schema import Dynamics

        if isinstance(value, dict) and set(value) <= {"name", "iri", "label"}:
            value = value.get("name")
        if isinstance(value, str):
            return Dynamics.from_db(value)
        if isinstance(value, dict):
            lines = {k[1:]: n for k, n in (self.lines or {}).items() if k[:1] == ("dynamics",)}
            return Dynamics.model_validate(dynamics_data(value, self.where, lines))
        return value

    def network(self, data: dict, out: dict) -> None:
        network = self.known(("network",), data, _NETWORK_MAPPED | {"coupling"}, set(data))
        couplings = network.pop("coupling", None)
        if isinstance(couplings, dict) and couplings:
            if "pre_expression" in couplings or "post_expression" in couplings:
                couplings = {couplings.get("name", "coupling"): couplings}
            if len(couplings) > 1:
                raise SpecError(
                    f"{_at(self.where, ('network', 'coupling'), self.lines)}: network.coupling: "
                    f"{len(couplings)} couplings ({', '.join(couplings)}); brainspec couples "
                    "an experiment with one coupling function",
                    hint="keep one coupling, or write them as one with several targets",
                )
            ((name, coupling),) = couplings.items()
            out["coupling"] = self.coupling_in(name, coupling, ("network", "coupling", name))
        if network:
            out["network"] = network

    def coupling_in(self, name: str, coupling: dict, path: tuple) -> dict:
        if isinstance(coupling, dict) and "dimension" in coupling and coupling["dimension"] != 1:
            raise SpecError(
                f"{_at(self.where, (*path, 'dimension'), self.lines)}: {_field(path)}: a coupling "
                f"with {coupling['dimension']} outputs, each with its own weight matrix, has "
                "no meaning here: brainspec's coupling is one weighted sum over the connectome",
                hint="split it into experiments with one coupling each",
            )
        sub = _Files(self.where, self.lines)
        data = sub.coupling(dict(coupling), path)
        data.setdefault("name", name)
        if sub.extensions:
            prefix = _field(path) + "."
            data["extensions"] = {k.removeprefix(prefix): v for k, v in sub.extensions.items()}
        return data

    def integration(self, data: dict) -> dict:
        out = self.known(("integration",), data, _INTEGRATION_MAPPED, set(data))
        noise = out.get("noise")
        if isinstance(noise, dict) and "parameters" in noise:
            sigma = (noise.get("parameters") or {}).get("sigma")
            value = sigma.get("value") if isinstance(sigma, dict) else sigma
            if noise.get("additive", True) is False:
                raise SpecError(
                    f"{_at(self.where, ('integration', 'noise'), self.lines)}: "
                    "integration.noise: multiplicative noise without its expression",
                    hint="write noise: {intensity: ..., expression: g(X)}",
                )
            self.keep(("integration", "noise"), noise)
            out["noise"] = {"intensity": value}
        return out

    def experiment(self, data: dict) -> dict:
        from brainspec.schema import Coupling

        data = dict(data)
        for alias in ("local_dynamics", "model"):
            if alias in data and "dynamics" not in data:
                data["dynamics"] = data.pop(alias)
        if "free_parameters" in data:  # a standalone continuation file
            name = data.get("name") or "continuation"
            data = {"dynamics": data.pop("dynamics", None), "continuations": {name: data}}
            if self.lines:  # its fields are met at continuations.<name>.<field>
                moved = {("continuations", name, *k): n for k, n in self.lines.items()}
                self.lines = {**self.lines, **moved}
        out = self.known((), data, _EXPERIMENT_MAPPED, _EXPERIMENT_KEPT | {"network"})
        dynamics = self.dynamics(out.get("dynamics"))
        out["dynamics"] = dynamics
        if isinstance(data.get("network"), dict):
            del out["network"]
            self.network(data["network"], out)
        if isinstance(out.get("integration"), dict):
            out["integration"] = self.integration(out["integration"])
        if isinstance(out.get("coupling"), dict) and is_tvbo_coupling(out["coupling"]):
            out["coupling"] = self.coupling_in(
                out["coupling"].get("name", "coupling"), out["coupling"], ("coupling",)
            )
        coupling = out.get("coupling")
        if isinstance(coupling, dict):
            out["coupling"] = _resolved(Coupling.model_validate(coupling), dynamics)
        for key in ("observations", "explorations"):
            if key in out and not _brainspecs(key, out[key]):
                self.keep((key,), out.pop(key))
        owners = {dynamics.name: dynamics.parameters} if dynamics is not None else {}
        if isinstance(out.get("coupling"), SpecModel):
            owners[out["coupling"].name] = out["coupling"].parameters
        for key in ("optimizations", "optimization", "explorations"):
            if key in data and key not in out:
                self.check_free((key,), data[key], owners)
        continuations = out.get("continuations")
        if isinstance(continuations, dict):
            out["continuations"] = {
                n: self.continuation(n, c, ("continuations", n), dynamics)
                for n, c in continuations.items()
            }
        kept = {**(out.get("extensions") or {}), **self.extensions}
        if kept:
            out["extensions"] = dict(sorted(kept.items()))
        return out


def _brainspecs(key: str, value: Any) -> bool:
    """Whether an experiment's observations/explorations are brainspec's own (else: kept)."""
    from brainspec.schema import SimulationExperiment

    field = SimulationExperiment.model_fields[key].annotation
    try:
        from pydantic import TypeAdapter

        TypeAdapter(field).validate_python(value)
    except Exception:
        return False
    return True


def _resolved(coupling, dynamics):
    """``x_j[k]`` of a TVB-O coupling as the model's k-th coupling variable, ``<name>_j``."""
    if dynamics is None:
        return coupling
    variables = [n for n, sv in dynamics.state_variables.items() if sv.coupling_variable]

    def name(match: re.Match) -> str:
        k = int(match.group(2))
        if k >= len(variables):
            raise SpecError(
                f"coupling '{coupling.name}': {match.group(0)} names coupling variable {k}, "
                f"but {dynamics.name} has {len(variables)} ({', '.join(variables)})",
                hint="mark the state variable with coupling_variable: true",
            )
        return f"{variables[k]}_{match.group(1)[-1]}"

    for key in ("pre_expression", "post_expression"):
        text = getattr(coupling, key)
        if _INDEXED.search(text):
            setattr(coupling, key, _INDEXED.sub(name, text))
    incoming = coupling.extensions.get("incoming_states")
    if isinstance(incoming, list):  # the sources' states, named bare: y1 - y2 -> y1_j - y2_j
        states = [s for s in incoming if s in dynamics.state_variables]
        if states:
            bare = re.compile(r"\b(" + "|".join(map(re.escape, states)) + r")\b(?!_[ij]\b)")
            coupling.pre_expression = bare.sub(r"\1_j", coupling.pre_expression)
    return coupling


def coupling_data(data: Any, where: str = "<text>", lines: dict | None = None) -> Any:
    """brainspec's coupling data of a TVB-O coupling file (see the module docstring).

    >>> coupling_data({"name": "Linear", "pre_expression": {"rhs": "x_j", "latex": False},
    ...                "post_expression": {"rhs": "a*gx + b"}, "delayed": True})
    {'name': 'Linear', 'pre_expression': 'x_j', 'post_expression': 'a*gx + b', 'extensions': {'delayed': True}}
    """
    if not isinstance(data, dict):
        return data
    reader = _Files(where, lines)
    out = reader.coupling(data)
    if reader.extensions:
        out["extensions"] = dict(sorted(reader.extensions.items()))
    return out


def continuation_data(data: Any, where: str = "<text>", lines: dict | None = None) -> Any:
    """brainspec's data of one TVB-O continuation (its ``dynamics``, named, checks the free
    parameters; what has no field in :class:`~brainspec.schema.Continuation` is left out: read
    the file with ``SimulationExperiment.from_yaml`` to keep it)."""
    if not isinstance(data, dict):
        return data
    reader = _Files(where, lines)
    name = data.get("name") or "continuation"
    dynamics = reader.dynamics(data["dynamics"]) if data.get("dynamics") else None
    return reader.continuation(name, data, (), dynamics)


def experiment_data(data: Any, where: str = "<text>", lines: dict | None = None) -> Any:
    """brainspec's experiment data of a TVB-O experiment (or continuation) file."""
    if not isinstance(data, dict):
        return data
    return _Files(where, lines).experiment(data)
