"""``herringbone ntv-branch CONFIG``: follow the NTV response through folds, with stability."""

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
from herringbone.results.labels import mesh_for
from herringbone.results.metadata import damping_text, run_metadata


def _parse_span(text: str) -> tuple[float, float, int | None]:
    """``START:STOP:COUNT`` (the sweep syntax of every command; COUNT: the most points along
    the branch, whose steps adapt) or ``START:STOP``; START may lie above STOP (the branch
    then runs down). Returns START, STOP and COUNT (None without it)."""
    from herringbone.limits import MAX_MESH_FREQUENCY_HZ

    parts = text.split(":")
    if len(parts) not in (2, 3) or len(text) > 100:
        raise ConfigError("--mesh-freq", f"expected START:STOP:COUNT (or START:STOP) in Hz, "
                                         f"got {text[:100]!r}")
    try:
        start, stop = float(parts[0]), float(parts[1])
    except ValueError:
        raise ConfigError("--mesh-freq", f"expected START:STOP:COUNT (or START:STOP) in Hz, "
                                         f"got {text!r}") from None
    if not (start > 0 and stop > 0) or start == stop or not all(
            map(lambda v: v < float("inf"), (start, stop))):
        raise ConfigError("--mesh-freq", f"need two different finite frequencies > 0 Hz, "
                                         f"got {text!r}")
    if max(start, stop) > MAX_MESH_FREQUENCY_HZ:  # with or without COUNT
        raise ConfigError("--mesh-freq", f"frequencies must be at most "
                                         f"{MAX_MESH_FREQUENCY_HZ:g} Hz, got {text!r}")
    count = None
    if len(parts) == 3:  # messages quote the flag as typed
        try:
            count = int(parts[2])
        except ValueError:
            raise ConfigError("--mesh-freq", f"COUNT (the most points along the branch) must "
                                             f"be a whole number, got {text!r}") from None
        if not 3 <= count <= MAX_BRANCH_POINTS:
            raise ConfigError("--mesh-freq", f"COUNT (the most points along the branch) must "
                                             f"be 3 to {MAX_BRANCH_POINTS}, got {text!r}")
    return start, stop, count


DEFAULT_MAX_POINTS = 400
MAX_BRANCH_POINTS = 5000


@app.command("ntv-branch")
def ntv_branch_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    mesh_freq: str = typer.Option(
        ..., "--mesh-freq",
        help="START:STOP:COUNT, Hz: the branch runs from START towards STOP (START > STOP "
             "runs down) with at most COUNT points (its steps adapt); START:STOP takes "
             "COUNT from --max-points"),
    mesh_model: str = typer.Option("II", "--mesh-model", help="Mesh model I, II, III or IV"),
    torque: float | None = typer.Option(None, "--torque",
                                        help="Input torque, N m (selects a load case)"),
    harmonics: int = typer.Option(16, "--harmonics", help="Harmonics of the balance"),
    stability: bool = typer.Option(True, "--stability/--no-stability",
                                   help="Floquet multipliers at every point"),
    max_points: int | None = typer.Option(
        None, "--max-points", help="Most points along the branch (default 400; or COUNT of "
        "--mesh-freq)"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot",
                                     help="Draw the branch to FILE (stable solid, unstable "
                                          "dashed)"),
    mesh: list[str] = typer.Option(["sp1L"], "--mesh", help="Mesh(es) to plot"),
) -> None:
    """Pseudo-arc-length continuation of the periodic response: folds, jumps, stability.

    JSON: {"mesh_frequency_hz": [..] (arc order), "force_max_n": [[..]], "stable": [..],
    "max_multiplier": [..], "bifurcation": [..], "folds": [{"mesh_frequency_hz", "jump"}],
    "jump_up_hz": [..], "jump_down_hz": [..], ...}.
    """
    from herringbone.analysis.ntv import MESH_MODELS, ntv_system
    from herringbone.analysis.ntv.branch import ntv_branch
    from herringbone.api import build_model, load_gear_set

    require_out_for_netcdf(fmt, out)
    if mesh_model not in MESH_MODELS:
        raise ConfigError("--mesh-model", f"expected one of I, II, III, IV, got {mesh_model!r}")
    if not 1 <= harmonics <= 128:
        raise ConfigError("--harmonics", f"must be 1..128, got {harmonics}")
    if max_points is not None and max_points < 3:
        raise ConfigError("--max-points", f"must be >= 3, got {max_points}")
    start, stop, count = _parse_span(mesh_freq)
    if count is not None and max_points is not None and count != max_points:
        raise ConfigError("--max-points", f"{max_points} contradicts COUNT {count} of "
                                          "--mesh-freq; give one of them")
    max_points = count or max_points or DEFAULT_MAX_POINTS
    model = build_model(load_gear_set(config))
    try:  # "sp1L" (the default) names "sp1" on a single-sided set
        mesh = [mesh_for(model.meshes.labels, m) for m in mesh]
    except ConfigError as exc:
        raise ConfigError("--mesh", exc.problem) from None
    system = ntv_system(model, mesh_model, torque=torque)
    with progress_callback(f"ntv-branch model {mesh_model} (stability)") as progress:
        result = ntv_branch(system, start, stop, n_harmonics=harmonics, stability=stability,
                            max_points=max_points, progress=progress)
    meta = run_metadata(
        model, analysis="nonlinear time-varying branch (pseudo-arc-length continuation)",
        method=f"harmonic balance, mesh model {mesh_model}",
        torque=float(system.excitation.torque),
        speed=("the input speed follows each mesh frequency (gyroscopic terms)"
               if system.gyroscopic else "no gyroscopic terms"),
        damping=damping_text(model.gear_set.damping).replace("a K +", "a K(t) +"))
    write_result(result, fmt, out, result.table(), result.to_json(), metadata=meta)
    if plot is not None:
        save_figure(result.plot(meshes=mesh, title=f"model {mesh_model}"), plot)
