"""Campbell continuation in speed against the per-speed block solve and the full state space."""

from __future__ import annotations

import numpy as np
import pytest

import herringbone.analysis.campbell_continuation as cont
from herringbone.analysis.campbell import campbell
from herringbone.analysis.campbell_sweep import block_sweep
from herringbone.analysis.complex_modes import ModalBasis, complex_modes
from herringbone.errors import ConfigError
from herringbone.model.assembly import build_model
from tests.carrier.test_frame_terms import SPUR_FLUTTER
from tests.conftest import variant

SPEEDS = np.linspace(0.0, 20_000.0, 41)
LABELS = ("direction", "family", "symmetry", "rest_mode", "block")


@pytest.fixture(scope="module")
def planetary():
    return build_model(variant(base="example:sondkar2012_planetary"))


@pytest.fixture(scope="module", params=["fixed", "turning"])
def pair(request, sondkar_model, sondkar_modes, planetary):
    """(model, continuation result, full result) for the held and the turning carrier."""
    model, modal = (sondkar_model, sondkar_modes) if request.param == "fixed" else (
        planetary, None)
    if modal is None:
        from herringbone.analysis.modal import modes_of

        modal = modes_of(model, None)
    a = campbell(model, SPEEDS, modal=modal, method="continuation").dataset
    b = campbell(model, SPEEDS, modal=modal, method="full").dataset
    return model, a, b


def _separated(f: np.ndarray, block: np.ndarray, rtol: float) -> np.ndarray:
    """Branches with no partner of their block within ``rtol`` (relative) all along."""
    rel = (np.abs(f[:, :, None] - f[:, None, :]) / f[:, :, None]).max(axis=0)
    same = block[:, None] == block[None, :]
    np.fill_diagonal(same, False)
    return ~((rel < rtol) & same).any(axis=1)


def test_continuation_equals_the_per_speed_solve(pair):
    """Same eigenvalues at every speed (1e-10); the same branches to 1e-8 wherever the
    reference's MAC tracking is well defined. Within near-degenerate pairs (never more than
    1e-5 apart, relative: mistuned and weakly split pairs) the per-speed vectors are round-off,
    and the reference may swap the two branches between speeds; there the continued branches
    follow their own slopes at least as well as the reference does."""
    _, a, b = pair
    fa, fb = a["frequency_hz"].values, b["frequency_hz"].values
    block = b["block"].values
    for k in np.unique(block):
        sa, sb = np.sort(fa[:, block == k], axis=1), np.sort(fb[:, block == k], axis=1)
        np.testing.assert_allclose(sa, sb, rtol=1e-10, atol=0)
    ok = _separated(fb, block, 1e-5)
    assert ok.sum() > ok.size / 2
    np.testing.assert_allclose(fa[:, ok], fb[:, ok], rtol=1e-8, atol=0)
    np.testing.assert_allclose(fa, fb, rtol=1e-5, atol=0)  # the others: within their pair
    sl_a, sl_b = a["slope_hz_per_rpm"].values, b["slope_hz_per_rpm"].values
    scale = np.abs(sl_b).max()
    assert np.abs(sl_a[:, ok] - sl_b[:, ok]).max() < 1e-8 * scale

    def kink(f, slope):  # trapezoidal miss of each branch against its own slope
        pred = 0.5 * (slope[1:] + slope[:-1]) * np.diff(SPEEDS)[:, None]
        return np.abs(np.diff(f, axis=0) - pred).max(axis=0)

    rest = ~ok
    if rest.any():
        assert kink(fa, sl_a)[rest].max() <= kink(fb, sl_b)[rest].max() * (1 + 1e-6)
    for name in LABELS:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    np.testing.assert_allclose(a["tilting_fraction"].values, b["tilting_fraction"].values,
                               rtol=1e-12)


def test_continuation_equals_the_full_state_space_solve(pair):
    """Independent reference: ``scipy.linalg.eig`` on the full physical state matrix."""
    model, a, _ = pair
    sign = 1.0 if model.gear_set.operating.direction == "ccw" else -1.0
    f = a["frequency_hz"].values
    for s in (7, 23, 40):
        ref = complex_modes(model, sign * SPEEDS[s] * 2 * np.pi / 60, basis="state")
        ref_f = np.sort(ref.frequency_hz[ref.positive])
        np.testing.assert_allclose(np.sort(f[s]), ref_f, rtol=1e-8)


def _synthetic(eps: float) -> ModalBasis:
    """Three modes, one block: a pair at 100 Hz split by the gyroscopic coupling 0-1 (its
    forward branch rises through the 104 Hz mode), the 104 Hz mode coupled by ``eps``."""
    basis = object.__new__(ModalBasis)
    basis.omega = 2 * np.pi * np.array([100.0, 100.0, 104.0])
    g = np.zeros((3, 3))
    g[0, 1], g[0, 2], g[1, 2] = 0.1, eps, eps / 2
    basis.g = g - g.T
    basis.k2 = np.zeros((3, 3))
    basis.c = np.zeros((3, 3))
    basis.blocks = [np.arange(3)]
    basis.turning = basis.damped = False
    return basis


