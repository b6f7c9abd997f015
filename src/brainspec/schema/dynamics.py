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
from brainspec.schema.ontology import Curie, Iri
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

#: the sections of a model that map names to entries, in the order they are written
NAMED_FIELDS = (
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

    Units carry their scale: ``time_unit`` is the unit of the model's time (``"ms"``, ``"s"``);
    unset, it is inferred from the units of the equations (``x`` in m with ``dx/dt = v`` in m/s
    means seconds) or, for a model without units, is the experiment's ``time_scale`` (ms).
    A parameter given as ``0.001 s`` then acts exactly as ``1 ms`` (see :meth:`check_units`).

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
    time_unit: str | None = None
    iri: Iri | None = None
    label: str | None = None
    definition: str | None = None
    grounding: list[Curie] = Field(default_factory=list)
    #: fields of another dialect (TVB-O's) that mean nothing here, by their dotted path
    #: (``"state_variables.y0.distribution"``), kept to be written back (``render("tvbo")``)
    extensions: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="before")
    @classmethod
    def _names_from_keys(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        data = dict(data)
        for field in NAMED_FIELDS:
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
        for field in NAMED_FIELDS:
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

    def validate(self, units: Literal["error", "warn", "off"] = "error") -> Dynamics:
        """Check the whole model; raise :class:`brainspec.SpecError` naming the first problems.

        Checks: every state variable has an equation, names are unique across kinds, every
        equation parses under the safe grammar, every name it uses is defined (with did-you-mean),
        derived variables and parameters have no cycles, user functions are called with the
        right number of arguments, and the units (:meth:`check_units`): a term whose
        dimensions cannot match is a :class:`brainspec.UnitError`, or with ``units="warn"`` a
        warning, with ``units="off"`` nothing. Returns the model itself.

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
        >>> leak = Dynamics(state_variables={"V": {"unit": "mV", "equation": "-V"}},
        ...                 parameters={"tau": {"value": 10.0, "unit": "ms"}}, time_unit="ms")
        >>> leak.validate()
        Traceback (most recent call last):
        ...
        brainspec.errors.UnitError: Dynamics: state variable 'V': rhs of V is in mV but dV/dt is in mV/ms (is a division by tau missing?)
          hint: fix the units (or run with units='warn' to go ahead, units='off' to be silent)
        """
        self.scalar_form()
        behaviour("Dynamics.check_run_units")(self, units)
        return self

    def check_units(self):
        """The unit report of the model: a list of problems (empty when consistent) with
        ``.conversions`` (terms of another scale, converted), ``.unchecked`` (quantities
        without a unit, taken as they stand) and ``.time_unit`` (see the class docstring).

        Each right-hand side must be in its state variable's unit per time unit (for maps:
        in its state variable's unit); derived quantities with a unit must match it; terms of
        a sum, comparisons and function arguments must agree. Scales are converted, never
        refused: a time constant in ``s`` in a model in ``ms`` is multiplied by 1000.

        Examples
        --------
        >>> d = Dynamics(state_variables={"x": {"unit": "m", "equation": "v"},
        ...                               "v": {"unit": "m_per_s", "equation": "-k*x"}},
        ...              parameters={"k": {"value": 1.0, "unit": "N_per_m"}})
        >>> d.check_units()
        ["state variable 'v': rhs of v is in N but dv/dt is in m/s**2"]
        >>> d.check_units().time_unit
        's'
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
    def from_yaml(cls, source: str | Path, dialect: str | None = None) -> Dynamics:
        """Load a model from YAML text or a ``.yaml`` file (safe loader; see :mod:`brainspec.io`).

        ``dialect="tvbo"`` reads a file of TVB-O's (:mod:`brainspec.io.tvbo`); left out, a
        document holding a field only TVB-O writes is read as TVB-O's, any other as brainspec's.

        Examples
        --------
        >>> Dynamics.from_yaml("name: Decay\\nstate_variables:\\n  x: {equation: {rhs: -x}}\\n").name
        'Decay'
        """
        return behaviour("Dynamics.from_yaml")(cls, source, dialect)

    # -- The Virtual Brain ---------------------------------------------------------------------
    @classmethod
    def from_tvb(cls, model) -> Dynamics:
        """The database model of a TVB model instance (``tvb.simulator.models``), with its
        parameters, variables of interest, ranges and boundaries (see
        :func:`brainspec.interop.tvb.dynamics_from_tvb`).

        Examples
        --------
        >>> from tvb.simulator.models import Generic2dOscillator
        >>> import numpy as np
        >>> Dynamics.from_tvb(Generic2dOscillator(a=np.array([-0.5]))).parameters["a"].value
        -0.5
        """
        return behaviour("Dynamics.from_tvb")(model)

    def to_tvb(self):
        """The TVB model instance of this database model of TVB's, with its values (a
        SpecError when TVB has no class for it or its equations were edited).

        Examples
        --------
        >>> Dynamics.from_db("JansenRit").to_tvb().A
        array([3.25])
        """
        return behaviour("Dynamics.to_tvb")(self)
