"""``herringbone error-response CONFIG``: dynamics excited by errors that turn with members."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer

from herringbone.cli.app import app
from herringbone.cli.common import (
    Format,
    check_outputs,
    flag_value,
    parse_range,
    progress_callback,
    save_figure,
    write_result,
)
from herringbone.errors import ConfigError
from herringbone.results.metadata import run_metadata


@app.command("error-response")
def error_response_command(
    config: str = typer.Argument(..., help="Gear-set TOML file or example:NAME"),
    mesh_freq: str = typer.Option("2000", "--mesh-freq",
                                  help="Mesh frequencies START:STOP:COUNT or VALUE, Hz (> 0)"),
    mesh_model: str = typer.Option(
        "lti", "--mesh-model", help="lti (constant stiffness), ltv (k(t): sidebands) or ntv "
        "(k(t) with tooth separation: periodic steady state over the common period)"),
    sidebands: int = typer.Option(2, "--sidebands", help="Sidebands per side (ltv), 0..12"),
    harmonics: int = typer.Option(8, "--harmonics", help="Mesh harmonics of the ntv solve, 1..32"),
    torque: str | None = typer.Option(
        None, "--torque", help="Input torque ('2 kN*m' or plain N m; default: operating)"),
    fmt: Format = typer.Option(Format.table, "--format", help="Output format"),
    out: Path | None = typer.Option(None, "--out", help="Write output to FILE"),
    plot: Path | None = typer.Option(None, "--plot",
                                     help="Draw the spectra (first frequency) to FILE"),
) -> None:
    """Steady-state lines at the rotation orders of runout, indexing and roundness errors.

    JSON: {"mesh_frequency_hz": [..], "line_order": [..] (mesh orders), "spectrum_n":
    [[[..]]] (indexed [frequency][line][mesh]), "planet_load_max_n", "dynamic_load_factor"
    ([frequency][planet]), "k_gamma_dynamic", "contact_loss" ([frequency]), ...}; with
    --mesh-model ntv also "separation_fraction" ([frequency][mesh]), "mean_mesh_force_n",
    "newton_iterations", "converged", "method" ("harmonic balance", "harmonic balance from
    time integration" or "time integration": where teeth separate) and "periodicity" (the
    time integration's measured periodicity, null where none ran).
    """
    from herringbone.analysis.error_response import error_response
    from herringbone.api import build_model, load_gear_set
    from herringbone.cli.load_sharing import MAX_COUNT
    from herringbone.limits import MAX_MESH_FREQUENCY_HZ

    check_outputs(fmt, out, plot)
    if ":" in mesh_freq:
        freqs = parse_range(mesh_freq, "--mesh-freq", MAX_COUNT, MAX_MESH_FREQUENCY_HZ)
    else:
        try:
            freqs = np.array([float(mesh_freq)])
        except ValueError:
            raise ConfigError("--mesh-freq", f"expected START:STOP:COUNT or VALUE, got "
                              f"{mesh_freq!r}") from None
    if not np.isfinite(freqs).all() or (freqs <= 0).any():
        raise ConfigError("--mesh-freq", "mesh frequencies must be finite and > 0 Hz")
    if freqs.max() > MAX_MESH_FREQUENCY_HZ:
        raise ConfigError("--mesh-freq", f"{freqs.max():g} Hz is above the limit "
                          f"{MAX_MESH_FREQUENCY_HZ:g} Hz")
    torque_nm = flag_value(torque, "torque", "--torque")
    if torque_nm is not None and not torque_nm > 0:
        raise ConfigError("--torque", f"the input torque must be > 0 N m, got {torque!r}")
    if mesh_model not in ("lti", "ltv", "ntv"):
        raise ConfigError("--mesh-model", f"expected lti, ltv or ntv, got {mesh_model!r}")
    if not 1 <= harmonics <= 32:
        raise ConfigError("--harmonics", f"must be 1..32, got {harmonics}")
    if not 0 <= sidebands <= 12:
        raise ConfigError("--sidebands", f"must be 0..12, got {sidebands}")
    model = build_model(load_gear_set(config))
    with progress_callback("periodic solve") as progress:
        result = error_response(model, freqs, mesh_model=mesh_model, sidebands=sidebands,
                                torque=torque_nm, harmonics=harmonics if mesh_model == "ntv"
                                else None, progress=progress)
    if "converged" in result.dataset and not result.dataset["converged"].values.all():
        bad = result.dataset["mesh_frequency"].values[~result.dataset["converged"].values]
        typer.echo(f"warning: the periodic solve did not converge at {len(bad)} mesh "
                   f"frequencies (first {bad[0]:g} Hz; teeth separate there): those points "
                   "are flagged converged = false", err=True)
    loss = result.dataset["contact_loss"].values.astype(bool)
    if mesh_model != "ntv" and loss.any():
        bad = result.dataset["mesh_frequency"].values[loss]
        typer.echo(f"warning: a mesh force reaches zero at {len(bad)} mesh frequencies (first "
                   f"{bad[0]:g} Hz): the {mesh_model} superposition does not hold there (teeth "
                   "separate); those points are flagged contact_loss, their dynamic loads are "
                   "not a solution: use --mesh-model ntv", err=True)
    write_result(result, fmt, out, result.table(), result.to_json(), metadata=run_metadata(
        model, analysis="manufacturing-error response", method=mesh_model, torque=torque_nm,
        speed="the input speed follows each mesh frequency (error orders are shaft orders)"))
    if plot is not None:
        save_figure(result.plot(), plot)
