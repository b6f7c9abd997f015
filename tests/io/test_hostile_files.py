"""A corpus of hostile files: each one is refused with a SpecError that names the file or field.

Every case writes real files to ``tmp_path`` (text in the wrong encoding, damaged and crafted zips,
NPZ archives, NetCDF and Zarr results saved by brainspec itself and then damaged or edited) and
hands them to the function a user would call. The memory budget is 1 MiB here, so that the
"bombs" (zip entries, compressed streams and ``.npy`` headers that claim more than the budget)
stay small and fast.

The corpus holds 63 hostile inputs: the 61 cases of ``HOSTILE`` and the two files of
``test_unreadable_files_are_refused``.
"""

from __future__ import annotations

import bz2
import gzip
import io
import shutil
import struct
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from brainspec import Dynamics, SimulationExperiment, SpecError, load_result
from brainspec.io.yaml import load_any
from brainspec.network import from_bids, from_csv, from_npz, from_tvb_zip, read_tvb_zip

#: name -> (write the hostile file(s) into a folder, load them, what the message must match)
HOSTILE: dict[str, tuple[Callable[[Path, dict], Path], Callable[[Path], object], str]] = {}

#: more than the 1 MiB budget once decompressed, a few kB compressed
LARGE = b"0 " * 600_000


def hostile(load: Callable[[Path], object], match: str):
    """Register the decorated writer as the case of its name."""

    def register(write):
        HOSTILE[write.__name__] = (write, load, match)
        return write

    return register


def put(path: Path, content: str | bytes) -> Path:
    path.write_bytes(content.encode() if isinstance(content, str) else content)
    return path


def tvb_zip(path: Path, compression=zipfile.ZIP_DEFLATED, **entries: str | bytes | None) -> Path:
    """A two-region TVB connectivity zip; ``entries`` replace (or, given None, drop) files."""
    files = {
        "weights.txt": "0 1\n1 0\n",
        "tract_lengths.txt": "0 10\n10 0\n",
        "centres.txt": "rA 1 2 3\nlA -1 2 3\n",
        "cortical.txt": "1\n1\n",
    }
    files.update(entries)
    with zipfile.ZipFile(path, "w", compression) as archive:
        for name, content in files.items():
            if content is not None:
                archive.writestr(name, content)
    return path


def npz_entries(path: Path, **entries: bytes) -> Path:
    with zipfile.ZipFile(path, "w") as archive:
        for name, content in entries.items():
            archive.writestr(f"{name}.npy", content)
    return path


def npy_header(shape: tuple[int, ...], descr: str = "<f8") -> bytes:
    buffer = io.BytesIO()
    header = {"descr": descr, "fortran_order": False, "shape": shape}
    np.lib.format.write_array_header_1_0(buffer, header)
    return buffer.getvalue()


def edited_result(saved: Path, path: Path, **attrs) -> Path:
    """A copy of a saved NetCDF result with some dataset attributes replaced (None: removed)."""
    with xr.open_dataset(saved) as ds:
        ds = ds.load()
    for key, value in attrs.items():
        if value is None:
            del ds.attrs[key]
        else:
            ds.attrs[key] = value
    ds.to_netcdf(path)
    return path


def damaged_zarr(saved: Path, path: Path, damage: Callable[[Path], object]) -> Path:
    """A copy of a saved Zarr result whose chunk files of 'integration' suffer ``damage``."""
    shutil.copytree(saved, path)
    for chunk in (path / "integration").iterdir():
        if not chunk.name.startswith("."):
            damage(chunk)
    return path


def patched(data: bytes, *edits: tuple[int, str, int]) -> bytes:
    """``data`` with ``(offset, struct format, value)`` written over it."""
    out = bytearray(data)
    for offset, fmt, value in edits:
        struct.pack_into(fmt, out, offset, value)
    return bytes(out)


# -- YAML --------------------------------------------------------------------------------------


@hostile(Dynamics.from_yaml, r"latin1\.yaml:2: not UTF-8 text")
def latin1_yaml(tmp, saved):
    return put(tmp / "latin1.yaml", "name: Cafe\ndescription: Caf\xe9\n".encode("latin-1"))


