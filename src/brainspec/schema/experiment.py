"""Specification of a simulation experiment: dynamics plus integration, network, noise, sweeps.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> d = Dynamics(name="Decay", state_variables={"x": {"equation": "-x"}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.dynamics is d, exp.integration.method, exp.network.number_of_nodes
(True, 'Heun', 1)
>>> exp.integration.duration = 900.0
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal

from pydantic import Field, field_validator, model_validator

from brainspec.errors import SpecError
from brainspec.integrators.methods import Method, method
from brainspec.schema.base import QuietDefaults, SpecModel, behaviour
from brainspec.schema.continuation import Continuation
from brainspec.schema.dynamics import Dynamics, Equation
from brainspec.schema.exploration import Exploration
from brainspec.schema.network import Coupling, Network, Stimulus
from brainspec.schema.observation import Observation
from brainspec.schema.ontology import Curie, Iri
from brainspec.schema.optimization import Optimization

__all__ = ["Integration", "Noise", "SimulationExperiment"]

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]

_DERIVED_INTEGRATION_KEYS = ("number_of_stages", "intermediate_expressions", "update_expression")


class Noise(QuietDefaults):
    """Noise ``dX = f dt + g dW``: additive (``g = intensity``) or multiplicative (``expression``).

    ``intensity`` is sigma, one value for every target or a value per state variable; ``targets``
    (default: every state variable) names the noisy variables; ``expression`` is ``g(X)`` for
    multiplicative noise, scaled by ``intensity``. A ``seed`` makes a run reproducible.

    ``nsig`` is TVB's way of giving it (``noise.Additive(nsig=D)``): the diffusion coefficient
    ``D``, with ``g = sqrt(2 D)`` (The Virtual Brain's ``Additive.gfun``), so a TVB script's
    ``nsig`` carries over as it is; ``intensity`` then holds ``sqrt(2 nsig)`` (both are kept,
    and must agree when both are given).

    ``ntau > 0`` makes the noise coloured as TVB's ``ntau`` does (in the units of
    ``step_size``): with ``E = exp(-dt/ntau)`` a unit-variance sequence
    ``eta <- E*eta + sqrt(1 - E**2)*z`` (started from a standard normal draw), and each step's
    increment ``g * dt * sqrt(1/ntau) * eta`` in place of ``g * sqrt(dt) * z``. That is not the
    textbook Ornstein-Uhlenbeck forcing with the same white-noise limit: its variance is
    ``g**2/ntau``, twice the OU forcing's ``g**2/(2 ntau)`` (see
    :class:`brainspec.lower.draws.ColouredNoise`). ``ntau = 0`` (default) is white noise.

    Multiplicative noise (``expression``) is read in the calculus of the integration method,
    :attr:`Integration.calculus`: stochastic Heun converges to the Stratonovich solution,
    Euler-Maruyama to the Ito one, as in TVB.

    Examples
    --------
    >>> Noise(intensity=0.1, seed=42).targets is None
    True
    >>> Noise(nsig=0.005).intensity
    0.1
    >>> Noise(nsig={"y4": 2e-6}).intensity
    {'y4': 0.002}
    >>> Noise(intensity=0.1, ntau=5.0).ntau
    5.0
    """

    intensity: (
        NonNegativeFloat
        | list[NonNegativeFloat]
        | dict[str, NonNegativeFloat | list[NonNegativeFloat]]
    ) = 0.0
    nsig: (
        NonNegativeFloat
        | list[NonNegativeFloat]
        | dict[str, NonNegativeFloat | list[NonNegativeFloat]]
        | None
    ) = None
    targets: list[str] | None = None
    expression: str | None = None
    seed: int | None = None
    ntau: NonNegativeFloat = 0.0

    QUIET: ClassVar[tuple[str, ...]] = ("ntau",)  # written only for coloured noise

    @model_validator(mode="after")
    def _from_nsig(self) -> Noise:
        if self.nsig is None:
            return self
        intensity = _sqrt_2(self.nsig)
        given = "intensity" in self.model_fields_set and self.intensity != 0.0
        if given and not _agree(self.intensity, intensity):
            raise SpecError(
                f"noise: intensity {self.intensity} and nsig {self.nsig} disagree "
                "(intensity must be sqrt(2 nsig))",
                hint="give one of them: nsig as in TVB, or intensity (sigma)",
            )
        object.__setattr__(self, "intensity", intensity)  # no re-validation loop
        return self


def _sqrt_2(nsig):
    """``sqrt(2 nsig)`` of a number, a list or a ``state -> value`` dict."""
    if isinstance(nsig, dict):
        return {k: _sqrt_2(v) for k, v in nsig.items()}
    if isinstance(nsig, list):
        return [_sqrt_2(v) for v in nsig]
    return (2.0 * nsig) ** 0.5


def _agree(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_agree(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_agree(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, int | float) and isinstance(b, int | float):
        return abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-300)
    return False


class IntermediateExpression(SpecModel):
    """One line of a method's description (derived from the method, written for readers)."""

    name: str
    equation: Equation
    record: bool = False
    conditional: bool = False


