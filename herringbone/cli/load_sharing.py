"""``herringbone load-sharing CONFIG``: quasi-static planet load sharing with errors."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import typer

from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    parse_range,
    save_figure,
    write_result,
)
from herringbone.errors import ConfigError
from herringbone.results.metadata import run_metadata

MAX_COUNT = 10_000  # points of one sweep: more is a typo, and would hang or exhaust memory


def parse_sweep(text: str, option: str) -> np.ndarray:
    """``START:STOP:COUNT`` with ``COUNT <= MAX_COUNT``, checked before anything is allocated."""
    return parse_range(text, option, max_count=MAX_COUNT)


def parse_torques(text: str) -> np.ndarray:
    """``START:STOP:COUNT`` (plain N m) or one ``VALUE`` ('2 kN*m' or plain N m), > 0."""
    from herringbone.cli.common import flag_value
    from herringbone.limits import check_plausible

    if ":" in text:
        torques = parse_sweep(text, "--torque")
    elif re.match(r"\s*[-+]?(\d|\.\d|nan|inf)", text, re.IGNORECASE):  # a number, maybe a unit
        torques = np.array([flag_value(text, "torque", "--torque")])
    else:
        raise ConfigError("--torque", f"expected START:STOP:COUNT or VALUE, got {text[:100]!r}")
    if not np.isfinite(torques).all() or (torques <= 0).any():
        raise ConfigError("--torque", f"torques must be finite and > 0 N m, got {text!r}")
    check_plausible(float(torques.max()), "torque", "--torque", "N*m")
    return torques


@app.command("load-sharing")
def load_sharing_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    torque: str | None = typer.Option(
        None, "--torque", help="Input torques START:STOP:COUNT or VALUE, N m "
        "(default: operating.input_torque)"),
    angle: str = typer.Option(
        "0 deg", "--angle",
        help="Position: sun rotation relative to the carrier ('30 deg' or plain radians)"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot", help="Draw K_gamma against torque to FILE"),
) -> None:
    """Planet load sharing with the [errors] of CONFIG and tooth contact loss (statics).

    JSON: {"torque_nm": [..], "planet_load_n": [[..]] and "load_sharing_factor": [[..]]
    (indexed [torque][planet]), "k_gamma": [..], "left_share": [[..]] (double-helical),
    "in_contact": [[..]] (indexed [torque][mesh], meshes in "meshes"), ...}.
    """
    from herringbone.analysis.load_sharing import load_sharing
    from herringbone.api import load_gear_set
    from herringbone.cli.common import check_outputs, flag_value

    check_outputs(fmt, out, plot)
    angle_rad = flag_value(angle, "angle", "--angle")
    gear_set = load_gear_set(config)
    torques = parse_torques(torque) if torque is not None else None
    if torques is None and not gear_set.operating.input_torque > 0:
        raise ConfigError("operating.input_torque", "must be > 0 N m (or give --torque)")
    result = load_sharing(gear_set, torques, angle=angle_rad)
    single = torques is None or len(torques) == 1
    meta = run_metadata(gear_set, analysis="static load sharing with tooth contact loss",
                        method="contact (linear complementarity)", speed="static",
                        damping="none (statics)",
                        torque=(None if torques is None else float(torques[0])) if single
                        else float("nan"))  # a torque sweep: see torque_nm
    write_result(result, fmt, out, result.table(), result.to_json(), metadata=meta)
    if plot is not None:
        save_figure(result.plot(planets=True), plot)
