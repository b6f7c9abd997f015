"""The network drivers of the compiled backends: every node at every step, the coupling read
from a history of the nodes' past states with the edges' delays.

- ``integrate_network`` (:func:`network`): batch members ``b0 .. b1 - 1`` one at a time; the
  coupling is computed once per step from the history ring buffer and held over the step's
  stages, stimuli added;
- ``integrate_network_block`` (:func:`network_block`): blocks of :data:`NETWORK_BLOCK` members
  that share the edges' delays (every sweep but one of the conduction speed), members
  innermost, so an edge's delayed read of a block's members is one vector load.

They are :class:`~brainspec.backends.driver_spec.Driver` descriptions, printed for numba and
LLVM like the member drivers of :mod:`brainspec.backends.loops` (which hands them out by name).

Examples
--------
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.engine.run import make_plan
>>> from brainspec.schema import Coupling, Network
>>> d = Dynamics(state_variables={"x": {"equation": "-x + c", "coupling_variable": True}},
...              coupling_inputs={"c": {}})
>>> net = Network(weights=[[0.0, 1.0], [1.0, 0.0]], lengths=[[0.0, 2.0], [2.0, 0.0]])
>>> exp = SimulationExperiment(dynamics=d, network=net, coupling=Coupling())
>>> exp.integration.step_size, exp.integration.duration = 0.1, 1.0
>>> spec = network_block(make_plan(exp).kernel)
>>> spec.name, [a.name for a in spec.arrays][:5]
('integrate_network_block', ['X', 'P', 'C', 'W', 'H'])
>>> "for _e in range(indptr[_node], indptr[_node + 1]):" in spec.body  # the node's edges
True
"""

from __future__ import annotations

from brainspec.backends.driver_spec import CHUNK, SHARE, Array, Driver, indent, written_out
from brainspec.lower.kernel import KernelSpec, kernel_source

__all__ = ["NETWORK_BLOCK", "network", "network_block"]

#: members per block of ``integrate_network_block`` (a vector of doubles on AVX-512)
NETWORK_BLOCK = 8

#: an edge's reads for interpolated delays: the step before its delayed one, and its fraction
_INTERPOLATED_READ = ("_prev = _row - 1 if _row > 0 else L - 1", "_f = fractions[_e, _b]")


