"""``herringbone excitation CONFIG``: mesh stiffness and transmission error per mesh type."""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import Format, check_outputs, emit, flag_value, save_figure


@app.command("excitation")
def excitation_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(
        None, "--plot", help="Draw k(t) and TE(t) over a mesh cycle to FILE (png/pdf)"
    ),
    torque: str | None = typer.Option(
        None, "--torque",
        help="Input torque ('2 kN*m' or plain N m): picks that load case; sets the static load",
    ),
) -> None:
    """Mean mesh stiffness (and how it was obtained), contact ratios, stiffness and
    transmission-error harmonics of the sun-planet and ring-planet meshes."""
    from herringbone.analysis.excitation_summary import excitation_summary
    from herringbone.config.io import load_gear_set
    from herringbone.model.assembly import build_model

    check_outputs(fmt, out, plot)
    model = build_model(load_gear_set(config))
    summary = excitation_summary(model, torque=flag_value(torque, "torque", "--torque"))
    from herringbone.results.metadata import run_metadata

    meta = run_metadata(model, analysis="mesh excitation", method="excitation tables",
                        torque=summary.torque, speed="not used", damping="not used")
    if fmt is Format.table:
        emit(summary.table() + "\n", out)
    elif fmt is Format.json:
        from herringbone.results.base import strict_json

        emit(strict_json({"metadata": meta, **summary.to_json_dict()}, indent=2), out)
    elif fmt is Format.csv:
        emit(summary.to_csv(), out)
    else:
        from herringbone.cli.tables import excitation_dataset, write_dataset

        write_dataset(excitation_dataset(summary).assign_attrs(meta), fmt, out)
    if plot is not None:
        save_figure(summary.plot(), plot)
