"""Global search: how many of Table 2.3's 15 published modes can the model match within 3 %?

Usage::

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python scripts/search_table_2_3.py \
        [--seeds 1 2 3] [--popsize 5] [--maxiter 20] [--drop-popsize 3] [--drop-maxiter 8] \
        [--json out.json]
    python scripts/search_table_2_3.py --reach 1902 3166 8398 8852   # each mode alone

Every parameter of ``example:sondkar2012`` that the dissertation does not give (``UNKNOWNS``:
inertias, axial and torsional supports, bearing axial and tangential stiffness, the carrier's
supports and tube, face width and gap, Young's modulus and density) is searched within the
bounds of ``UNKNOWNS`` (each with its physical reason; docs/validation.md has the table) by
:func:`scipy.optimize.differential_evolution` (seeded, ``polish=False``). Table 2.1's values
stay as given. The objective is the smooth surrogate of the count that ``herringbone
calibrate`` reports: over the published modes that :func:`herringbone.analysis.measured.
pair_modes` pairs (family and energy signature, one to one), ``sum 1 - tanh((r / 3 %)^2)``
with ``r = f_model / f_published - 1``; an unpaired mode scores 0, an unbuildable model (a
face width and gap whose connecting structure outweighs the member) scores 0 for all.

Printed: per seed the best exact count (``|r| <= 3 %``) and its parameters, which parameters
sit within 1 % of a bound, which modes are matched; then, for each published mode dropped in
turn, the best count over the other 14 (a shorter search per dropped mode, started from the
best points found so far). ``--reach F ...`` instead searches, for each published mode alone,
the closest model mode of its family and energy signature anywhere in the box. One
evaluation is one eigen solution of the 126-DOF model with its pairing (about 40 ms on one
core); the defaults take 17 280 evaluations (3 x 2 520, then 15 x 648), 40 minutes on the
busy shared 2-core machine; ``--reach`` 648 per mode.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import time
import warnings

import numpy as np
import scipy.optimize
from scipy.stats import qmc

from herringbone.analysis.measured import MeasuredModes, pair_modes, read_measured
from herringbone.analysis.modal import modal_analysis
from herringbone.analysis.parameters import with_values
from herringbone.config.io import load_gear_set
from herringbone.errors import ConfigError
from herringbone.model.assembly import build_model

BASE = "example:sondkar2012"
MEASURED = "example:sondkar2012_table_2_3"
WITHIN = 0.03  # the target's 3 %
AT_BOUND = 0.01  # scaled distance from a bound that counts as "at the bound"

# name, low, high, scale ("lin" or "log"), reason. A name is a config path (SI value), or
# "FACTOR:path" (a factor on the value the model derives for that inertia at the current
# geometry, so a shaft or coupling lumped on a member adds to its own annulus), or one of
# "teeth.gap_fraction" (the gap between 5 mm and the largest that keeps the planet's
# connecting tube below 90 % of its 0.73 kg) and "carrier.connecting.wall" (the tube's wall).
UNKNOWNS = (
    ("sun.polar_inertia", 0.002, 0.05, "log",
     "bare 2.4 kg disc (derived 0.0024) to a sun with a lumped input coupling"),
    ("FACTOR:sun.diametral_inertia", 1.0, 8.0, "log",
     "bare sun (derived 0.0019) to one with a shaft stub and coupling (0.015)"),
    ("planet.polar_inertia", 0.0005, 0.00105, "lin",
     "side segments and connecting tube need 0.0005; a 0.73 kg hoop at the pitch radius "
     "has 0.00105"),
    ("FACTOR:planet.diametral_inertia", 1.0, 1.5, "lin",
     "the annulus (derived) to its mass moved to the face ends"),
    ("ring.polar_inertia", 0.09, 0.118, "lin",
     "6.8 kg between the pitch circle and the 263.8 mm rim; 0.118 a thin hoop at the rim"),
    ("FACTOR:ring.diametral_inertia", 0.95, 1.10, "lin",
     "as the polar range (diametral about half the polar plus the face term)"),
    ("FACTOR:carrier.polar_inertia", 0.6, 2.0, "lin",
     "14.4 kg: mass nearer the bore to a hoop at the 130 mm plate rim (0.243)"),
    ("FACTOR:carrier.diametral_inertia", 0.6, 2.5, "lin",
     "as the polar, and plates further apart"),
    ("sun.support.axial", 0.0, 1.0e9, "lin",
     "axially floating (herringbone practice) to a stiff thrust bearing (1000 N/um)"),
    ("ring.support.axial", 0.0, 2.0e9, "lin",
     "floating to twice its radial support (Table 2.1: 1000 N/um)"),
    ("planet.bearing.axial", 2.0e7, 5.0e8, "log",
     "a fifth of to five times the given radial 100 N/um"),
    ("planet.bearing.tangential", 5.0e7, 2.0e8, "log",
     "Table 2.1 gives one in-plane value; a loaded rolling bearing is stiffer along its "
     "load (here tangential): half to twice the radial, wider than that on purpose"),
    ("sun.support.torsional", 0.0, 5.0e6, "lin",
     "free input to a short stiff input shaft (100 mm x 100 mm steel: 8e6 N m/rad)"),
    ("ring.support.torsional", 0.0, 5.0e7, "lin",
     "free output to a stiff output flange"),
    ("carrier.support.radial", 1.0e8, 1.0e11, "log",
     "range of example:carrier_support"),
    ("carrier.support.axial", 1.0e8, 1.0e11, "log", "as radial"),
    ("carrier.support.tilting", 1.0e7, 1.0e10, "log", "as radial, per radian"),
    ("carrier.support.torsional", 1.0e7, 1.0e10, "log",
     "a held carrier: a torque arm of 1e7 to a rigid frame"),
    ("carrier.connecting.outer_diameter", 0.11, 0.20, "lin",
     "over the planets' bores inside the 260 mm plates (assumed 150)"),
    ("carrier.connecting.wall", 0.005, 0.025, "lin",
     "a thin to a thick tube (assumed 25 mm)"),
    ("teeth.face_width", 0.010, 0.035, "lin",
     "the member masses imply 10 (planet), 16 (sun) and 32 mm (ring) per side"),
    ("teeth.gap_fraction", 0.0, 1.0, "lin",
     "gap 5 mm (a relief groove) to the planet's mass limit (45.6 mm minus face width)"),
    ("material.youngs_modulus", 1.90e11, 2.12e11, "lin", "steels"),
    ("material.density", 7750.0, 7870.0, "lin", "steels"),
)
MIN_GAP = 0.005
# Face width plus gap at which the planet's 64/42 mm connecting tube weighs 90 % of the
# planet's 0.73 kg (density 7850 kg/m^3; the planet-mass bound is checked at the density used).
PLANET_TUBE_SHARE = 0.9


def _raw(u: np.ndarray) -> dict[str, float]:
    out = {}
    for x, (name, low, high, scale, _) in zip(np.clip(u, 0, 1), UNKNOWNS, strict=True):
        out[name] = low * (high / low) ** x if scale == "log" else low + x * (high - low)
    return out


def values_at(base, u: np.ndarray) -> dict[str, float]:
    """Config values (dotted path -> SI) of the unknowns at scaled ``u`` (unknown,) in [0, 1]."""
    from herringbone.analysis.parameters import parameter_value

    raw = _raw(u)
    plain = {k: v for k, v in raw.items() if ":" not in k and k not in (
        "teeth.gap_fraction", "carrier.connecting.wall")}
    planet = base.planet.connecting
    tube = math.pi / 4 * (planet.outer_diameter**2 - planet.inner_diameter**2)
    longest = PLANET_TUBE_SHARE * base.planet.mass / (plain["material.density"] * tube)
    largest_gap = max(MIN_GAP, longest - plain["teeth.face_width"])
    plain["teeth.gap"] = MIN_GAP + raw["teeth.gap_fraction"] * (largest_gap - MIN_GAP)
    plain["carrier.connecting.inner_diameter"] = (
        plain["carrier.connecting.outer_diameter"] - 2 * raw["carrier.connecting.wall"])
    geometry = with_values(base, plain)  # inertias derived at this geometry
    for name, factor in raw.items():
        if name.startswith("FACTOR:"):
            path = name[len("FACTOR:"):]
            plain[path] = factor * parameter_value(geometry, path)
    return plain


def scaled(base, gear_set) -> np.ndarray:
    """Scaled coordinates of ``gear_set``'s unknowns (clipped into the box); ``gear_set``
    differs from ``base`` in unknowns only."""
    from herringbone.analysis.parameters import parameter_value

    value = {}
    for name, *_ in UNKNOWNS:
        if name == "teeth.gap_fraction" or name == "carrier.connecting.wall":
            continue
        path = name.split(":")[-1]
        value[name] = parameter_value(gear_set, path)
    c = gear_set.carrier.connecting
    value["carrier.connecting.wall"] = (c.outer_diameter - c.inner_diameter) / 2
    planet = base.planet.connecting
    tube = math.pi / 4 * (planet.outer_diameter**2 - planet.inner_diameter**2)
    longest = PLANET_TUBE_SHARE * base.planet.mass / (gear_set.material.density * tube)
    largest_gap = max(MIN_GAP, longest - gear_set.teeth.face_width)
    value["teeth.gap_fraction"] = (gear_set.teeth.gap - MIN_GAP) / max(largest_gap - MIN_GAP,
                                                                         1e-12)
    # Factors relative to the inertia derived at the member's own geometry.
    plain = {k.split(":")[-1]: v for k, v in value.items() if not k.startswith("FACTOR:")
             and k not in ("teeth.gap_fraction", "carrier.connecting.wall")}
    plain.update({"teeth.gap": gear_set.teeth.gap,
                  "carrier.connecting.inner_diameter": c.inner_diameter})
    geometry = with_values(base, plain)
    u = []
    for name, low, high, scale, _ in UNKNOWNS:
        v = value[name]
        if name.startswith("FACTOR:"):
            v = v / parameter_value(geometry, name[len("FACTOR:"):])
        x = math.log(v / low) / math.log(high / low) if scale == "log" else (v - low) / (high - low)
        u.append(min(max(x, 0.0), 1.0))
    return np.array(u)


def residuals(gear_set, measured: MeasuredModes) -> np.ndarray:
    """``f_model / f_published - 1`` per published mode (measured,), NaN where unpaired.

    The pairing is :func:`~herringbone.analysis.measured.pair_modes`, the one ``herringbone
    calibrate`` uses.
    """
    modes = modal_analysis(build_model(gear_set))
    pairs, groups, _ = pair_modes(measured, modes)
    r = np.full(len(measured), np.nan)
    for i, g in pairs.items():
        r[i] = groups.frequency_hz[g] / measured.frequency_hz[i] - 1.0
    return r


def count_within(r: np.ndarray, within: float = WITHIN) -> int:
    """Published modes paired within ``within`` (fraction), the count ``calibrate`` reports."""
    return int(np.sum(np.abs(r[np.isfinite(r)]) <= within))


def soft_count(r: np.ndarray, within: float = WITHIN) -> float:
    """Smooth count: ``sum 1 - tanh((r / within)^2)`` over paired modes (unpaired: 0)."""
    r = r[np.isfinite(r)]
    return float(np.sum(1.0 - np.tanh((r / within) ** 2)))


def subset(measured: MeasuredModes, keep: np.ndarray) -> MeasuredModes:
    """The measured modes ``keep`` (indices) only."""
    return dataclasses.replace(
        measured,
        frequency_hz=measured.frequency_hz[keep],
        family=tuple(measured.family[i] for i in keep),
        symmetry=tuple(measured.symmetry[i] for i in keep),
        energy={c: v[keep] for c, v in measured.energy.items()},
        shapes=None if measured.shapes is None else measured.shapes[keep],
    )


class Objective:
    """Negative soft count at scaled ``u``; every evaluation archived (u, residuals)."""

    def __init__(self, base, measured: MeasuredModes):
        self.base, self.measured = base, measured
        self.points: list[np.ndarray] = []
        self.residuals: list[np.ndarray] = []

    def __call__(self, u: np.ndarray) -> float:
        try:
            r = residuals(with_values(self.base, values_at(self.base, u)), self.measured)
        except ConfigError:  # e.g. connecting structure heavier than the member
            r = np.full(len(self.measured), np.nan)
        self.points.append(np.array(u, dtype=float))
        self.residuals.append(r)
        return -soft_count(r)

    def best(self) -> tuple[np.ndarray, np.ndarray]:
        """Point and residuals of the best exact count (ties: the best soft count)."""
        key = [(count_within(r), soft_count(r)) for r in self.residuals]
        k = max(range(len(key)), key=key.__getitem__)
        return self.points[k], self.residuals[k]


def search(base, measured, seed, popsize, maxiter, init_points=(), label=""):
    """One seeded differential evolution; returns its :class:`Objective` (the archive)."""
    objective = Objective(base, measured)
    n = len(UNKNOWNS)
    size = popsize * n
    init = qmc.LatinHypercube(d=n, seed=seed).random(size)
    for k, p in enumerate(list(init_points)[:size // 4]):  # a quarter from known points
        init[k] = p
    started = time.perf_counter()

    def report(xk, convergence=None):
        u, r = objective.best()
        print(f"  {label} evals {len(objective.points):5d}  best count {count_within(r):2d}"
              f"  soft {soft_count(r):.2f}  {time.perf_counter() - started:6.0f} s", flush=True)

    scipy.optimize.differential_evolution(
        objective, [(0.0, 1.0)] * n, seed=seed, popsize=popsize, maxiter=maxiter,
        init=init, polish=False, tol=0.0, atol=0.0, mutation=(0.5, 1.0), recombination=0.7,
        callback=report,
    )
    return objective


def nearest_admissible(groups, measured: MeasuredModes, i: int) -> tuple[float, float]:
    """Closest model mode to published row ``i`` of its family: (log ratio, energy distance)
    minimising ``(log ratio / 3 %)^2 + (energy excess over the 0.15 tolerance / 0.05)^2``."""
    from herringbone.analysis.measured import ENERGY_TOLERANCE, _energy_distance

    best = (math.inf, math.inf, math.inf)
    for g in range(len(groups.modes)):
        if measured.family[i] is not None and groups.family[g] != measured.family[i]:
            continue
        lr = math.log(groups.frequency_hz[g] / measured.frequency_hz[i])
        ed = _energy_distance(measured, i, groups, g)
        score = (lr / WITHIN) ** 2 + (max(0.0, ed - ENERGY_TOLERANCE) / 0.05) ** 2
        best = min(best, (score, lr, ed))
    return best[1], best[2]


def reach(base, measured: MeasuredModes, i: int, seed: int, popsize: int, maxiter: int,
          init_points=()) -> dict:
    """Can any point of the box put a mode of row ``i``'s family and energy signature
    within 3 % of it, regardless of the other rows? A DE on the nearest such mode alone."""
    from herringbone.analysis.measured import ENERGY_TOLERANCE, model_groups

    found: list[tuple[float, float, np.ndarray]] = []

    def objective(u):
        try:
            gs = with_values(base, values_at(base, u))
            groups = model_groups(modal_analysis(build_model(gs)))
        except ConfigError:
            return 1e6
        lr, ed = nearest_admissible(groups, measured, i)
        found.append((lr, ed, np.array(u)))
        return (lr / WITHIN) ** 2 + (max(0.0, ed - ENERGY_TOLERANCE) / 0.05) ** 2

    n = len(UNKNOWNS)
    init = qmc.LatinHypercube(d=n, seed=seed).random(popsize * n)
    for k, p in enumerate(list(init_points)[:popsize * n // 4]):
        init[k] = p
    scipy.optimize.differential_evolution(
        objective, [(0.0, 1.0)] * n, seed=seed, popsize=popsize, maxiter=maxiter, init=init,
        polish=False, tol=0.0, atol=0.0, mutation=(0.5, 1.0), recombination=0.7)
    admissible = [(abs(lr), lr, ed, u) for lr, ed, u in found if ed <= ENERGY_TOLERANCE]
    closest = min(found, key=lambda t: abs(t[0]))
    out = {"published_hz": float(measured.frequency_hz[i]), "evaluations": len(found),
           "closest_any_signature_percent": 100 * math.expm1(closest[0]),
           "closest_any_signature_energy_distance": closest[1]}
    if admissible:
        _, lr, ed, u = min(admissible, key=lambda t: t[0])
        out.update(closest_percent=100 * math.expm1(lr), energy_distance=ed,
                   unknowns=_raw(u))
    else:
        out.update(closest_percent=None, energy_distance=None, unknowns=None)
    return out


def describe(base, u: np.ndarray, r: np.ndarray, measured: MeasuredModes) -> dict:
    """Unknowns, config values, bound flags and per-mode residuals of one point."""
    at_bound = {p: ("low" if x <= AT_BOUND else "high") for (p, *_), x in zip(UNKNOWNS, u,
                                                                             strict=True)
                if x <= AT_BOUND or x >= 1 - AT_BOUND}
    modes = [{"published_hz": float(f), "family": fam,
              "residual_percent": None if not np.isfinite(x) else 100 * float(x)}
             for f, fam, x in zip(measured.frequency_hz, measured.family, r, strict=True)]
    return {"count": count_within(r), "soft": soft_count(r), "unknowns": _raw(u),
            "scaled": [float(x) for x in u], "config": values_at(base, u),
            "at_bound": at_bound, "modes": modes}


def show(title: str, d: dict) -> None:
    print(f"\n{title}: {d['count']} of {len(d['modes'])} within 3 % (soft {d['soft']:.2f})")
    for name, value in d["unknowns"].items():
        flag = f"  AT {d['at_bound'][name].upper()} BOUND" if name in d["at_bound"] else ""
        print(f"    {name:36s} {value:12.5g}{flag}")
    derived = {k: v for k, v in d["config"].items() if k not in d["unknowns"]}
    print("    config: " + ", ".join(f"{k} = {v:.5g}" for k, v in derived.items()))
    for m in d["modes"]:
        r = m["residual_percent"]
        text = "unpaired" if r is None else f"{r:+7.2f} %" + ("  *" if abs(r) <= 100 * WITHIN
                                                              else "")
        print(f"    {m['published_hz']:7.0f} Hz {m['family']:22s} {text}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--popsize", type=int, default=5, help="DE population per unknown")
    ap.add_argument("--maxiter", type=int, default=20, help="DE generations per seed")
    ap.add_argument("--drop-popsize", type=int, default=3)
    ap.add_argument("--drop-maxiter", type=int, default=8, help="0: skip the drop-one runs")
    ap.add_argument("--reach", type=float, nargs="*", default=[],
                    help="published frequencies (Hz) to test alone: the closest mode of "
                         "their family and energy signature anywhere in the box")
    ap.add_argument("--reach-popsize", type=int, default=3)
    ap.add_argument("--reach-maxiter", type=int, default=8)
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")  # the rigid-body notes of torsionally free members
    base = load_gear_set(BASE)
    measured = read_measured(MEASURED)
    # Known points join the initial population: the shipped examples' unknowns.
    known = [scaled(base, load_gear_set(name))
             for name in (BASE, "example:sondkar2012_calibrated")]
    if args.reach:
        results_reach = {}
        for f in args.reach:
            i = int(np.argmin(np.abs(measured.frequency_hz - f)))
            d = reach(base, measured, i, 200 + i, args.reach_popsize, args.reach_maxiter, known)
            results_reach[f"{measured.frequency_hz[i]:.0f}"] = d
            near = ("none of its signature" if d["closest_percent"] is None
                    else f"{d['closest_percent']:+.2f} % (energy distance "
                         f"{d['energy_distance']:.2f})")
            print(f"reach {measured.frequency_hz[i]:7.0f} Hz {measured.family[i]}: closest of "
                  f"its signature {near}; closest of its family, any signature "
                  f"{d['closest_any_signature_percent']:+.2f} % (energy distance "
                  f"{d['closest_any_signature_energy_distance']:.2f}); "
                  f"{d['evaluations']} evaluations", flush=True)
        if args.json:
            with open(args.json, "w", encoding="utf-8") as fh:
                json.dump({"reach": results_reach}, fh, indent=1, allow_nan=False, default=str)
        return
    results: dict = {"unknowns": [{"path": p, "low": lo, "high": hi, "scale": s, "reason": why}
                                  for p, lo, hi, s, why in UNKNOWNS],
                     "settings": vars(args), "seeds": {}, "drop_one": {}}
    archive_u, archive_r = [], []
    started = time.perf_counter()
    for seed in args.seeds:
        print(f"seed {seed}: population {args.popsize * len(UNKNOWNS)}, "
              f"{args.maxiter} generations", flush=True)
        obj = search(base, measured, seed, args.popsize, args.maxiter, known, f"seed {seed}")
        u, r = obj.best()
        results["seeds"][seed] = describe(base, u, r, measured)
        show(f"seed {seed}", results["seeds"][seed])
        archive_u += obj.points
        archive_r += obj.residuals
    all_r = np.array(archive_r)
    best_seed = max(results["seeds"].values(), key=lambda d: (d["count"], d["soft"]))
    results["best"] = best_seed
    print(f"\nBEST COUNT {best_seed['count']} of {len(measured)} "
          f"({len(archive_r)} evaluations, {time.perf_counter() - started:.0f} s); "
          f"at a bound: {', '.join(best_seed['at_bound']) or 'none'}")
    within = np.abs(np.nan_to_num(all_r, nan=1.0)) <= WITHIN
    print("published modes ever within 3 % (share of evaluations):")
    for i, f in enumerate(measured.frequency_hz):
        print(f"    {f:7.0f} Hz  {within[:, i].mean():6.1%}")
    results["ever_within_share"] = within.mean(axis=0).tolist()

    if args.drop_maxiter > 0:
        print("\ndrop one published mode, best count over the other 14:")
        for i in range(len(measured)):
            keep = np.array([k for k in range(len(measured)) if k != i])
            sub = subset(measured, keep)
            # Start from the archive's best points for this subset (pairing recomputed in the
            # search itself; the archive's counts only rank the starting points).
            rank = np.argsort([-(within[k, keep].sum() + 1e-3 * soft_count(all_r[k, keep]))
                               for k in range(len(all_r))])
            starts = [archive_u[k] for k in rank[:args.drop_popsize * len(UNKNOWNS) // 4]]
            obj = search(base, sub, 100 + i, args.drop_popsize, args.drop_maxiter, starts,
                         f"drop {measured.frequency_hz[i]:.0f}")
            u, r = obj.best()
            d = describe(base, u, r, sub)
            results["drop_one"][f"{measured.frequency_hz[i]:.0f}"] = d
            print(f"  without {measured.frequency_hz[i]:7.0f} Hz: {d['count']} of 14 "
                  f"(at a bound: {', '.join(d['at_bound']) or 'none'})", flush=True)
    print(f"total {time.perf_counter() - started:.0f} s")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(results, fh, indent=1, allow_nan=False, default=str)


if __name__ == "__main__":
    main()
