"""The forced-response demo section writes what it promises."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest

from herringbone.demo_sections import response as demo
from herringbone.results.response import ResponseResult

sys.path.insert(0, str(Path(__file__).parent))
from sections import section_html  # noqa: E402

pytestmark = pytest.mark.slow


def test_demo_section(demo_dir):
    html = section_html(demo_dir, "Forced response to the phased transmission errors")
    # Three interactive sweeps (left and right forces, dynamic factors) and the static figure.
    assert html.count('<div class="interactive">') == 3 and html.count("<img") == 1
    assert "Resonance peaks" in html
    rows = list(csv.DictReader((demo_dir / "response_peaks.csv").open()))
    assert {r["stagger (deg)"] for r in rows} == {"0", "90", "180"}
    loaded = ResponseResult.load(demo_dir / "response_stagger90.nc").dataset
    assert loaded.sizes["mesh_frequency"] == demo.POINTS and loaded.attrs["stagger_deg"] == 90.0
    assert "translational-tilting" in (demo_dir / "phasing.txt").read_text()


def test_demo_shows_static_beside_dynamic_bearing_loads(demo_dir):
    html = section_html(demo_dir, "Planet-bearing and support loads")
    assert "<td>bearing p1 L</td><td>F_t</td>" in html and "bearing p2" not in html
    rows = list(csv.DictReader((demo_dir / "element_forces_stagger90.csv").open()))
    assert {r["element"] for r in rows} >= {"bearing p4 R", "support carrier"}
    tangential = [float(r["static"]) for r in rows
                  if r["element"].startswith("bearing") and r["component"] == "F_t"]
    assert min(tangential) > 0 and max(tangential) - min(tangential) < 1e-6 * max(tangential)
