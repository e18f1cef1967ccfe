"""``herringbone campbell CONFIG``: natural frequencies against input speed (Campbell diagram)."""

from __future__ import annotations

from pathlib import Path

import typer

from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    check_outputs,
    parse_range,
    progress_callback,
    save_figure,
    write_result,
)


@app.command("campbell")
def campbell_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    speed_rpm: str = typer.Option(
        "0:20000:201", "--speed-rpm", help="Input speeds START:STOP:COUNT, rpm"
    ),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot", help="Draw the diagram to FILE (png/pdf)"),
    max_frequency: float | None = typer.Option(
        None, "--max-frequency",
        help="Keep branches below this frequency, Hz (default: the highest order line's top)",
    ),
    all_branches: bool = typer.Option(False, "--all", help="Keep every branch (no limit)"),
    orders: str = typer.Option("1,2,3", "--orders", help="Mesh orders of the lines, e.g. 1,2,3"),
    all_crossings: bool = typer.Option(
        False, "--all-crossings",
        help="Table: every crossing, not only those the selection rules say are excited",
    ),
    method: str = typer.Option(
        "continuation", "--method",
        help="continuation (in speed, default) or full (every speed solved, then tracked)",
    ),
) -> None:
    """Gyroscopic natural frequencies against input speed, tracked, with mesh-order crossings.

    By default only branches below the top of the highest mesh-order line are kept (--all:
    every branch) and the table lists the crossings the selection rules say are excited
    (--all-crossings: every one). Mesh order l is shaft order l x Z_s |n_s - n_c| / n_input
    of the input member; the table and figure name both.

    JSON: {"speed_rpm": [..], "frequency_hz": [[..]] (indexed [speed][branch]), "family": [..],
    "direction": [..], "crossings": [{"speed_rpm", "frequency_hz", "order", "branch",
    "excitable"}], ...}.
    """
    from herringbone.analysis.campbell import METHODS, campbell
    from herringbone.api import build_model, load_gear_set
    from herringbone.errors import ConfigError
    from herringbone.limits import MAX_CAMPBELL_SPEEDS, MAX_HARMONIC, MAX_SPEED_RPM

    check_outputs(fmt, out, plot)
    if method not in METHODS:
        raise ConfigError("--method", f"unknown method {method!r}; choose one of "
                          f"{', '.join(METHODS)}")
    speeds = parse_range(speed_rpm, "--speed-rpm", MAX_CAMPBELL_SPEEDS, MAX_SPEED_RPM)
    try:
        order_list = tuple(int(o) for o in orders.split(",") if o.strip())
    except ValueError:
        raise ConfigError("--orders", f"expected integers like 1,2,3, got {orders!r}") from None
    if not order_list:
        raise ConfigError("--orders", "give at least one mesh order")
    if len(order_list) > 20 or any(not 1 <= o <= MAX_HARMONIC for o in order_list):
        raise ConfigError("--orders", f"give 1 to 20 orders within 1..{MAX_HARMONIC}")
    if max_frequency is not None and not 0 < max_frequency <= 1e6:
        raise ConfigError("--max-frequency", f"must lie in (0, 1e6] Hz, got {max_frequency}")
    model = build_model(load_gear_set(config))
    limit = None
    if not all_branches:
        # Nothing above the top of the highest order line can be crossed by it.
        top_mesh = model.kinematics.mesh / 60.0 * float(speeds.max())
        limit = max_frequency or (max(order_list) * top_mesh if top_mesh > 0 else None)
    with progress_callback("campbell") as progress:
        result = campbell(model, speeds, max_frequency_hz=limit, orders=order_list,
                          progress=progress, method=method)
    write_result(result, fmt, out, result.table(all_crossings=all_crossings), result.to_json())
    if plot is not None:
        save_figure(result.plot(max_frequency_hz=limit), plot)
