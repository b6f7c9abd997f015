"""brainspec's model database: one YAML file per model in ``brainspec/models/data``.

Every model of The Virtual Brain's simulator (``tvb.simulator.models``) is here under TVB's
names for the model, its state variables and its parameters, with TVB's default values, together
with classic dynamical systems (oscillators, chaotic flows, neuron models, maps). Each file cites
the literature it follows (with a DOI).

:func:`list_models` names the models, :func:`load_model` returns a fresh
:class:`~brainspec.schema.Dynamics` (editing it changes nothing in the database) and
:func:`overview` a table of them all. Files are read on first use, never on ``import brainspec``.
:func:`register_model` adds a model of one's own, found by name like the database's.

Classification (``model_type``)
-------------------------------
- ``neural_mass``: a lumped population model of named populations (mean potentials, synaptic
  filters, rates): Jansen-Rit (TVB's and the 1995 original), Zetterberg-Jansen, Wilson-Cowan,
  Larter-Breakspear, Hopfield, Epileptor3DStefanescuMcDonald, and two models that are also
  derived mean fields but that the workshop lists as neural masses: CakanObermayer (aLN) and
  Gast-Schmidt-Knösche (SD, SF).
- ``mean_field``: a reduction derived from a network of spiking (or biophysical) neurons:
  Montbrió-Pazó-Roxin, Coombes-Byrne (4D and 2D), Dumont-Gutkin, KIonEx, the Wong-Wang
  "dynamic mean field" family (ReducedWongWang, ReducedWongWangExcInh, DecoBalancedExcInh),
  Zerlaut (first and second order) and the mode decompositions of Stefanescu & Jirsa
  (ReducedSetFitzHughNagumo, ReducedSetHindmarshRose).
- ``phenomenological``: a normal form or caricature chosen for its dynamics rather than derived
  from physiology: the Epileptor family (Epileptor, Epileptor2D, EpileptorRestingState,
  EpileptorCodim3, EpileptorCodim3SlowMod), Generic2dOscillator, SupHopf, Linear, the
  Balloon-Windkessel hemodynamics, Stuart-Landau and the Hopf normal form.
- ``phase_oscillator``: a phase on the circle (Kuramoto).
- ``spiking``: a single-neuron model with spikes (Hodgkin-Huxley, Morris-Lecar, FitzHugh-Nagumo,
  Hindmarsh-Rose).
- ``generic``: other dynamical systems (mechanics, chaotic flows, ecology, maps).

Examples
--------
>>> names = list_models()
>>> names == sorted(names) and "JansenRit" in names
True
>>> list(load_model("JansenRit").state_variables)
['y0', 'y1', 'y2', 'y3', 'y4', 'y5']
>>> load_model("JansenRitt")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown model 'JansenRitt' (did you mean 'JansenRit' or 'JansenRit1995'?)
  hint: Dynamics.list_db() lists the models
"""

from __future__ import annotations

import copy
import functools
import re
from dataclasses import dataclass
from importlib import resources
from typing import TYPE_CHECKING, Any

from brainspec.errors import SpecError, did_you_mean

if TYPE_CHECKING:
    from brainspec.schema.dynamics import Dynamics

__all__ = ["ModelTable", "list_models", "load_model", "overview", "register_model"]

_COLUMNS = ("name", "type", "states", "parameters", "reference")


def _data_dir():
    return resources.files("brainspec.models") / "data"


@functools.cache
def _files() -> dict[str, Any]:
    """``name -> resource`` of every model file (the name is the file's stem)."""
    return {
        entry.name[: -len(".yaml")]: entry
        for entry in _data_dir().iterdir()
        if entry.name.endswith(".yaml") and entry.is_file()
    }


#: name -> the data of a model of one's own (:func:`register_model`)
_REGISTERED: dict[str, dict[str, Any]] = {}


def _plain(name: str) -> dict[str, Any]:
    """The plain data of a registered model or a model file (never handed out: copies are)."""
    registered = _REGISTERED.get(name)
    return registered if registered is not None else _file_data(name)


@functools.cache
def _file_data(name: str) -> dict[str, Any]:
    """The plain data of one model file, parsed once."""
    from brainspec.io.yaml import load_yaml

    text = _files()[name].read_text(encoding="utf-8")
    data, _ = load_yaml(text, f"brainspec/models/data/{name}.yaml")
    if not isinstance(data, dict) or data.get("name") != name:
        raise SpecError(f"brainspec/models/data/{name}.yaml: its name must be '{name}'")
    return data


def _known(name: str) -> str:
    names = _files().keys() | _REGISTERED.keys()
    if name not in names:
        raise SpecError(
            f"unknown model '{name}'{did_you_mean(name, names)}",
            hint="Dynamics.list_db() lists the models",
        )
    return name


