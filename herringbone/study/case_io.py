"""Case files of a study store: small netCDF files written and read quickly.

A case dataset (a few metrics, short curves, status strings) costs ~60 ms to write through
h5netcdf, most of it HDF5 object bookkeeping, and as much to read back; the classic netCDF-3
format (scipy's writer) writes it in ~4 ms and reads it in ~2 ms. A case is written as
netCDF-3 when that format holds it exactly: every variable float64 or text once complex
variables are split into ``_real`` / ``_imag`` parts (as :func:`save_dataset` does), no empty
dimension, and the file read back :meth:`~xarray.Dataset.identical` to the dataset. Anything
else (integers, booleans, a dataset netCDF-3 would alter) is written with
:func:`herringbone.results.io.save_dataset` (netCDF-4) as before, so no value is ever changed
by the choice. Both are netCDF; :func:`read_case_file` tells them apart by their first bytes,
so stores written before keep loading.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from herringbone.results.io import join_complex, load_dataset, save_dataset, split_complex

NETCDF3_MAGIC = b"CDF"
HDF5_MAGIC = b"\x89HDF\r\n\x1a\n"


def _netcdf3_candidate(ds: xr.Dataset) -> bool:
    """Float64 and text variables only, no empty dimension (netCDF-3 would read it back
    as unlimited)."""
    if any(size == 0 for size in ds.sizes.values()):
        return False
    for var in ds.variables.values():
        kind = var.dtype.kind
        if not (var.dtype == np.float64 or kind in "USO"):
            return False
        if kind == "O" and not all(isinstance(v, str) for v in np.ravel(var.values)):
            return False
    return True


def write_case_file(ds: xr.Dataset, path: str | Path, flag: str = "case") -> str:
    """Write ``ds`` to ``path`` (netCDF-3 when exact, else netCDF-4); returns the engine used.

    Either way the file is flushed to disk (fsync) before this returns; the caller renames
    it into place. ``flag`` names the case in an error message of the netCDF-4 writer.
    """
    path = Path(path)
    parts = split_complex(ds)
    if _netcdf3_candidate(parts):
        try:
            parts.to_netcdf(path, engine="scipy")
            with xr.open_dataset(path, engine="scipy") as back:
                exact = join_complex(back.load()).identical(ds)
            if exact:
                with open(path, "rb") as fh:
                    os.fsync(fh.fileno())
                return "scipy"
        except Exception:  # noqa: BLE001 - whatever netCDF-3 cannot hold falls back below
            pass
        path.unlink(missing_ok=True)
    save_dataset(ds, path, flag)
    return "h5netcdf"


@dataclass(frozen=True, eq=False)
class EncodedCase:
    """A case result encoded where it was computed (a worker), so that the driver, the one
    writer of the store, only writes bytes.

    Attributes
    ----------
    attrs : dict
        The case dataset's attrs (case, status, elapsed_s ...).
    data : bytes or None
        The netCDF-3 file, byte for byte what :func:`write_case_file` writes; None when
        netCDF-3 cannot hold the case exactly.
    dataset : xarray.Dataset or None
        The case itself when ``data`` is None (written as netCDF-4 by the driver).
    """

    attrs: dict
    data: bytes | None
    dataset: xr.Dataset | None = None


def encode_case(ds: xr.Dataset) -> EncodedCase:
    """The netCDF-3 file of ``ds`` in memory, checked exact as :func:`write_case_file` does."""
    parts = split_complex(ds)
    if _netcdf3_candidate(parts):
        try:
            data = bytes(parts.to_netcdf(engine="scipy"))
            with xr.open_dataset(io.BytesIO(data), engine="scipy") as back:
                if join_complex(back.load()).identical(ds):
                    return EncodedCase(dict(ds.attrs), data)
        except Exception:  # noqa: BLE001 - whatever netCDF-3 cannot hold goes as a dataset
            pass
    return EncodedCase(dict(ds.attrs), None, ds)


def write_encoded(case: EncodedCase, path: str | Path, flag: str = "case") -> str:
    """Write an :class:`EncodedCase` to ``path``, flushed to disk (fsync); the engine used."""
    if case.data is None:
        return write_case_file(case.dataset, path, flag)
    with open(path, "wb") as fh:
        fh.write(case.data)
        fh.flush()
        os.fsync(fh.fileno())
    return "scipy"


def read_case_file(path: str | Path) -> xr.Dataset:
    """Read a case file written by :func:`write_case_file` (either format) into memory."""
    path = Path(path)
    with open(path, "rb") as fh:
        head = fh.read(len(HDF5_MAGIC))
    if head.startswith(NETCDF3_MAGIC):
        with xr.open_dataset(path, engine="scipy") as ds:
            return join_complex(ds.load())
    return load_dataset(path)
