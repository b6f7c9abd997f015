"""The llvm backend: the generated kernel compiled straight to machine code with llvmlite.

numba spends about a second on the first compile of a model (its one-off initialisation in a
process, then type inference and lowering of every statement); this backend writes the LLVM IR
of the drivers itself (:mod:`brainspec.backends.llvm_source`) and hands it to LLVM, the same
optimiser and code generator numba uses, so a model compiles in tens of milliseconds and runs
at numba's speed: single nodes, batches of members (parameter sweeps) and networks with delays
and stimuli. ``auto`` picks it (see :mod:`brainspec.backends.registry`).

- Members of a batch run in blocks of :data:`BLOCK`, members innermost, vectorised, on a thread
  pool (:func:`~brainspec.backends.members.run_blocks`, ``$BRAINSPEC_NUM_THREADS`` threads,
  default every CPU the process may use); fewer than :data:`SERIAL_BELOW` members run one at a
  time. A network runs every node at every step, members that share their delays in blocks
  of :data:`~brainspec.backends.network_loops.NETWORK_BLOCK` (members innermost, vectorised;
  the blocks on the pool), otherwise member by member (members on the pool). The
  host loop, noise and recording are :mod:`brainspec.backends.members`', shared with numba, so a seed gives the numpy backend's numbers.
- Compiled drivers are kept in memory by ``kernel.key`` and the statistics kept, and their
  machine code on disk (``<root>/llvm/<hash>.o``, see :mod:`brainspec.backends.diskcache`),
  keyed by the IR, LLVM's version and the CPU, so a later process skips the optimisation and
  code generation. The files are sealed (length and checksum): a damaged one is deleted and
  compiled again, with a warning, never handed to LLVM's loader (which aborts the process).
- The code is compiled for the host's CPU (its vector width), optimised at level 3, without
  fast-math: IEEE arithmetic in the generated order, as on the other backends.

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

import contextlib
import ctypes
import ctypes.util
import functools
import hashlib
import threading
from pathlib import Path

import llvmlite
import numpy as np
from llvmlite import binding as llvm

from brainspec.backends import members as members_
from brainspec.backends.diskcache import MAGIC, read_sealed, write_sealed
from brainspec.backends.llvm_source import LIBM, render_module
from brainspec.backends.loops import BLOCK, ENTRY_POINTS, STATISTICS, Driver, driver
from brainspec.cache import cache_dir
from brainspec.errors import SpecError
from brainspec.lower.kernel import KernelSpec
from brainspec.lower.plan import RunPlan

__all__ = ["BLOCK", "NAME", "SERIAL_BELOW", "compile_kernel", "render_source", "simulate",
           "simulate_stats"]  # fmt: skip

NAME = "llvm"
#: batches of fewer members run ``integrate_serial`` (a block would be mostly padding)
SERIAL_BELOW = 16

_LOCK = threading.RLock()
_CACHE: dict[str, dict] = {}  # kernel key and statistics -> its entry points


def _math_library() -> ctypes.CDLL:
    """The C library with the math functions compiled code calls (libm; the C runtime on
    Windows)."""
    names = [ctypes.util.find_library(n) for n in ("m", "c")] + ["ucrtbase", "msvcrt"]
    for name in filter(None, names):
        with contextlib.suppress(OSError):
            library = ctypes.CDLL(name)
            if all(hasattr(library, f) for f in LIBM):
                return library
    raise SpecError(
        f"the llvm backend found no C math library with {', '.join(LIBM)}",
        hint="run with backend='numba' or 'numpy'",
    )


@functools.cache
def _initialise() -> None:
    """Once per process: LLVM's native target, and libm's functions made known to it."""
    llvm.initialize_native_target()
    llvm.initialize_native_asmprinter()
    libm = _math_library()
    for name in LIBM:
        llvm.add_symbol(name, ctypes.cast(getattr(libm, name), ctypes.c_void_p).value)


def _target_machine():
    """A target machine for the host's CPU (its features, its vector width). Each engine takes
    ownership of its machine and deletes it with itself, so every compilation gets a new one."""
    _initialise()
    target = llvm.Target.from_triple(llvm.get_process_triple())
    return target.create_target_machine(
        cpu=llvm.get_host_cpu_name(),
        features=llvm.get_host_cpu_features().flatten(),
        opt=3,
        jit=True,
    )


def _object_path(module_text: str, machine) -> Path:
    """The disk cache's file for the machine code of ``module_text`` on ``machine``: keyed by
    the IR, the LLVM version, the CPU and its features, the pipeline below and the seal's format."""
    digest = hashlib.sha256()
    for part in (module_text, llvmlite.__version__, machine.triple, llvm.get_host_cpu_name(),
                 llvm.get_host_cpu_features().flatten(), sorted(_PIPELINE.items()),
                 MAGIC):  # fmt: skip
        digest.update(str(part).encode())
    return cache_dir("llvm") / f"{digest.hexdigest()[:32]}.o"


#: the optimisation pipeline's settings (part of the disk cache's key)
_PIPELINE = {"speed_level": 3, "loop_vectorization": True, "slp_vectorization": True}