def register_model(dynamics: Dynamics) -> str:
    """Add a model of one's own under its ``name``: :func:`load_model`, ``Dynamics.from_db``,
    :func:`list_models` and an experiment's ``dynamics: <name>`` then find it.

    The model's data is copied (editing the object later changes nothing registered).
    Registering the same definition again is a no-op; a database model's name or another
    definition's is refused. A specification holds its model in full, so a file written with
    it loads anywhere; only a name needs the registration.

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> register_model(Dynamics(name="DocDecay", state_variables={"x": {"equation": "-x"}}))
    'DocDecay'
    >>> "DocDecay" in list_models() and list(load_model("DocDecay").state_variables)
    ['x']
    >>> _ = _REGISTERED.pop("DocDecay")  # leave the registry as it was
    >>> register_model(load_model("JansenRit"))
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: model 'JansenRit' is in brainspec's database
      hint: give your model another name
    """
    name = dynamics.name
    if not name:
        raise SpecError("a registered model needs a name", hint="set Dynamics(name=...)")
    if name in _files():
        raise SpecError(
            f"model '{name}' is in brainspec's database", hint="give your model another name"
        )
    data = dynamics.to_data()
    if _REGISTERED.get(name, data) != data:
        raise SpecError(
            f"model '{name}' is registered with another definition",
            hint="give the new model another name",
        )
    _REGISTERED[name] = data
    return name


def list_models(model_type: str | None = None) -> list[str]:
    """Sorted names of the database's models, optionally only those of one ``model_type``.

    Examples
    --------
    >>> list_models(model_type="phase_oscillator")
    ['Kuramoto']
    """
    names = sorted(_files().keys() | _REGISTERED.keys())
    if model_type is None:
        return names
    types = {_plain(n).get("model_type") for n in names}
    if model_type not in types:
        raise SpecError(
            f"no model has model_type '{model_type}'{did_you_mean(model_type, types - {None})}",
            hint="choose one of " + ", ".join(sorted(t for t in types if t)),
        )
    return [n for n in names if _plain(n).get("model_type") == model_type]


def load_model(name: str) -> Dynamics:
    """A fresh :class:`~brainspec.schema.Dynamics` of the database model ``name``.

    The file is parsed once; every call validates a new copy of its data, so editing the result
    never changes what the next call returns.

    Examples
    --------
    >>> a = load_model("SpringMass")
    >>> a.parameters["k"].value = 5.0
    >>> load_model("SpringMass").parameters["k"].value
    0.0001
    """
    from brainspec.schema.dynamics import Dynamics

    return Dynamics.model_validate(copy.deepcopy(_plain(_known(name))))


def _short_reference(references: list[str]) -> str:
    """``'Jansen & Rit 1995'`` from ``'Jansen BH, Rit VG (1995) ...'`` (first reference)."""
    if not references:
        return ""
    ref = " ".join(references[0].split())
    match = re.match(r"(?P<authors>[^()]*?)\s*\((?P<year>\d{4})[a-z]?\)", ref)
    if not match:
        return ref[:40]
    authors = [a.strip() for a in match["authors"].split(",") if a.strip()]
    surnames = [re.sub(r"\s+[A-Z]{1,3}$", "", a) for a in authors]
    if len(surnames) == 1:
        who = surnames[0]
    elif len(surnames) == 2:
        who = f"{surnames[0]} & {surnames[1]}"
    else:
        who = f"{surnames[0]} et al."
    return f"{who} {match['year']}"


@dataclass(frozen=True)
class ModelTable:
    """The database as rows of ``name, type, states, parameters, reference``.

    ``str()`` gives aligned columns for a terminal, ``_repr_markdown_`` a table for notebooks;
    it is a sequence of row dicts otherwise (``len``, indexing, iteration).

    Examples
    --------
    >>> table = overview()
    >>> row = next(r for r in table if r["name"] == "SpringMass")
    >>> row["type"], row["states"], row["parameters"]
    ('generic', 2, 2)
    >>> print(str(table).splitlines()[0])  # doctest: +NORMALIZE_WHITESPACE
    name  type  states  parameters  reference
    """

    rows: tuple[dict[str, Any], ...]

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def __getitem__(self, index):
        return self.rows[index]

    def names(self) -> list[str]:
        """The model names, in the table's (sorted) order."""
        return [row["name"] for row in self.rows]

    def __str__(self) -> str:
        cells = [list(_COLUMNS)] + [[str(row[c]) for c in _COLUMNS] for row in self.rows]
        widths = [max(len(line[i]) for line in cells) for i in range(len(_COLUMNS))]
        numeric = {2, 3}
        lines = []
        for n, line in enumerate(cells):
            parts = [
                cell.rjust(w) if (i in numeric and n) else cell.ljust(w)
                for i, (cell, w) in enumerate(zip(line, widths, strict=True))
            ]
            lines.append("  ".join(parts).rstrip())
            if n == 0:
                lines.append("  ".join("-" * w for w in widths))
        return "\n".join(lines)

    def __repr__(self) -> str:
        return f"<ModelTable of {len(self.rows)} models>"

    def _repr_markdown_(self) -> str:
        head = "| " + " | ".join(_COLUMNS) + " |"
        rule = "| --- | --- | ---: | ---: | --- |"
        body = [
            "| " + " | ".join(str(row[c]).replace("|", "\\|") for c in _COLUMNS) + " |"
            for row in self.rows
        ]
        return "\n".join([head, rule, *body])


def overview() -> ModelTable:
    """A :class:`ModelTable` of every model: name, type, states, parameters, reference."""
    rows = []
    for name in list_models():
        data = _plain(name)
        rows.append(
            {
                "name": name,
                "type": data.get("model_type") or "",
                "states": len(data.get("state_variables") or {}),
                "parameters": len(data.get("parameters") or {}),
                "reference": _short_reference(list(data.get("references") or [])),
            }
        )
    return ModelTable(tuple(rows))
