"""TVB-O's YAML dialect: its model files read as brainspec specifications.

TVB-O (the ontology and database of The Virtual Brain) writes models much as brainspec does,
with a few differences this module translates:

- ontology metadata (``iri``, ``label``, ``definition``, ``grounding``): kept as they are, they
  are brainspec fields too (:mod:`brainspec.schema.ontology`);
- conditional derived variables (``conditional: true`` with ``cases``, each a ``condition`` and
  an ``equation``) become ``piecewise(c1, v1, ..., default)``;
- a function's ``arguments`` are a mapping (``{x: {}}``), brainspec's a list;
- unit names such as ``Millivolt`` or ``n/C`` become pint's (``mV``, ``1/nC``);
- fields that mean nothing here but harm nothing (``output``, ``cse``, ``has_reference``,
  ``symbol``, ``distribution``, ``explored_values``, a coupling input's ``local`` ...) are kept
  in the specification's ``extensions`` by their dotted path and written back by
  ``render("tvbo")`` (:mod:`brainspec.render.tvbo`);
- code (``source_code: "jnp.mean(...)"``, ``callable: {module: ...}``) is never executed: a
  function of a known name is mapped onto brainspec's own, anything else is a
  :class:`~brainspec.SpecError`.

A document is read in this dialect when ``dialect="tvbo"`` is given or when it holds a field only
TVB-O writes (:func:`is_tvbo`); a document in brainspec's own dialect is never read this way, so
a misspelt field there is still refused with a did-you-mean.

Examples
--------
>>> text = '''
... name: Decay
... iri: tvbo:Decay
... parameters:
...   a: {value: 0.5, unit: Per_millisecond, definition: rate, domain: {lo: 0, hi: 1, step: 0.1}}
... derived_variables:
...   r:
...     equation: {lhs: r, rhs: 'Piecewise((x, x > 0), (0, True))', latex: false}
...     conditional: true
...     cases:
...     - {condition: x > 0, equation: {rhs: x}}
...     - {condition: 'True', equation: {rhs: '0'}}
... state_variables:
...   x: {equation: {lhs: 'Derivative(x, t)', rhs: -a*r}, initial_value: 1.0}
... output: {x: x}
... '''
>>> from brainspec import Dynamics
>>> d = Dynamics.from_yaml(text)
>>> d.derived_variables["r"].equation.rhs, d.parameters["a"].unit
('piecewise(x > 0, x, 0)', 'per_ms')
>>> sorted(d.extensions)
['derived_variables.r.conditional', 'output']
>>> Dynamics.from_yaml(text.replace("definition", "definiton"))
Traceback (most recent call last):
...
brainspec.errors.SpecError: <text>:5: parameters.a.definiton: not a field of TVB-O's model files (did you mean 'definition' or 'description'?)
"""

from __future__ import annotations

from typing import Any

from brainspec.errors import SpecError, did_you_mean
from brainspec.io.tvbo_expressions import from_tvbo, is_sympy_spelling

__all__ = [
    "FUNCTION_NAMES",
    "UNITS",
    "dynamics_data",
    "is_tvbo",
    "translate",
    "unit_from_tvbo",
    "unit_to_tvbo",
]

#: TVB-O's unit names (as they appear in its files) and the pint-readable ones they mean
UNITS: dict[str, str] = {
    "Millivolt": "mV",
    "Volt": "V",
    "Millisecond": "ms",
    "Second": "s",
    "Hertz": "Hz",
    "Kilohertz": "kHz",
    "Per_millisecond": "per_ms",
    "Per_second": "per_s",
    "Per_millivolt": "per_mV",
    "Nanoampere": "nA",
    "Picoampere": "pA",
    "Nanosiemens": "nS",
    "Picofarad": "pF",
    "Millimetre": "mm",
    "Millimeter": "mm",
    "Millimetre_per_millisecond": "mm/ms",
    "Dimensionless": "dimensionless",
    "n/C": "1/nC",
    "p/C": "1/pC",
    "1/mV": "per_mV",
    "1/ms": "per_ms",
}
_UNITS_BACK = {v: k for k, v in UNITS.items() if not k[0].isdigit() and "/" not in k}

#: code TVB-O names in ``source_code`` or ``callable``, mapped onto brainspec's functions
FUNCTION_NAMES: dict[str, str] = {
    "jnp.exp": "exp",
    "jnp.tanh": "tanh",
    "jnp.sqrt": "sqrt",
    "jnp.log": "log",
    "jnp.abs": "abs",
    "jnp.sin": "sin",
    "jnp.cos": "cos",
    "np.exp": "exp",
    "np.tanh": "tanh",
    "np.sqrt": "sqrt",
}

