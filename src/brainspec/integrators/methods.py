"""Every integration method, by name: the one list the schema checks a method against, the engine
dispatches on and the backends generate.

A fixed-step method carries its Butcher tableau (:mod:`.tableaux`); an adaptive one the
backends that solve it, preferred first (scipy on numpy, diffrax on jax). Names are matched
without regard to case; :func:`method` takes a name or a :class:`Method`. A new explicit
Runge-Kutta method is a :class:`Method` with a :class:`~.tableaux.Tableau`: :func:`register` it
(or give the object as ``integration.method``) and every backend generates its stages. A
specification names the method, so a process that reads it (a Dask worker) must register the
method too.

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

__all__ = ["METHODS", "Method", "method", "register"]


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


def register(new: Method) -> Method:
    """Add the fixed-step method ``new`` (its tableau checked: explicit, consistent) so that it
    can be named; registering the same method again is harmless, another under a taken name is
    an error.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> from brainspec.integrators.tableaux import Tableau
    >>> kutta3 = Tableau("Kutta3", 3, ((), (F(1, 2),), (F(-1), F(2))), (F(1, 6), F(2, 3), F(1, 6)),
    ...                  (F(0), F(1, 2), F(1)))
    >>> register(Method("Kutta3", tableau=kutta3)) == method("kutta3")
    True
    >>> del METHODS["Kutta3"], _BY_LOWER["kutta3"]  # (this example leaves the registry as it was)
    """
    known = _BY_LOWER.get(new.name.lower())
    if known is not None:
        if known != new:
            raise SpecError(
                f"integration method '{known.name}' exists already, with another definition",
                hint="give the new method a name of its own",
            )
        return known
    if new.tableau is None:
        raise SpecError(
            f"integration method '{new.name}': a new method needs its tableau",
            hint="adaptive methods come with their solvers: dopri5, tsit5, lsoda",
        )
    _check_tableau(new.tableau)
    METHODS[new.name] = new
    _BY_LOWER[new.name.lower()] = new
    return new


def _check_tableau(tab: Tableau) -> None:
    """An explicit, consistent tableau: ``a`` strictly lower triangular, ``c_i = sum_j a_ij``,
    weights summing to one."""
    where = f"integration method '{tab.name}'"
    stages = len(tab.b)
    if len(tab.a) != stages or len(tab.c) != stages:
        raise SpecError(f"{where}: a, b and c must have one entry per stage ({stages})")
    for i, row in enumerate(tab.a):
        if len(row) != i:
            raise SpecError(
                f"{where}: row {i} of a has {len(row)} entries; an explicit method's row i has i",
                hint="a is strictly lower triangular: (), (a10,), (a20, a21), ...",
            )
        if sum(row) != tab.c[i]:
            raise SpecError(f"{where}: c[{i}] = {tab.c[i]} is not the sum of row {i} of a")
    if sum(tab.b) != 1:
        raise SpecError(f"{where}: the weights b sum to {sum(tab.b)}, not 1")


def method(name: str | Method) -> Method:
    """The method called ``name`` (any case), or ``name`` itself when it is a :class:`Method`
    (registered on the way: see :func:`register`)."""
    if isinstance(name, Method):
        return register(name) if name.tableau is not None else method(name.name)
    found = _BY_LOWER.get(str(name).lower())
    if found is None:
        raise SpecError(
            f"unknown integration method '{name}'{did_you_mean(str(name), METHODS)}",
            hint="choose one of " + ", ".join(METHODS),
        )
    return found
