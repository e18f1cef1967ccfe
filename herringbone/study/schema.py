"""The study definition (TOML): base gear set, parameters, analyses, metrics.

A parameter is addressed by its gear-set config path (``excitation.stagger``, ``sun.teeth``,
``planets.count``, ``sun.support.radial``, ``excitation.sun_planet.transmission_error.0.amplitude``;
list items by index). Values keep the gear-set config's units: plain numbers are SI, strings
carry units (``"90 deg"``, ``"100 N/um"``), and every case is validated by the normal gear-set
validation, so a bad value fails that case with the usual one-line message.

Example
-------
.. code-block:: toml

    name = "stagger"
    base = "example:sondkar2012"        # or a path, relative to this file's directory
    [[parameters]]
    path = "excitation.stagger"
    values = ["0 deg", "90 deg", "180 deg"]
    [analyses.response]
    mesh_frequency_hz = { start = 100, stop = 6000, count = 60 }
    [[metrics]]
    kind = "peak_dynamic_factor"
"""

from __future__ import annotations

import difflib
import types
import typing
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import pydantic
from pydantic import BaseModel, Field, model_validator

from herringbone.config.io import EXAMPLE_PREFIX, validation_error
from herringbone.config.schema import Count, GearSet
from herringbone.errors import ConfigError
from herringbone.limits import MAX_STUDY_CASES
from herringbone.study.specs import (  # noqa: F401  (re-exported: the study definition's tables)
    Analyses,
    CampbellSpec,
    MetricKind,
    MetricSpec,
    ModesSpec,
    Name,
    NtvSpec,
    ResponseSpec,
    Scalar,
    Sweep,
    _Strict,
)


class Parameter(_Strict):
    """One study axis: a config path (or several varied together) and its values.

    Grid: ``values`` (list) or ``start``/``stop``/``count`` (``scale`` linear or log).
    Random (seeded Monte Carlo): ``distribution`` ``"uniform"`` (``low``/``high``, or
    ``nominal`` +- ``tolerance``) or ``"normal"`` (mean ``nominal``, ``std``, or
    ``std = tolerance / 3``: the tolerance is read as a 3-sigma band). ``nominal`` defaults to
    the base gear set's value. Several ``paths`` vary together (zipped): each value is a
    list with one entry per path, optionally named by ``labels``.
    """

    path: str | None = None
    paths: list[str] | None = None
    name: Name | None = None
    values: list[Any] | None = None
    labels: list[str] | None = None
    start: Scalar | None = None
    stop: Scalar | None = None
    count: int | None = Field(default=None, ge=1, le=MAX_STUDY_CASES)
    scale: Literal["linear", "log"] = "linear"
    distribution: Literal["uniform", "normal"] | None = None
    nominal: Scalar | None = None
    tolerance: Scalar | None = None
    std: Scalar | None = None
    low: Scalar | None = None
    high: Scalar | None = None
    unit: str | None = None  # display unit of the coordinate (default: that of the values)

    @model_validator(mode="after")
    def _one_way(self):
        if (self.path is None) == (self.paths is None):
            raise ValueError("give exactly one of path or paths")
        if self.paths is not None and len(self.paths) < 1:
            raise ValueError("paths must not be empty")
        ways = [
            self.values is not None,
            any(v is not None for v in (self.start, self.stop, self.count)),
            self.distribution is not None,
        ]
        if sum(ways) != 1:
            raise ValueError("give exactly one of values, start/stop/count or distribution")
        if ways[1] and None in (self.start, self.stop, self.count):
            raise ValueError("a range needs start, stop and count")
        if self.values is not None and len(self.values) == 0:
            raise ValueError("values must not be empty")
        if self.paths is not None:
            if self.values is None:
                raise ValueError("several paths vary together only through values")
            for v in self.values:
                if not isinstance(v, list) or len(v) != len(self.paths):
                    raise ValueError(
                        f"each value must be a list of {len(self.paths)} (one per path), got {v!r}"
                    )
        n_values = None if self.values is None else len(self.values)
        if self.labels is not None and len(self.labels) != n_values:
            raise ValueError("labels need values, one label per value")
        if self.distribution == "uniform":
            ok = (self.low is not None and self.high is not None) or self.tolerance is not None
            if not ok:
                raise ValueError("a uniform distribution needs low and high, or tolerance")
        if self.distribution == "normal" and self.std is None and self.tolerance is None:
            raise ValueError("a normal distribution needs std or tolerance")
        return self

    @property
    def all_paths(self) -> list[str]:
        return [self.path] if self.path is not None else list(self.paths)

    @property
    def label(self) -> str:
        """Name of the axis (its coordinate in the study dataset)."""
        return self.name or "+".join(self.all_paths)

    @property
    def random(self) -> bool:
        return self.distribution is not None