@hostile(Dynamics.from_yaml, r"utf16\.yaml: not UTF-8 text")
def utf16_yaml_with_bom(tmp, saved):
    return put(tmp / "utf16.yaml", "name: x\n".encode("utf-16"))


@hostile(Dynamics.from_yaml, r"utf16le\.yaml: not UTF-8 text")
def utf16_yaml_without_bom(tmp, saved):
    return put(tmp / "utf16le.yaml", "name: x\n".encode("utf-16-le"))


@hostile(Dynamics.from_yaml, r"binary\.yaml: not UTF-8 text")
def binary_yaml(tmp, saved):
    return put(tmp / "binary.yaml", bytes(range(256)))


@hostile(Dynamics.from_yaml, r"digits\.yaml:3: parameters\.k\.value: the integer 1000")
def integer_of_5000_digits(tmp, saved):
    text = "name: x\nparameters:\n  k: {value: 1" + "0" * 5000 + "}\n"
    return put(tmp / "digits.yaml", text + "state_variables:\n  x: {equation: -k*x}\n")


@hostile(Dynamics.from_yaml, r"hex\.yaml:3: parameters\.k\.value: the integer 0xfff")
def hexadecimal_integer_beyond_floats(tmp, saved):
    text = "name: x\nparameters:\n  k: {value: 0x" + "f" * 300 + "}\n"
    return put(tmp / "hex.yaml", text + "state_variables:\n  x: {equation: -k*x}\n")


@hostile(load_any, r"duration\.yaml:\d+: integration\.duration: the integer")
def experiment_duration_of_5000_digits(tmp, saved):
    text = "dynamics:\n  state_variables:\n    x: {equation: -x}\nintegration:\n  duration: 9"
    return put(tmp / "duration.yaml", text + "9" * 5000 + "\n")


@hostile(Dynamics.from_yaml, r"date\.yaml:2: description: cannot read '2024-02-30' as a date")
def impossible_date(tmp, saved):
    return put(tmp / "date.yaml", "name: x\ndescription: 2024-02-30\n")


@hostile(Dynamics.from_yaml, r"folder\.yaml is a folder")
def folder_named_yaml(tmp, saved):
    (tmp / "folder.yaml").mkdir()
    return tmp / "folder.yaml"


@hostile(Dynamics.from_yaml, r"no such YAML file: .*gone\.yaml")
def missing_yaml(tmp, saved):
    return tmp / "gone.yaml"


# -- CSV ---------------------------------------------------------------------------------------


@hostile(from_csv, r"ab\.csv line 1, column 2: 'a' is not a number")
def names_mixed_with_numbers(tmp, saved):
    """Once read as a one-node network (a header 'a' and a row name 'b')."""
    return put(tmp / "ab.csv", "0,a\nb,0\n")


@hostile(from_csv, r"cell\.csv line 3, column 2: 'x' is not a number")
def non_numeric_cell(tmp, saved):
    return put(tmp / "cell.csv", "# weights\n0,1,2\n1,x,2\n2,1,0\n")


@hostile(from_csv, r"hole\.csv line 2, column 2: '' is not a number \(an empty cell\)")
def empty_cell(tmp, saved):
    return put(tmp / "hole.csv", "0,1,1\n1,,0\n1,1,0\n")


@hostile(from_csv, r"ragged\.csv: rows have different numbers of values \(line 2 has 3")
def ragged_rows(tmp, saved):
    return put(tmp / "ragged.csv", "0,1\n1,0,2\n")


@hostile(from_csv, r"wide\.csv: weights must be a square n x n matrix; got 2 x 3")
def non_square_matrix(tmp, saved):
    return put(tmp / "wide.csv", "0,1,2\n1,0,2\n")


@hostile(from_csv, r"nan\.csv: weights\[1\]\[0\] is nan")
def nan_weight(tmp, saved):
    return put(tmp / "nan.csv", "0,1\nNaN,0\n")


