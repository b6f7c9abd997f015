"""The fast paths for numbers in :mod:`brainspec.io.yaml` give what PyYAML itself gives.

Plain decimal numbers are tagged, read and written without PyYAML's per-scalar code; every test
here holds them against PyYAML's own resolver, constructors, representers and emitter (the pure
Python ones where they exist), so the fast paths cannot change a tag, a value or a character.
"""

from __future__ import annotations

import gc
import random

import numpy as np
import pytest
import yaml
from yaml.resolver import BaseResolver

from brainspec import Dynamics, SimulationExperiment, SpecError
from brainspec.io.yaml import _EXPONENT_FLOAT, _LINE_STEP, Dumper, _line_of, _Loader, load_yaml
from brainspec.network import from_matrices
from brainspec.render.yaml import dump_yaml

TRICKY = [
    "012",
    "0o17",
    "0x1F",
    "0b101",
    "1_000",
    "1_0.5",
    "1:30",
    "1:30.5",
    "-1:30",
    ".inf",
    "-.Inf",
    "+.INF",
    ".nan",
    ".NaN",
    "1e5",
    "1E5",
    "1e+5",
    "1.e5",
    "1.5e5",
    "-1.5E-05",
    "+1.5",
    "1.",
    "-1.",
    ".5",
    "-.5",
    "00.5",
    "00",
    "0",
    "-0",
    "+0",
    "-0.0",
    "0e0",
    "00e5",
    "1e",
    "e5",
    "1e+",
    "1.5e",
    "1.5.5",
    "--1",
    "+-1",
    "1-2",
    "yes",
    "No",
    "ON",
    "off",
    "true",
    "False",
    "~",
    "null",
    "NULL",
    "",
    " ",
    "1 ",
    " 1",
    "1\n",
    "2024-02-03",
    "2024-02-03 10:00:00",
    "1e400",
    "-1e400",
    "5e-324",
    "1" * 18,
    "1" * 19,
    "-" + "9" * 18,
    "9" * 30 + ".5",
    "1e99999",
    "<<",
    "=",
    "0.1.2",
    "١٢",
]


def _float_texts(rng: random.Random, n: int) -> list[str]:
    """Texts of floats as Python, numpy and people write them, in every range of magnitude."""
    out = []
    for _ in range(n):
        x = rng.choice([-1, 1]) * rng.random() * 10.0 ** rng.randint(-330, 308)
        out += [
            repr(x),
            f"{x:e}",
            f"{x:E}",
            f"{x:.3g}",
            f"{x:+.17g}",
            repr(float(np.float32(x % 1e38))),
        ]
    return out + [repr(x) for x in (1e308, 1.7976931348623157e308, 5e-324, 1e-310, -0.0, 1e22)]


def _strings() -> list[str]:
    rng = random.Random(20240203)
    ints = [str(rng.randint(-(10**k), 10**k)) for k in range(1, 40) for _ in range(20)]
    fuzz = [
        "".join(rng.choices("0123456789+-._eE:xob ", k=rng.randint(0, 7))) for _ in range(20000)
    ]
    return TRICKY + _float_texts(rng, 500) + ints + fuzz


@pytest.mark.parametrize("make", [lambda: _Loader(""), lambda: Dumper(None)], ids=["load", "dump"])
def test_the_fast_resolver_gives_pyyaml_s_tag_for_every_string(make):
    resolver, checked = make(), 0
    for text in _strings():
        for implicit in [(True, False), (False, True), (True, True)]:
            ours = resolver.resolve(yaml.ScalarNode, text, implicit)
            assert ours == BaseResolver.resolve(resolver, yaml.ScalarNode, text, implicit), text
            checked += ours in ("tag:yaml.org,2002:float", "tag:yaml.org,2002:int")
    assert checked > 10_000  # many numbers among them
    for kind in (yaml.SequenceNode, yaml.MappingNode):
        assert resolver.resolve(kind, None, True) == BaseResolver.resolve(
            resolver, kind, None, True
        )


class _SlowDumper(Dumper):
    """The Dumper without its fast paths: PyYAML's resolver and per-item representers."""

    resolve = BaseResolver.resolve

    def _numbers(self, data):
        return self.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)


class _PyYAMLLoader(yaml.SafeLoader):
    """PyYAML's pure Python safe loader with the module's exponent-float rule."""


_PyYAMLLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789")
)


