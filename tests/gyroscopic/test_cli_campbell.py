"""``herringbone campbell`` end to end: JSON schema, table, CSV, netCDF, plot, errors."""

from __future__ import annotations

import json

import numpy as np

from herringbone.cli import main
from herringbone.results.campbell import CampbellResult


def test_campbell_json_schema(capsys):
    args = ["campbell", "example:sondkar2012", "--speed-rpm", "0:20000:5", "--format", "json",
            "--max-frequency", "10000"]
    assert main(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"speed_rpm", "frequency_hz", "family", "crossings"} <= set(data)
    assert data["speed_rpm"] == [0.0, 5000.0, 10000.0, 15000.0, 20000.0]
    freq = np.array(data["frequency_hz"])
    assert freq.ndim == 2 and freq.shape[0] == 5  # [speed][tracked mode]
    assert freq.shape[1] == len(data["family"]) == len(data["direction"])
    assert set(data["family"]) <= {"rotational-axial", "translational-tilting", "planet", "mixed"}
    assert set(data["direction"]) <= {"forward", "backward", "none"}
    assert data["crossings"]
    for c in data["crossings"]:
        assert {"speed_rpm", "frequency_hz", "order"} <= set(c)
        assert c["order"] in (1, 2, 3)
        assert 0 <= c["speed_rpm"] <= 20000


def test_campbell_table_csv_netcdf_plot(tmp_path, capsys):
    assert main(["campbell", "example:sondkar2012", "--speed-rpm", "0:20000:3",
                 "--max-frequency", "5000"]) == 0
    assert "max percentage change" in capsys.readouterr().out
    csv = tmp_path / "c.csv"
    assert main(["campbell", "example:sondkar2012", "--speed-rpm", "0:20000:3", "--format",
                 "csv", "--out", str(csv), "--max-frequency", "5000"]) == 0
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("speed_rpm,branch,frequency_hz")
    nc, png = tmp_path / "c.nc", tmp_path / "c.png"
    assert main(["campbell", "example:sondkar2012", "--speed-rpm", "0:20000:3", "--format",
                 "netcdf", "--out", str(nc), "--plot", str(png), "--orders", "1,2"]) == 0
    assert png.stat().st_size > 10_000
    loaded = CampbellResult.load(nc)
    assert loaded.dataset.sizes["speed"] == 3
    assert list(loaded.dataset["order"].values) == [1, 2]


def test_campbell_user_errors(capsys):
    assert main(["campbell", "example:sondkar2012", "--speed-rpm", "0:10"]) == 2
    assert "--speed-rpm" in capsys.readouterr().err
    assert main(["campbell", "example:sondkar2012", "--format", "netcdf"]) == 2
    assert "--out" in capsys.readouterr().err
    assert main(["campbell", "example:sondkar2012", "--speed-rpm", "0:10:2", "--orders",
                 "x"]) == 2
    assert "--orders" in capsys.readouterr().err


def test_campbell_method_flag(capsys):
    """--method full (per-speed solve + tracking) gives the default continuation's branches."""
    base = ["campbell", "example:sondkar2012", "--speed-rpm", "0:20000:5", "--format", "json",
            "--max-frequency", "3000"]
    assert main(base) == 0
    cont = json.loads(capsys.readouterr().out)
    assert main([*base, "--method", "full"]) == 0
    full = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(np.sort(cont["frequency_hz"], axis=1),
                               np.sort(full["frequency_hz"], axis=1), rtol=1e-10)
    assert cont["direction"] == full["direction"] and cont["family"] == full["family"]
    assert main([*base, "--method", "fast"]) == 2
    err = capsys.readouterr().err
    assert "--method" in err and len(err.strip().splitlines()) == 1
