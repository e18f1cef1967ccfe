"""Result of a model calibration: fitted parameters, paired modes, identifiability.

JSON (``herringbone calibrate --format json``): ``parameters`` (path -> calibrated SI value),
``residual_percent`` (measured index -> ``100 (f_model / f_measured - 1)``, one per paired
measured mode), ``identifiable`` (path -> bool), ``paired`` (measured row -> 1-based model
mode index, the first of a degenerate pair); measured rows are 1-based data rows of the CSV
(row 1 is the first mode under the header), like the model's mode numbers.
Also ``uncertainty``, ``bounds``, ``start``, ``at_bound``, ``correlation``, ``rank``,
``singular_values``, ``unpaired`` and the model side of every pair.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from herringbone.results.io import save_dataset


def _finite(x):
    x = float(x)
    return x if math.isfinite(x) else None


@dataclass(frozen=True, eq=False)
class CalibrationResult:
    source_gear_set: object
    gear_set: object  # the calibrated GearSet
    measured: object  # MeasuredModes
    paths: list
    low: np.ndarray
    high: np.ndarray
    start: np.ndarray
    value: np.ndarray
    at_bound: list
    paired_measured: np.ndarray  # (paired,) 0-based measured rows
    paired_mode: np.ndarray  # (paired,) 1-based model mode
    model_frequency_hz: np.ndarray
    model_family: list
    model_symmetry: list
    model_energy: dict
    initial_paired: int
    rms_history_percent: list
    optimizer_status: int
    optimizer_message: str
    rank: int
    singular_values: np.ndarray
    uncertainty: np.ndarray
    uncertainty_source: str
    sigma_percent: float
    correlation: np.ndarray
    identifiable: np.ndarray
    null_loading: np.ndarray
    extra: dict = field(default_factory=dict)
    relative_uncertainty: np.ndarray | None = None  # (parameter,) u(p) / |p|
    max_relative_uncertainty: float = float("nan")  # identifiability threshold, fraction
    # path -> (unit text, SI per unit): the unit the table prints a parameter in (the unit
    # its --vary bound was given in); JSON and TOML stay SI.
    display_units: dict = field(default_factory=dict)

    @property
    def residual_percent(self) -> np.ndarray:
        f = self.measured.frequency_hz[self.paired_measured]
        return 100.0 * (self.model_frequency_hz / f - 1.0)

    @property
    def unpaired(self) -> list[int]:
        return sorted(set(range(len(self.measured))) - set(self.paired_measured.tolist()))

    def to_dict(self) -> dict:
        keys = [str(i + 1) for i in self.paired_measured]  # 1-based rows, as printed
        res = self.residual_percent
        return {
            "parameters": {p: float(v) for p, v in zip(self.paths, self.value, strict=True)},
            "residual_percent": {k: float(r) for k, r in zip(keys, res, strict=True)},
            "identifiable": {p: bool(b) for p, b in zip(self.paths, self.identifiable,
                                                         strict=True)},
            "paired": {k: int(m) for k, m in zip(keys, self.paired_mode, strict=True)},
            "uncertainty": {p: _finite(s) for p, s in zip(self.paths, self.uncertainty,
                                                          strict=True)},
            "uncertainty_source": self.uncertainty_source,
            "relative_uncertainty": (
                None if self.relative_uncertainty is None else
                {p: _finite(r) for p, r in zip(self.paths, self.relative_uncertainty,
                                               strict=True)}),
            "identifiable_within_percent": _finite(100 * self.max_relative_uncertainty),
            "bounds": {p: [float(a), float(b)] for p, a, b in zip(self.paths, self.low,
                                                                   self.high, strict=True)},
            "start": {p: float(v) for p, v in zip(self.paths, self.start, strict=True)},
            "at_bound": {p: (b or None) for p, b in zip(self.paths, self.at_bound, strict=True)},
            "correlation": [[_finite(c) for c in row] for row in self.correlation],
            "rank": self.rank,
            "singular_values": [float(s) for s in self.singular_values],
            "unpaired": [i + 1 for i in self.unpaired],
            "model": {
                k: {"frequency_hz": float(f), "family": fam, "symmetry": sym,
                    "strain_energy": {c: float(v[j]) for c, v in self.model_energy.items()}}
                for j, (k, f, fam, sym) in enumerate(zip(
                    keys, self.model_frequency_hz, self.model_family, self.model_symmetry,
                    strict=True))
            },
            "rms_percent_per_pass": self.rms_history_percent,
            "optimizer": {"status": self.optimizer_status, "message": self.optimizer_message},
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1, allow_nan=False)

    def table(self) -> str:
        m = self.measured
        lines = [f"calibration against {m.source}: {len(self.paired_measured)} of {len(m)} "
                 f"measured modes paired (at the start: {self.initial_paired}); "
                 f"rms residual {self.rms_history_percent[-1]:.3f} %", "",
                 f"{'parameter':<34} {'unit':<10} {'start':>11} {'calibrated':>11} "
                 f"{'+-':>10} {'+- %':>7} {'low':>10} {'high':>10}  identifiable"]
        rel = (np.full(len(self.paths), np.nan) if self.relative_uncertainty is None
               else self.relative_uncertainty)
        for j, p in enumerate(self.paths):
            flag = "yes" if self.identifiable[j] else "NO"
            bound = f" (at {self.at_bound[j]} bound)" if self.at_bound[j] else ""
            unit, per = self.display_units.get(p, ("SI", 1.0))
            start, value, std, low, high = (x / per for x in (
                self.start[j], self.value[j], self.uncertainty[j], self.low[j], self.high[j]))
            lines.append(f"{p:<34} {unit:<10} {start:>11.5g} {value:>11.5g} {std:>10.3g} "
                         f"{100 * rel[j]:>7.3g} {low:>10.4g} {high:>10.4g}  {flag}{bound}")
        lines += ["", f"sensitivity rank {self.rank} of {len(self.paths)}; singular values "
                  + ", ".join(f"{s:.3g}" for s in self.singular_values)
                  + f"; uncertainty from {self.uncertainty_source}"]
        if np.isfinite(self.max_relative_uncertainty):
            lines.append("identifiable: in no null direction of the sensitivities, "
                         "uncertainty within the bound range and within "
                         f"{100 * self.max_relative_uncertainty:.3g} % of the value")
        strong = [(self.paths[a], self.paths[b], self.correlation[a, b])
                  for a in range(len(self.paths)) for b in range(a + 1, len(self.paths))
                  if np.isfinite(self.correlation[a, b]) and abs(self.correlation[a, b]) > 0.9]
        for a, b, c in strong:
            lines.append(f"correlated: {a} ~ {b} ({c:+.3f})")
        lines += ["", f"{'row':>4} {'measured Hz':>11} {'measured family':<22} {'mode':>5} "
                  f"{'model Hz':>12} {'model family, symmetry':<36} {'resid %':>8}  "
                  "model U_mesh/U_sup/U_pb"]
        e = self.model_energy
        for j, i in enumerate(self.paired_measured):
            fam = m.family[i] or "-"
            lines.append(
                f"{i + 1:>4} {m.frequency_hz[i]:>11.1f} {fam:<22} {self.paired_mode[j]:>5} "
                f"{self.model_frequency_hz[j]:>12.1f} "
                f"{self.model_family[j] + ', ' + self.model_symmetry[j]:<36} "
                f"{self.residual_percent[j]:>+8.2f}  {e['mesh'][j]:.2f}/{e['support'][j]:.2f}/"
                f"{e['planet_bearing'][j]:.2f}")
        for i in self.unpaired:
            lines.append(f"{i + 1:>4} {m.frequency_hz[i]:>11.1f} {m.family[i] or '-':<22} "
                         "unpaired (no model mode of that family and energy signature)")
        return "\n".join(lines)

    def dataset(self) -> xr.Dataset:
        return xr.Dataset(
            {
                "value": ("parameter", self.value), "start": ("parameter", self.start),
                "low": ("parameter", self.low), "high": ("parameter", self.high),
                "uncertainty": ("parameter", self.uncertainty),
                "identifiable": ("parameter", self.identifiable.astype(int)),
                "correlation": (("parameter", "parameter_b"), self.correlation),
                "measured_frequency_hz": ("pair", self.measured.frequency_hz[
                    self.paired_measured]),
                "model_frequency_hz": ("pair", self.model_frequency_hz),
                "residual_percent": ("pair", self.residual_percent),
                "model_mode": ("pair", self.paired_mode),
            },
            coords={"parameter": self.paths, "parameter_b": self.paths,
                    "pair": self.paired_measured + 1},  # 1-based measured rows
            attrs={"rank": self.rank, "uncertainty_source": self.uncertainty_source},
        )

    def to_csv(self) -> str:
        lines = ["measured_row,measured_frequency_hz,model_mode,model_frequency_hz,"
                 "family,symmetry,residual_percent"]
        f = self.measured.frequency_hz
        for j, i in enumerate(self.paired_measured):
            lines.append(f"{i + 1},{f[i]:.4f},{self.paired_mode[j]},"
                         f"{self.model_frequency_hz[j]:.4f},"
                         f"{self.model_family[j]},{self.model_symmetry[j]},"
                         f"{self.residual_percent[j]:.5f}")
        return "\n".join(lines) + "\n"

    def save(self, path: str | Path) -> Path:
        return save_dataset(self.dataset(), path)

    def toml(self, extends: str) -> str:
        """A config that ``extends`` the source and sets the calibrated values, commented."""
        lines = ["# Calibrated by herringbone calibrate against " + str(self.measured.source),
                 f"# {len(self.paired_measured)} of {len(self.measured)} measured modes paired; "
                 f"rms residual {self.rms_history_percent[-1]:.3f} %. Values SI.",
                 f'extends = "{extends}"', ""]
        tables: dict[str, list[str]] = {}
        for j, p in enumerate(self.paths):
            table, _, key = p.rpartition(".")
            note = (f"start {self.start[j]:.6g}, bounds [{self.low[j]:.6g}, {self.high[j]:.6g}], "
                    f"+- {self.uncertainty[j]:.3g}"
                    + ("" if self.identifiable[j] else ", NOT identifiable from these data")
                    + (f", at the {self.at_bound[j]} bound" if self.at_bound[j] else ""))
            tables.setdefault(table, []).append(f"{key} = {self.value[j]:.10g}  # {note}")
        for table, entries in sorted(tables.items(), key=lambda t: t[0] != ""):
            if table:
                lines.append(f"[{table}]")
            lines += entries + [""]
        return "\n".join(lines)
