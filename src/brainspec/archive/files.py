"""A whole :class:`~brainspec.results.ExperimentResult` in a file, and back.

:func:`save` writes the result's parts, each in its group of a NetCDF file (or of a Zarr store,
for a ``.zarr`` path), the root holding the integration and the experiment's YAML with the noise
seed its run drew; :func:`load` reads them back, refusing a missing, damaged or edited file with
a :class:`~brainspec.errors.SpecError`. The values go through :mod:`brainspec.archive.codec`;
the groups are listed in :mod:`brainspec.archive`.
"""

from __future__ import annotations

import json
from dataclasses import fields
from pathlib import Path

import numpy as np
import xarray as xr

from brainspec._version import __version__
from brainspec.archive.codec import _decode_array, _encode_array, decode, encode
from brainspec.budget import check_memory
from brainspec.errors import SpecError
from brainspec.results import (
    EXPERIMENT_HASH,
    ExperimentResult,
    ExplorationResult,
    IntegrationResult,
    OptimizationResult,
    spec_hash,
)

__all__ = ["load", "save"]


# -- the groups of a result ---------------------------------------------------------------------
def _key(name: str) -> str:
    """A group name for ``name`` (no ``/`` in it)."""
    return str(name).replace("%", "%25").replace("/", "%2F")


def _collection(groups: dict, where: str, items: dict, write) -> None:
    """The groups of ``items`` under ``where`` (none when empty), in order."""
    if not items:
        return
    groups[where] = xr.Dataset(attrs={"names": json.dumps([str(k) for k in items])})
    for name, item in items.items():
        write(f"{where}/{_key(name)}", name, item)


def _groups(result: ExperimentResult) -> dict[str, xr.Dataset]:
    """Every group of the file but the root: ``path -> Dataset``."""
    groups: dict[str, xr.Dataset] = {}

    def observation(where, name, obs):
        groups[where] = _encode_array(obs.data, "data", kind=obs.kind)

    def member_observation(where, name, array):
        groups[where] = _encode_array(array, "data")

    def exploration(where, name, sweep):
        attrs = {"name": sweep.name, "failures": sweep.failures}
        attrs["observation_failures"] = sweep.observation_failures
        groups[where] = encode(xr.Dataset(attrs=attrs))
        groups[f"{where}/data"] = _encode_array(sweep.data, "data")
        _collection(groups, f"{where}/observations", sweep.observations, member_observation)

    def continuation(where, name, res):
        points = [{f.name: getattr(sp, f.name) for f in fields(sp)} for sp in res.special_points]
        attrs = {"name": res.name, "parameters": list(res.parameters), "special_points": points}
        attrs |= {"branches": len(res.branches), "curves": len(res.curves)}
        groups[where] = encode(xr.Dataset(attrs=attrs))
        for part in ("branches", "curves"):
            for k, ds in enumerate(getattr(res, part)):
                groups[f"{where}/{part}/{k}"] = encode(ds.drop_encoding())

    def optimization(where, name, fit):
        attrs = {"name": fit.name, "best": fit.best, "loss": float(fit.loss)}
        if fit.best_experiment is not None:
            attrs["best_experiment"] = fit.best_experiment.render("yaml")
        groups[where] = encode(fit.history.drop_encoding().assign_attrs(attrs))
        targets = {k: xr.DataArray(np.asarray(v)) for k, v in fit.targets.items()}
        _collection(groups, f"{where}/targets", targets, member_observation)

    _collection(groups, "/observations", result.observations, observation)
    _collection(groups, "/explorations", result.explorations, exploration)
    _collection(groups, "/continuations", result.continuations, continuation)
    _collection(groups, "/optimizations", result.optimizations, optimization)
    return groups


def _as_run(experiment, integration: IntegrationResult):
    """The experiment with the seed its run drew when it set none: the noise seed, or without
    noise the seed of its random initial conditions (``integration.seed``)."""
    integ, seed = experiment.integration, int(integration.data.attrs.get("seed", -1))
    noise = integ.noise
    if seed < 0 or integ.seed is not None:
        return experiment
    if noise is None and integ.initial_conditions != "random":
        return experiment
    if noise is not None and noise.seed is not None:
        return experiment
    copy = experiment.model_copy(deep=True)
    if noise is None:
        copy.integration.seed = seed
    else:
        copy.integration.noise.seed = seed
    return copy


