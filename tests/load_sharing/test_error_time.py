"""Newmark time integration to the error-induced periodic state against the harmonic balance
where every mesh stays in contact (planet runout alone, L = Z_p = 39)."""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.error_ntv import periodic_problem
from herringbone.analysis.error_periodic import PeriodicSolver
from herringbone.analysis.error_response import _dynamic_system, _mesh_orders, _stiffness_kappa
from herringbone.analysis.error_time import PERIODIC_TOL, NewmarkSolver
from herringbone.analysis.load_sharing import static_contact_system
from herringbone.model.errors import error_harmonics
from tests.conftest import variant

F_MESH, TORQUE = 1000.0, 667.0


def _planet_runout(runout: str):
    """The periodic problem of a planet-1 runout at ``TORQUE`` and ``F_MESH`` (4 harmonics):
    its static system, error harmonics, problem, receptance and harmonic-balance solver."""
    gs = variant({"errors": {"planets": [{"planet": 1, "runout": runout}]}})
    system = static_contact_system(gs)
    model = system.model
    h = error_harmonics(model, gs.errors)
    mu = [_mesh_orders(model, s, o) for s, o in zip(h.source, h.order, strict=True)]
    problem = periodic_problem(model, system, h, mu, _stiffness_kappa(model, None, TORQUE),
                               TORQUE, 4)
    rec = _dynamic_system(gs).receptance
    n = np.arange(1, problem.size + 1)
    r, _ = rec.batch(2 * np.pi * F_MESH * n / problem.period, np.zeros((1, model.dofs.size)))
    solver = PeriodicSolver(problem, np.concatenate([problem.compliance[None], r]))
    return system, h, problem, rec, solver


@pytest.fixture(scope="module")
def in_contact():
    _, _, problem, rec, solver = _planet_runout("20 um")
    hb = solver.solve()
    timed = NewmarkSolver(problem, rec, F_MESH).integrate(hb.drive)
    return problem, hb, timed


def test_the_integration_reaches_the_periodic_state(in_contact):
    problem, hb, timed = in_contact
    assert problem.period == 39 and hb.converged
    assert timed.converged and timed.periodicity <= PERIODIC_TOL
    assert (timed.state.force_samples >= 0).all() and (timed.state.separation == 0).all()


def test_mean_and_mesh_harmonic_agree_with_the_harmonic_balance(in_contact):
    """The mean contact forces (the torque balance) and the mesh-harmonic line: Newmark's
    phase error at the top harmonic (4 kHz) is (w dt)^2 / 12 ~ 2e-4 at dt ~ 2 us."""
    problem, hb, timed = in_contact
    mean_hb, mean_ti = hb.force[0].real, timed.state.force[0].real
    np.testing.assert_allclose(mean_ti, mean_hb, rtol=0, atol=1e-5 * np.abs(mean_hb).max())
    line = problem.period  # harmonic n = L: the mesh frequency
    np.testing.assert_allclose(timed.state.force[line], hb.force[line], rtol=0,
                               atol=1e-3 * np.abs(hb.force[line]).max())


@pytest.mark.slow
def test_separated_case_integration_and_harmonic_balance_agree():
    """Planet-1 runout 90 um at 667 N m, 1 kHz: ~10 % of the period open on planet 1. The
    harmonic balance does not converge from the superposition start; from the integrated
    state it does, and the two agree on the dynamic planet loads within the truncation error
    of the harmonic balance, measured on the integrated solution itself (the force law applied
    to its deflection truncated to H harmonics), plus the time-step error (1e-4 of the peak)."""
    from herringbone.analysis.error_periodic import synthesis

    system, h, problem, rec, solver = _planet_runout("90 um")
    model = system.model
    first = solver.solve()
    timed = NewmarkSolver(problem, rec, F_MESH).integrate(first.drive)
    assert timed.converged and timed.state.separation.max() > 0.05
    assert (timed.state.force_samples >= 0).all()
    hb = solver.solve(timed.state.deflection)
    assert hb.converged
    rows = system.planet_rows
    load_ti, load_hb = timed.state.force_samples @ rows.T, hb.force_samples @ rows.T
    k, e = problem.samples()
    truncated = synthesis(timed.state.deflection, problem.n_time)
    load_tr = np.where(truncated > e, k * (truncated - e), 0.0) @ rows.T
    truncation = np.abs(load_tr - load_ti).max()
    peak = load_ti.max()
    assert np.abs(load_hb - load_ti).max() <= 2 * truncation + 1e-4 * peak
    # the mean contact forces carry the input torque: their moment on the sun is that of the
    # static load sharing (a periodic state, to its periodicity 1e-6 and the step error)
    moment = model.torque_vector("sun") @ model.V.T
    static = system.solve(TORQUE, h.mean, dofs=False).mesh_force
    np.testing.assert_allclose(moment @ timed.state.force[0].real, moment @ static, rtol=1e-5)


@pytest.mark.slow
def test_the_dense_damping_path_equals_the_modal_one(in_contact):
    """A damping matrix with (negligible, 1e-10) off-diagonal terms takes the dense step
    matrices; the periodic state is the elementwise path's to that size."""
    problem, hb, timed = in_contact
    rec = _dynamic_system(variant({"errors": {"planets": [{"planet": 1,
                                                             "runout": "20 um"}]}})).receptance
    solver = NewmarkSolver(problem, rec, F_MESH)
    pert = 1e-10 * np.abs(solver.c).max() * (np.ones_like(solver.c) - np.eye(solver.c.shape[0]))
    solver.c = solver.c + pert
    solver.s_inv = np.linalg.inv(np.diag(solver.om2 + 4 / solver.dt**2) + 2 / solver.dt * solver.c)
    solver.s_inv_b = solver.s_inv @ solver.vl.T
    solver.g = solver.vl @ solver.s_inv_b
    dense = solver.integrate(hb.drive)
    assert dense.converged
    np.testing.assert_allclose(dense.state.force, timed.state.force, rtol=0,
                               atol=1e-6 * np.abs(timed.state.force).max())


def test_without_stiffness_variation_the_runout_line_is_the_lti_response(in_contact):
    """k(t) = kbar, every mesh in contact: n = kbar e, so the integrated runout line must be
    ``R(W) kbar E`` with ``R`` the modal receptance of the harmonic balance (1e-9: the
    trapezoidal frequency warping at 26 Hz with dt ~ 2 us is ~1e-11)."""
    import dataclasses

    problem, _, _ = in_contact
    lti = dataclasses.replace(problem, stiffness={})
    rec = _dynamic_system(variant({"errors": {"planets": [{"planet": 1,
                                                             "runout": "20 um"}]}})).receptance
    (n, amp), = lti.lines
    w = 2 * np.pi * F_MESH * n / lti.period
    r, _ = rec.batch(np.array([w]), np.zeros((1, rec.phi.shape[0])))
    expected = r[0] @ (lti.kbar * amp)
    drive = np.zeros((lti.size + 1, lti.kbar.size), dtype=complex)
    drive[0] = lti.kbar * lti.mean_error
    drive[n] = lti.kbar * amp
    timed = NewmarkSolver(lti, rec, F_MESH).integrate(drive)
    assert timed.converged
    np.testing.assert_allclose(timed.state.deflection[n], expected, rtol=0,
                               atol=1e-9 * np.abs(expected).max())
