"""Run a study: serially, on a local process pool (default) or on a Dask cluster.

The driver (this process) hands cases to workers and writes each result to the store the
moment it arrives, so an interrupt or a kill loses only the cases still in flight. With
``resume=True`` the cases already stored are skipped (never recomputed); the run log
(``runs.jsonl``) records which cases each run submitted, which makes "every case computed
exactly once" checkable.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import time
import uuid
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import xarray as xr

from herringbone.errors import ConfigError, HerringboneError
from herringbone.study.case_io import EncodedCase
from herringbone.study.cases import Case, expand_cases
from herringbone.study.compute import CaseTask, compute_case, printable
from herringbone.study.schema import Study
from herringbone.study.store import StudyStore, interrupts_deferred, study_hash
from herringbone.study.worker import compute_encoded

EXECUTORS = ("serial", "process", "dask")
# Each worker process runs single-threaded BLAS: cases are the unit of parallelism, and
# oversubscribing the cores with BLAS threads only slows a pool down.
_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
MAX_CHUNK = 16  # cases per Dask task at most


@dataclass(frozen=True)
class RunSummary:
    """What one run did; ``compute_s`` and ``store_s`` as in the run log's end record."""

    store: Path
    total: int
    already_stored: int
    computed: int
    failed: int
    elapsed_s: float
    run_id: str
    compute_s: float = 0.0
    store_s: float = 0.0
    compute_cpu_s: float = 0.0
    driver_cpu_s: float = 0.0
    store_phase_s: float = 0.0  # the log's ``elapsed_s``: without the lock and store repair

    @property
    def run_wall_s(self) -> float:
        """The wall time the run log's figures are over (its ``elapsed_s``, since submission;
        the whole command's where that is not known)."""
        return self.store_phase_s or self.elapsed_s

    @property
    def cases_per_s(self) -> float:
        """As the run log's ``cases_per_s``."""
        wall = self.run_wall_s
        return self.computed / wall if wall > 0 else 0.0

    def line(self) -> str:
        rest = self.total - self.already_stored - self.computed
        tail = f", {rest} not run" if rest else ""
        return (
            f"{self.store}: {self.computed} cases computed ({self.failed} failed), "
            f"{self.already_stored} already stored, {self.total} in the study{tail} "
            f"[{self.elapsed_s:.1f} s, {self.cases_per_s:.2f} cases/s]"
        )

    def cost_line(self) -> str:
        """Per-case cost: wall, the case's own compute, the driver's store write, and the CPU
        time of the cases (in their workers) and of the driver (this process: storing,
        and the scheduler of an in-process Dask cluster)."""
        n = max(self.computed, 1)
        return (
            f"run cost: {self.cases_per_s:.2f} cases/s, {1e3 * self.run_wall_s / n:.1f} ms "
            f"wall per case (compute {1e3 * self.compute_s / n:.1f} ms per case, summed over "
            f"workers; store {1e3 * self.store_s / n:.1f} ms per case; CPU: case "
            f"{1e3 * self.compute_cpu_s / n:.1f} ms, driver {1e3 * self.driver_cpu_s / n:.1f} "
            f"ms per case)"
        )


def _serial(tasks: list[CaseTask]) -> Iterator[xr.Dataset]:
    for task in tasks:
        yield compute_case(task)


