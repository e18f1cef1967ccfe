"""Resources of the error time integration (herringbone.analysis.error_time): nothing large is
allocated for a period too long to integrate, and the integration's memory is checked before it
starts."""

from __future__ import annotations

import tracemalloc

import pytest

from herringbone.analysis.error_time import MAX_STEPS, NewmarkSolver
from tests.load_sharing.test_error_time import _planet_runout


@pytest.fixture(scope="module")
def runout():
    _, _, problem, rec, _ = _planet_runout("110 um")
    return problem, rec


def test_an_infeasible_period_samples_nothing(runout):
    """At 1 Hz the L = 39 period is ~17 million steps (over MAX_STEPS / 3): the solver says
    so without sampling k(t), e(t) on that grid (gigabytes)."""
    problem, rec = runout
    tracemalloc.start()
    try:
        solver = NewmarkSolver(problem, rec, 1.0)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert 3 * solver.n_time > MAX_STEPS and not solver.feasible
    assert peak < 64 * 2**20  # the grid's k and e alone would be 2 x n_time x 16 x 8 bytes
    assert 2 * solver.n_time * problem.kbar.size * 8 > 30 * peak
    with pytest.raises(ValueError, match="too long"):
        solver.integrate(problem.compliance[None].astype(complex))
