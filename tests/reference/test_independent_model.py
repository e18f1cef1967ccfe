"""herringbone's model against a second implementation written independently (same inputs).

``independent_model.py`` assembles M, K, G and V from the model statement (docs/model.md) in
its own DOF order. Only quantities that do not depend on the order are compared: traces, all
natural frequencies, state-space eigenvalues with gyroscopics and damping, eigenvalues of the
mesh-space operator, and strain energies summed over each degenerate eigenspace.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

import herringbone as hb
from tests.reference.independent_model import build_reference, eigenvalues, state_eigenvalues

# Eigenvalues of symmetric pencils here carry a relative error of order eps * cond ~ 1e-12;
# 1e-8 leaves four decades for round-off and still catches any modelling difference.
RTOL = 1e-8
RPM = 2 * math.pi / 60


def _variant(name: str, **changes) -> dict:
    data = hb.load_gear_set(name).model_dump()
    for path, value in changes.items():
        node = data
        *head, last = path.split("__")
        for key in head:
            node = node[key]
        node[last] = value
    return data


def _unequal_angles():
    """Unequal spacing that can be assembled: multiples of 360 deg / (Z_s + Z_r) = 172 teeth."""
    return [math.radians(k * 360 / 172) for k in (0, 41, 88, 129)]


CASES = {
    "sondkar2012": "example:sondkar2012",
    "single-helical": _variant("example:sondkar2012", kind="single-helical"),
    "n3": "example:sondkar2012_n3",
    "n4": "example:sondkar2012_n4",
    "n5": "example:sondkar2012_n5",
    "floating-sun": "example:sondkar2012_floating_sun",
    "unequal-spacing": _variant("example:sondkar2012", planets__angles=_unequal_angles()),
    "single-unequal": _variant(
        "example:sondkar2012", kind="single-helical", planets__angles=_unequal_angles()
    ),
    "base-tangent": _variant("example:sondkar2012", lever_arm="base_tangent"),
    "cw-anisotropic": _variant(
        "example:sondkar2012", operating__direction="cw", planet__bearing__tangential=3e8
    ),
    "phasing-inphase": "example:sondkar2012_inphase",
    "phasing-counterphase": "example:sondkar2012_counterphase",
    "spur": _variant("example:sondkar2012", kind="spur", teeth__helix_angle=0.0),
    "rigid-carrier": _variant("example:sondkar2012", carrier__rigid=True),
    "derived-masses": _variant("example:sondkar2012", sun__mass=None, planet__mass=None),
    "given-inertias": _variant(
        "example:sondkar2012",
        sun__polar_inertia=0.02,
        sun__diametral_inertia=0.012,
        ring__polar_inertia=0.2,
        ring__diametral_inertia=0.11,
        planet__polar_inertia=0.0045,
        planet__diametral_inertia=0.0031,
    ),
}


def _load(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # arrangement notes (torsionally free output)
        gear_set = hb.load_gear_set(CASES[case])
        return gear_set, hb.build_model(gear_set), build_reference(gear_set)


@pytest.fixture(scope="module", params=sorted(CASES))
def pair(request):
    return _load(request.param)


def _rigid_count(w2):
    return int(np.sum(np.abs(w2) < 1e-9 * np.max(np.abs(w2))))


def test_traces_agree(pair):
    _, model, ref = pair
    assert model.M.shape == ref.M.shape
    np.testing.assert_allclose(np.trace(ref.M), np.trace(model.M), rtol=1e-12)
    np.testing.assert_allclose(np.trace(ref.K), np.trace(model.K), rtol=1e-12)
    np.testing.assert_allclose(np.trace(ref.K_mesh), np.trace(model.K_mesh), rtol=1e-12)


def test_all_natural_frequencies_agree(pair):
    _, model, ref = pair
    w2_ref, _ = eigenvalues(ref.M, ref.K)
    w2_pkg, _ = eigenvalues(model.M, model.K)
    n_rigid = _rigid_count(w2_ref)
    assert n_rigid == _rigid_count(w2_pkg)
    # round-off of a symmetric eigensolver is absolute, ~ n eps max|w^2|: it matters only
    # for the stiff-carrier case (max w^2 / min w^2 ~ 3e8); elsewhere RTOL rules
    atol = 100 * np.finfo(float).eps * w2_pkg.max()
    np.testing.assert_allclose(w2_ref[n_rigid:], w2_pkg[n_rigid:], rtol=RTOL, atol=atol)
    # the mass matrix on its own, too (catches compensating errors in M and K)
    m_ref, m_pkg = np.linalg.eigvalsh(ref.M), np.linalg.eigvalsh(model.M)
    np.testing.assert_allclose(m_ref, m_pkg, rtol=RTOL, atol=RTOL * m_pkg.max())


def test_mesh_operator_spectrum_agrees(pair):
    """Eigenvalues of ``diag(sqrt k) V M^-1 V^T diag(sqrt k)``: V and k against M, order-free."""
    _, model, ref = pair
    np.testing.assert_allclose(np.sort(ref.k), np.sort(model.meshes.stiffness), rtol=1e-14)

    def spectrum(V, k, M):
        S = np.sqrt(k)[:, None] * V
        return np.linalg.eigvalsh(S @ np.linalg.solve(M, S.T))

    np.testing.assert_allclose(
        spectrum(ref.V, ref.k, ref.M),
        spectrum(model.V, model.meshes.stiffness, model.M),
        rtol=RTOL,
    )


def test_mesh_directions_agree(pair):
    """Unit tooth normals (direction of the force on the planet), mesh by mesh, by label."""
    _, model, ref = pair
    pkg = dict(zip(model.meshes.labels, model.meshes.normal, strict=True))
    assert sorted(pkg) == sorted(ref.labels)
    for label, normal in zip(ref.labels, ref.normal, strict=True):
        np.testing.assert_allclose(normal, pkg[label], atol=1e-14, err_msg=label)


def test_rigid_body_modes_carry_no_mesh_deflection(pair):
    _, model, ref = pair
    for M, K, V in ((ref.M, ref.K, ref.V), (model.M, model.K, model.V)):
        w2, Q = eigenvalues(M, K)
        n_rigid = _rigid_count(w2)
        assert n_rigid == 1  # the gear train turning (sun and ring torsionally free)
        deflection = np.abs(V @ Q[:, :n_rigid]).max() / np.abs(V @ Q).max()
        assert deflection < 1e-7


def _clusters(w2, n_rigid):
    """Index groups of (numerically) equal eigenvalues, elastic modes only; list of arrays."""
    groups, start = [], n_rigid
    for i in range(n_rigid + 1, len(w2) + 1):
        if i == len(w2) or w2[i] - w2[i - 1] > 1e-7 * w2[i]:
            groups.append(np.arange(start, i))
            start = i
    return groups


def _shares(M, K, K_parts):
    w2, Q = eigenvalues(M, K)
    n_rigid = _rigid_count(w2)
    out = []
    for group in _clusters(w2, n_rigid):
        q = Q[:, group]
        out.append([np.trace(q.T @ part @ q) / np.trace(q.T @ K @ q) for part in K_parts])
    return w2, n_rigid, np.array(out)


@pytest.mark.parametrize("case", ["sondkar2012", "single-unequal", "base-tangent"])
def test_mesh_strain_energy_per_eigenspace(case):
    """Mesh share of strain energy over each degenerate eigenspace (basis-free).

    The share of an eigenspace is ``tr(Q^T K_part Q) / tr(Q^T K Q)`` over its mass-normalised
    modes, the mean of its modes' shares, whatever basis of the eigenspace a solver returns.

    Split by sun-planet / ring-planet and left / right side; the package's own modal
    energies (``modal_analysis``) are checked against the reference as well.
    """
    gear_set, model, ref = _load(case)
    sides = ("L", "R") if gear_set.kind == "double-helical" else ("",)
    # reference parts: rows ordered planet, side, (sp, rp)
    kinds = np.array(["sp", "rp"] * (len(ref.k) // 2))
    side_of = np.repeat(np.tile(np.array(sides), gear_set.planets.count), 2)
    pkg_side = model.meshes.side if sides != ("",) else np.full(len(model.meshes.kind), "")
    parts_ref, parts_pkg = [], []
    for kind in ("sp", "rp"):
        for side in sides:
            sel = (kinds == kind) & (side_of == side)
            parts_ref.append(ref.V[sel].T @ np.diag(ref.k[sel]) @ ref.V[sel])
            sel_p = (model.meshes.kind == kind) & (pkg_side == side)
            V, k = model.V[sel_p], model.meshes.stiffness[sel_p]
            parts_pkg.append(V.T @ np.diag(k) @ V)
    _, _, s_ref = _shares(ref.M, ref.K, parts_ref)
    w2, n_rigid, s_pkg = _shares(model.M, model.K, parts_pkg)
    assert s_ref.shape == s_pkg.shape
    np.testing.assert_allclose(s_ref, s_pkg, atol=1e-8)
    assert s_ref.sum(axis=1).max() > 0.3  # some modes are mesh-dominated: the check has teeth
    # the package's reported modal analysis: frequencies, and the energy in category "mesh"
    # averaged per eigenspace
    dataset = hb.modal_analysis(model).dataset
    w2_ref, _ = eigenvalues(ref.M, ref.K)
    omega = dataset["omega"].values
    np.testing.assert_allclose(omega[n_rigid:] ** 2, w2_ref[n_rigid:], rtol=RTOL)
    energy = dataset["energy"].sel(category="mesh").values
    groups = _clusters(np.sort(w2), n_rigid)
    reported = np.array([energy[g].mean() for g in groups])
    np.testing.assert_allclose(reported, s_ref.sum(axis=1), atol=1e-7)


@pytest.mark.parametrize("case", ["sondkar2012", "single-helical", "n5"])
def test_gyroscopic_state_eigenvalues(case):
    """State matrix with C = a K + b M and G at 6000 rpm of the sun: all eigenvalues agree."""
    gear_set, model, ref = _load(case)
    speed = 6000 * RPM
    a, b = gear_set.damping.stiffness_coefficient, gear_set.damping.mass_coefficient
    lam_ref = state_eigenvalues(ref.M, ref.K, a * ref.K + b * ref.M + speed * ref.G)
    lam_pkg = state_eigenvalues(model.M, model.K, a * model.K + b * model.M + model.G(speed))
    assert np.abs(ref.G + ref.G.T).max() == 0.0
    # gyroscopics are really in play: they move the frequencies by far more than the tolerance
    lam_still = state_eigenvalues(ref.M, ref.K, a * ref.K + b * ref.M)

    def elastic(lam):
        # the rigid-body mode gives lambda = 0 and -b (C = a K + b M), both set by round-off
        rigid = (np.abs(lam) < 1.0) | (np.abs(lam + b) < 1e-5 * b)
        assert rigid.sum() == 2
        return np.sort_complex(lam[~rigid])

    lam_ref, lam_pkg, lam_still = (elastic(x) for x in (lam_ref, lam_pkg, lam_still))
    shift = np.abs(np.sort(lam_ref.imag) - np.sort(lam_still.imag)) / np.abs(lam_still)
    assert shift.max() > 1e-4
    # pair them one to one by least total distance (order-free; heavily damped pairs are
    # nearly real conjugates, so nearest neighbours alone can pick the same one twice)
    rows, cols = linear_sum_assignment(np.abs(lam_ref[:, None] - lam_pkg[None, :]))
    np.testing.assert_allclose(lam_ref[rows], lam_pkg[cols], rtol=RTOL)