# -- what each place of a TVB-O model file holds ------------------------------------------------
#: fields mapped onto brainspec's, per kind of entry; ``None`` is the document itself
_MAPPED: dict[str | None, set[str]] = {
    None: {
        "name", "iri", "label", "description", "definition", "grounding", "model_type",
        "references", "number_of_modes", "parameters", "state_variables", "derived_variables",
        "derived_parameters", "functions", "coupling_inputs", "autonomous", "system_type",
        "time_unit",
    },
    "parameters": {
        "name", "label", "value", "default", "description", "unit", "domain", "iri",
        "definition", "grounding",
    },
    "state_variables": {
        "name", "description", "equation", "unit", "record", "variable_of_interest",
        "coupling_variable", "equation_type", "equation_order", "initial_value", "domain",
        "boundaries", "iri", "label", "definition", "grounding",
    },
    "derived_variables": {"name", "description", "equation", "unit", "record"},
    "derived_parameters": {"name", "description", "equation", "unit"},
    "functions": {"name", "description", "arguments", "equation"},
    "coupling_inputs": {"name", "description", "unit"},
}  # fmt: skip
#: fields kept as they are (in ``extensions``), per kind of entry
_KEPT: dict[str | None, set[str]] = {
    None: {"has_reference", "output", "cse", "modes", "noise", "type"},
    "parameters": {"explored_values", "symbol", "shape", "heterogeneous", "free"},
    "state_variables": {"distribution", "noise", "symbol"},
    "derived_variables": {
        "conditional", "cases", "symbol", "iri", "label", "definition", "grounding",
    },
    "derived_parameters": {"symbol", "iri", "label", "definition", "grounding"},
    "functions": {"definition", "symbol", "iri", "label", "grounding", "source_code", "callable"},
    "coupling_inputs": {"local", "dimension", "symbol", "label", "definition", "iri"},
}  # fmt: skip
_EQUATION = {"lhs", "rhs", "latex"}
_EQUATION_KEPT = {"definition", "description", "label", "conditionals", "pycode"}
_DOMAIN = {"lo", "hi", "step", "n", "log_scale", "enforce"}

#: fields (by kind of entry) that only TVB-O writes: one of them marks a document as TVB-O's
_MARKERS: dict[str | None, set[str]] = {
    None: {"has_reference", "output", "cse"},
    "parameters": {"explored_values", "heterogeneous", "free"},
    "state_variables": {"distribution", "noise", "symbol"},
    "derived_variables": {"conditional", "cases", "symbol", "grounding", "definition"},
    "derived_parameters": {"symbol", "definition", "grounding"},
    "functions": {"definition", "symbol", "source_code", "callable"},
    "coupling_inputs": {"local", "dimension", "symbol"},
}


def is_tvbo(data: Any) -> bool:
    """Whether a model document is in TVB-O's dialect: it holds a field only TVB-O writes.

    >>> is_tvbo({"name": "M", "coupling_inputs": {"c_glob": {}, "lc": {"local": True}}})
    True
    >>> is_tvbo({"name": "M", "parameters": {"k": {"valeu": 1.0}}})
    False

    The fields that mark it: ``has_reference``, ``output``, ``cse``; a parameter's
    ``explored_values``; a state variable's ``distribution``, ``noise`` or ``symbol``; a derived
    variable's ``conditional``, ``cases`` or ``grounding``; a function's ``definition``,
    ``source_code``, ``callable`` or ``arguments`` as a mapping; a coupling input's ``local`` or
    ``dimension``; a unit of TVB-O's names (``Millivolt``); an expression in sympy's spelling
    (``Piecewise((a, x < 0), (b, True))``, ``Abs(x)``).
    """
    if not isinstance(data, dict):
        return False
    if _MARKERS[None] & set(data):
        return True
    for kind, markers in _MARKERS.items():
        entries = data.get(kind) if kind else None
        if not isinstance(entries, dict):
            continue
        for entry in entries.values():
            if not isinstance(entry, dict):
                continue
            if markers & set(entry):
                return True
            if kind == "functions" and isinstance(entry.get("arguments"), dict):
                return True
            if isinstance(entry.get("unit"), str) and entry["unit"] in UNITS:
                return True
            eq = entry.get("equation")
            if isinstance(eq, dict) and isinstance(eq.get("latex"), str):
                return True
            if isinstance(eq, dict) and is_sympy_spelling(eq.get("rhs")):
                return True
    return False


