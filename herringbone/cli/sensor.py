"""``herringbone sensor CONFIG``: the spectrum a housing-fixed sensor at the ring sees."""

from __future__ import annotations

import math
from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import Format, check_outputs, save_figure, write_result
from herringbone.results.metadata import run_metadata


@app.command("sensor")
def sensor_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    speed_rpm: float | None = typer.Option(
        None, "--speed-rpm", help="Input-member speed, rpm (default: operating.input_speed)"
    ),
    sensor_deg: float = typer.Option(0.0, "--sensor-deg", help="Sensor angle from planet 1, deg"),
    window_deg: float | None = typer.Option(
        None, "--window-deg", help="Full width of the path window, deg (default 720/N)"
    ),
    sidebands: int | None = typer.Option(
        None, "--sidebands", help="Carrier sidebands each side of a mesh harmonic (default 3N)"
    ),
    lti: bool = typer.Option(False, "--lti", help="LTI forced response (no carrier-frame terms)"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot", help="Draw the spectrum to FILE (png/pdf)"),
) -> None:
    """Planet-pass modulation seen by a transducer on the housing at the ring (turning carrier).

    JSON: {"frequency_hz": [..], "spectrum_n": [..], "lines": [{"harmonic", "sideband",
    "frequency_hz", "amplitude_n", "phase_rad"}], "mesh_frequency_hz", "carrier_frequency_hz",
    "planet_pass_frequency_hz", ...}.
    """
    from herringbone.analysis.fixed_sensor import MAX_SIDEBANDS, housing_sensor
    from herringbone.api import build_model, load_gear_set
    from herringbone.errors import ConfigError
    from herringbone.limits import MAX_SPEED_RPM

    check_outputs(fmt, out, plot)  # a bad --plot name is refused before the computation
    if window_deg is not None and not 0 < window_deg <= 360:
        raise ConfigError("--window-deg", f"must be in (0, 360], got {window_deg:g}")
    gear_set = load_gear_set(config)
    if speed_rpm is None:
        if gear_set.operating.input_speed is None:
            raise ConfigError(
                "--speed-rpm", "give the input-member speed, rpm, or set operating.input_speed"
            )
        speed_rpm = gear_set.operating.input_speed * 30 / math.pi
    if not (math.isfinite(speed_rpm) and 0 < speed_rpm <= MAX_SPEED_RPM):
        raise ConfigError(
            "--speed-rpm", f"must be positive and at most {MAX_SPEED_RPM:g} rpm, got {speed_rpm:g}"
        )
    if sidebands is not None and not 0 <= sidebands <= MAX_SIDEBANDS:
        raise ConfigError("--sidebands", f"must be in 0..{MAX_SIDEBANDS}, got {sidebands}")
    if not (math.isfinite(sensor_deg) and abs(sensor_deg) <= 360):
        # 1e300 deg passed and gave phases of lost precision
        raise ConfigError("--sensor-deg", f"must be a finite angle within +-360 deg, "
                          f"got {sensor_deg:g}")
    result = housing_sensor(
        build_model(gear_set),
        speed_rpm,
        sensor_angle=math.radians(sensor_deg),
        window=None if window_deg is None else math.radians(window_deg),
        n_sidebands=sidebands,
        gyroscopic=not lti,
    )
    write_result(result, fmt, out, result.table(), result.to_json(), metadata=run_metadata(
        gear_set, analysis="housing-fixed sensor at the ring",
        method="linear time-invariant" if lti else "carrier-frame (turning carrier)",
        speed=f"input speed {speed_rpm:g} rpm"))
    if plot is not None:
        save_figure(result.plot(), plot)
