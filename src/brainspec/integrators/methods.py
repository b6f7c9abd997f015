"""Every integration method, by name: the one list the schema checks a method against, the engine
dispatches on and the backends generate.

A fixed-step method carries its Butcher tableau (:mod:`.tableaux`); an adaptive one the
backends that solve it, preferred first (scipy on numpy, diffrax on jax). Names are matched
without regard to case; :func:`method` takes a name or a :class:`Method`.

Examples
--------
>>> method("rk4").tableau.order, method("RK4").adaptive
(4, False)
>>> method("dopri5").solvers, method("tsit5").solvers
(('numpy', 'jax'), ('jax',))
>>> method("rk5")
Traceback (most recent call last):
...
brainspec.errors.SpecError: unknown integration method 'rk5' (did you mean 'RK4'?)
  hint: choose one of Euler, Heun, RK4, dopri5, tsit5, lsoda
"""

from __future__ import annotations

from dataclasses import dataclass

from brainspec.errors import SpecError, did_you_mean
from brainspec.integrators.tableaux import FIXED_STEP_METHODS, Tableau

__all__ = ["METHODS", "Method", "method"]


@dataclass(frozen=True)
class Method:
    """An integration method: fixed-step with its ``tableau``, or adaptive with the backends
    (``solvers``, preferred first) that integrate it."""

    name: str
    tableau: Tableau | None = None
    solvers: tuple[str, ...] = ()

    @property
    def adaptive(self) -> bool:
        """True for a method with an error-controlled step (no tableau of its own here)."""
        return self.tableau is None


#: every method by its name
METHODS: dict[str, Method] = {
    m.name: m
    for m in (
        *(Method(name, tableau=t) for name, t in FIXED_STEP_METHODS.items()),
        Method("dopri5", solvers=("numpy", "jax")),  # scipy's RK45, diffrax's Dopri5
        Method("tsit5", solvers=("jax",)),
        Method("lsoda", solvers=("numpy",)),
    )
}

_BY_LOWER = {name.lower(): m for name, m in METHODS.items()}


def method(name: str | Method) -> Method:
    """The method called ``name`` (any case), or ``name`` itself when it is a :class:`Method`."""
    if isinstance(name, Method):
        return name
    found = _BY_LOWER.get(str(name).lower())
    if found is None:
        raise SpecError(
            f"unknown integration method '{name}'{did_you_mean(str(name), METHODS)}",
            hint="choose one of " + ", ".join(METHODS),
        )
    return found
