"""Safe YAML loading of specifications, with file:line in error messages.

Only plain data is read: mappings, sequences and scalars with YAML's standard tags. Tags that
construct Python objects, aliases (``*name``, which also rules out "billion laughs" documents) and
duplicate keys are refused with a :class:`brainspec.SpecError`. Floats may be written ``1e-3``.
Files are read as UTF-8 (a byte-order mark is allowed); other encodings, folders, unreadable
files and values that cannot be read (integers of thousands of digits, impossible dates) are
refused with a :class:`~brainspec.SpecError` naming the file, the line and the field.

Long lists of numbers (a sparse connectome's edge columns) take a fast path both ways: plain
decimal numbers are tagged, read and written without PyYAML's per-scalar Python code (same data,
same text), a list's numbers get line entries only where a line starts, and the garbage
collector is paused while the nodes are built.

Examples
--------
>>> data, lines = load_yaml("a: 1\\nb:\\n  c: 1e-3\\n")
>>> data, lines[("b", "c")]
({'a': 1, 'b': {'c': 0.001}}, 3)
>>> load_yaml("a: !!python/object/apply:os.system ['echo hi']")
Traceback (most recent call last):
...
brainspec.errors.SpecError: <text>:1: tag 'tag:yaml.org,2002:python/object/apply:os.system' is not allowed; a specification holds plain data only
>>> load_yaml("when: 2024-02-30")
Traceback (most recent call last):
...
brainspec.errors.SpecError: <text>:1: when: cannot read '2024-02-30' as a date (day is out of range for month)
  hint: quote it to keep it as text: '2024-02-30'
"""

from __future__ import annotations

import codecs
import gc
import re
from contextlib import contextmanager
from itertools import chain, compress
from operator import attrgetter, ne
from pathlib import Path
from typing import Any

import yaml

from brainspec.errors import SpecError

__all__ = [
    "MAX_BYTES",
    "Dumper",
    "decode_text",
    "load_any",
    "load_spec",
    "load_yaml",
    "read_source",
]

#: the largest YAML document read (bytes)
MAX_BYTES = 50_000_000

_MAP_TAG = "tag:yaml.org,2002:map"
_SEQ_TAG = "tag:yaml.org,2002:seq"
_SCALAR_TAGS = {
    f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "timestamp")
}
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"

#: a plain decimal integer (group 1; no leading zero: YAML 1.1 reads ``012`` as octal; at most
#: 18 digits, so it always fits) or float (with a point or an exponent; no ``_``, no base 60):
#: PyYAML's resolvers give these the int and float tags, and ``int()``/``float()`` their values
_DECIMAL = re.compile(
    r"[-+]?(?:(0|[1-9][0-9]{0,17})|[0-9]+(?:\.[0-9]*(?:[eE][-+]?[0-9]+)?|[eE][-+]?[0-9]+))"
)
_READ = {_INT_TAG: int, _FLOAT_TAG: float}  # ``!!float 5`` is 5.0; ``!!int 1.5`` an error
_TAG, _VALUE, _ROW = attrgetter("tag"), attrgetter("value"), attrgetter("start_mark.line")

#: a list of numbers has a line entry for the first number of each line and every this many
_LINE_STEP = 64

#: the float reprs without a point, as ``SafeRepresenter.represent_float`` writes them
_SPECIAL_FLOATS = {"nan": ".nan", "inf": ".inf", "-inf": "-.inf"}

#: the largest float is just below 2**1024, about 1.8e308
_FLOAT_BITS, _FLOAT_DIGITS = 1024, 309

#: what a scalar of each tag is called in messages
_KINDS = {"int": "an integer", "float": "a number", "bool": "true or false", "timestamp": "a date"}

_UTF8_HINT = "save the file as UTF-8 (in most editors: Save As..., encoding UTF-8)"


