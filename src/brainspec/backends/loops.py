"""The drivers of the compiled backends, described once.

A driver is the loop that runs a kernel's ``step`` over members and time: loading a block of
members, the step of every member, recording rows or running statistics, the network's
coupling from a history with delays, the stimuli. Each driver is described once, as a
:class:`~brainspec.backends.driver_spec.Driver`: its arguments (arrays with their shapes,
scalars) and its body, a small subset of Python (``for ... in range``, ``if``, assignments to
names and to array elements, arithmetic on floats and integers, ``min``, ``abs``, ``float``,
``int``, conditional expressions, the kernel's functions written out). Two small printers turn
it into code: :mod:`brainspec.backends.numba_source` (Python text for ``numba.njit``) and
:mod:`brainspec.backends.llvm_source` (LLVM IR). So a new delay read, coupling feature or
streamed observation is written once, for both.

The drivers (their names are :data:`DRIVERS`, :func:`driver` hands them out; each steps its
members ``b0 .. b1 - 1`` of blocks, members or batch members, so the host can split them over
threads):

- ``integrate_serial`` one member at a time, its rows in scalars;
- ``integrate_block`` and ``stats_block``: blocks of :data:`BLOCK` members, members innermost
  in one local array of rows ``Z[row * BLOCK + j]`` (states, parameters, inputs, noise
  increments; for statistics Welford's mean and M2, min, max, the first non-finite step and
  its state); every access is a constant offset plus ``j`` and the step of the block's
  members is one straight-line loop calling the branch-free ``_vexp``, so LLVM vectorises it.
  The last block is padded with copies of its last member (never written out); rows are
  copied to and from the arrays row by row (one contiguous copy of the block's members each);
- ``integrate_network`` and ``integrate_network_block``: every node at every step, member by
  member or in blocks of members that share their delays (see
  :mod:`brainspec.backends.network_loops`).

The arrays and the host side of these drivers are :mod:`brainspec.backends.members`'.

Examples
--------
>>> from brainspec import Dynamics
>>> from brainspec.lower.program import lower
>>> d = Dynamics(state_variables={"x": {"equation": "-x"}})
>>> serial = driver(KernelSpec(lower(d), "Euler"), "integrate_serial")
>>> [a.name for a in serial.arrays], serial.sizes
(['X', 'P', 'C', 'W', 'out'], (('M', 'X', 1),))
>>> print(serial.body)
    for _b in range(b0, b1):
        _m0 = _b * 1
        _m = _m0
        _z0 = X[0, _m]
        for _i in range(count):
            _n = start + _i
            _t = _n * dt
            _k = _n - n_transient
            _s0_u_x = _z0
            _s0_t = _t
            _s0_dt = dt
            _s1_u_x = _s0_u_x
            _s1_t = _s0_t
            _s1_d_u_x = -_s1_u_x
            _s0_k0_u_x = _s1_d_u_x
            _s0_next_u_x = _s0_u_x + _s0_dt * _s0_k0_u_x
            _r0 = _s0_next_u_x
            _z0 = float(_r0)
            if _k >= 0:
                out[_k, 0, _m0] = _z0
        X[0, _m0] = _z0
"""

from __future__ import annotations

from brainspec.backends.driver_spec import (
    CHUNK,
    SHARE,
    Array,
    Driver,
    indent,
    vector_functions,
    written_out,
)
from brainspec.backends.network_loops import NETWORK_BLOCK, network, network_block
from brainspec.lower.kernel import KernelSpec, kernel_source

__all__ = [
    "BLOCK", "DRIVERS", "ENTRY_POINTS", "NETWORK_BLOCK", "STATISTICS", "Array", "Driver", "driver",
    "vector_functions",
]  # fmt: skip

#: members per block of the block drivers (a multiple of every SIMD width)
BLOCK = 64
#: the drivers a kernel can have
DRIVERS = ("integrate_serial", "integrate_block", "stats_block", "integrate_network",
           "integrate_network_block")  # fmt: skip
