"""The blocked modal products against the plain per-frequency modal sum (issue 15).

``modal_solve`` runs the frequencies in blocks, prunes the modes the selection rules forbid,
folds ``1 / d`` into a real product and caches the per-model constants on the modal result.
The reference here is the textbook formula written out per frequency and harmonic over
every elastic mode: ``eta_v = P_v / (w_v^2 - W^2 + 2 i zeta_v w_v W)``, ``q = Q eta``.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from herringbone.analysis import response
from herringbone.analysis.excitation import transmission_error
from herringbone.analysis.modal import modal_analysis
from herringbone.analysis.response import modal_solve
from herringbone.model.assembly import build_model
from tests.conftest import variant

# Pruned modes carry modal forces below PRUNE_RTOL (1e-13) of the largest; amplified at their
# own resonances that is up to a few 1e-12 of a harmonic's largest response (3e-12 seen on
# the element rows, 5e-13 on the meshes, sweep points on the resonances);
# the real (A, B) product itself rounds like the complex division (a few 1e-16 per term).
RTOL = 1e-11


def reference(model, modes, f, harmonics, E, rows=None):
    """Per-frequency complex modal sum over all elastic modes (no pruning, no blocks)."""
    keep = modes.elastic
    q = modes.shapes[:, keep]
    omega = modes.dataset["omega"].values[keep]
    zeta = model.modal_damping_ratio(omega)
    deflection = np.empty((f.size, len(harmonics), model.V.shape[0]), dtype=complex)
    extra = np.empty((f.size, len(harmonics), 0 if rows is None else rows.shape[0]),
                     dtype=complex)
    for i, order in enumerate(harmonics):
        modal_force = q.T @ (model.V.T @ (model.meshes.stiffness * E[i]))
        for n, fn in enumerate(f):
            big_w = 2 * np.pi * order * fn
            eta = modal_force / (omega**2 - big_w**2 + 2j * zeta * omega * big_w)
            dof = q @ eta
            deflection[n, i] = model.V @ dof - E[i]
            if rows is not None:
                extra[n, i] = rows @ dof
    return deflection, extra


def _close(got, want):
    """Each harmonic against its own largest value (forbidden rows are round-off)."""
    assert got.shape == want.shape
    for i in range(want.shape[1]):
        scale = np.abs(want[:, i]).max()
        assert np.abs(got[:, i] - want[:, i]).max() <= RTOL * scale


def _sweep(modes, n):
    """``n`` points over the first resonances, the static point and exact mode frequencies."""
    f = modes.frequency_hz[modes.elastic]
    return np.concatenate([[0.0], f[:5], np.linspace(10.0, 1.2 * f[20], n - 6)])


@pytest.mark.parametrize("block", [1, 7, 256])
def test_blocked_modal_sum_equals_per_frequency_formula(sondkar_model, sondkar_modes,
                                                        monkeypatch, block):
    """With and without element rows; blocks of 1, 7 (uneven split) and one block."""
    monkeypatch.setattr(response, "FREQUENCY_BLOCK", block)
    model, modes = sondkar_model, sondkar_modes
    te = transmission_error(model)
    rows = model.element_operator(model.element_springs())
    f = _sweep(modes, 40)
    want_d, want_x = reference(model, modes, f, te.harmonics, te.amplitudes, rows)
    got_d, got_x = modal_solve(model, modes, f, te.harmonics, te.amplitudes, rows)
    _close(got_d, want_d)
    _close(got_x, want_x)
    alone_d, alone_x = modal_solve(model, modes, f, te.harmonics, te.amplitudes)
    _close(alone_d, want_d)
    assert alone_x.shape == (f.size, te.harmonics.size, 0)


def test_block_size_changes_only_round_off(sondkar_model, sondkar_modes, monkeypatch):
    """Blocks of any size give one whole product's numbers: the same sums row by row (no
    block is a single row, which BLAS would take as a matrix-vector product). Bit-equal in
    practice; the BLAS kernel may round a few edge columns differently with the number of
    rows, so the bound is a few ulp of each harmonic's largest value."""
    model, modes = sondkar_model, sondkar_modes
    te = transmission_error(model)
    rows = model.element_operator(model.element_springs())
    f = _sweep(modes, 53)
    monkeypatch.setattr(response, "FREQUENCY_BLOCK", 10_000)
    whole = modal_solve(model, modes, f, te.harmonics, te.amplitudes, rows)
    monkeypatch.setattr(response, "FREQUENCY_BLOCK", 13)
    blocked = modal_solve(model, modes, f, te.harmonics, te.amplitudes, rows)
    for a, b in zip(whole, blocked, strict=True):
        scale = np.abs(a).max(axis=(0, 2))  # per harmonic
        assert (np.abs(a - b).max(axis=(0, 2)) <= 1e-15 * scale).all()


def test_cached_constants_follow_the_model(sondkar_modes):
    """The constants cached on a modal result are not reused for another model (here the
    same shapes with modal damping, so only the damping ratios differ), nor pickled."""
    light = build_model(variant())
    heavy = build_model(variant({"damping": {"model": "modal", "ratio": 0.05}}))
    modes = modal_analysis(light)
    te = transmission_error(light)
    f = _sweep(modes, 12)
    first = modal_solve(light, modes, f, te.harmonics, te.amplitudes)[0]
    other = modal_solve(heavy, modes, f, te.harmonics, te.amplitudes)[0]
    _close(other, reference(heavy, modes, f, te.harmonics, te.amplitudes)[0])
    assert np.abs(other - first).max() > 0.1 * np.abs(first).max()
    again = modal_solve(light, modes, f, te.harmonics, te.amplitudes)[0]
    np.testing.assert_array_equal(again, first)
    # The cache (a weak reference) is dropped on pickling, and rebuilt for the copies.
    model_copy, modes_copy = pickle.loads(pickle.dumps((light, modes)))
    copied = modal_solve(model_copy, modes_copy, f, te.harmonics, te.amplitudes)[0]
    np.testing.assert_array_equal(copied, first)


def test_out_buffer_receives_the_deflections(sondkar_model, sondkar_modes):
    """``out`` (harmonic, frequency, mesh) is written in place and returned as the view."""
    model, modes = sondkar_model, sondkar_modes
    te = transmission_error(model)
    f = _sweep(modes, 9)
    plain, _ = modal_solve(model, modes, f, te.harmonics, te.amplitudes)
    out = np.full((te.harmonics.size, f.size, model.V.shape[0]), np.nan, dtype=complex)
    into, _ = modal_solve(model, modes, f, te.harmonics, te.amplitudes, out=out)
    assert np.shares_memory(into, out)
    np.testing.assert_array_equal(into, plain)
    np.testing.assert_array_equal(out.transpose(1, 0, 2), plain)
    with pytest.raises(ValueError, match="C-contiguous complex array of shape"):
        modal_solve(model, modes, f, te.harmonics, te.amplitudes, out=out[:, :-1])
