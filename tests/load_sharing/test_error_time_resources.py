"""Resources of the error time integration (herringbone.analysis.error_time): nothing large is
allocated for a period too long to integrate, and the integration's memory is checked before it
starts."""

from __future__ import annotations

import tracemalloc

import pytest

from herringbone.analysis.error_time import NewmarkSolver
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
    assert not solver.feasible and solver.k is None
    assert peak < 64 * 2**20  # the grid's k and e alone: 2 x 17e6 x 16 x 8 bytes
    with pytest.raises(ValueError, match="too long"):
        solver.integrate(problem.compliance[None].astype(complex))


def test_an_integration_that_does_not_fit_is_refused_in_one_line(runout, monkeypatch):
    """With a memory budget below the estimate (patched) the solver refuses before sampling,
    naming the mesh frequency; with one above it, it samples."""
    import herringbone.limits as limits
    from herringbone.errors import ConfigError

    problem, rec = runout
    need = NewmarkSolver(problem, rec, 1000.0).memory_bytes()
    assert need > 8 * 8 * 16 * 18_000  # the eight (time, mesh) arrays of ~18,000 steps
    monkeypatch.setattr(limits, "memory_budget", lambda: 0.9 * need)
    with pytest.raises(ConfigError, match=r"mesh_frequency: .*1000 Hz.* GiB") as info:
        NewmarkSolver(problem, rec, 1000.0)
    assert "\n" not in str(info.value)
    monkeypatch.setattr(limits, "memory_budget", lambda: 1.1 * need)
    assert NewmarkSolver(problem, rec, 1000.0).k is not None


def test_the_memory_budget_sees_an_address_space_limit():
    """Under ``ulimit -v`` (RLIMIT_AS) the budget is at most what the limit leaves, not half
    the machine's free memory (a MemoryError traceback after minutes of integration
    otherwise)."""
    import resource
    import subprocess
    import sys

    hard = resource.getrlimit(resource.RLIMIT_AS)[1]
    limit = 3 * 2**30 if hard == resource.RLIM_INFINITY else min(3 * 2**30, hard)
    code = (f"import resource; resource.setrlimit(resource.RLIMIT_AS, ({limit}, {hard})); "
            "from herringbone.limits import memory_budget; print(int(memory_budget()))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True).stdout
    assert 0 < int(out) < limit
