"""The archive's values: xarray attributes and variables as NetCDF and Zarr can hold them.

NetCDF keeps text and finite numbers; :func:`encode` writes everything else a brainspec
dataset holds and :func:`decode` restores it: complex variables as ``<name>_real`` and
``<name>_imag``, attributes that are not text or finite numbers (dicts, lists, booleans, None,
NaN) as JSON, coordinates and variables of Python objects (tuples) as JSON text, tagged by
:func:`dumps` so that arrays, complex numbers and tuples come back from :func:`loads`. The
attribute :data:`CODEC` of each variable and dataset says how, and the dtypes and names to
restore. :mod:`brainspec.archive.files` writes a whole result's groups with it.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

__all__ = ["CODEC", "decode", "dumps", "encode", "loads"]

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
