"""Empirical data to compare models with: structural and resting-state functional connectivity.

:func:`load` returns an :class:`EmpiricalData`: the structural network (weights and tract
lengths, a :class:`~brainspec.schema.Network`), the BOLD signals (``time, node``; a group's
``subject, time, node``) and the functional connectivity, for one subject or for the group
(``subject=None``: the mean of the subjects' weights, each divided by its largest, the mean of
their tract lengths, and the inverse Fisher z of the mean z of their FCs). :func:`list` names the
datasets installed here; :data:`DATASETS` describes each with its licence, terms and citation.
:func:`from_files` reads a user's own SC, lengths and BOLD (``.mat``, ``.npy``, CSV) the same way.

Examples
--------
>>> import numpy as np, tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> rng = np.random.default_rng(0)
>>> np.save(folder / "sc.npy", rng.random((4, 4)))
>>> np.save(folder / "bold.npy", rng.standard_normal((50, 4)))
>>> data = from_files(weights=folder / "sc.npy", bold=folder / "bold.npy", tr=2.0)
>>> data.network.number_of_nodes, data.bold.dims, data.fc.dims
(4, ('time', 'node'), ('node', 'node_'))
>>> data.bold.attrs["TR"], float(data.fc[0, 0])
(2.0, 1.0)
"""

from __future__ import annotations

import builtins
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from brainspec.datasets.catalogue import DATASETS, Dataset, package_folder
from brainspec.datasets.matrices import read_array
from brainspec.errors import SpecError, did_you_mean
from brainspec.network.connectome import from_matrices
from brainspec.observe.fc import functional_connectivity

if TYPE_CHECKING:
    from brainspec.schema.network import Network

__all__ = ["DATASETS", "EmpiricalData", "from_files", "group_fc", "list", "load"]


@dataclass
class EmpiricalData:
    """A subject's (or a group's) structural network, BOLD signals and functional connectivity.

    ``bold`` is ``(time, node)`` for a subject and ``(subject, time, node)`` for a group, times
    in seconds (``attrs["TR"]``); ``fc`` is ``(node, node_)``, the group's the inverse Fisher z
    of the mean z; ``fcs`` holds each subject's FC ``(subject, node, node_)``.
    """

    name: str
    subject: str | None
    network: Network
    bold: xr.DataArray | None
    fc: xr.DataArray | None
    fcs: xr.DataArray | None = None
    licence: str = ""
    terms: str = ""
    citation: str = ""


def list() -> builtins.list[str]:  # brainspec.datasets.list(), as the package reads
    """The names of the datasets installed here (their packages present).

    >>> set(list()) <= set(DATASETS)
    True
    """
    return [name for name, ds in DATASETS.items() if package_folder(ds.package) is not None]


def _dataset(name: str) -> Dataset:
    if name not in DATASETS:
        raise SpecError(
            f"unknown dataset '{name}'{did_you_mean(name, builtins.list(DATASETS))}",
            hint=f"brainspec.datasets.DATASETS describes the known ones ({', '.join(DATASETS)})",
        )
    return DATASETS[name]


def subjects(name: str) -> builtins.list[str]:
    """The subjects of an installed dataset, in order."""
    folder = _dataset(name).subjects_folder()
    return sorted(p.name for p in folder.iterdir() if p.is_dir())


def load(
    name: str,
    subject: str | int | builtins.list | None = None,
    *,
    regions: str = "cortical",
    tr: float | None = None,
) -> EmpiricalData:
    """A dataset's subject (by name or index) or group (``subject=None``: every subject; a
    list of names or indices: those subjects, e.g. the training half of a held-out fit).

    ``regions="cortical"`` keeps the 80 cortical AAL2 regions (``"all"``: the 94); ``tr`` gives
    or corrects the repetition time in seconds. Regions are labelled by their AAL2 index
    (``AAL2_1`` ...).

    >>> load("no_such_set")
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: unknown dataset 'no_such_set'
      hint: brainspec.datasets.DATASETS describes the known ones (hcp, gw)
    """
    ds = _dataset(name)
    if regions not in ("cortical", "all"):
        raise SpecError(f"regions must be 'cortical' or 'all', not {regions!r}")
    names = subjects(name)
    group = subject if isinstance(subject, builtins.list | tuple) else None
    if group is not None:
        chosen = builtins.list(dict.fromkeys(_subject(name, names, s) for s in group))
        if not chosen:
            raise SpecError(f"dataset '{name}': the list of subjects is empty")
        subject = None
    elif subject is not None:
        chosen = [_subject(name, names, subject)]
    else:
        chosen = names
    keep = [i for i in range(ds.n_regions) if regions == "all" or i + 1 not in ds.subcortical]
    labels = [f"AAL2_{i + 1}" for i in keep]
    folder = ds.subjects_folder()
    weights, lengths, bolds = [], [], []
    for s in chosen:
        arrays = {
            kind: read_array(folder / s / path, f"{name} {s} {kind}", key)
            for kind, (path, key) in ds.files.items()
        }
        weights.append(arrays["weights"][np.ix_(keep, keep)])
        lengths.append(arrays["lengths"][np.ix_(keep, keep)])
        bolds.append(arrays["bold"][keep].T)  # stored (node, time)
    weights = [w / w.max() for w in weights]  # each subject's strongest tract is 1
    source = f"{name} ({ds.description}); licence: {ds.licence}; cite: {ds.citation}"
    network = from_matrices(
        np.mean(weights, axis=0), np.mean(lengths, axis=0), labels, source=source,
        zero_diagonal=True,
    )  # fmt: skip
    repetition = float(ds.tr if tr is None else tr)
    bold = [_bold(b, labels, repetition) for b in bolds]
    fcs = xr.concat([_fc(b) for b in bold], dim=xr.DataArray(chosen, dims="subject"))
    if subject is not None:
        return EmpiricalData(
            name, chosen[0], network, bold[0], fcs[0].drop_vars("subject"), fcs,
            ds.licence, ds.terms, ds.citation,
        )  # fmt: skip
    group_bold = None
    if len({b.sizes["time"] for b in bold}) == 1:
        group_bold = xr.concat(bold, dim=xr.DataArray(chosen, dims="subject"))
    return EmpiricalData(
        name, None, network, group_bold, group_fc(fcs), fcs, ds.licence, ds.terms, ds.citation
    )


