"""CSV and netCDF forms of the ``phasing`` and ``excitation`` reports (one row per item)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from herringbone.cli.common import Format, emit, require_out_for_netcdf


def rules_dataset(rules) -> xr.Dataset:
    """Selection rules as a Dataset over ``rule`` (one per harmonic and mesh type)."""
    rows = rules.rules
    ds = xr.Dataset(
        {
            "harmonic": ("rule", np.array([r.harmonic for r in rows], dtype=int)),
            "mesh_type": ("rule", np.array([r.mesh_type for r in rows], dtype=str)),
            "amplitude": ("rule", np.array([r.amplitude for r in rows]), {"units": "m"}),
            "teeth_per_planet": ("rule", np.array([r.teeth_per_planet for r in rows])),
            "families": ("rule", np.array(["+".join(r.families) for r in rows], dtype=str)),
            "symmetric_weight": ("rule", np.array([r.symmetric_weight for r in rows])),
            "antisymmetric_weight": ("rule", np.array([r.antisymmetric_weight for r in rows])),
            "symmetries": ("rule", np.array(["+".join(r.symmetries) for r in rows], dtype=str)),
        },
        coords={"rule": np.arange(len(rows))},
    )
    ds.attrs.update(gear_set=rules.gear_set, kind=rules.kind, planets=rules.planets,
                    cyclic_symmetry=int(rules.cyclic), stagger_deg=float(np.degrees(rules.stagger)))
    return ds


def excitation_dataset(summary) -> xr.Dataset:
    """Excitation harmonics as a Dataset over ``row`` (mesh type, quantity, harmonic)."""
    mesh, quantity, order, amplitude, unit, phase = [], [], [], [], [], []
    for m in summary.meshes.values():
        for name, series, units in (("stiffness", m.excitation.stiffness, "N/m"),
                                    ("transmission_error", m.excitation.transmission_error, "m")):
            for i, (a, p) in enumerate(zip(series.amplitudes, series.phases, strict=True)):
                mesh.append(m.name)
                quantity.append(name)
                order.append(i + 1)
                amplitude.append(float(a))
                unit.append(units)
                phase.append(float(p))
    ds = xr.Dataset(
        {
            "mesh_type": ("row", np.array(mesh, dtype=str)),
            "quantity": ("row", np.array(quantity, dtype=str)),
            "harmonic": ("row", np.array(order, dtype=int)),
            "amplitude": ("row", np.array(amplitude, dtype=float)),
            "unit": ("row", np.array(unit, dtype=str)),
            "phase": ("row", np.array(phase, dtype=float), {"units": "rad"}),
        },
        coords={"row": np.arange(len(mesh))},
    )
    doc = summary.to_json_dict()
    ds.attrs.update(gear_set=doc["gear_set"], excitation=doc["excitation"],
                    torque_nm=float(doc["torque_nm"]),
                    mesh_types=json.dumps(doc["mesh_types"], default=str))
    return ds


def write_dataset(ds: xr.Dataset, fmt: Format, out: Path | None) -> None:
    """``--format csv`` (one row per item, to ``out`` or stdout) or ``netcdf`` (``out``)."""
    if fmt is Format.csv:
        emit(ds.drop_vars(list(ds.coords)).to_dataframe().to_csv(index=False), out)
    else:
        from herringbone.results.io import save_dataset

        require_out_for_netcdf(fmt, out)
        save_dataset(ds, out)