def _compile(module_text: str, driver: Driver):
    """The ``driver`` of the IR ``module_text``, optimised and compiled (or its machine code
    loaded from the disk cache), as a ctypes function of the arguments the driver lists, then
    its sizes (ctypes releases the GIL while it runs)."""
    machine = _target_machine()
    module = llvm.parse_assembly(module_text)
    module.triple, module.data_layout = machine.triple, str(machine.target_data)
    module.verify()
    path = _object_path(module_text, machine)
    cached = read_sealed(path)  # None: missing, unreadable, or damaged (deleted, warned)
    if cached is None:
        tuning = llvm.create_pipeline_tuning_options(speed_level=_PIPELINE["speed_level"])
        tuning.loop_vectorization = _PIPELINE["loop_vectorization"]
        tuning.slp_vectorization = _PIPELINE["slp_vectorization"]
        passes = llvm.create_pass_builder(machine, tuning)
        passes.getModulePassManager().run(module, passes)
    engine = llvm.create_mcjit_compiler(module, machine)

    def store(_module, data: bytes) -> None:  # called when LLVM compiled, not when loaded
        with contextlib.suppress(OSError):  # an unwritable cache: compile every time
            write_sealed(path, data)

    engine.set_object_cache(notify_func=store, getbuffer_func=lambda _module: cached)
    engine.finalize_object()
    scalars = [ctypes.c_double if kind == "f64" else ctypes.c_int64 for _, kind in driver.scalars]
    signature = (
        [ctypes.c_void_p] * len(driver.arrays) + scalars + [ctypes.c_int64] * len(driver.sizes)
    )
    function = ctypes.CFUNCTYPE(None, *signature)(engine.get_function_address(driver.name))
    function.engine = engine  # the machine code lives as long as its engine
    function.module = module  # its IR (optimised, unless the code came from the disk cache)
    function.from_disk = cached is not None
    return function


def _pointer(array: np.ndarray) -> int | None:
    """The address of ``array``'s data, checked: the drivers index raw memory."""
    if not array.flags.c_contiguous or array.dtype not in (np.float64, np.int64):
        raise TypeError(
            f"llvm drivers take C-contiguous float64 or int64 arrays, not {array.dtype}"
        )
    return array.ctypes.data if array.size else None


def _caller(driver: Driver, function):
    """``function`` called with numpy arrays, as the ``driver`` lists its arguments: each array
    as its checked address, then the sizes read from the arrays' shapes."""
    n_arrays = len(driver.arrays)
    sizes = [([a.name for a in driver.arrays].index(array), axis)
             for _, array, axis in driver.sizes]  # fmt: skip

    def call(*args):
        arrays = args[:n_arrays]
        function(*map(_pointer, arrays), *args[n_arrays:],
                 *(arrays[i].shape[axis] for i, axis in sizes))  # fmt: skip

    call.driver = function
    return call


class _Kernel(dict):
    """The entry points of one kernel (``integrate_serial``, ``integrate``,
    ``integrate_stats``, ``integrate_network``: :data:`~brainspec.backends.loops.ENTRY_POINTS`),
    each compiled on its first use (a model compiles only the drivers its runs need)."""

    def __init__(self, kernel: KernelSpec, statistics: tuple[str, ...]):
        super().__init__()
        self.kernel, self.statistics = kernel, statistics

    def __missing__(self, name: str):
        if name not in ENTRY_POINTS:
            raise KeyError(f"{name!r}; the llvm backend's entry points are {list(ENTRY_POINTS)}")
        spec = driver(self.kernel, ENTRY_POINTS[name], self.statistics)
        with _LOCK:
            text = render_source(self.kernel, (spec.name,), self.statistics)
            call = _caller(spec, _compile(text, spec))
        entry = members_.entry_point(name, call)
        entry.driver = call.driver
        self[name] = entry
        return entry


def render_source(kernel: KernelSpec, drivers=None, statistics=STATISTICS) -> str:
    """The LLVM IR of ``kernel``'s ``drivers`` (by default those its runs use), before
    optimisation (what ``render("llvm")`` shows)."""
    header = (
        f"; brainspec llvm kernel: method {kernel.method}, noise "
        f"{kernel.noise} (generated by brainspec.backends.llvm; do not edit)\n"
    )
    return header + str(render_module(kernel, drivers, statistics))


def compile_kernel(kernel: KernelSpec, statistics=STATISTICS) -> _Kernel:
    """The entry points of ``kernel`` (``integrate_stats`` keeping ``statistics``), kept in
    memory and compiled as they are first used; see :mod:`brainspec.backends.members`."""
    key, statistics = members_.cache_key(kernel, statistics)
    with _LOCK:
        if key not in _CACHE:
            _CACHE[key] = _Kernel(kernel, statistics)
        return _CACHE[key]


def simulate_stats(plan: RunPlan, statistics=STATISTICS) -> dict[str, np.ndarray]:
    """Integrate ``plan`` keeping only running statistics of the recorded steps, in the kernel
    (see :func:`~brainspec.backends.members.member_statistics`)."""
    return members_.simulate_statistics(plan, compile_kernel, statistics)


def simulate(plan: RunPlan) -> np.ndarray:
    """Integrate ``plan``; return the trace ``(n_records, n_states, n_nodes, n_batch)``."""
    return members_.simulate(plan, compile_kernel, SERIAL_BELOW)