# -- writing -----------------------------------------------------------------------------------
def save(result: ExperimentResult, path: str | Path) -> Path:
    """Write ``result`` whole to NetCDF (or Zarr, for a ``.zarr`` path); the path.

    See :mod:`brainspec.archive` for the groups; :func:`load` reads them back.
    """
    from brainspec.io.yaml import load_spec
    from brainspec.schema import SimulationExperiment

    path = Path(path)
    text = _as_run(result.experiment, result.integration).render("yaml")
    root = _encode_array(result.integration.data, "integration")
    root.attrs = {
        "experiment_yaml": text,
        EXPERIMENT_HASH: spec_hash(load_spec(SimulationExperiment, text)),
        "brainspec_version": __version__,
    }
    if result.observation_failures:
        root.attrs["observation_failures"] = json.dumps(result.observation_failures)
    groups = _groups(result)
    zarr = path.suffix == ".zarr"
    # v2 has a stable encoding of strings; every chunk is written, so that a missing one means
    # a damaged store (see _check_chunks)
    options = {"zarr_format": 2, "write_empty_chunks": True} if zarr else {}
    if groups:  # the groups first: a tree written later would replace the root's attributes
        tree = xr.DataTree.from_dict({"/": xr.Dataset(attrs=root.attrs), **groups})
        tree_options = options | {"consolidated": False} if zarr else options  # once, below
        (tree.to_zarr if zarr else tree.to_netcdf)(path, mode="w", **tree_options)
    options |= {"consolidated": True} if zarr else {}  # the metadata of every group
    (root.to_zarr if zarr else root.to_netcdf)(path, mode="a" if groups else "w", **options)
    return path


# -- reading -----------------------------------------------------------------------------------
def _check_chunks(path: Path) -> None:
    """Refuse a Zarr store that lacks chunk files: Zarr would read them as NaN."""
    import zarr

    for name, array in zarr.open_group(path, mode="r").members(max_depth=None):
        missing = isinstance(array, zarr.Array) and array.nchunks - array.nchunks_initialized
        if missing:
            raise SpecError(
                f"{path}: the Zarr store lacks {missing} of the {array.nchunks} chunks of "
                f"'{name}' (they would read as NaN)",
                hint="the store is damaged or was copied in part: copy it again, or run the "
                "experiment again",
            )


def _unreadable(path: Path, err: Exception) -> SpecError:
    """The error for a result file that cannot be read (damaged, or not a result)."""
    reason = (str(err).splitlines() or [""])[0].split(". ")[0][:200]
    return SpecError(
        f"cannot read the result file {path}: {type(err).__name__}: {reason}",
        hint="it is damaged, or not a result written by ExperimentResult.save "
        "(NetCDF, or a Zarr folder for .zarr): copy it again, or run the experiment again",
    )


def _read_groups(path: Path) -> dict[str, xr.Dataset]:
    """Every group of a result file (``"/"`` the root), in memory (within the memory budget)."""
    if not path.exists():
        raise SpecError(f"no result file at {path}")
    is_zarr = path.suffix == ".zarr"
    groups: dict[str, xr.Dataset] = {}
    try:
        groups = xr.open_groups(
            path, engine="zarr" if is_zarr else None, decode_times=False, decode_timedelta=False
        )
        check_memory(sum(ds.nbytes for ds in groups.values()), f"loading the result {path}")
        if is_zarr:
            _check_chunks(path)
        return {name: ds.load().drop_encoding() for name, ds in groups.items()}
    except SpecError:
        raise
    except Exception as err:  # netCDF4, zarr and numcodecs raise many types for damaged files
        raise _unreadable(path, err) from None
    finally:
        for ds in groups.values():
            ds.close()


def _embedded_yaml(ds: xr.Dataset, path: Path) -> str:
    """The ``experiment_yaml`` of a result's dataset."""
    text = ds.attrs.get("experiment_yaml")
    if text is None:
        raise SpecError(f"{path} is not a brainspec result (no experiment_yaml inside)")
    if not isinstance(text, str):
        raise SpecError(
            f"{path}: its experiment_yaml is not text (it holds {type(text).__name__})",
            hint="it was edited or written by another program: save the result again",
        )
    if "integration" not in ds:
        raise SpecError(f"{path} is not a brainspec result (no 'integration' variable inside)")
    return text


