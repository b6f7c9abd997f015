"""The noise of a run that a batch may vary, and the run's seed.

:func:`noise_parameters` names the intensities an exploration or a fit may sweep
(``noise.intensity``, ``noise.intensity.<variable>``), :func:`swept_noise` sets the members'
values in a plan's ``sigma``, and :func:`noise_seed` is the seed a run draws with (the
experiment's, or a fresh one recorded in its results).
"""

from __future__ import annotations

import numpy as np

from brainspec.errors import SpecError
from brainspec.lower.program import Program
from brainspec.symbolic.modes import element

__all__ = ["noise_parameters", "noise_seed", "swept_noise"]


def noise_parameters(experiment) -> dict[str, list[str]]:
    """The noise intensities a batch may vary, each with the state variables it sets:
    ``noise.intensity`` (one intensity for every noisy variable) or, for intensities given per
    variable, ``noise.intensity.<variable>``. Per-node intensities are not swept. Members
    draw the experiment's noise scaled by their intensity, so a member swept to 0 still draws
    (its draws times 0) where a single run at intensity 0 would not: it equals that run in
    distribution, not draw for draw.

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> from brainspec.schema import Noise
    >>> d = Dynamics(state_variables={"x": {"equation": "-x"}, "y": {"equation": "-y"}})
    >>> exp = SimulationExperiment(dynamics=d)
    >>> exp.integration.noise = Noise(intensity=0.1)
    >>> noise_parameters(exp)
    {'noise.intensity': ['x', 'y']}
    >>> exp.integration.noise = Noise(intensity={"y": 0.2})
    >>> noise_parameters(exp)
    {'noise.intensity.y': ['y']}
    """
    noise = experiment.integration.noise
    if noise is None:
        return {}
    if isinstance(noise.intensity, dict):
        return {f"noise.intensity.{s}": [s] for s, v in noise.intensity.items()
                if np.ndim(v) == 0}  # fmt: skip
    if np.ndim(noise.intensity):
        return {}
    return {"noise.intensity": list(noise.targets or experiment.dynamics.state_variables)}


def swept_noise(experiment, prog: Program, sigma, noisy, overrides) -> None:
    """Set the intensities of :func:`noise_parameters` that ``overrides`` holds per member in
    ``sigma`` (``(noisy states, nodes, batch)``)."""
    for name, states in noise_parameters(experiment).items():
        if name not in overrides:
            continue
        rows = [r for r, i in enumerate(noisy) if element(prog.states[i])[0] in states]
        if not rows:
            raise SpecError(
                f"'{name}' is swept, but the experiment's intensity of {', '.join(states)} is 0, "
                "so the run draws no noise for it",
                hint="give the noise a nonzero intensity to sweep it from",
            )
        sigma[rows] = overrides[name][None, None, :]


def noise_seed(experiment) -> int | None:
    """The run's seed: the experiment's noise seed, or a fresh one (recorded in results) when
    none is set. Without noise, random initial conditions have one too (``integration.seed``,
    or a fresh one); otherwise there is none."""
    integ = experiment.integration
    noise = integ.noise
    if noise is None:
        if integ.initial_conditions != "random":
            return None
        if integ.seed is not None:
            return integ.seed
        return int(np.random.SeedSequence().entropy % (2**63))
    if noise.seed is not None:
        return noise.seed
    if integ.seed is not None:
        return integ.seed
    return int(np.random.SeedSequence().entropy % (2**63))
