"""The block recursion of the error time integration (herringbone.analysis.error_blocks)
against the stepwise reference loop of error_time: the same Newmark steps, so the same
periodic state to round-off (planet-1 runout, L = Z_p = 39, 667 N m, 1 kHz)."""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.error_blocks import ModalBlocks
from herringbone.analysis.error_ntv import _unsolved
from herringbone.analysis.error_time import PERIODIC_TOL, NewmarkSolver
from tests.load_sharing.test_error_time import F_MESH, _planet_runout


@pytest.fixture(scope="module")
def separated():
    system, _, problem, rec, solver = _planet_runout("110 um")
    return system, problem, rec, _unsolved(solver, solver.initial())


def test_the_trapezoidal_mode_recursion_is_the_newmark_step(separated):
    """G from the 2 x 2 trapezoidal recursion per mode equals Newmark's ``Phi S^-1 Phi^T``,
    and one step of the mode recursion equals one step of the Newmark step matrices (eta of
    ``z = [eta, eta', eta'']`` with a consistent acceleration)."""
    _, problem, rec, _ = separated
    newmark = NewmarkSolver(problem, rec, F_MESH)
    blocks = ModalBlocks(newmark.vl, newmark.om2, np.diag(newmark.c), newmark.dt,
                         newmark.n_time)
    np.testing.assert_allclose(blocks.g, newmark.g, rtol=0, atol=1e-12 * np.abs(newmark.g).max())
    step, drive, _ = newmark._step_matrices()
    rng = np.random.default_rng(3)
    m = newmark.om2.size
    eta, vel, n0, n1 = rng.normal(size=m), rng.normal(size=m), rng.normal(size=16), \
        rng.normal(size=16)
    p0, p1 = newmark.vl.T @ n0, newmark.vl.T @ n1
    acc = p0 - newmark.om2 * eta - newmark.c @ vel
    z = step @ np.concatenate([eta, vel, acc]) + drive @ n1
    xi = blocks.state(eta, vel, p0)  # before the step's own force
    x1 = xi + blocks.gamma * p1[:, None]  # the state after step 1: xi_0 + gamma p_1
    np.testing.assert_allclose(x1[:, 0], z[:m], rtol=0, atol=1e-12 * np.abs(z[:m]).max())
    np.testing.assert_allclose(x1[:, 1], z[m:2 * m], rtol=0,
                               atol=1e-12 * np.abs(z[m:2 * m]).max())


def test_one_period_of_blocks_and_of_the_stepwise_loop_agree(separated, monkeypatch):
    """The first period from the superposition start (it opens planet 1's meshes): the same
    steps to round-off, also with the inverses computed chunk by chunk (a long period)."""
    import herringbone.analysis.error_time as error_time

    system, problem, rec, start = separated
    monkeypatch.setattr(error_time, "MIN_PERIODS", 1)
    monkeypatch.setattr(error_time, "MAX_PERIODS", 1)
    newmark = NewmarkSolver(problem, rec, F_MESH)
    fast = newmark.integrate(start.drive)
    reference = newmark.integrate(start.drive, stepwise=True)
    assert fast.periods == reference.periods == 1 and not fast.converged
    assert fast.state.separation.max() > 0.1
    np.testing.assert_array_equal(fast.state.separation, reference.state.separation)
    scale = np.abs(reference.state.force_samples).max()
    np.testing.assert_allclose(fast.state.force_samples, reference.state.force_samples, rtol=0,
                               atol=1e-9 * scale)  # round-off, amplified where a mesh opens
    monkeypatch.setattr(error_time, "INVERSE_BYTES", 0)
    chunked = newmark.integrate(start.drive)
    np.testing.assert_array_equal(chunked.state.force_samples, fast.state.force_samples)


@pytest.mark.slow
def test_blocks_and_the_stepwise_loop_reach_the_same_separated_periodic_state(separated):
    """22 % of the period open on planet 1: the optimistic blocks, the active-set steps and
    their hand-over all run. Same periods, same periodicity, same dynamic planet loads to
    the periodicity tolerance (they agree to round-off)."""
    system, problem, rec, start = separated
    newmark = NewmarkSolver(problem, rec, F_MESH)
    fast = newmark.integrate(start.drive)
    reference = newmark.integrate(start.drive, stepwise=True)
    assert fast.converged and reference.converged and fast.periods == reference.periods
    assert fast.state.separation.max() > 0.1
    np.testing.assert_array_equal(fast.state.separation, reference.state.separation)
    rows = system.planet_rows
    load_f, load_r = fast.state.force_samples @ rows.T, reference.state.force_samples @ rows.T
    np.testing.assert_allclose(load_f, load_r, rtol=0, atol=PERIODIC_TOL * load_r.max())
    np.testing.assert_allclose(fast.state.deflection, reference.state.deflection, rtol=0,
                               atol=1e-9 * np.abs(reference.state.deflection).max())
    assert abs(fast.periodicity - reference.periodicity) <= 1e-3 * reference.periodicity


def test_the_period_inverses_are_the_chunk_inverses_without_their_temporaries():
    """The inverses kept for a whole period (up to error_time.INVERSE_BYTES) equal those of
    one call, and the peak memory of computing them stays near their own size (a single call
    over the period holds its temporaries as well: twice the budget)."""
    import tracemalloc

    from herringbone.analysis.error_blocks import CHUNK, contact_inverses, period_inverses

    rng = np.random.default_rng(5)
    a = rng.normal(size=(16, 16)) * 0.1
    g, kbar = a @ a.T, np.full(16, 2.0)
    n = 8 * CHUNK + 96
    k = kbar * (1 + 0.2 * rng.uniform(-1, 1, size=(n, 16)))
    e = rng.normal(size=(n, 16))
    tracemalloc.start()
    try:
        dm, dke = period_inverses(g, kbar, k, e)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    chunk = CHUNK * 16 * 16 * 8  # the inverses of one chunk
    assert peak < dm.nbytes + dke.nbytes + 3 * chunk  # one call: ~ 2 x (dm.nbytes)
    ref_dm, ref_dke = contact_inverses(g, kbar, k, e)
    np.testing.assert_array_equal(dm, ref_dm)
    np.testing.assert_array_equal(dke, ref_dke)


