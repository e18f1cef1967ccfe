"""Modal summation equals the direct frequency-domain solve with the same damping."""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.modal import modal_analysis
from herringbone.analysis.response import damping_matrix, forced_response, modal_damping_ratio
from herringbone.model.assembly import build_model
from tests.conftest import variant

RTOL = 1e-8  # both are exact; differences are round-off of a 126-DOF dense solve


def _frequencies(modes):
    """Sweep points on and between resonances: every elastic mode / l for l = 1, 2, 3."""
    f = modes.frequency_hz[modes.elastic]
    on = np.concatenate([f[f < 9000] / order for order in (1, 2, 3)])
    return np.unique(np.round(np.concatenate([[0.0, 10.0, 777.7], on[::7], on[::7] * 1.01]), 6))


def _agree(a, b):
    """Per frequency: max |a - b| over (harmonic, mesh) within RTOL of max |b|."""
    err = np.abs(a - b).max(axis=tuple(range(1, a.ndim)))
    scale = np.abs(b).max(axis=tuple(range(1, b.ndim)))
    return err / scale


@pytest.mark.parametrize("stagger", [0.0, np.pi / 2])
def test_modal_equals_direct_proportional(sondkar_model, sondkar_modes, stagger):
    f = _frequencies(sondkar_modes)
    kw = dict(modal=sondkar_modes, stagger=stagger, peaks=False)
    modal = forced_response(sondkar_model, f, method="modal", **kw).dataset
    direct = forced_response(sondkar_model, f, method="direct", **kw).dataset
    assert _agree(modal["mesh_force"].values, direct["mesh_force"].values).max() < RTOL
    assert _agree(modal["mesh_deflection"].values, direct["mesh_deflection"].values).max() < RTOL
    # Element forces, against the largest element force (components that vanish by
    # symmetry are round-off of that size in both methods).
    a, b = modal["element_force"].values, direct["element_force"].values
    assert np.isfinite(b).any() and (np.isfinite(a) == np.isfinite(b)).all()
    scale = np.nanmax(b)
    assert np.nanmax(np.abs(a - b)) <= RTOL * scale


def test_modal_equals_direct_modal_damping():
    model = build_model(variant({"damping": {"model": "modal", "ratio": 0.03}}))
    modes = modal_analysis(model)
    c = damping_matrix(model, modes)
    q = modes.shapes[:, modes.elastic]
    omega = modes.dataset["omega"].values[modes.elastic]
    # The direct solve's C is diagonal in the modes with 2 zeta w, zeta = 0.03.
    np.testing.assert_allclose(np.diag(q.T @ c @ q), 2 * 0.03 * omega, rtol=1e-9)
    assert np.all(modal_damping_ratio(model, omega) == 0.03)
    f = _frequencies(modes)[::2]
    modal = forced_response(model, f, method="modal", modal=modes, peaks=False, stagger=np.pi / 2)
    direct = forced_response(model, f, method="direct", modal=modes, peaks=False,
                             stagger=np.pi / 2)
    err = _agree(modal.dataset["mesh_force"].values, direct.dataset["mesh_force"].values)
    assert err.max() < RTOL


def test_damping_changes_the_answer(sondkar_model, sondkar_modes):
    """Guard against a test that passes trivially: a resonance depends on the damping."""
    f = [sondkar_modes.frequency_hz[1]]  # first elastic mode, l = 1 resonance
    light = build_model(variant({"damping": {"stiffness_coefficient": "0.6e-6 s"}}))
    a = forced_response(sondkar_model, f, modal=sondkar_modes, peaks=False)
    b = forced_response(light, f, peaks=False)
    assert b.dataset["force_max"].values.max() > 1.2 * a.dataset["force_max"].values.max()
