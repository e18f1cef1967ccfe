"""Checks of a study's parameters at load, before any case is built.

Refused here in one line naming the parameter (``parameters[i] (its path or name).field``),
not case by case: a list index the base gear set does not have (``errors.planets.5.runout``
with four planet tables), a planet number beyond the planet count, a value that is not finite
(NaN, inf), a negative tolerance or standard deviation, and a tolerance band the varied field
itself finds implausible (``"25 m"`` for a pin-hole deviation), and a band whose ends the
varied field refuses (``nominal`` +- ``tolerance`` of a uniform or normal draw, ``low`` and
``high``, ``nominal`` +- 3 ``std``: a runout of 0 +- 10 um, which is negative for half the
draws, or a pin error band past the normal module), which would fail its cases one by one.
"""

from __future__ import annotations

import math

from herringbone.config.io import parse_gear_set
from herringbone.config.overrides import apply_overrides
from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError

_NUMERIC = ("start", "stop", "nominal", "tolerance", "std", "low", "high")
_BAND = ("nominal", "tolerance", "std", "low", "high")
_PLAUSIBILITY = "outside the plausible range"


def parameter_field(i: int, parameter, attr: str) -> str:
    """``parameters[i] (path or name).attr``: the study-file location and the parameter."""
    return f"parameters[{i}] ({parameter.label}).{attr}"


def _si(value, field: str) -> float:
    """Number (SI) or unit string to an SI float, whatever its dimension."""
    if isinstance(value, bool):
        raise ConfigError(field, f"expected a number or a quantity, got {value!r}")
    if isinstance(value, int | float):
        return float(value)
    from herringbone.units import registry

    try:
        q = registry().Quantity(str(value).strip())
        return float(q.to_base_units().magnitude)
    except Exception:  # pint raises several parser errors; all mean "not a quantity"
        raise ConfigError(field, f"cannot parse {value!r} as a quantity") from None


def _finite(i, p) -> None:
    for attr in _NUMERIC:
        value = getattr(p, attr)
        if value is None:
            continue
        field = parameter_field(i, p, attr)
        if not math.isfinite(_si(value, field)):
            raise ConfigError(field, f"must be finite, got {value!r}")
    for n, value in enumerate(p.values or []):
        items = value if isinstance(value, list) else [value]
        for item in items:
            if isinstance(item, float) and not math.isfinite(item):
                raise ConfigError(parameter_field(i, p, f"values[{n}]"),
                                  f"must be finite, got {item!r}")


def _signs(i, p) -> None:
    for attr in ("tolerance", "std"):
        value = getattr(p, attr)
        if value is not None and _si(value, parameter_field(i, p, attr)) < 0:
            raise ConfigError(parameter_field(i, p, attr), f"must be >= 0, got {value!r}")


def _indices(i, p, base: dict) -> None:
    for path in p.all_paths:
        try:
            apply_overrides(base, {path: 0})
        except ConfigError as exc:
            raise ConfigError(parameter_field(i, p, "path"), exc.problem) from None


def _planet_numbers(i, p, base_set: GearSet, counts: list[int]) -> None:
    """Values of ``errors.planets.K.planet`` must name one of the planets."""
    count = max([base_set.planets.count, *counts])
    for path in p.all_paths:
        parts = path.split(".")
        if parts[:2] != ["errors", "planets"] or parts[-1] != "planet":
            continue
        if p.values is not None:
            j = p.all_paths.index(path)
            values = [v[j] if p.paths is not None else v for v in p.values]
        else:
            values = [p.start, p.stop, p.low, p.high, p.nominal]
        for v in values:
            if v is None:
                continue
            number = _si(v, parameter_field(i, p, "values"))
            if not (number == int(number) and 1 <= number <= count):
                raise ConfigError(parameter_field(i, p, "values"),
                                  f"{path}: planet {v!r} is not one of the {count} planets")


def _bands(i, p, base: dict) -> None:
    """Each band value put in the varied field: the field's plausibility judges it."""
    if p.path is None or not p.random:
        return
    for attr in _BAND:
        value = getattr(p, attr)
        if value is None:
            continue
        number = _si(value, parameter_field(i, p, attr))
        probe = value if isinstance(value, str) else abs(number)
        try:
            parse_gear_set(apply_overrides(base, {p.path: probe}))
        except ConfigError as exc:
            if _PLAUSIBILITY in exc.problem:
                raise ConfigError(parameter_field(i, p, attr),
                                  f"{value!r} for {p.path}: {exc.problem}") from None