def _subject(name: str, names: builtins.list[str], subject: str | int) -> str:
    if isinstance(subject, int) and not isinstance(subject, bool):
        if not -len(names) <= subject < len(names):
            raise SpecError(f"dataset '{name}' has {len(names)} subjects, not {subject + 1}")
        return names[subject]
    if str(subject) not in names:
        raise SpecError(
            f"dataset '{name}' has no subject '{subject}'{did_you_mean(str(subject), names)}",
            hint=f"its subjects: {', '.join(names)}",
        )
    return str(subject)


def _bold(series: np.ndarray, labels, tr: float) -> xr.DataArray:
    """A ``(time, node)`` BOLD DataArray, times in seconds from 0 (NaN without a TR)."""
    times = (
        np.arange(series.shape[0]) * tr if math.isfinite(tr) else np.full(series.shape[0], np.nan)
    )
    return xr.DataArray(
        series,
        dims=("time", "node"),
        coords={"time": ("time", times, {"units": "s"}), "node": labels},
        attrs={"TR": tr, "units": "BOLD signal (as distributed)"},
    )


def _fc(bold: xr.DataArray) -> xr.DataArray:
    """The Pearson FC ``(node, node_)`` of a ``(time, node)`` BOLD (its samples by index: a
    set without a repetition time has NaN times)."""
    fc = functional_connectivity(bold.values, labels=bold.coords["node"].values)
    return fc.assign_attrs(kind="fc")


def group_fc(fcs: xr.DataArray) -> xr.DataArray:
    """The group FC of ``(subject, node, node_)`` FCs: the inverse Fisher z of the mean of the
    subjects' z (``tanh(mean(arctanh(r)))``), 1 on the diagonal.

    >>> fcs = xr.DataArray([[[1.0, 0.5], [0.5, 1.0]], [[1.0, 0.9], [0.9, 1.0]]],
    ...                    dims=("subject", "node", "node_"))
    >>> round(float(group_fc(fcs)[0, 1]), 4)  # not the mean of 0.5 and 0.9 (0.7)
    0.7661
    """
    values = np.clip(fcs.values, -1.0, 1.0)
    n = values.shape[-1]
    off = ~np.eye(n, dtype=bool)
    with np.errstate(divide="ignore"):
        z = np.where(off, np.arctanh(np.where(off, values, 0.0)), 0.0)
    group = np.tanh(z.mean(axis=0))
    group[~off] = 1.0
    out = fcs.isel(subject=0, drop=True).copy(data=group)
    out.attrs.update(
        kind="fc", group="inverse Fisher z of the mean z", subjects=fcs.sizes["subject"]
    )
    return out


def from_files(
    weights: str | Path,
    lengths: str | Path | None = None,
    bold: str | Path | None = None,
    *,
    tr: float | None = None,
    labels=None,
    bold_layout: str = "time,node",
    name: str = "own data",
) -> EmpiricalData:
    """A user's own structural weights (``weights[i][j]``: edge j -> i), tract lengths (mm)
    and BOLD (``(time, node)``, or ``bold_layout="node,time"``), from ``.mat``, ``.npy`` or
    text files; ``tr`` in seconds."""
    w = read_array(weights, "weights")
    length = read_array(lengths, "tract lengths") if lengths is not None else None
    network = from_matrices(w, length, labels, source=f"{name}: {weights}")
    labels = network.labels
    series, fc = None, None
    if bold is not None:
        values = read_array(bold, "BOLD")
        if bold_layout not in ("time,node", "node,time"):
            raise SpecError(f"bold_layout must be 'time,node' or 'node,time', not {bold_layout!r}")
        if bold_layout == "node,time":
            values = values.T
        if values.ndim != 2 or values.shape[1] != len(labels):
            raise SpecError(
                f"the BOLD file '{bold}' is {values.shape} but the network has {len(labels)} nodes",
                hint="give it as (time, node), or bold_layout='node,time'",
            )
        series = _bold(values, labels, float(tr) if tr is not None else math.nan)
        fc = _fc(series)
    return EmpiricalData(name, None, network, series, fc)
