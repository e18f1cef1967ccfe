"""Demo section: planet load sharing with pin-hole errors, tolerance spread, error dynamics.

K_gamma against torque for a tangential pin-hole error of 0/10/25/50 um on planet 1, with
N = 3, 4, 5 planets (the 53/37/127 sets of Sec. 2.4.3; N = 4 is the bundled 47/39/125 set),
fixed sun and floating sun (Sec. 2.4.4 support), beside the published trends (Bodas and
Kahraman 2004; Ligata, Kahraman and Singh 2008). Then a seeded tolerance spread of K_gamma
(the bundled study's bands, 400 draws, solved directly) and the error-induced lines of a sun
and planet runout. Writes ``load_sharing_N{3,4,5}_{fixed,floating}.nc``,
``load_sharing_summary.csv``, ``tolerance_k_gamma.csv`` and ``error_response.nc``.
A few seconds.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from herringbone.report.html import Report

SETS = {3: "example:sondkar2012_n3", 4: "example:sondkar2012", 5: "example:sondkar2012_n5"}
PIN_UM = (0, 10, 25, 50)
TORQUES = np.linspace(100.0, 6000.0, 30)
FLOATING = {"sun": {"support": {"radial": "1e6 N/m", "tilting": "5e4 N*m/rad"}}}
TOLERANCE_DRAWS = 400


def _gear_set(base: str, overrides: dict):
    from herringbone.config.io import deep_merge, parse_gear_set, read_source

    return parse_gear_set(deep_merge(read_source(base)[0], overrides))


def _pin(um: float) -> dict:
    return {"errors": {"planets": [{"planet": 1, "pin_tangential": f"{um} um"}]}}


def _k_gamma_figure(results: dict):
    from herringbone.plot.load_sharing import plot_k_gamma
    from herringbone.plot.style import figure

    fig, axes = figure(2, 3, figsize=(12, 6.5), sharex=True, sharey=True)
    for col, n in enumerate(SETS):
        for row, sun in enumerate(("fixed", "floating")):
            curves = {f"{um} um": results[(n, sun, um)] for um in PIN_UM}
            plot_k_gamma(curves, title=f"N = {n}, {sun} sun", ax=axes[row, col])
    top = max(float(r.k_gamma.max()) for r in results.values())
    axes[0, 0].set_ylim(0.95, top + 0.05)
    return fig


def _tolerance(out: Path):
    """K_gamma of seeded draws of the bundled tolerance study (mesh-space solves)."""
    from herringbone.analysis.load_sharing import k_gamma
    from herringbone.study.cases import case_gear_set, expand_cases
    from herringbone.study.schema import load_study

    study = load_study("example:pin_tolerance").model_copy(update={"samples": TOLERANCE_DRAWS})
    base = study.base_data()
    values = np.array([k_gamma(case_gear_set(base, c), 1000.0) for c in expand_cases(study)])
    (out / "tolerance_k_gamma.csv").write_text(
        "k_gamma\n" + "\n".join(f"{v:.10g}" for v in values) + "\n")
    return values


def section(report: Report, out: Path) -> None:
    """Compute the load-sharing curves and error dynamics and add them to ``report``."""
    from herringbone.analysis.error_response import error_response
    from herringbone.analysis.load_sharing import load_sharing
    from herringbone.model.assembly import build_model
    from herringbone.plot.style import figure

    out.mkdir(parents=True, exist_ok=True)
    results, rows = {}, []
    for n, base in SETS.items():
        for sun, extra in (("fixed", {}), ("floating", FLOATING)):
            for um in PIN_UM:
                res = load_sharing(_gear_set(base, {**extra, **_pin(um)}), TORQUES)
                results[(n, sun, um)] = res
                k = res.k_gamma
                loss = TORQUES[~res.dataset["in_contact"].values.all(axis=1)]
                rows.append([str(n), sun, str(um), f"{k[0]:.3f}", f"{k[9]:.3f}",
                             f"{k[-1]:.3f}", f"{loss.max():.0f}" if loss.size else "-"])
            res.save(out / f"load_sharing_N{n}_{sun}.nc")  # the 50 um curve
    header = ["N", "sun", "pin error (um)", f"K_gamma {TORQUES[0]:.0f} N m",
              f"K_gamma {TORQUES[9]:.0f} N m", f"K_gamma {TORQUES[-1]:.0f} N m",
              "contact lost up to (N m)"]
    (out / "load_sharing_summary.csv").write_text(
        "\n".join([",".join(header)] + [",".join(r) for r in rows]) + "\n")
    report.heading("Planet load sharing with pin-hole errors (K_gamma against torque)")
    report.text(
        "Quasi-static load sharing with tooth contact loss: the static equilibrium with every "
        "mesh a compression-only spring, solved exactly in mesh space (a linear "
        "complementarity problem over the model's static compliance; docs/load_sharing.md). "
        "A tangential pin-hole error of planet 1 (along +theta_z) from 0 to 50 um; "
        "K_gamma = largest planet load / mean planet load (ISO 6336-1). Floating sun: the "
        "Sec. 2.4.4 support (1e6 N/m radial)."
    )
    report.figure(_k_gamma_figure(results),
                  "K_gamma against input torque; rows fixed / floating sun, columns N = 3, 4, "
                  "5. Flat tops at low torque: planet 1 has lost contact entirely.")
    report.table(header, rows)
    report.text(
        "Published trends, qualitatively. Bodas and Kahraman (2004, quasi-static model of "
        "spur planetary sets with carrier and gear errors) and Ligata, Kahraman and Singh "
        "(2008, J. Mech. Des. 130, 041701, measurements with 3 to 6 planets and pin-hole "
        "errors) both find that (i) load sharing worsens with the size of a pin-hole error, "
        "tangential errors weighing far more than radial ones; (ii) it improves as torque "
        "rises, since the error becomes a smaller part of the mesh deflections, and at low "
        "torque a planet with a large error can carry nothing; (iii) a floating sun lets three "
        "planets share almost equally whatever the pin error, while with four or more planets "
        "the system is statically indeterminate and a floating sun helps only partly; (iv) the "
        "more planets, the worse the sharing for a given error. The curves above show each of "
        "these; the comparison is of trends only (different gear sets and stiffnesses)."
    )
    values = _tolerance(out)
    fig, ax = figure(figsize=(6.5, 3.6))
    ax.hist(values, bins=30, color="tab:blue", alpha=0.8)
    ax.set_xlabel(r"$K_\gamma$ at 1000 N m")
    ax.set_ylabel("draws")
    report.figure(fig, f"K_gamma of {values.size} seeded draws of the bundled tolerance study "
                  "example:pin_tolerance (tangential pin positions +-25 um normal at 3 sigma, "
                  "planet 1 radial +-10 um uniform; N = 4, fixed sun). Median "
                  f"{np.median(values):.3f}, 95th percentile {np.percentile(values, 95):.3f}.")
    runout = _gear_set("example:sondkar2012_runout", {})
    dyn = error_response(build_model(runout), [2000.0, 8000.0], mesh_model="ltv",
                         sidebands=2)
    dyn.save(out / "error_response.nc")
    report.figure(dyn.plot(8000.0),
                  "example:sondkar2012_runout: error-induced lines of a 10 um sun runout "
                  "and a 10 um runout of planet 1 "
                  "at 8 kHz mesh frequency, time-varying mesh stiffness (Table 4.1, 2000 N m): "
                  "rotation orders 1/Z_s and 1/Z_p, and their sidebands around the mesh "
                  "harmonics (left s-p1 mesh; carrier support as the housing sensor).")
    report.preformatted(dyn.table())
    _ntv_line(report, runout, dyn)
    _separated_line(report)


def _ntv_line(report: Report, runout, ltv) -> None:
    """One line: the periodic steady state over the common period (separation allowed)."""
    import time

    from herringbone.analysis.error_response import error_response

    start = time.perf_counter()
    ntv = error_response(runout, [2000.0], mesh_model="ntv", harmonics=4).dataset
    took = time.perf_counter() - start
    report.text(
        f"Periodic steady state over the common period ({ntv.attrs['common_period_mesh_cycles']}"
        f" mesh cycles = lcm(Z_s, Z_p)) at 2 kHz, time-varying stiffness with tooth separation "
        f"(--mesh-model ntv, 4 mesh harmonics, {ntv.attrs['time_samples']} time samples): "
        f"K_gamma,dyn {float(ntv['k_gamma_dynamic'][0]):.4f} (superposition "
        f"{float(ltv.dataset['k_gamma_dynamic'][0]):.4f}; the difference is the static load's "
        "own parametric response at the mesh harmonics, which the error lines leave out), "
        f"largest separation fraction {float(ntv['separation_fraction'].max()):.3f}, "
        f"{int(ntv['newton_iterations'][0])} Newton steps, "
        f"{'converged' if bool(ntv['converged'][0]) else 'NOT converged'}, {took:.1f} s.")


def _separated_line(report: Report) -> None:
    """One line: a point whose teeth separate, integrated in time to its periodic state."""
    import time

    from herringbone.analysis.error_response import error_response

    gs = _gear_set("example:sondkar2012", {"errors": {"planets": [{"planet": 1,
                                                                     "runout": "110 um"}]}})
    start = time.perf_counter()
    ntv = error_response(gs, [1000.0], mesh_model="ntv", torque=667.0).dataset
    took = time.perf_counter() - start
    load = ntv["planet_load_max"].values[0]
    report.text(
        "Where the teeth separate (planet-1 runout 110 um at 667 N m, 1 kHz, L = Z_p = "
        f"{ntv.attrs['common_period_mesh_cycles']} mesh cycles, 8 mesh harmonics): "
        f"{str(ntv['method'].values[0])}, periodicity {float(ntv['periodicity'][0]):.1e}, "
        f"planet 1 open {float(ntv['separation_fraction'].values[0].max()):.0%} of the period, "
        f"largest dynamic planet loads {', '.join(f'{v / 1e3:.2f}' for v in load)} kN, "
        f"{'converged' if bool(ntv['converged'][0]) else 'NOT converged'}, {took:.1f} s.")
