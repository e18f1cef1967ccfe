"""``herringbone response CONFIG``: forced response to the phased transmission errors.

Importing this module also registers ``herringbone phasing`` (:mod:`herringbone.cli.phasing`).
"""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli import phasing as _phasing  # noqa: F401  (registers `phasing`)
from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    check_outputs,
    flag_value,
    parse_range,
    progress_callback,
    save_figure,
    write_result,
)
from herringbone.cli.element_forces import HELP as ELEMENT_HELP
from herringbone.cli.element_forces import write_element_forces
from herringbone.errors import ConfigError
from herringbone.results.base import strict_json

DEFAULT_RANGE = "0:10000:2001"  # Hz, the range of Sondkar's Figs. 2.7-2.15
PEAK_KEYS = ("mesh_frequency_hz", "mode_frequency_hz", "harmonic", "family")


def _gyroscopic(model, f, method, stagger, progress=None):
    try:
        from herringbone.analysis.gyroscopic_response import gyroscopic_response
    except ImportError as exc:
        raise ConfigError(
            "--gyroscopic",
            f"the gyroscopic forced response is not available in this installation ({exc})",
        ) from None
    return gyroscopic_response(model, f, method=method, stagger=stagger, progress=progress)


def json_dict(result) -> dict:
    """The ``--format json`` document: arrays indexed [frequency][mesh], peaks listed."""
    out = result.to_json_dict()
    doc = {key: out[key] for key in
           ("metadata", "mesh_frequency_hz", "meshes", "force_max_n", "force_rms_n",
            "dynamic_factor")}
    doc["peaks"] = out.get("peaks", [])
    return doc


@app.command("response")
def response_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    mesh_freq: str = typer.Option(
        DEFAULT_RANGE, "--mesh-freq", help="Mesh-frequency sweep START:STOP:COUNT, Hz"
    ),
    stagger: str | None = typer.Option(
        None, "--stagger",
        help="Left-right stagger: an angle ('90 deg') or plain radians (default: the gear set's)",
    ),
    method: str = typer.Option("modal", "--method", help="modal (summation) or direct"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot", help="Draw the sweep to FILE (png/pdf)"),
    gyroscopic: bool = typer.Option(
        False, "--gyroscopic", help="Include gyroscopic effects at the operating speed"
    ),
    element_forces: bool = typer.Option(False, "--element-forces", help=ELEMENT_HELP),
) -> None:
    """Steady-state dynamic mesh forces and dynamic factors over a mesh-frequency sweep."""
    from herringbone.analysis.response import METHODS, forced_response
    from herringbone.api import build_model, load_gear_set
    from herringbone.limits import MAX_MESH_FREQUENCY_HZ, MAX_SWEEP_POINTS

    check_outputs(fmt, out, plot)
    if method not in METHODS:
        raise ConfigError("--method", f"unknown method {method!r}; choose modal or direct")
    f = parse_range(mesh_freq, "--mesh-freq", MAX_SWEEP_POINTS, MAX_MESH_FREQUENCY_HZ)
    if f[0] < 0:
        raise ConfigError("--mesh-freq", f"frequencies must be >= 0 Hz, got {mesh_freq!r}")
    st = flag_value(stagger, "angle", "--stagger")
    model = build_model(load_gear_set(config))
    if gyroscopic:  # one complex eigenproblem per point: seconds to a minute, so a bar
        with progress_callback("response --gyroscopic") as progress:
            result = _gyroscopic(model, f, method, st, progress)
    else:
        result = forced_response(model, f, method=method, stagger=st)
    if element_forces:
        write_element_forces(result, fmt, out)
    else:
        write_result(result, fmt, out, result.table(), strict_json(json_dict(result)))
    if plot is not None:
        from herringbone.plot.response import plot_response

        save_figure(plot_response(result), plot)
