"""Elastic ring with a turning carrier (planetary) or a turning ring (star): the rim's Eulerian
terms (herringbone.model.rim_motion) against closed forms and the rigid-ring limit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ring_helpers import derive, with_rim_modulus

from herringbone.model.assembly import build_model
from herringbone.model.rim_motion import rim_generator, rim_spin, shift_operator
from herringbone.model.ring_fe import RimNode, Section, assemble_frames, rim_frames

R, THICK, WIDTH, E, NU, RHO = 0.1, 0.003, 0.002, 206e9, 0.3, 7850.0


def _free_ring(n_el):
    """Free thin ring (in the x-y plane): nodes, K, M, L, G_r (full FE, dense)."""
    nodes = tuple(
        RimNode(f"C{k}", "C", k, a, np.array([R * math.cos(a), R * math.sin(a), 0.0]))
        for k, a in ((k, 2 * np.pi * k / n_el) for k in range(n_el))
    )
    frames = rim_frames(list(nodes), list(range(n_el)), Section(depth=THICK, width=WIDTH))
    fs = assemble_frames(n_el, frames, E, E / (2 * (1 + NU)), RHO)
    return (nodes, fs.K.toarray(), fs.M.toarray(), rim_generator(nodes, n_el),
            rim_spin(n_el, frames, RHO).toarray())


def _pairs(m, g, k, l_gen, n_max):
    """Eigenfrequencies (rad/s) of ``M q'' + G q' + K q = 0`` with, per eigenvector, its
    nodal diameter ``n`` (signed: + a wave travelling in +theta), in-plane share, sorted."""
    size = m.shape[0]
    a = np.block([[np.zeros((size, size)), np.eye(size)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, g)]])
    lam, vec = np.linalg.eig(a)
    out = []
    for j in np.flatnonzero(lam.imag > 1.0):
        x = vec[:size, j]
        # exp(a L) turns a pattern by +a, so L exp(i n theta) = -i n exp(i n theta); the
        # forward wave exp(i (n theta - w t)) is the eigenvector exp(-i n theta) of exp(i w t).
        n = float(np.real(-1j * (x.conj() @ m @ (l_gen @ x)) / (x.conj() @ m @ x)))
        plane = np.linalg.norm(x.reshape(-1, 6)[:, [0, 1, 5]]) / np.linalg.norm(x)
        if 1.5 < abs(n) < n_max + 0.5:
            out.append((lam[j].imag, n, plane))
    return out


def _branch(pairs, n, in_plane):
    """Lowest frequency of the (signed) n-diameter waves, in-plane or out-of-plane."""
    return min(w for w, nd, p in pairs if round(nd) == n and (p > 0.5) == in_plane)


def test_free_spinning_ring_bryan_factor_and_space_frame_view():
    """Free thin ring spinning at W: in its own frame (G = W G_r) each in-plane n-diameter pair
    splits to w0 -+ 2 n W / (n^2 + 1) (Bryan 1890; the forward wave lower), the out-of-plane
    pair stays (no Coriolis in the plane of an out-of-plane motion, Huang and Soedel 1987);
    with the nodes held in space (G = W G_e) each wave is that shifted by its n W."""
    nodes, k, m, l_gen, g_r = _free_ring(48)
    w_ref = math.sqrt(E * WIDTH * THICK**3 / 12 / (RHO * WIDTH * THICK * R**4))
    spin = 1e-3 * w_ref * 6 / math.sqrt(5)  # 0.1 % of the n = 2 in-plane frequency
    rotating = _pairs(m, spin * g_r, k, l_gen, 4)
    space = _pairs(m, spin * (g_r - 2 * m @ l_gen), k, l_gen, 4)
    for n in (2, 3, 4):
        bryan = 2 * n / (n**2 + 1)
        for in_plane in (True, False):
            fwd, bwd = _branch(rotating, n, in_plane), _branch(rotating, -n, in_plane)
            half_split = (bwd - fwd) / 2  # the forward wave is the lower one
            if in_plane:
                # The closed form is the inextensional thin ring: ~(t/R)^2 n^2 = 1.4e-3 at
                # n = 4 plus the 48-gon's (n pi / 48)^2 / 6 = 1e-3 (8e-5, 4e-4, 9e-4 seen).
                assert half_split == pytest.approx(bryan * spin, rel=5e-3)
            else:
                assert abs(half_split) < 0.01 * spin  # section rotary inertia only (2e-4)
            # Space frame: the same waves, each shifted by n W (travelling with the ring);
            # to first order (the second order, (W / w) n ~ 3e-3 here, is left out).
            assert _branch(space, n, in_plane) - fwd == pytest.approx(n * spin, rel=0.01)
            assert bwd - _branch(space, -n, in_plane) == pytest.approx(n * spin, rel=0.01)


def test_generator_is_the_log_of_the_one_element_turn():
    """exp(dtheta L) = P off the Nyquist diameter; L skew, commuting with M, K and G_r."""
    import scipy.linalg

    nodes, k, m, l_gen, g_r = _free_ring(24)
    p = shift_operator(nodes, 24).toarray()
    lam, vec = np.linalg.eig(p)
    resolved = vec[:, np.abs(lam + 1) > 1e-6]
    turn = scipy.linalg.expm(2 * np.pi / 24 * l_gen)
    assert np.abs((turn - p) @ resolved).max() < 1e-12
    assert np.abs(l_gen + l_gen.T).max() < 1e-12 * np.abs(l_gen).max()
    for x in (m, k, g_r):
        assert np.abs(x @ l_gen - l_gen @ x).max() < 1e-12 * np.abs(x @ l_gen).max()
    assert np.abs(g_r + g_r.T).max() < 1e-12 * np.abs(g_r).max()


def test_space_fixed_ring_in_the_carrier_frame_shifts_each_wave_exactly():
    """A ring at rest in space seen from a frame turning at W_c (the planetary arrangement):
    G = 2 W_c M L, K2 = W_c^2 M L^2 shift every n-diameter wave by -n W_c exactly."""
    import scipy.linalg

    nodes, k, m, l_gen, _ = _free_ring(24)
    w_c = 300.0
    rest = np.sqrt(np.clip(scipy.linalg.eigh(k, m, eigvals_only=True), 0, None))
    frame = _pairs(m, 2 * w_c * m @ l_gen, k + w_c**2 * m @ l_gen @ l_gen, l_gen, 4)
    for n in (2, 3, 4):
        for in_plane in (True, False):
            fwd, bwd = _branch(frame, n, in_plane), _branch(frame, -n, in_plane)
            assert abs((bwd - fwd) / 2 - n * w_c) < 1e-9 * bwd
            assert np.min(np.abs(rest - (bwd + fwd) / 2)) < 1e-9 * bwd


def _planetary(gear_set):
    return derive(gear_set, **{
        "operating.fixed_member": "ring", "operating.input_member": "sun",
        "ring.support.torsional": 1e7, "carrier.support.torsional": 1e7,
    })


def _complex_hz(model, speed):
    n = model.dofs.size
    minv = np.linalg.inv(model.M)
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-minv @ model.K_speed(speed), -minv @ model.G(speed)]])
    f = np.sort(np.abs(np.linalg.eigvals(a).imag)) / (2 * np.pi)
    return f[1::2]


def test_stiff_rim_planetary_tends_to_rigid_ring_planetary(example):
    """Planetary single-helical set, rim modulus x 1e6: the carrier-frame frequencies at
    several carrier speeds equal the rigid-ring planetary model's (rim's rigid-body mass)
    within 0.1 %; G1 skew and K2 symmetric."""
    single = _planetary(derive(example, kind="single-helical"))
    elastic = build_model(with_rim_modulus(single, 206e9 * 1e6))
    ring = elastic.ring
    m = ring.rigid_motions.T @ (ring.T.T @ ring.M_full @ ring.T) @ ring.rigid_motions
    rigid = build_model(derive(single, **{
        "ring.mass": m[0, 0], "ring.diametral_inertia": m[3, 3], "ring.polar_inertia": m[5, 5],
    }))
    g1, k2 = elastic.G1, elastic.K2
    assert np.abs(g1 + g1.T).max() <= 1e-12 * np.abs(g1).max()
    assert np.abs(k2 - k2.T).max() <= 1e-12 * np.abs(k2).max()
    at_rest = _complex_hz(rigid, 0.0)[1:31]
    for speed in (1000.0, 2000.0):
        fe, fr = _complex_hz(elastic, speed)[1:31], _complex_hz(rigid, speed)[1:31]
        assert np.max(np.abs(fr / at_rest - 1)) > 0.005  # the speed matters ...
        assert np.max(np.abs(fe / fr - 1)) < 0.001  # ... and the limits agree


@pytest.fixture(scope="module")
def thin_planetary():
    from herringbone.config import load_gear_set

    return load_gear_set("example:sondkar2012_thin_ring_planetary")


def test_thin_ring_planetary_campbell_keeps_families(thin_planetary):
    """The bundled planetary elastic ring: the supports averaged round the rim keep the cyclic
    symmetry, so the modes keep the three families (no `mixed`), and the Campbell sweep runs
    with the carrier-frame terms moving the frequencies."""
    from herringbone.analysis.campbell import campbell
    from herringbone.analysis.modal import modal_analysis

    model = build_model(thin_planetary)
    assert model.turning_carrier and model.ring is not None
    modes = modal_analysis(model)
    families = set(modes.family[modes.elastic])
    assert families == {"rotational-axial", "translational-tilting", "planet"}  # no "mixed"
    result = campbell(model, np.array([0.0, 1000.0]), max_frequency_hz=3000.0, modal=modes)
    f0, f1 = np.sort(result.frequency_hz[0]), np.sort(result.frequency_hz[1])
    assert np.max(np.abs(f1[: f0.size] / f0 - 1)) > 1e-3
    # The support-pass ripple left out: 8 point supports on 48 nodes, sqrt(48 / 8 - 1).
    assert model.ring.support_ripple() == pytest.approx(math.sqrt(5.0), rel=1e-9)
    # Rim-dominated pairs split as the free ring's waves: the forward one (travelling with
    # the carrier) falls, the backward one rises, by about n W_c each (first order, in the
    # modal basis below 9 kHz; n the wave's mean nodal diameter, the closed form's -+ n W_c).
    ring, idx = model.ring, model.dofs.member("ring")
    keep = modes.elastic & (modes.frequency_hz < 9000.0)
    phi, w0 = modes.shapes[:, keep], 2 * np.pi * modes.frequency_hz[keep]
    speed = 5.0  # input rad/s
    w_c = model.kinematics.carrier * speed
    size = w0.size
    a = np.block([[np.zeros((size, size)), np.eye(size)],
                  [-(np.diag(w0**2) + speed**2 * phi.T @ model.K2 @ phi),
                   -speed * phi.T @ model.G1 @ phi]])
    lam, vec = np.linalg.eig(a)
    checked = 0
    for j in np.flatnonzero(lam.imag > 0):
        x = phi @ vec[:size, j]
        u = ring.T @ x[idx]
        rim_share = np.real(u.conj() @ ring.M_full @ u) / np.real(x.conj() @ model.M @ x)
        n = np.real(-1j * (u.conj() @ ring.M_full @ (ring.generator @ u))
                    / (u.conj() @ ring.M_full @ u))
        if rim_share > 0.95 and abs(n) > 1.5 and lam[j].imag < 2 * np.pi * 6000:
            shift = (lam[j].imag - w0[np.argmin(np.abs(w0 - lam[j].imag))]) / w_c
            assert np.sign(shift) == -np.sign(n) and abs(shift + n) < 0.05 * abs(n)
            checked += 1
    assert checked >= 4


def test_axisymmetric_supports_turning_carrier_at_rest_equals_held(example):
    """Supports at every rim node (an axisymmetric foundation): their average is exact, so at
    W = 0 the planetary elastic model has the held-carrier model's K and M exactly."""
    held = derive(with_rim_modulus(derive(example, kind="single-helical"), 206e9), **{
        "ring.elastic.supports.count": 48, "ring.support.torsional": 1e7,
        "carrier.support.torsional": 1e7, "ring.elastic.reduction": "none"})
    turning = _planetary(held)
    a, b = build_model(held), build_model(turning)
    assert b.turning_carrier and not a.turning_carrier
    assert np.abs(a.K - b.K).max() <= 1e-9 * np.abs(a.K).max()
    assert np.abs(a.M - b.M).max() <= 1e-12 * np.abs(a.M).max()
    assert np.array_equal(b.K_speed(0.0), b.K) and not np.any(b.G(0.0))


@pytest.mark.slow
def test_turning_carrier_craig_bampton_converges(capsys):
    """The planetary elastic ring, reduced with its averaged supports: the system frequencies
    below 3 kHz approach the full finite-element model's as the mode limit rises, within
    0.1 % at 20 kHz (5 % if the reduction left the supports out)."""
    import json

    from herringbone.cli import main

    assert main(["ring", "example:sondkar2012_thin_ring_planetary", "--limits", "10000,20000",
                 "--max-frequency", "3000", "--format", "json"]) == 0
    limits = json.loads(capsys.readouterr().out)["limits"]
    assert limits[1]["max_error"] < limits[0]["max_error"]
    assert limits[1]["max_error"] < 1e-3
