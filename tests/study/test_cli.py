"""``herringbone study`` and ``herringbone study-report`` end to end."""

from __future__ import annotations

import csv

import numpy as np
import pytest
import xarray as xr

from herringbone.cli import main
from herringbone.study.report import ranked
from herringbone.study.store import open_study


@pytest.fixture(scope="module")
def store(tiny_path):
    out = tiny_path.parent / "cli.study"
    assert main(["study", str(tiny_path), "--out", str(out), "--serial", "--quiet"]) == 0
    return out


def test_study_command_stores_every_case(store, capsys):
    ds = open_study(store)
    assert ds.sizes["case"] == 6
    assert sorted(set(ds["status"].values)) == ["failed", "ok"]
    assert ds["meshes.sun_planet_stiffness"].attrs["units"] == "N/um"
    np.testing.assert_allclose(ds["meshes.sun_planet_stiffness"].values[::2], [400, 564.75, 700])


def test_existing_store_without_resume_is_a_one_line_error(store, tiny_path, capsys):
    assert main(["study", str(tiny_path), "--out", str(store), "--serial"]) == 2
    err = capsys.readouterr().err
    assert "--resume" in err and "Traceback" not in err
    assert main(["study", str(tiny_path), "--out", str(store), "--serial", "--resume",
                 "--quiet"]) == 0
    assert "0 cases computed" in capsys.readouterr().err


def test_bad_study_file_is_a_one_line_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\nbase = "example:sondkar2012"\n[[parameters]]\n'
                   'path = "teeth.sun"\nvalues = [47]\n[analyses.modes]\n'
                   '[[metrics]]\nkind = "lowest_natural_frequency"\n')
    assert main(["study", str(bad), "--out", str(tmp_path / "s")]) == 2
    assert "parameters[0].path: teeth.sun: no field 'sun' in teeth" in capsys.readouterr().err


def test_study_report_tables_figures_best_and_worst(store, tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["study-report", str(store), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    ds = open_study(store)
    best, worst = ranked(ds, "kv")
    assert best[0] == int(ds["case"].values[np.nanargmin(ds["kv"].values)])
    # Printed case numbers count from 1 (ids, and the case files, from 0).
    assert f"best cases {[c + 1 for c in best]}" in text
    assert f"worst cases {[c + 1 for c in worst]}" in text
    assert (ds["case_number"].values == ds["case"].values + 1).all()
    assert "planets.count: Input should be greater than or equal to 1" in text
    html = (out / "report.html").read_text()
    assert html.count("<img") >= 4  # a sensitivity figure per metric, response curves
    assert "Failed cases" in html
    rows = list(csv.DictReader((out / "metrics.csv").open()))
    assert len(rows) == 6 and rows[1]["status"] == "failed"
    assert rows[1]["error"].startswith("planets.count")


def test_sampled_study_report_uses_correlation(tmp_path):
    from _study_defs import BASE

    from herringbone.study.report import sensitivity, study_report
    from herringbone.study.runner import run_study
    from herringbone.study.schema import load_study

    (tmp_path / "tiny_base.toml").write_text(BASE)
    study = load_study({
        "name": "mc", "base": str(tmp_path / "tiny_base.toml"), "seed": 5, "samples": 14,
        "parameters": [{"path": "meshes.sun_planet_stiffness", "distribution": "uniform",
                        "low": "300 N/um", "high": "800 N/um"}],
        "analyses": {"modes": {}},
        "metrics": [{"kind": "lowest_natural_frequency"}],
    })
    summary = run_study(study, tmp_path / "mc.study", executor="serial")
    ds = open_study(summary.store)
    ((metric, parameter, measure, r),) = sensitivity(ds)
    assert measure == "correlation" and parameter == "meshes.sun_planet_stiffness"
    assert r > 0.9  # a stiffer mesh, a higher lowest natural frequency
    assert (study_report(ds, tmp_path / "rep", summary.store)).stat().st_size > 10_000


def test_study_store_and_report_tables_carry_the_run_metadata(store, tmp_path):
    """The study command's case files and study-report's metrics.nc carry the metadata block
    of every other command (tests/ux/test_ux_vocabulary.py checks those)."""
    from herringbone.results.metadata import METADATA_KEYS
    from herringbone.study.store import StudyStore

    ds = open_study(store)
    ok = int(ds["case"].values[ds["status"].values == "ok"][0])
    case = StudyStore(store).load_case(ok)
    assert set(METADATA_KEYS) <= set(case.attrs)
    assert case.attrs["gear_set"] == "tiny base" and case.attrs["kind"] == "single-helical"
    assert set(METADATA_KEYS) <= set(ds.attrs) and "design study tiny" in ds.attrs["analysis"]
    assert main(["study-report", str(store), "--out", str(tmp_path / "r")]) == 0
    with xr.open_dataset(tmp_path / "r" / "metrics.nc", engine="h5netcdf") as metrics:
        assert set(METADATA_KEYS) <= set(metrics.attrs)
