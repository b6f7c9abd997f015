"""The numba backend: the generated kernel compiled to vectorised loops over members.

The kernel source of :mod:`brainspec.lower.kernel` (the same text the numpy backend runs) is
put into a module (written by :mod:`brainspec.backends.numba_source`, see :func:`render_source`)
whose functions are compiled with ``numba.njit``, together with the drivers of
:mod:`brainspec.backends.loops` (the llvm backend compiles the same descriptions).

Loop layout
    Nodes and batch members are flattened into ``M`` independent members. A batch runs in
    blocks of :data:`BLOCK` members, members innermost: a block's states, parameters and
    statistics live in one local array, row by row, and the inner loop steps every member of
    the block with straight-line code (``step`` and ``dfun`` are written out, and :func:`vexp`
    has no branches), which LLVM vectorises. Blocks run on a thread pool (the drivers release
    the GIL; :func:`run_blocks`), which compiles much faster than ``prange``. A run of fewer
    than :data:`SERIAL_BELOW` members runs one member at a time with its state in scalars.
    Networks step every node at every step, in blocks of members sharing their delays
    (members innermost) or member by member, on the same pool.
Time chunks and noise
    The run goes chunk by chunk (:func:`~brainspec.lower.plan.time_chunks`); the state is
    carried between chunks in an array and the noise of each chunk is drawn on the host with
    :func:`~brainspec.lower.draws.noise_increments`, so a seed gives the numpy backend's
    numbers.
Caching
    Compiled modules are kept in memory by ``kernel.key``. On disk, the module text is written
    once (atomically) to ``<root>/numba/<hash of the text>.py``, where ``<root>`` is
    ``$BRAINSPEC_CACHE_DIR``, else ``$XDG_CACHE_HOME/brainspec``, else ``~/.cache/brainspec``;
    it is run from there, so numba's cache (``cache=True``, in ``__pycache__`` beside it) spares
    the compilation in later processes. That cache is checked
    (:mod:`brainspec.backends.numba_cache`): a damaged file is compiled again, with a warning.
    Where the directory cannot be written, the module is compiled in memory instead.

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.engine.run import make_plan
>>> d = Dynamics(state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
>>> exp = SimulationExperiment(dynamics=d)
>>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
>>> round(float(simulate(make_plan(exp))[-1, 0, 0, 0]), 6)  # Heun: 0.905**10
0.368541
"""

from __future__ import annotations

import hashlib
import logging
import math
import sys
import threading
import types as pytypes
from pathlib import Path

import numba
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic

from brainspec import cache as caches
from brainspec.backends import members as members_
from brainspec.backends.diskcache import write_once
from brainspec.backends.loops import BLOCK, ENTRY_POINTS, STATISTICS
from brainspec.backends.numba_cache import check_module, checked_jit
from brainspec.backends.numba_source import render_source
from brainspec.lower.kernel import NAMESPACE_NAMES, KernelSpec
from brainspec.lower.plan import RunPlan

__all__ = [
    "BLOCK",
    "NAME",
    "SERIAL_BELOW",
    "STATISTICS",
    "cache_dir",
    "compile_kernel",
    "namespace",
    "render_source",
    "run_blocks",
    "simulate",
    "simulate_stats",
    "vexp",
]

NAME = "numba"

logger = logging.getLogger(__name__)

_scalar = checked_jit(error_model="numpy")


# -- exp: branch-free, so that loops over members vectorise --------------------------------------
@intrinsic
def _as_float(typingctx, bits):
    """The float64 whose IEEE bits are the int64 ``bits`` (an LLVM bitcast: it vectorises)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@intrinsic
def _as_bits(typingctx, value):
    """The IEEE bits of the float64 ``value`` as an int64 (an LLVM bitcast: it vectorises)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


_INV_LN2 = 1.44269504088896338700e00
_LN2_HI, _LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10  # hi + lo = ln 2
_SHIFT = 6755399441055744.0  # 1.5 * 2**52: adding it rounds to an integer, kept in the low bits
_P1, _P2, _P3 = 1.66666666666666019037e-01, -2.77777777770155933842e-03, 6.61375632143793436117e-05
_P4, _P5 = -1.65339022054652515390e-06, 4.13813679705723846039e-08


