"""Quasi-static load-sharing results, backed by an :class:`xarray.Dataset`.

Dimensions ``torque`` (input torque, N m), ``planet`` (1..N) and ``mesh`` (labels sp1L, ...).
Variables: ``planet_load_n`` (torque, planet): the planet's sun-planet normal mesh force
summed over its sides, N; ``load_sharing_factor`` (torque, planet): planet load / mean planet
load; ``k_gamma`` (torque): the largest factor; ``left_share`` (torque, planet, double-helical
sets only): left-side fraction of the planet load (0.5 for a planet that carries nothing);
``mesh_force_n`` (torque, mesh), N; ``in_contact`` (torque, mesh) bool;
``equilibrium_residual`` (torque): relative residual of the static equilibrium.
Attributes ``angle_rad`` (position), ``gear_set``.
"""

from __future__ import annotations

import io

import numpy as np
import xarray as xr

from herringbone.results.base import DatasetResult


def load_sharing_dataset(torque, meshes, mesh_force, planet_load, left_load, residual, attrs):
    """Build the dataset from mesh forces (torque, mesh) and planet loads (torque, planet).

    ``left_load`` (torque, planet) is the left-side part (None single-sided). A planet whose
    mean is zero (nothing loaded) gets factor 1.
    """
    planet_load = np.asarray(planet_load, dtype=float)
    mean = planet_load.mean(axis=1, keepdims=True)
    factor = np.divide(planet_load, mean, out=np.ones_like(planet_load), where=mean > 0)
    planets = np.arange(1, planet_load.shape[1] + 1)
    data = {
        "planet_load_n": (("torque", "planet"), planet_load),
        "load_sharing_factor": (("torque", "planet"), factor),
        "k_gamma": (("torque",), factor.max(axis=1)),
        "mesh_force_n": (("torque", "mesh"), np.asarray(mesh_force, dtype=float)),
        "in_contact": (("torque", "mesh"), np.asarray(mesh_force) > 0),
        "equilibrium_residual": (("torque",), np.asarray(residual, dtype=float)),
    }
    if left_load is not None:
        share = np.divide(left_load, planet_load, out=np.full_like(planet_load, 0.5),
                          where=planet_load > 0)
        data["left_share"] = (("torque", "planet"), share)
    coords = {"torque": np.asarray(torque, dtype=float), "planet": planets,
              "mesh": list(meshes)}
    return xr.Dataset(data, coords=coords, attrs=dict(attrs))


class LoadSharingResult(DatasetResult):
    """Planet load sharing against torque; export with :meth:`to_json`, :meth:`to_csv`,
    :meth:`table`, :meth:`save`; draw with :meth:`plot`."""

    @property
    def k_gamma(self) -> np.ndarray:
        """Mesh load factor K_gamma, shape (torque,)."""
        return self.dataset["k_gamma"].values

    def to_json_dict(self) -> dict:
        ds = self.dataset
        out = {
            "torque_nm": ds["torque"].values.tolist(),
            "planet": ds["planet"].values.tolist(),
            "meshes": [str(m) for m in ds["mesh"].values],
            "planet_load_n": ds["planet_load_n"].values.tolist(),
            "load_sharing_factor": ds["load_sharing_factor"].values.tolist(),
            "k_gamma": ds["k_gamma"].values.tolist(),
            "in_contact": ds["in_contact"].values.astype(bool).tolist(),
            "mesh_force_n": ds["mesh_force_n"].values.tolist(),
            "equilibrium_residual": ds["equilibrium_residual"].values.tolist(),
            "angle_rad": float(ds.attrs.get("angle_rad", 0.0)),
        }
        if "left_share" in ds:
            out["left_share"] = ds["left_share"].values.tolist()
        return out

    def to_csv(self) -> str:
        """Long table: one row per torque and planet."""
        ds = self.dataset
        buf = io.StringIO()
        left = "left_share" in ds
        buf.write("torque_nm,planet,planet_load_n,load_sharing_factor,k_gamma"
                  + (",left_share" if left else "") + "\n")
        for i, t in enumerate(ds["torque"].values):
            for j, p in enumerate(ds["planet"].values):
                row = [f"{t:.10g}", str(int(p)), f"{ds['planet_load_n'].values[i, j]:.10g}",
                       f"{ds['load_sharing_factor'].values[i, j]:.10g}",
                       f"{ds['k_gamma'].values[i]:.10g}"]
                if left:
                    row.append(f"{ds['left_share'].values[i, j]:.10g}")
                buf.write(",".join(row) + "\n")
        return buf.getvalue()

    def table(self) -> str:
        """Plain text: K_gamma and every planet's factor per torque, open meshes listed."""
        ds = self.dataset
        n = ds.sizes["planet"]
        head = f"{'torque (N m)':>13} {'K_gamma':>8} " + " ".join(
            f"{'p' + str(p):>7}" for p in ds["planet"].values) + "  open meshes"
        rows = [f"# load sharing of {ds.attrs.get('gear_set', '')} (factor = planet load / "
                "mean)", head]
        meshes = ds["mesh"].values
        for i, t in enumerate(ds["torque"].values):
            factors = " ".join(f"{ds['load_sharing_factor'].values[i, j]:7.4f}"
                               for j in range(n))
            open_ = [str(m) for m, c in zip(meshes, ds["in_contact"].values[i], strict=True)
                     if not c]
            rows.append(f"{t:13.1f} {ds['k_gamma'].values[i]:8.4f} {factors}  "
                        + (",".join(open_) or "-"))
        return "\n".join(rows)

    def plot(self, **kwargs):
        from herringbone.plot.load_sharing import plot_k_gamma

        return plot_k_gamma({str(self.dataset.attrs.get("gear_set", "")): self}, **kwargs)