@contextmanager
def _gc_paused():
    """Pause Python's cyclic garbage collector while the nodes of a document are built: its
    passes over a million nodes (which hold no garbage cycles) took as long as the YAML work."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class _DecimalResolver:
    """Tags plain decimal numbers (:data:`_DECIMAL`) at once, with the tag PyYAML's resolvers
    give them; every other scalar goes through those resolvers."""

    def resolve(self, kind, value, implicit):
        if kind is yaml.ScalarNode and implicit[0]:
            match = _DECIMAL.fullmatch(value)
            if match:
                return _INT_TAG if match.lastindex else _FLOAT_TAG
        return super().resolve(kind, value, implicit)


class _Loader(_DecimalResolver, getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader (libyaml's when present) reading ``1e-3`` as a float.

    Aliases are refused while the node graph is walked: an alias is a node met twice.
    """


class Dumper(_DecimalResolver, getattr(yaml, "CSafeDumper", yaml.SafeDumper)):
    """SafeDumper that reads scalars as :class:`_Loader` does, so it quotes ``'1e-3'`` strings,
    and writes lists of numbers (matrix rows, values per node) on one line.

    >>> print(yaml.dump({"s": "1e-3", "w": [1, -0.0, 1e22, float("inf")]}, Dumper=Dumper), end="")
    s: '1e-3'
    w: [1, -0.0, 1.0e+22, .inf]
    """

    def represent(self, data):
        with _gc_paused():
            super().represent(data)

    def represent_list(self, data):
        if data and {*map(type, data)} <= {int, float}:
            return self._numbers(data)
        flow = bool(data) and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) for x in data
        )
        return self.represent_sequence(_SEQ_TAG, data, flow_style=flow or None)

    def _numbers(self, data: list) -> yaml.SequenceNode:
        """The flow sequence of a list of ``int`` and ``float``, its scalars written as
        ``represent_int`` and ``represent_float`` write them, without a call per number."""
        style, nodes = self.default_style, []
        for x in data:
            text, tag = repr(x), _INT_TAG if type(x) is int else _FLOAT_TAG
            if "." not in text and tag is _FLOAT_TAG:  # 1e+22 -> 1.0e+22, inf -> .inf
                text = _SPECIAL_FLOATS.get(text) or text.replace("e", ".0e", 1)
            nodes.append(yaml.ScalarNode(tag, text, style=style))
        node = yaml.SequenceNode(_SEQ_TAG, nodes, flow_style=True)
        if self.alias_key is not None:
            self.represented_objects[self.alias_key] = node
        return node


Dumper.add_representer(list, Dumper.represent_list)


_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")
for _cls in (_Loader, Dumper):
    _cls.add_implicit_resolver(_FLOAT_TAG, _EXPONENT_FLOAT, list("-+0123456789"))


class _YAMLProblem(Exception):
    def __init__(self, line: int, message: str, hint: str | None = None):
        self.line = line
        self.message = message
        self.hint = hint


def decode_text(raw: bytes, where: str) -> str:
    """The UTF-8 text of a file's bytes (a byte-order mark is dropped).

    Anything else (UTF-16, Latin-1, a binary file) is a :class:`SpecError` naming ``where``
    and the line of the first bad byte, with the hint to save the file as UTF-8.

    >>> decode_text(b"\\xef\\xbb\\xbfname: x", "m.yaml")
    'name: x'
    >>> decode_text("name: Caf\\xe9".encode("latin-1"), "m.yaml")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: m.yaml:1: not UTF-8 text (byte 0xe9 cannot start or continue a UTF-8 character)
      hint: save the file as UTF-8 (in most editors: Save As..., encoding UTF-8)
    """
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)) or b"\x00" in raw:
        raise SpecError(
            f"{where}: not UTF-8 text (UTF-16 or UTF-32 text, or binary data)",
            hint=_UTF8_HINT,
        )
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        raise SpecError(
            f"{where}:{line}: not UTF-8 text "
            f"(byte 0x{raw[err.start]:02x} cannot start or continue a UTF-8 character)",
            hint=_UTF8_HINT,
        ) from None


