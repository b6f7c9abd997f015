"""Adaptive integrators: ``dopri5``, ``tsit5`` and ``lsoda``, sampled on the fixed-step grid.

The output has the same rows as a fixed-step run of the same experiment: the state at
``dt, 2 dt, ..., duration`` (``dt`` is ``integration.step_size``), minus the transient rows. The
step the solver takes is chosen by its error controller from ``integration.rel_tol`` and
``abs_tol``; ``dt`` only sets where the solution is sampled. A run's nodes are one system (they
share the solver's steps); in a sweep every member is solved as its own system
(:func:`solve_members`: a loop over members with scipy, ``vmap`` with diffrax), so a member's
numbers do not depend on the others or on how the sweep is chunked.

=========  ==================================  ==========================================
method     numpy backend (scipy)               jax backend (diffrax)
=========  ==================================  ==========================================
dopri5     ``solve_ivp(method="RK45")``        ``diffrax.Dopri5`` + ``PIDController``
tsit5      not available (SpecError)           ``diffrax.Tsit5`` + ``PIDController``
lsoda      ``solve_ivp(method="LSODA")``       not available (SpecError)
=========  ==================================  ==========================================

Both paths evaluate the generated ``dfun`` of :mod:`brainspec.lower.kernel`. LSODA gets the
exact Jacobian, printed from the symbolic right-hand sides and passed in LSODA's banded form: the
flat state is laid out member by member, so the Jacobian is block diagonal with one
``n_states x n_states`` block per node and batch member (nodes are uncoupled here, coupling
inputs being constants). A Jacobian that cannot be printed (e.g. it contains ``floor``'s
derivative) is left to LSODA's banded finite differences.

diffrax runs jit-compiled in float64 (:func:`brainspec.backends.jax.x64`) with ``dt0=None`` (its
own first step), ``SaveAt(ts=grid)``, ``max_steps`` from :func:`max_steps_for` (a static budget;
it costs nothing until used) and ``dtmin`` of 100 float64 spacings at the end time, so a blow-up
stops at once. A failed solve (either library) raises :class:`SimulationError` with the time.

Noise (adaptive methods are deterministic) and discrete maps raise :class:`SpecError`, as does
the numba backend, which has no adaptive integrator (use ``"numpy"`` or ``"jax"``).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> d = Dynamics(state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.method, exp.integration.step_size, exp.integration.duration = "dopri5", 0.5, 1.0
>>> data = exp.run("numpy").integration.data
>>> data.time.values.tolist(), round(float(data[-1, 0]), 8)
([0.5, 1.0], 0.36787944)
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable

import numpy as np

from brainspec.errors import SimulationError, SpecError
from brainspec.integrators.methods import METHODS
from brainspec.integrators.methods import method as integration_method
from brainspec.lower.kernel import KernelPrinter, KernelSpec, argument_names
from brainspec.lower.plan import RunPlan, check_trace

__all__ = [
    "adaptive_plan",
    "jacobian_source",
    "max_steps_for",
    "simulate_adaptive",
    "solve_members",
]

log = logging.getLogger(__name__)

#: scipy's names of the methods the numpy backend solves (which backend solves which method:
#: :data:`brainspec.integrators.methods.METHODS`)
_SCIPY_METHODS = {"dopri5": "RK45", "lsoda": "LSODA"}


def adaptive_plan(experiment, **options) -> RunPlan:
    """The arrays of an adaptive run, as :func:`~brainspec.engine.run.make_plan` builds them
    (``options``: its ``initial_states``, ``parameter_values`` and ``batch``).

    The plan's kernel carries the adaptive method's name (for labelling results); it is not a
    fixed-step kernel and must not be given to a backend's ``simulate``.

    Examples
    --------
    >>> from brainspec import Dynamics, SimulationExperiment
    >>> exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
    >>> exp.integration.method, exp.integration.step_size, exp.integration.duration = "lsoda", 1, 3
    >>> plan = adaptive_plan(exp)
    >>> plan.kernel.method, plan.times().tolist()
    ('lsoda', [1.0, 2.0, 3.0])
    """
    from brainspec.engine.run import make_plan

    integ = experiment.integration
    method = integ.method.lower()
    fixed = experiment.model_copy(
        update={"integration": integ.model_copy(update={"method": "Euler"})}
    )
    plan = make_plan(fixed, **options)
    if plan.sigma is not None:
        raise SpecError(
            f"integration.noise is set, but adaptive methods ({method}) are deterministic",
            hint="use Heun (stochastic Heun) or Euler (Euler-Maruyama) for noise, or remove it",
        )
    if plan.kernel.method == "map":
        raise SpecError(
            f"'{experiment.dynamics.name}' is a discrete map; method {method} integrates ODEs",
            hint="leave integration.method at a fixed-step method; maps are iterated once per step",
        )
    # every path returns the whole sampled trace (also for a sweep's reductions): the solver's
    # output and the float64 trace it becomes
    check_trace(
        plan,
        per_number=16,
        what=f"the trace of the adaptive solve ({method})",
        fix="sample fewer rows: a larger step_size (for an adaptive method it only sets where "
        "the solution is sampled) or a shorter duration",
    )
    return dataclasses.replace(plan, kernel=dataclasses.replace(plan.kernel, method=method))


def max_steps_for(plan: RunPlan) -> int:
    """diffrax's step budget: 64 solver steps per output sample, at least 2**20 (a power of 2)."""
    return 2 ** max(20, math.ceil(math.log2(64 * plan.n_records)))


