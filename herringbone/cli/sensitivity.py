"""``herringbone sensitivity CONFIG``: d(frequency)/d(parameter) from the mode shapes."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    emit,
    parse_range,
    progress_callback,
    require_out_for_netcdf,
    write_result,
)
from herringbone.errors import ConfigError
from herringbone.results.metadata import run_metadata

MAX_GYROSCOPIC_VALUES = 200


@app.command("sensitivity")
def sensitivity_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    parameter: list[str] = typer.Option(
        [], "--parameter",
        help="Dotted config path (repeat); default: every given non-zero real field of M, K",
    ),
    max_frequency: float = typer.Option(
        12000.0, "--max-frequency", help="Natural frequencies up to this, Hz"
    ),
    gyroscopic: str | None = typer.Option(
        None, "--gyroscopic",
        help="Figs. 3.3/3.4 instead: PATH=START:STOP:COUNT, max % change of the gyroscopic "
             "frequencies over --speed-rpm against that parameter (e.g. "
             "sun.support.tilting=\"0 N*m/rad:5e6 N*m/rad:6\", sun.polar_inertia=0.01:0.03:5)",
    ),
    speed_rpm: str = typer.Option("0:20000:21", "--speed-rpm",
                                  help="With --gyroscopic: input speeds START:STOP:COUNT, rpm"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
) -> None:
    """Sensitivity of every natural frequency to every numeric parameter (mode shapes).

    JSON: {"modes": [{"index", "frequency_hz", "family", "symmetry"}], "parameters":
    [{"path", "value", "df_dp_hz_per_si": [..per mode], "relative": [(p/f) df/dp ..]}]}.
    With --gyroscopic: {"parameter", "values", "max_change_percent"}.
    """
    from herringbone.api import load_gear_set

    require_out_for_netcdf(fmt, out)
    gear_set = load_gear_set(config)
    if gyroscopic is not None:
        _gyroscopic(gear_set, gyroscopic, speed_rpm, max_frequency, fmt, out)
        return
    from herringbone.analysis.sensitivity import frequency_sensitivity

    with progress_callback("sensitivities") as progress:
        result = frequency_sensitivity(
            gear_set, list(parameter) or None, max_frequency_hz=max_frequency, progress=progress
        )
    write_result(result, fmt, out, result.table(), result.to_json(), metadata=run_metadata(
        gear_set, analysis="natural-frequency sensitivity", method="first-order (mode shapes)",
        speed="at rest (no gyroscopic terms)", damping="undamped"))


def _gyroscopic(gear_set, text, speed_rpm, max_frequency, fmt, out) -> None:
    import numpy as np

    from herringbone.analysis import campbell
    from herringbone.analysis.parameters import parse_assignment, parse_value

    path, parts = parse_assignment(gear_set, text, "--gyroscopic")
    if len(parts) != 3:
        raise ConfigError("--gyroscopic", f"expected {path}=START:STOP:COUNT, got {text!r}")
    try:
        count = int(parts[2])
    except ValueError:
        raise ConfigError("--gyroscopic", f"COUNT must be an integer, got {parts[2]!r}") from None
    if not 1 <= count <= MAX_GYROSCOPIC_VALUES:  # each value is a Campbell diagram
        raise ConfigError("--gyroscopic",
                          f"COUNT must be 1 to {MAX_GYROSCOPIC_VALUES}, got {count}")
    start, stop = (parse_value(gear_set, path, p, "--gyroscopic") for p in parts[:2])
    if stop < start or (count > 1 and stop == start):
        raise ConfigError("--gyroscopic", f"need START < STOP (START = STOP for COUNT 1), "
                          f"got {text!r}")
    values = np.linspace(start, stop, count)
    from herringbone.limits import MAX_CAMPBELL_SPEEDS, MAX_SPEED_RPM

    speeds = parse_range(speed_rpm, "--speed-rpm", MAX_CAMPBELL_SPEEDS, MAX_SPEED_RPM)
    member, _, field = path.partition(".")
    kwargs = {"speed_rpm": speeds, "max_frequency_hz": max_frequency}
    if member in ("sun", "ring") and field == "support.tilting":
        ds = campbell.tilting_support_sensitivity(gear_set, member, values, **kwargs)
    elif member in ("sun", "ring") and field == "polar_inertia":  # floating, as Fig. 3.4
        ds = campbell.polar_inertia_sensitivity(gear_set, member, values, **kwargs)
    else:
        ds = campbell.sensitivity(gear_set, path, values, **kwargs)
    change = ds["max_change_percent"].values
    meta = run_metadata(gear_set, analysis=f"gyroscopic frequency sensitivity to {path}",
                        method="complex eigenvalues (Campbell)", damping="undamped",
                        speed=f"input speed {speeds[0]:g}-{speeds[-1]:g} rpm")
    if fmt is Format.table:
        rows = [f"max % change of the natural frequencies over {speeds[0]:g}-{speeds[-1]:g} rpm"
                f" (below {max_frequency:g} Hz) against {path}" + (
                    " (member floating, as Fig. 3.4)" if field == "polar_inertia"
                    and member in ("sun", "ring") else ""),
                f"{'value (SI)':>14}  {'max change (%)':>14}"]
        rows += [f"{v:>14.6g}  {c:>14.3f}" for v, c in zip(values, change, strict=True)]
        emit("\n".join(rows) + "\n", out)
    elif fmt is Format.json:
        emit(json.dumps({"metadata": meta, "parameter": path, "values": values.tolist(),
                         "max_change_percent": change.tolist()}, allow_nan=False), out)
    elif fmt is Format.csv:
        emit("value,max_change_percent\n" + "".join(
            f"{v:.8g},{c:.6g}\n" for v, c in zip(values, change, strict=True)), out)
    else:
        from herringbone.results.io import save_dataset

        save_dataset(ds.assign_attrs({k: v for k, v in meta.items() if k not in ds.attrs}),
                     out)