def _base_value(base_set: GearSet, path: str):
    """The base gear set's value at ``path`` (SI float), or None (unset, not a number)."""
    current = base_set
    for segment in path.split("."):
        if isinstance(current, list):
            index = int(segment)
            current = current[index] if index < len(current) else None
        else:
            current = getattr(current, segment, None)
        if current is None:
            return None
    if isinstance(current, bool) or not isinstance(current, int | float):
        return None
    return float(current)


def _band_ends(i, p, base_set: GearSet) -> list[tuple[str, str, float]]:
    """(attr, which end, SI value) of the ends of a random parameter's band."""
    if p.distribution == "uniform" and p.low is not None and p.high is not None:
        return [("low", "low", _si(p.low, parameter_field(i, p, "low"))),
                ("high", "high", _si(p.high, parameter_field(i, p, "high")))]
    if p.nominal is not None:
        nominal = _si(p.nominal, parameter_field(i, p, "nominal"))
    else:
        nominal = _base_value(base_set, p.path)
        if not isinstance(nominal, float):
            return []  # refused by the schema's nominal check
    if p.tolerance is not None and (p.distribution == "uniform" or p.std is None):
        width = abs(_si(p.tolerance, parameter_field(i, p, "tolerance")))
        attr, what = "tolerance", "tolerance"
    elif p.std is not None:
        width = 3 * abs(_si(p.std, parameter_field(i, p, "std")))
        attr, what = "std", "3 std"
    else:
        return []
    return [(attr, f"nominal - {what}", nominal - width),
            (attr, f"nominal + {what}", nominal + width)]


def _band_range(i, p, base: dict, base_set: GearSet) -> None:
    """The band's ends put in the varied field: its own checks (range, module) judge them."""
    if p.path is None or not p.random:
        return
    for attr, which, value in _band_ends(i, p, base_set):
        try:
            parse_gear_set(apply_overrides(base, {p.path: value}))
        except ConfigError as exc:
            if exc.field == p.path or exc.problem.startswith(f"{p.path} "):
                raise ConfigError(parameter_field(i, p, attr),
                                  f"the band end {which} = {value:.6g} (SI) is refused for "
                                  f"{p.path}: {exc.problem}") from None


def check_analyses(study) -> None:
    """Refuse, in one line, an ``[analyses.load_sharing]`` or ``[analyses.error_response]``
    torque or angle that every case would fail on (non-finite, wrong unit, implausible, a
    torque <= 0).

    Raises
    ------
    ConfigError
    """
    from herringbone.units import to_si

    for name in ("load_sharing", "error_response"):
        spec = getattr(study.analyses, name)
        if spec is None:
            continue
        if spec.torque is not None:
            field = f"analyses.{name}.torque"
            torque = to_si(spec.torque, "torque", field)
            if not torque > 0:
                raise ConfigError(field, f"the input torque must be > 0 N m, got {spec.torque!r}")
        if name == "load_sharing":
            to_si(spec.angle, "angle", f"analyses.{name}.angle")


def check_parameters(study, base_set: GearSet) -> None:
    """Refuse bad study parameters in one line (see the module docstring).

    Raises
    ------
    ConfigError
    """
    base = study.base_data()
    counts = []
    for p in study.parameters:
        if "planets.count" in p.all_paths and p.values is not None:
            j = p.all_paths.index("planets.count")
            counts += [int(v[j] if p.paths is not None else v) for v in p.values
                       if isinstance(v[j] if p.paths is not None else v, int | float)]
        elif p.path == "planets.count" and p.stop is not None:
            counts += [int(_si(p.start, "start")), int(_si(p.stop, "stop"))]
    for i, p in enumerate(study.parameters):
        _finite(i, p)
        _signs(i, p)
        _indices(i, p, base)
        _planet_numbers(i, p, base_set, counts)
        _bands(i, p, base)
        _band_range(i, p, base, base_set)
