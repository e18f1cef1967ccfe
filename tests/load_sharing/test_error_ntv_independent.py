"""The separated error-induced periodic state against an independent full-DOF integration.

Written from docs/model.md alone (not from the solver): the structure without mesh springs
``M q'' + C q' + K_b q + V^T f = F``, ``K_b = K - V^T diag(kbar) V``, ``C`` the model's
damping matrix (the LTI damping the periodic solver keeps through a separation), the contact
law ``f_j = k_j(t) max((V q)_j - e_j(t), 0)``, ``k(t)`` the stiffness harmonics of the load
case, ``e(t)`` a planet runout built here as the planet's translation turning with it
(``e = -V d``, ``-1/Z_p`` turn per mesh cycle) and ``F`` the input torque on the sun with the
ring's reaction chosen so that the gear-train motion gets no work. Integrated with
``scipy.integrate.solve_ivp`` (Radau, rtol 1e-9) from the all-in-contact LTI state to a
periodic state, sampled on herringbone's time grid.

The smallest separating case: a spur set of three planets with a runout on planet 1 only, so
the period is ``L = Z_p`` mesh cycles (16 here), with strong damping so that the transient
dies in a few periods.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import null_space

from herringbone.analysis.error_response import error_response
from herringbone.model.assembly import build_model
from herringbone.model.errors import error_harmonics
from tests.conftest import variant

F_MESH, TORQUE, RUNOUT = 1000.0, 100.0, 60e-6
HARMONICS = 8

SPUR = {
    "kind": "spur",
    "teeth": {"helix_angle": "0 deg", "normal_module": "4 mm"},
    "sun": {"teeth": 20, "mass": "0.5 kg"},
    "planet": {"teeth": 16, "mass": "0.3 kg"},
    "ring": {"teeth": 52},
    "planets": {"count": 3},
    "damping": {"stiffness_coefficient": "5e-6 s", "mass_coefficient": "300 1/s"},
    "excitation": {
        "load_cases": [],
        "sun_planet": {"stiffness": [{"harmonic": 1, "amplitude": "60 N/um", "phase": 0.5}]},
        "ring_planet": {"stiffness": [{"harmonic": 1, "amplitude": "50 N/um", "phase": -0.3}]},
    },
    "errors": {"planets": [{"planet": 1, "runout": f"{RUNOUT * 1e6:g} um"}]},
}


def _full_dof_periodic(gs, samples: int, periods: int = 12):
    """Contact forces (time, mesh) of the periodic state on ``samples`` points of the period,
    with the runout line this integration used and the last period-to-period change."""
    model = build_model(gs)
    M, K, V = model.M, model.K, model.V
    kbar = model.meshes.stiffness
    kb = K - V.T @ (kbar[:, None] * V)
    C = model.damping_matrix()
    n = M.shape[0]
    rigid = null_space(K)
    ts, tr = model.torque_vector("sun"), model.torque_vector("ring")
    c = -float(np.linalg.lstsq((rigid.T @ tr)[:, None], rigid.T @ ts, rcond=None)[0][0])
    F = TORQUE * (ts + c * tr)
    # runout of planet 1 (at psi = 0, phase 0): d = r (cos th, sin th), th = -tau / Z_p
    lab = model.dofs.labels
    ix = [i for i, s in enumerate(lab) if s.startswith("planet1.") and s.endswith(".x")]
    iy = [i for i, s in enumerate(lab) if s.startswith("planet1.") and s.endswith(".y")]
    e_line = -RUNOUT * (V[:, ix].sum(axis=1) + 1j * V[:, iy].sum(axis=1))  # e = Re(E e^(iOt))
    zp = gs.planet.teeth
    exc = model.mesh_excitation(TORQUE)
    orders, kh = exc.harmonics, exc.stiffness
    wm = 2 * np.pi * F_MESH
    om = wm / zp
    minv = np.linalg.inv(M)
    mc, mk, mv, mf = minv @ C, minv @ kb, minv @ V.T, minv @ F

    def k_e(t):
        tau = wm * t
        return kbar + (np.exp(1j * tau * orders) @ kh).real, (e_line * np.exp(1j * om * t)).real

    def rhs(t, y):
        k, e = k_e(t)
        f = k * np.maximum(V @ y[:n] - e, 0.0)
        return np.concatenate([y[n:], mf - mc @ y[n:] - mk @ y[:n] - mv @ f])

    def jac(t, y):
        k, e = k_e(t)
        kh_t = k * (V @ y[:n] - e > 0)
        out = np.zeros((2 * n, 2 * n))
        out[:n, n:] = np.eye(n)
        out[n:, :n] = -(mk + mv @ (kh_t[:, None] * V))
        out[n:, n:] = -mc
        return out

    # start: the LTI periodic state of the runout line with every mesh in contact
    defl = K + M @ rigid @ rigid.T @ M
    q1 = np.linalg.solve(K - om**2 * M + 1j * om * C, V.T @ (kbar * e_line))
    y = np.concatenate([np.linalg.solve(defl, F) + q1.real, (1j * om * q1).real])
    period = 2 * np.pi * zp / wm
    grid = np.arange(samples) / samples * period
    atol = np.concatenate([np.full(n, 1e-13), np.full(n, 1e-9)])
    prev, change = None, np.inf
    for i in range(periods):
        sol = solve_ivp(rhs, (i * period, (i + 1) * period), y, method="Radau", jac=jac,
                        rtol=1e-9, atol=atol, t_eval=np.append(i * period + grid, (i + 1) * period))
        y = sol.y[:, -1]
        u = sol.y[:n, :-1].T @ V.T
        if prev is not None:
            change = np.abs(u - prev).max() / np.ptp(u, axis=0).max()
            if change < 1e-8:
                break
        prev = u
    k, e = k_e(i * period + grid[:, None])
    return model, k * np.maximum(u - e, 0.0), e_line, change


@pytest.fixture(scope="module")
def both():
    gs = variant(SPUR)
    res = error_response(gs, [F_MESH], mesh_model="ntv", harmonics=HARMONICS, torque=TORQUE)
    samples = int(res.dataset.attrs["time_samples"])
    model, f, e_line, change = _full_dof_periodic(gs, samples)
    return gs, model, res.dataset, f, e_line, change


@pytest.mark.slow
def test_the_runout_built_here_is_the_models(both):
    """The runout line of this test equals herringbone.model.errors (same sign and phase)."""
    gs, model, _, _, e_line, _ = both
    h = error_harmonics(model, gs.errors)
    assert h.order.size == 1 and h.source[0] == "planet1 runout"
    # e = Re(E exp(i tau / Z_p)) with the sun angle tau / Z_s: order Z_s / Z_p
    np.testing.assert_allclose(h.order[0], gs.sun.teeth / gs.planet.teeth, rtol=1e-12)
    np.testing.assert_allclose(h.amplitude[0], e_line, rtol=0, atol=1e-12 * RUNOUT)


@pytest.mark.slow
def test_the_separated_periodic_state_matches_a_full_dof_integration(both):
    """Planet-load maxima, mean contact forces and open fractions against solve_ivp.

    Expected agreement: Radau at rtol 1e-9 is exact at this scale; herringbone's answer is
    the Newmark integration (or the harmonic balance from it) on 1024 samples of the 16-cycle
    period, step refined so the stiffest mode has ``w dt <= 4``: its phase error at the mesh
    harmonic is ``(w dt)^2 / 12 ~ 1e-4``, larger at the contact kinks (a switch is located to
    within a step, 1/128 of a mesh cycle or finer). The peak planet loads should then agree to
    ~1e-4 of the peak (asserted 1e-3; measured 6e-6), the means to the quadrature error of
    this test's sample mean, the open fractions to a sample of the grid (asserted 2 / 1024).
    """
    gs, model, ds, f, _, change = both
    assert change < 1e-8, change  # the integration reached its periodic state
    assert bool(ds["converged"].values[0])
    sep = ds["separation_fraction"].values[0]
    assert sep.max() > 0.05  # the case separates: not the linear regime
    n_planets = gs.planets.count
    rows = np.array([(model.meshes.kind == "sp") & (model.meshes.planet == i)
                     for i in range(1, n_planets + 1)], dtype=float)
    planet = f @ rows.T
    peak = planet.max(axis=0)
    np.testing.assert_allclose(ds["planet_load_max"].values[0], peak, rtol=0,
                               atol=1e-3 * peak.max())
    # the means: a planet free on its pin carries equal mean sun and ring forces (equal
    # base radii), exactly in herringbone; in the sample mean of this integration only to
    # its quadrature error at the kinks, which bounds the comparison
    mean, hb_mean = f.mean(axis=0), ds["mean_mesh_force"].values[0]
    sp, rp = model.meshes.kind == "sp", model.meshes.kind == "rp"
    np.testing.assert_allclose(hb_mean[sp], hb_mean[rp], rtol=1e-9)
    quadrature = np.abs(mean[sp] - mean[rp]).max()
    assert quadrature < 1e-4 * mean.max()
    np.testing.assert_allclose(hb_mean, mean, rtol=0, atol=3 * quadrature + 1e-7 * mean.max())
    np.testing.assert_allclose(sep, (f <= 0).mean(axis=0), rtol=0, atol=2 / f.shape[0])


@pytest.mark.slow
def test_forces_and_torque_balance_of_the_separated_state(both):
    """Contact forces never negative; the mean sun-planet forces carry the input torque
    (moment on the sun: sum of mean forces x r_b equal to the torque, spur: cos beta_b = 1)."""
    gs, model, ds, f, _, _ = both
    assert (f >= 0).all()
    mean = ds["mean_mesh_force"].values[0]
    assert (mean >= 0).all()
    sp = model.meshes.kind == "sp"
    r_b = model.geometry.rb_sun
    np.testing.assert_allclose(mean[sp].sum() * r_b, TORQUE, rtol=1e-6)
