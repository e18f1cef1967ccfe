"""Running the sections of a report page: one failing section must not hide the others."""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable, Iterable
from pathlib import Path

from herringbone.errors import HerringboneError
from herringbone.report.html import Report


def run_sections(report: Report, path: Path, sections: Iterable[tuple[str, Callable[[], None]]],
                 label: str, progress: Callable[[str], None],
                 digits: int | None = None) -> Path:
    """Run each ``(name, run)`` in turn, rewriting the page after each, then a run-time table.

    A section that raises is reported on the page with its traceback and the others still run;
    at the end one :class:`HerringboneError` names every failed section. ``digits`` rounds the
    seconds of the run-time table (None: as measured).
    """
    timings, failures = [], []
    for name, run in sections:
        progress(f"{label}: {name} ...")
        start = time.perf_counter()
        try:
            run()
        except Exception as exc:  # one failing section must not hide the others
            failures.append(name)
            report.heading(f"{name}: failed")
            report.preformatted("".join(traceback.format_exception(exc)))
        seconds = time.perf_counter() - start
        timings.append([name, seconds if digits is None else round(seconds, digits),
                        "failed" if name in failures else "ok"])
        report.write(path)
    report.heading("Run time")
    report.table(["section", "seconds", "status"], timings)
    report.write(path)
    if failures:
        raise HerringboneError(f"{label}: sections failed: {', '.join(failures)} (see {path})")
    return path
