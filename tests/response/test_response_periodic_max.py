"""The periodic maximum ``max_t |Re sum_l X_l exp(i l t)|`` of the fast path (issue 15).

``periodic_extremes`` locates each lobe in single-precision samples and refines it in double
precision by a tabulated Taylor polynomial (herringbone/results/periodic_max.py). It must
equal an independent reference to 1e-9 relative: dense sampling (4096 points a period)
polished by Newton steps on the complex form ``x(t) = Re sum_l X_l e^{i l t}`` from every
nearly-top local maximum, written here separately from the package's code; and the previous
double-precision path (tests/response/previous_periodic_max.py) wherever that one is right.
"""

from __future__ import annotations

import numpy as np

from herringbone.analysis.excitation import transmission_error
from herringbone.analysis.response import modal_solve
from herringbone.results.response import periodic_extremes

RTOL = 1e-9


def _reference(x: np.ndarray, harmonics: np.ndarray, block: int = 1000) -> np.ndarray:
    """Max of |x(t)| for x of shape (series, harmonic): dense grid, then 6 Newton steps from
    every local maximum of the grid within 1e-4 of its top (the grid's error is ~3e-6, so
    nearly equal lobes are all polished). In blocks of series (the grid is large)."""
    if x.shape[0] > block:
        return np.concatenate([_reference(x[i : i + block], harmonics)
                               for i in range(0, x.shape[0], block)])
    order = harmonics.astype(float)
    t = np.linspace(0.0, 2 * np.pi, 4096, endpoint=False)
    wave = np.abs((x @ np.exp(1j * np.outer(order, t))).real)  # (series, time)
    top = wave.max(axis=1, keepdims=True)
    series, start = np.nonzero(wave >= (1 - 1e-4) * top)  # then the local maxima of those
    n = t.size
    peak = ((wave[series, start] >= wave[series, (start - 1) % n])
            & (wave[series, start] >= wave[series, (start + 1) % n]))
    series, start = series[peak], start[peak]
    at, xs = t[start], x[series]
    for _ in range(6):  # from within pi / 4096 of a top: quadratic convergence
        z = xs * np.exp(1j * np.outer(at, order))  # (start, harmonic)
        d1 = (z * (1j * order)).sum(axis=1).real
        d2 = (z * (1j * order) ** 2).sum(axis=1).real
        with np.errstate(divide="ignore", invalid="ignore"):
            at = np.where(d2 != 0, at - d1 / d2, at)
    best = top[:, 0].copy()
    np.maximum.at(best, series, np.abs((xs * np.exp(1j * np.outer(at, order))).sum(axis=1).real))
    return best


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


# -- the single-precision locate and tabulated Taylor refinement (issue 15) -----------------
# It must equal the previous double-precision path (tests/response/previous_periodic_max.py)
# and the dense reference to 1e-9, including where float32 cannot tell two lobes apart.


def _both(x, harmonics):
    from tests.response.previous_periodic_max import periodic_extremes as previous

    return periodic_extremes(x, harmonics, axis=1), previous(x, harmonics, axis=1)


def test_equals_previous_path_on_mesh_and_element_forces(sondkar_model, sondkar_modes):
    te = transmission_error(sondkar_model)
    rows = sondkar_model.element_operator(sondkar_model.element_springs())
    f = np.linspace(0.0, 6000.0, 200)
    deflection, extra = modal_solve(sondkar_model, sondkar_modes, f, te.harmonics,
                                    te.amplitudes, rows)
    for amplitudes in (sondkar_model.meshes.stiffness * deflection, extra):
        got, previous = _both(amplitudes, te.harmonics)
        scale = np.abs(previous).max()
        assert np.abs(got - previous).max() <= RTOL * scale
        # Element rows forbidden by symmetry are round-off (~1e-13 of the largest), where
        # nearly equal lobes are common: the dense reference decides those (the previous
        # path missed one such lobe in this sweep).
        live = previous > 1e-6 * scale
        np.testing.assert_allclose(got[live], previous[live], rtol=RTOL, atol=0)
        series = np.moveaxis(amplitudes[::4], 1, -1).reshape(-1, te.harmonics.size)
        want = _reference(series, te.harmonics).reshape(got[::4].shape)
        np.testing.assert_allclose(got[::4], want, rtol=RTOL, atol=0)


