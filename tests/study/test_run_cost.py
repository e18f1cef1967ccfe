"""The run log's cost record (issue 15): cases per second, compute and store time."""

from __future__ import annotations

import time

import pytest
from _study_defs import TINY, write_study

from herringbone.study.runner import run_study
from herringbone.study.schema import load_study
from herringbone.study.store import StudyStore

TWO_CASES = TINY.replace(
    'values = ["400 N/um", "564.75 N/um", "700 N/um"]', 'values = ["400 N/um", "700 N/um"]'
).replace("values = [4, 0]", "values = [4]")


def test_end_record_carries_the_run_cost(tmp_path):
    study = load_study(write_study(tmp_path, TWO_CASES))
    summary = run_study(study, tmp_path / "store", executor="serial")
    assert summary.computed == 2
    end = [r for r in StudyStore(summary.store).runs() if r["event"] == "end"][-1]
    index = StudyStore(summary.store).index()
    stored = sorted(StudyStore(summary.store).load_case(r["case"]).attrs["elapsed_s"]
                    for r in index)
    assert len(stored) == 2
    # compute_s is the stored cases' own compute times summed (rounded to 1 us in the log)
    assert end["compute_s"] == pytest.approx(sum(stored), abs=2e-6)
    assert 0 < end["store_s"] <= end["elapsed_s"]
    # serial: computing and storing happen in turn inside the run's wall
    assert end["compute_s"] + end["store_s"] <= end["elapsed_s"] * (1 + 1e-6) + 2e-6
    assert end["cases_per_s"] == pytest.approx(2 / end["elapsed_s"], rel=1e-4)
    assert "cases/s]" in summary.line()
    # The per-case cost: the same figures in the summary's line and in the log.
    assert summary.compute_s == pytest.approx(end["compute_s"], abs=2e-6)
    assert summary.store_s == pytest.approx(end["store_s"], abs=2e-6)
    assert end["compute_ms_per_case"] == pytest.approx(1e3 * end["compute_s"] / 2, abs=2e-3)
    assert end["store_ms_per_case"] == pytest.approx(1e3 * end["store_s"] / 2, abs=2e-3)
    line = summary.cost_line()
    assert f"{summary.cases_per_s:.2f} cases/s" in line
    assert f"compute {1e3 * summary.compute_s / 2:.1f} ms per case" in line
    assert f"store {1e3 * summary.store_s / 2:.1f} ms per case" in line


def test_end_record_carries_cpu_time(tmp_path):
    """CPU accounting (issue 15): each case's own CPU time, summed in the log; the driver's."""
    study = load_study(write_study(tmp_path, TWO_CASES))
    summary = run_study(study, tmp_path / "store", executor="serial")
    store = StudyStore(summary.store)
    end = [r for r in store.runs() if r["event"] == "end"][-1]
    cpu = [store.load_case(r["case"]).attrs["cpu_s"] for r in store.index()]
    wall = [store.load_case(r["case"]).attrs["elapsed_s"] for r in store.index()]
    assert all(c > 0 for c in cpu)
    assert end["compute_cpu_s"] == pytest.approx(sum(cpu), abs=2e-6)
    # serial: the driver computes the cases too, so its CPU holds theirs
    assert end["driver_cpu_s"] >= sum(cpu) - 2e-6
    # one process, one BLAS thread: a case's CPU time cannot much exceed its wall
    assert sum(cpu) <= 1.5 * sum(wall) + 0.05
    assert end["compute_cpu_ms_per_case"] == pytest.approx(1e3 * sum(cpu) / 2, abs=2e-3)
    assert f"CPU: case {1e3 * summary.compute_cpu_s / 2:.1f} ms" in summary.cost_line()


@pytest.mark.parametrize("cases, workers, size", [
    (300, 2, 16), (60, 2, 8), (9, 2, 2), (3, 4, 1), (1, 1, 1), (1000, 64, 4)])
def test_dask_chunk_size(cases, workers, size):
    """The smallest chunk giving at most four tasks per worker thread, capped at MAX_CHUNK."""
    from herringbone.study.runner import MAX_CHUNK, chunk_size

    got = chunk_size(cases, workers)
    assert got == size and 1 <= got <= MAX_CHUNK
    if got < MAX_CHUNK:
        assert -(-cases // got) <= 4 * workers
        assert got == 1 or -(-cases // (got - 1)) > 4 * workers


def test_a_case_stored_under_ctrl_c_is_counted_in_the_end_record(tmp_path, monkeypatch):
    """Ctrl-C during a case's write: the case is stored (the interrupt is held) and the
    run log's end record counts it (it used to say ``computed`` one less than stored)."""
    import os
    import signal

    from herringbone.study import store as store_module

    append = store_module._append_line

    def append_then_interrupt(path, record):
        append(path, record)
        if path.name == "index.jsonl":  # the case's last write: Ctrl-C arrives here
            os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(store_module, "_append_line", append_then_interrupt)
    study = load_study(write_study(tmp_path, TWO_CASES))
    with pytest.raises(KeyboardInterrupt):
        run_study(study, tmp_path / "store", executor="serial")
    store = StudyStore(tmp_path / "store")
    end = [r for r in store.runs() if r["event"] == "end"][-1]
    assert end["interrupted"]
    assert len(store.stored_ids()) == 1
    assert end["computed"] == 1


def test_printed_cases_per_second_is_the_logged_one(tmp_path, monkeypatch):
    """The summary's cases/s (printed) is the run log's, also when the lock and the store's
    repair before submission take time (a resume verifies every stored case's checksum)."""
    repair = StudyStore.repair

    def slow_repair(self):
        time.sleep(0.3)
        return repair(self)

    monkeypatch.setattr(StudyStore, "repair", slow_repair)
    study = load_study(write_study(tmp_path, TWO_CASES))
    summary = run_study(study, tmp_path / "store", executor="serial")
    end = [r for r in StudyStore(summary.store).runs() if r["event"] == "end"][-1]
    assert summary.cases_per_s == pytest.approx(end["cases_per_s"], rel=1e-5, abs=2e-6)
    assert f"{end['cases_per_s']:.2f} cases/s" in summary.cost_line()
    assert summary.elapsed_s >= end["elapsed_s"] + 0.3  # the summary line's wall: all of it
