"""``modal_solve`` against the plain per-frequency modal formula, written here.

``eta_v = P_v / (w_v^2 - W^2 + 2 i zeta_v w_v W)`` with ``P = Phi^T (k * E_l)`` over every
elastic mode (no pruning, no blocks, complex arithmetic), ``p = Phi eta - E_l`` and the
extra rows ``rows Q eta``.
"""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.excitation import transmission_error
from herringbone.analysis.response import FREQUENCY_BLOCK, modal_solve
from herringbone.model.element_layout import element_rows

# Both sum the same modes in double precision; near a resonance the mesh deflection
# p = Phi eta - E cancels to a fraction of |E| and of the largest modal term, so their
# rounding (~1e-16 of those, summed over ~100 modes) shows as up to ~2e-11 of |p|.
RTOL = 1e-10


def _within(got, want, rtol):
    """Per frequency, ``max |got - want|`` within ``rtol`` of ``max |want|`` (over harmonic and
    mesh or row)."""
    err = np.abs(got - want).max(axis=(1, 2))
    scale = np.abs(want).max(axis=(1, 2))
    assert np.all(err <= rtol * scale), (err / scale).max()


def _plain(model, modes, f, harmonics, E, rows):
    q = modes.shapes[:, modes.elastic]
    w = modes.dataset["omega"].values[modes.elastic]
    zeta = model.modal_damping_ratio(w)
    phi = model.V @ q
    p_modal = (model.meshes.stiffness * E) @ phi  # (harmonic, mode)
    big_w = 2 * np.pi * np.multiply.outer(f, harmonics)[..., None]  # (freq, harm, 1)
    eta = p_modal / (w**2 - big_w**2 + 2j * zeta * w * big_w)
    deflection = eta @ phi.T - E
    extra = eta @ (rows @ q).T if rows is not None else None
    return deflection, extra


@pytest.fixture(scope="module")
def case(sondkar_model):
    te = transmission_error(sondkar_model, stagger=np.pi / 2)
    rows = element_rows(sondkar_model, sondkar_model.element_springs())[1]
    return te.harmonics, te.amplitudes, rows


@pytest.mark.parametrize("with_rows", [False, True])
@pytest.mark.parametrize("kind", ["one", "zero", "sweep", "block_edges"])
def test_modal_solve_is_the_plain_formula(sondkar_model, sondkar_modes, case, with_rows, kind):
    harmonics, E, rows = case
    rows = rows if with_rows else None
    elastic = sondkar_modes.frequency_hz[sondkar_modes.elastic]
    f = {"one": np.array([elastic[3] / 2]), "zero": np.array([0.0]),
         "sweep": np.concatenate([[0.0], elastic[:30], np.linspace(1.0, 9000.0, 333)]),
         "block_edges": np.linspace(0.0, 8000.0, FREQUENCY_BLOCK + 1)}[kind]
    got, extra = modal_solve(sondkar_model, sondkar_modes, f, harmonics, E, rows)
    want, want_extra = _plain(sondkar_model, sondkar_modes, f, harmonics, E, rows)
    _within(got, want, RTOL)
    if with_rows:
        _within(extra, want_extra, RTOL)
    else:
        assert extra.shape == (f.size, harmonics.size, 0)


@pytest.mark.slow
def test_50000_frequencies(sondkar_model, sondkar_modes, case):
    harmonics, E, rows = case
    f = np.linspace(0.0, 20000.0, 50_000)
    got, extra = modal_solve(sondkar_model, sondkar_modes, f, harmonics, E, rows)
    pick = np.arange(0, f.size, 997)
    want, want_extra = _plain(sondkar_model, sondkar_modes, f[pick], harmonics, E, rows)
    _within(got[pick], want, RTOL)
    _within(extra[pick], want_extra, RTOL)