def test_nearly_equal_lobes():
    """Two or three lobes equal to within 1e-14 .. 1e-3 (float32 resolves ~1e-7): the top is
    found by double precision whichever lobe the single-precision samples point at."""
    rng = np.random.default_rng(5)
    cases = []
    for eps in (0.0, 1e-14, 1e-11, 1e-8, 1e-7, 3e-7, 1e-6, 1e-5, 1e-3):
        m = 150
        phase = rng.uniform(0, 2 * np.pi, (m, 3))
        small = eps * (rng.normal(size=(m, 3)) + 1j * rng.normal(size=(m, 3)))
        # One dominant harmonic l has 2 l equal lobes of |x|; the others split them by eps.
        for dominant in range(3):
            x = small.copy()
            x[:, dominant] += np.exp(1j * phase[:, dominant])
            cases.append(x)
        # Same-sign lobes of x = cos 2t +- b cos t (b small): tops 1 + b at 0, 1 - b at pi.
        x = small.copy()
        x[:, 1] += 1.0
        x[:, 0] += eps * np.exp(1j * phase[:, 0])
        cases.append(x)
    x = np.concatenate(cases)
    harmonics = np.array([1, 2, 3])
    got, previous = _both(x, harmonics)
    want = _reference(x, harmonics)
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=0)
    # The previous path refined two lobes only, so a third nearly equal one could be missed
    # (by up to ~1e-6 here, a few series); elsewhere the two agree, and the new one is never
    # lower.
    assert (got >= previous * (1 - 1e-13)).all()
    right = np.abs(previous - want) <= RTOL * want
    assert 0.99 * x.shape[0] < right.sum() < x.shape[0]
    np.testing.assert_allclose(got[right], previous[right], rtol=RTOL, atol=0)


def test_flat_top_and_constant_series_take_the_fallback():
    """``9 cos t - cos 3t`` has x'' = 0 at its top (the Taylor step cannot converge there:
    the Newton fallback takes it, converging linearly); a static part alone and zeros are
    exact."""
    harmonics = np.array([0, 1, 3])
    rng = np.random.default_rng(2)
    shift = rng.uniform(0, 2 * np.pi, 50)
    flat = np.stack([np.zeros(50), 9 * np.exp(1j * shift), -np.exp(3j * shift)], axis=1)
    const = np.array([[2.5, 0, 0], [-4.0, 0, 0], [0, 0, 0]], dtype=complex)
    x = np.concatenate([flat, const])
    got, previous = _both(x, harmonics)
    np.testing.assert_allclose(got[:50], 8.0, rtol=1e-12)  # 9 - 1 at t = -shift
    np.testing.assert_allclose(got[50:], [2.5, 4.0, 0.0], rtol=0, atol=1e-300)
    # The previous path stopped after three Newton steps: within ~1e-7 of the flat top.
    np.testing.assert_allclose(previous, got, rtol=1e-6, atol=0)
    assert (previous <= got * (1 + 1e-15)).all()


def test_many_harmonics_widen_the_sample_index_bits():
    """128 samples a period (8 harmonics) need 7 index bits in the float32 sort keys."""
    rng = np.random.default_rng(9)
    harmonics = np.arange(1, 9)
    x = rng.normal(size=(1500, 8)) + 1j * rng.normal(size=(1500, 8))
    x /= np.arange(1, 9) ** 1.5  # a decaying spectrum, like the contact harmonics
    got, previous = _both(x, harmonics)
    np.testing.assert_allclose(got, previous, rtol=RTOL, atol=0)
    np.testing.assert_allclose(got, _reference(x, harmonics), rtol=RTOL, atol=0)


def test_a_dominant_static_part_keeps_the_fluctuation_exact():
    """Element peak loads: a static load far above the fluctuation (1e6 : 1, either sign)
    is taken out before the float32 pass, so the fluctuating part of the peak stays exact
    (to ~1e-16 of the static load, absolute), and mixed cases (3 : 1) stay exact too."""
    rng = np.random.default_rng(4)
    harmonics = np.array([0, 1, 2, 3])
    for static in (3.0, -3.0, 1e6, -1e6):
        x = rng.normal(size=(1500, 4)) + 1j * rng.normal(size=(1500, 4))
        x[:, 0] = static * rng.uniform(0.5, 1.5, 1500)
        got, previous = _both(x, harmonics)
        want = _reference(x, harmonics)
        np.testing.assert_allclose(got, want, rtol=RTOL, atol=0)
        mean = np.abs(x[:, 0].real)
        np.testing.assert_allclose(got - mean, want - mean, rtol=0,
                                   atol=1e-14 * np.abs(static) + 1e-12)


