"""Numeric gear-set parameters by dotted path: list, read (given or derived) and replace.

Shared by the frequency sensitivities and the calibration. A path is a TOML key path such as
``sun.support.axial`` or ``meshes.sun_planet_stiffness``; values are SI floats. A field left
unset (``None``: derived) reads as the value the model derives for it, so it can be varied
like a given one: member mass and inertias, the planet bearing's tangential stiffness and the
mean mesh stiffnesses (ISO 6336-1).
"""

from __future__ import annotations

from typing import Any

from herringbone.config.io import parse_gear_set
from herringbone.config.overrides import apply_overrides
from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError

# Sections that do not enter the mass and stiffness matrices (modal analysis): left out of
# the default parameter list.
NON_MODAL_SECTIONS = ("excitation", "damping", "operating", "planets")
MEMBERS = ("sun", "planet", "ring", "carrier")


def _leaves(data: dict, prefix: str = ""):
    for key, value in data.items():
        path = f"{prefix}.{key}" if prefix else key
        if isinstance(value, dict):
            yield from _leaves(value, path)
        else:
            yield path, value


def numeric_parameters(gear_set: GearSet, include_zero: bool = False) -> list[str]:
    """Dotted paths of the given real-valued fields that enter ``M`` and ``K``.

    Integer fields (tooth and planet counts) are not continuous parameters; fields at zero
    are left out unless ``include_zero`` (a relative step from zero has no scale).
    """
    out = []
    for path, value in _leaves(gear_set.model_dump()):
        if path.split(".")[0] in NON_MODAL_SECTIONS:
            continue
        if isinstance(value, bool) or not isinstance(value, float):
            continue
        if value == 0.0 and not include_zero:
            continue
        out.append(path)
    return out


def _lookup(gear_set: GearSet, path: str) -> Any:
    node: Any = gear_set
    for key in path.split("."):
        if not hasattr(node, key) or isinstance(node, (int, float, str)):
            raise ConfigError(path, "no such gear-set field")
        node = getattr(node, key)
    return node


def parameter_value(gear_set: GearSet, path: str) -> float:
    """SI value of ``path``: the given one, else the one the model derives.

    Raises
    ------
    ConfigError
        The path is not a numeric field, or it is unset and not derivable.
    """
    value = _lookup(gear_set, path)
    if value is None:
        value = _derived(gear_set, path)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(path, "is not a numeric field")
    if isinstance(value, int):
        raise ConfigError(path, "is an integer field (a count), not a continuous parameter")
    return float(value)


def _derived(gear_set: GearSet, path: str) -> float:
    from herringbone.geometry import compute_geometry

    geometry = compute_geometry(gear_set)
    keys = path.split(".")
    if len(keys) == 2 and keys[0] in MEMBERS and keys[1] in (
        "mass", "polar_inertia", "diametral_inertia"
    ):
        return _member_total(gear_set, geometry, keys[0], keys[1])
    if path == "planet.bearing.tangential":
        return gear_set.planet.bearing.radial
    if path in ("meshes.sun_planet_stiffness", "meshes.ring_planet_stiffness"):
        from herringbone.model.stiffness import mean_mesh_stiffness

        k_sp, k_rp = mean_mesh_stiffness(gear_set, geometry)
        return float(k_sp if path.endswith("sun_planet_stiffness") else k_rp)
    raise ConfigError(path, "is not set and has no derived value to start from; give it")


def _member_total(gear_set: GearSet, geometry, member: str, quantity: str) -> float:
    """Total mass or inertia of a member as the model builds it (sides + connecting)."""
    from herringbone.model.mass_properties import member_parts

    parts = member_parts(gear_set, geometry, member)
    if parts.connecting is None:
        return {"mass": parts.side_mass, "polar_inertia": parts.side_polar_inertia,
                "diametral_inertia": parts.side_diametral_inertia}[quantity]
    rho = gear_set.material.density
    length = 2 * parts.half_length
    beam_mass = rho * parts.connecting.area * length
    if quantity == "mass":
        return 2 * parts.side_mass + beam_mass
    if quantity == "polar_inertia":
        return 2 * parts.side_polar_inertia + rho * parts.connecting.polar_moment * length
    beam_diam = rho * parts.connecting.second_moment * length + beam_mass * length**2 / 12
    return 2 * parts.side_diametral_inertia + beam_diam + 2 * parts.side_mass * (
        parts.half_length**2
    )


def with_values(gear_set: GearSet, values: dict[str, float]) -> GearSet:
    """A copy of ``gear_set`` with the SI ``values`` set at their dotted paths (validated)."""
    for path in values:
        _lookup(gear_set, path)  # the path exists
    data = apply_overrides(gear_set.model_dump(), {p: float(v) for p, v in values.items()})
    return parse_gear_set(data)


def parse_value(gear_set: GearSet, path: str, text: str, option: str) -> float:
    """SI value of ``text`` (``"200 N/um"``, ``"0.015"``) for the field at ``path``.

    Converted by the field's own unit type, so the units a config accepts are accepted here.
    """
    _lookup(gear_set, path)
    raw: Any = text.strip()
    try:
        raw = float(raw)
    except ValueError:
        pass
    data = apply_overrides(gear_set.model_dump(), {path: raw})
    try:
        parsed = parse_gear_set(data)
    except ConfigError as exc:
        raise ConfigError(option, f"{path} = {text!r}: {exc.problem}") from None
    return float(_lookup(parsed, path))


def parse_assignment(gear_set: GearSet, text: str, option: str) -> tuple[str, list[float]]:
    """``PATH=A:B[:C]`` (values with units, quoted as needed) to the path and SI values."""
    if "=" not in text:
        raise ConfigError(option, f"expected PATH=LOW:HIGH, got {text!r}")
    path, _, rest = text.partition("=")
    path = path.strip()
    if not path:
        raise ConfigError(option, f"the path before '=' is empty in {text!r}; expected "
                                  "PATH=LOW:HIGH with PATH a dotted config path such as "
                                  "sun.polar_inertia")
    _lookup(gear_set, path)
    parts = [p for p in rest.strip().strip("\"'").split(":")]
    if len(parts) < 2 or any(not p.strip() for p in parts):
        raise ConfigError(option, f"expected {path}=LOW:HIGH, got {text!r}")
    return path, parts
