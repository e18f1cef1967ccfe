"""Condensed Newton matrices and the stacked point summaries of the fast NTV sweep.

The condensed step is an exact block elimination of the Newton matrix whose contact-mesh
columns are the full-contact ones: where the contact meshes' sampled derivatives are exactly
those, it must equal a dense solve of the reference ``HarmonicBalance.jacobian`` to round-off
(times the conditioning); where they are not, it is only an approximation.
"""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.ntv import ntv_system
from herringbone.analysis.ntv.condensed import (
    CONTACT_TOL,
    Condensation,
    CondensedFactor,
    DenseFactor,
    contact_deviation,
    real_receptance,
)
from herringbone.analysis.ntv.harmonic_balance import HarmonicBalance, Receptance
from herringbone.analysis.ntv.periodic import PeriodicState, summaries


@pytest.fixture(scope="module")
def problem(sondkar_model):
    system = ntv_system(sondkar_model, "II")
    hb = HarmonicBalance(system, 5)
    f = 8300.0
    r = Receptance(system)(f, 5)
    return system, hb, r, 2 * np.pi * f


def _derivatives(hb, separating, rng):
    """``(g_u, g_v)`` (time, mesh): full contact except on ``separating``, where the contact
    flag drops to zero over part of the period (as a separating mesh's would)."""
    k, kbar = hb._k, hb.system.kbar
    h = np.ones_like(k)
    n_time = k.shape[0]
    for j in separating:
        start = rng.integers(n_time)
        h[(start + np.arange(n_time // 3)) % n_time, j] = 0.0
    g_u = kbar - k * h
    g_v = kbar - k * h + 0.1 * k * rng.random(k.shape) * (h == 0)  # not equal to g_u
    return g_u, g_v


def test_real_receptance_is_apply(problem):
    """The real-layout blocks reassemble to ``x -> R x`` of ``HarmonicBalance._apply``."""
    system, hb, r, _ = problem
    nm = system.kbar.size
    x = np.random.default_rng(1).normal(size=(hb.basis.size, nm))
    want = hb._apply(r, x)
    want[0] -= hb._static
    got = real_receptance(r, hb.basis.n_harmonics, np.arange(nm), np.arange(nm)) @ x.ravel()
    assert np.abs(got - want.ravel()).max() <= 1e-12 * np.abs(want).max()


def test_condensed_step_equals_dense_solve(problem):
    system, hb, r, w = problem
    rng = np.random.default_rng(7)
    separating = np.arange(1, 16, 2)  # the ring-planet meshes, as in the sweep
    g = _derivatives(hb, separating, rng)
    contact = contact_deviation(g, hb._k, system.kbar) <= CONTACT_TOL
    assert np.array_equal(np.flatnonzero(~contact), separating)
    factor = CondensedFactor(hb, Condensation(hb, r, w, contact), g, w)
    b = rng.normal(size=hb.basis.size * system.kbar.size)
    want = np.linalg.solve(hb.jacobian(g, r, w), b)
    assert np.abs(factor.solve(b) - want).max() <= 1e-10 * np.abs(want).max()


def test_condensed_step_is_an_approximation_off_contact(problem):
    """Contact meshes whose derivatives differ (smoothing) are only approximated: the step
    differs from the exact one by about that deviation, no more."""
    system, hb, r, w = problem
    rng = np.random.default_rng(8)
    g_u, g_v = _derivatives(hb, [1, 3], rng)
    contact = np.ones(system.kbar.size, dtype=bool)
    contact[[1, 3]] = False
    dev = 1e-3
    g_u[:, contact] -= dev * hb._k[:, contact]  # h = 1 + dev on the contact meshes
    factor = CondensedFactor(hb, Condensation(hb, r, w, contact), (g_u, g_v), w)
    b = rng.normal(size=hb.basis.size * system.kbar.size)
    want = np.linalg.solve(hb.jacobian((g_u, g_v), r, w), b)
    err = np.abs(factor.solve(b) - want).max() / np.abs(want).max()
    assert 1e-8 < err < 1e-1


def test_summaries_equal_the_definitions():
    """The stacked reductions against the definitions, point by point: Fourier sums
    ``X_0 = mean x``, ``X_l = (2 / N) sum x exp(-i l tau)``, max and RMS about the mean."""
    rng = np.random.default_rng(4)
    n_time, n = 1024, 6
    tau = 2 * np.pi * np.arange(n_time) / n_time
    dft = np.exp(-1j * np.outer(np.arange(n + 1), tau)) * 2 / n_time
    dft[0] /= 2
    k = 1e8 * (1 + 0.1 * rng.random((n_time, 3)))
    deflections = [1e-6 * (0.5 + rng.normal(size=(n_time, 3))) for _ in range(5)]
    forces = [np.where(p > 0, k * p, 0.0) for p in deflections]
    out = summaries([PeriodicState(f, p) for f, p in zip(forces, deflections, strict=True)], n)
    for i, (f, p) in enumerate(zip(forces, deflections, strict=True)):
        np.testing.assert_allclose(out["spectra"][i], dft @ f, rtol=0,
                                   atol=1e-12 * np.abs(f).max())
        np.testing.assert_allclose(out["deflection_harmonics"][i], dft @ p, rtol=0,
                                   atol=1e-12 * np.abs(p).max())
        want = {
            "force_max": np.abs(f - f.mean(axis=0)).max(axis=0),
            "force_rms": np.sqrt(((f - f.mean(axis=0)) ** 2).mean(axis=0)),
            "dte_max": np.abs(p - p.mean(axis=0)).max(axis=0),
            "min_deflection": p.min(axis=0),
            "mesh_force_mean": f.mean(axis=0),
            "mesh_force_time": f[::8],
        }
        for key, value in want.items():
            np.testing.assert_allclose(out[key][i], value, rtol=1e-12, err_msg=key)
        np.testing.assert_array_equal(out["separation"][i], (p <= 0).any(axis=0))


def test_single_precision_preconditioner(problem):
    """The rounded factors solve to single precision, not more (they only precondition)."""
    system, hb, r, w = problem
    contact = np.ones_like(hb._k, dtype=bool)
    _, g = hb.residual(np.zeros((hb.basis.size, system.kbar.size)), r, w, contact)
    a = hb.jacobian(g, r, w)
    factor = DenseFactor(a.copy())
    b = np.random.default_rng(2).normal(size=a.shape[0])
    want = np.linalg.solve(a, b)
    err = np.abs(factor.precondition(b) - want).max() / np.abs(want).max()
    assert np.abs(factor.solve(b) - want).max() <= 1e-12 * np.abs(want).max()
    assert 1e-12 < err < 1e-4