class Integration(QuietDefaults):
    """How to integrate: method, step, duration, tolerances (adaptive methods), noise.

    Fixed-step methods are ``Euler``, ``Heun`` (default) and ``RK4``; adaptive ones ``dopri5``,
    ``tsit5`` and ``lsoda``. ``duration``, ``step_size`` and ``transient_time`` are in
    ``time_scale``; unset, that is the model's time unit (``Dynamics.time_unit``, declared or
    inferred from its units: seconds for the spring, ms for TVB's models), ms for a model
    without units. Given otherwise (``time_scale="s"`` for a model in ms), they are converted
    to the model's time, in which the run and its results are. ``transient_time`` is
    integrated and dropped from the result. The stage description written to YAML
    (``number_of_stages``, ``intermediate_expressions``, ``update_expression``) is derived from
    ``method``; when read back it must agree with it.

    ``initial_conditions`` is ``"initial_value"`` (default: each state starts at its
    ``initial_value``) or ``"random"``, TVB's default: each state is drawn uniformly within its
    ``domain`` (which it then needs), independently per node and mode, and clamped to its
    ``boundaries``; a delayed network draws every row of its history the same way. The draws use
    the run's seed: ``noise.seed`` with noise, else ``seed`` (drawn and recorded when unset, like
    the noise seed). The drawn state is in the result (``IntegrationResult.initial_state``).

    Examples
    --------
    >>> Integration(initial_conditions="random", seed=3).seed
    3
    >>> Integration().method, Integration().step_size
    ('Heun', 0.01220703125)
    >>> Integration(method="rk5")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: Integration: unknown integration method 'rk5' (did you mean 'RK4'?)
      hint: choose one of Euler, Heun, RK4, dopri5, tsit5, lsoda
    """

    method: str = "Heun"
    abs_tol: PositiveFloat = 1e-10
    rel_tol: PositiveFloat = 1e-10
    time_scale: str | None = None
    duration: PositiveFloat = 1000.0
    step_size: PositiveFloat = 0.01220703125
    transient_time: NonNegativeFloat = 0.0
    scipy_ode_base: bool = False
    delayed: bool = True
    noise: Noise | None = None
    initial_conditions: Literal["initial_value", "random"] = "initial_value"
    seed: int | None = None

    QUIET: ClassVar[tuple[str, ...]] = ("initial_conditions",)

    @model_validator(mode="before")
    @classmethod
    def _derived_description(cls, data: Any) -> Any:
        if not isinstance(data, dict) or not any(k in data for k in _DERIVED_INTEGRATION_KEYS):
            return data
        data = dict(data)
        given = {k: data.pop(k) for k in _DERIVED_INTEGRATION_KEYS if k in data}
        expected = _method_description(str(data.get("method", "Heun")))
        for key, value in given.items():
            if _plain_description(value) != expected.get(key):
                raise SpecError(
                    f"{key} does not match method '{data.get('method', 'Heun')}'",
                    hint=f"{key} is derived from the method; remove it or change the method",
                )
        return data

    @field_validator("method", mode="before")
    @classmethod
    def _method_object(cls, value: Any) -> Any:
        """A :class:`~brainspec.integrators.methods.Method` object stands for its name (and is
        registered, so that the name resolves)."""
        return method(value).name if isinstance(value, Method) else value

    @model_validator(mode="after")
    def _check_method(self) -> Integration:
        method(self.method)  # a SpecError naming the known methods
        return self

    @model_validator(mode="after")
    def _one_seed(self) -> Integration:
        noise = self.noise
        if noise is not None and None not in (noise.seed, self.seed) and noise.seed != self.seed:
            raise SpecError(
                f"integration.seed ({self.seed}) and integration.noise.seed ({noise.seed}) "
                "disagree: with noise, the noise seed is the run's seed",
                hint="give one of them (noise.seed seeds the noise and random initial conditions)",
            )
        return self

    @property
    def is_adaptive(self) -> bool:
        """True for the adaptive methods (dopri5, tsit5, lsoda)."""
        return method(self.method).adaptive

    @property
    def calculus(self) -> str | None:
        """The stochastic calculus multiplicative noise is read in, fixed by ``method``:
        ``"Stratonovich"`` for stochastic Heun (and any stochastic method of several stages,
        which averages ``g`` over its first two stages), ``"Ito"`` for Euler-Maruyama (``g`` at
        the start of the step), ``None`` for a method without a stochastic form. TVB's
        ``HeunStochastic`` and ``EulerStochastic`` read it the same way. Additive noise means
        the same in both.

        >>> Integration().calculus, Integration(method="Euler").calculus
        ('Stratonovich', 'Ito')
        >>> Integration(method="RK4").calculus is None
        True
        """
        tab = method(self.method).tableau
        if tab is None or not tab.stochastic:
            return None
        return "Ito" if tab.stages == 1 else "Stratonovich"

    def to_data(self) -> dict[str, Any]:
        data = super().to_data()
        out: dict[str, Any] = {}
        for key, value in data.items():
            if key == "delayed":
                out.update(_method_description(self.method))
            out[key] = value
        return out


