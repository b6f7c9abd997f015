"""The base class of every specification object.

:class:`SpecModel` is a pydantic model that

- validates on construction *and* on assignment, and turns pydantic's errors into
  :class:`brainspec.SpecError` messages that name the object and the field;
- refuses unknown fields (a misspelt key is an error, not silently dropped);
- dumps itself to plain data (:meth:`SpecModel.to_data`) in field order, leaving out what is unset
  (``None``) or empty, which is the form :mod:`brainspec.render.yaml` writes.

Examples
--------
>>> from brainspec.schema import Parameter
>>> p = Parameter(value=0.0001, unit="N_per_m")
>>> p.to_data()
{'value': 0.0001, 'unit': 'N_per_m'}
>>> p.value = "stiff"
Traceback (most recent call last):
...
brainspec.errors.SpecError: Parameter.value: input should be a valid number, unable to parse string as a number (got 'stiff')
"""

from __future__ import annotations

import contextlib
import contextvars
from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, ValidationError

from brainspec.errors import SpecError

__all__ = [
    "BEHAVIOUR",
    "QuietDefaults",
    "SpecModel",
    "behaviour",
    "data_of",
    "reading",
    "spec_error_from_validation",
]

#: what the specification classes do beyond holding data (parse, run, analyse, plot, render,
#: load) and how results plot, by ``"Class.method"``: registered by :mod:`brainspec.api`, the
#: facade, so that the schema and the results import nothing above themselves
BEHAVIOUR: dict[str, Any] = {}


def behaviour(name: str):
    """The implementation of ``name`` (``"Dynamics.fixed_points"``) that :mod:`brainspec.api`
    registered (``import brainspec`` registers them all).

    >>> behaviour("Dynamics.render").__module__
    'brainspec.api'
    """
    try:
        return BEHAVIOUR[name]
    except KeyError:
        raise RuntimeError(f"{name} is provided by brainspec.api: import brainspec") from None


_TYPE_TAGS = frozenset({"float", "int", "str", "bool", "dict", "list", "none", "constrained-float"})


def _describe_location(loc: tuple) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif "[" in str(item) or str(item) in _TYPE_TAGS:
            continue  # the tag pydantic gives a member of a union, not a field
        else:
            parts.append(f".{item}" if parts else str(item))
    return "".join(parts)


def spec_error_from_validation(title: str, err: ValidationError, cls=None) -> SpecError:
    """Turn a pydantic ``ValidationError`` into a :class:`SpecError` with one line per problem.

    A problem raised as a :class:`SpecError` inside a validator keeps its own text; one raised by
    a nested specification object is re-rooted at the outer field path. The error's
    ``problems`` attribute lists ``(field path, message)`` pairs and ``locations`` the paths,
    for mapping onto YAML lines. ``cls`` (the class validated) names the close fields of an
    unknown one at its top level, or says where a read-only property of that name is set.
    """
    problems: list[tuple[tuple, str]] = []
    seen: set[str] = set()
    for item in err.errors(include_url=False):
        loc = tuple(item.get("loc", ()))
        ctx_error = (item.get("ctx") or {}).get("error")
        if isinstance(ctx_error, SpecError) and getattr(ctx_error, "problems", None):
            problems += [(loc + inner, msg) for inner, msg in ctx_error.problems]
            continue
        where = _describe_location(loc)
        if where in seen:
            continue  # a later member of a union: the first says what is expected
        seen.add(where)
        if isinstance(ctx_error, SpecError):
            msg = str(ctx_error)
        else:
            msg = item["msg"]
            if msg.startswith("Value error, "):
                msg = msg[len("Value error, ") :]
            msg = msg[:1].lower() + msg[1:]
            if item["type"] not in ("missing", "extra_forbidden") and "input" in item:
                shown = repr(item["input"])
                if len(shown) > 60:
                    shown = shown[:57] + "..."
                msg += f" (got {shown})"
            if item["type"] == "extra_forbidden":
                msg = _unknown_field(cls, loc)
        problems.append((loc, msg))
    lines = []
    for loc, msg in problems:
        where = _describe_location(loc)
        lines.append(f"{title}.{where}: {msg}" if where else f"{title}: {msg}")
    error = SpecError("\n".join(lines))
    error.problems = problems
    error.locations = [loc for loc, _ in problems]
    return error