def network(kernel: KernelSpec) -> Driver:
    """``integrate_network``: batch members ``b0 .. b1 - 1``, every node at every step; with
    ``kernel.delays == "interpolate"`` an edge reads ``(1 - f) * H[n - k] + f * H[n - k - 1]``
    (``fractions`` ``f``, an argument only then)."""
    prog, cp = kernel.program, kernel.coupling
    interpolate = kernel.delays == "interpolate"
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w = len(kernel.noise_states)
    rows = cp.history_states if cp is not None else ()
    source = kernel_source(kernel)

    def local(name: str, row: int) -> str:  # (rows, N) arrays of one member, flat
        return f"{name}[{row} * N + _node]" if row else f"{name}[_node]"

    def per_node(loop: list[str]) -> list[str]:
        return ["for _node in range(N):", *indent(loop, 1)]

    n_cp = len(cp.parameters) if cp is not None else 0
    n_sp = sum(len(stim.parameters) for stim in kernel.stimuli)
    body = [
        f"_X = empty({n} * N)",
        f"_Y = empty({n} * N)",
        f"_C = empty({max(n_c, 1)} * N)",
        "for _b in range(b0, b1):",
        *indent(per_node([f"{local('_X', q)} = X[{q}, _node, _b]" for q in range(n)]), 1),
        *(f"    _cp{i} = CP[{i}, _b]" for i in range(n_cp)),  # a member's coupling and
        *(f"    _sp{i} = SP[{i}, _b]" for i in range(n_sp)),  # stimulus parameters
        "    for _i in range(count):",
        "        _n = start + _i",
        "        _t = _n * dt",
        "        _pos = _n % L",
    ]
    fill = [f"H[_b, {r}, _node, _pos] = {local('_X', q)}" for r, q in enumerate(rows)]
    fill += [f"{local('_C', k)} = C[{k}, _node, _b]" for k in range(n_c)]
    body += indent(per_node(fill), 2) if fill else []
    if cp is not None:
        parameters = [f"_cp{i}" for i in range(n_cp)]
        nodes = [] if "N" in cp.parameters else ["float(N)"]

        def delayed(q: int) -> str:
            now = f"H[_b, {rows.index(q)}, _j, _row]"
            if not interpolate:
                return now
            return f"(1.0 - _f) * {now} + _f * H[_b, {rows.index(q)}, _j, _prev]"

        for number, (term, target) in enumerate(zip(cp.terms, cp.targets, strict=True)):
            values = [local("_X", q) if side == "i" else delayed(q) for q, side in term]
            pre = written_out(source, "coupling_pre", [*values, *parameters], ["_pre"],
                               f"_p{number}_")  # fmt: skip
            post = written_out(source, "coupling_post", ["_acc", *parameters, *nodes],
                                ["_post"], f"_q{number}_")  # fmt: skip
            gather = [
                "_j = sources[_e]",
                "_row = _pos - delays[_e, _b]  # (n - delay) % L, as 0 <= delay < L",
                "_row = _row + L if _row < 0 else _row",
                *(_INTERPOLATED_READ if interpolate else ()),
                *pre,
                "_acc = _acc + weights[_e] * _pre",
            ]
            slot = local("_C", target)
            edges = ["_acc = 0.0", "for _e in range(indptr[_node], indptr[_node + 1]):"]
            body += indent(per_node([*edges, *indent(gather, 1), *post,
                                      f"{slot} = {slot} + _post"]), 2)  # fmt: skip
    offset = 0
    for k, stim in enumerate(kernel.stimuli):
        parameters = [f"_sp{offset + i}" for i in range(len(stim.parameters))]
        offset += len(stim.parameters)
        body += indent(written_out(source, f"stimulus_{k}", ["_t", *parameters], [f"_v{k}"],
                                     f"_u{k}_"), 2)  # fmt: skip
        slot = local("_C", stim.target)
        body += indent(per_node([f"{slot} = {slot} + _v{k} * SW[{k}, _node]"]), 2)
    arguments = [local("_X", q) for q in range(n)] + [f"P[{q}, _node, _b]" for q in range(n_p)]
    arguments += [local("_C", k) for k in range(n_c)] + ["_t", "dt"]
    arguments += [f"W[_i, {q}, _node, _b]" for q in range(n_w)]
    step = written_out(source, "step", arguments, [f"_r{q}" for q in range(n)], "_s")
    body += indent(per_node([*step, *(f"{local('_Y', q)} = float(_r{q})" for q in range(n))]), 2)
    advance = [f"{local('_X', q)} = {local('_Y', q)}" for q in range(n)]
    advance += [
        "if _k >= 0:",
        *(f"    out[_k, {q}, _node, _b] = {local('_X', q)}" for q in range(n)),
    ]
    body += ["        _k = _n - n_transient", *indent(per_node(advance), 2)]
    body += indent(per_node([f"X[{q}, _node, _b] = {local('_X', q)}" for q in range(n)]), 1)
    arrays = (
        Array("X", "f64", (n, "N", "B")),
        Array("P", "f64", (n_p, "N", "B")),
        Array("C", "f64", (n_c, "N", "B")),
        Array("W", "f64", ("count", n_w, "N", "B")),
        Array("H", "f64", ("B", max(len(rows), 1), "N", "L")),
        Array("out", "f64", ("count", n, "N", "B")),
        Array("sources", "i64", ("E",)),
        Array("weights", "f64", ("E",)),
        Array("delays", "i64", ("E", "B")),
        *([Array("fractions", "f64", ("E", "B"))] if interpolate else []),
        Array("indptr", "i64", ("N",)),
        Array("CP", "f64", (n_cp, "B")),
        Array("SP", "f64", (offset, "B")),
        Array("SW", "f64", (len(kernel.stimuli), "N")),
    )
    sizes = (("N", "X", 1), ("B", "X", 2), ("L", "H", 3))
    return Driver("integrate_network", arrays, (*CHUNK, *SHARE), sizes,
                  "\n".join(indent(body, 1)))  # fmt: skip


