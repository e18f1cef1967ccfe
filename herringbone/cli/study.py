"""``herringbone study STUDY.toml`` and ``herringbone study-report STORE``."""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli.app import app


def default_store(source: str) -> Path:
    """``STUDY.study`` in the current folder (``NAME.study`` for ``example:NAME``)."""
    stem = source.split(":", 1)[1] if source.startswith("example:") else Path(source).stem
    return Path(f"{stem}.study")


@app.command("study")
def study_command(
    study: str = typer.Argument(..., help="Study TOML file or example:NAME"),
    out: Path | None = typer.Option(
        None, "--out", help="Study store folder (default: STUDY.study here)"
    ),
    scheduler: str | None = typer.Option(
        None, "--scheduler", help="Run on a Dask cluster: scheduler address (tcp://host:8786)"
    ),
    workers: int | None = typer.Option(
        None, "--workers", help="Local process-pool size (default: number of CPUs)"
    ),
    serial: bool = typer.Option(False, "--serial", help="Run the cases one by one in-process"),
    resume: bool = typer.Option(
        False, "--resume", help="Continue an interrupted study: stored cases are kept"
    ),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar"),
) -> None:
    """Run a design study; each case is stored as it finishes (see docs/studies.md)."""
    from herringbone.errors import ConfigError
    from herringbone.study.cases import expand_cases
    from herringbone.study.runner import run_study
    from herringbone.study.schema import load_study

    if serial and scheduler is not None:
        raise ConfigError("--serial", "cannot be combined with --scheduler")
    executor = "serial" if serial else ("dask" if scheduler is not None else "process")
    definition = load_study(study)
    store = out if out is not None else default_store(study)
    try:
        summary = run_study(
            definition,
            store,
            executor=executor,
            workers=workers,
            scheduler=scheduler,
            resume=resume,
            progress=not quiet,
        )
    except KeyboardInterrupt:
        from herringbone.study.store import StudyStore

        stored = len(StudyStore(store).stored_ids())
        typer.echo(
            f"interrupted: {stored} of {len(expand_cases(definition))} cases are stored in "
            f"{store}; continue with: herringbone study {study} --out {store} --resume",
            err=True,
        )
        # SystemExit passes typer's non-standalone handling, which turns Exit codes into
        # return values; herringbone.cli.main maps it to the exit status.
        raise SystemExit(130) from None
    typer.echo(summary.line(), err=True)
    if summary.computed:
        typer.echo(summary.cost_line(), err=True)
    if summary.failed:
        typer.echo(
            f"{summary.failed} cases failed; their errors: herringbone study-report {store}",
            err=True,
        )
    typer.echo(str(store))


@app.command("study-report")
def study_report_command(
    store: Path = typer.Argument(..., help="Study store folder written by `herringbone study`"),
    out: Path | None = typer.Option(
        None, "--out", help="Report folder (default: STORE/report)"
    ),
) -> None:
    """Tables, sensitivity plots, best and worst cases of a study (HTML, CSV, text)."""
    from herringbone.study.report import study_report, text_report
    from herringbone.study.store import open_study

    dataset = open_study(store)
    folder = out if out is not None else store / "report"
    path = study_report(dataset, folder, store=store)
    typer.echo(text_report(dataset))
    typer.echo(f"wrote {path}", err=True)
