"""``herringbone ring CONFIG``: the elastic ring's Craig-Bampton convergence and rim modes."""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    progress_callback,
    require_out_for_netcdf,
    save_figure,
    write_result,
)
from herringbone.errors import ConfigError
from herringbone.results.metadata import run_metadata


def _limits(texts: list[str]) -> list[float]:
    """The repeated ``--limits`` values (Hz); a comma list in one value, the former form,
    is read too."""
    try:
        values = [float(x) for text in texts for x in text.split(",") if x.strip()]
    except ValueError:
        raise ConfigError(
            "--limits", f"expected frequencies in Hz (repeat the flag), got {texts!r}"
        ) from None
    if not values:
        raise ConfigError("--limits", "give at least one frequency")
    if not all(0 < v < float("inf") for v in values):
        raise ConfigError("--limits", f"frequencies must be finite and > 0 Hz, got {values}")
    return values


@app.command("ring")
def ring_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    limits: list[str] = typer.Option(
        ["5000", "10000", "20000", "40000"], "--limits",
        help="Fixed-interface mode limit to try, Hz; repeat the flag for several "
             "(--limits 5000 --limits 10000), like every list flag",
    ),
    max_frequency: float = typer.Option(
        5000.0, "--max-frequency", help="Compare system frequencies up to this, Hz"
    ),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(
        None, "--plot", help="Draw the rims of the lowest elastic modes to FILE (png/pdf)"
    ),
) -> None:
    """Elastic ring: Craig-Bampton convergence against the full FE model, rim mode shapes.

    The config's [ring.elastic] block is used even when ring.model is "rigid".
    """
    from herringbone.analysis.ring import elastic_variant, rim_shapes, ring_convergence
    from herringbone.api import load_gear_set
    from herringbone.model.assembly import build_model

    require_out_for_netcdf(fmt, out)
    gear_set = load_gear_set(config)
    with progress_callback("ring: full FE model, then each mode limit") as progress:
        result = ring_convergence(gear_set, _limits(limits), max_frequency, progress=progress)
    write_result(result, fmt, out, result.table(), result.to_json(), metadata=run_metadata(
        gear_set, analysis="elastic ring convergence", method="Craig-Bampton against full FE",
        speed="at rest (no gyroscopic terms)", damping="undamped"))
    if plot is not None:
        from herringbone.analysis.modal import modal_analysis

        model = build_model(elastic_variant(gear_set))
        modal = modal_analysis(model)
        first = modal.dataset["mode"].values[modal.elastic][:6]
        save_figure(rim_shapes(model, modal, first).plot(), plot)