def network_block(kernel: KernelSpec) -> Driver:
    """``integrate_network_block``: blocks ``b0 .. b1 - 1`` of :data:`NETWORK_BLOCK` members
    that share the edges' ``delays`` (and ``fractions``), members innermost: ``X``, ``P``,
    ``C``, ``W``, ``CP``, ``SP`` padded to ``M`` members (a multiple of the block), the history
    ``H[block, node, step, row, j]``, so an edge's delayed read of the block's members is one
    vector load. Each member's sum over the edges is a scalar of its own, in
    ``integrate_network``'s order (the same numbers, but for ``_vexp`` where the model calls
    ``exp``); a node's coupling, step and record follow one another (a node's step reads only
    its own coupling; the sums read the history); ``out`` has the ``B`` members only."""
    prog, cp = kernel.program, kernel.coupling
    n, n_p, n_c = len(prog.states), len(prog.parameters), len(prog.coupling_inputs)
    n_w, lanes = len(kernel.noise_states), NETWORK_BLOCK
    rows = cp.history_states if cp is not None else ()
    terms = list(zip(cp.terms, cp.targets, strict=True)) if cp is not None else []
    source = kernel_source(kernel)
    m = "_m0 + _j"

    def out(source_name, arguments, results, prefix):
        return written_out(source, source_name, arguments, results, prefix, vector=True)

    def lanes_of(body: list[str], count=str(lanes)) -> list[str]:
        return [f"for _j in range({count}):", *indent(body, 1)] if body else []

    def lane(name: str, row: int) -> str:  # a (rows, lanes) local array
        return f"{name}[{row * lanes} + _j]" if row else f"{name}[_j]"

    n_cp = len(cp.parameters) if cp is not None else 0
    parameters = [f"CP[{i}, {m}]" for i in range(n_cp)]
    stimuli, offset = [], 0
    for k, stim in enumerate(kernel.stimuli):
        arguments = ["_t", *(f"SP[{offset + i}, {m}]" for i in range(len(stim.parameters)))]
        offset += len(stim.parameters)
        stimuli += out(f"stimulus_{k}", arguments, [f"_v{k}"], f"_u{k}_")
        stimuli.append(f"{lane('_U', k)} = _v{k}")
    gather = ["_src = sources[_e]", "_row = _pos - delays[_e]  # (n - delay) % L",
              "_row = _row + L if _row < 0 else _row", "_w = weights[_e]"]  # fmt: skip
    if kernel.delays == "interpolate":
        gather += [_INTERPOLATED_READ[0], "_f = fractions[_e]"]
    zero, edge, sums, post = [], [], [], []  # each lane's sum in scalars, written out
    nodes = [] if cp is None or "N" in cp.parameters else ["float(N)"]
    for number, (term, _) in enumerate(terms):
        for j in range(lanes):

            def delayed(q: int, j=j) -> str:
                now = f"H[_b, _src, _row, {rows.index(q)}, {j}]"
                if kernel.delays != "interpolate":
                    return now
                return f"(1.0 - _f) * {now} + _f * H[_b, _src, _prev, {rows.index(q)}, {j}]"

            values = [f"X[{q}, _node, _m0 + {j}]" if i == "i" else delayed(q) for q, i in term]
            values += [f"CP[{i}, _m0 + {j}]" for i in range(n_cp)]
            acc = f"_a{number}_{j}"
            edge += out("coupling_pre", values, [f"_pre{number}_{j}"], f"_p{number}_{j}_")
            edge.append(f"{acc} = {acc} + _w * _pre{number}_{j}")
            zero.append(f"{acc} = 0.0")
            sums.append(f"_A[{number * lanes + j}] = {acc}")
        post += out("coupling_post", [lane("_A", number), *parameters, *nodes],
                    [f"_post{number}"], f"_q{number}_")  # fmt: skip
    inputs = [f"{lane('_G', k)} = C[{k}, _node, {m}]" for k in range(n_c)]
    inputs += [f"{lane('_G', t)} = {lane('_G', t)} + _post{i}" for i, (_, t) in enumerate(terms)]
    inputs += [f"{lane('_G', s.target)} = {lane('_G', s.target)} + {lane('_U', k)} * SW[{k}, _node]"
               for k, s in enumerate(kernel.stimuli)]  # fmt: skip
    arguments = [f"X[{q}, _node, {m}]" for q in range(n)]
    arguments += [f"P[{q}, _node, {m}]" for q in range(n_p)]
    arguments += [lane("_G", k) for k in range(n_c)] + ["_t", "dt"]
    arguments += [f"W[_i, {q}, _node, {m}]" for q in range(n_w)]
    step = out("step", arguments, [f"_r{q}" for q in range(n)], "_s")
    step += [f"X[{q}, _node, {m}] = float(_r{q})" for q in range(n)]
    node = [
        *zero,
        *(["for _e in range(indptr[_node], indptr[_node + 1]):", *indent([*gather, *edge], 1)]
          if terms else []),
        *sums,
        *lanes_of([*post, *inputs, *step]),
        "if _k >= 0:",
        *indent(lanes_of([f"out[_k, {q}, _node, {m}] = X[{q}, _node, {m}]" for q in range(n)],
                          "_nj"), 1),
    ]  # fmt: skip
    fill = [f"H[_b, _node, _pos, {r}, _j] = X[{q}, _node, {m}]" for r, q in enumerate(rows)]
    body = [
        *(f"{name} = empty({size * lanes})"
          for name, size in (("_A", len(terms)), ("_G", n_c), ("_U", len(kernel.stimuli))) if size),
        "for _b in range(b0, b1):",
        f"    _m0 = _b * {lanes}",
        f"    _nj = min({lanes}, B - _m0)",
        "    for _i in range(count):",
        "        _n = start + _i",
        "        _t = _n * dt",
        "        _pos = _n % L",
        "        _k = _n - n_transient",
        *indent(["for _node in range(N):", *indent(lanes_of(fill), 1)] if fill else [], 2),
        *indent(lanes_of(stimuli), 2),
        *indent(["for _node in range(N):", *indent(node, 1)], 2),
    ]  # fmt: skip
    arrays = (
        Array("X", "f64", (n, "N", "M")),
        Array("P", "f64", (n_p, "N", "M")),
        Array("C", "f64", (n_c, "N", "M")),
        Array("W", "f64", ("count", n_w, "N", "M")),
        Array("H", "f64", ("K", "N", "L", max(len(rows), 1), lanes)),
        Array("out", "f64", ("count", n, "N", "B")),
        Array("sources", "i64", ("E",)),
        Array("weights", "f64", ("E",)),
        Array("delays", "i64", ("E",)),
        *([Array("fractions", "f64", ("E",))] if kernel.delays == "interpolate" else []),
        Array("indptr", "i64", ("N",)),
        Array("CP", "f64", (n_cp, "M")),
        Array("SP", "f64", (offset, "M")),
        Array("SW", "f64", (len(kernel.stimuli), "N")),
    )
    sizes = (("N", "X", 1), ("M", "X", 2), ("L", "H", 2), ("B", "out", 3))
    return Driver("integrate_network_block", arrays, (*CHUNK, *SHARE), sizes,
                  "\n".join(indent(body, 1)))  # fmt: skip
