"""Error-induced dynamic response results, backed by an :class:`xarray.Dataset`.

Dimensions ``mesh_frequency`` (Hz), ``line`` (spectral lines, coordinate ``line_order`` in
mesh orders: ``k / Z_m`` rotation orders and their sidebands), ``mesh``, ``planet`` and
``direction`` (x, y of the housing sensor). Variables:

* ``mesh_force`` (mesh_frequency, line, mesh) complex: dynamic contact-force lines,
  ``F(t) = Re sum F_line exp(i line_order w_m t)``, N; ``spectrum`` is ``|mesh_force|``;
* ``planet_load`` (mesh_frequency, line, planet) complex: the planet's sun-planet force summed
  over its sides, N;
* ``sensor_force`` (mesh_frequency, line, direction) complex: the fixed member's support
  force (the housing sensor), N;
* ``static_mesh_force`` (mesh), ``static_planet_load`` (planet): the static load sharing with
  the errors that do not turn, N;
* ``planet_load_max`` (mesh_frequency, planet): largest static + dynamic planet load over the
  sampled window, N; ``planet_load_bound``: static + sum of the line amplitudes (the
  supremum over all phases), N;
* ``dynamic_load_factor`` (mesh_frequency, planet): ``planet_load_max`` / mean static planet
  load; ``k_gamma_dynamic`` (mesh_frequency): its largest value over the planets;
* ``contact_loss`` (mesh_frequency,) bool: some mesh's total force reaches zero in the
  window (superposition is then not valid); with the ``ntv`` model: some mesh separates in
  the solved periodic state;
* ``ntv`` model only: ``separation_fraction`` (mesh_frequency, mesh), the fraction of the
  common period each mesh is open; ``mean_mesh_force`` (mesh_frequency, mesh), the mean
  contact force, N; ``newton_iterations``, ``converged``, ``residual``, ``method`` (which
  solver gave the point) and ``periodicity`` (the time integration's, NaN where none ran)
  (mesh_frequency,).

Attributes ``mesh_model``, ``sidebands``, ``torque_nm``, ``common_period_mesh_cycles``,
``window_mesh_cycles``, ``sensor_member``, ``sources``, ``gear_set``.
"""

from __future__ import annotations

import io

import numpy as np
import xarray as xr

from herringbone.results.base import DatasetResult


def error_response_dataset(f, orders, force, sensor, static, planet_rows, meshes, *,
                           window: int, samples_per_cycle: int, attrs: dict,
                           solved: dict | None = None) -> xr.Dataset:
    """Build the dataset from the lines; samples the window for maxima and contact loss.

    ``solved`` (the ntv model): ``planet_load_max`` (mesh_frequency, planet) and
    ``contact_loss`` (mesh_frequency,) of the solved periodic state replace the sampled
    ones, and its other entries (``name: (dims, values)``) are added as variables.
    """
    planet = np.einsum("flm,pm->flp", force, planet_rows)
    static_planet = planet_rows @ static
    n_f = len(f)
    extra = dict(solved or {})
    if solved is not None:
        load_max = np.asarray(extra.pop("planet_load_max"), dtype=float)
        contact_loss = np.asarray(extra.pop("contact_loss"), dtype=bool)
    else:
        tau = np.arange(window * samples_per_cycle) / samples_per_cycle  # mesh cycles
        rot = np.exp(2j * np.pi * np.outer(tau, orders))  # (time, line)
        load_max = np.empty((n_f, planet_rows.shape[0]))
        contact_loss = np.zeros(n_f, dtype=bool)
        for a in range(n_f):
            load_max[a] = static_planet + (rot @ planet[a]).real.max(axis=0)
            total = static + (rot @ force[a]).real
            contact_loss[a] = bool((total <= 0).any())
    mean = float(static_planet.mean())
    factor = load_max / mean if mean > 0 else np.ones_like(load_max)
    data = {
        "mesh_force": (("mesh_frequency", "line", "mesh"), force),
        "spectrum": (("mesh_frequency", "line", "mesh"), np.abs(force)),
        "planet_load": (("mesh_frequency", "line", "planet"), planet),
        "sensor_force": (("mesh_frequency", "line", "direction"), sensor),
        "static_mesh_force": (("mesh",), np.asarray(static, dtype=float)),
        "static_planet_load": (("planet",), static_planet),
        "planet_load_max": (("mesh_frequency", "planet"), load_max),
        "planet_load_bound": (("mesh_frequency", "planet"),
                              static_planet + np.abs(planet).sum(axis=1)),
        "dynamic_load_factor": (("mesh_frequency", "planet"), factor),
        "k_gamma_dynamic": (("mesh_frequency",), factor.max(axis=1)),
        "contact_loss": (("mesh_frequency",), contact_loss),
        **extra,
    }
    coords = {"mesh_frequency": np.asarray(f, dtype=float),
              "line_order": (("line",), np.asarray(orders, dtype=float)),
              "mesh": list(meshes), "planet": np.arange(1, planet_rows.shape[0] + 1),
              "direction": ["x", "y"]}
    return xr.Dataset(data, coords=coords, attrs=dict(attrs))


