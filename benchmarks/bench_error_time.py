"""Benchmark: separated points of ``error-response --mesh-model ntv`` (time integration).

Usage: ``python benchmarks/bench_error_time.py [--long] [--reference]``.

Times one mesh-frequency point end to end through ``error_response`` (667 N m, 1 kHz, 8 mesh
harmonics) where teeth separate: planet-1 runout 110 um (``L = Z_p = 39``), sun runout
300 um (``L = Z_s = 47``) and, with ``--long``, the bundled sun + planet case (sun 10 um +
planet-1 110 um, ``L = 1833``).
``--reference`` also times the stepwise reference loop of the same integration (L = 39
only; it has the same steps). Prints CPU and wall seconds and the load average (the machine
is shared: CPU time is the figure to compare). BLAS runs single-threaded.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads OpenBLAS

import argparse  # noqa: E402
import time  # noqa: E402

from herringbone.analysis.error_response import error_response  # noqa: E402
from herringbone.config.io import deep_merge, parse_gear_set, read_source  # noqa: E402

CASES = {
    "planet-1 runout 110 um (L = 39)": {"planets": [{"planet": 1, "runout": "110 um"}]},
    "sun runout 300 um (L = 47)": {"sun_runout": "300 um"},
    "sun 10 um + planet-1 110 um (L = 1833)": {"sun_runout": "10 um",
                                               "planets": [{"planet": 1, "runout": "110 um"}]},
}


def _point(errors: dict):
    gs = parse_gear_set(deep_merge(read_source("example:sondkar2012")[0], {"errors": errors}))
    cpu, wall = time.process_time(), time.perf_counter()
    ds = error_response(gs, [1000.0], mesh_model="ntv", torque=667.0).dataset
    return ds, time.process_time() - cpu, time.perf_counter() - wall


def _reference(errors: dict) -> float:
    """CPU seconds of the stepwise reference integration of the same point."""
    import herringbone.analysis.error_time as error_time

    integrate = error_time.NewmarkSolver.integrate

    def stepwise(self, drive, progress=None, stepwise=False):
        return integrate(self, drive, progress, stepwise=True)

    error_time.NewmarkSolver.integrate = stepwise
    try:
        return _point(errors)[1]
    finally:
        error_time.NewmarkSolver.integrate = integrate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--long", action="store_true", help="also the L = 1833 case")
    parser.add_argument("--reference", action="store_true", help="also the stepwise loop")
    args = parser.parse_args()
    for name, errors in list(CASES.items())[:3 if args.long else 2]:
        ds, cpu, wall = _point(errors)
        print(f"{name}: {str(ds['method'].values[0])}, periodicity "
              f"{float(ds['periodicity'][0]):.1e}, {int(ds['newton_iterations'][0])} periods, "
              f"{ds.attrs['time_samples']} harmonic-balance samples: CPU {cpu:.1f} s, "
              f"wall {wall:.1f} s, load average {os.getloadavg()[0]:.1f}")
        if args.reference and "L = 39" in name:
            print(f"  the stepwise reference loop: CPU {_reference(errors):.1f} s")


if __name__ == "__main__":
    main()
