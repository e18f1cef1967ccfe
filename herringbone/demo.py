"""``herringbone demo``: the sondkar2012 example end to end, into one HTML report.

Sections run in order; each writes its tables (CSV/netCDF) next to the report and adds its
figures and tables to it. The report is rewritten after every section, so an interrupted demo
keeps what it finished; a failing section is reported in the page and in the exit status
instead of hiding the others.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path

from herringbone.errors import HerringboneError
from herringbone.report.html import Report
from herringbone.report.sections import run_sections

EXAMPLE = "example:sondkar2012"


def modes_section(report: Report, out: Path) -> None:
    """Natural modes, families and modal strain energy (Tables 2.3, 2.4; Fig. 2.16)."""
    import numpy as np

    from herringbone.api import build_model, load_gear_set, modal_analysis
    from herringbone.plot.strain_energy import plot_mesh_strain_energy

    model = build_model(load_gear_set(EXAMPLE))
    modes = modal_analysis(model)
    (out / "modes.csv").write_text(modes.to_csv())
    modes.save(out / "modes.nc")
    report.heading("Natural modes and modal strain energy (Tables 2.3, 2.4; Fig. 2.16)")
    counts = modes.family_counts()
    report.text(
        f"{model.dofs.size} DOF; families: {counts}. Rotational-axial = the dissertation's "
        "in-phase, translational-tilting = sequentially phased (pairs), planet = counter-phased. "
        "docs/validation.md sets these beside Table 2.3."
    )
    report.preformatted(modes.table(max_frequency_hz=12_000))
    ds_elastic = modes.dataset.isel(mode=modes.elastic)
    lowest, seen = [], set()
    for f_hz, family in zip(ds_elastic["frequency_hz"].values, ds_elastic["family"].values,
                            strict=True):
        if round(float(f_hz), 1) not in seen and len(lowest) < 4:
            seen.add(round(float(f_hz), 1))
            lowest.append(f"{f_hz:.0f} Hz ({family})")
    report.key("Lowest elastic natural frequencies", ", ".join(lowest))
    first = int(modes.dataset["mode"].values[modes.elastic][0])
    report.figure(modes.plot(first), f"Mode {first}: lowest elastic mode.")
    ds = modes.dataset
    mesh_share = ds["energy"].sel(category="mesh").values
    f = ds["frequency_hz"].values
    # The two mesh-dominated modes nearest the dissertation's 8398 Hz and 9451 Hz (Fig. 2.16).
    picks = []
    for target, family in ((8398.0, "planet"), (9451.0, "translational-tilting")):
        ok = np.flatnonzero((ds["family"].values == family) & (mesh_share > 0.8))
        picks.append(int(ds["mode"].values[ok[np.argmin(np.abs(f[ok] - target))]]))
    report.figure(
        plot_mesh_strain_energy(modes, picks),
        "Strain energy per mesh of the mesh-dominated modes nearest the dissertation's "
        "8398 Hz (counter-phased) and 9451 Hz (sequentially phased) modes of Fig. 2.16.",
    )


# (name, module with ``section(report, out)`` or a local function), in report order.
SECTIONS: list[tuple[str, str | Callable[[Report, Path], None]]] = [
    ("modes", modes_section),
    ("excitation", "herringbone.demo_sections.excitation"),
    ("response", "herringbone.demo_sections.response"),
    ("campbell", "herringbone.demo_sections.campbell"),
    ("carrier", "herringbone.demo_sections.carrier"),
    ("ntv", "herringbone.demo_sections.ntv"),
    ("nonlinear", "herringbone.demo_sections.nonlinear"),
    ("calibration", "herringbone.demo_sections.calibration"),
    ("load_sharing", "herringbone.demo_sections.load_sharing"),
    ("ring", "herringbone.demo_sections.ring"),
    ("study", "herringbone.demo_sections.study"),
]


def _resolve(target) -> Callable[[Report, Path], None]:
    if callable(target):
        return target
    return importlib.import_module(target).section


def run_demo(
    out: Path,
    progress: Callable[[str], None] = print,
    sections: list[str] | None = None,
) -> Path:
    """Run the demo sections and write ``out/report.html``; returns its path.

    Parameters
    ----------
    out : Path
        Output folder (created).
    progress : callable
        Receives one line per section.
    sections : list of str, optional
        Names from :data:`SECTIONS` to run (all by default).

    Raises
    ------
    HerringboneError
        After writing the report, when any section failed (each failure is in the report).
    """
    names = [name for name, _ in SECTIONS]
    chosen = names if sections is None else list(sections)
    unknown = sorted(set(chosen) - set(names))
    if unknown:
        raise HerringboneError(f"sections: unknown {unknown}; choose from {names}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "report.html"
    report = Report("herringbone demo: Sondkar (2012) double-helical planetary example")
    report.text(
        "Gear set example:sondkar2012 (Table 2.1; every assumed value is commented in "
        "`herringbone example sondkar2012`). Tables are written beside this page as CSV and "
        "netCDF."
    )
    sections = [(name, lambda target=target: _resolve(target)(report, out))
                for name, target in SECTIONS if name in chosen]
    return run_sections(report, path, sections, "demo", progress)
