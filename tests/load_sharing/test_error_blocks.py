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
