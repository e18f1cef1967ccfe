"""The elastic-ring demo section writes what it promises."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest
import xarray as xr

sys.path.insert(0, str(Path(__file__).parent))
from sections import section_html  # noqa: E402

pytestmark = pytest.mark.slow


def test_demo_section(demo_dir):
    html = section_html(demo_dir, "Elastic ring gear")
    assert html.count("<img") == 4 and "Craig-Bampton against full FE" in html
    rows = list(csv.DictReader((demo_dir / "ring_convergence.csv").open()))
    errors = [float(r["max_error"]) for r in rows]
    assert errors == sorted(errors, reverse=True) and errors[-1] < 1e-3
    shapes = xr.load_dataset(demo_dir / "ring_rim_shapes.nc")
    assert shapes.sizes["plane"] == 3 and shapes.sizes["mode"] == 6
    assert "U_rim" in html
    # The planetary variant: Campbell diagram with the turning carrier.
    campbell = xr.load_dataset(demo_dir / "ring_planetary_campbell.nc")
    assert campbell.sizes["speed"] == 41 and "support-pass ripple" in html
    assert float(abs(campbell["change_percent"]).max()) > 0.1
