"""Benchmark: a 201-speed Campbell diagram, 0-20,000 rpm (target: 10x one full state-space
eigenvalue solve per speed).

Run ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_campbell.py [--repeat 5]``; record the
numbers in docs/gyroscopic.md. Times the model build and real modal analysis separately from
the sweep, and compares the continuation in speed (default), the per-speed block solve
(``method="full"``) and one full state-space eigenvalue solve per speed, all with one BLAS
thread, for example:sondkar2012 (carrier held) and example:sondkar2012_planetary (turning).
The last timing line is CPU time (``time.process_time``) of back-to-back pairs, the figure to
read on a shared machine.
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_limits


def _best(fn, repeat: int, clock=time.perf_counter) -> list[float]:
    runs = []
    for _ in range(repeat):
        start = clock()
        fn()
        runs.append(clock() - start)
    return runs


def bench(name: str, repeat: int) -> None:
    from herringbone.analysis.campbell import campbell
    from herringbone.analysis.complex_modes import state_matrix
    from herringbone.api import build_model, load_gear_set, modal_analysis

    t0 = time.perf_counter()
    model = build_model(load_gear_set(name))
    modal = modal_analysis(model)
    t1 = time.perf_counter()
    speeds = np.linspace(0.0, 20_000.0, 201)
    result = campbell(model, speeds, modal=modal)
    runs = _best(lambda: campbell(model, speeds, modal=modal), repeat)
    runs_full = _best(lambda: campbell(model, speeds, modal=modal, method="full"), repeat)
    t_cold = time.perf_counter()
    campbell(build_model(load_gear_set(name)), speeds)
    cold = time.perf_counter() - t_cold
    # Reference cost: eigenvalues only of the full 2 x dof state matrix at every speed.
    g1 = model.G(1.0)

    def full_state():
        for n in speeds[::20]:
            w = n * 2 * np.pi / 60
            scipy.linalg.eigvals(state_matrix(model.M, model.K_speed(w), w * g1))

    scale = speeds.size / speeds[::20].size
    with threadpool_limits(limits=1, user_api="blas"):
        full = min(_best(full_state, max(1, repeat // 2))) * scale
        # Under a fluctuating load: pairs run back to back, the median of their ratios.
        pairs = [_best(full_state, 1)[0] * scale / _best(
            lambda: campbell(model, speeds, modal=modal), 1)[0] for _ in range(repeat)]
        # CPU time of this process (time.process_time): less sensitive to other jobs on a
        # shared machine than the wall clock.
        cpu = time.process_time
        cpu_pairs = [(_best(full_state, 1, cpu)[0] * scale,
                      _best(lambda: campbell(model, speeds, modal=modal), 1, cpu)[0])
                     for _ in range(repeat)]
    print(f"== {name}: DOF {model.dofs.size}, state {2 * model.dofs.size}, branches "
          f"{result.frequency_hz.shape[1]}, blocks {result.dataset.attrs['blocks']}")
    print(f"build + real modes: {t1 - t0:.2f} s")
    print(f"campbell 201 speeds (modes given): best {min(runs):.3f} s, runs "
          f"{', '.join(f'{r:.3f}' for r in runs)}")
    print(f"campbell 201 speeds, method='full' (per-speed block solve + tracking): best "
          f"{min(runs_full):.3f} s")
    print(f"campbell 201 speeds from the config (build + modes + sweep): {cold:.2f} s")
    print(f"full state-space eigenvalues only, extrapolated to 201 speeds: {full:.2f} s")
    print(f"speed-up full state-space / continuation (best wall): {full / min(runs):.1f} x; "
          f"method='full' / continuation: {min(runs_full) / min(runs):.1f} x")
    print(f"speed-up full state-space / continuation, back-to-back pairs: median "
          f"{np.median(pairs):.1f} x (range {min(pairs):.1f}-{max(pairs):.1f}, {repeat} pairs)")
    cpu_full = min(p[0] for p in cpu_pairs)
    cpu_cont = min(p[1] for p in cpu_pairs)
    print(f"CPU time (process_time), best of {repeat}: continuation {cpu_cont:.3f} s, full "
          f"state-space extrapolated {cpu_full:.2f} s: {cpu_full / cpu_cont:.1f} x; pairs median "
          f"{np.median([f / c for f, c in cpu_pairs]):.1f} x")
    print(f"max percentage change 0-20,000 rpm: {result.max_percentage_change():.3f} %")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5, help="runs of each sweep (best)")
    args = parser.parse_args()
    warnings.simplefilter("ignore")  # the example's rigid-body arrangement note
    print(f"load average (1, 5, 15 min): {os.getloadavg()}")
    for name in ("example:sondkar2012", "example:sondkar2012_planetary"):
        bench(name, args.repeat)


if __name__ == "__main__":
    main()
