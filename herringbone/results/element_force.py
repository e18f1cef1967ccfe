"""Planet-bearing and support forces as one labelled variable, and the views a person reads.

Dataset layout (:func:`add_element_forces`), dims ``element`` (``support sun``, ``bearing p1 L``
...) and ``component`` (``F_1``, ``F_2``, ``F_z``, ``M_1``, ``M_2``, ``M_z``: see
:mod:`herringbone.model.element_layout` for the frame of each element):

* ``element_force`` (mesh_frequency, element, component): dynamic amplitude
  ``max_t |g(t)|`` over one mesh period (the static part excluded), N or N m;
* ``element_force_static`` (element, component): the static load under the operating torque
  (signed, deflated static stiffness ``K + M R R^T M``);
* ``element_force_peak`` (mesh_frequency, element, component): the peak load
  ``max_t |g_s + g(t)|`` (exact for the linear analyses; ``|g_s| + max_t |g(t)|``, its upper
  bound, for the time-varying ones: attribute ``peak_rule``);
* coordinates ``component_name`` (element, component) (``F_x`` / ``F_r`` ...), ``frame``
  (element) and ``component_units`` (component).

NaN marks a component the element has no spring for. Files written before this layout held
one ``<spring label>_force_max`` variable per spring (``planet1.L.bearing.translational``
...); they still load as they are, and :func:`legacy_element_forces` gives the new layout
under those names.
"""

from __future__ import annotations

import math

import numpy as np

from herringbone.model.element_layout import COMPONENT_UNITS, COMPONENTS, ElementLayout

ROUND_OFF = 1e-9  # values below this fraction of the largest of their units are round-off
PEAK_EXACT = "max_t |static + dynamic| over a mesh period"
PEAK_BOUND = "|static| + max_t |dynamic| (upper bound of the peak)"
_GROUP_SLOTS = {"translational": (0, 1), "axial": (2,), "tilting": (3, 4), "torsional": (5,)}


def add_element_forces(ds, layout: ElementLayout, dynamic: np.ndarray, static=None, peak=None,
                       peak_rule: str = PEAK_EXACT):
    """``ds`` with the element-force variables and coordinates.

    Parameters
    ----------
    ds : xarray.Dataset
        With a ``mesh_frequency`` dimension.
    layout : ElementLayout
    dynamic : ndarray, shape (mesh_frequency, row)
        Dynamic amplitudes per stacked operator row.
    static : ndarray, shape (row,), optional
        Static loads (signed); without them no static or peak variables are written.
    peak : ndarray, shape (mesh_frequency, row), optional
        Peak loads; default ``|static| + dynamic`` (``peak_rule`` should then say so).
    """
    dims = ("mesh_frequency", "element", "component")
    ds = ds.assign_coords(
        element=list(layout.names), component=list(COMPONENTS),
        component_name=(("element", "component"), layout.component_names()),
        frame=("element", list(layout.frames)),
        component_units=("component", list(COMPONENT_UNITS)),
    )
    ds["element_force"] = (dims, layout.scatter(dynamic), {
        "units": "N (F_*), N m (M_*)",
        "long_name": "dynamic element force amplitude, max over a mesh period"})
    if static is not None:
        static = np.asarray(static, dtype=float)
        ds["element_force_static"] = (("element", "component"), layout.scatter(static), {
            "units": "N (F_*), N m (M_*)",
            "long_name": "static element load under the operating torque (signed)"})
        if peak is None:
            peak = np.abs(static) + dynamic
        ds["element_force_peak"] = (dims, layout.scatter(peak), {
            "units": "N (F_*), N m (M_*)", "long_name": "peak element load",
            "peak_rule": peak_rule})
    return ds


def _largest(ds) -> np.ndarray:
    """Largest |static| or dynamic value per element and component, shape (element, component)."""
    with np.errstate(all="ignore"):
        out = np.nanmax(np.abs(ds["element_force"].values), axis=0, initial=0.0)
        if "element_force_static" in ds:
            out = np.fmax(out, np.abs(ds["element_force_static"].values))
    return out


def _scale(ds) -> np.ndarray:
    """Per component: the largest value among components of the same units (N or N m)."""
    largest = _largest(ds)
    units = np.asarray(ds["component_units"].values).astype(str)
    out = np.zeros(units.size)
    for u in set(units):
        same = units == u
        out[same] = np.nanmax(largest[:, same], initial=0.0)
    return out


def _present(ds):
    """(element index, component index) pairs that have a spring and are not round-off.

    A component whose static and dynamic values all lie below :data:`ROUND_OFF` times the
    largest value of the same units (e.g. the axial support force of a spur set, ~1e-9 N
    beside 1e4 N) is zero by symmetry and left out.
    """
    largest, scale = _largest(ds), _scale(ds)
    values = ds["element_force"].values
    return [(e, c) for e in range(values.shape[1]) for c in range(values.shape[2])
            if np.isfinite(values[:, e, c]).any() and largest[e, c] > ROUND_OFF * scale[c]]


def _clean(value: float, scale: float) -> float:
    """``value``, or 0.0 where it is round-off against ``scale`` (:data:`ROUND_OFF`)."""
    return 0.0 if abs(value) <= ROUND_OFF * scale else float(value)


