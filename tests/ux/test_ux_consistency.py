"""Findings of the consistency review: one flag syntax, clear limits, no round-off lines."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from herringbone.cli import main
from herringbone.errors import ConfigError

SET = "example:sondkar2012"


def _one_line_error(capsys, code: int, flag: str) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2, err
    assert err[-1].startswith("error:") and flag in err[-1], err
    assert not any("Traceback" in line for line in err)
    return err[-1]


def test_ntv_branch_takes_the_common_sweep_syntax(tmp_path):
    out = tmp_path / "b.json"
    assert main(["ntv-branch", SET, "--mesh-freq", "3000:3050:3", "--mesh-model", "I",
                 "--no-stability", "--format", "json", "--out", str(out)]) == 0
    f = json.loads(out.read_text())["mesh_frequency_hz"]
    assert 2 <= len(f) <= 3 and f[0] == pytest.approx(3000.0)  # COUNT: the most points


@pytest.mark.parametrize(("args", "flag"), [
    (["--mesh-freq", "3000:3050:4", "--max-points", "5"], "--max-points"),
    (["--mesh-freq", "3000:3050:x"], "--mesh-freq"),
    (["--mesh-freq", "3000:3050:2"], "--mesh-freq"),
    (["--mesh-freq", "3000:3050:3:4"], "--mesh-freq"),
])
def test_ntv_branch_bad_sweeps_are_one_line(capsys, args, flag):
    _one_line_error(capsys, main(["ntv-branch", SET, *args]), flag)


def test_ring_limits_repeat_like_every_list_flag(capsys):
    from herringbone.cli.ring import _limits

    assert _limits(["5000", "10000"]) == [5000.0, 10000.0]
    assert _limits(["5000,10000"]) == [5000.0, 10000.0]  # the former comma form still reads
    for bad in (["x"], [], ["-5"], ["inf"]):
        with pytest.raises(ConfigError, match="--limits"):
            _limits(bad)
    assert main(["ring", "--help"]) == 0
    assert "repeat the flag" in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize("bounds", ["0.03:0.01:3", "0.02:0.02:3"])
def test_sensitivity_gyroscopic_refuses_reversed_bounds(capsys, bounds):
    code = main(["sensitivity", SET, "--gyroscopic", f"sun.polar_inertia={bounds}"])
    _one_line_error(capsys, code, "--gyroscopic")


def test_sensor_table_leaves_out_round_off_lines():
    from herringbone.results.fixed_sensor import ROUND_OFF, FixedSensorResult

    amplitude = np.array([18.2, 1.06, 3.7e-10, 4e-11, 1e-13, 2.0e-8])
    ds = xr.Dataset({"spectrum_n": ("frequency", amplitude)},
                    coords={"frequency": np.arange(1.0, 7.0) * 100.0},
                    attrs={"gear_set": "g", "sensor_angle_deg": 0.0, "window_deg": 360.0,
                           "input_speed_rpm": 1000.0, "mesh_frequency_hz": 569.0,
                           "carrier_frequency_hz": 4.55, "planet_pass_frequency_hz": 18.2})
    result = FixedSensorResult(ds)
    listed = [line["amplitude_n"] for line in result.strongest(12)]
    assert listed == [18.2, 1.06, 2.0e-8]  # 2e-8 > 1e-9 x 18.2 stays; the rest is round-off
    assert all(a > ROUND_OFF * amplitude.max() for a in listed)
    assert f"below {ROUND_OFF:g} of the strongest" in result.table()


def test_modes_table_says_which_limit_it_applied(capsys):
    assert main(["modes", SET, "--max-frequency", "2000"]) == 0
    given = capsys.readouterr().out
    assert "the --max-frequency limit" in given and "beyond the excitation" not in given
    assert main(["modes", SET]) == 0
    assert "beyond the excitation" in capsys.readouterr().out


def test_single_sided_mesh_titles_have_no_side():
    from herringbone.analysis.response import forced_response
    from herringbone.model.assembly import build_model
    from herringbone.plot.response import mesh_name, plot_sweep
    from tests.conftest import variant

    assert mesh_name("sp1L", ["sp1", "rp1"]) == "sp1 (sun-planet 1)"
    assert mesh_name("sp1L", ["sp1L", "sp1R"]) == "sp1L (left sun-planet 1)"
    model = build_model(variant({"kind": "single-helical"}))
    result = forced_response(model, [500.0, 1500.0], peaks=False, element_forces=False)
    fig = plot_sweep({"single": result}, "force_max", ["sp1L"])
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles and all("left" not in t and "sp1L" not in t for t in titles)


@pytest.mark.parametrize("limit", ["1e30", "2e7"])
def test_ring_limits_above_the_plausible_range_are_one_line(capsys, limit):
    """An absurd mode limit was a pydantic traceback from ring.elastic.mode_limit."""
    code = main(["ring", "example:sondkar2012_thin_ring", "--limits", "5000", "--limits", limit])
    _one_line_error(capsys, code, "--limits")


def test_ring_max_frequency_beyond_the_reduced_models_is_one_line(capsys):
    """More full-model modes below --max-frequency than a reduced model has: was a numpy
    broadcast traceback."""
    code = main(["ring", "example:sondkar2012_thin_ring", "--limits", "5000",
                 "--max-frequency", "1e30"])
    _one_line_error(capsys, code, "--max-frequency")


@pytest.mark.parametrize("span", ["2e6:8000", "8000:2e6", "8000:2e6:5"])
def test_ntv_branch_bounds_hold_without_count(capsys, span):
    """The upper bound was checked only with a COUNT: 2e6:8000 ran a branch from 2 MHz."""
    err = _one_line_error(capsys, main(["ntv-branch", SET, "--mesh-freq", span]), "--mesh-freq")
    assert repr(span) in err  # the flag as typed


def test_ntv_branch_count_messages_quote_the_flag_as_typed(capsys):
    err = _one_line_error(capsys, main(["ntv-branch", SET, "--mesh-freq", "8000:9000:1e9"]),
                          "--mesh-freq")
    assert "'8000:9000:1e9'" in err  # was '8000.0:9000.0:1e9'
