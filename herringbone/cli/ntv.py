"""``herringbone ntv CONFIG``: nonlinear time-varying steady-state response (Chapter 4)."""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    check_outputs,
    emit,
    flag_value,
    parse_range,
    progress_callback,
    save_figure,
)
from herringbone.cli.element_forces import HELP as ELEMENT_HELP
from herringbone.cli.element_forces import write_element_forces
from herringbone.errors import ConfigError
from herringbone.results.base import strict_json


def _time_history_path(plot: Path) -> Path:
    return plot.with_name(f"{plot.stem}_time{plot.suffix or '.png'}")


@app.command("ntv")
def ntv_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    mesh_freq: str = typer.Option("100:10000:100", "--mesh-freq",
                                  help="Mesh frequencies START:STOP:COUNT, Hz (> 0)"),
    mesh_model: str = typer.Option("II", "--mesh-model", help="Mesh model I, II, III or IV"),
    torque: str | None = typer.Option(
        None, "--torque", help="Input torque ('2 kN*m' or plain N m; selects a load case)"),
    method: str = typer.Option("hb", "--method", help="hb (fast) or bdf (reference)"),
    stagger: str | None = typer.Option(
        None, "--stagger",
        help="Left-right stagger: an angle ('90 deg') or plain radians (default: the gear set's)"
    ),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot", help="Draw the sweep to FILE (png/pdf)"),
    checks: str = typer.Option(
        "separated", "--checks",
        help="hb: points given harmonic-count and Floquet checks: separated, all or none",
    ),
    regime_check: bool = typer.Option(
        False, "--regime-check",
        help="At unresolved points integrate in time and classify the motion (Poincare "
             "section, spectrum): periodic / subharmonic / non-periodic (slow)",
    ),
    regime_periods: int = typer.Option(300, "--regime-periods",
                                       help="Mesh periods of each regime check"),
    time_history: float | None = typer.Option(
        None, "--time-history",
        help="Also solve at FREQ_HZ and give its time history (json; figure PLOT_time)",
    ),
    element_forces: bool = typer.Option(False, "--element-forces", help=ELEMENT_HELP),
) -> None:
    """Steady-state dynamic mesh forces with time-varying stiffness and tooth separation."""
    from herringbone.analysis.ntv import MESH_MODELS, METHODS, ntv_response
    from herringbone.api import load_gear_set
    from herringbone.limits import MAX_MESH_FREQUENCY_HZ, MAX_NTV_POINTS
    from herringbone.model.assembly import build_model

    check_outputs(fmt, out, plot)
    if mesh_model not in MESH_MODELS:
        raise ConfigError("--mesh-model", f"expected one of I, II, III, IV, got {mesh_model!r}")
    if method not in METHODS:
        raise ConfigError("--method", f"expected hb or bdf, got {method!r}")
    freqs = parse_range(mesh_freq, "--mesh-freq", MAX_NTV_POINTS, MAX_MESH_FREQUENCY_HZ)
    if (freqs <= 0).any():
        raise ConfigError("--mesh-freq", "mesh frequencies must be > 0 Hz")
    if checks not in ("separated", "all", "none"):
        raise ConfigError("--checks", f"expected separated, all or none, got {checks!r}")
    if regime_periods < 4:
        raise ConfigError("--regime-periods", f"need at least 4 periods, got {regime_periods}")
    if time_history is not None and not 0 < time_history <= MAX_MESH_FREQUENCY_HZ:
        raise ConfigError("--time-history", f"must lie in (0, {MAX_MESH_FREQUENCY_HZ:g}] Hz, "
                          f"got {time_history!r}")
    torque = flag_value(torque, "torque", "--torque")
    stagger = flag_value(stagger, "angle", "--stagger")
    model = build_model(load_gear_set(config))
    options = {"mesh_model": mesh_model, "torque": torque, "method": method, "checks": checks,
               "stagger": stagger}
    with progress_callback(f"ntv model {mesh_model} ({method})") as progress:
        result = ntv_response(model, freqs, progress=progress, regime_check=regime_check,
                              regime_periods=regime_periods, **options)
    single = ntv_response(model, [time_history], **options) if time_history else None
    if element_forces:
        write_element_forces(result, fmt, out)
    elif fmt is Format.table:
        emit(result.table() + "\n", out)
    elif fmt is Format.json:
        data = result.to_json_dict()
        if single is not None:
            f, cycle, force = single.time_history(time_history, "sp1L")
            data["time_history"] = {
                "mesh_frequency_hz": f,
                "cycle": cycle.tolist(),
                "meshes": [str(m) for m in single.dataset["mesh"].values],
                "force_n": single.dataset["mesh_force_time"].values[0].T.tolist(),
            }
        emit(strict_json(data), out)
    elif fmt is Format.csv:
        emit(result.to_csv(), out)
    else:
        result.save(out)
    if plot is not None:
        from herringbone.plot.ntv import plot_sweep, plot_time_history

        label = f"model {mesh_model} ({method})"
        save_figure(plot_sweep({label: result}), plot)
        if single is not None:
            save_figure(plot_time_history(single, time_history), _time_history_path(plot))
