"""``herringbone modes CONFIG``: natural modes, families and strain energy."""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import Format, check_outputs, save_figure, write_result


@app.command("modes")
def modes_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot", help="Draw a mode shape to FILE (png/pdf)"),
    mode: int = typer.Option(0, "--mode", help="Mode to plot (default: first elastic)"),
    max_frequency: float | None = typer.Option(
        None, "--max-frequency",
        help="Table: list modes up to this frequency, Hz (default: highest TE harmonic x 10 kHz)",
    ),
    all_modes: bool = typer.Option(False, "--all", help="Table: list every mode"),
    animate: Path | None = typer.Option(
        None, "--animate", help="Animate the mode of --mode to FILE (.gif or .html)"
    ),
    export: Path | None = typer.Option(
        None, "--export", help="Write node positions and mode shapes to FILE (.unv, UFF 15/55)"
    ),
) -> None:
    """Natural frequencies, mode families, symmetry and modal strain energy."""
    from herringbone.analysis.limits import excited_frequency_limit
    from herringbone.api import load_gear_set, modal_analysis
    from herringbone.errors import ConfigError
    from herringbone.model.assembly import build_model

    check_outputs(fmt, out, plot)
    if max_frequency is not None and not max_frequency > 0:
        raise ConfigError("--max-frequency", f"must be > 0 Hz, got {max_frequency}")
    if animate is not None and animate.suffix.lower() not in (".gif", ".html"):
        raise ConfigError("--animate", f"write a .gif or .html file, got {animate.name!r}")
    if export is not None and export.suffix.lower() not in (".unv", ".uff"):
        raise ConfigError("--export", f"write a .unv (UFF) file, got {export.name!r}")
    model = build_model(load_gear_set(config))
    result = modal_analysis(model)
    n = result.dataset.sizes["mode"]
    if mode < 0 or mode > n:
        raise ConfigError("--mode", f"no mode {mode}; the model has modes 1 to {n} "
                          "(0: the first elastic mode)")
    limit = None if all_modes else (max_frequency or excited_frequency_limit(model))
    text = result.table(limit)
    if limit is not None:
        above = int((result.frequency_hz > limit).sum())
        if above:
            why = ("the --max-frequency limit" if max_frequency is not None else
                   "beyond the excitation: highest TE harmonic x 10 kHz")
            text += f"\n({above} more modes above {limit:g} Hz, {why}; --all lists them)"
    write_result(result, fmt, out, text, result.to_json())
    index = mode if mode > 0 else int(result.dataset["mode"].values[result.elastic][0])
    if plot is not None:
        save_figure(result.plot(index), plot)
    if animate is not None:
        from herringbone.plot.mode_animation import save_mode_animation

        save_mode_animation(result, index, animate)
    if export is not None:
        from herringbone.results.mode_export import write_uff

        write_uff(result, export)