@hostile(from_csv, r"inf\.csv: weights\[0\]\[1\] is inf")
def infinite_weight(tmp, saved):
    return put(tmp / "inf.csv", "0,1e999\n1,0\n")


@hostile(from_csv, r"names\.csv: the row names and the column names differ \(name 1: row 'b'")
def rows_and_columns_in_different_orders(tmp, saved):
    """Labelled rows b, a under columns a, b: the matrix would be silently permuted."""
    return put(tmp / "names.csv", ",a,b\nb,0,1\na,2,0\n")


@hostile(from_csv, r"utf16\.csv: not UTF-8 text")
def utf16_csv(tmp, saved):
    return put(tmp / "utf16.csv", "0,1\n1,0\n".encode("utf-16"))


@hostile(from_csv, r"w\.csv\.bz2': the compressed data end early")
def truncated_bz2_csv(tmp, saved):
    return put(tmp / "w.csv.bz2", bz2.compress(b"0,1\n1,0\n" * 100)[:-10])


@hostile(from_csv, r"junk\.csv\.bz2': Invalid data stream")
def garbage_bz2_csv(tmp, saved):
    return put(tmp / "junk.csv.bz2", b"BZh9 this is not bzip2 data")


@hostile(from_csv, r"bomb\.csv\.gz' decompresses to more than the memory budget")
def gzip_bomb_csv(tmp, saved):
    return put(tmp / "bomb.csv.gz", gzip.compress(LARGE))


@hostile(lambda w: from_csv(w, w.with_name("l.csv")), r"l\.csv: lengths\[0\]\[1\] is negative")
def negative_lengths(tmp, saved):
    put(tmp / "l.csv", "0,-5\n5,0\n")
    return put(tmp / "w.csv", "0,1\n1,0\n")


@hostile(lambda w: from_csv(w, w.with_name("l3.csv")), r"l3\.csv: lengths has shape \(3, 3\)")
def lengths_of_another_size(tmp, saved):
    put(tmp / "l3.csv", "0 1 1\n1 0 1\n1 1 0\n")
    return put(tmp / "w.csv", "0 1\n1 0\n")


@hostile(
    lambda w: from_csv(w, centres=w.with_name("xy.csv")), r"xy\.csv: centres has shape \(2, 2\)"
)
def centres_without_z(tmp, saved):
    put(tmp / "xy.csv", "1 2\n3 4\n")
    return put(tmp / "w.csv", "0 1\n1 0\n")


# -- NPZ ---------------------------------------------------------------------------------------


@hostile(from_npz, r"cannot read the NPZ file '.*text\.npz': File is not a zip file")
def npz_that_is_not_a_zip(tmp, saved):
    return put(tmp / "text.npz", "weights = [[0, 1], [1, 0]]\n")


@hostile(from_npz, r"cannot read the NPZ file '.*cut\.npz'")
def truncated_npz(tmp, saved):
    np.savez(tmp / "full.npz", weights=np.eye(4), lengths=np.ones((4, 4)))
    return put(tmp / "cut.npz", (tmp / "full.npz").read_bytes()[:300])


@hostile(from_npz, r"lonely\.npz' has no 'weights' array \(it has: lengths\)")
def npz_without_weights(tmp, saved):
    np.savez(tmp / "lonely.npz", lengths=np.ones((2, 2)))
    return tmp / "lonely.npz"


@hostile(from_npz, r"objects\.npz', array 'weights': it holds Python objects")
def npz_of_python_objects(tmp, saved):
    np.savez(tmp / "objects.npz", weights=np.array([[0, 1], [1, None]], dtype=object))
    return tmp / "objects.npz"


@hostile(from_npz, r"complex\.npz:weights: weights holds complex128 values")
def complex_weights(tmp, saved):
    """Once cast to float, silently dropping the imaginary parts."""
    np.savez(tmp / "complex.npz", weights=np.array([[0, 1j], [1, 0]]))
    return tmp / "complex.npz"