class Study(_Strict):
    """A design study. ``base`` is resolved to an absolute path (or ``example:NAME``)."""

    name: Name
    description: str = ""
    base: str
    seed: Count = Field(default=0, ge=0)  # strict: `true` or "10" refused, not 1 or 10
    # random draws per grid point
    samples: Count | None = Field(default=None, ge=1, le=MAX_STUDY_CASES)
    parameters: list[Parameter] = Field(min_length=1)
    analyses: Analyses = Analyses()
    metrics: list[MetricSpec] = Field(min_length=1)
    objective: str | None = None  # metric ranking best/worst cases (default: the first)

    @model_validator(mode="after")
    def _consistent(self):
        labels = [p.label for p in self.parameters]
        if len(set(labels)) != len(labels):
            raise ValueError(f"parameter names repeat: {labels}")
        paths = [path for p in self.parameters for path in p.all_paths]
        if len(set(paths)) != len(paths):
            raise ValueError(f"a config path is varied twice: {paths}")
        names = [m.label for m in self.metrics]
        if len(set(names)) != len(names):
            raise ValueError(f"metric names repeat: {names}; give each a distinct name")
        if self.objective is not None and self.objective not in names:
            raise ValueError(f"objective {self.objective!r} is not a metric ({', '.join(names)})")
        has_random = any(p.random for p in self.parameters)
        if has_random and self.samples is None:
            raise ValueError("random parameters need samples (draws per grid point)")
        if not has_random and self.samples is not None:
            raise ValueError("samples is only used with random parameters (distribution)")
        return self

    @property
    def objective_metric(self) -> MetricSpec:
        name = self.objective or self.metrics[0].label
        return next(m for m in self.metrics if m.label == name)

    def base_data(self) -> dict:
        """The base gear set as a TOML-shaped dict (``extends`` resolved)."""
        from herringbone.config.io import read_source

        data, _ = read_source(self.base)
        return data


# -- loading -----------------------------------------------------------------------------


def study_example_names() -> list[str]:
    """Names of the bundled example studies (``example:NAME`` for ``load_study``)."""
    folder = resources.files("herringbone.config") / "examples" / "studies"
    if not folder.is_dir():
        return []
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _study_text(source: str | Path) -> tuple[str, str, Path | None]:
    """(TOML text, origin, directory for relative paths) of a study source."""
    text = str(source)
    if text.startswith(EXAMPLE_PREFIX):
        name = text[len(EXAMPLE_PREFIX) :]
        if name not in study_example_names():
            raise ConfigError(
                "study", f"unknown example study {name!r}; available: "
                f"{', '.join(study_example_names()) or 'none'}"
            )
        path = resources.files("herringbone.config") / "examples" / "studies" / f"{name}.toml"
        return path.read_text(encoding="utf-8"), text, None
    path = Path(source)
    from herringbone.files import read_text

    return read_text(path, str(path), "study file"), str(path), path.resolve().parent


