"""The separated periodic state at a vanishing mesh frequency equals the static contact
solution at the turned positions: a second, independent method (the static linear
complementarity problem of load-sharing, solved by active set / Lemke, not by harmonic
balance or time integration) for the regime where teeth separate."""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.error_response import error_response
from herringbone.analysis.load_sharing import load_sharing
from tests.conftest import variant

TORQUE = 667.0
NEAR_CONSTANT = {"harmonic": 1, "amplitude": "1e-3 N/um"}  # k(t) ~ kbar (2e-6 ripple)


@pytest.fixture(scope="module")
def quasi_static():
    gs = variant({
        "excitation": {"load_cases": [], "sun_planet": {"stiffness": [NEAR_CONSTANT]},
                       "ring_planet": {"stiffness": [NEAR_CONSTANT]}},
        "errors": {"planets": [{"planet": 1, "runout": "90 um"}]},
    })
    ds = error_response(gs, [1e-6], mesh_model="ntv", torque=TORQUE, harmonics=8).dataset
    n_grid = int(ds.attrs["time_samples"])
    n = 128  # every (n_grid / n)-th point of the periodic solve's grid
    zs, zp = gs.sun.teeth, gs.planet.teeth
    angles = 2 * np.pi * zp / zs * np.arange(n) / n  # one period: Z_p mesh cycles
    loads = np.array([load_sharing(gs, [TORQUE], angle=float(a)).dataset["planet_load_n"]
                      .values[0] for a in angles])
    return ds, loads, n_grid


def test_the_quasi_static_separated_state_is_the_static_contact_solution(quasi_static):
    """Planet-load maxima to 3e-4 of the peak (the harmonic balance keeps 8 mesh harmonics
    of a force with kinks: measured 6e-5), the fraction of the period planet 1 carries
    nothing to the resolution of the static samples (1 / 128)."""
    ds, loads, n_grid = quasi_static
    assert n_grid % 128 == 0 and bool(ds["converged"].values[0])
    sep = ds["separation_fraction"].values[0]
    assert 0.05 < sep[0] < 0.2  # planet 1's meshes open part of the period
    peak = loads.max(axis=0)
    np.testing.assert_allclose(ds["planet_load_max"].values[0], peak, rtol=0,
                               atol=3e-4 * peak.max())
    open_static = (loads[:, 0] <= 1e-9 * peak.max()).mean()
    assert abs(sep[0] - open_static) <= 1.5 / 128, (sep[0], open_static)