class ErrorResponseResult(DatasetResult):
    """Error-induced dynamics; export with :meth:`to_json`, :meth:`to_csv`, :meth:`table`,
    :meth:`save`; draw the spectra with :meth:`plot`."""

    def to_json_dict(self) -> dict:
        ds = self.dataset
        return {
            "mesh_frequency_hz": ds["mesh_frequency"].values.tolist(),
            "line_order": ds["line_order"].values.tolist(),
            "meshes": [str(m) for m in ds["mesh"].values],
            "spectrum_n": ds["spectrum"].values.tolist(),
            "planet_load_amplitude_n": np.abs(ds["planet_load"].values).tolist(),
            "sensor_amplitude_n": np.abs(ds["sensor_force"].values).tolist(),
            "static_planet_load_n": ds["static_planet_load"].values.tolist(),
            "planet_load_max_n": ds["planet_load_max"].values.tolist(),
            "dynamic_load_factor": ds["dynamic_load_factor"].values.tolist(),
            "k_gamma_dynamic": ds["k_gamma_dynamic"].values.tolist(),
            "contact_loss": ds["contact_loss"].values.astype(bool).tolist(),
            **({"separation_fraction": ds["separation_fraction"].values.tolist(),
                "mean_mesh_force_n": ds["mean_mesh_force"].values.tolist(),
                "newton_iterations": ds["newton_iterations"].values.tolist(),
                "converged": ds["converged"].values.astype(bool).tolist(),
                "method": [str(m) for m in ds["method"].values] if "method" in ds else [],
                "periodicity": [float(v) if np.isfinite(v) else None
                                for v in ds["periodicity"].values] if "periodicity" in ds
                else []}
               if "separation_fraction" in ds else {}),
            **{key: (value.item() if hasattr(value, "item") else value)
               for key, value in ds.attrs.items()},
        }

    def to_csv(self) -> str:
        """Long table: one row per mesh frequency, line and mesh (amplitudes, N)."""
        ds = self.dataset
        buf = io.StringIO()
        buf.write("mesh_frequency_hz,line_order,mesh,amplitude_n\n")
        amp = ds["spectrum"].values
        for a, f in enumerate(ds["mesh_frequency"].values):
            for b, order in enumerate(ds["line_order"].values):
                for c, mesh in enumerate(ds["mesh"].values):
                    buf.write(f"{f:.10g},{order:.10g},{mesh},{amp[a, b, c]:.10g}\n")
        return buf.getvalue()

    def table(self) -> str:
        """Per mesh frequency: the dynamic K_gamma, the largest line and contact loss; ntv
        also whether the point converged, the largest open fraction of a mesh's period and
        the solver that gave it."""
        ds = self.dataset
        rows = [f"# error-induced response ({ds.attrs.get('mesh_model')}), torque "
                f"{ds.attrs.get('torque_nm'):g} N m, sources: {ds.attrs.get('sources')}",
                f"{'f_mesh (Hz)':>12} {'K_gamma,dyn':>11} {'max line (N)':>12} "
                f"{'at order':>9} {'sensor (N)':>10} {'loss':>5}"]
        converged = ds["converged"].values if "converged" in ds else None
        if converged is not None:  # ntv: a point that did not converge is not a solution
            rows[-1] += f" {'converged':>9} {'open (%)':>8}  method"
            open_percent = (100 * ds["separation_fraction"].values.max(axis=1)
                            if "separation_fraction" in ds else np.full(converged.shape, np.nan))
            method = (ds["method"].values if "method" in ds
                      else np.full(converged.shape, "-", dtype=object))
        orders = ds["line_order"].values
        for a, f in enumerate(ds["mesh_frequency"].values):
            amp = ds["spectrum"].values[a]
            b = int(np.argmax(amp.max(axis=1)))
            sensor = np.abs(ds["sensor_force"].values[a]).max()
            rows.append(f"{f:12.1f} {ds['k_gamma_dynamic'].values[a]:11.4f} "
                        f"{amp[b].max():12.2f} {orders[b]:9.4f} {sensor:10.2f} "
                        f"{int(ds['contact_loss'].values[a]):5d}")
            if converged is not None:
                rows[-1] += (f" {'yes' if converged[a] else 'NO':>9} {open_percent[a]:8.1f}  "
                             f"{method[a]}")
        if converged is not None and not converged.all():
            rows.append("# converged NO: the periodic solve stopped short (teeth separate); "
                        "those values are not a solution")
        return "\n".join(rows)

    def plot(self, mesh_frequency_hz: float | None = None, mesh: str = "sp1L"):
        from herringbone.plot.error_response import plot_spectra

        return plot_spectra(self, mesh_frequency_hz, mesh)
