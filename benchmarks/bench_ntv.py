"""Benchmark: 200-point mesh model II sweep of sondkar2012, fast (hb) against BDF.

Usage: ``python benchmarks/bench_ntv.py [--bdf-points N] [--start INDEX] [--repeat R]``.

The fast sweep runs all 200 points (50-10000 Hz). What is timed: the harmonic-balance
sweep with ``checks="none"`` (the periodic steady state of every point, what BDF computes
too; best wall of ``R`` runs), which the speed-up lines use; the default
``checks="separated"`` (harmonic refinement and Floquet multipliers of the separated points,
which BDF does not give) and the reference linear algebra (``fast=False``) are timed once
each for the record. BDF at ~1-3 min per point would take hours, so it integrates ``N``
consecutive points of the same grid (continuing from point to point as published, the first
from the static state), its time per point is extrapolated to 200 points, and the two
methods are compared on those points. The dissertation's BDF instead runs a fixed 500 mesh
periods per point: that figure is extrapolated from the measured time per period.
BLAS runs single-threaded (``OPENBLAS_NUM_THREADS=1`` is set before numpy loads). On a
shared machine the CPU-time line (``time.process_time``) is the steadier comparison.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads OpenBLAS

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from herringbone.analysis.ntv import ntv_response  # noqa: E402
from herringbone.config.io import load_gear_set  # noqa: E402
from herringbone.model.assembly import build_model  # noqa: E402

FIXED_PERIODS = 500  # Sondkar's fixed integration length per point


def _wall(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bdf-points", type=int, default=3)
    parser.add_argument("--start", type=int, default=100, help="first grid index for BDF")
    parser.add_argument("--repeat", type=int, default=3, help="runs of the fast sweep")
    args = parser.parse_args()
    model = build_model(load_gear_set("example:sondkar2012"))
    f = np.linspace(50.0, 10_000.0, 200)
    print(f"load average (1, 5, 15 min): {os.getloadavg()}; "
          f"OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}")

    ntv_response(model, f[:2], mesh_model="II", checks="none")  # warm caches
    runs, cpu = [], []
    for _ in range(max(1, args.repeat)):
        start, start_cpu = time.perf_counter(), time.process_time()
        fast = ntv_response(model, f, mesh_model="II", checks="none")
        runs.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    t_fast = min(runs)
    t_reference = _wall(lambda: ntv_response(model, f, mesh_model="II", checks="none",
                                             fast=False))
    t_checked = _wall(lambda: ntv_response(model, f, mesh_model="II"))
    ds = fast.dataset
    print(f"hb (checks none): 200 points in {t_fast:.2f} s best of {len(runs)} "
          f"({1e3 * t_fast / f.size:.1f} ms/point; runs {np.round(runs, 2).tolist()} s, "
          f"best CPU {min(cpu):.2f} s); "
          f"separated points {int(ds['separation'].values.any(axis=1).sum())}, "
          f"fallbacks {int(ds['fallback'].values.sum())}")
    print(f"hb reference linear algebra (fast=False, checks none): {t_reference:.2f} s "
          f"({t_reference / t_fast:.1f}x the fast sweep)")
    print(f"hb with the default checks (separated points refined, Floquet): {t_checked:.2f} s")

    sub = f[args.start : args.start + args.bdf_points]
    stamps, bdf_cpu = [time.perf_counter()], time.process_time()
    ref = ntv_response(model, sub, mesh_model="II", method="bdf",
                       progress=lambda done, total: stamps.append(time.perf_counter()))
    bdf_cpu = time.process_time() - bdf_cpu
    per = np.diff(stamps)
    t_bdf = stamps[-1] - stamps[0]
    rd = ref.dataset
    print(f"bdf: {sub.size} points ({sub[0]:.0f}-{sub[-1]:.0f} Hz) in {t_bdf:.1f} s; "
          f"per point {np.round(per, 1).tolist()} s; periods {rd['iterations'].values.tolist()}, "
          f"converged {rd['converged'].values.tolist()}")
    # One start from the static state, 199 continued points.
    continued = per[1:].mean() if per.size > 1 else per[0]
    extrapolated = per[0] + 199 * continued
    print(f"bdf extrapolated to 200 points: {extrapolated:.0f} s "
          f"(first point {per[0]:.1f} s + 199 x {continued:.1f} s)")
    per_point = extrapolated / 200
    hb_sub = ds.isel(mesh_frequency=slice(args.start, args.start + args.bdf_points))
    for name in ("force_max", "force_rms"):
        a, b = hb_sub[name].values, rd[name].values
        err = np.abs(a - b).max() / np.abs(b).max()
        print(f"{name}: max |hb - bdf| / max bdf = {err:.2e}")
    print(f"speed-up (extrapolated): {200 * per_point / t_fast:.0f}x")
    # CPU time: less sensitive to the other jobs of a shared machine than wall time.
    print(f"speed-up in CPU time (extrapolated): bdf {bdf_cpu:.1f} s for {sub.size} points, "
          f"hb best {min(cpu):.2f} s for 200: {200 * bdf_cpu / sub.size / min(cpu):.0f}x")
    per_period = t_bdf / max(int(rd["iterations"].values.sum()), 1)
    fixed = 200 * FIXED_PERIODS * per_period
    print(f"bdf, fixed {FIXED_PERIODS} periods per point (as published), extrapolated from "
          f"{1e3 * per_period:.0f} ms/period: {fixed:.0f} s; "
          f"speed-up vs fixed-period BDF (extrapolated): {fixed / t_fast:.0f}x")


if __name__ == "__main__":
    main()