@pytest.mark.parametrize("stepwise", [False, True])
def test_a_contact_set_that_does_not_settle_is_not_converged(separated, monkeypatch, stepwise):
    """One active-set try per step: where a mesh opens or closes the flags change at that try,
    the step is not solved. Such periods still repeat (the bound falls below its tolerance in
    4 periods as with the full iteration): the state is flagged not converged, in the blocks
    and the stepwise loop alike (periods up to the cap)."""
    import herringbone.analysis.error_time as error_time

    _, problem, rec, start = separated
    monkeypatch.setattr(error_time, "MAX_ACTIVE_SET", 1)
    monkeypatch.setattr(error_time, "MAX_PERIODS", 5)
    timed = NewmarkSolver(problem, rec, F_MESH).integrate(start.drive, stepwise=stepwise)
    assert timed.periods == 5 and timed.state.separation.max() > 0.1
    assert timed.periodicity <= PERIODIC_TOL  # periodic, but with unsolved steps
    assert not timed.converged and not timed.state.converged


def _newmark_reference(vl, om2, cd, dt, eta, vel, p0, k, e, kbar, u_s, h):
    """An independent Newmark (average acceleration) loop over one period, per mode in
    ``S eta_new = (4/dt^2 + 2c/dt) eta + (4/dt + c) eta' + eta'' + p``, with the exact
    active-set contact solve; ``u`` (step, mesh) of steps 1..n."""
    acc = p0 - om2 * eta - cd * vel
    s = om2 + 2 / dt * cd + 4 / dt**2
    g = (vl / s) @ vl.T
    out = []
    for j in range(1, k.shape[0] + 1):
        jj = j % k.shape[0]
        rhs = (4 / dt**2 + 2 * cd / dt) * eta + (4 / dt + cd) * vel + acc
        a = u_s + vl @ (rhs / s)
        for _ in range(100):
            kh = k[jj] * h
            u = np.linalg.solve(np.eye(kbar.size) - g * (kbar - kh), a + g @ (kh * e[jj]))
            if ((u > e[jj]) == h).all():
                break
            h = u > e[jj]
        n = kbar * u - np.where(h, k[jj] * (u - e[jj]), 0.0)
        eta_new = (rhs + vl.T @ n) / s
        acc_new = 4 / dt**2 * (eta_new - eta) - 4 / dt * vel - acc
        vel, eta, acc = vel + dt / 2 * (acc + acc_new), eta_new, acc_new
        out.append(u)
    return np.array(out)


@pytest.mark.parametrize("openings", [
    [(0, 40, 45)],  # a mesh opens and closes inside one block (steps 33..64)
    [(1, 65, 70), (2, 33, 34), (0, 1, 2)],  # openings at a block's first step
    [(0, 0, 3), (3, 250, 256)],  # open at t = 0 and through the period's end
    [(3, 60, 140)],  # open through whole blocks
])
def test_the_blocks_hand_over_at_the_opening_step(openings):
    """A synthetic 4-mesh, 10-mode structure with the mesh error raised above the deflection
    over chosen steps: the block recursion equals an independent Newmark loop sample by
    sample (the same open steps, deflections to round-off), wherever the opening falls in
    the blocks of 32 steps."""
    from herringbone.analysis.error_blocks import contact_inverses, integrate_period

    rng = np.random.default_rng(1)
    n_mesh, m, n = 4, 10, 256
    vl = rng.normal(size=(n_mesh, m)) * 1e3
    om2 = (2 * np.pi * rng.uniform(50, 3000, m)) ** 2
    cd, dt = 0.06 * np.sqrt(om2), 1 / (n * 100.0)
    kbar, u_s, k = np.ones(n_mesh), np.ones(n_mesh), np.full((n, n_mesh), 0.8)
    e = np.full((n, n_mesh), -1.0)
    for mesh, lo, hi in openings:
        e[lo:hi, mesh] = 3.0
    rec = ModalBlocks(vl, om2, cd, dt, n)
    assert rec.b == 32
    eta, vel = rng.normal(size=m) * 1e-5, np.zeros(m)
    u0 = u_s + vl @ eta
    p0 = vl.T @ (kbar * u0 - np.where(u0 > e[0], k[0] * (u0 - e[0]), 0.0))
    us, ns, fs = (np.empty((n, n_mesh)) for _ in range(3))
    every = contact_inverses(rec.g, kbar, k, e)
    integrate_period(rec, rec.state(eta, vel, p0), u0 > e[0], n,
                     lambda idx: (k[idx], e[idx], tuple(x[idx] for x in every)),
                     kbar, u_s, us, ns, fs, 30)
    ref = np.roll(_newmark_reference(vl, om2, cd, dt, eta, vel, p0, k, e, kbar, u_s,
                                     u0 > e[0]), 1, axis=0)  # step j at index j % n
    opened = ref <= e
    for mesh, lo, hi in openings:
        assert opened[lo:hi, mesh].all()
    np.testing.assert_array_equal(us <= e, opened)
    np.testing.assert_allclose(us, ref, rtol=0, atol=1e-11 * np.abs(ref).max())
