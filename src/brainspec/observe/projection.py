"""Lead fields: the gain from each region's activity to each EEG, MEG or SEEG sensor.

A region simulation is seen by sensors through a region lead field ``G`` (sensors x regions):
``sensor(t) = G @ activity(t)``. :func:`region_lead_field` makes it:

- from a **surface lead field** (sensors x vertices, a forward solution for dipoles on the
  cortical surface) and a **region mapping** (the region of each vertex): each region's column
  is the sum of its vertices' columns (as TVB's projection monitors do for region
  simulations). The named lead fields are the ones tvb-data ships, for its 16k-vertex cortex:
  ``tvb-data:eeg_65`` (the 65-electrode cap of :data:`NAMED`), ``tvb-data:eeg_62`` and
  ``tvb-data:meg_276``, with tvb-data's region mappings of 76 or 192 regions (TVB's
  connectivity_76 and connectivity_192, in their node order);
- for **SEEG contacts** (``tvb-data:seeg_588``, ``tvb-data:seeg_39``): the point-dipole gain in a
  homogeneous medium (Sarvas 1987, doi:10.1088/0031-9155/32/1/004, eq. 12),
  ``G_ij = Q_j . (r_i - r_j) / (4 pi sigma |r_i - r_j|^3)``, of each contact position ``r_i``
  and each region's centre ``r_j`` and mean dipole orientation ``Q_j`` (tvb-data's
  connectivity of that many regions; ``sigma`` = 1 S/m, TVB's default): what TVB's iEEG
  monitor computes when it has no projection matrix (tvb-data 3.0 ships none for SEEG);
- from **a file of one's own**: a ``.npy``, ``.csv`` or ``.txt`` matrix of sensors x regions
  (a region lead field already), optionally with a first column of sensor labels in a text file;
  :func:`point_dipole_gain` makes one from positions and orientations.

A region that has no vertex in the mapping (a subcortical one) has no column in a surface lead
field: it is refused with a message naming it (TVB adds the single-sphere analytic gain for
such regions; that is not implemented here yet).

Examples
--------
>>> import numpy as np
>>> surface = np.array([[1.0, 2.0, 3.0], [0.5, 0.5, 0.5]])  # 2 sensors x 3 vertices
>>> regional_gain(surface, np.array([0, 1, 1]), 2).tolist()
[[1.0, 5.0], [0.5, 1.0]]
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from brainspec.errors import SpecError, did_you_mean
from brainspec.observe.context import Streamed
from brainspec.observe.monitors import complete_windows, period_steps, temporal_average

__all__ = [
    "CONTACTS",
    "NAMED",
    "LeadField",
    "SensorProjection",
    "point_dipole_gain",
    "region_lead_field",
    "regional_gain",
]

#: the lead fields tvb-data ships: name -> (sensor file, surface projection file), under its
#: ``sensors`` and ``projectionMatrix`` folders (tvb-data 2.x)
NAMED = {
    "tvb-data:eeg_65": ("eeg_brainstorm_65.txt", "projection_eeg_65_surface_16k.npy"),
    "tvb-data:eeg_62": ("eeg_unitvector_62.txt.bz2", "projection_eeg_62_surface_16k.mat"),
    "tvb-data:meg_276": ("meg_brainstorm_276.txt", "projection_meg_276_surface_16k.npy"),
}

#: the SEEG contact sets tvb-data ships (label x y z per line, mm), under ``sensors``
CONTACTS = {"tvb-data:seeg_588": "seeg_588.txt", "tvb-data:seeg_39": "seeg_39.txt.bz2"}

#: tvb-data's connectivities by number of regions (their centres and orientations)
_CONNECTIVITIES = {76: "connectivity_76.zip", 192: "connectivity_192.zip"}

#: tvb-data's region mappings of its 16k-vertex cortex, by number of regions
_MAPPINGS = {76: "regionMapping_16k_76.txt", 192: "regionMapping_16k_192.txt"}

#: the lead field each modality reads when the observation names none
DEFAULTS = {"eeg": "tvb-data:eeg_65", "meg": "tvb-data:meg_276", "seeg": "tvb-data:seeg_588"}


class LeadField:
    """A region lead field: ``gain`` (sensors x regions) and the sensors' ``labels``.

    A sensor whose row is not finite (tvb-data's 65-electrode cap has one) is ``unusable``: its
    channel is NaN and it is left out of an average reference (TVB zeroes such a row, which
    would show a flat channel).
    """

    def __init__(self, gain: np.ndarray, labels: list[str], source: str):
        self.unusable = ~np.isfinite(gain).all(axis=1)
        self.gain = np.where(self.unusable[:, None], 0.0, gain)
        self.labels = labels
        self.source = source


def regional_gain(surface: np.ndarray, mapping: np.ndarray, n_regions: int) -> np.ndarray:
    """Each region's column: the sum of the columns of its vertices."""
    gain = np.zeros((surface.shape[0], n_regions))
    np.add.at(gain.T, mapping, surface.T)
    return gain


def point_dipole_gain(sensors, centres, orientations, sigma: float = 1.0) -> np.ndarray:
    """The gain ``(sensors, regions)`` of unit dipoles at ``centres`` with ``orientations``
    (both ``regions x 3``) at the ``sensors`` positions (``sensors x 3``), in a homogeneous
    medium of conductivity ``sigma`` (Sarvas 1987, eq. 12).

    Examples
    --------
    >>> point_dipole_gain([[0, 0, 2.0]], [[0, 0, 1.0]], [[0, 0, 1.0]], sigma=1 / (4 * np.pi))
    array([[1.]])
    """
    sensors, centres = np.asarray(sensors, float), np.asarray(centres, float)
    orientations = np.asarray(orientations, float)
    a = sensors[:, None, :] - centres[None, :, :]  # (sensor, region, 3)
    distance = np.linalg.norm(a, axis=-1)
    if np.any(distance == 0):
        raise SpecError("a sensor sits at a region's centre: its point-dipole gain is infinite")
    return np.einsum("rk,srk->sr", orientations, a) / distance**3 / (4.0 * np.pi * sigma)


def _tvb_data() -> Path:
    try:
        import tvb_data
    except ImportError:
        raise SpecError(
            "the named lead fields come with the tvb-data package, which is not installed",
            hint="pip install tvb-data, or give lead_field the path of a sensors x regions file",
        ) from None
    return Path(tvb_data.__file__).parent


def _sensor_rows(path: Path) -> list[list[str]]:
    import bz2

    raw = bz2.open(path, "rt") if path.suffix == ".bz2" else path.open(encoding="utf-8")
    with raw as lines:
        return [line.split() for line in lines if line.strip()]


def _sensor_labels(path: Path) -> list[str]:
    return [row[0] for row in _sensor_rows(path)]


def _contacts(name: str, n_regions: int) -> LeadField:
    """The point-dipole lead field of tvb-data's SEEG contacts for its connectivity."""
    from brainspec.network.loaders import read_tvb_zip

    root = _tvb_data()
    if n_regions not in _CONNECTIVITIES:
        raise SpecError(
            f"lead field '{name}': tvb-data has region orientations for "
            f"{' or '.join(map(str, _CONNECTIVITIES))} regions, not {n_regions}",
            hint="use connectivity_76 or connectivity_192, or point_dipole_gain for your own",
        )
    regions = read_tvb_zip(root / "connectivity" / _CONNECTIVITIES[n_regions])
    rows = _sensor_rows(root / "sensors" / CONTACTS[name])
    positions = np.array([[float(v) for v in row[1:4]] for row in rows])
    gain = point_dipole_gain(positions, regions["centres"], regions["orientations"])
    return LeadField(gain, [row[0] for row in rows], name)


def _surface(path: Path) -> np.ndarray:
    if path.suffix == ".mat":
        from scipy.io import loadmat

        data = loadmat(path)
        return np.asarray(next(v for k, v in data.items() if not k.startswith("__")), float)
    return np.load(path)


def _named(name: str, n_regions: int) -> LeadField:
    root = _tvb_data()
    sensors, projection = NAMED[name]
    if n_regions not in _MAPPINGS:
        raise SpecError(
            f"lead field '{name}': tvb-data maps its cortex to {' or '.join(map(str, _MAPPINGS))} "
            f"regions, not {n_regions}",
            hint="use connectivity_76 or connectivity_192, or give a lead field of your own",
        )
    mapping = np.loadtxt(root / "regionMapping" / _MAPPINGS[n_regions], dtype=np.int64)
    surface = _surface(root / "projectionMatrix" / projection)
    missing = sorted(set(range(n_regions)) - set(np.unique(mapping).tolist()))
    if missing:
        raise SpecError(
            f"lead field '{name}': regions {missing} have no vertex on the cortical surface",
            hint="a lead field of your own that covers them (the point-dipole gain of "
            "subcortical regions needs their orientations)",
        )
    gain = regional_gain(surface, mapping, n_regions)
    return LeadField(gain, _sensor_labels(root / "sensors" / sensors), name)


def _own(text: str, n_regions: int) -> LeadField:
    path = Path(text)
    if not path.exists():
        raise SpecError(
            f"lead field '{text}': no such file{did_you_mean(text, [*NAMED, *CONTACTS])}",
            hint=f"name one of {', '.join([*NAMED, *CONTACTS])}, or give a .npy/.csv/.txt "
            "sensors x regions file",
        )
    labels = None
    if path.suffix == ".npy":
        gain = np.load(path)
    else:
        rows = [line.replace(",", " ").split() for line in path.read_text().splitlines()]
        rows = [r for r in rows if r and not r[0].startswith("#")]
        try:
            gain = np.array([[float(v) for v in r] for r in rows])
        except ValueError:  # a first column of labels
            labels = [r[0] for r in rows]
            gain = np.array([[float(v) for v in r[1:]] for r in rows])
    gain = np.atleast_2d(np.asarray(gain, dtype=float))
    if gain.shape[1] != n_regions:
        raise SpecError(
            f"lead field '{text}' has {gain.shape[1]} columns but the network {n_regions} regions",
            hint="one row per sensor, one column per region, in the network's node order",
        )
    labels = labels or [f"sensor_{i}" for i in range(gain.shape[0])]
    return LeadField(gain, labels, str(path))


def region_lead_field(lead_field: str, n_regions: int) -> LeadField:
    """The :class:`LeadField` of ``lead_field`` (a name of :data:`NAMED` or a file path) for a
    network of ``n_regions`` regions."""
    if lead_field in NAMED:
        return _named(lead_field, n_regions)
    if lead_field in CONTACTS:
        return _contacts(lead_field, n_regions)
    return _own(lead_field, n_regions)


class SensorProjection(Streamed):
    """An EEG, MEG or SEEG observation (kinds ``eeg``, ``meg``, ``seeg``): the drive of each
    region (``expression``, default the first variable of interest, summed over modes) seen
    through a region lead field (``lead_field``, default :data:`DEFAULTS`), averaged over each
    ``period`` (stamped at the window's centre, as TVB's projection monitors do), dims
    ``(time, sensor)``. ``parameters``: ``reference`` (1: subtract the average over sensors,
    an average reference), ``noise`` (the standard deviation of white observation noise, in
    the sensors' unit) and ``seed`` (its seed)."""

    def __init__(self, name: str):
        self.name = name

    def stream(self, context, name, observation):
        return _Projected(self.name, context, name, observation)


class _Projected:
    """A projection, piece by piece: windows of ``period`` may straddle two pieces."""

    def __init__(self, kind: str, context, name, observation):
        from brainspec.observe.derived import named, parameters

        self.kind, self.context, self.name = kind, context, name
        where = f"observation '{name}'"
        source = observation.lead_field or DEFAULTS[kind]
        with named(where):
            self.lead = region_lead_field(source, len(context.labels))
        self.text, self.drive = context.drive(observation, where)
        known = {"reference": 0.0, "noise": 0.0, "seed": 0.0}
        self.options = parameters(name, observation, known, f"an {kind.upper()} observation")
        self.period = float(observation.period)
        with named(where):
            self.steps = period_steps(self.period, context.dt)
        self.sums, self.times = [], []
        self.waiting = None  # (times, projected rows) after the last whole window

    def feed(self, context) -> None:
        if not len(context.times):
            return
        z = self.drive(context.trace)  # (time, node, batch)
        rows = np.einsum("sn,tnb->tsb", self.lead.gain, z)
        times, rows, self.waiting = complete_windows(
            context.times, rows, context.dt, self.steps, self.waiting
        )
        stamps, means = temporal_average(rows, times, self.period, context.dt)
        self.times.append(stamps)
        self.sums.append(means)

    def result(self):
        import xarray as xr

        values = np.concatenate(self.sums) if self.sums else np.empty((0, 0, 1))
        times = np.concatenate(self.times) if self.times else np.empty(0)
        if self.options["noise"]:
            rng = np.random.default_rng(int(self.options["seed"]))
            values = values + rng.normal(0.0, self.options["noise"], values.shape)
        usable = ~self.lead.unusable
        if self.options["reference"]:
            values = values - values[:, usable].mean(axis=1, keepdims=True)
        values[:, ~usable] = np.nan
        dims = ["time", "sensor", "batch"]
        if values.shape[-1] == 1 and not self.context.keep_batch:
            values, dims = values[..., 0], dims[:2]
        coords = {
            "time": xr.IndexVariable("time", times, attrs={"units": self.context.scale}),
            "sensor": self.lead.labels,
        }
        attrs = {"kind": self.kind, "period": self.period, "lead_field": self.lead.source,
                 "expression": self.text, "reference": "average" if self.options["reference"]
                 else "none", "unusable_sensors": [self.lead.labels[i] for i in
                                                   np.flatnonzero(~usable)]}  # fmt: skip
        return xr.DataArray(values, dims=dims, coords=coords, attrs=attrs, name=self.name)
