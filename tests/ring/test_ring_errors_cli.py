"""Bad elastic-ring input: one line naming the field, exit 2; the ring command's outputs."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.analysis.ring import elastic_variant
from herringbone.cli import main
from herringbone.errors import ConfigError
from herringbone.model.assembly import build_model
from herringbone.results.ring import RingConvergence

sys.path.insert(0, str(Path(__file__).parent))
from ring_helpers import derive  # noqa: E402

SMALL = """extends = "example:sondkar2012"
[ring]
model = "elastic"
[ring.elastic]
elements = 24
{extra}
"""


def _config(tmp_path, extra="", name="ring.toml"):
    path = tmp_path / name
    path.write_text(SMALL.format(extra=extra))
    return str(path)


@settings(max_examples=15, deadline=None)
@given(st.integers(min_value=8, max_value=240).filter(lambda n: n % 4))
def test_elements_missing_a_planet_node(example, n):
    with pytest.raises(ConfigError, match=r"^ring\.elastic\.elements: .*planet"):
        build_model(elastic_variant(example, elements=n))


def test_support_angle_off_the_grid(example):
    with pytest.raises(ConfigError, match=r"^ring\.elastic\.supports\.angles: .*support 2"):
        build_model(elastic_variant(example, supports={"angles": [0.0, 0.1]}))


def test_derived_tilting_support_negative(example):
    weak = derive(example, **{"ring.support.tilting": 1e5})
    with pytest.raises(ConfigError, match=r"^ring\.elastic\.supports\.tilting: .*negative"):
        build_model(elastic_variant(weak))


def test_no_gap_between_rims(example):
    with pytest.raises(ConfigError, match=r"^ring\.elastic\.rim_width: .*gap"):
        build_model(elastic_variant(example, rim_width=0.04))


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ('mode_limit = "-3 kHz"', "ring.elastic.mode_limit"),
        ('reduction = "guyan"', "ring.elastic.reduction"),
        ("elements = 4", "ring.elastic.elements"),
        ('rim_thickness = "0 mm"', "ring.elastic.rim_thickness"),
        ('rim_thickness = "1 nm"', "ring.elastic.rim_thickness"),  # named, not a free-body note
    ],
)
def test_cli_bad_fields_one_line_exit_2(tmp_path, capsys, extra, field):
    text = SMALL.replace("elements = 24\n", "") if extra.startswith("elements") else SMALL
    path = tmp_path / "bad.toml"
    path.write_text(text.format(extra=extra))
    assert main(["modes", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0]


def test_cli_bad_limits(tmp_path, capsys):
    assert main(["ring", _config(tmp_path), "--limits", "5000,x"]) == 2
    assert "--limits" in capsys.readouterr().err


def test_ring_command_json_csv(tmp_path, capsys):
    cfg = _config(tmp_path)
    assert main(["ring", cfg, "--limits", "20000,5000", "--max-frequency", "2500",
                 "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    limits = data["limits"]
    assert [r["limit_hz"] for r in limits] == [5000.0, 20000.0]
    assert limits[0]["n_modes"] < limits[1]["n_modes"]
    assert limits[1]["max_error"] < limits[0]["max_error"]
    assert limits[1]["max_error"] < 1e-3
    assert data["rim"]["elements"] == 24
    out = tmp_path / "conv.csv"
    assert main(["ring", cfg, "--limits", "20000", "--max-frequency", "2500", "--format", "csv",
                 "--out", str(out)]) == 0
    assert out.read_text().splitlines()[0] == "limit_hz,n_modes,dof,next_mode_hz,max_error"
    nc = tmp_path / "conv.nc"
    assert main(["ring", cfg, "--limits", "20000", "--max-frequency", "2500", "--format",
                 "netcdf", "--out", str(nc)]) == 0
    loaded = RingConvergence.load(nc).dataset
    assert loaded.attrs["rim_elements"] == 24 and loaded.sizes["limit"] == 1
    assert main(["ring", cfg, "--format", "netcdf"]) == 2  # needs --out


def test_convergence_reports_progress_and_rejects_bad_ranges(tmp_path):
    from herringbone.analysis.ring import ring_convergence
    from herringbone.config import load_gear_set

    gear_set = load_gear_set(_config(tmp_path))
    calls = []
    result = ring_convergence(gear_set, [20e3], 2500.0,
                              progress=lambda d, t: calls.append((d, t)))
    assert calls == [(1, 2), (2, 2)]
    assert len(result.plot().axes) == 1
    with pytest.raises(ConfigError, match="^--limits"):
        ring_convergence(gear_set, [-1.0])
    with pytest.raises(ConfigError, match="^--max-frequency"):
        ring_convergence(gear_set, [20e3], max_frequency_hz=1.0)
