"""``herringbone report CONFIG --out DIR``: the demo's report for a user's own config."""

from __future__ import annotations

import re

import pytest

from herringbone.cli import main

SMALL = ["--mesh-freq", "500:3000:12", "--speed-rpm", "0:5000:3"]


def _config(tmp_path):
    """A user's own file: the example with another name and stiffer planet bearings."""
    path = tmp_path / "mine.toml"
    path.write_text('extends = "example:sondkar2012"\nname = "mine"\n\n'
                    '[planet.bearing]\nradial = "200 N/um"\n')
    return path


def test_report_of_a_users_config_has_the_bearing_load_table(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["report", str(_config(tmp_path)), "--out", str(out), "--section", "response",
                 *SMALL]) == 0
    page = (out / "report.html").read_text()
    assert "herringbone report: mine" in page
    assert 'id="planet-bearing-and-support-loads"' in page
    assert re.search(r"<td>bearing p1 L</td><td>F_t</td><td>N</td><td>[0-9.e+]+</td>", page)
    assert (out / "element_forces.csv").read_text().startswith("mesh_frequency_hz,element")
    assert (out / "response.nc").exists() and not (out / "modes.nc").exists()
    assert "wrote" in capsys.readouterr().out


@pytest.mark.parametrize(("args", "flag"), [
    (["--section", "nonsense"], "--section"),
    (["--mesh-freq", "3000:500:4"], "--mesh-freq"),
])
def test_bad_flags_are_one_line(tmp_path, capsys, args, flag):
    code = main(["report", "example:sondkar2012", "--out", str(tmp_path / "r"), *args])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and err[-1].startswith("error:") and flag in err[-1]
    assert not (tmp_path / "r").exists()


@pytest.mark.slow
def test_every_section_applies_to_a_users_config(tmp_path):
    out = tmp_path / "rep"
    assert main(["report", str(_config(tmp_path)), "--out", str(out), *SMALL]) == 0
    page = (out / "report.html").read_text()
    for anchor in ("natural-modes", "mesh-excitation", "planet-bearing-and-support-loads",
                   "campbell-diagram"):
        assert f'id="{anchor}"' in page and f'href="#{anchor}"' in page
    assert "failed" not in re.sub(r"<table.*?</table>", "", page, flags=re.S).lower()


def test_out_below_a_file_is_one_line(tmp_path, capsys):
    """--out that cannot be made a folder (a file on the way) is refused in one line."""
    (tmp_path / "file").write_text("x")
    code = main(["report", "example:sondkar2012", "--out", str(tmp_path / "file" / "rep"),
                 "--section", "excitation"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and err[-1].startswith("error: --out:") and "cannot create" in err[-1]


def test_a_write_killed_midway_keeps_the_previous_page(tmp_path, monkeypatch):
    """The page is rewritten after every section: an interruption must not truncate it."""
    import os

    from herringbone.report.html import Report

    page = tmp_path / "report.html"
    page.write_text("previous page")

    def killed(*_):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", killed)
    report = Report("new")
    report.text("x" * 100_000)
    with pytest.raises(KeyboardInterrupt):
        report.write(page)
    assert page.read_text() == "previous page"
    assert [p.name for p in tmp_path.iterdir()] == ["report.html"]  # no temporary left


@pytest.mark.parametrize("sweep", ["500:700:3", "1000:10000:19"])
def test_peak_dynamic_factor_at_the_sweep_end_says_so(tmp_path, sweep):
    """The summary's peak K_D says when it sits on the first or last sweep point (the true
    peak may lie outside the sweep), and only then."""
    import numpy as np
    import xarray as xr

    out = tmp_path / "rep"
    assert main(["report", "example:sondkar2012", "--out", str(out), "--section", "response",
                 "--mesh-freq", sweep, "--speed-rpm", "0:5000:3"]) == 0
    with xr.open_dataset(out / "response.nc") as ds:
        kd = ds["dynamic_factor"].values
    row = np.unravel_index(int(np.nanargmax(kd)), kd.shape)[0]
    at_edge = row in (0, kd.shape[0] - 1)
    assert ("end of the sweep" in (out / "report.html").read_text()) == at_edge