def load_study(source: str | Path | dict) -> Study:
    """Load and validate a study from a TOML path, ``example:NAME`` or a dict.

    Relative ``base`` paths are resolved against the study file's directory. Parameter
    paths are checked against the gear-set schema and the base gear set is validated, so a
    misspelt path fails here (one line), not in every case.

    Raises
    ------
    ConfigError
        One line naming the field and the problem.
    """
    directory = Path.cwd()
    if isinstance(source, dict):
        data, origin = dict(source), "study"
    else:
        text, origin, folder = _study_text(source)
        directory = folder or directory
        from herringbone.config.io import parse_toml

        data = parse_toml(text, origin)
    base = data.get("base")
    if isinstance(base, str) and not base.startswith(EXAMPLE_PREFIX):
        if "\x00" in base:  # the OS refuses such a path with a bare ValueError
            raise ConfigError("base", "the path contains a NUL character")
        if not Path(base).is_absolute():
            data["base"] = str((directory / base).resolve())
    try:
        study = Study.model_validate(data)
    except pydantic.ValidationError as exc:
        raise validation_error(exc, origin) from None
    from herringbone.config.io import parse_gear_set

    base_set = parse_gear_set(study.base_data(), study.base)
    from herringbone.model.assembly import build_model

    build_model(base_set)  # the base gear set must be buildable (collisions, masses)
    for i, parameter in enumerate(study.parameters):
        for path in parameter.all_paths:
            check_path(path, f"parameters[{i}].path")
    from herringbone.study.checks import check_analyses, check_parameters

    check_parameters(study, base_set)  # indices, planet numbers, NaN, signs, bands
    check_analyses(study)  # load-sharing / error-response torque and angle
    for i, parameter in enumerate(study.parameters):
        if parameter.random and not isinstance(nominal_value(base_set, parameter.path), float):
            if parameter.nominal is None:
                raise ConfigError(
                    f"parameters[{i}].nominal",
                    f"{parameter.path} has no numeric value in the base gear set; give nominal",
                )
    for i, metric in enumerate(study.metrics):
        from herringbone.study.metrics import METRICS

        needed = METRICS[metric.kind].analyses(metric, study.analyses)
        # modes need no settings: computed on demand for any metric that reads them
        missing = [a for a in needed if a != "modes" and getattr(study.analyses, a) is None]
        if missing:
            raise ConfigError(
                f"metrics[{i}].kind",
                f"{metric.kind} needs the {missing[0]} analysis: add [analyses.{missing[0]}]",
            )
    return study


# -- config paths ------------------------------------------------------------------------


def _unwrap(annotation):
    """Strip Optional/Annotated/Union-with-None down to the underlying type."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is typing.Annotated:
            annotation = typing.get_args(annotation)[0]
        elif origin in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            models = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
            annotation = models[0] if models else args[0]
        else:
            return annotation


def check_path(path: str, field: str = "path") -> None:
    """Check a dotted gear-set config path against the schema.

    Raises
    ------
    ConfigError
        Naming the first unknown segment, with the closest known names.
    """
    current: Any = GearSet
    done: list[str] = []
    for segment in path.split("."):
        if isinstance(current, type) and issubclass(current, BaseModel):
            fields = current.model_fields
            if segment not in fields:
                close = difflib.get_close_matches(segment, fields, n=3)
                hint = f"; did you mean {', '.join(close)}?" if close else ""
                where = ".".join(done) or "the gear set"
                raise ConfigError(field, f"{path}: no field {segment!r} in {where}{hint}")
            current = _unwrap(fields[segment].annotation)
        elif typing.get_origin(current) is list:
            if not segment.isdigit():
                raise ConfigError(field, f"{path}: {'.'.join(done)} is a list; index it by number")
            current = _unwrap(typing.get_args(current)[0])
        else:
            raise ConfigError(field, f"{path}: {'.'.join(done)} is a value, not a table")
        done.append(segment)
    if isinstance(current, type) and issubclass(current, BaseModel):
        raise ConfigError(field, f"{path} is a table; name one of its fields")


def nominal_value(gear_set: GearSet, path: str):
    """Value at ``path`` of a validated gear set (SI), or None where unset."""
    current: Any = gear_set
    for segment in path.split("."):
        if current is None:
            return None
        if isinstance(current, list):
            index = int(segment)
            current = current[index] if index < len(current) else None
        else:
            current = getattr(current, segment)
    if isinstance(current, bool):
        return current
    return float(current) if isinstance(current, int | float) else current
