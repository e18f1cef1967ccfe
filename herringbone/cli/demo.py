"""``herringbone demo``: the bundled example end to end into one HTML report."""

from __future__ import annotations

import time
from pathlib import Path

import typer

from herringbone.cli.app import app


@app.command("demo")
def demo_command(
    out: Path = typer.Option(Path("herringbone-demo"), "--out", help="Output folder"),
    section: list[str] | None = typer.Option(
        None, "--section", help="Run only this section (repeatable): modes, excitation, "
        "response, campbell, ntv, study"
    ),
) -> None:
    """Modes, forced response, Campbell diagram, nonlinear models, a small study.

    The bundled example only; `herringbone report CONFIG --out DIR` makes the sections that
    apply for your own config.
    """
    from herringbone.demo import run_demo

    start = time.perf_counter()
    path = run_demo(out, progress=lambda msg: typer.echo(msg, err=True), sections=section or None)
    typer.echo(f"wrote {path} ({time.perf_counter() - start:.1f} s)")
