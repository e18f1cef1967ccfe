"""Demo section: LTI forced response of sondkar2012 at stagger 0 / 90 / 180 deg (Figs. 2.7-2.12).

Writes ``response_stagger{0,90,180}.nc`` (the full datasets), ``response_peaks.csv``,
``element_forces_stagger90.csv`` and ``phasing.txt`` to ``out``; adds the selection rules,
figures, a peaks table and the static and dynamic bearing and support loads to the report.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from herringbone.report.html import Report

EXAMPLE = "example:sondkar2012"
STAGGERS_DEG = (0, 90, 180)
POINTS = 2001  # 0-10 kHz in 5 Hz steps


def section(report: Report, out: Path) -> None:
    """Run the forced response on the example and add it to ``report``."""
    from herringbone.analysis.modal import modal_analysis
    from herringbone.analysis.response import forced_response
    from herringbone.analysis.selection_rules import selection_rules
    from herringbone.config.io import load_gear_set
    from herringbone.model.assembly import build_model
    from herringbone.plot.interactive import sweep_figure
    from herringbone.plot.response import plot_sweep
    from herringbone.results.peaks import peak_records, summarize

    out.mkdir(parents=True, exist_ok=True)
    gear_set = load_gear_set(EXAMPLE)
    model = build_model(gear_set)
    modes = modal_analysis(model)
    f = np.linspace(0.0, 10_000.0, POINTS)

    report.heading("Forced response to the phased transmission errors (Figs. 2.7-2.12)")
    report.text(
        "Linear time-invariant steady state by modal summation over the elastic modes "
        "(proportional damping of Table 2.1), three TE harmonics of Table 2.2, sun torque "
        f"2000 N m (static mesh load W = {model.static_mesh_load():.0f} N). Force = dynamic "
        "part of the mesh force; K_D = 1 + max|F| / W; RMS = sqrt(sum |F_l|^2 / 2)."
    )
    rules_text = "\n\n".join(
        selection_rules(gear_set, stagger=math.radians(d), harmonics=[1, 2, 3, 4]).table()
        for d in STAGGERS_DEG
    )
    (out / "phasing.txt").write_text(rules_text + "\n")
    report.text("Selection rules before any simulation (herringbone phasing):")
    report.preformatted(rules_text)

    cases = {}
    for deg in STAGGERS_DEG:
        result = forced_response(model, f, modal=modes, stagger=math.radians(deg))
        result.save(out / f"response_stagger{deg}.nc")
        cases[f"stagger {deg} deg"] = result
    for side, name in (("L", "left"), ("R", "right")):
        report.interactive(
            sweep_figure(cases, "force_max", [("sp", side), ("rp", side)]),
            f"Maximum dynamic mesh force, {name} side (like Fig. 2.{7 if side == 'L' else 8}); "
            "triangles mark the resonance peaks (hover: mode and harmonic).",
        )
    report.interactive(
        sweep_figure(cases, "dynamic_factor", [("sp", "L"), ("rp", "L")]),
        "Dynamic factors, left side (like Fig. 2.11).",
    )
    report.figure(
        plot_sweep(cases, "force_max", [("sp", "L"), ("rp", "L")]),
        "The left-side forces as the static figure of `herringbone response --plot`, peaks "
        "labelled l=harmonic, mode frequency, family.",
    )
    _key_numbers(report, cases)

    header = ["stagger (deg)", "f_m (Hz)", "l", "mode (Hz)", "family", "symmetry",
              "max F (N)", "K_D", "meshes"]
    rows = []
    for label, result in cases.items():
        for p in summarize(peak_records(result.dataset)):
            rows.append([
                label.split()[1], round(p["mesh_frequency_hz"], 1), p["harmonic"],
                round(p["mode_frequency_hz"], 1),
                f"{p['family']} ({p['label'].split()[-1]})", p["symmetry"],
                round(p["force_max_n"], 1), round(p["dynamic_factor"], 3),
                " ".join(p["meshes"]),
            ])
    lines = [",".join(header)] + [",".join(str(c) for c in r) for r in rows]
    (out / "response_peaks.csv").write_text("\n".join(lines) + "\n")
    report.text("Resonance peaks, each labelled with the mode and the harmonic that drives it:")
    report.table(header, rows)
    _element_loads(report, out, cases["stagger 90 deg"])


def _element_loads(report: Report, out: Path, result) -> None:
    """Static beside dynamic planet-bearing and support loads (stagger 90 deg); planet 1 only,
    the other planets repeat it (equal load sharing, equally spaced planets)."""
    from herringbone.report.config_report import element_loads_table
    from herringbone.results.element_force import element_force_rows

    (out / "element_forces_stagger90.csv").write_text(result.element_forces_csv())
    rows = [r for r in element_force_rows(result.dataset)
            if r["element"].startswith("support") or r["element"].startswith("bearing p1")]
    element_loads_table(report, rows)
    report.text("Stagger 90 deg; planet 1 shown (the other planets carry the same static "
                "loads). All elements and mesh frequencies: element_forces_stagger90.csv.")


def _key_numbers(report: Report, cases: dict) -> None:
    """Peak dynamic factor of each stagger, with its mesh and mesh frequency, in the summary."""
    parts = []
    for label, result in cases.items():
        kd = result.dataset["dynamic_factor"]
        i, j = np.unravel_index(int(np.nanargmax(kd.values)), kd.shape)
        parts.append(f"{label}: {float(kd.values[i, j]):.3f} at {str(kd['mesh'].values[j])}, "
                     f"f_m = {float(result.dataset['mesh_frequency'].values[i]):.0f} Hz")
    report.key("Peak dynamic factor K_D (LTI, 0-10 kHz)", "; ".join(parts))
