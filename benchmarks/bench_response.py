"""Benchmark: 2000-point LTI sweep of sondkar2012 (3 harmonics, 16 meshes), modal vs direct.

Usage::

    python benchmarks/bench_response.py [--repeat 7] [--direct-repeat 1]

The eigen solve (``modal_analysis``) is timed separately and passed in, so the modal sweep
is timed "after the eigen solve". Reported: best and median of ``--repeat`` runs for the
modal sweep (a) mesh forces only (force max/RMS, dynamic factor, DTE), (b) plus
planet-bearing and support forces, (c) plus peak finding and attribution; and the direct
solve for (a). Targets: (a) under 50 ms, at least 20 times faster than direct (issue 3);
2000 points in 10 ms, at least 150 times the direct solve (issue 15).

BLAS runs single-threaded unless ``OPENBLAS_NUM_THREADS`` is set: on two cores the thread
hand-off costs more than it gains on these small products and 126 x 126 solves (measured two
times slower; see docs/response.md).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads OpenBLAS

import argparse  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from herringbone.analysis.modal import modal_analysis  # noqa: E402
from herringbone.analysis.response import forced_response  # noqa: E402
from herringbone.config.io import load_gear_set  # noqa: E402
from herringbone.model.assembly import build_model  # noqa: E402


def timed(fn, repeat: int) -> tuple[float, float, float]:
    """Best and median wall time, and best CPU time of this process (all threads), s.

    CPU time is less disturbed than wall time when other jobs share the two cores.
    """
    wall, cpu = [], []
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return min(wall), float(np.median(wall)), min(cpu)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--direct-repeat", type=int, default=1)
    parser.add_argument("--points", type=int, default=2000)
    args = parser.parse_args(argv)

    model = build_model(load_gear_set("example:sondkar2012"))
    start = time.perf_counter()
    modes = modal_analysis(model)
    eigen = time.perf_counter() - start
    f = np.linspace(0.0, 6000.0, args.points)
    forced_response(model, f[:10], modal=modes)  # warm caches (K, M, V products)

    def run(method="modal", element_forces=False, peaks=False):
        return forced_response(model, f, method=method, modal=modes,
                               element_forces=element_forces, peaks=peaks)

    a = timed(run, args.repeat)
    b = timed(lambda: run(element_forces=True), args.repeat)
    c = timed(lambda: run(element_forces=True, peaks=True), max(1, args.repeat // 2))
    d = timed(lambda: run("direct"), args.direct_repeat)
    modal, direct = run(), run("direct")
    err = np.abs(modal.dataset["mesh_force"].values - direct.dataset["mesh_force"].values)
    rel = float(err.max() / np.abs(direct.dataset["mesh_force"].values).max())

    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"numpy {np.__version__}, OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}")
    print(f"sweep: {args.points} mesh frequencies x 3 harmonics x {len(model.meshes)} meshes, "
          f"{model.dofs.size} DOF")
    print(f"eigen solve + classification (modal_analysis): {eigen * 1e3:8.1f} ms")
    print(f"load average (1, 5, 15 min): {os.getloadavg()}")
    print(f"{'(ms)':<36} {'best wall':>10} {'median':>8} {'best CPU':>9}")
    for label, t in (("modal, mesh forces only", a), ("modal, + bearing/support forces", b),
                     ("modal, + element forces and peaks", c), ("direct, mesh forces only", d)):
        print(f"{label:<36} {t[0] * 1e3:>10.1f} {t[1] * 1e3:>8.1f} {t[2] * 1e3:>9.1f}")
    print(f"speed-up direct / modal (best wall): {d[0] / a[0]:8.1f} x")
    # The direct solve is timed --direct-repeat times (once by default) against the best of
    # --repeat modal runs: on a loaded machine the wall ratio grows with the load (one slow
    # direct run); the CPU ratio much less.
    print(f"speed-up direct / modal (best CPU):  {d[2] / a[2]:8.1f} x")
    print(f"max |modal - direct| / max |direct|: {rel:.2e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