@hostile(from_npz, r"dates\.npz:weights: weights holds datetime64\[D\] values")
def date_weights(tmp, saved):
    np.savez(tmp / "dates.npz", weights=np.array([["2024-01-01"] * 2] * 2, dtype="datetime64[D]"))
    return tmp / "dates.npz"


@hostile(from_npz, r"grid\.npz:labels: labels must be a 1-d array of names")
def labels_as_a_matrix(tmp, saved):
    """Once read as the text of each row: "['a', 'b']"."""
    np.savez(tmp / "grid.npz", weights=np.eye(2), labels=np.array([["a", "b"], ["c", "d"]]))
    return tmp / "grid.npz"


@hostile(from_npz, r"magic\.npz', array 'weights': the magic string is not correct")
def npz_entry_that_is_not_npy(tmp, saved):
    return npz_entries(tmp / "magic.npz", weights=b"0 1\n1 0\n")


@hostile(from_npz, r"shape\.npz', array 'weights': its header declares \(100000, 100000\)")
def npy_header_declaring_80_gb(tmp, saved):
    return npz_entries(tmp / "shape.npz", weights=npy_header((100_000, 100_000)) + b"\0" * 64)


@hostile(from_npz, r"short\.npz', array 'weights': the array data end early")
def npy_entry_cut_short(tmp, saved):
    return npz_entries(tmp / "short.npz", weights=npy_header((4,)) + b"\0" * 8)


@hostile(from_npz, r"reading the NPZ file '.*large\.npz', array 'weights' would need 1\.3 MB")
def npz_entry_beyond_the_budget(tmp, saved):
    np.savez_compressed(tmp / "large.npz", weights=np.zeros((400, 400)))
    return tmp / "large.npz"


# -- TVB zip -----------------------------------------------------------------------------------


@hostile(from_tvb_zip, r"cannot open the TVB connectivity zip '.*conn\.zip': File is not a zip")
def tvb_zip_that_is_not_a_zip(tmp, saved):
    return put(tmp / "conn.zip", "weights.txt\n0 1\n1 0\n")


