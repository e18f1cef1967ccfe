"""A sweep of separated points (error-response --mesh-model ntv): after a point that needed
time integration, the next is integrated at once from its periodic state (no harmonic-balance
attempt, fewer periods) and reaches the periodic state a point integrated alone reaches."""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.error_response import error_response
from herringbone.analysis.error_time import PERIODIC_TOL
from tests.conftest import variant


@pytest.mark.slow
def test_a_separated_sweep_continues_the_time_integration():
    gs = variant({"errors": {"planets": [{"planet": 1, "runout": "110 um"}]}})
    sweep = error_response(gs, [1000.0, 1020.0], mesh_model="ntv", torque=667.0).dataset
    alone = error_response(gs, [1020.0], mesh_model="ntv", torque=667.0).dataset
    assert list(sweep["method"].values) == ["time integration"] * 2
    assert sweep["converged"].values.all() and (sweep["periodicity"].values <= PERIODIC_TOL).all()
    periods = sweep["newton_iterations"].values  # periods integrated, for time integration
    assert periods[1] < int(alone["newton_iterations"].values[0])  # the better start
    # two integrations from different starts: the same state to their periodicity tolerance
    load_s, load_a = sweep["planet_load_max"].values[1], alone["planet_load_max"].values[0]
    np.testing.assert_allclose(load_s, load_a, rtol=0, atol=100 * PERIODIC_TOL * load_a.max())
    assert (sweep["separation_fraction"].values[1] > 0).any()
