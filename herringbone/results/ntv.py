"""Nonlinear time-varying response results: the response layout plus NTV-specific data.

On top of :func:`herringbone.results.response.response_dataset` (dims mesh_frequency,
harmonic, mesh) the dataset holds

* ``separation`` (mesh_frequency, mesh) bool: the mesh loses contact in the period;
* ``min_deflection`` (mesh_frequency, mesh): smallest total mesh deflection, m;
* ``mesh_force_mean`` (mesh_frequency, mesh): mean mesh force, N;
* ``spectrum`` (mesh_frequency, order, mesh): ``|F_l|`` by mesh order, order 0 = mean, N;
* ``mesh_force_time`` (mesh_frequency, cycle, mesh): total mesh force over one mesh period
  (``cycle`` in [0, 1)), N;
* ``element_force`` (mesh_frequency, element, component): planet-bearing and support
  dynamic forces ``max_t |g - mean g|`` of ``g = diag(k) B q(t)``, as in the LTI response
  (same layout, :mod:`herringbone.results.element_force`), with ``element_force_static``
  (the static solution at mean stiffness) and ``element_force_peak`` (their sum, a bound);
* ``fallback`` (mesh_frequency,) bool: harmonic balance failed, BDF used;
* ``converged`` (mesh_frequency,) bool: the solver met its criterion;
* per point (mesh_frequency,): ``checked``, ``harmonics``, ``harmonic_change``,
  ``harmonics_adequate`` (harmonic-count check), ``stable``, ``max_multiplier``,
  ``bifurcation`` (Floquet), ``regime`` ("periodic", "unresolved", "unchecked", or from a
  time-integration check "subharmonic", "non-periodic"), ``bdf_periods`` and
  ``bdf_periodic`` (mesh periods a BDF run integrated, 0 if none, and whether it reached a
  periodic state);
* attrs ``method``, ``mesh_model``, ``torque_nm``, ``gyroscopic``, ``checks``.

``force_max``, ``force_rms``, ``dte_max`` and ``dynamic_factor`` are evaluated from the time
samples (all orders), so they stay exact when separation makes the force non-smooth.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from herringbone.results.labels import mesh_for
from herringbone.results.response import ResponseResult, response_dataset


class NtvResult(ResponseResult):
    """A nonlinear time-varying response; ``.to_json_dict()`` adds separation and method."""

    def to_json_dict(self) -> dict:
        out = super().to_json_dict()
        ds = self.dataset
        out["separation"] = ds["separation"].values.astype(bool).tolist()
        out["method"] = str(ds.attrs.get("method", ""))
        out["mesh_model"] = str(ds.attrs.get("mesh_model", ""))
        out["torque_nm"] = float(ds.attrs.get("torque_nm", np.nan))
        out["fallback"] = ds["fallback"].values.astype(bool).tolist()
        out["converged"] = ds["converged"].values.astype(bool).tolist()
        out["iterations"] = ds["iterations"].values.astype(int).tolist()
        out.update(self.point_flags())
        return out

    def point_flags(self) -> dict:
        """Per-point stability, harmonic-count, regime and BDF periodicity (JSON-safe)."""
        ds = self.dataset
        if "regime" not in ds:
            return {}
        checked = ds["checked"].values.astype(bool)
        ran = ds["bdf_periods"].values > 0

        def where(mask, values):
            return [v if m else None for v, m in zip(values, mask, strict=True)]

        extra = {}
        if "regime_period" in ds:  # time-integration regime checks ran
            ti = ds["regime_period"].values >= 0
            extra = {
                "regime_period": where(ti, ds["regime_period"].values.astype(int).tolist()),
                "off_order_fraction": where(ti, [float(v) if np.isfinite(v) else None
                                                 for v in ds["off_order_fraction"].values]),
                "hb_force_max_n": ds["hb_force_max"].values.tolist(),
            }
        return extra | {
            "regime": [str(r) for r in ds["regime"].values],
            "stable": where(checked, ds["stable"].values.astype(bool).tolist()),
            "max_multiplier": where(checked, [float(v) for v in ds["max_multiplier"].values]),
            "bifurcation": where(checked, [str(b) for b in ds["bifurcation"].values]),
            "harmonics": where(checked, ds["harmonics"].values.astype(int).tolist()),
            "harmonics_adequate": where(checked,
                                        ds["harmonics_adequate"].values.astype(bool).tolist()),
            "bdf_periodic": where(ran, ds["bdf_periodic"].values.astype(bool).tolist()),
            "bdf_periods": ds["bdf_periods"].values.astype(int).tolist(),
        }

    def flagged(self):
        """Boolean mask (mesh_frequency,): points whose number is not a periodic steady state
        to use: unstable or under-resolved HB (``unresolved``), BDF without a periodic state,
        or a subharmonic / non-periodic regime. ``unchecked`` points (full contact, not
        checked) are not flagged."""
        ds = self.dataset
        if "regime" not in ds:
            return np.zeros(ds["mesh_frequency"].size, dtype=bool)
        return np.isin(ds["regime"].values.astype(str),
                       ("unresolved", "subharmonic", "non-periodic"))

    def to_csv(self) -> str:
        """Long table: the response columns plus ``separation``."""
        lines = super().to_csv().splitlines()
        ds = self.dataset
        sep = ds["separation"].values.astype(bool).ravel()
        n_mesh = ds["mesh"].size
        if "regime" not in ds:
            out = [lines[0] + ",separation"]
            out += [f"{line},{int(s)}" for line, s in zip(lines[1:], sep, strict=True)]
            return "\n".join(out) + "\n"
        point = [f"{r},{int(st)},{mu:.6g},{b},{int(p)},{int(ok)}" for r, st, mu, b, p, ok in zip(
            ds["regime"].values, ds["stable"].values, ds["max_multiplier"].values,
            ds["bifurcation"].values, ds["bdf_periods"].values, ds["bdf_periodic"].values,
            strict=True)]
        out = [lines[0] + ",separation,regime,stable,max_multiplier,bifurcation,bdf_periods,"
               "bdf_periodic"]
        out += [f"{line},{int(s)},{point[k // n_mesh]}"
                for k, (line, s) in enumerate(zip(lines[1:], sep, strict=True))]
        return "\n".join(out) + "\n"

    def time_history(self, mesh_frequency_hz: float, mesh: str = "sp1L"):
        """Mesh force over one period at the sweep point nearest ``mesh_frequency_hz``.

        Returns
        -------
        frequency : float
            The sweep frequency used, Hz.
        cycle : ndarray, shape (time,)
            Mesh cycles in [0, 1).
        force : ndarray, shape (time,)
            Total mesh force, N.
        """
        ds = self.dataset
        i = int(np.argmin(np.abs(ds["mesh_frequency"].values - mesh_frequency_hz)))
        point = ds.isel(mesh_frequency=i)
        return (float(point["mesh_frequency"]), point["cycle"].values,
                point["mesh_force_time"].sel(mesh=mesh_for(ds["mesh"].values, mesh)).values)

    def table(self) -> str:
        """Plain-text summary per mesh frequency: the largest dynamic force and which mesh
        carries it, the largest RMS force and dynamic factor, and the meshes that separate.

        Column names are those of ``herringbone response`` (``max F (N)``, ``max K_D``,
        ``max F_rms (N)``).
        """
        ds = self.dataset
        flags = "regime" in ds
        meshes = [str(m) for m in ds["mesh"].values]
        load = ds.attrs.get("static_mesh_load_n", float("nan"))
        head = (f"{'f_m (Hz)':>9} {'max F (N)':>10} {'mesh':<6} {'max F_rms (N)':>14} "
                f"{'max K_D':>8}")
        if flags:
            head += f" {'regime':>12} {'|mu|max':>8} {'BDF periods':>16}"
        rows = [
            f"{ds.attrs.get('gear_set', '')}: NTV mesh model {ds.attrs.get('mesh_model')}, "
            f"method {ds.attrs.get('method')}, torque {ds.attrs.get('torque_nm'):g} N m, "
            f"stagger {ds.attrs.get('stagger_deg', float('nan')):g} deg",
            f"static mesh load W = {load:.1f} N; K_D = 1 + max|F| / W; separated meshes: "
            "teeth lose contact somewhere in the period",
            "",
            head + "  separated meshes",
        ]
        for i, f in enumerate(ds["mesh_frequency"].values):
            fm = ds["force_max"].values[i]
            j = int(np.argmax(fm))
            sep = [m for m, s in zip(meshes, ds["separation"].values[i], strict=True) if s]
            line = (f"{f:9.1f} {fm[j]:10.1f} {meshes[j]:<6} "
                    f"{ds['force_rms'].values[i].max():14.1f} "
                    f"{ds['dynamic_factor'].values[i].max():8.3f}")
            if flags:
                mu = ds["max_multiplier"].values[i]
                n = int(ds["bdf_periods"].values[i])
                bdf = (f"{n} ({'periodic' if ds['bdf_periodic'].values[i] else 'not periodic'})"
                       if n else "-")
                line += (f" {str(ds['regime'].values[i]):>12} "
                         f"{'-' if np.isnan(mu) else f'{mu:.3f}':>8} {bdf:>16}")
            rows.append(line + f"  {' '.join(sep) or '-'}")
        if flags and self.flagged().any():
            rows.append("# regime 'unresolved': unstable or under-resolved harmonic-balance "
                        "point (or BDF without a periodic state); see docs/nonlinear.md")
        return "\n".join(rows)


def ntv_dataset(model, f, arrays: dict, static_load: float, springs=(), *, fallback, converged,
                iterations, n_history: int, attrs: dict) -> xr.Dataset:
    """The NTV layout (module docstring) from per-frequency arrays.

    Parameters
    ----------
    model : herringbone.model.assembly.Model
    f : ndarray, shape (mesh_frequency,)
    arrays : dict
        ``spectra`` and ``deflection_harmonics`` (mesh_frequency, order 0..n, mesh) complex;
        ``force_max``, ``force_rms``, ``dte_max``, ``separation``, ``min_deflection``,
        ``mesh_force_mean`` (mesh_frequency, mesh); ``mesh_force_time`` (mesh_frequency,
        cycle, mesh); ``element_max`` (mesh_frequency, component) or None.
    static_load : float
        Mean static mesh load, N (the dynamic factor is ``1 + force_max / static_load``).
    springs : sequence of LinearSpring
        The element springs behind ``element_max``.
    fallback, converged, iterations : array_like, shape (mesh_frequency,)
    n_history : int
        Time samples per mesh cycle in ``mesh_force_time``.
    attrs : dict
    """
    spectra = arrays["spectra"]
    n = spectra.shape[1] - 1
    ds = response_dataset(
        model, f, np.arange(1, n + 1), mesh_force=spectra[:, 1:],
        mesh_deflection=arrays["deflection_harmonics"][:, 1:], static_load=static_load,
        attrs=attrs,
    )
    dims = ("mesh_frequency", "mesh")
    for name in ("force_max", "force_rms", "dte_max"):
        ds[name] = (dims, arrays[name], ds[name].attrs)
    ds["dynamic_factor"] = (dims, 1.0 + ds["force_max"].values / static_load)
    ds["separation"] = (dims, arrays["separation"])
    ds["min_deflection"] = (dims, arrays["min_deflection"], {"units": "m"})
    ds["mesh_force_mean"] = (dims, arrays["mesh_force_mean"], {"units": "N"})
    if springs:
        # Dynamic element forces, max_t |g - mean g| per component (LTI: max_t |g_dyn|).
        from herringbone.model.element_layout import element_layout
        from herringbone.results.element_force import PEAK_BOUND, add_element_forces

        ds = add_element_forces(ds, element_layout(model, springs), arrays["element_max"],
                                arrays.get("element_static"), peak_rule=PEAK_BOUND)
    ds = ds.assign_coords(order=np.arange(n + 1), cycle=np.arange(n_history) / n_history)
    ds["spectrum"] = (("mesh_frequency", "order", "mesh"), np.abs(spectra),
                      {"units": "N", "long_name": "mesh force amplitude by mesh order"})
    ds["mesh_force_time"] = (("mesh_frequency", "cycle", "mesh"), arrays["mesh_force_time"],
                             {"units": "N"})
    ds["fallback"] = ("mesh_frequency", np.asarray(fallback, dtype=bool))
    ds["converged"] = ("mesh_frequency", np.asarray(converged, dtype=bool))
    ds["iterations"] = ("mesh_frequency", np.asarray(iterations, dtype=int),
                        {"long_name": "Newton iterations (hb) or mesh periods (bdf)"})
    return ds

