"""Demo section: the elastic (thin-rimmed) ring gear beside the rigid one.

example:sondkar2012_thin_ring (example:sondkar2012 with ``ring.model = "elastic"`` and a
6 mm rim; the example's rim is 8 mm thick): Craig-Bampton convergence against the full
finite-element model, the families and nodal diameters of the lowest modes, the rims of
those modes, and the maximum dynamic mesh force beside the rigid ring's. Writes
``ring_convergence.csv``, ``ring_modes.csv``, ``ring_response.nc`` and
``ring_rim_shapes.nc``; then the planetary variant (example:sondkar2012_thin_ring_planetary,
carrier turning) as a Campbell diagram, ``ring_planetary_campbell.nc``. About 15-20 s.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from herringbone.report.html import Report

EXAMPLE = "example:sondkar2012"
THIN = "example:sondkar2012_thin_ring"
PLANETARY = "example:sondkar2012_thin_ring_planetary"
LIMITS_HZ = (5e3, 10e3, 20e3)
SWEEP_HZ = np.linspace(200.0, 6000.0, 146)


def section(report: Report, out: Path) -> None:
    """Run the elastic-ring analyses and add them to ``report``."""
    from herringbone.analysis.response import forced_response
    from herringbone.analysis.ring import rim_shapes, ring_convergence
    from herringbone.api import build_model, load_gear_set, modal_analysis
    from herringbone.plot.response import plot_sweep

    out.mkdir(parents=True, exist_ok=True)
    rigid_set = load_gear_set(EXAMPLE)
    thin = load_gear_set(THIN)
    rim_mm = thin.ring.elastic.rim_thickness * 1e3
    convergence = ring_convergence(thin, LIMITS_HZ, max_frequency_hz=5000.0)
    (out / "ring_convergence.csv").write_text(convergence.to_csv())

    model = build_model(thin)
    modal = modal_analysis(model)
    (out / "ring_modes.csv").write_text(modal.to_csv())
    first = modal.dataset["mode"].values[modal.elastic][:6]
    shapes = rim_shapes(model, modal, first)
    shapes.save(out / "ring_rim_shapes.nc")

    rigid = forced_response(build_model(rigid_set), SWEEP_HZ, peaks=False, element_forces=False)
    elastic = forced_response(model, SWEEP_HZ, modal=modal, peaks=False, element_forces=False)
    elastic.save(out / "ring_response.nc")

    report.heading("Elastic ring gear (hybrid finite-element / discrete model)")
    report.text(
        f"{THIN}: the example with ring.model = \"elastic\" and a {rim_mm:.0f} mm rim: each "
        "side's rim is a ring of frame elements, the two rims joined across the gap, eight "
        "supports at the mid plane (stiffness derived from [ring.support]), the ring-planet "
        "meshes on the rim nodes at the planets. Craig-Bampton keeps the mesh and support "
        "nodes and the fixed-interface modes below the limit (default 20 kHz); the table "
        "compares the system frequencies with the full finite-element model."
    )
    report.preformatted(convergence.table())
    report.figure(convergence.plot(), "Craig-Bampton convergence with the mode limit.")
    report.text(
        f"{model.dofs.size} DOF ({model.ring.reduction.n_modes} rim modes). Lowest modes; "
        "U_rim is the rims' share of the modal strain energy:"
    )
    report.preformatted(modal.table(max_frequency_hz=3000.0))
    nd = shapes.dominant_nodal_diameter()
    report.table(
        ["mode", "f (Hz)", "family", "dominant nodal diameter"],
        [[int(m), round(float(f), 1), str(fam), int(n)] for m, f, fam, n in zip(
            first, shapes.dataset["frequency_hz"].values, shapes.dataset["family"].values, nd,
            strict=True)],
    )
    report.text(
        "With four equally spaced planets the rim deflection of a rotational-axial mode has "
        "nodal diameters n = 0, 4, 8 ..., of a translational-tilting mode n = 1, 3, 5 ... "
        "(n = 4j +- 1), of a planet mode n = 2, 6 ... (Parker and Wu 2008)."
    )
    report.figure(shapes.plot(), "Rims (in-plane deflection) of the lowest elastic modes.")
    cases = {"rigid ring": rigid, f"elastic ring, {rim_mm:.0f} mm rim": elastic}
    report.figure(
        plot_sweep(cases, "force_max", ["rp1L", "sp1L"], label_peaks=False,
                   title="Maximum dynamic mesh force: rigid and elastic ring"),
        "Forced response to the Table 2.2 transmission errors, meshes rp1L and sp1L.",
    )
    _planetary(report, out)


def _planetary(report: Report, out: Path) -> None:
    """Campbell diagram of the planetary elastic ring (carrier turning)."""
    from herringbone.analysis.campbell import campbell
    from herringbone.api import build_model, load_gear_set

    model = build_model(load_gear_set(PLANETARY))
    result = campbell(model, np.linspace(0.0, 20000.0, 41), max_frequency_hz=3000.0)
    result.save(out / "ring_planetary_campbell.nc")
    report.text(
        f"{PLANETARY}: the same rim in a planetary arrangement (ring held, carrier turning at "
        f"{model.kinematics.carrier:.3f} of the sun speed). The rim is modelled in the carrier "
        "frame, its material flowing past the meshes at -W_c (Coriolis 2 W_c M L and "
        "convective W_c^2 M L^2 from the rim's exact rotation generator L); the eight "
        "splines, which turn relative to that frame, enter by their average round the rim "
        f"(support-pass ripple left out; its relative size ||K_s - K_avg|| / ||K_avg|| is "
        f"{model.ring.support_ripple():.2f} for point supports on "
        f"{model.ring.n_elements} nodes). Frequencies as seen in the carrier frame:"
    )
    report.preformatted(result.table(moving_only=True))
    report.figure(result.plot(), "Campbell diagram, planetary set with the elastic ring.")