def _is_path(source: str | Path) -> bool:
    """A :class:`~pathlib.Path`, or one line of text ending in ``.yaml`` or ``.yml``."""
    return isinstance(source, Path) or (
        "\n" not in source and source.strip().lower().endswith((".yaml", ".yml"))
    )


def _read_file(path: Path) -> bytes:
    """The bytes of a YAML file, or a SpecError saying why it cannot be read."""
    if path.is_dir():
        raise SpecError(f"{path} is a folder, not a YAML file", hint="give the path of a file")
    if not path.exists():
        where = "" if path.is_absolute() else f" (relative to the current folder {Path.cwd()})"
        raise SpecError(f"no such YAML file: {path}", hint=f"check the path{where}")
    if not path.is_file():
        raise SpecError(f"{path} is not a regular file", hint="give the path of a YAML file")
    try:
        if path.stat().st_size > MAX_BYTES:
            raise SpecError(f"{path}: the file is larger than {MAX_BYTES} bytes")
        return path.read_bytes()
    except OSError as err:
        raise SpecError(
            f"cannot read the YAML file {path}: {err.strerror or err}",
            hint="check that the file exists and that you may read it",
        ) from None


def read_source(source: str | Path, name: str = "<text>") -> tuple[str, str]:
    """``(text, name)`` from YAML text (called ``name`` in messages) or the path of a file.

    >>> read_source("a: 1")
    ('a: 1', '<text>')
    >>> read_source("/missing/model.yaml")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: no such YAML file: /missing/model.yaml
      hint: check the path
    """
    if not _is_path(source):
        return source, name
    path = Path(source)
    return decode_text(_read_file(path), str(path)), str(path)


def load_yaml(text: str, name: str = "<text>") -> tuple[Any, dict[tuple, int]]:
    """Parse YAML text safely; return the data and a map from key paths to line numbers."""
    if len(text) > MAX_BYTES:
        raise SpecError(f"{name}: the document is larger than {MAX_BYTES} bytes")
    loader = _Loader(text)
    lines: dict[tuple, int] = {}
    try:
        with _gc_paused():
            node = loader.get_single_node()
            if node is None:
                raise SpecError(f"{name}: the document is empty")
            return _construct(loader, node, (), lines, set() if "&" in text else None), lines
    except _YAMLProblem as err:
        raise SpecError(f"{name}:{err.line}: {err.message}", hint=err.hint) from None
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        line = f":{mark.line + 1}" if mark is not None else ""
        raise SpecError(f"{name}{line}: invalid YAML: {err.problem or err}") from None
    except yaml.YAMLError as err:
        raise SpecError(f"{name}: invalid YAML: {err}") from None
    except RecursionError:
        raise SpecError(f"{name}: the document is nested too deeply") from None
    finally:
        loader.dispose()


def _tag_problem(tag: str) -> str:
    return f"tag '{tag}' is not allowed; a specification holds plain data only"


def _field(path: tuple) -> str:
    """A key path as it is written in messages.

    >>> _field(("parameters", "k", "value")), _field(("nodes", 0, "label")), _field(())
    ('parameters.k.value', 'nodes[0].label', 'the document')
    """
    text = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path).lstrip(".")
    return text or "the document"


def _shown(text: str) -> str:
    """A scalar's text, shortened for a message."""
    return text if len(text) <= 40 else f"{text[:20]}...{text[-10:]}"


def _too_large(node, path: tuple) -> _YAMLProblem:
    return _YAMLProblem(
        node.start_mark.line + 1,
        f"{_field(path)}: the integer {_shown(node.value)} ({len(node.value)} characters) "
        "is too large",
        hint="numbers in a specification must fit a float (at most about 1.8e308): "
        "write it with an exponent, e.g. 1.5e300",
    )


