"""Checks of a study's parameters at load, before any case is built.

Refused here in one line naming the parameter (``parameters[i] (its path or name).field``),
not case by case: a list index the base gear set does not have (``errors.planets.5.runout``
with four planet tables), a planet number beyond the planet count, a value that is not finite
(NaN, inf), a negative tolerance or standard deviation, and a tolerance band the varied field
itself finds implausible (``"25 m"`` for a pin-hole deviation).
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