def element_force_rows(ds) -> list[dict]:
    """One summary row per element and component over the sweep (JSON keys below).

    Components that are round-off throughout are left out and round-off static loads are
    0 (:data:`ROUND_OFF`, relative to the largest value of the same units).

    ``element``, ``component`` (the name in the element's frame, e.g. ``F_r``), ``units``,
    ``static`` (signed static load; None without it), ``dynamic_max`` (largest dynamic
    amplitude), ``at_mesh_frequency_hz`` (where it peaks; None where the dynamic amplitude is
    round-off throughout), ``peak_max`` (largest peak load,
    None without a static load) and ``peak_at_mesh_frequency_hz``.
    """
    f = ds["mesh_frequency"].values
    dyn = ds["element_force"].values
    names = ds["component_name"].values
    units = ds["component_units"].values
    static = ds["element_force_static"].values if "element_force_static" in ds else None
    peak = ds["element_force_peak"].values if "element_force_peak" in ds else None
    rows = []
    scale = _scale(ds)
    for e, c in _present(ds):
        i = int(np.nanargmax(dyn[:, e, c]))
        row = {"element": str(ds["element"].values[e]), "component": str(names[e, c]),
               "units": str(units[c]),
               "static": None if static is None else _finite(_clean(static[e, c], scale[c])),
               "dynamic_max": _finite(_clean(dyn[i, e, c], scale[c])),
               "at_mesh_frequency_hz": float(f[i]),
               "peak_max": None, "peak_at_mesh_frequency_hz": None}
        if peak is not None:
            j = int(np.nanargmax(peak[:, e, c]))
            row["peak_max"] = _finite(_clean(peak[j, e, c], scale[c]))
            row["peak_at_mesh_frequency_hz"] = float(f[j])
        if row["dynamic_max"] == 0:  # round-off throughout: no frequency where it peaks
            row["at_mesh_frequency_hz"] = None
        rows.append(row)
    return rows


def _finite(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def _num(value, width: int, spec: str = ".4g") -> str:
    return f"{'-':>{width}}" if value is None else f"{value:>{width}{spec}}"


def element_force_table(ds) -> str:
    """The table of :func:`element_force_rows`: static, dynamic and peak loads."""
    peak = ds.get("element_force_peak")
    rule = "-" if peak is None else peak.attrs.get("peak_rule", "")
    torque = ds.attrs.get("torque_nm", float("nan"))
    lines = [
        f"{ds.attrs.get('gear_set', '')}: planet-bearing and support loads, "
        f"{ds.attrs.get('analysis', '')}, torque {torque:g} N m",
        "static: under the operating torque; dynamic: largest amplitude over the sweep; "
        f"peak: {rule}",
        *(["note: a negative torque loads the drive flanks as |T| does (the static loads "
           "are those of the meshes in contact)"] if torque < 0 else []),
        "components: F_x, F_y, M_x, M_y fixed axes; F_r, F_t, M_r, M_t radial/tangential "
        "(planet bearings, ring supports)",
        "",
        f"{'element':<16} {'comp':<4} {'units':<5} {'static':>11} {'dynamic':>11} "
        f"{'at f_m (Hz)':>12} {'peak':>11} {'at f_m (Hz)':>12}",
    ]
    for r in element_force_rows(ds):
        lines.append(
            f"{r['element']:<16} {r['component']:<4} {r['units']:<5} {_num(r['static'], 11)} "
            f"{_num(r['dynamic_max'], 11)} {_num(r['at_mesh_frequency_hz'], 12, '.1f')} "
            f"{_num(r['peak_max'], 11)} "
            f"{_num(r['peak_at_mesh_frequency_hz'], 12, '.1f')}"
        )
    return "\n".join(lines) + "\n"


def element_force_csv(ds) -> str:
    """Long table: one row per (mesh frequency, element, component)."""
    f = ds["mesh_frequency"].values
    dyn = ds["element_force"].values
    static = ds["element_force_static"].values if "element_force_static" in ds else None
    peak = ds["element_force_peak"].values if "element_force_peak" in ds else None
    names = ds["component_name"].values
    units = ds["component_units"].values
    lines = ["mesh_frequency_hz,element,component,units,static,dynamic,peak"]
    scale = _scale(ds)
    elements = [str(e) for e in ds["element"].values]
    for e, c in _present(ds):
        s = "" if static is None else f"{_clean(static[e, c], scale[c]) + 0.0:.6g}"
        head = f"{elements[e]},{names[e, c]},{units[c]},{s}"
        for i, fi in enumerate(f):
            p = "" if peak is None else f"{peak[i, e, c]:.6g}"
            lines.append(f"{fi:.6g},{head},{dyn[i, e, c]:.6g},{p}")
    return "\n".join(lines) + "\n"


def element_force_json(ds) -> dict:
    """``{"metadata", "mesh_frequency_hz", "rows"}``: :func:`element_force_rows` as ``rows``."""
    from herringbone.results.metadata import metadata_of

    return {"metadata": metadata_of(ds), "mesh_frequency_hz": ds["mesh_frequency"].values.tolist(),
            "rows": element_force_rows(ds)}


def legacy_element_forces(ds) -> dict[str, np.ndarray]:
    """The dynamic amplitudes under the former per-spring names, ``{label}_force_max``.

    ``planet1.L.bearing.translational_force_max`` (mesh_frequency, 2) ...; rigid supports and
    planet bearings only (an elastic ring's per-node supports had no per-node names).
    """
    out = {}
    values = ds["element_force"].values
    for e, element in enumerate(ds["element"].values):
        kind, who, *side = str(element).split(" ")
        if kind == "support" and not side:
            prefix = f"{who}.support"
        elif kind == "bearing":
            prefix = ".".join([f"planet{who[1:]}", *side, "bearing"])
        else:
            continue
        for group, slots in _GROUP_SLOTS.items():
            block = values[:, e, list(slots)]
            if np.isfinite(block).all():
                out[f"{prefix}.{group}_force_max"] = block
    return out
