"""Errors raised by brainspec.

Every error a user can cause is a :class:`SpecError` (a :class:`ValueError`) whose message says what
is wrong, where (model, state variable, equation, file:line when known) and what would be right.

Examples
--------
>>> from brainspec import SpecError
>>> try:
...     raise SpecError("parameter 'k': value must be a number", hint="write value: 0.0001")
... except ValueError as err:
...     print(err)
parameter 'k': value must be a number
  hint: write value: 0.0001
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Iterable

__all__ = ["SimulationError", "SpecError", "UnitError", "did_you_mean", "refuse_deep_nesting"]


class SpecError(ValueError):
    """A specification (model, experiment, equation, YAML document) is invalid.

    Parameters
    ----------
    message
        What is wrong and where.
    hint
        A likely fix, shown on its own line.
    """

    def __init__(self, message: str, *, hint: str | None = None):
        self.message = message
        self.hint = hint
        super().__init__(message if not hint else f"{message}\n  hint: {hint}")


class UnitError(SpecError):
    """A unit string cannot be understood, or dimensions disagree where they must agree."""


class SimulationError(RuntimeError):
    """A simulation failed at run time, e.g. a state became NaN or infinite.

    Attributes
    ----------
    variable, node, time
        Where the failure was first seen (``None`` when not known).
    """

    def __init__(self, message: str, *, variable=None, node=None, time=None):
        self.variable = variable
        self.node = node
        self.time = time
        super().__init__(message)


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest candidates, or ``""``.

    Examples
    --------
    >>> did_you_mean("mass", ["m", "k", "mas"])
    " (did you mean 'mas'?)"
    >>> did_you_mean("zzz", ["m", "k"])
    ''
    """
    pool = list(candidates)
    close = difflib.get_close_matches(name, pool, n=3, cutoff=0.6)
    if not close:
        lowered = {c.lower(): c for c in pool}
        close = [
            lowered[c] for c in difflib.get_close_matches(name.lower(), lowered, n=3, cutoff=0.5)
        ]
    if not close:
        close = [c for c in pool if c and (c.startswith(name[:1]) and len(c) <= 2)][:3]
    if not close:
        return ""
    quoted = " or ".join(f"'{c}'" for c in close)
    return f" (did you mean {quoted}?)"


def refuse_deep_nesting(function):
    """Decorate a function that walks a model's expressions recursively (sympy, the printers,
    the compilers): a ``RecursionError`` in it becomes a :class:`SpecError`, as it can only come
    from expressions nested too deeply (after derived quantities and functions are composed).

    >>> @refuse_deep_nesting
    ... def walk(depth):
    ...     return walk(depth + 1)
    >>> walk(0)
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: the model's expressions are nested too deeply to be compiled (Python's recursion limit)
      hint: write a long piecewise definition as a sum of where() terms rather than nested where() calls, or shorten chains of functions calling functions
    """

    @functools.wraps(function)
    def guarded(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except RecursionError:
            raise SpecError(
                "the model's expressions are nested too deeply to be compiled (Python's "
                "recursion limit)",
                hint="write a long piecewise definition as a sum of where() terms rather than "
                "nested where() calls, or shorten chains of functions calling functions",
            ) from None

    return guarded
