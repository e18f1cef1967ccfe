"""The error-induced periodic steady state (``mesh_model="ntv"``) against the linear
superposition where every mesh stays in contact, torque balance of its mean contact forces,
the contact-force sign, and the size cap of the common period."""

from __future__ import annotations

import json

import numpy as np
import pytest

from herringbone.analysis.error_ntv import periodic_problem
from herringbone.analysis.error_response import (
    _dynamic_system,
    _mesh_orders,
    _stiffness_kappa,
    error_response,
)
from herringbone.analysis.load_sharing import static_contact_system
from herringbone.cli import main
from herringbone.model.errors import error_harmonics
from tests.conftest import variant

SUN = {"errors": {"sun_runout": "8 um", "sun_runout_phase": "30 deg",
                  "planets": [{"planet": 1, "pin_tangential": "10 um"}]}}
TORQUE = 2000.0  # N m: a load case of the example (its stiffness harmonics)


@pytest.fixture(scope="module")
def sun_runout():
    gs = variant(SUN)
    f = [1500.0, 2700.0]
    return (gs, error_response(gs, f, mesh_model="ntv", harmonics=10, torque=TORQUE).dataset,
            error_response(gs, f, mesh_model="ltv", sidebands=10, torque=TORQUE).dataset)


def test_in_contact_the_periodic_solve_equals_the_ltv_superposition(sun_runout):
    """All meshes closed: the same linear time-varying problem. The error lines mu + j
    (|j| <= 2) agree to the truncation of both (10 sidebands, 10 mesh harmonics; the
    stiffness harmonics are ~10 % of kbar, so each further order is ~10x smaller) and the
    Newton tolerance."""
    _, ntv, ltv = sun_runout
    assert not ntv["contact_loss"].values.any()
    assert (ntv["separation_fraction"].values == 0).all() and ntv["converged"].values.all()
    assert ntv.attrs["common_period_mesh_cycles"] == 47
    mu = 1 / 47
    for j in range(-2, 3):
        order = abs(mu + j)
        a = ntv["mesh_force"].values[:, np.argmin(np.abs(ntv["line_order"].values - order))]
        b = ltv["mesh_force"].values[:, np.argmin(np.abs(ltv["line_order"].values - order))]
        scale = np.abs(b).max()
        assert scale > (1e-3 if j else 10.0)  # N: the line is there
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-6 * np.abs(ltv["mesh_force"]).max())


def test_mean_contact_forces_balance_the_input_torque(sun_runout):
    """The mean of the periodic contact forces carries the input torque: its moment on the
    sun equals that of the static load sharing (same errors) to the solver tolerance, and
    the static mesh loads it reports are that load sharing."""
    gs, ntv, _ = sun_runout
    model = static_contact_system(gs).model
    moment = model.torque_vector("sun") @ model.V.T
    static = ntv["static_mesh_force"].values
    for mean in ntv["mean_mesh_force"].values:
        np.testing.assert_allclose(moment @ mean, moment @ static, rtol=1e-7)
        assert np.abs(mean - static).max() > 1e-6 * static.max()  # k(t) x static: not equal


def _solver(gs, f, torque, harmonics=4):
    from herringbone.analysis.error_periodic import PeriodicSolver

    system = static_contact_system(gs)
    model = system.model
    h = error_harmonics(model, gs.errors)
    mu = [_mesh_orders(model, s, o) for s, o in zip(h.source, h.order, strict=True)]
    problem = periodic_problem(model, system, h, mu, _stiffness_kappa(model, None, torque),
                               torque, harmonics)
    n = np.arange(1, problem.size + 1)
    r, _ = _dynamic_system(gs).receptance.batch(2 * np.pi * f * n / problem.period,
                                                 np.zeros((1, model.dofs.size)))
    return problem, PeriodicSolver(problem, np.concatenate([problem.compliance[None], r]))