def simulate_adaptive(experiment, engine) -> tuple[np.ndarray, RunPlan]:
    """Integrate ``experiment`` with its adaptive method on ``engine`` (a backend module).

    Returns the trace ``(n_records, n_states, n_nodes, n_batch)`` and the plan that labels it.
    """
    integ = experiment.integration
    method = integ.method.lower()
    name = getattr(engine, "NAME", str(engine))
    _check_method(name, method)
    plan = adaptive_plan(experiment)
    if name == "numpy":
        trace = _solve_scipy(plan, integ.rel_tol, integ.abs_tol)
    else:
        trace = _solve_diffrax(plan, integ.rel_tol, integ.abs_tol)
    return trace, plan


def solve_members(plan: RunPlan, engine, rtol: float, atol: float):
    """Integrate every batch member of an adaptive ``plan`` as its own system (its own steps,
    so a member's result does not depend on the others: sweeps give the same numbers however
    they are chunked).

    Returns the trace ``(n_records, n_states, n_nodes, n_batch)`` and ``{member: reason}`` for
    the members whose solve failed (their rows are NaN from where they failed).
    """
    name = getattr(engine, "NAME", str(engine))
    _check_method(name, plan.kernel.method)
    if name == "jax":
        return _solve_diffrax_members(plan, rtol, atol)
    n_batch = plan.x0.shape[-1]
    trace = np.full(plan.trace_shape(), np.nan)
    failures = {}
    for b in range(n_batch):
        member = dataclasses.replace(
            plan,
            x0=plan.x0[..., b : b + 1],
            params=plan.params[..., b : b + 1],
            inputs=plan.inputs[..., b : b + 1],
        )
        try:
            trace[..., b : b + 1] = _solve_scipy(member, rtol, atol)
        except SimulationError as err:
            failures[b] = str(err)
    return trace, failures


def _check_method(name: str, method: str) -> None:
    """Refuse a backend without adaptive integrators, or a method the backend lacks."""
    if not any(name in m.solvers for m in METHODS.values()):
        raise SpecError(
            f"the {name} backend has no adaptive integrator (method {method})",
            hint="run with backend='numpy' (scipy) or backend='jax' (diffrax)",
        )
    solvers = integration_method(method).solvers
    if name not in solvers:
        raise SpecError(
            f"method '{method}' is not available on the {name} backend",
            hint=f"use method dopri5, or run with backend='{solvers[0]}'",
        )


def _dfun(plan: RunPlan, backend) -> Callable:
    """The generated ``dfun`` of the plan's program in ``backend``'s namespace."""
    return backend.compile_kernel(KernelSpec(plan.kernel.program, "Euler"))["dfun"]


# -- numpy: scipy.integrate.solve_ivp ------------------------------------------------------