def _unknown_field(cls, loc: tuple) -> str:
    """The message for an unknown field: did-you-mean, or where a property of its name is set."""
    from brainspec.errors import did_you_mean

    if cls is None or len(loc) != 1:
        return "unknown field; check its spelling"
    name = str(loc[0])
    hint = getattr(cls, "FIELD_HINTS", {}).get(name)
    if hint:
        return f"not a field: {hint}"
    close = did_you_mean(name, list(cls.model_fields))
    return f"unknown field{close}" if close else "unknown field; check its spelling"


class SpecModel(BaseModel):
    """Base of every brainspec specification class (see the module docstring)."""

    model_config = ConfigDict(
        validate_assignment=True,
        extra="forbid",
        populate_by_name=True,
        protected_namespaces=(),
    )

    def __init__(self, /, **data: Any):
        try:
            super().__init__(**data)
        except ValidationError as err:
            raise spec_error_from_validation(self._title(data), err, type(self)) from None

    def __setattr__(self, name: str, value: Any):
        try:
            super().__setattr__(name, value)
        except ValidationError as err:
            raise spec_error_from_validation(self._title(), err, type(self)) from None

    @classmethod
    def model_validate(cls, obj: Any, **kwargs: Any):
        try:
            return super().model_validate(obj, **kwargs)
        except ValidationError as err:
            name = obj.get("name") if isinstance(obj, dict) else None
            title = f"{cls.__name__} '{name}'" if name else cls.__name__
            raise spec_error_from_validation(title, err, cls) from None

    def _title(self, data: dict | None = None) -> str:
        name = (data or {}).get("name") if data is not None else getattr(self, "name", None)
        if not isinstance(name, str):
            name = None
        return f"{type(self).__name__} '{name}'" if name else type(self).__name__

    def to_data(self) -> dict[str, Any]:
        """Plain data in field order, without unset (``None``) or empty entries.

        Examples
        --------
        >>> from brainspec.schema import Range
        >>> Range(lo=-5, hi=5).to_data()
        {'lo': -5.0, 'hi': 5.0, 'log_scale': False}
        """
        out: dict[str, Any] = {}
        for name in type(self).model_fields:
            value = _plain(getattr(self, name))
            if value is None:
                continue
            if isinstance(value, (dict, list)) and not value:
                continue
            out[name] = value
        return out


class QuietDefaults(SpecModel):
    """A spec class whose ``QUIET`` fields are left out of its data while they hold their
    default, so that a file says them only when they are used."""

    QUIET: ClassVar[tuple[str, ...]] = ()

    def to_data(self) -> dict[str, Any]:
        data = super().to_data()
        for name in self.QUIET:
            if getattr(self, name) == type(self).model_fields[name].default:
                data.pop(name, None)
        return data


#: ``id -> (object, its data)`` while a :func:`reading` block is open in this thread or task
_READ: contextvars.ContextVar[dict[int, tuple[Any, dict]] | None] = contextvars.ContextVar(
    "brainspec_reading", default=None
)


@contextlib.contextmanager
def reading():
    """A block in which specifications are read, not changed: :func:`data_of` serialises each
    object once (a run reads its model's data for the parse cache, the program cache and the
    result's hash). Per thread and task; nested blocks share the outer one.

    Examples
    --------
    >>> from brainspec.schema import Parameter
    >>> p = Parameter(value=1.0)
    >>> with reading():
    ...     data_of(p) is data_of(p)
    True
    >>> data_of(p) is data_of(p)
    False
    """
    if _READ.get() is not None:
        yield
        return
    token = _READ.set({})
    try:
        yield
    finally:
        _READ.reset(token)


def data_of(model: SpecModel) -> dict[str, Any]:
    """``model.to_data()``, computed once per :func:`reading` block (never mutate the result)."""
    seen = _READ.get()
    if seen is None:
        return model.to_data()
    entry = seen.get(id(model))
    if entry is None:
        entry = seen[id(model)] = (model, model.to_data())  # the object keeps its id taken
    return entry[1]


def _plain(value: Any) -> Any:
    if isinstance(value, SpecModel):
        return data_of(value)
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value