@pytest.mark.parametrize("eps, crosses, clusters", [
    (0.0, True, False),  # exact crossing: the forward branch keeps its shape
    (1e-6, True, False),  # coupling too weak to turn the vectors within a step
    (1e-3, False, True),  # sharp veering: branches come close, the gap test solves it
    (1e-2, False, False),  # resolved veering: followed by the perturbation iterations
])
def test_crossing_and_veering(monkeypatch, eps, crosses, clusters):
    """Continuation = per-speed solve + tracking branch by branch, through a crossing and a
    veering, and both = the eigenvalues of the independent companion form
    ``[[0, I], [-Omega^2, -W g]]``."""
    calls = []
    assign = cont._assign
    monkeypatch.setattr(cont, "_assign", lambda *args: calls.append(1) or assign(*args))
    basis = _synthetic(eps)
    w = np.linspace(0.0, 1000.0, 101)
    a = cont.continuation_sweep(basis, 0, w)
    b = block_sweep(basis, 0, w)
    np.testing.assert_allclose(a["frequency"], b["frequency"], rtol=1e-12)
    np.testing.assert_allclose(a["slope"], b["slope"], rtol=1e-8, atol=1e-12)
    assert bool(calls) == clusters
    assert (a["frequency"][-1, 0] > 104.0) == crosses  # forward pair member, mode 0 at rest
    for s in (10, 57, 100):
        comp = np.block([[np.zeros((3, 3)), np.eye(3)],
                         [-np.diag(basis.omega**2), -w[s] * basis.g]])
        lam = np.linalg.eigvals(comp)
        ref = np.sort(lam.imag[lam.imag > 0]) / (2 * np.pi)
        np.testing.assert_allclose(np.sort(a["frequency"][s]), ref, rtol=1e-12)


def test_damped_and_divergent_fall_back_to_the_per_speed_solve(sondkar_model, sondkar_modes):
    basis = ModalBasis(sondkar_model, sondkar_modes, sondkar_model.damping_matrix(sondkar_modes))
    assert cont.continuation_sweep(basis, 0, np.array([0.0, 100.0])) is None
    # A turning carrier past its flutter onset (K(W) indefinite there): per-speed solve.
    model = build_model(variant(SPUR_FLUTTER))
    unstable = ModalBasis(model)
    w = np.array([0.0, 7000.0 / model.kinematics.carrier])  # carrier 7000 rad/s: unstable
    assert any(cont.continuation_sweep(unstable, i, w) is None
               for i in range(len(unstable.blocks)))
    r = campbell(sondkar_model, [0, 10_000], modal=sondkar_modes, damped=True)
    f = campbell(sondkar_model, [0, 10_000], modal=sondkar_modes, damped=True, method="full")
    np.testing.assert_array_equal(r.frequency_hz, f.frequency_hz)


def test_unknown_method(sondkar_model):
    with pytest.raises(ConfigError, match="method"):
        campbell(sondkar_model, [0, 1000], method="fast")


@pytest.mark.parametrize("max_iter", [0, 2])
def test_full_solve_fallback_keeps_the_branches(monkeypatch, planetary, max_iter):
    """Turning carrier, refinement cut short (0: every speed falls back to the full block
    solve; 2: speeds needing a third iteration do): the same branches as ``method="full"``
    (the fallback's vectors are assigned to the branches and continued from)."""
    monkeypatch.setattr(cont, "MAX_ITER", max_iter)
    calls = []
    solve = cont.solve_speed
    monkeypatch.setattr(cont, "solve_speed", lambda *a: calls.append(a[2]) or solve(*a))
    speeds = SPEEDS[::4]
    a = campbell(planetary, speeds).dataset
    blocks = len(np.unique(a["block"].values))
    fallbacks = len(calls) // blocks - 1  # the first speed is always a full solve
    assert fallbacks == speeds.size - 1 if max_iter == 0 else 0 < fallbacks < speeds.size - 1, (
        fallbacks, len(calls))
    b = campbell(planetary, speeds, method="full").dataset
    fa, fb, block = a["frequency_hz"].values, b["frequency_hz"].values, b["block"].values
    for k in np.unique(block):
        np.testing.assert_allclose(np.sort(fa[:, block == k], axis=1),
                                   np.sort(fb[:, block == k], axis=1), rtol=1e-10, atol=0)
    ok = _separated(fb, block, 1e-5)
    np.testing.assert_allclose(fa[:, ok], fb[:, ok], rtol=1e-8, atol=0)
    sl_a, sl_b = a["slope_hz_per_rpm"].values, b["slope_hz_per_rpm"].values
    assert np.abs(sl_a[:, ok] - sl_b[:, ok]).max() < 1e-8 * np.abs(sl_b).max()
