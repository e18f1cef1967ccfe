"""Every command-line mistake is one line naming the flag, exit 2 (issue 11 item 1, 5, 8)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from _helpers import assert_one_line_error, run_cli

SET = "example:sondkar2012"

USAGE = [
    (["modes", "--bogus"], "--bogus"),
    (["modes"], "config"),
    (["modes", SET, "--format", "xml"], "--format"),
    (["response", SET, "--stagger", "abc"], "--stagger"),
    (["modes", SET, "--mode", "abc"], "--mode"),
    (["campbell", SET, "--speed-rpm", "fast"], "--speed-rpm"),
    (["ntv", SET, "--mesh-model", "V"], "--mesh-model"),
    (["study-report"], "store"),
    (["response", SET, "--stagger", "90"], "--stagger"),  # plain numbers are radians
    (["response", SET, "--stagger", "50 %"], "--stagger"),  # a ratio is not an angle
    (["excitation", SET, "--torque", "2 kg"], "--torque"),
    (["excitation", SET, "--torque", "9**9**9 N*m"], "--torque"),
    (["phasing", SET, "--max-harmonic", "100000000"], "--max-harmonic"),
    (["example", "nope"], "NAME"),
]


@pytest.mark.parametrize(("args", "field"), USAGE, ids=[" ".join(a) for a, _ in USAGE])
def test_usage_errors_are_one_line(capsys, args, field):
    rc, _, err, elapsed = run_cli(capsys, *args)
    assert_one_line_error(rc, err, field, elapsed)


@pytest.mark.slow
def test_entry_point_subprocess_one_line():
    """The installed entry point (not only main()) keeps the boundary: python -m herringbone."""
    proc = subprocess.run([sys.executable, "-m", "herringbone", "response", SET, "--bogus"],
                          capture_output=True, text=True, timeout=120)
    assert_one_line_error(proc.returncode, proc.stderr, "--bogus")


def test_flags_take_unit_strings_and_agree_with_the_api(capsys):
    """--stagger '90 deg' == --stagger 1.5707963 (rad) == the API with stagger='90 deg'."""
    from herringbone.analysis.selection_rules import selection_rules
    from herringbone.api import load_gear_set

    docs = []
    for value in ("90 deg", "1.5707963267948966", "0.25 turn"):
        rc, out, err, _ = run_cli(capsys, "phasing", SET, "--stagger", value, "--format", "json")
        assert rc == 0, err
        docs.append(json.loads(out))
    assert docs[0] == docs[1] == docs[2]
    api = selection_rules(load_gear_set(SET), stagger="90 deg").to_dict()
    assert api["stagger_deg"] == pytest.approx(docs[0]["stagger_deg"]) == pytest.approx(90.0)


def test_torque_flag_units(capsys):
    rc, out_kn, err, _ = run_cli(capsys, "excitation", SET, "--torque", "2 kN*m",
                                 "--format", "json")
    assert rc == 0, err
    rc, out_plain, err, _ = run_cli(capsys, "excitation", SET, "--torque", "2000",
                                    "--format", "json")
    assert rc == 0, err
    assert json.loads(out_kn) == json.loads(out_plain)
    assert json.loads(out_kn)["torque_nm"] == 2000.0


def test_example_prints_studies_too(capsys):
    rc, out, err, _ = run_cli(capsys, "examples")
    assert rc == 0
    names = [line.split()[0] for line in out.splitlines() if line.strip()
             and not line.startswith("example studies")]
    assert "stagger_phasing" in names
    for name in names:
        rc, text, err, _ = run_cli(capsys, "example", name)
        assert rc == 0, (name, err)
        assert text.strip() and "name" in text


@pytest.mark.parametrize("fmt", ["table", "json", "csv", "netcdf"])
@pytest.mark.parametrize("command", ["excitation", "phasing"])
def test_every_format_the_readme_promises(capsys, tmp_path, command, fmt):
    out = tmp_path / f"{command}.{fmt}"
    rc, _, err, _ = run_cli(capsys, command, SET, "--format", fmt, "--out", out)
    assert rc == 0, err
    assert out.stat().st_size > 100
    if fmt == "json":
        json.loads(out.read_text())
    if fmt == "netcdf":
        from herringbone.results.io import load_dataset

        assert load_dataset(out).sizes


def test_an_interrupted_command_says_so(capsys):
    """Ctrl-C inside a command: exit 130 and one line "interrupted" (typer returns the
    interrupt as an exit code 130, which used to exit silently)."""
    import typer

    from herringbone.cli.boundary import run

    app = typer.Typer()

    @app.command()
    def work(n: int = 1):
        raise KeyboardInterrupt

    @app.command()
    def other():  # two commands: typer dispatches by name, as herringbone's app does
        pass

    assert run(app, ["work"]) == 130
    assert capsys.readouterr().err.strip().splitlines() == ["interrupted"]
