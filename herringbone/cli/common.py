"""Helpers shared by the CLI commands: loading, ranges, output."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from enum import StrEnum
from pathlib import Path

import numpy as np

from herringbone.errors import ConfigError


class Format(StrEnum):
    table = "table"
    json = "json"
    csv = "csv"
    netcdf = "netcdf"


def parse_range(text: str, option: str, max_count: int | None = None,
                max_value: float | None = None) -> np.ndarray:
    """``START:STOP:COUNT`` to ``numpy.linspace(START, STOP, COUNT)``, bounded.

    ``COUNT`` and the values are checked against ``max_count`` and ``max_value`` (default
    :data:`herringbone.limits.MAX_SWEEP_POINTS` and no bound) before anything is allocated.
    """
    from herringbone.limits import MAX_SWEEP_POINTS, check_count

    parts = text.split(":")
    try:
        if len(parts) != 3 or len(text) > 100:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise ConfigError(option, f"expected START:STOP:COUNT, got {text[:100]!r}") from None
    if not np.isfinite([start, stop]).all() or stop < start:
        raise ConfigError(option, f"need finite START <= STOP, got {text!r}")
    check_count(count, max_count or MAX_SWEEP_POINTS, option, "points")
    if max_value is not None and max(abs(start), abs(stop)) > max_value:
        raise ConfigError(option, f"values must lie within +-{max_value:g}, got {text!r}")
    if count > 1 and stop == start:
        raise ConfigError(option, f"COUNT {count} points need STOP > START, got {text!r}")
    return np.linspace(start, stop, count)


def flag_value(text: str | None, kind: str, option: str) -> float | None:
    """A flag's value in SI: a plain number (SI, angles in radians) or a unit string.

    ``--stagger "90 deg"``, ``--torque "2 kN*m"``, ``--torque 2000``; ``None`` stays ``None``.
    """
    if text is None:
        return None
    from herringbone.units import to_si

    text = text.strip()
    try:
        value: float | str = float(text)
    except ValueError:
        value = text
    return to_si(value, kind, option)


def check_plot_path(path: Path | None, option: str = "--plot") -> None:
    """Check a figure path before computing: a format matplotlib writes, a writable place."""
    if path is None:
        return
    from herringbone.files import check_output_path

    suffix = path.suffix.lower().lstrip(".")
    allowed = ("png", "pdf", "svg", "jpg", "jpeg", "eps", "ps", "tif", "tiff", "webp")
    if suffix not in allowed:
        raise ConfigError(
            option, f"cannot draw to {path.name!r}: use one of .{', .'.join(allowed[:4])}, ..."
        )
    check_output_path(path, option)


def check_out_path(path: Path | None, option: str = "--out") -> None:
    """Check an output path before computing (not a directory, not under a file)."""
    if path is not None:
        from herringbone.files import check_output_path

        check_output_path(path, option)


def strict_json_text(text: str) -> str:
    """JSON text with every NaN or infinity replaced by ``null`` (RFC 8259 JSON)."""
    import json
    import math

    def clean(value):
        if isinstance(value, float):
            return value if math.isfinite(value) else None
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items()}
        if isinstance(value, list):
            return [clean(v) for v in value]
        return value

    indent = 1 if text.startswith("{\n") or text.startswith("[\n") else None
    return json.dumps(clean(json.loads(text)), allow_nan=False, indent=indent)


def check_writable(out: Path | None, option: str = "--out") -> None:
    """Raise a one-line :class:`ConfigError` for ``option`` if ``out`` cannot be a file."""
    check_out_path(out, option)


def emit(text: str, out: Path | None, option: str = "--out") -> None:
    """Write ``text`` to ``out`` (atomically: a failed write keeps the old file) or stdout;
    ``option`` is the flag named on failure."""
    text = text if text.endswith("\n") else text + "\n"
    if out is None:
        sys.stdout.write(text)
    else:
        from herringbone.files import write_text_atomic

        write_text_atomic(out, text, option)


def write_result(result, fmt: Format, out: Path | None, table: str, json_text: str,
                 metadata: dict | None = None) -> None:
    """Write a results object as the table or JSON text given, CSV, or netCDF (``out``).

    Every results object answers ``to_csv()`` and ``save(path)``; the table and JSON texts
    are the command's own. JSON is strict (no NaN or infinity). ``metadata``
    (:func:`herringbone.results.metadata.run_metadata`) is added where the result lacks it:
    to the dataset's attributes (netCDF global attributes) and as the JSON ``"metadata"``.
    """
    if metadata:
        result = _with_metadata(result, metadata)
        json_text = json_with_metadata(json_text, metadata)
    if fmt is Format.table:
        emit(table, out)
    elif fmt is Format.json:
        emit(strict_json_text(json_text), out)
    elif fmt is Format.csv:
        emit(result.to_csv(), out)
    else:
        require_out_for_netcdf(fmt, out)
        result.save(out)


def json_with_metadata(json_text: str, metadata: dict) -> str:
    """``json_text`` (an object) with ``"metadata"`` first, unless it has one already."""
    import json

    doc = json.loads(json_text)
    if not isinstance(doc, dict) or "metadata" in doc:
        return json_text
    indent = 1 if json_text.startswith("{\n") else None  # keep the command's layout
    return json.dumps({"metadata": metadata, **doc}, indent=indent)


def _with_metadata(result, metadata: dict):
    """``result`` whose dataset (attribute, or method building it) carries ``metadata``."""
    import xarray as xr

    dataset = getattr(result, "dataset", None)
    if isinstance(dataset, xr.Dataset):
        for key, value in metadata.items():
            dataset.attrs.setdefault(key, value)
        return result
    if callable(dataset):  # results that build their dataset on demand (calibration)
        return _SavedWith(result, metadata)
    return result


class _SavedWith:
    """A result whose ``save`` writes its dataset with ``metadata`` attributes added."""

    def __init__(self, result, metadata: dict):
        self._result, self._metadata = result, metadata

    def __getattr__(self, name):
        return getattr(self._result, name)

    def save(self, path):
        from herringbone.results.io import save_dataset

        ds = self._result.dataset()
        return save_dataset(ds.assign_attrs(
            {k: v for k, v in self._metadata.items() if k not in ds.attrs}), path)


def save_figure(fig, path: Path) -> None:
    """Save a matplotlib figure (atomically) and close it.

    Text is drawn literally (no mathtext): titles carry user text such as gear-set names,
    and a ``$`` there must not fail to parse as TeX.
    """
    import matplotlib.pyplot as plt
    from matplotlib.text import Text

    for text in fig.findobj(Text):
        text.set_parse_math(False)

    from herringbone.files import atomic_output

    try:
        with atomic_output(path, "--plot") as tmp:
            fig.savefig(tmp, dpi=130, bbox_inches="tight", format=path.suffix.lstrip(".").lower())
    finally:
        plt.close(fig)


def require_out_for_netcdf(fmt: Format, out: Path | None) -> None:
    """Refuse --format netcdf without --out, and an --out that cannot be written."""
    if fmt is Format.netcdf and out is None:
        raise ConfigError("--out", "--format netcdf needs --out FILE.nc")
    check_out_path(out)


def check_outputs(fmt: Format, out: Path | None, plot: Path | None = None) -> None:
    """Every output check of a command, run before anything is computed."""
    require_out_for_netcdf(fmt, out)
    check_plot_path(plot)


class _ProgressBar:
    """``progress(done, total)``; ``progress.note(text)`` shows what one long step is doing
    beside the description (analyses that look for ``note`` call it, others ignore it)."""

    def __init__(self, bar, task, description: str):
        self._bar, self._task, self._description = bar, task, description

    def __call__(self, done, total) -> None:
        self._bar.update(self._task, completed=done, total=total)

    def note(self, text: str | None) -> None:
        self._bar.update(self._task, description=(
            f"{self._description} ({text})" if text else self._description))


@contextmanager
def progress_callback(description: str) -> Iterator[Callable[[int, int], None]]:
    """A ``progress(done, total)`` callback drawing a rich progress bar on standard error,
    with ``.note(text)`` for the state of a long step (the time integration's period).

    The bar shows only on a terminal (not in pipes, logs or tests).
    """
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    console = Console(stderr=True)
    columns = (
        "{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=console, disable=not console.is_terminal) as bar:
        task = bar.add_task(description, total=None)
        yield _ProgressBar(bar, task, description)
