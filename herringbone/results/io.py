"""Saving and loading results datasets as standard netCDF-4 (h5netcdf).

netCDF-4 has no complex type, so a complex variable ``x`` (harmonic amplitudes) is written as
two float variables ``x_real`` and ``x_imag`` (attributes ``complex_part`` and
``complex_of = "x"``); :func:`load_dataset` recombines them. Files read with ncdump, NCO,
MATLAB's ``ncread`` or the netCDF4 library as they are. Every write goes to a temporary file
beside the target and is renamed over it when complete (:func:`herringbone.files.atomic_output`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["join_complex", "load_dataset", "save_dataset", "split_complex"]


def split_complex(dataset: xr.Dataset) -> xr.Dataset:
    """Copy of ``dataset`` with every complex variable as ``NAME_real`` and ``NAME_imag``."""
    out = dataset.copy()
    for name in list(dataset.data_vars):
        var = dataset[name]
        if not np.iscomplexobj(var.values):
            continue
        out = out.drop_vars(name)
        for part, values in (("real", var.values.real), ("imag", var.values.imag)):
            out[f"{name}_{part}"] = (var.dims, np.ascontiguousarray(values),
                                     {**var.attrs, "complex_part": part, "complex_of": name})
    return out


def join_complex(dataset: xr.Dataset) -> xr.Dataset:
    """Inverse of :func:`split_complex`: ``NAME_real`` + ``NAME_imag`` back to ``NAME``."""
    out = dataset
    for name in list(dataset.data_vars):
        var = dataset[name]
        if var.attrs.get("complex_part") != "real":
            continue
        base = str(var.attrs.get("complex_of", name.removesuffix("_real")))
        imag = f"{base}_imag"
        if imag not in dataset:
            continue
        attrs = {k: v for k, v in var.attrs.items() if k not in ("complex_part", "complex_of")}
        values = var.values + 1j * dataset[imag].values
        out = out.drop_vars([name, imag])
        out[base] = (var.dims, values, attrs)
    return out


def _netcdf_attrs(attrs: dict) -> dict:
    """Attributes netCDF-4 can hold (bool as int, None dropped)."""
    out = {}
    for key, value in attrs.items():
        if value is None:
            continue
        out[key] = int(value) if isinstance(value, bool | np.bool_) else value
    return out


def _refuse_nul(ds: xr.Dataset, flag: str) -> None:
    """HDF5 strings cannot hold a NUL character: say which text has one, before writing."""
    from herringbone.errors import ConfigError

    def has_nul(value) -> bool:
        if isinstance(value, str):
            return "\x00" in value
        if isinstance(value, np.ndarray) and value.dtype.kind in "USO":
            return any(isinstance(v, str) and "\x00" in v for v in value.ravel())
        return False

    for key, value in ds.attrs.items():
        if has_nul(value):
            raise ConfigError(flag, f"attribute {key!r} contains a NUL character, which "
                                    "netCDF text cannot hold")
    for name, var in ds.variables.items():
        bad = [k for k, v in var.attrs.items() if has_nul(v)]
        if has_nul(var.values) or bad:
            raise ConfigError(flag, f"variable {name!r} contains a NUL character, which "
                                    "netCDF text cannot hold")


def save_dataset(dataset: xr.Dataset, path: str | Path, flag: str = "--out") -> Path:
    """Write ``dataset`` to a standard netCDF-4 file (``.nc``), atomically.

    Parameters
    ----------
    dataset : xarray.Dataset
        Complex variables are split into real and imaginary parts.
    path : str or Path
        Target; the previous file there stays intact if the write fails.
    flag : str
        Field or flag named in an error message.
    """
    from herringbone.files import atomic_output

    ds = split_complex(dataset)
    _refuse_nul(ds, flag)
    ds.attrs = _netcdf_attrs(ds.attrs)
    for name in ds.variables:
        ds[name].attrs = _netcdf_attrs(ds[name].attrs)
    with atomic_output(path, flag) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf", invalid_netcdf=False)
    return Path(path)


def load_dataset(path: str | Path) -> xr.Dataset:
    """Read a dataset written by :func:`save_dataset` fully into memory (complex rejoined).

    Files of earlier versions (complex as HDF5 compound types) are read too.
    """
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return join_complex(ds.load())
