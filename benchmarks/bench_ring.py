"""Benchmark: the elastic ring of sondkar2012 (build, modes, forced response) per mode limit.

Run ``python benchmarks/bench_ring.py``; record the numbers in docs/ring.md. Times the full
finite-element model beside Craig-Bampton reductions at 10, 20 and 40 kHz, and the rigid ring;
then the planetary elastic ring (turning carrier): build and a 201-speed Campbell sweep.
"""

from __future__ import annotations

import time

import numpy as np


def _time(gear_set):
    from herringbone.analysis.response import forced_response
    from herringbone.api import build_model, modal_analysis

    t0 = time.perf_counter()
    model = build_model(gear_set)
    t1 = time.perf_counter()
    modal = modal_analysis(model)
    t2 = time.perf_counter()
    forced_response(model, np.linspace(100.0, 6000.0, 200), modal=modal, peaks=False)
    t3 = time.perf_counter()
    return model.dofs.size, t1 - t0, t2 - t1, t3 - t2


def main() -> None:
    from herringbone.analysis.ring import elastic_variant
    from herringbone.api import load_gear_set

    base = load_gear_set("example:sondkar2012")
    cases = [("rigid ring", base), ("full FE", elastic_variant(base, reduction="none"))]
    cases += [(f"CB {lim / 1e3:.0f} kHz", elastic_variant(base, mode_limit=lim))
              for lim in (10e3, 20e3, 40e3)]
    print(f"{'case':<12} {'DOF':>5} {'build (s)':>10} {'modes (s)':>10} "
          f"{'200-pt response (s)':>20}")
    for name, gear_set in cases:
        dof, build, modes, response = _time(gear_set)
        print(f"{name:<12} {dof:>5} {build:>10.2f} {modes:>10.2f} {response:>20.2f}")
    _planetary()


def _planetary() -> None:
    from herringbone.analysis.campbell import campbell
    from herringbone.api import build_model, load_gear_set, modal_analysis

    for name in ("example:sondkar2012_planetary", "example:sondkar2012_thin_ring_planetary"):
        t0 = time.perf_counter()
        model = build_model(load_gear_set(name))
        t1 = time.perf_counter()
        modal = modal_analysis(model)
        t2 = time.perf_counter()
        campbell(model, np.linspace(0.0, 20000.0, 201), modal=modal)
        t3 = time.perf_counter()
        print(f"{name}: {model.dofs.size} DOF, build {t1 - t0:.2f} s, modes {t2 - t1:.2f} s, "
              f"201-speed Campbell {t3 - t2:.2f} s")


if __name__ == "__main__":
    main()