def _process_pool(tasks: list[CaseTask], workers: int) -> Iterator[EncodedCase]:
    import multiprocessing
    from concurrent.futures.process import BrokenProcessPool

    # Workers fork from a clean fork server (no locks or threads inherited from the driver,
    # and, unlike "spawn", no re-import of the driver's __main__, which fails for stdin or
    # notebooks); the server preloads the case code once. The BLAS thread variables are read
    # when numpy starts in the server.
    saved = {k: os.environ.get(k) for k in _THREAD_VARS}
    for name in _THREAD_VARS:
        os.environ[name] = "1"
    main_file = getattr(sys.modules.get("__main__"), "__file__", None)
    if main_file is not None and not os.path.isfile(main_file):
        # a driver read from stdin cannot be re-imported by a worker: fork it instead
        context = multiprocessing.get_context("fork")
    elif "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["herringbone.study._preload"])
    else:  # pragma: no cover - Windows
        context = multiprocessing.get_context("spawn")
    from herringbone.study.lifeline import worker_init

    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=context, initializer=worker_init,
        initargs=(os.getpid(),),
    )
    finished = False
    try:
        futures = [pool.submit(compute_encoded, t) for t in tasks]
        for future in as_completed(futures):
            try:
                yield future.result()
            except BrokenProcessPool:
                raise HerringboneError(
                    "a worker process died; the finished cases are stored: run again with "
                    "--resume to compute the rest (a script that runs a study on a process "
                    "pool needs the `if __name__ == \"__main__\":` guard)"
                ) from None
        finished = True
    finally:
        if not finished:  # interrupted: stop the cases in flight (their results are lost
            # anyway) instead of waiting for them at exit
            for process in list(getattr(pool, "_processes", {}).values()):
                process.terminate()
        pool.shutdown(wait=finished, cancel_futures=True)
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def connect(scheduler):
    """A ``dask.distributed.Client`` for an address (or the client given) and whether this
    call created it (and so must close it). Connects before anything is written."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise ConfigError(
            "--scheduler", "a Dask cluster needs dask.distributed: "
            "pip install 'herringbone[cluster]' (the local process pool needs nothing more)"
        ) from None
    if isinstance(scheduler, Client):
        return scheduler, False
    try:
        return Client(scheduler, timeout="20s"), True
    except (OSError, ValueError) as exc:
        raise ConfigError(
            "--scheduler", f"cannot reach the scheduler {scheduler!r}: {exc}"
        ) from None


def chunk_size(cases: int, workers: int) -> int:
    """Cases per Dask task: about four tasks per worker thread (load balance, and an
    interrupt loses at most a chunk in flight per worker), at most ``MAX_CHUNK``."""
    return max(1, min(MAX_CHUNK, -(-cases // (4 * max(workers, 1)))))


def _dask(tasks: list[CaseTask], client) -> Iterator[EncodedCase | xr.Dataset]:
    """Cases on a Dask cluster: the shared inputs (base gear set, analyses, metrics) are
    scattered to the workers once; each task carries a chunk of cases (``study/worker.py``)."""
    from dask.distributed import as_completed as dask_completed

    from herringbone.study.worker import compute_chunk, warm

    client.run(warm)  # imports once per worker, before the first case
    shared = client.scatter(dataclasses.replace(tasks[0], case=None), broadcast=True)
    size = chunk_size(len(tasks), sum(client.nthreads().values()))
    chunks = [tasks[k:k + size] for k in range(0, len(tasks), size)]
    keys = [f"herringbone-cases-{c[0].case.id}-{c[-1].case.id}-{c[0].run_id}" for c in chunks]
    futures = client.map(compute_chunk, [[t.case for t in c] for c in chunks], shared=shared,
                         key=keys, pure=False)
    by_key = {f.key: c for f, c in zip(futures, chunks, strict=True)}
    try:
        for future in dask_completed(futures):
            try:
                results = future.result()
            except Exception as exc:  # the worker died on this chunk (KilledWorker ...)
                results = [_infrastructure_failure(t, exc) for t in by_key[future.key]]
            future.release()  # the chunk's bytes are not kept on the worker
            yield from results
    finally:
        for f in futures:
            f.cancel()
        shared.release()


def _infrastructure_failure(task: CaseTask, exc: BaseException) -> xr.Dataset:
    """A failed-case record for a task whose worker died (the case may be the culprit)."""
    now = datetime.now(UTC).isoformat()
    ds = xr.Dataset({m.label: ((), float("nan")) for m in task.metrics})
    ds.attrs.update(
        case=int(task.case.id), status="failed",
        error=printable(f"worker failed on this case (or its chunk): {type(exc).__name__}: "
                        f"{exc}"),
        traceback="",
        started=now, finished=now, elapsed_s=float("nan"), host="", pid=-1,
        run_id=task.run_id, study_hash=task.study_hash,
    )
    return ds


def _progress(enabled: bool, console):
    from contextlib import nullcontext

    if not enabled:
        return nullcontext(None)
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("failed {task.fields[failed]}"),
        TimeElapsedColumn(),
        TextColumn("eta"),
        TimeRemainingColumn(),
        console=console or Console(stderr=True),
        transient=False,
    )


def open_or_create(
    path: Path, study: Study, base: dict, cases: list[Case], resume: bool
) -> StudyStore:
    """The store for a run: a new one, or (``resume``) the existing one if it matches."""
    store = StudyStore(path)
    if not store.exists():
        return StudyStore.create(path, study, base, cases)
    if not resume:
        raise ConfigError(
            "--out", f"{path} already holds a study; pass --resume to continue it, "
            "or choose another --out"
        )
    store = StudyStore.open(path)
    if store.hash != study_hash(study, base, cases):
        raise ConfigError(
            "--resume", f"the study definition (or its base gear set) changed since {path} was "
            "created; results would mix two studies: use a new --out"
        )
    return store


def run_study(
    study: Study,
    store: str | Path,
    *,
    executor: str = "process",
    workers: int | None = None,
    scheduler=None,
    resume: bool = False,
    progress: bool = False,
    console=None,
) -> RunSummary:
    """Run every case of ``study`` not yet in ``store``; each result is stored as it finishes.

    Parameters
    ----------
    study : Study
    store : path
        Study store directory (created; with ``resume`` an existing one is continued).
    executor : {"serial", "process", "dask"}
        ``"dask"`` needs ``scheduler``: an address (``tcp://host:8786``) or a
        ``dask.distributed.Client``.
    workers : int, optional
        Process-pool size (default: the number of CPUs).
    resume : bool
        Continue an interrupted study: stored cases are kept and not recomputed.
    progress : bool
        Show a rich progress bar (on stderr unless ``console`` is given).

    Returns
    -------
    RunSummary
    """
    if executor not in EXECUTORS:
        raise ConfigError("executor", f"unknown executor {executor!r}; one of {EXECUTORS}")
    if executor == "dask" and scheduler is None:
        raise ConfigError("--scheduler", "the dask executor needs a scheduler address")
    from herringbone.limits import MAX_WORKERS

    if workers is not None and not 1 <= workers <= MAX_WORKERS:
        raise ConfigError("--workers", f"must lie in 1..{MAX_WORKERS}, got {workers}")
    cases = expand_cases(study)
    base = study.base_data()
    say_base_notes(base)
    client, own_client = connect(scheduler) if executor == "dask" else (None, False)
    try:
        store = open_or_create(Path(store), study, base, cases, resume)
        return _run(store, study, cases, base, executor, workers, client, progress, console)
    finally:
        if own_client:
            client.close()


def say_base_notes(base: dict) -> None:
    """The base gear set's arrangement notes (e.g. the rigid-body note), once, here in the
    driver: the cases keep theirs quiet (one per worker process said the same line)."""
    from herringbone.config.io import load_gear_set
    from herringbone.model.assembly import say_arrangement_notes

    try:
        gear_set = load_gear_set(base)
    except Exception:  # noqa: BLE001 (a base the cases complete is no error of its own)
        return
    say_arrangement_notes(gear_set)  # the notes alone: no model is built for them


def _run(store: StudyStore, study: Study, cases: list[Case], base: dict, executor: str,
         workers: int | None, client, progress: bool, console) -> RunSummary:
    """Lock the store, submit the cases not stored yet and store each result."""
    t0 = time.perf_counter()
    with store.lock():
        store.repair()
        done = store.stored_ids()
        todo = [c for c in cases if c.id not in done]
        run_id = uuid.uuid4().hex[:12]
        tasks = [
            CaseTask(c, base, study.analyses, tuple(study.metrics), store.hash, run_id)
            for c in todo
        ]
        store.log_run(
            {
                "run_id": run_id,
                "event": "start",
                "time": datetime.now(UTC).isoformat(),
                "executor": executor,
                "workers": workers,
                "pid": os.getpid(),
                "submitted": [c.id for c in todo],
            }
        )
        if executor == "serial" or not tasks:
            results = _serial(tasks)
        elif executor == "process":
            results = _process_pool(tasks, min(workers or os.cpu_count() or 1, len(tasks)))
        else:
            results = _dask(tasks, client)
        bar = _progress(progress, console)
        from herringbone.study.lifeline import sigterm_as_interrupt

        with sigterm_as_interrupt():
            cost = _store_results(results, store, run_id, bar, study.name, len(cases),
                                  len(done))
    return RunSummary(store.path, len(cases), len(done), cost["computed"], cost["failed"],
                      time.perf_counter() - t0, run_id, cost["compute_s"], cost["store_s"],
                      cost["compute_cpu_s"], cost["driver_cpu_s"], cost["elapsed_s"])


def _store_results(results, store: StudyStore, run_id: str, progress, name: str, total: int,
                   done: int) -> dict:
    """Write each result as it arrives; log the run's end, also when interrupted.

    The end record carries the run's cost: ``elapsed_s`` (wall since the first submission),
    ``compute_s`` (the cases' own ``elapsed_s`` summed; over the workers' wall when
    parallel), ``store_s`` (wall spent writing cases), ``cases_per_s`` and the per-case
    ``compute_ms_per_case`` / ``store_ms_per_case``; CPU time: ``compute_cpu_s`` (the cases'
    own ``cpu_s`` summed) and ``driver_cpu_s`` (this process over the run), with their
    ``..._ms_per_case``.
    """
    computed = failed = 0
    interrupted = False
    start, cpu_start = time.perf_counter(), time.process_time()
    compute_s = store_s = compute_cpu = 0.0
    try:
        with progress as bar:
            task_id = None if bar is None else bar.add_task(
                name, total=total, completed=done, failed=0
            )
            for ds in results:
                # A Ctrl-C during the write is held by write_case until the case is stored,
                # then passed on to this block: the stored case is counted before it raises.
                with interrupts_deferred():
                    t_write = time.perf_counter()
                    store.write_case(ds)
                    store_s += time.perf_counter() - t_write
                    compute_s += float(ds.attrs.get("elapsed_s", 0.0))
                    compute_cpu += float(ds.attrs.get("cpu_s", 0.0))
                    computed += 1
                    failed += ds.attrs["status"] != "ok"
                if bar is not None:
                    bar.update(task_id, advance=1, failed=failed)
    except KeyboardInterrupt:
        interrupted = True
        raise
    finally:
        results.close()
        elapsed = time.perf_counter() - start
        driver_cpu = time.process_time() - cpu_start
        n = max(computed, 1)
        store.log_run(
            {
                "run_id": run_id,
                "event": "end",
                "time": datetime.now(UTC).isoformat(),
                "computed": computed,
                "failed": failed,
                "interrupted": interrupted,
                "elapsed_s": round(elapsed, 6),
                "compute_s": round(compute_s, 6),
                "store_s": round(store_s, 6),
                "cases_per_s": round(computed / elapsed, 6) if elapsed > 0 else 0.0,
                "compute_ms_per_case": round(1e3 * compute_s / n, 3),
                "store_ms_per_case": round(1e3 * store_s / n, 3),
                "compute_cpu_s": round(compute_cpu, 6),
                "driver_cpu_s": round(driver_cpu, 6),
                "compute_cpu_ms_per_case": round(1e3 * compute_cpu / n, 3),
                "driver_cpu_ms_per_case": round(1e3 * driver_cpu / n, 3),
            }
        )
    return {"computed": computed, "failed": failed, "compute_s": compute_s,
            "elapsed_s": elapsed, "store_s": store_s, "compute_cpu_s": compute_cpu,
            "driver_cpu_s": driver_cpu}
