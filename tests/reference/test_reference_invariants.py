"""The independent reference model against the model statement itself (docs/model.md sec. 10).

These checks do not use herringbone's model: they make sure the second implementation that
``test_independent_model.py`` compares against satisfies the invariants on its own, so that an
agreement between the two is not an agreement on a shared mistake.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import herringbone as hb
from herringbone.geometry import compute_geometry
from tests.reference.independent_model import ROT, TRA, build_reference, eigenvalues
from tests.reference.test_independent_model import CASES


def _ref(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gear_set = hb.load_gear_set(CASES[case])
    return gear_set, build_reference(gear_set)


def _rigid_motion(ref, theta, u0=None):
    """Whole set moving as one rigid body: rotation vector ``theta``, translation ``u0``."""
    q = np.zeros(ref.M.shape[0])
    u0 = np.zeros(3) if u0 is None else u0
    for key, start in ref.node.items():
        q[start + TRA] = u0 + np.cross(theta, ref.position[key])
        q[start + ROT] = theta
    return q


@pytest.mark.parametrize("case", ["sondkar2012", "single-unequal", "n5"])
def test_matrix_properties(case):
    _, ref = _ref(case)
    assert np.allclose(ref.M, ref.M.T, rtol=0, atol=0)
    assert np.allclose(ref.K, ref.K.T, rtol=0, atol=1e-6 * np.abs(ref.K).max())
    assert np.abs(ref.G + ref.G.T).max() == 0.0
    assert np.linalg.eigvalsh(ref.M).min() > 0
    k_eig = np.linalg.eigvalsh((ref.K + ref.K.T) / 2)
    assert k_eig.min() > -1e-9 * k_eig.max()
    np.testing.assert_allclose(np.linalg.norm(ref.normal, axis=1), 1.0, rtol=1e-14)


@pytest.mark.parametrize("case", ["sondkar2012", "single-unequal", "base-tangent"])
def test_mesh_rows_annihilate_rigid_motions(case):
    gear_set, ref = _ref(case)
    scale = np.abs(ref.V).max() * 1e-3  # 1 mrad / 1 mm of motion
    for motion in (
        _rigid_motion(ref, np.zeros(3), np.array([1e-3, 0, 0])),
        _rigid_motion(ref, np.zeros(3), np.array([0, 1e-3, 0])),
        _rigid_motion(ref, np.zeros(3), np.array([0, 0, 1e-3])),
        _rigid_motion(ref, np.array([0, 0, 1e-3])),
    ):
        assert np.abs(ref.V @ motion).max() < 1e-12 * scale
    # the gear train turning, carrier held: planets -rb_s/rb_p, ring -rb_s/rb_r
    geo = compute_geometry(gear_set)
    train = np.zeros(ref.M.shape[0])
    for (mem, _), start in ref.node.items():
        ratio = {"sun": 1.0, "carrier": 0.0, "ring": -geo.rb_sun / geo.rb_ring}.get(
            mem, -geo.rb_sun / geo.rb_planet
        )
        train[start + ROT[2]] = 1e-3 * ratio
    assert np.abs(ref.V @ train).max() < 1e-12 * scale
    # rigid tilts: free with pitch-point lever arms, not with base-tangent ones (docs/model.md 3)
    tilt = np.abs(ref.V @ _rigid_motion(ref, np.array([1e-3, 0, 0]))).max()
    if gear_set.lever_arm == "pitch":
        assert tilt < 1e-12 * scale
    else:
        assert tilt > 1e-3 * scale


def test_family_counts_and_planet_modes():
    """N = 4, double-helical: 36 pairs and 54 single frequencies (36 rotational-axial and 18
    counter-phased planet modes); the planet modes are those of one planet with sun, ring and
    carrier clamped."""
    _, ref = _ref("sondkar2012")
    w2, _ = eigenvalues(ref.M, ref.K)
    w2 = w2[1:]  # the rigid gear-train mode
    # true pairs agree to round-off (< 1e-12); some high planet-local modes of different
    # families come within 1e-9 of each other without being degenerate
    close = np.diff(w2) < 1e-11 * w2[1:]
    n_pairs = int(close.sum())
    assert n_pairs == 36 and not np.any(close[1:] & close[:-1])  # no triples
    planet = np.arange(ref.node[("planet1", "M")], ref.node[("planet1", "R")] + 6)
    clamped, _ = eigenvalues(ref.M[np.ix_(planet, planet)], ref.K[np.ix_(planet, planet)])
    assert len(clamped) == 18
    nearest = np.abs(w2[:, None] - clamped[None, :]).min(axis=0) / clamped
    assert nearest.max() < 1e-9


def test_free_set_stores_no_energy_in_rigid_motions():
    """Supports removed but the carrier's torsional one (a held carrier must be held): beams,
    bearings and meshes together resist none of the three rigid translations and two tilts
    of the whole set nor the gear-train motion (pitch lever arms). K has two zero eigenvalues
    more: with no tilting support, sun, ring and carrier can tilt against each other while
    the planets spin so that no mesh deflects (the helix couples tilt to planet spin; 10
    tilt and spin coordinates against 8 mesh rows per side), in the reference and in the
    package alike. (A single-sided set, 4 mesh rows per central member, has many more.)"""
    free = {"radial": 0.0, "axial": 0.0, "tilting": 0.0, "torsional": 0.0}
    data = hb.load_gear_set("example:sondkar2012").model_dump()
    for member in ("sun", "ring", "carrier"):
        data[member]["support"] = dict(free)
    data["carrier"]["support"]["torsional"] = 1e9
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gear_set = hb.load_gear_set(data)
        model = hb.build_model(gear_set)
    ref = build_reference(gear_set)
    geo = compute_geometry(gear_set)
    motions = [_rigid_motion(ref, np.zeros(3), u) for u in 1e-3 * np.eye(3)]
    motions += [_rigid_motion(ref, t) for t in 1e-3 * np.eye(3)[:2]]
    train = np.zeros(ref.M.shape[0])
    for (mem, _), start in ref.node.items():
        ratio = {"sun": 1.0, "carrier": 0.0, "ring": -geo.rb_sun / geo.rb_ring}.get(
            mem, -geo.rb_sun / geo.rb_planet
        )
        train[start + ROT[2]] = 1e-3 * ratio
    scale = np.abs(ref.K).max() * 1e-3
    for q in [*motions, train]:
        assert np.abs(ref.K @ q).max() < 1e-10 * scale
    for M, K in ((ref.M, ref.K), (model.M, model.K)):
        w2, _ = eigenvalues(M, K)
        assert np.sum(np.abs(w2) < 1e-9 * w2.max()) == 8
