"""Fresh-process import costs.

1. ``import brainspec`` against importing numpy, sympy, pydantic and yaml themselves.
   Target (issue 2): no more than 1.5x the dependencies' import.
2. The workshop notebook's spring cells (sections 1.2 to 1.7 of
   ``examples/spring_mass_workshop.py``: build, YAML and Markdown, a run, plots, fixed points, a
   mass sweep, the damped spring) against the bare import of numpy, sympy, xarray and pyplot, and
   inside that fresh process the spring's Markdown render and its first run.
   Target (issue 18): at most 2x the bare import; the render and the first run each under 0.1 s.
   Measured three times: as installed; with dask hidden; and with the libraries' own one-off
   set-up done first (pint's import and registry, xarray's first DataArray), which leaves
   brainspec's own share of the render and the first run. Wherever dask is installed,
   pint.compat imports dask.base, and xarray imports dask.array (and with it scipy.sparse and
   scipy.fft) on its first DataArray; brainspec itself imports neither, and does not hide dask
   from them (that would change those libraries for the user's whole process). The render
   imports no pint (common units are printed without it); the first run is the notebook's
   first use of xarray (its import, which the bare baseline counts, and its first array); pint
   is loaded by then, for the cell before it that checks the units.
"""

import os
import subprocess
import sys
import tempfile

from _timing import fresh_process, report

BARE = "import numpy, sympy, xarray, matplotlib.pyplot"

#: the notebook's spring cells as one script; prints the render and first-run times
NOTEBOOK = """
import time
import matplotlib.pyplot as plt
import numpy as np
from brainspec import Dynamics, SimulationExperiment
from brainspec.schema import Exploration, ExplorationAxis, Range

def sv(rhs, unit, x0, text):
    return {"description": text, "unit": unit, "equation": {"rhs": rhs}, "initial_value": x0}

spring = Dynamics(name="SpringMass", description="Undamped spring-mass oscillator.",
    state_variables={"x": sv("v", "m", 2.0, "Displacement"),
                     "v": sv("-(k/m) * x", "m_per_s", 0.0, "Velocity")},
    parameters={"k": {"description": "Spring stiffness", "unit": "N_per_m", "value": 0.0001},
                "m": {"description": "Mass", "unit": "kg", "value": 1.0}})
spring.render("yaml")
start = time.process_time()
spring.render("markdown")
render = time.process_time() - start
spring.check_units()
experiment = SimulationExperiment(dynamics=spring)
experiment.integration.duration = 900.0
experiment.integration.step_size = 1.0
experiment.render("yaml")
start = time.process_time()
result = experiment.run()
first_run = time.process_time() - start
repr(result.integration.data)
result.integration.plot()
x = result.integration.data.sel(variable="x")
float(x.max() - x.min())
u0 = np.array([[-1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]])
spring.plot("x", kind="timeseries", duration=900.0, dt=1.0, n_trials=3, u_0=u0, cmap="viridis")
fig, ax = plt.subplots()
spring.state_variables["x"].domain = Range(lo=-5, hi=5)
spring.state_variables["v"].domain = Range(lo=-0.05, hi=0.05)
spring.plot("x", "v", kind="vectorfield", ax=ax)
spring.plot("x", "v", kind="phaseplane", duration=900.0, dt=1.0, n_trajectories=4,
            show_nullclines=False)
[p.stability for p in spring.fixed_points()]
sweep = SimulationExperiment(dynamics=spring)
sweep.integration.duration = 1200.0
sweep.integration.step_size = 1.0
sweep.explorations["m"] = Exploration(
    name="m", space=ExplorationAxis(parameter="m", explored_values=[0.5, 1.0, 2.0]))
sweep.run().explorations["m"].plot(overlay=True)
damped = Dynamics(name="Damped", state_variables={"x": sv("v", "m", 2.0, "Displacement"),
    "v": sv("-(k/m) * x - (c/m) * v + g_eff", "m_per_s", 0.0, "Velocity")},
    parameters={"k": {"unit": "N_per_m", "value": 0.0001}, "m": {"unit": "kg", "value": 1.0},
                "c": {"unit": "kg_per_s", "value": 0.006},
                "g_eff": {"unit": "m_per_s2", "value": 0.00015}})
damped.render("markdown")
run = SimulationExperiment(dynamics=damped)
run.integration.duration = 1800.0
run.integration.step_size = 1.0
run.run().integration.plot()
print(render, first_run)
"""


def cpu_seconds(code: str, env: dict | None = None) -> tuple[float, str]:
    """CPU time (user + system, s) of ``python -c code`` in a fresh process, and its stdout.

    CPU time, not wall time: the machine is shared, and a busy neighbour stretches wall time.
    """
    with tempfile.TemporaryFile("w+") as out:
        child = subprocess.Popen([sys.executable, "-c", code], stdout=out, env=env)
        _, status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
        if child.returncode:
            raise subprocess.CalledProcessError(child.returncode, code)
        out.seek(0)
        return usage.ru_utime + usage.ru_stime, out.read()


#: run first, it hides dask: what pint's and xarray's imports of dask (present) cost
NO_DASK = "import sys\nsys.modules['dask'] = None\n"
#: run first: the one-off set-up of pint (its registry) and xarray (its first array)
LIBRARIES_SET_UP = (
    "import numpy, xarray\nxarray.DataArray(numpy.zeros(1))\n"
    "from brainspec.symbolic.units import registry\nregistry()\n"
)


def notebook(repeat: int = 5, prefix: str = "") -> tuple[float, float, float, float]:
    """Best of ``repeat`` fresh processes of each (CPU s): the bare import, the notebook's
    spring cells, and inside the latter the spring's Markdown render and first run; ``prefix``
    runs first in both."""
    env = dict(os.environ, MPLBACKEND="Agg", BRAINSPEC_CACHE_DIR=tempfile.mkdtemp())
    bare = whole = render = first = float("inf")
    for _ in range(repeat):  # interleaved, so that both see the same neighbours
        bare = min(bare, cpu_seconds(prefix + BARE, env)[0])
        seconds, out = cpu_seconds(prefix + NOTEBOOK, env)
        r, f = map(float, out.split())
        whole, render, first = min(whole, seconds), min(render, r), min(first, f)
    return bare, whole, render, first


if __name__ == "__main__":
    baseline = fresh_process("import numpy, sympy, pydantic, yaml")
    ours = fresh_process("import brainspec")
    report("import brainspec vs numpy+sympy+pydantic+yaml", ours, baseline, limit=1.5)
    empty = fresh_process("pass")
    print(f"(an empty interpreter starts in {empty * 1e3:.1f} ms)")

    variants = [("", ""), (", dask hidden", NO_DASK),
                (", pint and xarray set up first", LIBRARIES_SET_UP)]  # fmt: skip
    for label, prefix in variants:
        bare, whole, render, first = notebook(prefix=prefix)
        name = f"workshop spring cells vs import numpy+sympy+xarray+pyplot (CPU time{label})"
        report(name, whole, bare, 2.0)
        for step, seconds in [("Markdown render", render), ("first run", first)]:
            verdict = "ok" if seconds < 0.1 else "MISSED"
            print(
                f"  the spring's {step} there: {seconds * 1e3:.1f} ms CPU (target < 100: {verdict})"
            )