#: the entry points of :mod:`brainspec.backends.members` and the driver each runs
ENTRY_POINTS = {
    "integrate_serial": "integrate_serial",
    "integrate": "integrate_block",
    "integrate_stats": "stats_block",
    "integrate_network": "integrate_network",
    "integrate_network_block": "integrate_network_block",
}
#: the running statistics ``stats_block`` can keep (Welford's mean and M2, min, max)
STATISTICS = ("mean", "m2", "min", "max")


def _members(kernel: KernelSpec, name: str, lanes: int, kept) -> Driver:
    """``integrate_serial`` (``lanes`` 1), ``integrate_block`` or ``stats_block`` (``kept``
    statistics; ``None``: record the rows)."""
    prog = kernel.program
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w = len(kernel.noise_states)
    w0 = n + n_p + n_c  # first noise row
    a0 = w0 + n_w  # statistics: mean rows, then M2, min, max; then F and G
    f0 = a0 + 4 * n
    stats = kept is not None
    n_rows = f0 + 2 if stats else a0
    one = lanes == 1
    member = "_m0" if one else "_m0 + _j"

    def z(row: int) -> str:
        return f"_z{row}" if one else (f"Z[{row * lanes} + _j]" if row else "Z[_j]")

    def lanes_of(count: str, body: list[str]) -> list[str]:
        return body if one else [f"for _j in range({count}):", *indent(body, 1)]

    def rows(count: int, first: int, line) -> list[str]:
        """``line(at, q)`` for the ``count`` rows from ``first``, ``at(k)`` being the row ``k``
        rows after the current one: written out in scalars (one lane), else a loop over ``q``
        (a short loop inside the loop over lanes: LLVM unrolls it and vectorises the lanes)."""
        if one:
            return [
                text for r in range(count) for text in line(lambda k, r=r: z(first + r + k), str(r))
            ]

        def at(k: int) -> str:
            return f"Z[({first + k} + _q) * {lanes} + _j]" if first + k else f"Z[_q * {lanes} + _j]"

        return [f"for _q in range({count}):", *indent(line(at, "_q"), 1)] if count else []

    def copies(count: int, first: int, line) -> list[str]:
        """``line(z, q)``, a copy between row ``q`` of an array and ``z``, its row in the
        block, for the ``count`` rows from ``first`` and the block's ``_nj`` members: rows
        outer, members inner, so each row's members are one contiguous copy (LLVM makes it a
        ``memcpy``). Members outer would vectorise over a count known only at run time, with
        checks and remainder loops that triple the time LLVM takes to compile the driver."""
        if one:
            return rows(count, first, lambda at, q: line(at(0), q))
        z_row = f"Z[({first} + _q) * {lanes} + _j]" if first else f"Z[_q * {lanes} + _j]"
        loop = ["for _j in range(_nj):", *indent(line(z_row, "_q"), 1)]
        return [f"for _q in range({count}):", *indent(loop, 1)] if count else []

    source = kernel_source(kernel)
    arguments = [z(r) for r in range(w0)] + ["_t", "dt"] + [z(w0 + q) for q in range(n_w)]
    step = written_out(source, "step", arguments, [f"_r{q}" for q in range(n)], "_s",
                        vector=not one)  # fmt: skip

    load = [f"_m = {'_m0' if one else '_m0 + min(_j, _nj - 1)'}"]
    for array, first, count in (("X", 0, n), ("P", n, n_p), ("C", n + n_p, n_c)):
        load += rows(count, first, lambda at, q, a=array: [f"{at(0)} = {a}[{q}, _m]"])
    store = copies(n, 0, lambda z, q: [f"X[{q}, {member}] = {z}"])
    if stats:
        for i in range(4):
            load += rows(n, a0 + i * n, lambda at, q, i=i: [f"{at(0)} = S[{i}, {q}, _m]"])
            store += copies(n, a0 + i * n, lambda z, q, i=i: [f"S[{i}, {q}, {member}] = {z}"])
        load += [f"{z(f0)} = float(F[_m]) if F[_m] >= 0 else inf  # inf: finite so far",
                 f"{z(f0 + 1)} = float(G[_m])"]  # fmt: skip
        store += lanes_of("_nj", [f"F[{member}] = int({z(f0)}) if {z(f0)} < inf else -1",
                                  f"G[{member}] = int({z(f0 + 1)})"])  # fmt: skip

        def update(at, q: str) -> list[str]:
            """Welford's step, min, max and the first non-finite step of state ``q``."""
            mean, m2, lo, hi = (at(a0 + i * n) for i in range(4))
            lines = [f"_x = {at(0)}"]
            if "mean" in kept:
                lines += [f"_d = _x - {mean}", f"_a = {mean} + _d * _w", f"{mean} = _a"]
                lines += [f"{m2} = {m2} + _d * (_x - _a)"] if "m2" in kept else []
            lines += [f"_v = {lo}", f"{lo} = _x if _x < _v else _v"] if "min" in kept else []
            lines += [f"_v = {hi}", f"{hi} = _x if _x > _v else _v"] if "max" in kept else []
            return [  # the first non-finite step as a running min (a select: it vectorises)
                *lines,
                "_f = inf if abs(_x) < inf else float(_k)",
                f"{z(f0 + 1)} = float({q}) if _f < {z(f0)} else {z(f0 + 1)}",
                f"{z(f0)} = min({z(f0)}, _f)",
            ]

        record = ["_w = 1.0 / (_k + 1)  # the weight of step _k in the running mean"]
        record += lanes_of(str(lanes), rows(n, 0, update))
    else:
        record = copies(n, 0, lambda z, q: [f"out[_k, {q}, {member}] = {z}"])

    noise = copies(n_w, w0, lambda z, q: [f"{z} = W[_i, {q}, {member}]"])
    body = [
        *([f"Z = zeros({n_rows * lanes})"] if not one else []),
        "for _b in range(b0, b1):",
        f"    _m0 = _b * {lanes}",
        *([] if one else [f"    _nj = min({lanes}, M - _m0)"]),
        *indent(lanes_of(str(lanes), load), 1),
        "    for _i in range(count):",
        "        _n = start + _i",
        "        _t = _n * dt",
        "        _k = _n - n_transient",
        *indent(noise, 2),
        *indent(lanes_of(str(lanes), [*step, *(f"{z(q)} = float(_r{q})" for q in range(n))]), 2),
        "        if _k >= 0:",
        *indent(record, 3),
        *indent(store, 1),
    ]
    result = Array("S", "f64", (4, n, "M")) if stats else Array("out", "f64", ("count", n, "M"))
    flags = (Array("F", "i64", ("M",)), Array("G", "i64", ("M",))) if stats else ()
    arrays = (
        Array("X", "f64", (n, "M")),
        Array("P", "f64", (n_p, "M")),
        Array("C", "f64", (n_c, "M")),
        Array("W", "f64", ("count", n_w, "M")),
        result,
        *flags,
    )
    return Driver(name, arrays, (*CHUNK, *SHARE), (("M", "X", 1),), "\n".join(indent(body, 1)))


_DRIVERS: dict[tuple, Driver] = {}
#: how many drivers are kept (oldest dropped first)
MAX_DRIVERS = 64


def driver(kernel: KernelSpec, name: str, statistics=STATISTICS) -> Driver:
    """The :class:`Driver` ``name`` (one of :data:`DRIVERS`) of ``kernel``; ``stats_block``
    keeps the ``statistics`` (a subset of :data:`STATISTICS`). Kept by the kernel's key."""
    kept = tuple(s for s in STATISTICS if s in statistics) if name == "stats_block" else None
    key = (kernel.key, name, kept)
    if key not in _DRIVERS:
        if name == "integrate_network":
            spec = network(kernel)
        elif name == "integrate_network_block":
            spec = network_block(kernel)
        elif name in ("integrate_serial", "integrate_block", "stats_block"):
            spec = _members(kernel, name, 1 if name == "integrate_serial" else BLOCK, kept)
        else:
            raise ValueError(f"unknown driver {name!r}; the drivers are {DRIVERS}")
        if len(_DRIVERS) >= MAX_DRIVERS:
            _DRIVERS.pop(next(iter(_DRIVERS)))
        _DRIVERS[key] = spec
    return _DRIVERS[key]
