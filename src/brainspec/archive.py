"""Result files: a whole :class:`~brainspec.results.ExperimentResult` in NetCDF or Zarr, and back.

:meth:`ExperimentResult.save <brainspec.results.ExperimentResult.save>` calls :func:`save` and
:func:`brainspec.load_result` calls :func:`load` (through the facade, :mod:`brainspec.api`). A
file holds groups (NetCDF groups, or the groups of a Zarr store for a ``.zarr`` path)::

    /                                        integration; attrs experiment_yaml, experiment_hash,
                                             brainspec_version [, observation_failures]
    /observations/<name>                     data; attr kind
    /explorations/<name>                     attrs name, failures, observation_failures
    /explorations/<name>/data                data (the exploration's kept data)
    /explorations/<name>/observations/<obs>  data
    /continuations/<name>                    attrs name, parameters, special_points
    /continuations/<name>/branches/<i>       the i-th branch (complex variables split in two)
    /continuations/<name>/curves/<i>         the i-th codimension-2 curve
    /optimizations/<name>                    the history; attrs name, best, loss,
                                             best_experiment (YAML)
    /optimizations/<name>/targets/<target>   the data the target was compared with

Only what the result holds is written (no observations: no ``/observations``), so the root
alone, as earlier versions wrote it, is still a result. The collections list their names in
order (attr ``names``); a ``/`` in a name is written ``%2F``. What NetCDF cannot hold is
encoded and restored: complex variables as ``<name>_real`` and ``<name>_imag``, attributes
that are not text or finite numbers (dicts, lists, booleans, None, NaN) as JSON, coordinates
of Python objects (tuples) as JSON text; the attr ``brainspec_archive`` of each variable and
group says how, and the dtypes and names to restore. The groups' coordinates differ from the
root's (an observation's ``time`` is subsampled), so open a part with
``xarray.open_datatree(path, group="observations")``, or all with ``xarray.open_groups``.

The saved ``experiment_yaml`` holds the noise seed the run drew when the experiment set none,
so that ``load_result(path).experiment.run()`` draws the same noise. An optimisation's
``best_result`` is not saved: its ``best_experiment`` (saved, with the fit's noise seed) runs
it again.

Examples
--------
>>> import tempfile, pathlib
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Noise
>>> exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
>>> exp.integration.step_size, exp.integration.duration = 0.5, 2.0
>>> exp.integration.noise = Noise(intensity=0.1)
>>> result = exp.run("numpy")
>>> back = load(save(result, pathlib.Path(tempfile.mkdtemp()) / "r.nc"))
>>> back.experiment.integration.noise.seed == result.integration.data.attrs["seed"]
True
>>> bool((back.experiment.run("numpy").integration.data == result.integration.data).all())
True
"""

from __future__ import annotations

import json
from dataclasses import fields
from pathlib import Path

import numpy as np
import xarray as xr

from brainspec._version import __version__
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

__all__ = ["CODEC", "decode", "dumps", "encode", "load", "loads", "save"]

#: the attribute of a variable or group that says how it was encoded (JSON)
CODEC = "brainspec_archive"
#: the range of the integers NetCDF keeps as attributes
_INT64 = (-(2**63), 2**63 - 1)