def _scalar(loader: _Loader, node, path: tuple) -> Any:
    """The value of a scalar node; one that cannot be built is a :class:`_YAMLProblem`.

    Integers beyond a float's range are refused (Python cannot even read decimal ones of more
    than ``sys.get_int_max_str_digits()`` digits), and dates must exist (not ``2024-02-30``).
    """
    try:
        value = loader.construct_object(node, deep=True)
    except (ValueError, KeyError, AttributeError) as err:
        if node.tag == _INT_TAG and sum(c.isdigit() for c in node.value) > _FLOAT_DIGITS:
            raise _too_large(node, path) from None
        kind = _KINDS.get(node.tag.rsplit(":", 1)[-1], node.tag)
        reason = f" ({err})" if isinstance(err, ValueError) else ""
        raise _YAMLProblem(
            node.start_mark.line + 1,
            f"{_field(path)}: cannot read {_shown(node.value)!r} as {kind}{reason}",
            hint=f"quote it to keep it as text: '{_shown(node.value)}'",
        ) from None
    if isinstance(value, int) and value.bit_length() > _FLOAT_BITS:
        raise _too_large(node, path)
    return value


def _plain_numbers(items: list, path: tuple, lines: dict[tuple, int], seen) -> list | None:
    """The values of a sequence's items when each is an int or float scalar in plain decimal
    (:data:`_DECIMAL`), as PyYAML's constructors give them, read in C loops rather than a call
    per item; ``None`` (and nothing recorded) for any other sequence, or one holding an alias.

    The lines of the first item of each line and of every ``_LINE_STEP``-th are recorded: the
    others are on the line of the closest one before them (:func:`_line_of`).
    """
    if not items or {*map(type, items)} != {yaml.ScalarNode}:
        return None
    ids = [] if seen is None else list(map(id, items))
    tags, values = list(map(_TAG, items)), list(map(_VALUE, items))
    if len({*ids}) < len(ids) or (seen and not seen.isdisjoint(ids)) or {*tags} - _READ.keys():
        return None
    if not all(map(_DECIMAL.fullmatch, values)):
        return None
    try:  # int() refuses a float's text, as PyYAML's constructor does
        if len({*tags}) == 1:
            out = list(map(_READ[tags[0]], values))
        else:
            out = [_READ[tag](value) for tag, value in zip(tags, values, strict=True)]
    except ValueError:
        return None
    if seen is not None:
        seen.update(ids)
    rows = list(map(_ROW, items))
    starts = compress(range(1, len(rows)), map(ne, rows[1:], rows))  # of the lines after the first
    lines.update(((*path, i), rows[i] + 1) for i in chain(range(0, len(rows), _LINE_STEP), starts))
    return out


def _construct(loader: _Loader, node, path: tuple, lines: dict[tuple, int], seen) -> Any:
    """The data of a node; ``seen`` holds the ids of the nodes met (an alias is a node met
    twice), or is ``None`` for a document without ``&``: without an anchor there is no alias."""
    line = node.start_mark.line + 1
    if seen is not None:
        if id(node) in seen:
            raise _YAMLProblem(line, "aliases (*name) are not allowed")
        seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        if node.tag != _MAP_TAG:
            raise _YAMLProblem(line, _tag_problem(node.tag))
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise _YAMLProblem(key_node.start_mark.line + 1, "keys must be plain scalars")
            key = _construct(loader, key_node, path, lines, seen)
            if key == "<<":
                raise _YAMLProblem(key_node.start_mark.line + 1, "merge keys (<<) are not allowed")
            if key in out:
                raise _YAMLProblem(key_node.start_mark.line + 1, f"duplicate key '{key}'")
            lines[(*path, key)] = key_node.start_mark.line + 1
            out[key] = _construct(loader, value_node, (*path, key), lines, seen)
        return out
    if isinstance(node, yaml.SequenceNode):
        if node.tag != _SEQ_TAG:
            raise _YAMLProblem(line, _tag_problem(node.tag))
        numbers = _plain_numbers(node.value, path, lines, seen)
        if numbers is not None:
            return numbers
        out_list = []
        for i, item in enumerate(node.value):
            lines[(*path, i)] = item.start_mark.line + 1
            out_list.append(_construct(loader, item, (*path, i), lines, seen))
        return out_list
    if node.tag not in _SCALAR_TAGS:
        raise _YAMLProblem(line, _tag_problem(node.tag))
    return _scalar(loader, node, path)


