"""Elastic-ring inputs found by review: rims without supports, roundness orders the rim cannot
resolve, convergence limits the reduction cannot meet, and how an elastic ring is held."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.analysis.ring import ring_convergence
from herringbone.cli import main
from herringbone.config import load_gear_set
from herringbone.errors import ConfigError
from herringbone.model.assembly import build_model
from herringbone.model.errors import error_harmonics
from herringbone.model.rim_roundness import installed_roundness, rim_deviation

NO_SUPPORTS = {name: 0.0 for name in ("radial", "tangential", "axial", "tilting", "torsional")}


def _merge(base: dict, changes: dict) -> dict:
    out = dict(base)
    for key, value in changes.items():
        out[key] = _merge(out.get(key) or {}, value) if isinstance(value, dict) else value
    return out


def _load(base: str, changes: dict):
    """``base`` (example:NAME) with nested ``changes`` (unit strings or SI), validated and
    arrangement-checked as a TOML file would be."""
    return load_gear_set(_merge(load_gear_set(base).model_dump(), changes))


def _gear_set(base="example:sondkar2012", elements=24, supports=None, **top):
    return _load(base, {"ring": {"model": "elastic", "elastic": {
        "elements": elements, "supports": supports or {}}}} | top)


def test_star_rim_without_supports_keeps_its_free_roundness():
    """Every support stiffness 0 (the star ring is the output, held by the meshes alone): the
    rim is installed as made, d~ = d, and the support ripple is 0 (was a traceback)."""
    ring = build_model(_gear_set(supports=NO_SUPPORTS)).ring
    assert ring.support_ripple() == 0.0
    d = rim_deviation(ring, 3, 1e-5, 0.2)
    z = installed_roundness(ring, 3, 1e-5, 0.2)
    for j, k in enumerate(ring.interface):
        assert np.allclose(z[6 * j : 6 * j + 6], d[6 * k : 6 * k + 6], rtol=0, atol=1e-12)


def test_turning_rim_without_supports_builds():
    """Sun held, carrier in, ring out with no rim supports: a turning carrier averages an
    empty support set (was a sparse-shape traceback); M, K, G stay finite and symmetric."""
    gs = _gear_set(base="example:sondkar2012_planetary", supports=NO_SUPPORTS,
                   operating={"fixed_member": "sun", "input_member": "carrier"},
                   sun={"support": {"torsional": "1e9 N*m/rad"}})
    model = build_model(gs)
    assert model.ring.support_ripple() == 0.0
    k, g = model.K_speed(500.0), model.G(500.0)
    assert np.all(np.isfinite(k)) and np.allclose(k, k.T, atol=1e-9 * np.abs(k).max())
    assert np.allclose(g, -g.T, atol=1e-9 * np.abs(g).max())


@pytest.mark.parametrize(("supports", "field"), [
    (NO_SUPPORTS, "ring.elastic.supports.tangential"),
    ({"torsional": 0.0}, "ring.support.torsional"),
])
def test_planetary_elastic_ring_must_be_held_by_its_supports(supports, field):
    """The held ring of a planetary set is held by its rim supports: none along the rim is a
    torsionally free fixed member (was accepted, leaving a rigid-body mode)."""
    base = {"ring": {"model": "elastic", "support": {"torsional": 0.0}
                     if field == "ring.support.torsional" else {},
                     "elastic": {"elements": 24, "supports": supports}}}
    with pytest.raises(ConfigError, match=rf"^{field}: .*torsionally free"):
        _load("example:sondkar2012_planetary", base)


def test_planetary_elastic_ring_held_by_given_tangential_supports():
    """ring.support is only the supports' default: given tangential supports hold the ring
    even with ring.support.torsional = 0 (was refused)."""
    gs = _load("example:sondkar2012_planetary", {"ring": {
        "model": "elastic", "support": {"torsional": 0.0},
        "elastic": {"elements": 24, "supports": {"tangential": "150 N/um"}}}})
    assert gs.ring.elastic.supports.tangential == pytest.approx(150e6)


@settings(max_examples=12, deadline=None)
@given(st.integers(min_value=7, max_value=1000))
def test_roundness_order_the_rim_cannot_resolve(order):
    """24 rim nodes cannot tell order k from 24 - k (order 23 gave order 1's answer, 30 order
    6's): below 4 elements per wave the order is refused, naming it."""
    model = build_model(_gear_set(
        errors={"ring_roundness": [{"order": 2, "amplitude": "1 um"},
                                   {"order": order, "amplitude": "1 um"}]}))
    with pytest.raises(ConfigError, match=r"^errors\.ring_roundness\.1\.order: .*>= "
                       rf"{4 * order}\)"):
        error_harmonics(model)


def test_roundness_order_at_four_elements_per_wave_is_taken():
    model = build_model(_gear_set(errors={"ring_roundness": [{"order": 6, "amplitude": "1 um"}]}))
    h = error_harmonics(model)
    assert h.order.size == 1 and np.all(np.isfinite(h.amplitude)) and np.any(h.amplitude)


def test_cli_roundness_order_too_fine(tmp_path, capsys):
    path = tmp_path / "fine.toml"
    path.write_text('extends = "example:sondkar2012_thin_ring"\n[errors]\n'
                    'ring_roundness = [{order = 13, amplitude = "5 um"}]\n')
    assert main(["load-sharing", str(path), "--torque", "100:200:2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "errors.ring_roundness.0.order" in err[0]


def test_convergence_limits_out_of_range_and_too_high_max_frequency(tmp_path, capsys):
    gs = _gear_set()
    with pytest.raises(ConfigError, match=r"^--limits: 1e\+30 Hz: .*plausible range"):
        ring_convergence(gs, [5e3, 1e30], 2500.0)
    with pytest.raises(ConfigError, match=r"^--max-frequency: the 5000 Hz reduction has"):
        ring_convergence(gs, [5e3], 1e8)
    path = tmp_path / "ring.toml"
    path.write_text('extends = "example:sondkar2012"\n[ring]\nmodel = "elastic"\n'
                    "[ring.elastic]\nelements = 24\n")
    assert main(["ring", str(path), "--limits", "1e30"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: --limits")
