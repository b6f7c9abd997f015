"""Specification of a dynamical system: state variables, parameters, equations, units.

Everything here is plain data (no sympy, no arrays): what a user writes, validated field by field.
Equations are checked as a whole by :meth:`Dynamics.validate`, which parses them safely.

Examples
--------
>>> from brainspec import Dynamics
>>> spring = Dynamics(
...     name="SpringMass",
...     state_variables={
...         "x": {"unit": "m", "equation": {"rhs": "v"}, "initial_value": 2.0},
...         "v": {"unit": "m_per_s", "equation": {"rhs": "-(k/m) * x"}},
...     },
...     parameters={"k": {"value": 0.0001, "unit": "N_per_m"}, "m": {"value": 1.0, "unit": "kg"}},
... )
>>> spring.state_variables["v"].equation.lhs
'Derivative(v, t)'
>>> spring.validate() is spring
True
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from brainspec.errors import SpecError
from brainspec.schema.base import SpecModel, behaviour
from brainspec.schema.parts import (
    CouplingInput,
    DerivedParameter,
    DerivedVariable,
    Equation,
    Function,
    ModelType,
    Parameter,
    Range,
    StateVariable,
)

__all__ = [
    "CouplingInput",
    "DerivedParameter",
    "DerivedVariable",
    "Dynamics",
    "Equation",
    "Function",
    "Parameter",
    "Range",
    "StateVariable",
]

_NAMED_FIELDS = (
    "parameters",
    "derived_parameters",
    "functions",
    "state_variables",
    "derived_variables",
    "coupling_inputs",
)


class Dynamics(SpecModel):
    """A dynamical system: state variables with equations, parameters, functions and units.

    Parameters are given as mappings from name to a spec (a dict or the object); each entry's
    ``name`` is filled from its key. ``system_type`` unset means a continuous-time system (ODE/SDE);
    ``"discrete"`` makes the equations maps ``x_{t+1} = f(x_t)``.

    Examples
    --------
    >>> d = Dynamics(name="Decay", state_variables={"x": {"equation": {"rhs": "-a*x"}}},
    ...              parameters={"a": {"value": 0.5}})
    >>> list(d.state_variables), d.parameters["a"].name
    (['x'], 'a')
    """

    name: str = "Dynamics"
    parameters: dict[str, Parameter] = Field(default_factory=dict)
    description: str | None = None
    references: list[str] = Field(default_factory=list)
    model_type: ModelType | None = None
    derived_parameters: dict[str, DerivedParameter] = Field(default_factory=dict)
    functions: dict[str, Function] = Field(default_factory=dict)
    state_variables: dict[str, StateVariable] = Field(default_factory=dict)
    derived_variables: dict[str, DerivedVariable] = Field(default_factory=dict)
    coupling_inputs: dict[str, CouplingInput] = Field(default_factory=dict)
    number_of_modes: Annotated[int, Field(ge=1)] = 1
    autonomous: bool = True
    system_type: Literal["continuous", "discrete"] | None = None

    @model_validator(mode="before")
    @classmethod
    def _names_from_keys(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        data = dict(data)
        for field in _NAMED_FIELDS:
            entries = data.get(field)
            if not isinstance(entries, dict):
                continue
            filled = {}
            for key, entry in entries.items():
                if isinstance(entry, dict):
                    entry = dict(entry)
                    given = entry.setdefault("name", key)
                    if given != key:
                        raise SpecError(
                            f"{field}: entry '{key}' has name '{given}'",
                            hint=f"a key and its name must agree; rename one to '{key}'",
                        )
                filled[key] = entry
            data[field] = filled
        return data

    @model_validator(mode="after")
    def _fill(self) -> Dynamics:
        self.complete()
        return self

    def complete(self) -> Dynamics:
        """Fill what follows from the keys: each entry's ``name`` and each equation's ``lhs``.

        Called on construction; call it again after adding entries to a mapping by hand (every
        method that reads the model does so itself).
        """
        for field in _NAMED_FIELDS:
            for key, entry in getattr(self, field).items():
                if entry.name is None:
                    entry.name = key
                elif entry.name != key:
                    raise SpecError(
                        f"{self.name}: {field} entry '{key}' has name '{entry.name}'",
                        hint=f"a key and its name must agree; rename one to '{key}'",
                    )
        for key, sv in self.state_variables.items():
            if sv.equation is not None and sv.equation.lhs is None:
                sv.equation.lhs = f"{key}_next" if self.is_discrete else f"Derivative({key}, t)"
        for key, dv in self.derived_variables.items():
            if dv.equation.lhs is None:
                dv.equation.lhs = key
        for key, dp in self.derived_parameters.items():
            if dp.equation.lhs is None:
                dp.equation.lhs = key
        for key, fn in self.functions.items():
            if fn.equation.lhs is None:
                fn.equation.lhs = f"{key}({', '.join(fn.arguments)})"
        return self

    @property
    def is_discrete(self) -> bool:
        """True for maps (``system_type: discrete``)."""
        return self.system_type == "discrete"

    def to_data(self) -> dict[str, Any]:
        self.complete()
        return super().to_data()

    # -- reading the equations -------------------------------------------------------------
    def parsed(self):
        """The model's equations parsed to sympy, checked, in evaluation order (cached): a
        :class:`~brainspec.symbolic.model.ParsedDynamics`."""
        return behaviour("Dynamics.parsed")(self)

    def scalar_form(self):
        """:meth:`parsed` with the modes written out (``xi[0]``, ``xi[1]``, ...; see
        :mod:`brainspec.symbolic.modes`): what the lowering compiles. The same as :meth:`parsed`
        for a model with one mode."""
        return behaviour("Dynamics.scalar_form")(self)

    def validate(self) -> Dynamics:
        """Check the whole model; raise :class:`brainspec.SpecError` naming the first problems.

        Checks: every state variable has an equation, names are unique across kinds, every
        equation parses under the safe grammar, every name it uses is defined (with did-you-mean),
        derived variables and parameters have no cycles, user functions are called with the
        right number of arguments. Returns the model itself.

        Examples
        --------
        >>> bad = Dynamics(state_variables={"v": {"equation": "-(k/mass)*x"}, "x": {"equation": "v"}},
        ...                parameters={"k": {"value": 1.0}, "m": {"value": 1.0}})
        >>> bad.validate()
        Traceback (most recent call last):
        ...
        brainspec.errors.SpecError: Dynamics 'Dynamics', state variable 'v': unknown name 'mass' (did you mean 'm'?)
            -(k/mass)*x
                ^^^^
        """
        self.scalar_form()
        return self

    def check_units(self) -> list[str]:
        """Return the unit problems of the model (empty when consistent).

        Each right-hand side must have the dimension of its state variable per time (for maps:
        of its state variable); derived variables with a unit must match it. Equations that use
        a symbol without a unit are skipped, not guessed.

        Examples
        --------
        >>> d = Dynamics(state_variables={"x": {"unit": "m", "equation": "v"},
        ...                               "v": {"unit": "m_per_s", "equation": "-k*x"}},
        ...              parameters={"k": {"value": 1.0, "unit": "N_per_m"}})
        >>> d.check_units()  # doctest: +ELLIPSIS
        ["state variable 'v': ..."]
        """
        return behaviour("Dynamics.check_units")(self)

    # -- rendering and loading ---------------------------------------------------------------
    def render(self, format: str = "yaml") -> str:
        """Render the model as ``"yaml"``, ``"markdown"`` or ``"latex"`` (equations only).

        Examples
        --------
        >>> d = Dynamics(name="Decay", state_variables={"x": {"equation": "-(a)*x"}},
        ...              parameters={"a": {"value": 0.5}})
        >>> print(d.render("latex"))
        \\begin{aligned}
        \\dot{x} &= - a x
        \\end{aligned}
        """
        return behaviour("Dynamics.render")(self, format)

    def _repr_markdown_(self) -> str:
        return self.render("markdown")

    # -- phase-plane analysis and plots (brainspec.analysis, brainspec.plot) -----------------
    def jacobian(self, at=None, **fixed):
        """The Jacobian: symbolic (``at=None``) or its value at a state (dict by name).

        Examples
        --------
        >>> d = Dynamics(state_variables={"x": {"equation": "v"}, "v": {"equation": "-x"}})
        >>> d.jacobian(at={"x": 0.0, "v": 0.0}).tolist()
        [[0.0, 1.0], [-1.0, 0.0]]
        """
        return behaviour("Dynamics.jacobian")(self, at=at, **fixed)

    def fixed_points(self, domain=None, **options):
        """Every equilibrium in the state variables' domains, with eigenvalues and stability.

        See :func:`brainspec.analysis.fixedpoints.fixed_points`.
        """
        return behaviour("Dynamics.fixed_points")(self, domain=domain, **options)

    def nullclines(self, x: str, y: str, **options):
        """The nullclines of ``x`` and ``y`` as curves (see :mod:`brainspec.analysis.nullclines`)."""
        return behaviour("Dynamics.nullclines")(self, x, y, **options)

    def vector_field(self, x: str, y: str, **options):
        """The vector field on a grid over the domains of ``x`` and ``y``, in one vectorised call."""
        return behaviour("Dynamics.vector_field")(self, x, y, **options)

    def plot(self, *variables: str, kind: str = "timeseries", **options):
        """Plot the model: ``timeseries``, ``vectorfield``, ``phase``, ``phaseplane`` or
        ``bifurcation`` (returns the Figure).

        See :func:`brainspec.plot.dynamics.plot_dynamics` for the options of each kind.
        """
        return behaviour("Dynamics.plot")(self, *variables, kind=kind, **options)

    # -- the model database ------------------------------------------------------------------
    @classmethod
    def list_db(cls, model_type: str | None = None) -> list[str]:
        """Sorted names of the models in brainspec's database, optionally of one ``model_type``.

        Examples
        --------
        >>> "JansenRit" in Dynamics.list_db(model_type="neural_mass")
        True
        """
        return behaviour("Dynamics.list_db")(model_type)

    @classmethod
    def from_db(cls, name: str) -> Dynamics:
        """A fresh copy of a database model (editing it changes nothing in the database).

        Examples
        --------
        >>> list(Dynamics.from_db("JansenRit").state_variables)
        ['y0', 'y1', 'y2', 'y3', 'y4', 'y5']
        """
        return behaviour("Dynamics.from_db")(name)

    @classmethod
    def db_overview(cls):
        """A table of the database: name, type, states, parameters, reference."""
        return behaviour("Dynamics.db_overview")()

    @classmethod
    def from_yaml(cls, source: str | Path) -> Dynamics:
        """Load a model from YAML text or a ``.yaml`` file (safe loader; see :mod:`brainspec.io`).

        Examples
        --------
        >>> Dynamics.from_yaml("name: Decay\\nstate_variables:\\n  x: {equation: {rhs: -x}}\\n").name
        'Decay'
        """
        return behaviour("Dynamics.from_yaml")(cls, source)