# -- JSON that keeps arrays, complex numbers and tuples ------------------------------------------
def _tagged(value):
    """``value`` as plain JSON data, with arrays, complex numbers and tuples tagged."""
    if isinstance(value, dict):
        return {str(k): _tagged(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return {"__tuple__": [_tagged(v) for v in value]}
    if isinstance(value, list):
        return [_tagged(v) for v in value]
    if isinstance(value, np.ndarray):
        shape = list(value.shape)
        if value.dtype.kind == "c":
            parts = {"real": value.real.ravel().tolist(), "imag": value.imag.ravel().tolist()}
            return {"__ndarray__": parts, "dtype": value.dtype.str, "shape": shape}
        dtype = "object" if value.dtype.kind in "OT" else value.dtype.str
        items = [_tagged(v) for v in value.ravel().tolist()]
        return {"__ndarray__": items, "dtype": dtype, "shape": shape}
    if isinstance(value, complex | np.complexfloating):
        return {"__complex__": [float(value.real), float(value.imag)]}
    if isinstance(value, np.generic):
        return value.item()
    return value


def _untagged(obj: dict):
    """The ``object_hook`` that undoes :func:`_tagged`."""
    if "__tuple__" in obj:
        return tuple(obj["__tuple__"])
    if "__complex__" in obj:
        return complex(*obj["__complex__"])
    if "__ndarray__" in obj:
        items, dtype = obj["__ndarray__"], np.dtype(obj["dtype"])
        if dtype.kind == "c":
            flat = np.asarray(items["real"]) + 1j * np.asarray(items["imag"])
            return flat.astype(dtype).reshape(obj["shape"])
        if dtype.kind == "O":
            return _cells(items).reshape(obj["shape"])
        return np.asarray(items, dtype=dtype).reshape(obj["shape"])
    return obj


def _cells(items: list) -> np.ndarray:
    """A 1-d object array of ``items`` (tuples stay whole, not a second dimension)."""
    out = np.empty(len(items), dtype=object)
    for k, item in enumerate(items):
        out[k] = item
    return out


def dumps(value) -> str:
    """JSON text of ``value``; arrays, complex numbers and tuples come back from :func:`loads`.

    >>> loads(dumps({"e": np.array([1 + 2j, 3j]), "at": (1, "a")}))
    {'e': array([1.+2.j, 0.+3.j]), 'at': (1, 'a')}
    """
    return json.dumps(_tagged(value))


def loads(text: str):
    """The value of :func:`dumps` text."""
    return json.loads(text, object_hook=_untagged)


# -- what NetCDF and Zarr can hold -----------------------------------------------------------------
def _native(value) -> bool:
    """Whether NetCDF keeps the attribute ``value`` as it is (text, finite numbers)."""
    if isinstance(value, bool | np.bool_):
        return False
    if isinstance(value, int | np.integer):
        return _INT64[0] <= int(value) <= _INT64[1]
    return isinstance(value, str) or bool(isinstance(value, float) and np.isfinite(value))


def _encode_attrs(attrs: dict) -> tuple[dict, list[str]]:
    """Attributes NetCDF can hold, and the keys of those written as JSON."""
    as_json = [key for key, value in attrs.items() if not _native(value)]
    return {k: dumps(v) if k in as_json else v for k, v in attrs.items()}, as_json


def _decode_attrs(attrs: dict, as_json) -> dict:
    """Undo :func:`_encode_attrs` (NetCDF's numpy scalars become Python numbers)."""
    plain = {k: v.item() if isinstance(v, np.generic) else v for k, v in attrs.items()}
    return {k: loads(v) if k in as_json else v for k, v in plain.items()}


def _encode_variable(name: str, variable: xr.Variable) -> dict[str, xr.Variable]:
    """``name -> variable`` NetCDF can write (two for a complex one), each with its codec."""
    attrs, as_json = _encode_attrs(variable.attrs)
    codec: dict = {"json": as_json} if as_json else {}
    values = variable.values
    if values.dtype.kind == "c":
        codec |= {"complex": name, "dtype": values.dtype.str}
        return {
            f"{name}_{part}": xr.Variable(
                variable.dims, getattr(values, part), {**attrs, CODEC: json.dumps(codec)}
            )
            for part in ("real", "imag")
        }
    if values.dtype.kind in "OUT":
        codec["dtype"] = "object" if values.dtype.kind in "OT" else values.dtype.str
        flat = values.ravel().tolist()
        if not all(isinstance(v, str) for v in flat):
            codec["elements"] = "json"
            flat = [dumps(v) for v in flat]
        values = np.array(flat, dtype=object).reshape(values.shape)
        if values.size == 0:
            values = values.astype(str)
    if codec:
        attrs[CODEC] = json.dumps(codec)
    return {name: xr.Variable(variable.dims, values, attrs)}


def encode(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` in a form NetCDF and Zarr can write; :func:`decode` restores it.

    >>> ds = xr.Dataset({"e": ("k", [1j, 2.0])}, attrs={"on": True, "n": None})
    >>> sorted(encode(ds).data_vars), encode(ds).attrs["on"]
    (['e_imag', 'e_real'], 'true')
    >>> decode(encode(ds)).identical(ds)
    True
    """
    data, coords = {}, {}
    for name, variable in ds.variables.items():
        target = coords if name in ds.coords else data
        target.update(_encode_variable(str(name), variable.to_base_variable()))
    attrs, as_json = _encode_attrs(ds.attrs)
    codec = {"variables": [str(k) for k in ds.data_vars]}
    if as_json:
        codec["json"] = as_json
    attrs[CODEC] = json.dumps(codec)
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _decode_variable(variable: xr.Variable) -> tuple[xr.Variable, dict]:
    """The variable as it was before :func:`_encode_variable`, and its codec."""
    attrs = dict(variable.attrs)
    codec = json.loads(attrs.pop(CODEC, "{}"))
    attrs = _decode_attrs(attrs, codec.get("json", ()))
    values = variable.values
    if codec.get("elements") == "json":
        values = _cells([loads(str(v)) for v in values.ravel().tolist()]).reshape(values.shape)
    elif codec.get("dtype") == "object":
        values = _cells([str(v) for v in values.ravel().tolist()]).reshape(values.shape)
    elif "dtype" in codec and "complex" not in codec:
        values = values.astype(codec["dtype"])
    return xr.Variable(variable.dims, values, attrs), codec


def decode(ds: xr.Dataset) -> xr.Dataset:
    """The dataset :func:`encode` wrote (variables without a codec are kept as they are)."""
    data, coords, parts = {}, {}, {}
    for name, variable in ds.variables.items():
        decoded, codec = _decode_variable(variable)
        if "complex" in codec:
            parts.setdefault(codec["complex"], {})[str(name)] = (decoded, codec["dtype"])
        else:
            (coords if name in ds.coords else data)[str(name)] = decoded
    for name, pieces in parts.items():
        (real, dtype), (imag, _) = pieces[f"{name}_real"], pieces[f"{name}_imag"]
        values = (real.values + 1j * imag.values).astype(dtype)
        target = coords if f"{name}_real" in ds.coords else data
        target[name] = xr.Variable(real.dims, values, real.attrs)
    attrs = dict(ds.attrs)
    codec = json.loads(attrs.pop(CODEC, "{}"))
    order = [*codec.get("variables", ()), *data]
    data = {k: data[k] for k in dict.fromkeys(order) if k in data}
    return xr.Dataset(data, coords=coords, attrs=_decode_attrs(attrs, codec.get("json", ())))


def _encode_array(array: xr.DataArray, variable: str, **attrs) -> xr.Dataset:
    """A group holding ``array`` as ``variable`` (its own name in the codec), with ``attrs``."""
    ds = encode(array.drop_encoding().to_dataset(name=variable).assign_attrs(attrs))
    codec = json.loads(ds[variable].attrs.get(CODEC, "{}")) | {"name": _tagged(array.name)}
    ds[variable].attrs[CODEC] = json.dumps(codec)
    return ds


def _decode_array(ds: xr.Dataset, variable: str) -> xr.DataArray:
    """The DataArray :func:`_encode_array` wrote (named as it was)."""
    codec = json.loads(ds[variable].attrs.get(CODEC, "{}"))
    array = decode(ds)[variable]
    return array.rename(codec["name"]) if "name" in codec else array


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

    See the module docstring for the groups; :func:`load` reads them back.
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