def unit_from_tvbo(unit: Any) -> Any:
    """A TVB-O unit name as brainspec (pint) reads it; other names stay as they are.

    >>> unit_from_tvbo("Millivolt"), unit_from_tvbo("n/C"), unit_from_tvbo("mV")
    ('mV', '1/nC', 'mV')
    """
    return UNITS.get(unit, unit) if isinstance(unit, str) else unit


def unit_to_tvbo(unit: Any) -> Any:
    """brainspec's unit as TVB-O writes it (the units it writes as pint does stay as they are).

    >>> unit_to_tvbo("mV")
    'mV'
    """
    return unit


def _field(path: tuple) -> str:
    return ".".join(str(p) for p in path)


def _at(where: str, path: tuple, lines: dict | None) -> str:
    """``where:line`` of the field at ``path`` (or of the closest field above it)."""
    while path and lines:
        if path in lines:
            return f"{where}:{lines[path]}"
        path = path[:-1]
    return where


def _refuse_unknown(where: str, path: tuple, key: str, known: set[str], lines=None) -> None:
    raise SpecError(
        f"{_at(where, (*path, key), lines)}: {_field((*path, key))}: not a field of TVB-O's "
        f"model files{did_you_mean(key, sorted(known))}"
    )


class _Reader:
    """One TVB-O model document translated into brainspec's data."""

    def __init__(self, where: str, lines: dict | None = None):
        self.where = where
        self.lines = lines
        self.extensions: dict[str, Any] = {}

    def refuse(self, path: tuple, key: str, known: set[str]) -> None:
        _refuse_unknown(self.where, path, key, known, self.lines)

    def keep(self, path: tuple, value: Any) -> None:
        self.extensions[_field(path)] = value

    def equation(self, value: Any, path: tuple) -> Any:
        if not isinstance(value, dict):
            return value
        out = {}
        for key, item in value.items():
            if key == "latex" and not isinstance(item, bool):
                self.keep((*path, key), item)
            elif key == "rhs":
                out[key] = from_tvbo(item)
            elif key in _EQUATION:
                out[key] = item
            elif key in _EQUATION_KEPT:
                self.keep((*path, key), item)
            else:
                self.refuse(path, key, _EQUATION | _EQUATION_KEPT)
        return out

    def domain(self, value: Any, path: tuple) -> Any:
        if not isinstance(value, dict):
            return value
        out = {}
        for key, item in value.items():
            if key not in _DOMAIN:
                self.refuse(path, key, _DOMAIN)
            if key == "step" and item in (0, 0.0):
                self.keep((*path, key), item)  # no sampling; TVB-O writes 0 for "none"
                continue
            out[key] = item
        return out

    def entry(self, kind: str, name: str, entry: Any) -> Any:
        path = (kind, name)
        if not isinstance(entry, dict):
            return entry
        mapped, kept = _MAPPED[kind], _KEPT[kind]
        if kind == "coupling_inputs" and entry.get("dimension", 1) != 1:
            raise SpecError(
                f"{_at(self.where, (*path, 'dimension'), self.lines)}: {_field(path)}: a coupling "
                f"input of dimension {entry['dimension']} ({', '.join(map(str, entry.get('keys', [])))}) "
                "has no meaning here: each coupling input is one value per node",
                hint="give each of its parts its own coupling input",
            )
        out: dict[str, Any] = {}
        for key, value in entry.items():
            if key in kept and key not in mapped:
                self.keep((*path, key), value)
            elif key not in mapped:
                self.refuse(path, key, mapped | kept)
            elif key == "equation":
                out[key] = self.equation(value, (*path, key))
            elif key in ("domain", "boundaries"):
                out[key] = self.domain(value, (*path, key))
            elif key == "unit":
                out[key] = unit_from_tvbo(value)
            elif key == "arguments" and isinstance(value, dict):
                out[key] = list(value)
                details = {k: v for k, v in value.items() if v}
                if details:
                    self.keep((*path, key), value)
            else:
                out[key] = value
        if kind == "derived_variables" and entry.get("cases"):
            self.cases(name, entry, out)
        elif kind == "derived_variables" and "cases" in entry:
            del self.extensions[_field((*path, "cases"))]
        if kind == "functions":
            self.code(name, entry, out)
        return out

    def cases(self, name: str, entry: dict, out: dict) -> None:
        """``cases`` (a condition and an equation each) as one ``piecewise`` expression."""
        path = ("derived_variables", name, "cases")
        args: list[str] = []
        default = None
        for i, case in enumerate(entry["cases"]):
            if not isinstance(case, dict) or "condition" not in case or "equation" not in case:
                raise SpecError(
                    f"{_at(self.where, (*path, i), self.lines)}: {_field((*path, i))}: a case needs a condition and an equation",
                    hint="write {condition: x < 0, equation: {rhs: -x}}",
                )
            eq = case["equation"]
            rhs = from_tvbo(str(eq.get("rhs") if isinstance(eq, dict) else eq))
            condition = from_tvbo(str(case["condition"]).strip())
            if condition == "True":
                default = rhs
                break
            args += [condition, rhs]
        if default is None:
            default = "nan"
        del self.extensions[_field(path)]  # translated into the equation, not kept
        equation = dict(out.get("equation") or {})
        equation["rhs"] = f"piecewise({', '.join([*args, default])})"
        out["equation"] = equation

    def code(self, name: str, entry: dict, out: dict) -> None:
        """A function given as code: mapped onto brainspec's function of its name, or refused."""
        code = entry.get("source_code")
        if code is None and isinstance(entry.get("callable"), dict):
            c = entry["callable"]
            code = ".".join(str(c[k]) for k in ("module", "name") if k in c)
        if code is None or "equation" in out:
            return
        head = str(code).split("(", 1)[0].strip()
        mapped = FUNCTION_NAMES.get(head)
        if mapped is None or not out.get("arguments"):
            raise SpecError(
                f"{_at(self.where, ('functions', name), self.lines)}: functions.{name}: the function is given as code ({code!r}), "
                "which brainspec never executes",
                hint="write its body as an equation (functions."
                f"{name}.equation.rhs), or use one of brainspec's functions: "
                + ", ".join(sorted(set(FUNCTION_NAMES.values()))),
            )
        out["equation"] = {"rhs": f"{mapped}({', '.join(out['arguments'])})"}

    def document(self, data: dict) -> dict:
        out: dict[str, Any] = {}
        for key, value in data.items():
            if key in _KEPT[None]:
                self.keep((key,), value)
            elif key not in _MAPPED[None]:
                self.refuse((), key, _MAPPED[None] | _KEPT[None])
            elif key in _KEPT and isinstance(value, dict):
                out[key] = {n: self.entry(key, n, e) for n, e in value.items()}
            elif key == "references" and isinstance(value, str):
                out[key] = [value]
            else:
                out[key] = value
        previous = data.get("extensions")
        kept = {**previous, **self.extensions} if isinstance(previous, dict) else self.extensions
        if kept:
            out["extensions"] = dict(sorted(kept.items()))  # one order, however they were met
        return out


