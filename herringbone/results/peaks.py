"""Resonance peaks of a sweep dataset: finding them, storing, labelling and merging them.

The one peak finder of the package (:func:`find_peaks`); the modal attribution of the LTI
peaks (which mode and harmonic) is an analysis (:mod:`herringbone.analysis.peaks`).

Layout: peaks are a ``peak`` dimension of the sweep dataset, one variable per record field
(``peak_mesh``, ``peak_mesh_frequency_hz``, ``peak_force_max_n``, ..., and
``peak_modes`` (peak, peak_mode) padded with -1); :func:`set_peaks` writes them,
:func:`peak_records` reads them back as dicts (what JSON output and figures show).
"""

from __future__ import annotations

import numpy as np

from herringbone.results.labels import abbreviation

__all__ = ["find_peaks", "peak_label", "peak_records", "reference_meshes", "set_peaks",
           "summarize"]

PEAK = "peak"
_PREFIX = "peak_"
_MODE_DIM = "peak_mode"


def reference_meshes(ds) -> np.ndarray:
    """Indices of the meshes whose curves are searched for peaks, shape (n,)."""
    planet = ds["planet"].values
    if bool(ds.attrs.get("equally_spaced", True)):
        return np.flatnonzero(planet == 1)
    return np.arange(ds.sizes["mesh"])


def find_peaks(ds, prominence: float) -> list[tuple[int, int]]:
    """(frequency index, mesh index) of every peak of ``force_max`` on the reference meshes.

    A peak needs a prominence of ``prominence`` times the curve's largest value
    (:func:`scipy.signal.find_peaks` along increasing mesh frequency, whatever the sweep's
    order; indices are the sweep's own). Used by the LTI, gyroscopic and NTV sweeps.
    """
    import scipy.signal

    # The curves in order of mesh frequency (a sweep may be given in any order).
    order = np.argsort(ds["mesh_frequency"].values, kind="stable")
    force = ds["force_max"].values[order]
    out = []
    for j in reference_meshes(ds):
        curve = force[:, j]
        top = float(curve.max())
        if top <= 0 or curve.size < 3:
            continue
        idx, _ = scipy.signal.find_peaks(curve, prominence=prominence * top)
        out += [(int(order[i]), int(j)) for i in idx]
    return out


def peak_label(record: dict) -> str:
    """Short label ``"l=1, 1259 Hz SP"`` (``/a`` appended for antisymmetric modes)."""
    name = abbreviation(record["family"])
    sym = {"antisymmetric": "/a", "symmetric": ""}.get(record["symmetry"], "")
    return f"l={record['harmonic']}, {record['mode_frequency_hz']:.0f} Hz {name}{sym}"


def summarize(peaks: list[dict]) -> list[dict]:
    """One entry per resonance (harmonic and mode group) over all meshes, by frequency.

    Keeps the largest ``force_max_n`` / ``dynamic_factor`` and lists the meshes it appears on.
    Peaks without modal attribution (e.g. from the time-varying model) are merged by mesh
    frequency; their ``label`` is the mesh frequency.
    """
    merged: dict[tuple, dict] = {}
    for p in peaks:
        if "modes" in p:
            key = (p.get("harmonic"), tuple(p["modes"]))
        else:
            key = ("frequency", round(float(p["mesh_frequency_hz"]), 6))
        entry = merged.get(key)
        if entry is None:
            entry = merged[key] = {**p, "meshes": []}
            entry.setdefault("label", f"{p['mesh_frequency_hz']:.0f} Hz")
        mesh = p.get("mesh")
        if mesh is not None and mesh not in entry["meshes"]:
            entry["meshes"].append(mesh)
        if p.get("force_max_n", 0.0) > entry.get("force_max_n", 0.0):
            keep = entry["meshes"], entry["label"]
            entry.update(p)
            entry["meshes"], entry["label"] = keep[0], p.get("label", keep[1])
    out = sorted(merged.values(), key=lambda e: e["mesh_frequency_hz"])
    for e in out:
        e.pop("mesh", None)
    return out


def set_peaks(ds, records: list[dict]):
    """Store peak records in ``ds`` as variables on the ``peak`` dimension (in place).

    Every record has the same keys; ``modes`` (a list of ints) becomes ``peak_modes``
    (peak, peak_mode), padded with -1. Returns ``ds``.
    """
    for name in [v for v in ds.data_vars if str(v).startswith(_PREFIX)]:
        del ds[name]
    keys = list(records[0]) if records else []
    ds.attrs["peak_fields"] = ",".join(keys)
    for key in keys:
        values = [r[key] for r in records]
        if key == "modes":
            width = max(len(v) for v in values)
            table = np.full((len(values), width), -1, dtype=np.int64)
            for i, v in enumerate(values):
                table[i, : len(v)] = v
            ds[_PREFIX + key] = ((PEAK, _MODE_DIM), table)
        elif all(isinstance(v, str) for v in values):
            ds[_PREFIX + key] = ((PEAK,), np.asarray(values, dtype=str))
        elif all(isinstance(v, bool) for v in values):
            ds[_PREFIX + key] = ((PEAK,), np.asarray(values, dtype=np.int8))
            ds[_PREFIX + key].attrs["boolean"] = 1
        elif all(isinstance(v, int) for v in values):
            ds[_PREFIX + key] = ((PEAK,), np.asarray(values, dtype=np.int64))
        else:
            ds[_PREFIX + key] = ((PEAK,), np.asarray(values, dtype=float))
    return ds


def peak_records(ds) -> list[dict]:
    """The peaks of ``ds`` as a list of dicts (empty when none were labelled)."""
    fields = [k for k in str(ds.attrs.get("peak_fields", "")).split(",") if k]
    if not fields or PEAK not in ds.dims:
        return []
    columns = {}
    for key in fields:
        var = ds[_PREFIX + key]
        values = var.values
        if key == "modes":
            columns[key] = [[int(m) for m in row if m >= 0] for row in values]
        elif var.attrs.get("boolean"):
            columns[key] = [bool(v) for v in values]
        elif values.dtype.kind in "iu":
            columns[key] = [int(v) for v in values]
        elif values.dtype.kind == "f":
            columns[key] = [float(v) for v in values]
        else:
            columns[key] = [str(v) for v in values]
    return [{key: columns[key][i] for key in fields} for i in range(ds.sizes[PEAK])]

