"""``herringbone ntv`` end to end: json schema, csv, netCDF, figures, user errors."""

from __future__ import annotations

import json

import numpy as np

from herringbone.cli import main
from herringbone.results.ntv import NtvResult

ARGS = ["ntv", "example:sondkar2012", "--mesh-freq", "2000:8000:4"]


def test_ntv_json_schema(capsys):
    assert main(ARGS + ["--format", "json", "--mesh-model", "III", "--torque", "1000",
                        "--time-history", "5523"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"mesh_frequency_hz", "meshes", "force_max_n", "force_rms_n", "dynamic_factor",
            "peaks", "separation", "method"} <= set(data)
    assert data["method"] == "hb" and data["mesh_model"] == "III" and data["torque_nm"] == 1000
    n_f, n_m = len(data["mesh_frequency_hz"]), len(data["meshes"])
    assert (n_f, n_m) == (4, 16)
    for key in ("force_max_n", "force_rms_n", "dynamic_factor", "separation"):
        assert np.shape(data[key]) == (n_f, n_m)
    assert all(isinstance(s, bool) for row in data["separation"] for s in row)
    history = data["time_history"]
    assert history["mesh_frequency_hz"] == 5523
    assert np.shape(history["force_n"]) == (16, len(history["cycle"]))


def test_ntv_csv_netcdf_table_and_plots(tmp_path, capsys):
    csv = tmp_path / "ntv.csv"
    assert main(ARGS + ["--format", "csv", "--out", str(csv)]) == 0
    lines = csv.read_text().splitlines()
    assert ",separation,regime," in lines[0] and len(lines) == 1 + 4 * 16
    nc = tmp_path / "ntv.nc"
    plot = tmp_path / "ntv.png"
    assert main(ARGS + ["--format", "netcdf", "--out", str(nc), "--plot", str(plot),
                        "--time-history", "4000"]) == 0
    assert plot.stat().st_size > 0 and (tmp_path / "ntv_time.png").stat().st_size > 0
    back = NtvResult.load(nc)
    assert back.dataset["separation"].dtype == bool
    assert back.dataset.attrs["method"] == "hb"
    assert main(ARGS) == 0
    assert "NTV mesh model II" in capsys.readouterr().out


def test_ntv_user_errors(capsys):
    assert main(ARGS + ["--mesh-model", "V"]) == 2
    assert "--mesh-model" in capsys.readouterr().err
    assert main(ARGS + ["--method", "rk"]) == 2
    assert main(ARGS + ["--torque", "1234"]) == 2
    assert "load_cases" in capsys.readouterr().err
    assert main(["ntv", "example:sondkar2012", "--mesh-freq", "0:100:3"]) == 2
    assert main(ARGS + ["--format", "netcdf"]) == 2
