"""``herringbone report CONFIG --out DIR``: the demo's report for any gear-set config."""

from __future__ import annotations

import time
from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import parse_range


@app.command("report")
def report_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    out: Path = typer.Option(Path("herringbone-report"), "--out", help="Output folder"),
    section: list[str] | None = typer.Option(
        None, "--section",
        help="Run only this section (repeatable): modes, excitation, response, campbell"),
    mesh_freq: str = typer.Option("0:10000:1001", "--mesh-freq",
                                  help="Response sweep START:STOP:COUNT, Hz"),
    speed_rpm: str = typer.Option("0:20000:41", "--speed-rpm",
                                  help="Campbell speeds START:STOP:COUNT, rpm"),
) -> None:
    """Modes, excitation, forced response with bearing and support loads, Campbell diagram:
    one HTML report (out/report.html) with its tables beside it."""
    from herringbone.errors import ConfigError
    from herringbone.limits import MAX_CAMPBELL_SPEEDS, MAX_MESH_FREQUENCY_HZ, MAX_SPEED_RPM
    from herringbone.report.config_report import SECTIONS, ReportOptions, config_report

    unknown = sorted(set(section or ()) - set(SECTIONS))
    if unknown:
        raise ConfigError("--section", f"unknown {unknown}; choose from {', '.join(SECTIONS)}")
    if out.exists() and not out.is_dir():
        raise ConfigError("--out", f"{out} is a file; give a folder")
    f = parse_range(mesh_freq, "--mesh-freq", max_value=MAX_MESH_FREQUENCY_HZ)
    if f[0] < 0:
        raise ConfigError("--mesh-freq", f"frequencies must be >= 0 Hz, got {mesh_freq!r}")
    speeds = parse_range(speed_rpm, "--speed-rpm", MAX_CAMPBELL_SPEEDS, MAX_SPEED_RPM)
    options = ReportOptions((float(f[0]), float(f[-1]), f.size),
                            (float(speeds[0]), float(speeds[-1]), speeds.size))
    start = time.perf_counter()
    path = config_report(config, out, sections=section or None, options=options,
                         progress=lambda msg: typer.echo(msg, err=True))
    typer.echo(f"wrote {path} ({time.perf_counter() - start:.1f} s)")
