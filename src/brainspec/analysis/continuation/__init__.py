"""Numerical continuation and bifurcation analysis of equilibria, cycles and their bifurcations.

:func:`run_continuation` runs one :class:`~brainspec.schema.Continuation` of an experiment
(``SimulationExperiment.run`` calls it for each) and returns a :class:`ContinuationResult`:
``.branches`` (xarray Datasets along ``point``), ``.special_points``
(:class:`SpecialPoint`: ``kind``, ``parameters``, ``state``, ``frequency``, ...), ``.curves``
(codimension-2) and ``.plot(variable)``.

The methods, module by module:

- :mod:`~.system`, :mod:`~.network`: the vector field with its exact Jacobian and parameter
  derivatives (sympy, lambdified), of one node or of every node of a coupled network;
- :mod:`~.arclength`: pseudo-arclength continuation (Keller) with Newton correction, step
  control, and the location of test functions' zeros (Brent);
- :mod:`~.equilibria`: equilibrium branches, folds, Hopf points, branch points and switching;
- :mod:`~.lyapunov`: the first Lyapunov coefficient of Hopf points (super- or subcritical);
- :mod:`~.cycles`: periodic orbits by orthogonal collocation, Floquet multipliers, folds of
  cycles, period doubling, tori; :mod:`~.start`: the cycle a time integration settles on;
  :mod:`~.ends`: how a family of cycles ends (a Hopf point, a SNIC, a homoclinic orbit);
- :mod:`~.codim2`: fold and Hopf curves in two parameters (cusp, Bogdanov–Takens);
- :mod:`~.result`: the result (its bifurcation diagram is :mod:`brainspec.plot.continuation`).

Examples
--------
>>> import math
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Continuation, Range
>>> d = Dynamics(name="Hopf", state_variables={
...         "x": {"equation": "mu*x - y - x*(x**2 + y**2)"},
...         "y": {"equation": "x + mu*y - y*(x**2 + y**2)"}},
...     parameters={"mu": {"value": -0.5}})
>>> exp = SimulationExperiment(dynamics=d, continuations={"mu": Continuation(
...     free_parameters={"mu": Range(lo=-1, hi=0.25)}, ds=0.05, ds_max=0.2, cycles=True)})
>>> res = run_continuation(exp, "mu")
>>> [h] = res.special("hopf")
>>> round(h.parameters["mu"], 12) + 0.0, round(h.frequency * 2 * math.pi, 12)
(0.0, 1.0)
>>> round(h.lyapunov, 12), h.criticality  # dz/dt = (mu + i) z - |z|^2 z: l1 = Re(c)/omega
(-1.0, 'supercritical')
>>> cyc = res.cycles[0]
>>> round(float(cyc.x_max[-1]), 8), round(float(cyc.period[-1]), 8)  # radius sqrt(mu), 2 pi
(0.5, 6.28318531)
>>> cyc.attrs["end_labels"]  # born at the Hopf point, ends at the interval's end
'hopf; interval'
"""

from brainspec.analysis.continuation.result import LABELS, ContinuationResult, SpecialPoint
from brainspec.analysis.continuation.run import run_continuation

__all__ = ["LABELS", "ContinuationResult", "SpecialPoint", "run_continuation"]
