"""What produced a result, the same keys in every dataset's attributes, JSON and netCDF.

Every analysis stores :func:`run_metadata` in its dataset's ``attrs``; netCDF files carry them
as global attributes and every ``--format json`` document as its ``"metadata"`` object
(:func:`metadata_of`). Keys (units in the name where there is one):

``herringbone_version``, ``gear_set`` (name), ``kind`` (double-helical, single-helical, spur),
``planets`` (count), ``analysis``, ``method``, ``stagger_deg`` (left-right stagger used),
``torque_nm`` (input torque of the static load), ``input_member``, ``fixed_member``,
``speed`` (what the input speed is in this analysis, in words), ``damping`` (in words, with
its coefficients).
"""

from __future__ import annotations

import math

METADATA_KEYS = (
    "herringbone_version",
    "gear_set",
    "kind",
    "planets",
    "analysis",
    "method",
    "stagger_deg",
    "torque_nm",
    "input_member",
    "fixed_member",
    "speed",
    "damping",
)


def damping_text(damping) -> str:
    """``C = a K + b M, a = 1e-06 s, b = 50 1/s`` or ``modal, zeta = 0.02``."""
    if damping.model == "modal":
        return f"modal, zeta = {damping.ratio:g}"
    return (f"proportional C = a K + b M, a = {damping.stiffness_coefficient:g} s, "
            f"b = {damping.mass_coefficient:g} 1/s")


def run_metadata(model, *, analysis: str, method: str = "", stagger: float | None = None,
                 torque: float | None = None, speed: str = "", damping: str | None = None,
                 ) -> dict:
    """The metadata attributes of a result of ``model``.

    Parameters
    ----------
    model : herringbone.model.assembly.Model or GearSet
        The model (or only its gear set, for analyses that need no model).
    analysis : str
        E.g. ``"linear time-invariant"``.
    method : str
        Solver (``"modal"``, ``"direct"``, ``"hb"``, ``"bdf"``, ``"eigen"`` ...).
    stagger : float, optional
        Stagger used, rad (default: the gear set's).
    torque : float, optional
        Input torque, N m (default: the gear set's operating torque).
    speed : str
        The input speed of the analysis in words.
    damping : str, optional
        Damping in words (default: the gear set's, :func:`damping_text`).

    Returns
    -------
    dict
        :data:`METADATA_KEYS` -> str, int or float (netCDF- and JSON-safe).
    """
    from herringbone import __version__

    gear_set = getattr(model, "gear_set", model)
    used_stagger = gear_set.excitation.stagger if stagger is None else stagger
    used_torque = gear_set.operating.input_torque if torque is None else torque
    return {
        "herringbone_version": __version__,
        "gear_set": gear_set.name,
        "kind": gear_set.kind,
        "planets": int(gear_set.planets.count),
        "analysis": analysis,
        "method": method,
        "stagger_deg": float(math.degrees(used_stagger)),
        "torque_nm": float(used_torque),
        "input_member": gear_set.operating.input_member,
        "fixed_member": gear_set.operating.fixed_member,
        "speed": speed,
        "damping": damping_text(gear_set.damping) if damping is None else damping,
    }


def metadata_of(ds) -> dict:
    """The metadata attributes of a dataset as a JSON-safe dict (missing keys left out)."""
    out = {}
    for key in METADATA_KEYS:
        if key not in ds.attrs:
            continue
        value = ds.attrs[key]
        if hasattr(value, "item"):  # numpy scalars from netCDF
            value = value.item()
        if isinstance(value, float) and not math.isfinite(value):
            value = None
        out[key] = value
    return out
