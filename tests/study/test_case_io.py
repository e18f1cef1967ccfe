"""Case files: netCDF-3 where it holds the dataset exactly, h5netcdf otherwise (issue 15)."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.errors import ConfigError
from herringbone.results.io import save_dataset
from herringbone.study.case_io import HDF5_MAGIC, NETCDF3_MAGIC, read_case_file, write_case_file
from herringbone.study.compute import printable


def _case(**extra) -> xr.Dataset:
    """Shaped like a stored case: scalar metrics, curves, mode families, status attrs."""
    ds = xr.Dataset(
        {
            "kv": 1.048,
            "contact_loss": np.nan,
            "modes_frequency_hz": ("mode", [938.2, 1099.0, np.inf]),
            "modes_family": ("mode", ["rotational-axial", "translational", "planet"]),
            "response_force_max": (("response_frequency", "mesh"), np.arange(6.0).reshape(3, 2)),
            **extra,
        },
        coords={"mesh": ["sp1", "rp1"], "mesh_side": ("mesh", ["", "L"])},
        attrs={"case": 12, "status": "failed", "error": "meshes.x: 20 µm is too large",
               "elapsed_s": 0.25, "traceback": ""},
    )
    return ds


def _magic(path) -> bytes:
    with open(path, "rb") as fh:
        return fh.read(8)


def test_case_file_netcdf3_round_trip_is_identical(tmp_path):
    ds = _case()
    path = tmp_path / "case.nc"
    assert write_case_file(ds, path) == "scipy"
    assert _magic(path).startswith(NETCDF3_MAGIC)
    back = read_case_file(path)
    xr.testing.assert_identical(back, ds)
    assert int(back.attrs["case"]) == 12 and back.attrs["error"].endswith("µm is too large")


def test_complex_harmonics_split_into_parts_round_trip(tmp_path):
    ds = _case(mesh_force=("mesh", np.array([1 + 2j, 3 - 1j]), {"units": "N"}))
    path = tmp_path / "case.nc"
    assert write_case_file(ds, path) == "scipy"
    back = read_case_file(path)
    xr.testing.assert_identical(back, ds)
    assert np.iscomplexobj(back["mesh_force"].values)


@pytest.mark.parametrize("extra", [
    {"count": ("mesh", np.array([4, 5]))},  # integers (netCDF-3 would narrow int64)
    {"empty": ("nothing", np.zeros(0))},  # an empty dimension reads back unlimited
    {"flag": ("mesh", np.array([True, False]))},
])
def test_case_file_falls_back_to_h5netcdf_exactly(tmp_path, extra):
    ds = _case(**extra)
    path = tmp_path / "case.nc"
    assert write_case_file(ds, path) == "h5netcdf"
    assert _magic(path) == HDF5_MAGIC
    xr.testing.assert_identical(read_case_file(path), ds)


def test_case_files_written_before_still_load(tmp_path):
    ds = _case()
    save_dataset(ds, tmp_path / "old.nc")  # the store's earlier format
    xr.testing.assert_identical(read_case_file(tmp_path / "old.nc"), ds)


_floats = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=10, deadline=None)
@given(values=st.lists(_floats, min_size=1, max_size=6),
       text=st.text(st.characters(blacklist_characters="\x00"), min_size=0, max_size=12),
       scalar=_floats)
def test_generated_cases_round_trip_exactly(tmp_path_factory, values, text, scalar):
    """Whatever format is chosen, the file reads back identical (never a changed value)."""
    ds = xr.Dataset({"curve": ("point", np.array(values)), "metric": scalar,
                     "label": ("point", [text] * len(values))}, attrs={"error": text})
    path = tmp_path_factory.mktemp("gen") / "case.nc"
    write_case_file(ds, path)
    xr.testing.assert_identical(read_case_file(path), ds)


def test_worker_encoding_is_the_file_the_driver_would_write(tmp_path):
    """encode_case (in a worker) gives byte for byte the netCDF-3 file of write_case_file; a
    case netCDF-3 cannot hold travels as the dataset and is written as netCDF-4."""
    from herringbone.study.case_io import encode_case, write_encoded

    ds = _case()
    write_case_file(ds, tmp_path / "driver.nc")
    encoded = encode_case(ds)
    assert encoded.data is not None and encoded.dataset is None
    assert encoded.attrs == ds.attrs
    assert encoded.data == (tmp_path / "driver.nc").read_bytes()
    assert write_encoded(encoded, tmp_path / "worker.nc") == "scipy"
    assert read_case_file(tmp_path / "worker.nc").identical(ds)
    ints = _case(count=("mode", np.array([1, 2, 3])))
    encoded = encode_case(ints)
    assert encoded.data is None and encoded.dataset is ints
    assert write_encoded(encoded, tmp_path / "ints.nc") == "h5netcdf"
    assert _magic(tmp_path / "ints.nc") == HDF5_MAGIC
    assert read_case_file(tmp_path / "ints.nc").identical(ints)


@pytest.mark.parametrize("where", ["attr", "variable"])
def test_text_with_a_nul_character_is_refused_in_one_line(tmp_path, where):
    """HDF5 strings cannot hold NUL: the writer names the text instead of failing in h5py.

    The boolean variable sends the case to the netCDF-4 writer (netCDF-3 holds an inner NUL).
    """
    ds = _case(flag=("mesh", np.array([True, False])))
    if where == "attr":
        ds.attrs["error"] = "bad\x00value"
    else:
        ds["modes_family"] = ("mode", ["a\x00b"] * ds.sizes["mode"])  # numpy drops a trailing NUL
    with pytest.raises(ConfigError, match="NUL character"):
        write_case_file(ds, tmp_path / "case.nc")
    assert not (tmp_path / "case.nc").exists()


def test_case_error_messages_keep_nul_characters_printable():
    assert printable("a\x00b") == "a\\x00b"