@_scalar
def vexp(x):
    """``exp(x)`` for float64, within 1 ulp, with no branches (so a loop calling it vectorises).

    libm's ``exp`` is a scalar call that stops LLVM from vectorising a loop over members; this
    one is straight-line arithmetic (the block drivers' copy of the kernel calls it; one member
    at a time, libm's is faster). Method: Cody & Waite's range reduction, ``x = k ln2 + r``
    with ``k = round(x / ln2)``, ``|r| <= ln2 / 2`` and ``ln 2`` split into a part exact in
    products with ``k`` and a small rest; then ``exp(r) = 1 + 2r / (2 - R(r))`` (written as
    ``1 - ((lo - r c / (2 - c)) - hi)``, ``c = r - r**2 R(r**2)``) with the degree-5 Remez
    polynomial ``R`` and the constants of fdlibm's ``e_exp.c`` (Sun Microsystems, freely
    distributable). ``2**k`` is built from its bits, as two factors ``2**(k//2) * 2**(k - k//2)``
    so that results near overflow need no intermediate infinity and subnormal results round
    once. Beyond the range, the argument is held at -746 or 710 (giving 0 and inf); nan stays
    nan. Measured: at most 0.9 ulp from the exact value; about 90% of results equal libm's.
    """
    xc = x if x < 710.0 else 710.0
    xc = xc if xc > -746.0 else -746.0  # nan becomes 710 here and is given back at the end
    shifted = xc * _INV_LN2 + _SHIFT
    kf = shifted - _SHIFT  # round(x / ln2), ties to even
    k = _as_bits(shifted) - _as_bits(_SHIFT)
    hi = xc - kf * _LN2_HI
    lo = kf * _LN2_LO
    r = hi - lo
    rr = r * r
    c = r - rr * (_P1 + rr * (_P2 + rr * (_P3 + rr * (_P4 + rr * _P5))))
    y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi)
    half = k >> 1
    result = (y * _as_float((half + 1023) << 52)) * _as_float((k - half + 1023) << 52)
    return result if x == x else x + x


# -- the rest of the scalar namespace: numpy semantics on floats ---------------------------------
# math's functions compile faster than numpy's ufuncs and, under error_model="numpy", give the
# same values and the same nan for arguments out of their domain (log(-1), sqrt(-1), asin(2)).
exp, log, sqrt, sin, cos, tan = math.exp, math.log, math.sqrt, math.sin, math.cos, math.tan
tanh, sinh, cosh, arcsin, arccos = math.tanh, math.sinh, math.cosh, math.asin, math.acos
arctan, arctan2 = math.atan, math.atan2
floor, ceil, mod = np.floor, np.ceil, np.mod  # floats (math.floor gives ints), Python's mod sign
pi, nan = np.pi, np.nan
erf, erfc = math.erf, math.erfc


@_scalar
def abs_(x):
    """``abs(x)``."""
    return abs(x)


@_scalar
def sign(x):
    """numpy's ``sign``: -1, 0 or 1 (as floats), nan for nan."""
    if x > 0:
        return 1.0
    if x < 0:
        return -1.0
    if x == 0:
        return 0.0
    return np.nan


@_scalar
def heaviside(x, h0):
    """numpy's ``heaviside``: 0 below zero, ``h0`` at zero, 1 above, nan for nan."""
    if x < 0:
        return 0.0
    if x > 0:
        return 1.0
    if x == 0:
        return float(h0)
    return np.nan


@_scalar
def minimum(a, b):
    """numpy's ``minimum`` (nan if either is nan)."""
    return a if (a != a or a <= b) else b


@_scalar
def maximum(a, b):
    """numpy's ``maximum`` (nan if either is nan)."""
    return a if (a != a or a >= b) else b


@_scalar
def where(condition, a, b):
    """``a`` where ``condition`` holds, else ``b``."""
    return a if condition else b


@_scalar
def logical_and(a, b):
    """``a and b`` as a bool."""
    return bool(a) and bool(b)


@_scalar
def logical_or(a, b):
    """``a or b`` as a bool."""
    return bool(a) or bool(b)


@_scalar
def logical_not(a):
    """``not a``."""
    return not a


def namespace() -> dict:
    """The functions the generated source calls, for scalars inside compiled code."""
    scope = globals()
    return {name: scope[name] for name in NAMESPACE_NAMES}


# -- running blocks of members on threads ----------------------------------------------------------
#: batches of fewer members run ``integrate_serial`` (a block would be mostly padding)
SERIAL_BELOW = 16


def _threads() -> int:
    """The threads of numba's drivers: ``numba.config.NUMBA_NUM_THREADS``."""
    return max(1, int(numba.config.NUMBA_NUM_THREADS))


def run_blocks(kernel, members: int, *args) -> None:
    """:func:`brainspec.backends.members.run_blocks` in blocks of :data:`BLOCK` members on
    ``numba.config.NUMBA_NUM_THREADS`` threads."""
    members_.run_blocks(kernel, members, *args, block=BLOCK, threads=_threads())