def test_contact_forces_are_never_negative_and_open_meshes_carry_nothing():
    """The force law on the time grid, at the superposition start of a separating case."""
    from herringbone.analysis.error_periodic import synthesis

    gs = variant({"errors": {"planets": [{"planet": 1, "runout": "110 um"}]}})
    problem, solver = _solver(gs, 1000.0, 667.0)
    assert problem.period == 39  # planet runout alone: Z_p
    x = solver.initial()
    force, contact, _ = solver.forces(x)
    assert (force >= 0).all()
    assert 0.01 < 1 - contact.mean() < 0.5  # this runout opens planet 1's meshes
    k, e = problem.samples()
    p = synthesis(x, problem.n_time) - e
    assert (force[p <= 0] == 0).all()
    np.testing.assert_allclose(force[p > 0], (k * p)[p > 0], rtol=1e-12)


def test_the_common_period_is_capped_in_one_line(capsys, tmp_path):
    config = tmp_path / "three.toml"
    config.write_text('extends = "example:sondkar2012"\n[errors]\nsun_runout = "5 um"\n'
                      'ring_runout = "5 um"\n[[errors.planets]]\nplanet = 1\nrunout = "5 um"\n')
    assert main(["error-response", str(config), "--mesh-model", "ntv"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "229125 mesh cycles" in err and "--mesh-model ltv" in err


def test_error_response_cli_ntv(tmp_path, capsys):
    config = tmp_path / "sun.toml"
    config.write_text('extends = "example:sondkar2012"\n[errors]\nsun_runout = "10 um"\n')
    assert main(["error-response", str(config), "--mesh-freq", "2000", "--mesh-model", "ntv",
                 "--harmonics", "4", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)  # strict JSON
    assert data["mesh_model"] == "ntv" and data["common_period_mesh_cycles"] == 47
    assert data["converged"] == [True] and data["contact_loss"] == [False]
    assert np.shape(data["separation_fraction"]) == (1, 16)
    assert np.shape(data["spectrum_n"])[1] == len(data["line_order"])
    assert main(["error-response", str(config), "--mesh-model", "ntv", "--harmonics", "0"]) == 2
    assert "--harmonics" in capsys.readouterr().err


@pytest.mark.slow
def test_a_separated_point_comes_back_converged_by_time_integration(tmp_path, capsys):
    """Planet-1 runout 110 um at 667 N m, 1 kHz (about 20 % of the period open): the harmonic
    balance stalls from the superposition start; the point is integrated in time to its
    periodic state (docs/load_sharing.md), reported with its method and periodicity, and no
    warning is printed."""
    from herringbone.analysis.error_time import PERIODIC_TOL

    config = tmp_path / "open.toml"
    config.write_text('extends = "example:sondkar2012"\n[[errors.planets]]\nplanet = 1\n'
                      'runout = "110 um"\n')
    assert main(["error-response", str(config), "--mesh-freq", "1000", "--torque", "667",
                 "--mesh-model", "ntv", "--format", "json"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["contact_loss"] == [True] and max(data["separation_fraction"][0]) > 0.1
    assert data["converged"] == [True] and "did not converge" not in captured.err
    assert data["method"][0] in ("time integration", "harmonic balance from time integration")
    assert data["periodicity"][0] <= PERIODIC_TOL


@pytest.mark.slow
def test_a_long_period_that_separates_goes_straight_to_time_integration(monkeypatch):
    """Beyond LONG_PERIOD_SAMPLES a separating start is integrated at once (Newton-GMRES on
    65,536 samples stalled for over 25 minutes on the bundled sun + planet case, L = 1833).
    Forcing that path on the 110 um planet-runout case (L = 39) gives the periodic state the
    default path reaches: the same planet loads, to the periodicity tolerance of the two
    integrations (they start from different states)."""
    import herringbone.analysis.error_ntv as error_ntv
    from herringbone.analysis.error_response import error_response
    from herringbone.analysis.error_time import PERIODIC_TOL

    gs = variant({"errors": {"planets": [{"planet": 1, "runout": "110 um"}]}})
    default = error_response(gs, [1000.0], mesh_model="ntv", torque=667.0).dataset
    monkeypatch.setattr(error_ntv, "LONG_PERIOD_SAMPLES", 0)
    direct = error_response(gs, [1000.0], mesh_model="ntv", torque=667.0).dataset
    assert str(direct["method"].values[0]) == "time integration"
    assert bool(direct["converged"].values[0]) and bool(direct["contact_loss"].values[0])
    load_d, load_i = direct["planet_load_max"].values, default["planet_load_max"].values
    np.testing.assert_allclose(load_d, load_i, rtol=100 * PERIODIC_TOL)
