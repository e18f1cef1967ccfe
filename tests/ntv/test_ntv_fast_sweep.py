"""The fast harmonic-balance sweep (chord steps, GMRES, pole receptances) equals the reference.

The reference is ``hb_sweep``: block-solve receptances and a fresh Newton matrix
every step. Both solve the same residual to the same tolerance (Newton ``1e-10`` relative;
the fast full-contact solves to ``1e-12``), so every point must agree to a few times the
Newton tolerance times the conditioning; 1e-8 of the largest coefficient is the limit.
"""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.ntv import chord, ntv_response, ntv_system
from herringbone.analysis.ntv.chord import _gmres, fast_sweep
from herringbone.analysis.ntv.harmonic_balance import Receptance, hb_sweep
from herringbone.analysis.ntv.poles import PoleReceptance

TOL = 1e-8


def _compare(system, freqs, rows=None):
    ref = hb_sweep(system, freqs, rows=rows)
    fast = fast_sweep(system, freqs, rows=rows)
    np.testing.assert_array_equal(fast.converged, ref.converged)
    np.testing.assert_array_equal(fast.nonlinear, ref.nonlinear)
    for i, (a, b) in enumerate(zip(ref.coefficients, fast.coefficients, strict=True)):
        assert (a is None) == (b is None), i
        if a is None:
            continue
        assert a.shape == b.shape, i  # same harmonic count (a 32-harmonic retry included)
        assert np.abs(a - b).max() <= TOL * np.abs(a).max(), (i, freqs[i])
        sa, sb = ref.states[i], fast.states[i]
        np.testing.assert_array_equal(sa.separated, sb.separated)
        assert np.abs(sa.force_max - sb.force_max).max() <= TOL * sa.force_max.max()
        if rows is not None:
            assert np.abs(sa.element_max - sb.element_max).max() <= TOL * sa.element_max.max()
    return ref


@pytest.fixture(params=["poles", "blocks"])
def receptances(request, monkeypatch):
    """Both receptance paths of the fast sweep: pole residues (long sweeps) and block solves."""
    monkeypatch.setattr(chord, "POLE_MIN_POINTS", 1 if request.param == "poles" else 10**9)
    return request.param


@pytest.mark.parametrize("mesh_model", ["I", pytest.param("II", marks=pytest.mark.slow)])
def test_fast_sweep_equals_reference_sondkar(sondkar_model, mesh_model, receptances):
    system = ntv_system(sondkar_model, mesh_model)
    rows = sondkar_model.element_operator(sondkar_model.element_springs())
    # Below, through and above the separated band of model II (8.2-8.8 kHz).
    freqs = np.concatenate([np.linspace(400.0, 7600.0, 7), np.arange(8200.0, 8900.0, 100.0),
                            [9500.0]])
    ref = _compare(system, freqs, rows)
    separated = sum(s is not None and s.separated.any() for s in ref.states)
    assert separated == (0 if mesh_model == "I" else 7)


def test_fast_sweep_equals_reference_spur(spur_model, receptances):
    full = ntv_system(spur_model, "II", torque=2000.0)
    _compare(full, np.linspace(1500.0, 5000.0, 8))
    light = ntv_system(spur_model, "II", torque=300.0)  # forced to separate near 3.4 kHz
    ref = _compare(light, np.array([3000.0, 3300.0, 3400.0, 3500.0, 3600.0, 4200.0]))
    assert any(s is not None and s.separated.any() for s in ref.states)


@pytest.mark.slow
def test_checks_unchanged_by_the_fast_sweep(spur_model):
    """Harmonic refinement and Floquet results of the separated points: fast == reference."""
    freqs = [3300.0, 3400.0, 3500.0]
    a = ntv_response(spur_model, freqs, torque=300.0, fast=False).dataset
    b = ntv_response(spur_model, freqs, torque=300.0, fast=True).dataset
    assert a["checked"].values.any()
    for name in ("checked", "harmonics", "harmonics_adequate", "stable", "bifurcation",
                 "regime", "separation", "fallback"):
        np.testing.assert_array_equal(b[name].values, a[name].values, err_msg=name)
    for name in ("max_multiplier", "force_max", "force_rms"):
        np.testing.assert_allclose(b[name].values, a[name].values, rtol=1e-7, err_msg=name)


def test_pole_receptance_equals_dof_solve(sondkar_model):
    """Pole-residue ``R_l`` (gyroscopic, 6 orders) against the full-DOF direct solve."""
    system = ntv_system(sondkar_model, "II")
    poles = PoleReceptance(system)
    dof = Receptance(system, basis="dof")
    for f in (730.0, 4100.0, 8450.0):
        want = dof(f, 6)
        got = poles.at(f, 6).dense()
        assert np.abs(got - want).max() <= 1e-9 * np.abs(want).max()


def test_gmres_solves_a_nonsymmetric_system():
    """The GMRES kernel against a dense solve, with a poor and with a good preconditioner."""
    rng = np.random.default_rng(3)
    a = np.eye(60) + 0.3 * rng.normal(size=(60, 60)) / np.sqrt(60)
    b = rng.normal(size=60)
    want = np.linalg.solve(a, b)
    x, its = _gmres(lambda v: a @ v, lambda v: v, b, np.zeros(60), 1e-12, 60)
    assert x is not None and np.abs(x - want).max() <= 1e-10 * np.abs(want).max()
    near = np.linalg.inv(a + 0.01 * rng.normal(size=a.shape) / np.sqrt(60))
    x2, its2 = _gmres(lambda v: a @ v, lambda v: near @ v, b, np.zeros(60), 1e-12, 60)
    assert x2 is not None and its2 < its
    none, _ = _gmres(lambda v: a @ v, lambda v: v, b, np.zeros(60), 1e-12, 3)
    assert none is None


# A coarse grid through the separated band of the spur set (130 Hz steps): at 3310 Hz the
# reference and the fast sweep, started from the same previous point, converge to two
# different roots of the same smoothed equations (3e-3 apart in the coefficients; both
# slightly asymmetric between the equal planets, the BDF steady state is symmetric), and at
# 3050 Hz the reference fails (BDF fallback) where the fast sweep converges.
COARSE = np.linspace(3050.0, 3700.0, 6)


@pytest.mark.xfail(strict=True, reason="coarse separated grid: nearby roots (docs/ntv.md)")
def test_fast_sweep_equals_reference_on_a_coarse_separated_grid(spur_model):
    _compare(ntv_system(spur_model, "II", torque=300.0), COARSE)


def test_fast_and_reference_roots_agree_to_the_harmonic_balance_accuracy(spur_model):
    """Where the two sweeps find different roots, they agree to the accuracy of 16
    harmonics against BDF (0.1 %, docs/ntv.md): max mesh forces within 3e-3."""
    system = ntv_system(spur_model, "II", torque=300.0)
    ref, fast = hb_sweep(system, COARSE), fast_sweep(system, COARSE)
    compared = 0
    for i in range(COARSE.size):
        a, b = ref.states[i], fast.states[i]
        if a is None or b is None:
            continue
        assert np.abs(a.force_max - b.force_max).max() <= 3e-3 * a.force_max.max(), COARSE[i]
        compared += a.separated.any()
    assert compared >= 4
