"""``herringbone phasing CONFIG``: which modes each harmonic can excite, before simulating."""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import Format, check_outputs, emit, flag_value
from herringbone.results.base import strict_json


@app.command("phasing")
def phasing_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    stagger: str | None = typer.Option(
        None, "--stagger",
        help="Left-right stagger: an angle ('90 deg') or plain radians (default: the gear set's)",
    ),
    max_harmonic: int | None = typer.Option(
        None, "--max-harmonic", help="Report l = 1..L (default: the gear set's TE harmonics)"
    ),
    fmt: Format = typer.Option(Format.table, "--format", help="table, json, csv or netcdf"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
) -> None:
    """Selection rules: mode family (IP/SP/CP) and left-right symmetry per harmonic."""
    from herringbone.analysis.selection_rules import selection_rules
    from herringbone.api import load_gear_set
    from herringbone.limits import MAX_HARMONIC, check_count

    check_outputs(fmt, out)
    if max_harmonic is not None:
        check_count(max_harmonic, MAX_HARMONIC, "--max-harmonic", "harmonics")
    harmonics = range(1, max_harmonic + 1) if max_harmonic is not None else None
    gear_set = load_gear_set(config)
    used = flag_value(stagger, "angle", "--stagger")
    rules = selection_rules(gear_set, stagger=used, harmonics=harmonics)
    from herringbone.results.metadata import run_metadata

    meta = run_metadata(gear_set, analysis="selection rules",
                        method="cyclic sectors and left-right parity of the TE phases",
                        stagger=used, speed="not used", damping="not used")
    if fmt is Format.json:
        emit(strict_json({"metadata": meta, **rules.to_dict()}, indent=1), out)
    elif fmt is Format.table:
        emit(rules.table() + "\n", out)
    else:
        from herringbone.cli.tables import rules_dataset, write_dataset

        write_dataset(rules_dataset(rules).assign_attrs(meta), fmt, out)