def _solve_scipy(plan: RunPlan, rtol: float, atol: float) -> np.ndarray:
    from scipy.integrate import solve_ivp

    from brainspec.backends import numpy as backend

    dfun = _dfun(plan, backend)
    n_states, n_nodes, n_batch = plan.x0.shape
    rest = [*plan.params, *plan.inputs]
    shape = (n_nodes, n_batch, n_states)  # member-major: one state block per member

    method = plan.kernel.method
    reached = [0.0]

    def fun(t, y):
        reached[0] = max(reached[0], t)
        Y = y.reshape(shape)
        derivatives = dfun(*(Y[..., s] for s in range(n_states)), *rest, t)
        out = np.empty(shape)
        for s, value in enumerate(derivatives):
            out[..., s] = value
        if method == "lsoda" and not np.isfinite(out).all():
            raise _Diverged  # LSODA retries a non-finite derivative forever; RK45 rejects it
        return out.ravel()

    options: dict = {}
    if method == "lsoda":
        options = {"lband": n_states - 1, "uband": n_states - 1}
        jac = _banded_jacobian(plan)
        if jac is not None:
            options["jac"] = jac
    times = plan.times()
    y0 = np.moveaxis(plan.x0, 0, -1).ravel()
    try:
        with np.errstate(all="ignore"):
            sol = solve_ivp(
                fun, (0.0, float(times[-1])), y0, method=_SCIPY_METHODS[method], t_eval=times,
                rtol=rtol, atol=atol, **options,
            )  # fmt: skip
        message = None if sol.success else sol.message.rstrip(".")
    except _Diverged:
        message = "the derivatives became non-finite"
    if message is not None:
        raise SimulationError(
            f"{method} (scipy) failed near t = {reached[0]:g}: {message}; the model diverged "
            "or is too stiff for the tolerances",
            time=reached[0],
        )
    trace = sol.y.T.reshape(times.size, *shape)
    return np.ascontiguousarray(np.moveaxis(trace, -1, 1))


class _Diverged(Exception):
    """Raised inside the right-hand side to stop LSODA when the derivatives are not finite."""


_JACOBIANS: dict[str, Callable | None] = {}


def jacobian_source(program) -> str | None:
    """Source of ``jac(<states>, <parameters>, <inputs>, t)`` -> the Jacobian rows, or ``None``.

    Differentiated almost everywhere (:func:`brainspec.lower.derivatives.jacobian`: ``d|x|/dx =
    sign(x)``, steps and ``floor`` have derivative 0); ``None`` where sympy leaves a derivative
    unevaluated or a term cannot be printed (LSODA then differences the field).

    Examples
    --------
    >>> from brainspec import Dynamics
    >>> from brainspec.lower.program import lower
    >>> d = Dynamics(state_variables={"x": {"equation": "-abs(x)*x + heaviside(x, 0.5)"}})
    >>> print(jacobian_source(lower(d)))
    def jac(u_x, t):
        return ((-u_x*sign(u_x) - abs_(u_x),),)
    >>> print(jacobian_source(lower(Dynamics(state_variables={"x": {"equation": "floor(x)"}}))))
    def jac(u_x, t):
        return ((0,),)
    """
    import sympy

    jac = program.jacobian
    if jac.has(sympy.Derivative, sympy.Subs):
        log.info(
            "the Jacobian of %s has unevaluated derivatives; LSODA differences it", program.name
        )
        return None
    printer = KernelPrinter()
    try:
        rows = [
            _tuple([printer.doprint(jac[i, j]) for j in range(jac.cols)]) for i in range(jac.rows)
        ]
    except (SpecError, TypeError, NotImplementedError) as err:
        log.info("no printable Jacobian for %s (%s); LSODA differences it", program.name, err)
        return None
    return f"def jac({', '.join(argument_names(program))}):\n    return {_tuple(rows)}"


def _tuple(items: list[str]) -> str:
    return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"


def _banded_jacobian(plan: RunPlan) -> Callable | None:
    """LSODA's ``jac(t, y)`` in packed banded form for the member-major layout (see module)."""
    from brainspec.backends.numpy import namespace

    program = plan.kernel.program
    if program.key not in _JACOBIANS:
        source = jacobian_source(program)
        if source is None:
            _JACOBIANS[program.key] = None
        else:
            scope = namespace()
            code = compile(source, f"<brainspec jacobian {program.key}>", "exec")
            exec(code, scope)  # our own generated code
            _JACOBIANS[program.key] = scope["jac"]
    jac = _JACOBIANS[program.key]
    if jac is None:
        return None
    n_states, n_nodes, n_batch = plan.x0.shape
    rest = [*plan.params, *plan.inputs]
    shape = (n_nodes, n_batch, n_states)
    band = n_states - 1

    def banded(t, y):
        Y = y.reshape(shape)
        rows = jac(*(Y[..., s] for s in range(n_states)), *rest, t)
        packed = np.zeros((2 * n_states - 1, *shape))
        for i, row in enumerate(rows):
            for j, value in enumerate(row):
                packed[band + i - j, ..., j] = value  # packed[u + i - j, col j] = J[i, j]
        return packed.reshape(2 * n_states - 1, -1)

    return banded


