"""Analyses on the Model run unchanged with the elastic ring (docs/model.md invariants 7, 8)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from herringbone.analysis.campbell import campbell
from herringbone.analysis.ntv import ntv_response
from herringbone.analysis.response import forced_response

sys.path.insert(0, str(Path(__file__).parent))
from ring_helpers import with_rim_modulus  # noqa: E402

SWEEP = np.linspace(600.0, 4200.0, 7)


def test_modal_summation_equals_direct_solve(elastic_model, elastic_modes):
    modal = forced_response(elastic_model, SWEEP, modal=elastic_modes, peaks=False)
    direct = forced_response(elastic_model, SWEEP, method="direct", peaks=False)
    a, b = modal.dataset["force_max"].values, direct.dataset["force_max"].values
    assert np.abs(a - b).max() < 1e-7 * np.abs(b).max()
    # The ring's supports report dynamic forces like any other support.
    ds = direct.dataset
    ring = [str(e) for e in ds["element"].values if str(e).startswith("support ring s")]
    assert len(ring) == elastic_model.gear_set.ring.elastic.supports.count
    assert (ds["element_force"].sel(element=ring, component="F_1").values > 0).all()


def test_ntv_model_i_equals_lti(elastic_model):
    ntv = ntv_response(elastic_model, SWEEP[:3], mesh_model="I", gyroscopic=False)
    lti = forced_response(elastic_model, SWEEP[:3], method="direct", peaks=False)
    a, b = ntv.dataset["force_max"].values, lti.dataset["force_max"].values
    # The harmonic-balance solve converges to ~1e-6 (its own tests allow 0.1 %).
    assert np.abs(a - b).max() < 1e-4 * np.abs(b).max()


def test_campbell_at_rest_is_the_modal_spectrum(elastic_model, elastic_modes):
    result = campbell(elastic_model, np.array([0.0, 3000.0]), max_frequency_hz=2500.0,
                      modal=elastic_modes)
    f0 = np.sort(result.frequency_hz[0])
    ref = elastic_modes.frequency_hz[elastic_modes.elastic]
    ref = ref[ref <= 2500.0]
    assert np.allclose(f0[: ref.size], ref, rtol=1e-8)


def test_load_sharing_with_elastic_ring():
    """Planet load sharing (manufacturing errors) on the elastic ring: a stiff rim gives the
    rigid ring's K_gamma (to the rigid model's connecting-beam compliance, < 0.1 %); the
    flexible rim shares the load better (Kahraman 1994; Parker and Wu 2010)."""
    from herringbone.analysis.load_sharing import load_sharing
    from herringbone.analysis.ring import elastic_variant
    from herringbone.config import load_gear_set

    errors = load_gear_set("example:sondkar2012_errors")
    torque = [100.0]
    rigid = load_sharing(errors, torque).dataset["k_gamma"].values
    flexible = load_sharing(elastic_variant(errors), torque).dataset["k_gamma"].values
    stiff = load_sharing(with_rim_modulus(errors, 206e9 * 1e4), torque)
    assert np.allclose(stiff.dataset["k_gamma"].values, rigid, rtol=1e-3)
    assert np.all(flexible < rigid - 1e-3)