def _with_time_scale(integration: dict[str, Any], unit: str) -> dict[str, Any]:
    """``integration`` data with ``time_scale: unit`` in its place (after the tolerances)."""
    out: dict[str, Any] = {}
    for key, value in integration.items():
        if key == "duration":
            out["time_scale"] = unit
        out[key] = value
    return out


def _method_description(name: str) -> dict[str, Any]:
    """The stages and update of a fixed-step method, as the specification describes them."""
    try:
        tab = method(name).tableau
    except SpecError:
        return {}  # an unknown method is refused by Integration itself
    if tab is None:
        return {}
    out: dict[str, Any] = {"number_of_stages": tab.stages}
    stages = tab.stage_texts()
    if stages:
        out["intermediate_expressions"] = {
            x: IntermediateExpression(name=x, equation=Equation(lhs=x, rhs=text)).to_data()
            for x, text in stages.items()
        }
    out["update_expression"] = IntermediateExpression(
        name="dX", equation=Equation(lhs="X_{t+1}", rhs=tab.update_text())
    ).to_data()
    return out


def _plain_description(value: Any) -> Any:
    return value.to_data() if isinstance(value, SpecModel) else value


class SimulationExperiment(SpecModel):
    """A model together with everything needed to run it.

    ``SimulationExperiment(dynamics=d).dynamics is d``: the experiment holds the object itself.
    ``dynamics`` may also be a model's name and ``coupling`` a coupling function's (the
    database's, TVB's or registered ones: :func:`brainspec.models.register_model`,
    :func:`brainspec.network.register_coupling`); the experiment then holds a fresh copy.

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> exp = SimulationExperiment(dynamics=Dynamics(name="Decay",
    ...                            state_variables={"x": {"equation": "-x"}}))
    >>> list(exp.to_data())[:4]
    ['id', 'model', 'dynamics', 'integration']
    >>> named = SimulationExperiment(dynamics="JansenRit", coupling="SigmoidalJansenRit")
    >>> named.dynamics.name, named.coupling.post_expression
    ('JansenRit', 'a*gx')
    """

    id: int = 1
    description: str | None = None
    dynamics: Dynamics
    integration: Integration = Field(default_factory=Integration)
    network: Network = Field(default_factory=Network)
    coupling: Coupling | None = None
    stimuli: dict[str, Stimulus] = Field(default_factory=dict)
    observations: dict[str, Observation] = Field(default_factory=dict)
    explorations: dict[str, Exploration] = Field(default_factory=dict)
    continuations: dict[str, Continuation] = Field(default_factory=dict)
    optimizations: dict[str, Optimization] = Field(default_factory=dict)
    iri: Iri | None = None
    label: str | None = None
    definition: str | None = None
    grounding: list[Curie] = Field(default_factory=list)
    #: sections of TVB-O's dialect kept as data until brainspec has a spec for them
    #: (``optimizations``, ...), by their dotted path
    extensions: dict[str, Any] = Field(default_factory=dict)

    @field_validator("dynamics", mode="before")
    @classmethod
    def _named_model(cls, dynamics: Any) -> Any:
        """A model's name stands for a fresh copy of it (database or registered)."""
        return behaviour("Dynamics.from_db")(dynamics) if isinstance(dynamics, str) else dynamics

    @field_validator("coupling", mode="before")
    @classmethod
    def _named_coupling(cls, coupling: Any) -> Any:
        """A coupling's name stands for it with its defaults (TVB's or registered)."""
        if isinstance(coupling, str):
            return behaviour("Coupling.from_db")(coupling, None)
        return coupling

    @model_validator(mode="before")
    @classmethod
    def _model_name(cls, data: Any) -> Any:
        if not isinstance(data, dict) or "model" not in data:
            return data
        data = dict(data)
        name = data.pop("model")
        dyn = data.get("dynamics")
        actual = dyn.get("name") if isinstance(dyn, dict) else getattr(dyn, "name", None)
        if actual is not None and name != actual:
            raise SpecError(
                f"model is '{name}' but dynamics.name is '{actual}'",
                hint="model is derived from dynamics.name; remove it or make them agree",
            )
        return data

    def complete(self) -> SimulationExperiment:
        """Fill each exploration's and observation's ``name`` from its key, and the model's names."""
        self.dynamics.complete()
        entries_of = (self.explorations, self.observations, self.stimuli, self.continuations)
        for entries in (*entries_of, self.optimizations):
            for key, entry in entries.items():
                if entry.name is None:
                    entry.name = key
                elif entry.name != key:
                    raise SpecError(
                        f"entry '{key}' has name '{entry.name}'",
                        hint=f"a key and its name must agree; rename one to '{key}'",
                    )
        return self

    def to_data(self) -> dict[str, Any]:
        """Plain data; ``integration.time_scale`` is written as the unit the run's times are
        in (the model's time unit when unset), so that the file says it."""
        self.complete()
        out: dict[str, Any] = {}
        for key, value in super().to_data().items():
            out[key] = value
            if key == "id":
                out["model"] = self.dynamics.name
        if self.integration.time_scale is None:
            with contextlib.suppress(SpecError):  # a model that does not parse: left unset
                out["integration"] = _with_time_scale(out["integration"], self.time_unit())
        return out

    def time_unit(self) -> str:
        """The unit the run's times (and the results' time axes) are in: the model's time
        unit, or ``integration.time_scale`` for a model without units (ms by default).

        >>> from brainspec import Dynamics
        >>> SimulationExperiment(dynamics=Dynamics.from_db("SpringMass")).time_unit()
        's'
        """
        return behaviour("SimulationExperiment.time_unit")(self)

    def run(self, backend: str = "auto", **options):
        """Run the experiment; returns a :class:`~brainspec.results.ExperimentResult`.

        ``backend`` is ``"auto"`` (default), ``"numpy"``, ``"numba"``, ``"jax"`` or ``"llvm"``.
        ``keep_nonfinite=True`` returns a diverging run instead of raising SimulationError.
        The model's units are checked first: a term whose dimensions cannot match is a
        :class:`~brainspec.errors.UnitError` (``units="warn"``: a warning; ``"off"``: nothing).

        Examples
        --------
        >>> from brainspec import Dynamics
        >>> exp = SimulationExperiment(dynamics=Dynamics(
        ...     state_variables={"x": {"equation": "-x", "initial_value": 1.0}}))
        >>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
        >>> exp.run().integration.data.shape
        (10, 1)
        """
        return behaviour("SimulationExperiment.run")(self, backend, **options)

    def estimate(self, backend: str = "auto"):
        """What :meth:`run` will cost, before it runs: an
        :class:`~brainspec.explore.estimate.Estimate` with ``.steps``, ``.members``,
        ``.memory_bytes`` and ``.seconds`` (from a short calibration run on the backend
        ``run(backend)`` would use; compiling apart, ``.compile_seconds``), in all and per
        job (``.integration``, ``.explorations``). ``print()`` it for a summary.

        Examples
        --------
        >>> from brainspec import Dynamics
        >>> exp = SimulationExperiment(dynamics=Dynamics(
        ...     state_variables={"x": {"equation": "-x", "initial_value": 1.0}}))
        >>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
        >>> cost = exp.estimate("numpy")
        >>> cost.steps, cost.members, cost.memory_bytes  # 10 rows of x and their times
        (10, 1, 160)
        """
        return behaviour("SimulationExperiment.estimate")(self, backend)

    def render(self, format: str = "yaml") -> str:
        """Render as ``"yaml"`` (lossless) or ``"markdown"`` (a report)."""
        return behaviour("SimulationExperiment.render")(self, format)

    def _repr_markdown_(self) -> str:
        return self.render("markdown")

    @classmethod
    def from_yaml(cls, source: str | Path, dialect: str | None = None) -> SimulationExperiment:
        """Load an experiment from YAML text or a file (safe loader).

        TVB-O's experiment and continuation files are read as they are (detected, or
        ``dialect="tvbo"``; see :mod:`brainspec.io.tvbo_files`): what has no field here (their
        optimisations, pipelines, BIDS references ...) is kept in ``extensions``.
        """
        return behaviour("SimulationExperiment.from_yaml")(cls, source, dialect)

    @classmethod
    def from_tvb(cls, simulator) -> SimulationExperiment:
        """The experiment a TVB ``Simulator`` runs: model, coupling, connectivity, integrator,
        noise, monitors, initial conditions and length (see
        :mod:`brainspec.interop.tvb_simulator`).

        Examples
        --------
        >>> import numpy as np
        >>> from tvb.simulator import integrators, models, simulator
        >>> from tvb.datatypes.connectivity import Connectivity
        >>> sim = simulator.Simulator(
        ...     model=models.Generic2dOscillator(), simulation_length=10.0,
        ...     connectivity=Connectivity(weights=np.zeros((1, 1)), tract_lengths=np.zeros((1, 1))),
        ...     integrator=integrators.HeunDeterministic(dt=0.1))
        >>> exp = SimulationExperiment.from_tvb(sim)
        >>> exp.integration.method, exp.integration.step_size, exp.integration.duration
        ('Heun', 0.1, 10.0)
        """
        return behaviour("SimulationExperiment.from_tvb")(simulator)

    def to_tvb(self):
        """A configured TVB ``Simulator`` that runs this experiment (a SpecError naming what
        TVB cannot represent).

        Examples
        --------
        >>> exp = SimulationExperiment(dynamics="Generic2dOscillator")
        >>> exp.integration.step_size, exp.integration.duration = 0.1, 10.0
        >>> sim = exp.to_tvb()
        >>> type(sim.integrator).__name__, sim.simulation_length
        ('HeunDeterministic', 10.0)
        """
        return behaviour("SimulationExperiment.to_tvb")(self)
