"""The periodic maximum ``max_t |Re sum_l X_l exp(i l t)|`` of the fast path (issue 15).

``periodic_extremes`` starts from the parabola through the largest sample and its neighbours,
takes one Newton step and then a second-order Taylor value where the next step is tiny. It
must equal an independent reference to 1e-9 relative: dense sampling (4096 points a period)
polished by Newton steps on the complex form ``x(t) = Re sum_l X_l e^{i l t}``, written here
separately from the package's angle-addition recurrence.
"""

from __future__ import annotations

import numpy as np

from herringbone.analysis.excitation import transmission_error
from herringbone.analysis.response import modal_solve
from herringbone.results.response import periodic_extremes

RTOL = 1e-9


def _reference(x: np.ndarray, harmonics: np.ndarray) -> np.ndarray:
    """Max of |x(t)| for x of shape (series, harmonic): dense grid, then 6 Newton steps."""
    order = harmonics.astype(float)
    t = np.linspace(0.0, 2 * np.pi, 4096, endpoint=False)
    wave = np.abs((x @ np.exp(1j * np.outer(order, t))).real)  # (series, time)
    best = t[np.argmax(wave, axis=1)]
    for _ in range(6):  # from within pi / 4096 of the top: quadratic convergence
        z = x * np.exp(1j * np.outer(best, order))  # (series, harmonic)
        d1 = (z * (1j * order)).sum(axis=1).real
        d2 = (z * (1j * order) ** 2).sum(axis=1).real
        best = best - d1 / d2
    value = np.abs((x * np.exp(1j * np.outer(best, order))).sum(axis=1).real)
    return np.maximum(value, wave.max(axis=1))


def test_periodic_max_of_the_sondkar_sweep(sondkar_model, sondkar_modes):
    """Mesh forces of 300 frequencies across the resonances, 16 meshes, harmonics 1-3."""
    te = transmission_error(sondkar_model)
    f = np.linspace(0.0, 6000.0, 300)
    deflection, _ = modal_solve(sondkar_model, sondkar_modes, f, te.harmonics, te.amplitudes)
    force = sondkar_model.meshes.stiffness * deflection  # (frequency, harmonic, mesh)
    got = periodic_extremes(force, te.harmonics, axis=1)
    series = np.moveaxis(force, 1, -1).reshape(-1, te.harmonics.size)
    want = _reference(series, te.harmonics).reshape(got.shape)
    assert want.min() > 0
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=0)


def test_periodic_max_of_random_waveforms():
    """Random 3-harmonic series (many with two near-equal lobes), a sparse harmonic set, and
    a static part (order 0, as the element peak loads use) that shifts the top lobe."""
    rng = np.random.default_rng(11)
    for harmonics in (np.array([1, 2, 3]), np.array([2, 5]), np.array([0, 1, 2, 3])):
        x = rng.normal(size=(4000, harmonics.size)) + 1j * rng.normal(size=(4000, harmonics.size))
        if harmonics[0] == 0:
            x[:, 0] = 3.0  # real static offset
        got = periodic_extremes(x, harmonics, axis=1)
        np.testing.assert_allclose(got, _reference(x, harmonics), rtol=RTOL, atol=0)
