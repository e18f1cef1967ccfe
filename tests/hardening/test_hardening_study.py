"""Studies: checksums, corrupt cases recomputed, torn index lines, names, limits, units,
the pool ends with its driver (item 7, 3, 4)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from _helpers import REFUSE_WITHIN_S, assert_one_line_error, run_cli

from herringbone.errors import ConfigError
from herringbone.study.cases import expand_cases
from herringbone.study.runner import run_study
from herringbone.study.schema import load_study
from herringbone.study.store import StudyStore, _append_line, open_study, read_lines

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "study"))
from _study_defs import TINY, write_study  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
OK_STUDY = TINY.replace("values = [4, 0]", "values = [4]")  # 3 cases, all valid


@pytest.fixture(scope="module")
def computed_store(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hardening_study")
    path = write_study(folder, OK_STUDY, "ok.toml")
    summary = run_study(load_study(path), folder / "ok.study", executor="serial")
    assert summary.computed == 3 and summary.failed == 0
    return path, folder / "ok.study"


@pytest.fixture
def stored(computed_store, tmp_path):
    """A private copy of the computed 3-case store (the study file beside it)."""
    import shutil

    path, folder = computed_store
    shutil.copytree(path.parent, tmp_path / "s")
    return tmp_path / "s" / path.name, StudyStore(tmp_path / "s" / folder.name)


def test_corrupt_cases_are_reported_then_recomputed_on_resume(stored):
    path, store = stored
    before = open_study(store.path)
    records = {r["case"]: r for r in store.index()}
    assert all(len(r["sha256"]) == 64 for r in records.values())
    store.case_path(0).write_bytes(b"\x89HDF\r\n garbage")  # unreadable
    data = bytearray(store.case_path(1).read_bytes())
    data[len(data) // 2] ^= 0xFF  # one flipped byte: still maybe readable, checksum fails
    store.case_path(1).write_bytes(bytes(data))

    from herringbone.study.report import text_report

    ds = open_study(store.path)  # goes on past the bad file
    assert ds["status"].values[0] == "corrupt" and "cannot be read" in ds["error"].values[0]
    # Printed numbers count from 1; the file keeps its 0-based id.
    assert "case 1: case file case-000000.nc cannot be read" in text_report(ds)

    summary = run_study(load_study(path), store.path, executor="serial", resume=True)
    assert summary.computed == 2 and summary.already_stored == 1
    after = open_study(store.path)
    assert list(after["status"].values) == ["ok"] * 3
    assert after["kv"].values.tolist() == before["kv"].values.tolist()
    assert sorted(r["case"] for r in store.index()) == [0, 1, 2]  # each indexed once


def test_torn_index_line_does_not_swallow_the_next_record(tmp_path):
    index = tmp_path / "index.jsonl"
    _append_line(index, {"case": 0, "status": "ok"})
    with open(index, "a") as fh:
        fh.write('{"case": 1, "sta')  # a kill in the middle of a line
    _append_line(index, {"case": 2, "status": "ok"})
    assert [r["case"] for r in read_lines(index)] == [0, 2]


def test_resume_rewrites_a_torn_index(stored):
    path, store = stored
    with open(store.index_path, "a") as fh:
        fh.write('{"case": 7, "stat')
    run_study(load_study(path), store.path, executor="serial", resume=True)
    assert store.index_path.read_text().endswith("\n")
    assert sorted(r["case"] for r in store.index()) == [0, 1, 2]


def test_truncated_study_json_is_one_line(stored, capsys):
    _, store = stored
    text = store.meta_path.read_text()
    store.meta_path.write_text(text[: len(text) // 2])
    rc, _, err, elapsed = run_cli(capsys, "study-report", store.path)
    assert_one_line_error(rc, err, "study.json", elapsed)


BAD_STUDIES = [
    (OK_STUDY.replace('name = "kv"', 'name = "k/v"').replace('objective = "kv"',
                                                              'objective = "k/v"'),
     "metrics.0.name"),
    (OK_STUDY.replace('name = "kv"', 'name = "$k_v$"').replace('objective = "kv"',
                                                                'objective = "$k_v$"'),
     "metrics.0.name"),
    (OK_STUDY.replace('name = "tiny"', 'name = "../escape"'), "name"),
    (OK_STUDY.replace('values = [4]', 'start = 3\nstop = 6\ncount = 100000000'),
     "parameters.1.count"),
    (OK_STUDY.replace('count = 12 }', 'count = 100000000 }'), "mesh_frequency_hz.count"),
    ("seed = 1\nsamples = 100000000\n" + OK_STUDY, "samples"),
]


@pytest.mark.parametrize(("text", "field"), BAD_STUDIES, ids=[f for _, f in BAD_STUDIES])
def test_bad_study_definitions_refused_at_load(tmp_path, capsys, text, field):
    path = write_study(tmp_path, text, "bad.toml")
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        expand_cases(load_study(path))
    assert time.perf_counter() - t0 < REFUSE_WITHIN_S
    rc, _, err, elapsed = run_cli(capsys, "study", path, "--out", tmp_path / "s.study",
                                  "--serial", "--quiet")
    assert_one_line_error(rc, err, field, elapsed)
    assert not (tmp_path / "s.study").exists()


def test_grid_product_beyond_the_limit(tmp_path):
    text = OK_STUDY.replace('values = ["400 N/um", "564.75 N/um", "700 N/um"]',
                            'start = "400 N/um"\nstop = "700 N/um"\ncount = 100000') \
                   .replace("values = [4]", "start = 3\nstop = 6\ncount = 100000")
    study = load_study(write_study(tmp_path, text, "big.toml"))
    with pytest.raises(ConfigError, match="limit is"):
        expand_cases(study)


@pytest.mark.parametrize(("values", "problem"), [
    ('start = "1 kg"\nstop = "2 kg"\ncount = 3', "has units of kg"),
    ('distribution = "normal"\nnominal = "1e7 N*m/rad"\nstd = "5 %"', "has units of %"),
])
def test_study_ranges_must_match_the_field_dimension(tmp_path, values, problem):
    text = OK_STUDY.replace('path = "meshes.sun_planet_stiffness"\nvalues = ["400 N/um", '
                            '"564.75 N/um", "700 N/um"]',
                            f'path = "sun.support.tilting"\n{values}')
    if "distribution" in values:
        text = "samples = 2\n" + text
    study = load_study(write_study(tmp_path, text, "units.toml"))
    with pytest.raises(ConfigError, match=r"parameters\[0\]\.(start|std)") as info:
        expand_cases(study)
    assert problem in info.value.problem


def _descendants(pid: int) -> set[int]:
    parents = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            parents[int(entry)] = int(stat.rsplit(")", 1)[1].split()[1])
    out, frontier = set(), {pid}
    while frontier:
        frontier = {p for p, parent in parents.items() if parent in frontier} - out
        out |= frontier
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_pool_processes_end_with_the_driver(tmp_path, sig):
    text = OK_STUDY.replace('values = ["400 N/um", "564.75 N/um", "700 N/um"]',
                            'start = "400 N/um"\nstop = "700 N/um"\ncount = 40')
    path = write_study(tmp_path, text, "pool.toml")
    store = StudyStore(tmp_path / "pool.study")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "herringbone", "study", str(path), "--out",
                             str(store.path), "--workers", "2", "--quiet"], env=env,
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while len(store.stored_ids()) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        children = _descendants(proc.pid)
        assert len(children) >= 2, "no pool workers seen"
        os.kill(proc.pid, sig)  # the driver only, not its process group
        proc.wait(timeout=60)
        deadline = time.monotonic() + 15
        while any(_alive(p) for p in children) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [p for p in children if _alive(p)]
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    assert json.loads(store.meta_path.read_text())["hash"]


@pytest.mark.slow
def test_study_report_command_goes_on_past_a_corrupt_case(stored, capsys):
    _, store = stored
    store.case_path(2).write_bytes(b"not netCDF")
    rc, out, err, _ = run_cli(capsys, "study-report", store.path, "--out", store.path / "r")
    assert rc == 0, err
    assert "case 3: case file case-000002.nc cannot be read" in out  # numbers from 1
    assert (store.path / "r" / "report.html").is_file()


@pytest.mark.parametrize(("out", "args", "problem"), [
    ("afile", [], "is a file"),
    ("afile/under", [], "cannot create"),
    ("w.study", ["--workers", "100000000"], "--workers"),
])
def test_study_out_and_workers(tmp_path, capsys, out, args, problem):
    path = write_study(tmp_path, OK_STUDY, "ok.toml")
    (tmp_path / "afile").write_text("x")
    rc, _, err, elapsed = run_cli(capsys, "study", path, "--out", tmp_path / out, "--quiet",
                                  *args)
    assert_one_line_error(rc, err, None, elapsed)
    assert problem in err