# -- jax: diffrax ---------------------------------------------------------------------------

_SOLVERS: dict[tuple, Callable] = {}
#: the smallest step diffrax may take, in units of float64 spacing at the end time
_DTMIN_ULPS = 100


def _diffrax_solver(plan: RunPlan, per_member: bool = False) -> Callable:
    """A jitted ``solve(ts, X0, P, C, rtol, atol, dtmin)`` for the program, method and budget
    (``per_member``: vmapped over the batch axis, each member with its own steps; the results
    and step counts then have one entry per member)."""
    import diffrax
    import jax
    import jax.numpy as jnp

    from brainspec.backends import jax as backend

    method = plan.kernel.method
    max_steps = max_steps_for(plan)
    key = (plan.kernel.program.key, method, max_steps, per_member)
    if key in _SOLVERS:
        return _SOLVERS[key]
    dfun = _dfun(plan, backend)
    solver = {"dopri5": diffrax.Dopri5, "tsit5": diffrax.Tsit5}[method]()

    def solve(ts, X0, P, C, rtol, atol, dtmin):
        shape = X0.shape[1:]

        def field(t, y, args):
            values = dfun(*y, *args[0], *args[1], t)
            return tuple(jnp.broadcast_to(jnp.asarray(v, X0.dtype), shape) for v in values)

        sol = diffrax.diffeqsolve(
            diffrax.ODETerm(field), solver, t0=0.0, t1=ts[-1], dt0=None, y0=tuple(X0),
            args=(P, C), saveat=diffrax.SaveAt(ts=ts),
            stepsize_controller=diffrax.PIDController(
                rtol=rtol, atol=atol, dtmin=dtmin, force_dtmin=False
            ),
            max_steps=max_steps, throw=False,
        )  # fmt: skip
        return jnp.stack(sol.ys, axis=1), sol.result, sol.stats["num_steps"]

    if per_member:
        solve = jax.vmap(solve, in_axes=(None, -1, -1, -1, None, None, None), out_axes=(-1, 0, 0))
    _SOLVERS[key] = jax.jit(solve)
    return _SOLVERS[key]


def _run_diffrax(plan: RunPlan, rtol: float, atol: float, per_member: bool):
    import jax.numpy as jnp

    from brainspec.backends.jax import x64

    solve = _diffrax_solver(plan, per_member)
    times = plan.times()
    dtmin = _DTMIN_ULPS * np.finfo(float).eps * times[-1]
    with x64():
        f64 = jnp.float64
        ys, result, steps = solve(
            jnp.asarray(times, f64), jnp.asarray(plan.x0, f64), jnp.asarray(plan.params, f64),
            jnp.asarray(plan.inputs, f64), f64(rtol), f64(atol), f64(dtmin),
        )  # fmt: skip
        return np.asarray(ys), result, np.asarray(steps)


def _diffrax_failure(plan: RunPlan, trace: np.ndarray, result, steps) -> SimulationError | None:
    """The error of a failed diffrax solve (``trace`` its rows, NaN after a blow-up), or None."""
    import diffrax

    if result == diffrax.RESULTS.successful:
        return None
    times = plan.times()
    finite = np.isfinite(trace).reshape(times.size, -1).all(axis=1)
    reached = float(times[np.argmin(finite)]) if not finite.all() else None
    near = "" if reached is None else f" before t = {reached:g}"
    return SimulationError(
        f"{plan.kernel.method} (diffrax) stopped{near} after {int(steps)} steps: "
        f"{diffrax.RESULTS[result]} The model diverged or is too stiff for the "
        "tolerances; try lsoda on the numpy backend or looser tolerances",
        time=reached,
    )


def _solve_diffrax(plan: RunPlan, rtol: float, atol: float) -> np.ndarray:
    trace, result, steps = _run_diffrax(plan, rtol, atol, per_member=False)
    error = _diffrax_failure(plan, trace, result, steps)
    if error is not None:
        raise error
    return trace


def _solve_diffrax_members(plan: RunPlan, rtol: float, atol: float):
    import jax

    trace, result, steps = _run_diffrax(plan, rtol, atol, per_member=True)
    failures = {}
    for b in range(trace.shape[-1]):
        one = jax.tree_util.tree_map(lambda v, b=b: v[b], result)
        error = _diffrax_failure(plan, trace[..., b], one, steps[b])
        if error is not None:
            failures[b] = str(error)
    return trace, failures