_MAPPED[None].add("extensions")


def dynamics_data(data: Any, where: str = "<text>", lines: dict | None = None) -> Any:
    """brainspec's model data of a TVB-O model document (see the module docstring).

    >>> dynamics_data({"name": "M", "functions": {"f": {"arguments": {"x": {}},
    ...                "equation": {"rhs": "2*x"}}}})["functions"]
    {'f': {'arguments': ['x'], 'equation': {'rhs': '2*x'}}}
    """
    if not isinstance(data, dict):
        return data
    return _Reader(where, lines).document(data)


def translate(
    kind: str, data: Any, where: str = "<text>", *, forced: bool = False, lines=None
) -> Any:
    """The data of a document for the specification class ``kind`` (``"Dynamics"`` ...):
    translated from TVB-O's dialect when ``forced`` or when :func:`is_tvbo` says so, else as
    it is.

    >>> translate("Dynamics", {"name": "M"})
    {'name': 'M'}
    """
    if kind == "Dynamics" and (forced or is_tvbo(data)):
        return dynamics_data(data, where, lines)
    if kind in ("Coupling", "SimulationExperiment", "Continuation"):
        from brainspec.io import tvbo_files

        if kind == "Coupling" and (forced or tvbo_files.is_tvbo_coupling(data)):
            return tvbo_files.coupling_data(data, where, lines)
        if kind == "SimulationExperiment" and (forced or tvbo_files.is_tvbo_experiment(data)):
            return tvbo_files.experiment_data(data, where, lines)
        if kind == "Continuation" and (
            forced or (isinstance(data, dict) and isinstance(data.get("free_parameters"), list))
        ):
            return tvbo_files.continuation_data(data, where, lines)
    return data