def _check_hash(ds: xr.Dataset, experiment, path: Path) -> None:
    """The embedded experiment must hash as it did when the result was saved.

    Files saved before the hash was recorded are not checked.
    """
    recorded = ds.attrs.get(EXPERIMENT_HASH)
    actual = spec_hash(experiment)
    if recorded is None or str(recorded) == actual:
        return
    written = ds.attrs.get("brainspec_version", "an unknown version")
    versions = f"; the file was written by brainspec {written}, this is {__version__}"
    versions = versions if written != __version__ else ""
    raise SpecError(
        f"{path}: the specification in experiment_yaml no longer matches the numbers: it "
        f"hashes to {actual}, but {recorded} was recorded when the result was saved, so it was "
        f"edited since (the hash detects edits; it is not a signature){versions}",
        hint="run the edited experiment to get numbers that match it, or restore the "
        "experiment_yaml the file was saved with",
    )


def _members(groups: dict, where: str) -> dict[str, str]:
    """``name -> group path`` of the collection at ``where``, in order (none: empty)."""
    if where not in groups:
        return {}
    return {name: f"{where}/{_key(name)}" for name in json.loads(groups[where].attrs["names"])}


def _results(groups: dict, experiment) -> dict:
    """The fields of the :class:`ExperimentResult` besides the experiment and integration."""
    from brainspec.analysis.continuation.result import ContinuationResult, SpecialPoint
    from brainspec.io.yaml import load_spec
    from brainspec.observe.observe import ObservationResult
    from brainspec.schema import SimulationExperiment

    observations = {}
    for name, where in _members(groups, "/observations").items():
        kind = str(groups[where].attrs["kind"])
        observations[name] = ObservationResult(name, kind, _decode_array(groups[where], "data"))
    explorations = {}
    for name, where in _members(groups, "/explorations").items():
        attrs = decode(groups[where]).attrs
        members = _members(groups, f"{where}/observations").items()
        explorations[name] = ExplorationResult(
            attrs["name"], _decode_array(groups[f"{where}/data"], "data"), attrs["failures"],
            {obs: _decode_array(groups[at], "data") for obs, at in members},
            attrs["observation_failures"],
        )  # fmt: skip
    continuations = {}
    for name, where in _members(groups, "/continuations").items():
        attrs = decode(groups[where]).attrs
        parts = {
            part: [decode(groups[f"{where}/{part}/{k}"]) for k in range(attrs[part])]
            for part in ("branches", "curves")
        }
        points = [SpecialPoint(**p) for p in attrs["special_points"]]
        continuations[name] = ContinuationResult(
            attrs["name"], tuple(attrs["parameters"]), parts["branches"], points,
            parts["curves"], dynamics=experiment.dynamics,
        )  # fmt: skip
    optimizations = {}
    for name, where in _members(groups, "/optimizations").items():
        history = decode(groups[where])
        attrs = dict(history.attrs)
        history.attrs.clear()
        best_experiment = None
        if "best_experiment" in attrs:
            best_experiment = load_spec(
                SimulationExperiment, attrs["best_experiment"], name=f"{where} (best_experiment)"
            )
        targets = {
            target: _decode_array(groups[at], "data").values
            for target, at in _members(groups, f"{where}/targets").items()
        }
        optimizations[name] = OptimizationResult(
            attrs["name"], dict(attrs["best"]), float(attrs["loss"]), history, targets,
            best_experiment,
        )  # fmt: skip
    return dict(
        observations=observations,
        explorations=explorations,
        continuations=continuations,
        optimizations=optimizations,
    )


def load(path: str | Path) -> ExperimentResult:
    """Read a result written by :func:`save`; ``.experiment`` can be re-run.

    Raises
    ------
    SpecError
        When the file is missing, damaged or not a brainspec result, when the specification
        inside is invalid, or when it was edited after the save (its
        :func:`~brainspec.results.spec_hash` is no longer the one recorded then; a check
        against edits, not a signature).
    """
    from brainspec.io.yaml import load_spec
    from brainspec.schema import SimulationExperiment

    path = Path(path)
    groups = _read_groups(path)
    root = groups["/"]
    text = _embedded_yaml(root, path)
    experiment = load_spec(SimulationExperiment, text, name=f"{path} (experiment_yaml)")
    _check_hash(root, experiment, path)
    try:
        integration = IntegrationResult(_decode_array(root, "integration"))
        failures = json.loads(root.attrs.get("observation_failures", "{}"))
        parts = _results(groups, experiment)
    except (KeyError, ValueError, TypeError) as err:  # groups edited or left out
        raise _unreadable(path, err) from None
    return ExperimentResult(experiment, integration, observation_failures=failures, **parts)