def _numbers_data() -> dict:
    rng = np.random.default_rng(7)
    mantissas, exponents = rng.random(400), rng.integers(-323, 308, 400)
    floats = [
        float(f"{m}e{e}") * s
        for m, e, s in zip(mantissas, exponents, rng.choice([-1, 1], 400).tolist(), strict=True)
    ]
    special = [0.0, -0.0, 1e-310, 5e-324, 1e22, 1e16, 1e17, 1e308, 123456789.0, 0.1, 1.5e-7]
    special += [float("inf"), -float("inf"), float("nan"), 2.0**53, -(2.0**-1074)]
    ints = [int(x) for x in rng.integers(-(2**62), 2**62, 300)] + [0, -1, 10**30, -(10**40)]
    return {
        "floats": floats,
        "special": special,
        "ints": ints,
        "mixed": [1, 2.5, -3, float("inf"), 0, -0.0, 10**25],
        "rows": [[1.0, 0.5], [3, 4], [], [1e-310]],
        "bools": [True, 1, 2.0],
        "words": [1, "a", 2.0, None],
        "empty": [],
        "one": [-0.0],
    }


@pytest.mark.parametrize("options", [{}, {"width": 10_000}, {"default_style": '"'}])
def test_the_written_text_is_pyyaml_s(options):
    data = _numbers_data()
    text = yaml.dump(data, Dumper=Dumper, sort_keys=False, **options)
    assert text == yaml.dump(data, Dumper=_SlowDumper, sort_keys=False, **options)
    if "default_style" in options:
        return  # PyYAML's dumper writes quoted numbers in block lists
    numbers = {k: v for k, v in data.items() if k not in ("bools", "words")}
    pure = yaml.dump(
        numbers, Dumper=yaml.SafeDumper, default_flow_style=None, sort_keys=False, **options
    )
    assert yaml.dump(numbers, Dumper=Dumper, sort_keys=False, **options) == pure
    if not options:
        assert "special: [0.0, -0.0, 1.0e-310, 5.0e-324, 1.0e+22, 1.0e+16, 1.0e+17," in text


def test_a_list_written_twice_is_anchored_as_before():
    shared = [1.5, 2]
    data = {"a": shared, "b": shared}
    text = yaml.dump(data, Dumper=Dumper)
    assert text == yaml.dump(data, Dumper=_SlowDumper) and "*id001" in text


def test_numpy_scalars_are_refused_as_before():
    for dumper in (Dumper, _SlowDumper):
        with pytest.raises(yaml.representer.RepresenterError):
            yaml.dump([np.float64(1.0), 2.0], Dumper=dumper)


