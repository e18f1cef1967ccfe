"""Expand a study into cases: one dict of config-path overrides per case.

Grid parameters form a Cartesian product (first parameter slowest); random parameters add
``study.samples`` seeded draws per grid point. A case's overrides are applied to the base
gear set with :func:`herringbone.config.io.deep_merge` and validated by
:func:`herringbone.config.io.parse_gear_set`, so an invalid value fails that case with the
usual ``field: problem`` line.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from herringbone.config.io import parse_gear_set
from herringbone.config.overrides import apply_overrides  # noqa: F401  (re-exported)
from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError
from herringbone.study.schema import Parameter, Study, nominal_value


@dataclass(frozen=True)
class Case:
    """One point of a study.

    Attributes
    ----------
    id : int
        0-based position in the expansion (stable for a given study definition).
    overrides : dict
        Config path to value (a unit string or number as given; random draws in SI).
    coords : dict
        Coordinate name to display value (float in the parameter's display unit, or str).
    """

    id: int
    overrides: dict[str, Any]
    coords: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict:
        return {"id": self.id, "overrides": self.overrides, "coords": self.coords}

    @classmethod
    def from_json(cls, data: dict) -> Case:
        return cls(int(data["id"]), dict(data["overrides"]), dict(data["coords"]))


# -- units for display -------------------------------------------------------------------


def _quantity(value):
    """pint Quantity of a unit string, or None when it is not a quantity (a label)."""
    from herringbone.units import registry

    try:
        q = registry().Quantity(value.strip())
    except Exception:  # pint raises several parser errors; all mean "not a quantity"
        return None
    return q if hasattr(q, "to_base_units") else None


def to_si_any(value, field: str) -> float:
    """Number (SI) or unit string to an SI float, whatever its dimension."""
    if isinstance(value, bool):
        raise ConfigError(field, f"expected a number or a quantity, got {value!r}")
    if isinstance(value, int | float):
        return float(value)
    q = _quantity(str(value))
    if q is None:
        raise ConfigError(field, f"cannot parse {value!r} as a quantity")
    return float(q.to_base_units().magnitude)


_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*")


def _unit_of(values) -> str:
    """Unit of the first unit string among ``values``, as written ("" for plain numbers)."""
    for v in values:
        if isinstance(v, str):
            q = _quantity(v)
            if q is not None and not q.unitless:
                match = _NUMBER.match(v)
                written = v[match.end() :].strip() if match else ""
                return written if written and _quantity(f"1 {written}") is not None else (
                    f"{q.units:~}"
                )
    return ""


def display_value(value, unit: str):
    """A value as a coordinate: float in ``unit`` (SI when "") or the string itself."""
    from herringbone.units import registry

    if isinstance(value, bool):
        return str(value)
    if isinstance(value, int | float):
        if not unit:
            return float(value)
        si = registry().Quantity(1.0, unit).to_base_units().units
        return float(registry().Quantity(float(value), si).to(unit).magnitude)
    q = _quantity(str(value))
    if q is None:
        return str(value)
    try:
        return float((q.to(unit) if unit else q.to_base_units()).magnitude)
    except Exception:  # wrong dimension: left for the case's validation to report
        return str(value)


# -- axes --------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Axis:
    """One grid axis: a list of points, each (overrides, coords)."""

    points: list[tuple[dict, dict]]


def _grid_axis(p: Parameter, i: int) -> _Axis:
    where = f"parameters[{i}]"
    if p.values is not None:
        if p.paths is None:
            unit = p.unit if p.unit is not None else _unit_of(p.values)
            return _Axis([({p.path: v}, {p.label: display_value(v, unit)}) for v in p.values])
        units = [_unit_of([v[j] for v in p.values]) for j in range(len(p.paths))]
        points = []
        for n, v in enumerate(p.values):
            coords = {
                path: display_value(x, u) for path, x, u in zip(p.paths, v, units, strict=True)
            }
            coords[p.label] = p.labels[n] if p.labels else "/".join(str(x) for x in v)
            points.append((dict(zip(p.paths, v, strict=True)), coords))
        return _Axis(points)
    start, stop = to_si_any(p.start, f"{where}.start"), to_si_any(p.stop, f"{where}.stop")
    if p.scale == "log":
        if start <= 0 or stop <= 0:
            raise ConfigError(f"{where}.start", "a log range needs start and stop > 0")
        values = np.geomspace(start, stop, p.count)
    else:
        values = np.linspace(start, stop, p.count)
    if isinstance(p.start, int) and isinstance(p.stop, int) and np.all(values == np.round(values)):
        values = [int(v) for v in np.round(values)]  # integer fields (teeth, planets.count)
    else:
        values = [float(v) for v in values]
    unit = p.unit if p.unit is not None else _unit_of([p.start, p.stop])
    return _Axis([({p.path: v}, {p.label: display_value(v, unit)}) for v in values])


def _draws(study: Study, base: GearSet, total: int) -> list[tuple[Parameter, np.ndarray, str]]:
    """Seeded random draws (SI) of every random parameter, each of shape (total,)."""
    rng = np.random.default_rng(study.seed)
    out = []
    for i, p in enumerate(study.parameters):
        if not p.random:
            continue
        where = f"parameters[{i}]"
        nominal = (
            to_si_any(p.nominal, f"{where}.nominal")
            if p.nominal is not None
            else nominal_value(base, p.path)
        )
        if p.distribution == "uniform":
            if p.low is not None:
                low, high = to_si_any(p.low, f"{where}.low"), to_si_any(p.high, f"{where}.high")
            else:
                tol = to_si_any(p.tolerance, f"{where}.tolerance")
                low, high = nominal - abs(tol), nominal + abs(tol)
            if high < low:
                raise ConfigError(f"{where}.high", "must not be below low")
            values = rng.uniform(low, high, size=total)
        else:
            std = (
                to_si_any(p.std, f"{where}.std")
                if p.std is not None
                else to_si_any(p.tolerance, f"{where}.tolerance") / 3.0
            )
            if std < 0:
                from herringbone.study.checks import parameter_field

                attr = "std" if p.std is not None else "tolerance"
                raise ConfigError(parameter_field(i, p, attr), "must be >= 0")
            values = rng.normal(nominal, std, size=total)
        unit = p.unit if p.unit is not None else _unit_of([p.nominal, p.tolerance, p.std, p.low])
        out.append((p, values, unit))
    return out


def expand_cases(study: Study) -> list[Case]:
    """All cases of ``study``, in a deterministic order.

    Returns
    -------
    list of Case
        ``prod(len(grid axis)) * (samples or 1)`` cases.
    """
    from herringbone.limits import MAX_STUDY_CASES

    samples = study.samples or 1
    sizes = [len(p.values) if p.values is not None else p.count
             for p in study.parameters if not p.random]
    total = math.prod(sizes) * samples
    if total > MAX_STUDY_CASES:  # before any point is built
        raise ConfigError("parameters", f"the study has {total} cases; the limit is "
                                        f"{MAX_STUDY_CASES}")
    check_units(study)
    axes = [_grid_axis(p, i) for i, p in enumerate(study.parameters) if not p.random]
    points = list(itertools.product(*[a.points for a in axes]))
    draws = []
    if study.samples is not None:
        base = parse_gear_set(study.base_data(), study.base)
        draws = _draws(study, base, total)
    cases = []
    for n in range(total):
        overrides, coords = {}, {}
        for point in points[n // samples]:
            overrides.update(point[0])
            coords.update(point[1])
        if study.samples is not None:
            coords["sample"] = n % samples
        for p, values, unit in draws:
            overrides[p.path] = float(values[n])
            coords[p.label] = display_value(float(values[n]), unit)
        cases.append(Case(n, overrides, coords))
    return cases


_UNIT_PROBLEMS = ("has units of", "is not an angle", "has no unit", "unknown unit",
                  "cannot parse", "not a number with a unit", "small integer powers")


def check_units(study: Study) -> None:
    """Refuse range or distribution values whose units do not fit the field they vary.

    Each unit string of ``start``/``stop``/``nominal``/``low``/``high``/``tolerance``/``std``
    is put in its field of the base gear set and validated there, so the field's own kind
    (stiffness, angle, ...) judges the dimension: ``"1 kg"`` for a tilting stiffness fails
    here, once, instead of being read as 1 N m/rad.
    """
    base = None
    for i, p in enumerate(study.parameters):
        if p.path is None:
            continue
        for attr in ("start", "stop", "nominal", "low", "high", "tolerance", "std"):
            value = getattr(p, attr)
            if not isinstance(value, str):
                continue
            if base is None:
                base = study.base_data()
            try:
                parse_gear_set(apply_overrides(base, {p.path: value}))
            except ConfigError as exc:
                if any(text in exc.problem for text in _UNIT_PROBLEMS):
                    raise ConfigError(f"parameters[{i}].{attr}", exc.problem) from None


def coordinate_units(study: Study) -> dict[str, str]:
    """Display unit of every numeric coordinate ("" for SI or dimensionless)."""
    out = {}
    for p in study.parameters:
        if p.paths is not None:
            for j, path in enumerate(p.paths):
                out[path] = _unit_of([v[j] for v in p.values])
        elif p.random:
            out[p.label] = p.unit or _unit_of([p.nominal, p.tolerance, p.std, p.low])
        else:
            vals = p.values if p.values is not None else [p.start, p.stop]
            out[p.label] = p.unit if p.unit is not None else _unit_of(vals)
    return out


# -- applying overrides ------------------------------------------------------------------


def case_gear_set(base: dict, case: Case) -> GearSet:
    """The validated gear set of one case (raises ConfigError for invalid values)."""
    return parse_gear_set(apply_overrides(base, case.overrides), f"case {case.id + 1}")