def _twin_lobes(rng, rotations):
    """``a1 cos t + a2 cos 2t + cos 3t`` whose largest |x| are the twins at +-t0, t0 in
    (0.3, 0.5) (0.6 - 1 rad apart: 2-4 samples of 24), found on a grid of (a1, a2); rotated
    at random and split by a perturbation of 0 .. 1e-4."""
    t = np.linspace(0.0, np.pi, 1024, endpoint=False)  # even waveforms: half a period
    a1, a2 = np.meshgrid(np.linspace(-12, 12, 121), np.linspace(-6, 6, 61))
    a = np.stack([a1.ravel(), a2.ravel(), np.ones(a1.size)], axis=1)
    top = t[np.abs(a @ np.cos(np.outer([1, 2, 3], t))).argmax(axis=1)]
    a = a[(top > 0.3) & (top < 0.5)]
    shift = rng.uniform(0, 2 * np.pi, (rotations, a.shape[0], 1))
    x = (a * np.exp(-1j * np.array([1, 2, 3]) * shift)).reshape(-1, 3)
    eps = rng.choice([0.0, 1e-9, 1e-6, 1e-4], size=(x.shape[0], 1))
    return x + eps * (rng.normal(size=x.shape) + 1j * rng.normal(size=x.shape))


def test_coarse_samples_far_vertex_and_lobes_next_to_the_hidden_one():
    """12 samples a period of the top harmonic leave the parabola vertex up to ~0.09 / l_max
    off on sharp peaks (harmonics in phase): exact (1e-12, the old 16-sample path's
    accuracy). Twin lobes 2-4 samples apart put the competing lobe's top sample at the end
    of the top's hidden lobe, refined from there: all but a few (the old path missed 2.3 %
    of them, within a quarter wave of the top harmonic) exact, none below the reference by
    more than the sampling bound. The caller's array is left as it was (the static part is
    taken out of a copy)."""
    rng = np.random.default_rng(21)
    harmonics = np.array([1, 2, 3])
    m = 1500
    shift = rng.uniform(0, 2 * np.pi, (m, 1))
    sharp = rng.uniform(0.6, 1.0, (m, 3)) * np.exp(-1j * harmonics * shift)
    noise = rng.normal(size=(m, 3)) + 1j * rng.normal(size=(m, 3))
    x = np.concatenate([sharp, noise * np.array([0.2, 0.5, 1.0])])
    got = periodic_extremes(x, harmonics, axis=1)
    np.testing.assert_allclose(got, _reference(x, harmonics), rtol=1e-12, atol=0)
    twins = _twin_lobes(rng, 20)
    got, want = periodic_extremes(twins, harmonics, axis=1), _reference(twins, harmonics)
    exact = np.abs(got - want) <= 1e-12 * want
    assert exact.sum() >= 0.99 * twins.shape[0]
    assert (got >= want * (1 - (2 * np.pi / 36) ** 2 / 8)).all()
    static = np.concatenate([np.full((m, 1), 5.0), noise], axis=1)  # |X_0| >= sum |X_l| often
    kept = static.copy()
    got = periodic_extremes(static, np.array([0, 1, 2, 3]), axis=1)
    np.testing.assert_array_equal(static, kept)
    np.testing.assert_allclose(got, _reference(kept, np.array([0, 1, 2, 3])), rtol=1e-12, atol=0)


def test_stationary_value_of_the_refinement_is_the_quadratic_vertex():
    """The refinement's last correction, ``p - p'^2 / (2 p'')``, at e = 0 of a quadratic
    ``p(e) = c0 + c1 e + c2 e^2`` (p' = c1, p''/2 = c2) is its vertex value
    ``c0 - c1^2 / (4 c2)`` exactly, and the Newton step ``-c1 / (2 c2)`` lands on it (the
    sign and the factor of both were once wrong, an error of up to 1.5e-12 of the maximum
    that the dense-grid tests, at 1e-9, could not see)."""
    from herringbone.results.periodic_max import _horner, _newton_step, _stationary_value

    rng = np.random.default_rng(5)
    c0, c1 = rng.normal(size=50), rng.normal(size=50)
    c2 = -np.abs(rng.normal(size=50)) - 0.1  # maxima
    p, d1, d2 = _horner(np.array([c0, c1, c2]), np.zeros(50))
    step = _newton_step(d1, d2)
    vertex = -c1 / (2 * c2)
    np.testing.assert_allclose(step, vertex, rtol=1e-15)
    np.testing.assert_allclose(_stationary_value(p, d1, step),
                               c0 + c1 * vertex + c2 * vertex**2, rtol=1e-14, atol=1e-15)
