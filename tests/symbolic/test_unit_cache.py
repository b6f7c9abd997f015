"""pint's parsed definitions cached in brainspec's cache folder: the same units, and a damaged
cache falls back to the registry built without it."""

from __future__ import annotations

import json
import os
import subprocess
import sys

CHECK = r"""
import json, sys
from brainspec.symbolic import units
from brainspec.models import list_models, load_model
reg = units.registry()
texts = sorted({p.unit for name in list_models() for p in load_model(name).parameters.values()
                if p.unit} | {"mV", "ms", "Hz", "nA", "mm_per_ms", "1/kHz", "uS/cm**2"})
out = {t: [str(units.parse_unit(t).dimensionality), units.unit_latex(t)] for t in texts}
out["_factor"] = reg.Quantity(3, "m/s").to("mm/ms").magnitude
from brainspec.cache import cache_dir
print(json.dumps({"cached": bool(list(cache_dir("pint").glob("*"))), "units": out}))
"""


def _run(env):
    done = subprocess.run([sys.executable, "-c", CHECK], env=env, capture_output=True, text=True,
                          check=True)  # fmt: skip
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_cached_registry_gives_the_same_units(tmp_path):
    env = {**os.environ, "BRAINSPEC_CACHE_DIR": str(tmp_path)}
    first = _run(env)  # builds the registry and writes the cache
    assert first["cached"] and list((tmp_path / "pint").glob("*.pickle"))
    second = _run(env)  # reads it back
    assert second["units"] == first["units"]
    for pickle in (tmp_path / "pint").glob("*.pickle"):  # damaged: half written
        pickle.write_bytes(pickle.read_bytes()[:50])
    damaged = _run(env)
    assert damaged["units"] == first["units"]
