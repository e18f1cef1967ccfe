"""Planet-bearing and support forces as one labelled ``element_force`` variable.

Static loads are checked against statics written here from the tooth counts (Willis torque
ratios of a star set, moment balance of the carrier), the exact peak against dense sampling
of the waveform, and the CLI views against the dataset.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from herringbone.analysis.element_loads import periodic_element_forces
from herringbone.analysis.response import forced_response
from herringbone.cli import main
from herringbone.results.element_force import (
    ROUND_OFF,
    element_force_rows,
    legacy_element_forces,
)

SWEEP = np.linspace(500.0, 9000.0, 12)


@pytest.fixture(scope="module")
def response(sondkar_model, sondkar_modes):
    return forced_response(sondkar_model, SWEEP, modal=sondkar_modes, peaks=False)


def test_one_labelled_variable_replaces_the_per_spring_ones(response, sondkar_model):
    ds = response.dataset
    assert ds["element_force"].dims == ("mesh_frequency", "element", "component")
    assert not [v for v in ds.data_vars if str(v).endswith("_force_max") and v != "force_max"]
    names = [str(e) for e in ds["element"].values]
    assert names[:3] == ["support sun", "support ring", "support carrier"]
    assert {f"bearing p{i} {s}" for i in range(1, 5) for s in "LR"} <= set(names)
    assert list(ds["component"].values) == ["F_1", "F_2", "F_z", "M_1", "M_2", "M_z"]
    assert ds["component_name"].sel(element="bearing p2 R").values.tolist()[:2] == ["F_r", "F_t"]
    assert ds["component_name"].sel(element="support sun").values.tolist()[:2] == ["F_x", "F_y"]
    # A planet bearing has no torsional spring: absent, not zero.
    assert np.isnan(ds["element_force"].sel(element="bearing p1 L", component="M_z")).all()
    # The former per-spring names still map onto it, one per spring of the model.
    legacy = legacy_element_forces(ds)
    assert set(legacy) == {f"{e.label}_force_max" for e in sondkar_model.element_springs()}


def test_static_loads_balance_the_torques(response, sondkar_model):
    """Star set, sun input T: the ring reacts T Z_r / Z_s, the carrier T (1 + Z_r / Z_s)
    (power balance with w_r = -w_s Z_s / Z_r); the bearings' tangential forces times the
    centre distance add up to that carrier torque; no net support force."""
    gs, ds = sondkar_model.gear_set, response.dataset
    torque = gs.operating.input_torque
    static = ds["element_force_static"]
    m_carrier = abs(float(static.sel(element="support carrier", component="M_z")))
    expected = torque * (1 + gs.ring.teeth / gs.sun.teeth)
    assert m_carrier == pytest.approx(expected, rel=1e-9)
    bearings = [e for e in ds["element"].values if str(e).startswith("bearing")]
    f_t = static.sel(element=bearings, component="F_2").values
    a = sondkar_model.geometry.centre_distance
    assert abs(f_t.sum()) * a == pytest.approx(expected, rel=1e-6)
    assert np.ptp(f_t) < 1e-9 * abs(f_t).max()  # equal load sharing, equally spaced planets
    supports = static.sel(element=["support sun", "support ring", "support carrier"],
                          component=["F_1", "F_2"]).values
    assert np.abs(supports).max() < 1e-9 * abs(f_t).max()


def test_peak_lies_between_its_bounds(response):
    ds = response.dataset
    dyn, peak = ds["element_force"].values, ds["element_force_peak"].values
    static = np.abs(ds["element_force_static"].values)[None]
    ok = np.isfinite(dyn)
    tol = 1e-9 * np.nanmax(peak)
    assert (peak[ok] <= (static + dyn)[ok] + tol).all()
    assert (peak[ok] >= np.maximum(static, dyn)[ok] - 0.03 * peak[ok] - tol).all()


def test_exact_peak_equals_dense_sampling():
    """max_t |s + Re sum_l G_l e^{i l t}|, against 20 000 samples of the waveform."""
    rng = np.random.default_rng(7)
    harmonics = np.array([1, 2, 3])
    g = rng.normal(size=(4, 3, 5)) + 1j * rng.normal(size=(4, 3, 5))
    s = rng.normal(size=5) * 2
    dynamic, peak = periodic_element_forces(g, harmonics, s)
    t = np.linspace(0, 2 * np.pi, 20_000, endpoint=False)
    wave = np.einsum("fhr,ht->frt", g, np.exp(1j * np.outer(harmonics, t))).real
    np.testing.assert_allclose(dynamic, np.abs(wave).max(axis=-1), rtol=1e-6)
    np.testing.assert_allclose(peak, np.abs(wave + s[None, :, None]).max(axis=-1), rtol=1e-6)


def test_rows_leave_out_round_off(response):
    rows = element_force_rows(response.dataset)
    pairs = {(r["element"], r["component"]) for r in rows}
    assert ("bearing p1 L", "F_t") in pairs and ("support carrier", "M_z") in pairs
    # Stagger 0: the axial support forces cancel by symmetry (~1e-9 N beside ~1e4 N).
    assert ("support sun", "F_z") not in pairs
    # The carrier's torsional support has a static reaction and no dynamic load (star set):
    # its dynamic amplitude is round-off, printed 0 with no frequency where it "peaks".
    carrier = next(r for r in rows if (r["element"], r["component"]) == ("support carrier", "M_z"))
    assert carrier["dynamic_max"] == 0 and carrier["at_mesh_frequency_hz"] is None
    assert carrier["peak_max"] == pytest.approx(abs(carrier["static"]), rel=1e-9)
    largest = max(abs(r["static"]) for r in rows)
    assert all(r["static"] == 0 or abs(r["static"]) > ROUND_OFF * largest for r in rows)


def test_netcdf_round_trip_keeps_labels(response, tmp_path):
    path = tmp_path / "r.nc"
    response.save(path)
    back = xr.open_dataset(path)
    try:
        assert back["element_force"].dims == response.dataset["element_force"].dims
        assert list(back["element"].values) == list(response.dataset["element"].values)
        assert back["component_name"].values.tolist() == (
            response.dataset["component_name"].values.tolist())
    finally:
        back.close()


def test_cli_element_forces_table_csv_json(tmp_path, capsys):
    args = ["response", "example:sondkar2012", "--mesh-freq", "1000:3000:3",
            "--element-forces"]
    assert main(args) == 0
    table = capsys.readouterr().out
    assert "bearing p1 L" in table and "F_t" in table and "static" in table
    assert main([*args, "--format", "csv"]) == 0
    csv = capsys.readouterr().out.splitlines()
    assert csv[0] == "mesh_frequency_hz,element,component,units,static,dynamic,peak"
    assert len(csv) > 1 and not any(",-0," in line for line in csv)
    out = tmp_path / "e.json"
    assert main([*args, "--format", "json", "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert set(doc) == {"metadata", "mesh_frequency_hz", "rows"}
    assert set(doc["rows"][0]) == {"element", "component", "units", "static", "dynamic_max",
                                   "at_mesh_frequency_hz", "peak_max",
                                   "peak_at_mesh_frequency_hz"}
    assert doc["metadata"]["gear_set"] == "sondkar2012"


def test_single_sided_bearings_have_no_side():
    from herringbone.model.assembly import build_model
    from herringbone.model.element_layout import element_layout
    from tests.conftest import variant

    model = build_model(variant({"kind": "single-helical"}))
    names = element_layout(model, model.element_springs()).names
    assert "bearing p1" in names and not any(n.endswith((" L", " R")) for n in names)


@pytest.mark.slow
def test_averaged_ring_supports_of_a_turning_carrier_add_up_to_the_ring_torque():
    """Elastic ring held by supports averaged over the rim's turns (turning carrier): the
    parallel support rows on each rim node are summed per slot, and the static tangential
    support forces times the support radius carry the ring torque T Z_r / Z_s."""
    from herringbone.analysis.element_loads import static_element_forces
    from herringbone.api import build_model, load_gear_set
    from herringbone.model.element_layout import element_rows

    model = build_model(load_gear_set("example:sondkar2012_thin_ring_planetary"))
    springs = model.element_springs()
    layout, rows = element_rows(model, springs)
    assert rows.shape[0] < model.element_operator(springs).shape[0]  # parallel rows summed
    assert len(set(zip(layout.element, layout.component, strict=True))) == layout.element.size
    static = static_element_forces(model, rows)
    ring = {i for i, n in enumerate(layout.names) if n.startswith("support ring s")}
    tangential = [static[k] for k in range(layout.element.size)
                  if layout.element[k] in ring and layout.component[k] == 1]
    node = int(np.flatnonzero(model.ring.supports[0][2][0])[0]) // 6
    radius = float(np.linalg.norm(model.ring.nodes[node].position[:2]))
    gs = model.gear_set
    expected = gs.operating.input_torque * gs.ring.teeth / gs.sun.teeth
    assert len(tangential) > 8 and abs(sum(tangential)) * radius == pytest.approx(expected,
                                                                                 rel=1e-9)
