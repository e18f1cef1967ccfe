"""The load-sharing demo section writes what it promises and shows the published trends."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np
import pytest

from herringbone.results.error_response import ErrorResponseResult
from herringbone.results.load_sharing import LoadSharingResult

sys.path.insert(0, str(Path(__file__).parent))
from sections import section_html  # noqa: E402

pytestmark = pytest.mark.slow


def test_demo_section(demo_dir):
    html = section_html(demo_dir, "Planet load sharing with pin-hole errors")
    assert html.count("<img") == 3 and "Bodas and Kahraman" in html
    # the separated point: integrated in time to its periodic state, and converged
    separated = html[html.index("Where the teeth separate"):]
    assert "time integration, periodicity" in separated[:400]
    assert "converged" in separated[:600] and "NOT converged" not in separated[:600]
    rows = list(csv.DictReader((demo_dir / "load_sharing_summary.csv").open()))
    assert len(rows) == 3 * 2 * 4
    first = [k for k in rows[0] if k.startswith("K_gamma")][0]
    k = {(r["N"], r["sun"], r["pin error (um)"]): float(r[first]) for r in rows}
    # Trends: no error shares equally; the load factor rises with the error; three planets on
    # a floating sun stay near equal sharing while four and five do not.
    assert all(k[(n, s, "0")] == pytest.approx(1.0, abs=1e-9) for n in "345"
               for s in ("fixed", "floating"))
    for n in "345":
        assert k[(n, "fixed", "10")] <= k[(n, "fixed", "25")] <= k[(n, "fixed", "50")]
    assert k[("3", "floating", "50")] < 1.05 < k[("4", "floating", "50")]
    assert k[("5", "floating", "50")] > 1.05
    loaded = LoadSharingResult.load(demo_dir / "load_sharing_N4_floating.nc")
    assert np.all(np.diff(loaded.k_gamma[5:]) < 0)  # falls with torque once in contact
    dyn = ErrorResponseResult.load(demo_dir / "error_response.nc").dataset
    assert dyn.sizes["mesh_frequency"] == 2 and dyn.attrs["mesh_model"] == "ltv"
    values = np.loadtxt(demo_dir / "tolerance_k_gamma.csv", skiprows=1)
    assert values.size == 400 and values.min() >= 1.0