def cache_dir() -> Path:
    """Where generated modules are written: ``<root>/numba`` (see
    :mod:`brainspec.backends.diskcache`)."""
    return caches.cache_dir("numba")


def _load(text: str) -> dict:
    """The namespace of the module ``text``: imported from the disk cache, its functions on
    numba's checked cache (:mod:`brainspec.backends.numba_cache`), or, where the cache cannot be
    written, compiled in memory."""
    name = f"brainspec_numba_{hashlib.sha256(text.encode()).hexdigest()[:32]}"
    if name in sys.modules:
        return vars(sys.modules[name])
    path = cache_dir() / f"{name}.py"
    try:
        write_once(path, text)
        namespace = _execute(name, text, str(path), register=True)
    except (OSError, RuntimeError) as err:  # RuntimeError: numba found nowhere to cache
        if isinstance(err, RuntimeError) and "cannot cache" not in str(err):
            raise
        logger.info("numba module %s compiles in memory: %s", name, err)
        return _execute(name, text, f"<brainspec numba {name}>", register=False)
    check_module(namespace)
    return namespace


def _execute(name: str, text: str, filename: str, register: bool) -> dict:
    """Run the module ``text`` (compiled from source, never from a ``.pyc`` that could be
    damaged) as module ``name`` whose file is ``filename``; ``register`` puts it in
    ``sys.modules`` (numba's cache looks it up there)."""
    module = pytypes.ModuleType(name)
    if register:
        module.__file__ = filename
        sys.modules[name] = module
    try:
        exec(compile(text, filename, "exec"), vars(module))  # our generated code
    except BaseException:
        sys.modules.pop(name, None)
        raise
    return vars(module)


_CACHE: dict[str, dict] = {}
_SLP_LOCK = threading.Lock()


def _with_slp(dispatcher):
    """``dispatcher``, compiled (or loaded from numba's cache) on its first call with LLVM's
    SLP vectoriser on, for this function only.

    numba leaves SLP off by default since it met miscompilations (numba PR #8852); the llvm
    backend keeps it on for every driver. A network block's members sit side by side in
    ``<NETWORK_BLOCK x double>`` rows whose straight-line arithmetic only SLP turns into
    vector instructions: with it a 16-member coupling sweep on 80 delayed regions takes
    0.1-0.2x the time of 16 single runs instead of 0.4x (``benchmarks/bench_network_sweep.py``).
    Its numbers are tested equal to the member driver's.
    """

    def call(*args):
        if not dispatcher.signatures:
            with _SLP_LOCK:  # one thread compiles; the flag is numba's, read while it compiles
                if not dispatcher.signatures:
                    saved, numba.core.config.SLP_VECTORIZE = numba.core.config.SLP_VECTORIZE, 1
                    try:
                        dispatcher.compile(tuple(numba.typeof(a) for a in args))
                    finally:
                        numba.core.config.SLP_VECTORIZE = saved
        return dispatcher(*args)

    return call


def compile_kernel(kernel: KernelSpec, statistics=STATISTICS) -> dict:
    """The generated module's namespace for ``kernel`` (``step``, ``dfun``, the drivers
    ``_integrate_block`` ...; ``_stats_block`` keeping ``statistics``) with the entry points of
    :mod:`brainspec.backends.members` (``integrate``, ``integrate_serial`` ...) over them.

    Functions compile on their first call (or load from numba's disk cache).
    """
    key, statistics = members_.cache_key(kernel, statistics)
    if key not in _CACHE:
        scope = dict(_load(render_source(kernel, statistics)))
        for entry, driver in ENTRY_POINTS.items():
            if f"_{driver}" in scope:
                function = scope[f"_{driver}"]
                if driver == "integrate_network_block":
                    function = _with_slp(function)
                scope[entry] = members_.entry_point(entry, function, _threads)
        _CACHE[key] = scope
    return _CACHE[key]


def simulate_stats(plan: RunPlan, statistics=STATISTICS) -> dict[str, np.ndarray]:
    """Integrate ``plan`` keeping only running statistics of the recorded steps, in the kernel
    (see :func:`~brainspec.backends.members.member_statistics`)."""
    return members_.simulate_statistics(plan, compile_kernel, statistics)


def simulate(plan: RunPlan) -> np.ndarray:
    """Integrate ``plan``; return the trace ``(n_records, n_states, n_nodes, n_batch)``."""
    return members_.simulate(plan, compile_kernel, SERIAL_BELOW)
