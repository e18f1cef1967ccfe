"""``herringbone report CONFIG``: the demo's report for a user's own gear set.

The sections that apply to any config, in the demo's order: natural modes, mesh excitation,
LTI forced response (peaks, figure) with the planet-bearing and support loads (static beside
dynamic), and a Campbell diagram. Each section writes its tables (CSV, netCDF) beside the
report, and the page is rewritten after each one, so an interrupted run keeps what it finished;
a failing section is shown in the page (and the exit status) instead of hiding the others.
The demo's comparisons with the dissertation are left out: they hold for its example only.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from herringbone.errors import ConfigError, HerringboneError
from herringbone.files import write_text_atomic
from herringbone.report.html import Report
from herringbone.report.sections import run_sections

SECTIONS = ("modes", "excitation", "response", "campbell")


@dataclass
class ReportOptions:
    """Sweep sizes of the report (the defaults take a few seconds on the example).

    Attributes
    ----------
    mesh_frequency_hz : (float, float, int)
        Response sweep START, STOP, COUNT (Hz).
    speed_rpm : (float, float, int)
        Campbell speeds START, STOP, COUNT (rpm of the input member).
    """

    mesh_frequency_hz: tuple = (0.0, 10_000.0, 1001)
    speed_rpm: tuple = (0.0, 20_000.0, 41)


class _Context:
    """What the sections share: the gear set, its model and modes (computed once)."""

    def __init__(self, config):
        from herringbone.analysis.modal import modal_analysis
        from herringbone.config.io import load_gear_set
        from herringbone.model.assembly import build_model

        self.gear_set = load_gear_set(config)
        self.model = build_model(self.gear_set)
        self.modes = modal_analysis(self.model)


def _modes(report: Report, out: Path, ctx: _Context, options: ReportOptions) -> None:
    from herringbone.analysis.limits import excited_frequency_limit

    modes, model = ctx.modes, ctx.model
    write_text_atomic(out / "modes.csv", modes.to_csv())
    modes.save(out / "modes.nc")
    limit = excited_frequency_limit(model, options.mesh_frequency_hz[1])
    report.heading("Natural modes")
    report.text(f"{model.dofs.size} DOF; families: {modes.family_counts()}. Modes up to "
                f"{limit:.0f} Hz (highest TE harmonic x top mesh frequency of the sweep):")
    report.preformatted(modes.table(max_frequency_hz=limit))
    ds = modes.dataset.isel(mode=modes.elastic)
    lowest = [f"{f:.0f} Hz ({fam})" for f, fam in
              zip(ds["frequency_hz"].values[:4], ds["family"].values[:4], strict=True)]
    report.key("Lowest elastic natural frequencies", ", ".join(lowest) or "none")
    if ds.sizes["mode"]:
        first = int(ds["mode"].values[0])
        report.figure(modes.plot(first), f"Mode {first}: lowest elastic mode.")


def _excitation(report: Report, out: Path, ctx: _Context, options: ReportOptions) -> None:
    from herringbone.analysis.excitation_summary import excitation_summary

    summary = excitation_summary(ctx.model)
    write_text_atomic(out / "excitation.csv", summary.to_csv())
    report.heading("Mesh excitation")
    report.preformatted(summary.table())
    report.figure(summary.plot(), "Mesh stiffness and transmission error per mesh type.")


def _response(report: Report, out: Path, ctx: _Context, options: ReportOptions) -> None:
    from herringbone.analysis.response import forced_response
    from herringbone.plot.response import plot_response
    from herringbone.results.element_force import element_force_rows

    f = np.linspace(*options.mesh_frequency_hz)
    result = forced_response(ctx.model, f, modal=ctx.modes)
    result.save(out / "response.nc")
    report.heading("Forced response to the phased transmission errors")
    report.text(f"Linear time-invariant steady state, {f.size} mesh frequencies "
                f"{f[0]:g}-{f[-1]:g} Hz (herringbone response).")
    report.preformatted(result.table())
    report.figure(plot_response(result), "Dynamic mesh forces and dynamic factors.")
    kd = result.dataset["dynamic_factor"]
    if np.isfinite(kd.values).any():
        i, j = np.unravel_index(int(np.nanargmax(kd.values)), kd.shape)
        edge = (" (at the end of the sweep: the peak may lie beyond it)"
                if f.size > 1 and i in (0, f.size - 1) else "")
        report.key("Peak dynamic factor K_D (LTI)",
                   f"{float(kd.values[i, j]):.3f} at {kd['mesh'].values[j]!s}, "
                   f"f_m = {f[i]:.0f} Hz{edge}")
    if "element_force" in result.dataset:
        write_text_atomic(out / "element_forces.csv", result.element_forces_csv())
        element_loads_table(report, element_force_rows(result.dataset))


def element_loads_table(report: Report, rows: list[dict]) -> None:
    """The static and dynamic planet-bearing and support loads (``--element-forces``)."""
    report.heading("Planet-bearing and support loads")
    report.text("Static: under the operating torque (deflated static stiffness); dynamic: "
                "largest amplitude over the sweep and where; peak: largest max_t |static + "
                "dynamic|. F_r, F_t, M_r, M_t: radial and tangential axes of each planet "
                "(herringbone response --element-forces).")
    header = ["element", "component", "units", "static", "dynamic", "at f_m (Hz)", "peak",
              "at f_m (Hz)"]

    def num(value):
        return "-" if value is None else f"{value:.4g}"

    def freq(value):
        return "-" if value is None else f"{value:.0f}"

    report.table(header, [[r["element"], r["component"], r["units"], num(r["static"]),
                           num(r["dynamic_max"]), freq(r["at_mesh_frequency_hz"]),
                           num(r["peak_max"]), freq(r["peak_at_mesh_frequency_hz"])]
                          for r in rows])


def _campbell(report: Report, out: Path, ctx: _Context, options: ReportOptions) -> None:
    from herringbone.analysis.campbell import campbell
    from herringbone.analysis.limits import excited_frequency_limit

    speeds = np.linspace(*options.speed_rpm)
    limit = min(excited_frequency_limit(ctx.model, options.mesh_frequency_hz[1]), 15_000.0)
    result = campbell(ctx.model, speeds, max_frequency_hz=limit, modal=ctx.modes)
    result.save(out / "campbell.nc")
    report.heading("Campbell diagram")
    report.text(f"Natural frequencies below {limit:.0f} Hz against the input speed, "
                f"{speeds.size} speeds {speeds[0]:g}-{speeds[-1]:g} rpm (herringbone "
                "campbell); crossings with the mesh orders that the selection rules excite.")
    report.preformatted(result.table())
    report.figure(result.plot(), "Campbell diagram.")


_RUN: dict[str, Callable] = {"modes": _modes, "excitation": _excitation,
                             "response": _response, "campbell": _campbell}


def config_report(config, out: Path, *, sections=None, options: ReportOptions | None = None,
                  progress: Callable[[str], None] = print) -> Path:
    """Write ``out/report.html`` for the gear set ``config``; returns its path.

    Parameters
    ----------
    config : str, Path or dict
        Gear-set TOML file, ``example:NAME`` or a config dict.
    out : Path
        Output folder (created).
    sections : sequence of str, optional
        Names from :data:`SECTIONS` (all by default).
    options : ReportOptions, optional
    progress : callable
        Receives one line per section.

    Raises
    ------
    HerringboneError
        After writing the report, when any section failed (each failure is in the report).
    """
    chosen = list(SECTIONS if sections is None else sections)
    unknown = sorted(set(chosen) - set(SECTIONS))
    if unknown:
        raise HerringboneError(f"--section: unknown {unknown}; choose from {list(SECTIONS)}")
    options = options or ReportOptions()
    ctx = _Context(config)  # a bad config is one line before anything is written
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:  # a file on the way, /proc, a read-only file system
        raise ConfigError("--out", f"cannot create folder {str(out)!r}: "
                          f"{exc.strerror or exc}") from None
    path = out / "report.html"
    gs = ctx.gear_set
    report = Report(f"herringbone report: {gs.name}")
    report.text(f"{gs.description or gs.name}: {gs.kind}, {gs.planets.count} planets, "
                f"{gs.sun.teeth}/{gs.planet.teeth}/{gs.ring.teeth} teeth, input "
                f"{gs.operating.input_member}, fixed {gs.operating.fixed_member}, torque "
                f"{gs.operating.input_torque:g} N m. Tables are written beside this page as "
                "CSV and netCDF.")
    sections = [(name, lambda name=name: _RUN[name](report, out, ctx, options))
                for name in SECTIONS if name in chosen]
    return run_sections(report, path, sections, "report", progress, digits=2)
