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

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field, field_validator, model_validator

from brainspec.errors import SpecError
from brainspec.integrators.methods import Method, method
from brainspec.schema.base import SpecModel, behaviour
from brainspec.schema.continuation import Continuation
from brainspec.schema.dynamics import Dynamics, Equation
from brainspec.schema.exploration import Exploration
from brainspec.schema.network import Coupling, Network, Stimulus
from brainspec.schema.observation import Observation

__all__ = ["Integration", "Noise", "SimulationExperiment"]

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]

_DERIVED_INTEGRATION_KEYS = ("number_of_stages", "intermediate_expressions", "update_expression")


class Noise(SpecModel):
    """Noise ``dX = f dt + g dW``: additive (``g = intensity``) or multiplicative (``expression``).

    ``intensity`` is sigma, one value for every target or a value per state variable; ``targets``
    (default: every state variable) names the noisy variables; ``expression`` is ``g(X)`` for
    multiplicative noise, scaled by ``intensity``. A ``seed`` makes a run reproducible.

    ``nsig`` is TVB's way of giving it (``noise.Additive(nsig=D)``): the diffusion coefficient
    ``D``, with ``g = sqrt(2 D)`` (The Virtual Brain's ``Additive.gfun``), so a TVB script's
    ``nsig`` carries over as it is; ``intensity`` then holds ``sqrt(2 nsig)`` (both are kept,
    and must agree when both are given).

    Examples
    --------
    >>> Noise(intensity=0.1, seed=42).targets is None
    True
    >>> Noise(nsig=0.005).intensity
    0.1
    >>> Noise(nsig={"y4": 2e-6}).intensity
    {'y4': 0.002}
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


class Integration(SpecModel):
    """How to integrate: method, step, duration, tolerances (adaptive methods), noise.

    Fixed-step methods are ``Euler``, ``Heun`` (default) and ``RK4``; adaptive ones ``dopri5``,
    ``tsit5`` and ``lsoda``. Times are in ``time_scale`` units (ms). ``transient_time`` is
    integrated and dropped from the result. The stage description written to YAML
    (``number_of_stages``, ``intermediate_expressions``, ``update_expression``) is derived from
    ``method``; when read back it must agree with it.

    Examples
    --------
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
    time_scale: str = "ms"
    duration: PositiveFloat = 1000.0
    step_size: PositiveFloat = 0.01220703125
    transient_time: NonNegativeFloat = 0.0
    scipy_ode_base: bool = False
    delayed: bool = True
    noise: Noise | None = None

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

    @property
    def is_adaptive(self) -> bool:
        """True for the adaptive methods (dopri5, tsit5, lsoda)."""
        return method(self.method).adaptive

    def to_data(self) -> dict[str, Any]:
        data = super().to_data()
        out: dict[str, Any] = {}
        for key, value in data.items():
            if key == "delayed":
                out.update(_method_description(self.method))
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
        for entries in (self.explorations, self.observations, self.stimuli, self.continuations):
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
        self.complete()
        out: dict[str, Any] = {}
        for key, value in super().to_data().items():
            out[key] = value
            if key == "id":
                out["model"] = self.dynamics.name
        return out

    def run(self, backend: str = "auto", **options):
        """Run the experiment; returns a :class:`~brainspec.results.ExperimentResult`.

        ``backend`` is ``"auto"`` (default), ``"numpy"``, ``"numba"``, ``"jax"`` or ``"llvm"``.
        ``keep_nonfinite=True`` returns a diverging run instead of raising SimulationError.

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

    def render(self, format: str = "yaml") -> str:
        """Render as ``"yaml"`` (lossless) or ``"markdown"`` (a report)."""
        return behaviour("SimulationExperiment.render")(self, format)

    def _repr_markdown_(self) -> str:
        return self.render("markdown")

    @classmethod
    def from_yaml(cls, source: str | Path) -> SimulationExperiment:
        """Load an experiment from YAML text or a file (safe loader)."""
        return behaviour("SimulationExperiment.from_yaml")(cls, source)