@hostile(from_tvb_zip, r"cannot open the TVB connectivity zip '.*half\.zip'")
def truncated_tvb_zip(tmp, saved):
    whole = tvb_zip(tmp / "whole.zip").read_bytes()
    return put(tmp / "half.zip", whole[: len(whole) // 2])


@hostile(read_tvb_zip, r"nothing\.zip' has no weights file")
def tvb_zip_without_weights(tmp, saved):
    return tvb_zip(tmp / "nothing.zip", **{"weights.txt": None})


@hostile(from_tvb_zip, r"entry 'weights\.txt': Bad CRC-32")
def tvb_zip_with_a_damaged_entry(tmp, saved):
    data = tvb_zip(tmp / "crc.zip", zipfile.ZIP_STORED).read_bytes()
    start = 30 + len("weights.txt")  # the stored bytes follow the first local header
    return put(tmp / "crc.zip", data[:start] + b"9" + data[start + 1 :])


@hostile(from_tvb_zip, r"entry 'weights\.txt': File .* is encrypted")
def tvb_zip_with_an_encrypted_entry(tmp, saved):
    data = tvb_zip(tmp / "locked.zip").read_bytes()
    central = data.index(b"PK\x01\x02")
    return put(tmp / "locked.zip", patched(data, (6, "<H", 1), (central + 8, "<H", 1)))


@hostile(from_tvb_zip, r"entry 'weights\.txt': Bad CRC-32")
def tvb_zip_entry_larger_than_it_says(tmp, saved):
    """The entry inflates to 1.2 MB but its headers claim 10 bytes: no more than 10 are read."""
    data = tvb_zip(tmp / "lie.zip", **{"weights.txt": LARGE}).read_bytes()
    central = data.index(b"PK\x01\x02")
    return put(tmp / "lie.zip", patched(data, (22, "<I", 10), (central + 24, "<I", 10)))


@hostile(from_tvb_zip, r"reading the TVB .*bomb\.zip', entry 'weights\.txt' would need 1\.2 MB")
def tvb_zip_bomb(tmp, saved):
    return tvb_zip(tmp / "bomb.zip", **{"weights.txt": LARGE})


@hostile(from_tvb_zip, r"entry 'weights\.txt\.bz2' decompresses to more than the memory budget")
def tvb_zip_with_a_bz2_bomb(tmp, saved):
    entries = {"weights.txt": None, "weights.txt.bz2": bz2.compress(LARGE)}
    return tvb_zip(tmp / "bzbomb.zip", **entries)


@hostile(from_tvb_zip, r"words\.zip:weights\.txt: not a table of numbers")
def tvb_weights_with_words(tmp, saved):
    return tvb_zip(tmp / "words.zip", **{"weights.txt": "0 one\n1 0\n"})


@hostile(read_tvb_zip, r"gap\.zip:weights\.txt row 2, column 1: nan")
def tvb_weights_with_nan(tmp, saved):
    return tvb_zip(tmp / "gap.zip", **{"weights.txt": "0 1\nnan 0\n"})


@hostile(from_tvb_zip, r"blank\.zip:weights\.txt: no data")
def tvb_weights_empty(tmp, saved):
    return tvb_zip(tmp / "blank.zip", **{"weights.txt": "# no numbers\n"})


@hostile(read_tvb_zip, r"count\.zip:cortical\.txt: 3 rows for the 2 regions")
def tvb_cortical_of_another_length(tmp, saved):
    return tvb_zip(tmp / "count.zip", **{"cortical.txt": "1\n0\n1\n"})


@hostile(read_tvb_zip, r"flags\.zip:hemispheres\.txt: expected 0 or 1 per region, got 2")
def tvb_hemispheres_not_boolean(tmp, saved):
    return tvb_zip(tmp / "flags.zip", **{"hemispheres.txt": "1\n2\n"})


@hostile(from_tvb_zip, r"centres\.zip:centres\.txt:2: not UTF-8 text")
def tvb_centres_in_latin1(tmp, saved):
    return tvb_zip(
        tmp / "centres.zip", **{"centres.txt": "rA 1 2 3\nl\xe9 -1 2 3\n".encode("cp1252")}
    )


# -- BIDS --------------------------------------------------------------------------------------


@hostile(from_bids, r"sub-01_relmat\.json' must hold a JSON object")
def bids_sidecar_that_is_a_list(tmp, saved):
    put(tmp / "sub-01_relmat.json", "[1, 2]")
    return put(tmp / "sub-01_relmat.dense.tsv", "0\t1\n1\t0\n")


@hostile(from_bids, r"sub-02_relmat\.json: NodeFiles must be a file name or a list")
def bids_node_files_as_a_number(tmp, saved):
    put(tmp / "sub-02_relmat.json", '{"NodeFiles": 7}')
    return put(tmp / "sub-02_relmat.dense.tsv", "0\t1\n1\t0\n")


# -- results -----------------------------------------------------------------------------------


@hostile(load_result, r"cannot read the result file .*cut\.nc")
def truncated_netcdf(tmp, saved):
    data = saved["nc"].read_bytes()
    return put(tmp / "cut.nc", data[: len(data) // 2])


@hostile(load_result, r"cannot read the result file .*noise\.nc")
def random_bytes_as_netcdf(tmp, saved):
    return put(tmp / "noise.nc", np.random.default_rng(0).bytes(4096))


@hostile(load_result, r"nospec\.nc is not a brainspec result \(no experiment_yaml inside\)")
def netcdf_without_the_spec(tmp, saved):
    return edited_result(saved["nc"], tmp / "nospec.nc", experiment_yaml=None)


@hostile(load_result, r"badyaml\.nc \(experiment_yaml\):\d+: invalid YAML")
def netcdf_with_invalid_yaml(tmp, saved):
    return edited_result(saved["nc"], tmp / "badyaml.nc", experiment_yaml="id: 1\nmodel: [x\n")


@hostile(load_result, r"badspec\.nc \(experiment_yaml\):\d+")
def netcdf_with_an_invalid_spec(tmp, saved):
    with xr.open_dataset(saved["nc"]) as ds:
        text = ds.attrs["experiment_yaml"].replace("integration:", "integration:\n  stepsize: 1")
    return edited_result(saved["nc"], tmp / "badspec.nc", experiment_yaml=text)


@hostile(load_result, r"edited\.nc: the specification in experiment_yaml no longer matches")
def netcdf_with_a_hand_edited_spec(tmp, saved):
    with xr.open_dataset(saved["nc"]) as ds:
        text = ds.attrs["experiment_yaml"]
    edited = text.replace("initial_value: 1.0", "initial_value: 5.0")
    assert edited != text
    return edited_result(saved["nc"], tmp / "edited.nc", experiment_yaml=edited)


@hostile(load_result, r"holes\.zarr: the Zarr store lacks 1 of the 1 chunks of 'integration'")
def zarr_missing_its_chunks(tmp, saved):
    """Zarr reads a missing chunk as NaN: the numbers would be silently wrong."""
    return damaged_zarr(saved["zarr"], tmp / "holes.zarr", Path.unlink)


@hostile(load_result, r"cannot read the result file .*junk\.zarr")
def zarr_with_garbage_chunks(tmp, saved):
    return damaged_zarr(saved["zarr"], tmp / "junk.zarr", lambda c: c.write_bytes(b"garbage"))


@hostile(load_result, r"cannot read the result file .*flat\.zarr")
def zarr_that_is_a_file(tmp, saved):
    return put(tmp / "flat.zarr", b"not a folder")


# -- the tests ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def saved(tmp_path_factory) -> dict[str, Path]:
    """A small result, saved once as NetCDF and as Zarr by brainspec itself."""
    folder = tmp_path_factory.mktemp("saved")
    decay = Dynamics(name="Decay", state_variables={"x": {"equation": "-x", "initial_value": 1.0}})
    exp = SimulationExperiment(dynamics=decay)
    exp.integration.step_size, exp.integration.duration = 0.5, 2.0
    result = exp.run("numpy")
    return {"nc": result.save(folder / "r.nc"), "zarr": result.save(folder / "r.zarr")}


@pytest.fixture(autouse=True)
def small_budget(monkeypatch):
    monkeypatch.setenv("BRAINSPEC_MEMORY_LIMIT", "1 MiB")


@pytest.mark.parametrize("case", HOSTILE)
def test_hostile_file_is_refused(case, tmp_path, saved):
    write, load, match = HOSTILE[case]
    path = write(tmp_path, saved)
    with pytest.raises(SpecError, match=match):
        load(path)


def test_the_saved_results_load(saved):
    """The corpus's originals are good: each case fails for the damage done to it."""
    nc, zarr = (load_result(saved[kind]).integration.data for kind in ("nc", "zarr"))
    np.testing.assert_array_equal(nc.values, zarr.values)
    assert np.isfinite(nc.values).all() and nc.shape == (4, 1)


def test_unreadable_files_are_refused(tmp_path, monkeypatch):
    """Files that exist but cannot be read (here: as if permissions forbade it)."""
    put(tmp_path / "locked.yaml", "name: x\n")
    put(tmp_path / "locked.csv", "0,1\n1,0\n")

    def refuse(self):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "read_bytes", refuse)
    with pytest.raises(SpecError, match=r"cannot read the YAML file .*locked\.yaml: Permission"):
        Dynamics.from_yaml(tmp_path / "locked.yaml")
    with pytest.raises(
        SpecError, match=r"cannot read the weights file .*locked\.csv.*: Permission"
    ):
        from_csv(tmp_path / "locked.csv")


def test_utf8_with_a_byte_order_mark_is_read(tmp_path):
    text = "name: x\nstate_variables:\n  x: {equation: -x}\n"
    assert (
        Dynamics.from_yaml(put(tmp_path / "bom.yaml", b"\xef\xbb\xbf" + text.encode())).name == "x"
    )
    assert from_csv(put(tmp_path / "bom.csv", b"\xef\xbb\xbfa,b\n0,1\n1,0\n")).labels == ["a", "b"]
