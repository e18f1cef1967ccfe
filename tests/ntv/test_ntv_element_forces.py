"""Planet-bearing and support dynamic forces of the NTV solvers (``element_force``).

Model I without gyroscopics is the LTI model, so its element forces must equal the LTI
forced response's (harmonic balance recovers ``q_l = H V^T N_l`` from the mesh-space
forces). The two NTV methods must agree with each other on the small spur model (BDF
samples ``diag(k) B q(t)`` from its full state), with and without tooth separation.
"""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.ntv import ntv_response
from herringbone.analysis.response import forced_response

SWEEP = np.linspace(200.0, 10_000.0, 20)
# Components that vanish by symmetry (e.g. axial and tilting support forces) are round-off
# in both models; they are compared against this fraction of the largest element force.
FLOOR = 1e-6


def _element_names(ds):
    return [str(e) for e in ds["element"].values]


def _stacked(ds, names):
    """(freq, element component) of the components that have a spring."""
    values = ds["element_force"].sel(element=names).values
    return values.reshape(values.shape[0], -1)[:, np.isfinite(values[0].ravel())]


def test_constant_stiffness_element_forces_equal_lti(sondkar_model, sondkar_modes):
    """Model I, no gyroscopics: every element force within 1e-3 of the LTI one."""
    lti = forced_response(sondkar_model, SWEEP, modal=sondkar_modes, peaks=False).dataset
    ntv = ntv_response(sondkar_model, SWEEP, mesh_model="I", gyroscopic=False).dataset
    names = _element_names(lti)
    assert names and names == _element_names(ntv)
    assert any("bearing" in n for n in names) and any("support" in n for n in names)
    assert ntv["element_force"].dims == lti["element_force"].dims
    largest = _stacked(lti, names).max(axis=1, keepdims=True)
    for name in names:
        a = _stacked(ntv, [name])
        b = _stacked(lti, [name])
        scale = np.maximum(b.max(axis=1, keepdims=True), FLOOR * largest)
        assert (np.abs(a - b) <= 1e-3 * scale).all(), name
    # Both static solutions are the deflated-stiffness one under the same torque.
    s_ntv, s_lti = (d["element_force_static"].values for d in (ntv, lti))
    present = np.isfinite(s_lti)
    assert (np.isfinite(s_ntv) == present).all()
    assert np.abs(s_ntv - s_lti)[present].max() <= 1e-9 * np.abs(s_lti[present]).max()


@pytest.mark.parametrize(("freqs", "torque"), [
    ([2400.0, 4000.0], 2000.0),
    pytest.param([3400.0, 3500.0], 300.0, marks=pytest.mark.slow),
])
def test_hb_element_forces_equal_bdf(spur_model, freqs, torque):
    """Model II, full contact (2000 N m) and forced separation (300 N m): hb == bdf to 1 %
    of the largest element force at each frequency."""
    fast = ntv_response(spur_model, freqs, mesh_model="II", torque=torque).dataset
    ref = ntv_response(spur_model, freqs, mesh_model="II", torque=torque, method="bdf").dataset
    assert ref["converged"].values.all() and not fast["fallback"].values.any()
    assert fast["separation"].values.any() == (torque == 300.0)
    names = _element_names(ref)
    assert names == _element_names(fast)
    a, b = _stacked(fast, names), _stacked(ref, names)
    assert (b.max(axis=1) > 0).all()
    assert (np.abs(a - b).max(axis=1) <= 0.01 * b.max(axis=1)).all()


def test_modal_transfer_equals_dof_solve(spur_model):
    """``T_l = rows H(l w) V^T`` from the modal blocks equals the direct DOF solve."""
    from herringbone.analysis.ntv.harmonic_balance import Receptance
    from herringbone.analysis.ntv.operator import ntv_system
    from herringbone.analysis.response import element_operator, element_springs

    system = ntv_system(spur_model, "II")
    rows = element_operator(spur_model, element_springs(spur_model))
    r_m, t_m = Receptance(system, rows=rows).evaluate(3000.0, 3)
    r_d, t_d = Receptance(system, basis="dof", rows=rows).evaluate(3000.0, 3)
    assert np.allclose(r_m, r_d, rtol=0, atol=1e-8 * np.abs(r_d).max())
    assert np.abs(t_m[1:]).max() > 0
    assert np.allclose(t_m, t_d, rtol=0, atol=1e-8 * np.abs(t_d).max())
