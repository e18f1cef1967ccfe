"""Wall time and cases per second of a Monte Carlo study of LTI cases (modes + a 200-point
forced response of the 126-DOF example, ``--samples`` cases, 300 by default) on each
executor: local process pool, Dask LocalCluster (processes, one thread and one BLAS thread
each) with 1 and with ``--workers`` workers (the Dask scaling line), optionally serial and
the bundled stagger x phasing study (9 cases).

Run: ``python benchmarks/study_executors.py [--workers 2] [--samples 300] [--repeat 2]
[--only-dask] [--serial] [--stagger]``. Prints one line per run (with the run log's compute
and store time per case) and::

    dask scaling, <label>: <workers> workers / 1 worker = X x (cases per second)

from the best run of each. The numbers measured on the development machine are in
docs/studies.md.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"  # one BLAS thread everywhere, before numpy loads (workers inherit)

MONTE_CARLO = {
    "name": "tolerances",
    "base": "example:sondkar2012",
    "seed": 1,
    "samples": 36,
    "parameters": [
        {"path": "meshes.sun_planet_stiffness", "distribution": "normal", "std": "25 N/um"},
        {"path": "meshes.ring_planet_stiffness", "distribution": "normal", "std": "25 N/um"},
        {"path": "sun.support.tilting", "distribution": "uniform", "tolerance": "2e6 N*m/rad"},
    ],
    "analyses": {"modes": {}, "response": {"mesh_frequency_hz":
                                           {"start": 50, "stop": 10000, "count": 200}}},
    "metrics": [{"kind": "peak_dynamic_factor"}, {"kind": "lowest_natural_frequency"}],
}


def _run(study, out: Path, executor: str, workers: int):
    """One run; returns (wall s, summary, end record of the run log, CPU s of the workers'
    processes or None). Cluster start excluded."""
    from herringbone.study.runner import run_study
    from herringbone.study.store import StudyStore

    if executor == "dask":
        from dask.distributed import Client, LocalCluster

        # single-threaded BLAS in the workers, as the process pool does
        for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ[name] = "1"
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            from herringbone.study.worker import warm

            client.run(warm)  # warm the workers (run_study does it too: then a no-op)
            cpu0 = client.run(time.process_time)
            t0 = time.perf_counter()
            summary = run_study(study, out, executor="dask", scheduler=client)
            wall = time.perf_counter() - t0
            cpu1 = client.run(time.process_time)
            worker_cpu = sum(cpu1[k] - cpu0[k] for k in cpu0)
    else:
        from threadpoolctl import threadpool_limits

        t0 = time.perf_counter()
        with threadpool_limits(limits=1):  # the serial yardstick: one BLAS thread too
            summary = run_study(study, out, executor=executor, workers=workers)
        wall = time.perf_counter() - t0
        worker_cpu = None
    end = [r for r in StudyStore(out).runs() if r["event"] == "end"][-1]
    return wall, summary, end, worker_cpu


def main() -> None:
    from herringbone.study.schema import load_study

    parser = argparse.ArgumentParser()
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--samples", type=int, default=300, help="Monte Carlo cases")
    parser.add_argument("--repeat", type=int, default=1, help="runs of each (best counts)")
    parser.add_argument("--only-dask", action="store_true", help="skip the process pool")
    parser.add_argument("--serial", action="store_true", help="also run serially")
    parser.add_argument("--stagger", action="store_true", help="also the 9-case study")
    args = parser.parse_args()
    mc = {**MONTE_CARLO, "samples": args.samples}
    studies = {f"monte carlo ({args.samples})": load_study(mc)}
    if args.stagger:
        studies["stagger_phasing (9)"] = load_study("example:stagger_phasing")
    runs = [("dask", 1), ("dask", args.workers)]
    if not args.only_dask:
        runs = [("process", args.workers)] + runs
    if args.serial:
        runs = [("serial", 1)] + runs
    print(f"load average (1, 5, 15 min): {os.getloadavg()}, {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp:
        for label, study in studies.items():
            rate = {}
            for executor, workers in runs:
                for k in range(args.repeat):
                    out = Path(tmp) / f"{study.name}-{executor}-{workers}-{k}"
                    wall, summary, end, worker_cpu = _run(study, out, executor, workers)
                    r = summary.computed / wall
                    rate[(executor, workers)] = max(rate.get((executor, workers), 0.0), r)
                    n = max(summary.computed, 1)
                    print(f"{label:22s} {executor:8s} workers={workers}: {wall:6.2f} s "
                          f"({r:.2f} cases/s, {summary.failed} failed; per case: compute "
                          f"{1e3 * end['compute_s'] / n:.0f} ms, store "
                          f"{1e3 * end['store_s'] / n:.1f} ms; load {os.getloadavg()[0]:.1f})",
                          flush=True)
                    # CPU time per case: the case itself, the rest of its worker process
                    # (Dask task handling, encoding), the driver (store, in-process scheduler).
                    case_cpu = 1e3 * end.get("compute_cpu_s", 0.0) / n
                    extra = "" if worker_cpu is None else (
                        f", worker overhead {1e3 * worker_cpu / n - case_cpu:.1f} ms")
                    print(f"{'':22s} CPU per case: case {case_cpu:.0f} ms{extra}, driver "
                          f"{1e3 * end.get('driver_cpu_s', 0.0) / n:.1f} ms; CPU-bound "
                          f"rate {workers} x 1000 / case CPU = {workers * 1e3 / case_cpu:.2f} "
                          "cases/s" if case_cpu > 0 else "", flush=True)
            ratio = rate[("dask", args.workers)] / rate[("dask", 1)]
            print(f"dask scaling, {label}: {args.workers} workers / 1 worker = {ratio:.2f} x "
                  "(cases per second)")
            if ("process", args.workers) in rate:
                print(f"process pool ({args.workers}) / dask ({args.workers}): "
                      f"{rate[('process', args.workers)] / rate[('dask', args.workers)]:.2f} x")


if __name__ == "__main__":
    main()
