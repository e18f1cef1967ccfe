"""The periodic maximum against an independent dense-sampling reference, over generated series.

The reference samples each waveform at 4096 points a period of its top harmonic in double
precision and polishes every sample-local maximum of ``|x|`` by Newton steps on ``x' = 0``
(clipped to one spacing), after scaling the series to unit size: written here, sharing
nothing with :mod:`herringbone.results.periodic_max`.
"""

from __future__ import annotations

import warnings

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from herringbone.results.periodic_max import periodic_extremes

PER_PERIOD = 4096


def _dense_max(x: np.ndarray, harmonics) -> float:
    """``max_t |Re sum_l x_l e^{i l t}|`` of one series ``x`` (harmonic,), independently."""
    order = np.asarray(harmonics, dtype=float)
    scale = np.max(np.abs(x))
    if scale == 0:
        return 0.0
    y = x / scale
    n = PER_PERIOD * max(1, int(order.max()))
    h = 2 * np.pi / n
    t = h * np.arange(n)
    wave = np.abs(np.real(np.exp(1j * np.outer(t, order)) @ y))
    peak = np.flatnonzero((wave >= np.roll(wave, 1)) & (wave >= np.roll(wave, -1)))
    tau = t[peak]
    lo, hi = tau - h, tau + h
    for _ in range(6):
        e = np.exp(1j * np.outer(tau, order)) * y
        d1 = np.real(e @ (1j * order))
        d2 = np.real(e @ (-(order**2)))
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(d2 != 0, -d1 / d2, 0.0)
        tau = np.clip(tau + step, lo, hi)
    polished = np.abs(np.real(np.exp(1j * np.outer(tau, order)) @ y))
    return scale * max(wave.max(), polished.max())


def _check(x: np.ndarray, harmonics, tol: float = 1e-12) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow or invalid value on the way
        got = periodic_extremes(x, np.asarray(harmonics), axis=1)
    want = np.array([_dense_max(row, harmonics) for row in x])
    size = np.abs(x).sum(axis=1)
    assert np.all(np.isfinite(got))
    np.testing.assert_array_less(np.abs(got - want), tol * size + 1e-300 * (size == 0))


harmonic_sets = st.lists(st.integers(0, 17), min_size=1, max_size=5, unique=True)


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(harmonic_sets, st.lists(st.integers(-300, 300), min_size=1, max_size=4),
       st.integers(0, 2**32 - 1))
@example([1, 2, 3], [39, -300, 0, 300], 5)
def test_any_magnitude_from_1e_minus_300_to_1e300(harmonics, exponents, seed):
    """Series far outside float32's range (overflowing or losing its bits in the single-
    precision locate pass) and series of ordinary size, side by side in one call."""
    rng = np.random.default_rng(seed)
    shape = (len(exponents), len(harmonics))
    x = (rng.normal(size=shape) + 1j * rng.normal(size=shape)) * 10.0 ** np.array(
        exponents, dtype=float)[:, None]
    _check(x, harmonics)


@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
@given(harmonic_sets, st.sampled_from([1e-9, 1e-3, 1.0, 1e3, 1e9]), st.integers(0, 2**32 - 1))
def test_static_part_far_above_or_below_the_swing(harmonics, static, seed):
    rng = np.random.default_rng(seed)
    harmonics = sorted(set(harmonics) | {0})
    x = rng.normal(size=(6, len(harmonics))) + 1j * rng.normal(size=(6, len(harmonics)))
    x[:, 0] = static * rng.choice([-1.0, 1.0], size=6)
    _check(x, harmonics)


def test_pure_harmonics_and_lobes_differing_by_1e_minus_9():
    """``cos l (t - phi)`` (2 l equal lobes), and ``cos 2 u + d cos u`` (two lobes ``1 +- d``,
    ``2 d = 1e-9``), at random phases."""
    rng = np.random.default_rng(7)
    phi = rng.uniform(0, 2 * np.pi, 40)
    x = np.zeros((40, 3), complex)
    x[:, 2] = np.exp(-7j * phi)
    _check(x, [0, 3, 7])
    twin = np.stack([0.5e-9 * np.exp(-1j * phi), np.exp(-2j * phi)], axis=1)
    _check(twin, [1, 2])
    assert np.all(periodic_extremes(twin, np.array([1, 2]), axis=1) >= 1 + 0.5e-9 - 1e-15)


def test_double_humped_tops_that_take_the_fallback():
    """``cos u + a cos 3u + b sin 3u`` with ``a`` near ``-1/9``: a flat top with two humps
    ``~1e-4`` apart in height and a dip between, where the polish leaves doubt. Newton steps
    from the top sample found neither hump (3e-4 low): the fallback now also searches the
    lobe's window densely."""
    harmonics = [1, 3]
    x = np.array([[0.60452666 + 0.79658491j, 0.10832018 - 0.04288964j],
                  [-0.96422663 - 0.26507926j, 0.0808167 + 0.08397582j]])
    _check(x, harmonics)


def test_a_hump_inside_the_window_next_to_a_twin_lobe():
    """All-odd or all-even harmonics: ``|x|`` repeats each half period, so the competing lobe
    is the top's twin, and a second hump at the end of the top's hidden window was never
    refined (1.8e-5 and 1e-4 low, the polish not in doubt). The tops are made flat: the
    highest harmonics cancel the curvature of the lowest, at random phases."""
    x = np.array([[-0.95717274 + 0.28951742j, 0.08184678 - 0.09922787j]])
    _check(x, [1, 3])
    rng = np.random.default_rng(5)
    for harmonics in ([1, 3], [1, 3, 5], [2, 6]):
        phi = rng.uniform(0, 2 * np.pi, 300)
        series = np.zeros((300, len(harmonics)), complex)
        series[:, 0] = np.exp(-1j * harmonics[0] * phi)
        for j, order in enumerate(harmonics[1:], start=1):
            a = -(harmonics[0] / order) ** 2 / (len(harmonics) - 1) * rng.uniform(0.7, 1.4, 300)
            skew = 1j * rng.uniform(-0.05, 0.05, 300) * np.abs(a)
            series[:, j] = (a + skew) * np.exp(-1j * order * phi)
        _check(series, harmonics)
