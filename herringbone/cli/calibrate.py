"""``herringbone calibrate CONFIG --measured FILE --vary PARAM=LOW:HIGH ...``: model updating."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    check_writable,
    emit,
    progress_callback,
    require_out_for_netcdf,
    write_result,
)
from herringbone.errors import ConfigError
from herringbone.results.metadata import run_metadata


@app.command("calibrate")
def calibrate_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    measured: str = typer.Option(
        ..., "--measured",
        help="CSV of measured modes: frequency_hz, optional family, symmetry, U_mesh, U_sup, "
             "U_pb, U_conn, shape:DOF columns (or example:NAME of the bundled data)",
    ),
    vary: list[str] = typer.Option(
        ..., "--vary",
        help="PARAM=LOW:HIGH with units, repeat (sun.polar_inertia=0.001:0.05, "
             "sun.support.axial=\"0 N/um:200 N/um\")",
    ),
    uncertainty_percent: float | None = typer.Option(
        None, "--uncertainty-percent",
        help="Standard uncertainty of a measured frequency, % (default: from the residuals)",
    ),
    identifiable_within: float = typer.Option(
        25.0, "--identifiable-within",
        help="Largest relative standard uncertainty, %, of a parameter called identifiable",
    ),
    write_config: Path | None = typer.Option(
        None, "--write-config", help="Write the calibrated gear set to this TOML file"
    ),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
) -> None:
    """Fit parameters to measured natural frequencies (bounded least squares).

    Measured modes pair with model modes by family, symmetry, energy signature or MAC, not
    by index. JSON: {"parameters": {path: SI value}, "residual_percent": {measured row:
    %}, "identifiable": {path: bool}, "paired": {measured row: model mode}, ...};
    measured rows are 1-based data rows of the CSV (row 1: the first under the header).
    """
    from herringbone.analysis.calibration import calibrate
    from herringbone.analysis.measured import read_measured
    from herringbone.analysis.parameters import parse_assignment, parse_value
    from herringbone.api import load_gear_set

    require_out_for_netcdf(fmt, out)
    check_writable(out)
    check_writable(write_config, "--write-config")
    gear_set = load_gear_set(config)
    data = read_measured(measured)
    bounds, units = {}, {}
    for text in vary:
        path, parts = parse_assignment(gear_set, text, "--vary")
        if len(parts) != 2:
            raise ConfigError("--vary", f"expected {path}=LOW:HIGH, got {text!r}")
        if path in bounds:
            raise ConfigError("--vary", f"{path} given twice")
        low, high = (parse_value(gear_set, path, p, "--vary") for p in parts)
        if not low < high:
            raise ConfigError("--vary", f"{path}: LOW must be below HIGH, got {text!r}")
        bounds[path] = (low, high)
        units[path] = display_unit(parts, (low, high))
    with progress_callback("calibration passes") as progress:
        result = calibrate(gear_set, data, bounds, uncertainty_percent=uncertainty_percent,
                           max_relative_uncertainty=identifiable_within / 100.0,
                           progress=progress)
    result = dataclasses.replace(result, display_units=units)
    write_result(result, fmt, out, result.table(), result.to_json(), metadata=run_metadata(
        gear_set, analysis="calibration to measured natural frequencies",
        method="bounded least squares", speed="at rest (no gyroscopic terms)",
        damping="undamped"))
    if write_config is not None:
        source = config if config.startswith("example:") else str(Path(config).resolve())
        emit(result.toml(source), write_config, "--write-config")


_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def display_unit(parts: list[str], si: tuple[float, float]) -> tuple[str, float]:
    """The unit a --vary bound was written in and its size in SI: ``("N/um", 1e6)``.

    The first bound with a unit and a non-zero number decides (``0 N/um:200 N/um`` gives
    N/um from the second); bounds without units print in SI (``("SI", 1.0)``).
    """
    for text, value in zip(parts, si, strict=True):
        match = _NUMBER.match(text.strip().strip("\"'"))
        if match is None or not match.group(2):
            continue
        number = float(match.group(1))
        if number != 0 and value != 0:
            return match.group(2), value / number
    return "SI", 1.0
