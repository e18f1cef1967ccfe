"""Execution: serial = process pool = Dask; failures recorded; kill and resume; the store."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from _study_defs import TINY, write_study

from herringbone.cli import main
from herringbone.errors import ConfigError
from herringbone.study.runner import run_study
from herringbone.study.schema import load_study
from herringbone.study.store import StudyStore, open_study

METRICS = ["kv", "max_mesh_force", "lowest_natural_frequency", "contact_loss"]


@pytest.fixture(scope="module")
def runs(tiny_path, tmp_path_factory):
    """The tiny study run serially, on a 2-process pool and on a 2-worker Dask cluster."""
    from dask.distributed import Client, LocalCluster

    study = load_study(tiny_path)
    root = tmp_path_factory.mktemp("runs")
    out = {}
    out["serial"] = run_study(study, root / "serial", executor="serial")
    out["process"] = run_study(study, root / "process", executor="process", workers=2)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster:
        with Client(cluster) as client:
            out["dask"] = run_study(study, root / "dask", executor="dask", scheduler=client)
        # and through the command line, by scheduler address
        assert main(["study", str(tiny_path), "--out", str(root / "dask-cli"), "--quiet",
                     "--scheduler", cluster.scheduler_address]) == 0
    stores = {name: summary.store for name, summary in out.items()}
    stores["dask-cli"] = root / "dask-cli"
    return {"stores": stores, "serial": out["serial"]}


@pytest.mark.slow
def test_serial_pool_and_dask_give_identical_results(runs):
    stores = runs["stores"]
    sets = {name: open_study(path) for name, path in stores.items()}
    ref = sets["serial"]
    assert (ref["status"].values == "ok").sum() == 3
    for name in ("process", "dask", "dask-cli"):
        ds = sets[name]
        assert list(ds["status"].values) == list(ref["status"].values)
        assert list(ds["error"].values) == list(ref["error"].values)
        for m in METRICS:  # the same arithmetic in every executor: equal to the last bit
            np.testing.assert_array_equal(ds[m].values, ref[m].values)
        a = StudyStore(stores[name]).load_case(0)
        b = StudyStore(stores["serial"]).load_case(0)
        np.testing.assert_array_equal(a["response_force_max"].values,
                                      b["response_force_max"].values)


@pytest.mark.slow
def test_invalid_cases_are_recorded_and_the_others_complete(runs):
    ds = open_study(runs["serial"].store)
    bad = ds["planets.count"].values == 0
    assert runs["serial"].failed == 3 and runs["serial"].computed == 6
    assert set(ds["status"].values[bad]) == {"failed"}
    assert set(ds["status"].values[~bad]) == {"ok"}
    for message in ds["error"].values[bad]:
        assert message == "planets.count: Input should be greater than or equal to 1"
    assert np.isnan(ds["kv"].values[bad]).all() and np.isfinite(ds["kv"].values[~bad]).all()
    # a stiffer sun-planet mesh raises the lowest natural frequency
    ok = ds.isel(case=np.flatnonzero(~bad))
    assert np.all(np.diff(ok["lowest_natural_frequency"].values) > 0)


@pytest.mark.slow
def test_existing_store_needs_resume_and_resume_skips_everything(runs, tiny_path):
    study = load_study(tiny_path)
    store = runs["serial"].store
    with pytest.raises(ConfigError, match="--resume"):
        run_study(study, store, executor="serial")
    again = run_study(study, store, executor="serial", resume=True)
    assert (again.computed, again.already_stored) == (0, 6)
    changed = load_study(write_study(tiny_path.parent, TINY.replace("count = 12", "count = 13"),
                                     "changed.toml"))
    with pytest.raises(ConfigError, match="changed"):
        run_study(changed, store, executor="serial", resume=True)


KILL_STUDY = TINY.replace(
    'values = ["400 N/um", "564.75 N/um", "700 N/um"]',
    'start = "400 N/um"\nstop = "700 N/um"\ncount = 16',
).replace("values = [4, 0]", "values = [4]")


@pytest.mark.slow
def test_sigkill_then_resume_computes_every_case_exactly_once(tmp_path):
    path = write_study(tmp_path, KILL_STUDY, "kill.toml")
    store = StudyStore(tmp_path / "kill.study")
    cmd = [sys.executable, "-m", "herringbone", "study", str(path), "--out", str(store.path),
           "--workers", "2", "--quiet"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    try:
        while len(store.stored_ids()) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the driver, its fork server and its workers
        proc.wait()
    before = store.stored_ids()
    assert 3 <= len(before) < 16, f"kill came too late or too early ({len(before)} stored)"
    stamps = {i: store.case_path(i).stat().st_mtime_ns for i in before}

    summary = run_study(load_study(path), store.path, executor="serial", resume=True)

    assert summary.already_stored == len(before)
    assert summary.computed == 16 - len(before)
    start = [r for r in store.runs() if r["event"] == "start"]
    assert len(start) == 2
    assert sorted(start[1]["submitted"]) == sorted(set(range(16)) - before)  # no recomputation
    assert all(store.case_path(i).stat().st_mtime_ns == stamps[i] for i in before)
    index = [r["case"] for r in store.index()]
    assert sorted(index) == list(range(16))  # each case stored (and indexed) exactly once
    ds = open_study(store.path)
    assert set(ds["status"].values) == {"ok"}
    run_of = dict(zip(ds["case"].values.tolist(), ds["run_id"].values.tolist(), strict=True))
    assert {run_of[i] for i in before} != {summary.run_id}
    assert {run_of[i] for i in set(range(16)) - before} == {summary.run_id}
    # a case stored before the kill equals a fresh computation of it
    from herringbone.study.cases import expand_cases
    from herringbone.study.compute import CaseTask, compute_case

    study = load_study(path)
    first = min(before)
    fresh = compute_case(CaseTask(expand_cases(study)[first], study.base_data(), study.analyses,
                                  tuple(study.metrics)))
    assert float(fresh["kv"]) == ds["kv"].values[first]


@pytest.mark.slow
def test_interrupt_keeps_every_finished_case(tmp_path):
    path = write_study(tmp_path, KILL_STUDY, "int.toml")
    store = StudyStore(tmp_path / "int.study")
    cmd = [sys.executable, "-m", "herringbone", "study", str(path), "--out", str(store.path),
           "--serial", "--quiet"]
    # SIGINT as a terminal delivers it (a shell may start background jobs with it ignored)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while len(store.stored_ids()) < 2 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)  # Ctrl-C
    _, err = proc.communicate(timeout=60)
    stored_now = len(store.stored_ids())
    assert proc.returncode == 130, f"exit {proc.returncode}, {stored_now} stored: {err}"
    assert "interrupted" in err and "Traceback" not in err
    stored = store.stored_ids()
    assert 2 <= len(stored) < 16
    end = [r for r in store.runs() if r["event"] == "end"]
    assert end and end[-1]["interrupted"]
    # a case whose write the Ctrl-C interrupted is stored and counted
    assert end[-1]["computed"] == len(stored)
    ds = open_study(store.path)  # every stored case is complete and readable
    assert set(ds["status"].values[sorted(stored)]) == {"ok"}


def test_interrupt_is_held_until_the_block_ends():
    """Ctrl-C inside a store write (``interrupts_deferred``) is raised after the block."""
    from herringbone.study.store import interrupts_deferred

    finished = False
    with pytest.raises(KeyboardInterrupt), interrupts_deferred():
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)  # a handler would have run by now
        finished = True
    assert finished
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