def _line_of(loc: tuple, lines: dict[tuple, int]) -> int | None:
    """The line of a field, of an item of a list of numbers (that of the closest item before it
    with a line entry, fewer than ``_LINE_STEP`` back), or of the closest field above it.

    >>> _, lines = load_yaml("a: [1, 2,\\n  3]\\nb: 0")
    >>> [_line_of(("a", i), lines) for i in range(3)], _line_of(("b", "c"), lines)
    ([1, 1, 2], 3)
    """
    path = tuple(p for p in loc if isinstance(p, int) or "[" not in str(p))
    while path:
        if path in lines:
            return lines[path]
        *head, last = path
        if isinstance(last, int) and not isinstance(last, bool):
            for i in range(last - 1, max(last - _LINE_STEP, -1), -1):
                if (*head, i) in lines:
                    return lines[(*head, i)]
        path = path[:-1]
    return None


def load_spec(cls, source: str | Path, *, name: str = "<text>", dialect: str | None = None):
    """Load a specification class (e.g. Dynamics) from YAML text (called ``name`` in messages)
    or a file.

    ``dialect`` is ``"brainspec"``, ``"tvbo"`` (TVB-O's files, :mod:`brainspec.io.tvbo`) or
    ``None``: TVB-O's when the document holds a field only TVB-O writes, else brainspec's.
    """
    text, name = read_source(source, name)
    data, lines = load_yaml(text, name)
    if dialect not in (None, "brainspec", "tvbo"):
        raise SpecError(f"unknown dialect {dialect!r}", hint="choose 'brainspec' or 'tvbo'")
    if dialect != "brainspec":
        from brainspec.io.tvbo import translate

        data = translate(cls.__name__, data, name, forced=dialect == "tvbo", lines=lines)
    return _validate(cls, data, lines, name)


def load_any(source: str | Path):
    """Load a SimulationExperiment when the document has ``dynamics``, else a Dynamics (either in
    TVB-O's dialect when it is written so: :mod:`brainspec.io.tvbo`)."""
    from brainspec.io.tvbo import translate
    from brainspec.schema import Dynamics, SimulationExperiment

    text, name = read_source(source)
    data, lines = load_yaml(text, name)
    experiment = isinstance(data, dict) and bool({"dynamics", "local_dynamics"} & set(data))
    cls = SimulationExperiment if experiment else Dynamics
    return _validate(cls, translate(cls.__name__, data, name, lines=lines), lines, name)


def _validate(cls, data: Any, lines: dict[tuple, int], name: str):
    if not isinstance(data, dict):
        looks_like_a_path = isinstance(data, str) and name == "<text>" and "." in data
        raise SpecError(
            f"{name}: expected a mapping of fields at the top, got {type(data).__name__}",
            hint="to read a file, give a pathlib.Path or a name ending in .yaml or .yml"
            if looks_like_a_path
            else None,
        )
    if cls.__name__ == "Dynamics" and "dynamics" in data:
        raise SpecError(
            f"{name}: this document is a simulation experiment",
            hint="load it with SimulationExperiment.from_yaml",
        )
    try:
        return cls.model_validate(data)
    except SpecError as err:
        found = [_line_of(loc, lines) for loc in getattr(err, "locations", [])]
        where = ", ".join(f"{name}:{n}" for n in dict.fromkeys(found) if n is not None)
        if not where:
            raise
        raise SpecError(f"{err.message}\n  at {where}", hint=err.hint) from None
