"""Connectomes and couplings: build, load, generate and look up networks.

Everything returns plain :mod:`brainspec.schema` objects (:class:`~brainspec.schema.Network`,
:class:`~brainspec.schema.Coupling`), so a network serialises with its experiment.

- from arrays: :func:`from_matrices`;
- from files: :func:`from_tvb_zip` (:func:`read_tvb_zip`), :func:`from_csv`,
  :func:`from_npz`, :func:`from_bids`;
- generated, with node positions and lengths: :func:`ring`, :func:`lattice`,
  :func:`small_world`, :func:`random`, :func:`complete`;
- by name: :func:`list_db`, :func:`from_db`, :data:`DATASETS` (TVB's connectivities through
  the optional ``tvb-data`` package, and a generated demo);
- coupling functions (TVB's, and one's own): :func:`list_couplings`, :func:`coupling_from_db`,
  :func:`register_coupling`;
- for engines: :func:`delays_in_steps`, :func:`edges`, :func:`distances`.

Examples
--------
>>> from brainspec.network import coupling_from_db, delays_in_steps, ring
>>> net = ring(8, k=1, spacing=3.0)
>>> int(delays_in_steps(net, dt=0.5)[0, 1])
2
>>> coupling_from_db("Difference").pre_expression
'x_j - x_i'
"""

from brainspec.network.bids import from_bids
from brainspec.network.connectome import Edges, delays_in_steps, distances, edges, from_matrices
from brainspec.network.couplings import (
    COUPLINGS,
    coupling_from_db,
    list_couplings,
    register_coupling,
)
from brainspec.network.datasets import DATASETS, Dataset, from_db, list_db
from brainspec.network.generators import (
    circle_positions,
    complete,
    lattice,
    random,
    ring,
    small_world,
)
from brainspec.network.loaders import from_csv, from_tvb_zip, read_tvb_zip
from brainspec.network.npz import from_npz

__all__ = [
    "COUPLINGS",
    "DATASETS",
    "Dataset",
    "Edges",
    "circle_positions",
    "complete",
    "coupling_from_db",
    "delays_in_steps",
    "distances",
    "edges",
    "from_bids",
    "from_csv",
    "from_db",
    "from_matrices",
    "from_npz",
    "from_tvb_zip",
    "lattice",
    "list_couplings",
    "list_db",
    "random",
    "read_tvb_zip",
    "register_coupling",
    "ring",
    "small_world",
]