def _typed(x):
    """``x`` with every number written as its type and repr (so -0.0, nan and 1 vs 1.0 count)."""
    if isinstance(x, dict):
        return {k: _typed(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_typed(v) for v in x]
    return (type(x).__name__, repr(x))


HAND_WRITTEN = (
    "tricky: [012, 0o17, 0x1F, 1_000, 1:30, .inf, -.Inf, .nan, 1e5, +1.5, 1., 1.e5, .5, 00.5,"
    " -0, +0, -0.0, 1E+3, 1e400, -1e400, 5e-324, 1234567890123456789012345, yes, No, ~, 1e, e5]\n"
    "octal: [1, 2, 012]\n"
    "underscore: [1.5, 2.5, 1_0.5]\n"
    "tagged_floats: [!!float 5, !!float -0, 6.0, !!float '2.5']\n"
    "tagged_ints: [!!int 5, 6, !!int '7']\n"
    "quoted: [1, '2', \"3.5\"]\n"
    "long_int: [1, 123456789012345678901234567890]\n"
    "block:\n  - 1\n  - 2.5\n  -   -0.0\n"
    "block_octal:\n  - 1\n  - 012\n"
    "nested: [[1, 2.5], [3, [4.5]], 5]\n"
    "wrapped: [1.5,\n  2, 3,\n\n  4.25e-3]\n"
)


def test_the_read_data_are_pyyaml_s():
    texts = [HAND_WRITTEN] + [
        yaml.dump(_numbers_data(), Dumper=Dumper, sort_keys=False, width=w) for w in (80, 10_000)
    ]
    for text in texts:
        data, _ = load_yaml(text)
        assert _typed(data) == _typed(yaml.load(text, Loader=_PyYAMLLoader))


def test_a_number_that_cannot_be_read_names_its_line():
    with pytest.raises(SpecError, match=r"<text>:3: a\[2\]: cannot read '1.5' as an integer"):
        load_yaml("a: [1,\n  2,\n  !!int 1.5]")


@pytest.mark.parametrize(
    ("doc", "line"),
    [
        ("a: [&x 1, *x]", 1),
        ("b: 0\na: &x 1\nc: [2,\n  *x]", 2),
        ("b: 0\nc: [&x 1]\nd: *x", 2),
        ("c: [2.5, 3,\n  &x 1.5]\nd: [*x]", 2),
        ("b: 0\na: [&x [1], *x]", 2),
    ],
)
def test_aliases_of_numbers_are_refused(doc, line):
    """... at the line of the node the alias stands for, as any alias is."""
    with pytest.raises(SpecError, match=rf"<text>:{line}: aliases \(\*name\) are not allowed"):
        load_yaml(doc)


def _item_lines(node, path=()):
    """``{path: line}`` of every item of every sequence, from PyYAML's pure Python composer."""
    out = {}
    children = enumerate(node.value) if isinstance(node, yaml.SequenceNode) else []
    if isinstance(node, yaml.MappingNode):
        children = [(k.value, v) for k, v in node.value]
    for key, child in children:
        if isinstance(node, yaml.SequenceNode):
            out[(*path, key)] = child.start_mark.line + 1
        out.update(_item_lines(child, (*path, key)))
    return out


@pytest.mark.parametrize("width", [80, 10_000])
def test_every_item_of_a_list_of_numbers_has_its_line(width):
    rng = np.random.default_rng(3)
    data = {"w": rng.random(3000).tolist(), "s": rng.integers(0, 5000, 3000).tolist()}
    data["m"] = [rng.random(40).tolist() for _ in range(3)] + [[1, [2]], 3]
    text = HAND_WRITTEN + yaml.dump(data, Dumper=Dumper, sort_keys=False, width=width)
    _, lines = load_yaml(text)
    expected = _item_lines(yaml.compose(text, Loader=yaml.SafeLoader))
    assert {path: _line_of(path, lines) for path in expected} == expected
    assert sum(len(p) == 2 and p[0] in "ws" for p in lines) < 6000 / _LINE_STEP + 2 * 600
    assert len(set(expected.values())) > 30  # the lists do run over many lines


def test_a_bad_edge_of_a_long_list_names_its_line():
    w = np.zeros((60, 60))
    w[np.arange(60).repeat(50), np.tile(np.arange(50), 60)] = np.linspace(0.1, 1.0, 3000)
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("Generic2dOscillator"), network=from_matrices(w, sparse=True)
    )
    data, k = exp.to_data(), 2990
    data["network"]["edges"]["sources"][k] = 2.5
    text = dump_yaml(data)
    line = _item_lines(yaml.compose(text, Loader=yaml.SafeLoader))[
        ("network", "edges", "sources", k)
    ]
    written = text.splitlines()[line - 1]  # a line of the list after its first
    assert not written.lstrip().startswith("sources:") and written.count(",") > 100
    with pytest.raises(SpecError, match=rf"sources\[{k}\]: .*\n  at <text>:{line}\b"):
        SimulationExperiment.from_yaml(text)


def test_an_edge_list_experiment_round_trips_exactly():
    rng = np.random.default_rng(11)
    n = 200
    pairs = np.unique(rng.integers(0, n, (4000, 2)), axis=0)
    weights = rng.random(len(pairs)) * 10.0 ** rng.integers(-300, 300, len(pairs))
    w = np.zeros((n, n))
    w[pairs[:, 0], pairs[:, 1]] = weights
    lengths = np.where(w > 0, rng.uniform(1.0, 60.0, (n, n)), 0.0)
    exp = SimulationExperiment(
        dynamics=Dynamics.from_db("Generic2dOscillator"),
        network=from_matrices(w, lengths, sparse=True),
    )
    text = exp.render("yaml")
    back = SimulationExperiment.from_yaml(text)
    for ours, theirs in zip(back.network.edges.arrays(), exp.network.edges.arrays(), strict=True):
        assert ours.dtype == theirs.dtype and np.array_equal(ours, theirs)
    assert back.render("yaml") == text


@pytest.mark.parametrize("enabled", [True, False])
def test_the_garbage_collector_is_left_as_it_was(enabled):
    was = gc.isenabled()
    try:
        gc.enable() if enabled else gc.disable()
        yaml.dump({"a": [1.5]}, Dumper=Dumper)
        load_yaml("a: [1, 2.5]")
        with pytest.raises(SpecError):
            load_yaml("a: [1, *x]")
        assert gc.isenabled() is enabled
    finally:
        gc.enable() if was else gc.disable()
