"""The periodic maximum as it stood before the single-precision locate and the tabulated
Taylor refinement (commit 74903ca, ``herringbone.results.response``), kept as the reference
that the faster path must equal (tests/response/test_response_periodic_max.py)."""

from __future__ import annotations

import numpy as np

# Samples per period, per highest harmonic order. The largest sample lies within
# (2 pi / 16)^2 / 8 ~ 2 % of the true maximum (Bernstein: |x''| <= l_max^2 max|x|).
SAMPLES_PER_HARMONIC = 16
NEWTON_STEPS = 3
DELTA = (2 * np.pi / SAMPLES_PER_HARMONIC) ** 2 / 8  # sampling error bound, relative
CHUNK_VALUES = 1 << 15  # samples per chunk (256 KiB of float64, stays in cache)
STEP_TOL = 1e-4  # l_max |Newton step| below which the Taylor value is exact to ~1e-12


def _waves(re_x: np.ndarray, im_x: np.ndarray, harmonics: np.ndarray, tau: np.ndarray,
           derivatives: bool = True):
    """``x``, ``x'``, ``x''`` at one ``tau`` per series (``x`` alone without ``derivatives``).

    ``re_x``, ``im_x`` (harmonic, series) contiguous; ``tau`` (series,); returns three
    (series,) arrays, or one. ``cos(l tau)``, ``sin(l tau)`` by the angle-addition recurrence.
    """
    c1, s1 = np.cos(tau), np.sin(tau)
    c, s = np.ones_like(tau), np.zeros_like(tau)
    x, dx, ddx = np.zeros_like(tau), np.zeros_like(tau), np.zeros_like(tau)
    order = 0
    for j in np.argsort(harmonics):
        while order < harmonics[j]:
            c, s = c * c1 - s * s1, s * c1 + c * s1
            order += 1
        even = re_x[j] * c - im_x[j] * s
        odd = re_x[j] * s + im_x[j] * c if derivatives else None
        x += even
        if derivatives:
            dx -= order * odd
            ddx -= order**2 * even
    return (x, dx, ddx) if derivatives else x


def _newton(re_x, im_x, harmonics, t0, h, steps=NEWTON_STEPS):
    """Refine ``t0`` (series,) to the nearby maximum of ``|x|`` (within ``h``); returns ``|x|``."""
    t = t0.copy()
    lo, hi = t0 - h, t0 + h
    for _ in range(steps):
        _, dx, ddx = _waves(re_x, im_x, harmonics, t)
        ddx[ddx == 0] = 1.0  # flat: no step (dx is zero there too, or the clip bounds it)
        t -= dx / ddx
        np.minimum(t, hi, out=t)
        np.maximum(t, lo, out=t)
    return np.abs(_waves(re_x, im_x, harmonics, t, derivatives=False))


def _refine(re_x, im_x, harmonics, t0, h, start=None):
    """``max |x|`` near ``t0`` (series,), within ``h``; returns that ``|x|``.

    One Newton step from ``start`` (default ``t0``, e.g. a parabola's vertex), then at ``t``
    with next Newton step ``s = -x'/x''`` the stationary value
    ``x + x' s / 2 = x - x'^2 / (2 x'')``, exact to ``O(x^(3) s^3)``: below ``STEP_TOL^3`` of
    ``sum_l |X_l|`` where ``l_max |s| < STEP_TOL`` (round-off). The other series get the full
    Newton steps of :func:`_newton` from ``t0``.
    """
    t = (t0 if start is None else start).copy()
    _, dx, ddx = _waves(re_x, im_x, harmonics, t)
    ddx[ddx == 0] = 1.0
    t -= dx / ddx
    np.clip(t, t0 - h, t0 + h, out=t)
    x, dx, ddx = _waves(re_x, im_x, harmonics, t)
    top = max(int(np.max(harmonics)), 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        step = -dx / ddx
        done = (top * np.abs(step) < STEP_TOL) & (np.abs(t + step - t0) <= h)
    best = np.abs(np.where(done, x + 0.5 * dx * step, x))
    rest = np.flatnonzero(~done)
    if rest.size:
        best[rest] = _newton(re_x[:, rest], im_x[:, rest], harmonics, t0[rest], h)
    return best


def _vertex(y_left, y_mid, y_right):
    """Offset of the parabola vertex through three equally spaced samples, in spacings.

    ``y_mid`` is the largest of the three, so the offset lies in [-1/2, 1/2].
    """
    curvature = y_left - 2.0 * y_mid + y_right
    step = np.zeros_like(y_mid)
    np.divide(0.5 * (y_left - y_right), curvature, out=step, where=curvature < 0)
    return np.clip(step, -0.5, 0.5, out=step)


def periodic_extremes(amplitudes: np.ndarray, harmonics: np.ndarray, axis: int = -2):
    """Max of ``|Re sum_l X_l exp(i l tau)|`` over one period.

    Parameters
    ----------
    amplitudes : ndarray of complex, harmonics along ``axis``.
    harmonics : ndarray of int, shape (harmonic,)

    Returns
    -------
    ndarray
        ``amplitudes`` with ``axis`` reduced. The waveform is sampled at ``16 l_max`` points
        per period (one real BLAS product); the largest sample's parabola through its two
        neighbours starts Newton steps on ``x'(tau) = 0`` (clipped to one sample spacing),
        and the largest sample at least a quarter of the shortest wave away from it (the
        competing lobe) is refined too where a Bernstein bound on the sampling error lets
        it win. The result is never below the sampled maximum and is the true maximum to
        round-off (checked against dense sampling), unless a third lobe comes within the
        sampling error (~2 %) of the top.
    """
    harmonics = np.asarray(harmonics)
    x = np.moveaxis(np.asarray(amplitudes, dtype=complex), axis, -1)
    shape = x.shape[:-1]
    x = np.ascontiguousarray(x.reshape(-1, x.shape[-1]))
    if x.shape[0] == 0 or harmonics.size == 0:
        return np.zeros(shape)
    top = max(int(np.max(harmonics)), 1)
    n = SAMPLES_PER_HARMONIC * top
    h = 2 * np.pi / n
    tau = h * np.arange(n)
    arg = np.outer(harmonics, tau)  # (harmonic, time)
    # Rows interleaved (cos, -sin) per harmonic to match the (re, im) pairs of the complex
    # layout, so the (series, 2 harmonic) real view of ``x`` needs no copy.
    basis = np.stack([np.cos(arg), -np.sin(arg)], axis=1).reshape(-1, n)  # (2 harmonic, time)
    pairs = x.view(float)  # (series, 2 harmonic)
    first = np.empty(x.shape[0], dtype=int)
    second = np.empty(x.shape[0], dtype=int)
    sampled = np.empty(x.shape[0])
    runner_up = np.empty(x.shape[0])
    offset = np.empty(x.shape[0])
    # Samples closer than a quarter wave of the top harmonic belong to the same lobe:
    # ``outside[i]`` is 1 at the samples of another lobe than sample i's, 0 on its own.
    gap = SAMPLES_PER_HARMONIC // 4
    lag = np.arange(n)[:, None] - np.arange(n)[None, :]
    outside = (np.abs((lag + n // 2) % n - n // 2) > gap).astype(float)  # (time, time)
    # Chunks keep the (series, time) samples in cache (large fresh arrays cost page faults).
    chunk = max(1, CHUNK_VALUES // n)
    buffer = np.empty((min(chunk, x.shape[0]), n))
    for lo in range(0, x.shape[0], chunk):
        part = pairs[lo : lo + chunk]
        # One real product with inner size 2 L is several times faster than a complex one.
        wave = buffer[: part.shape[0]]
        np.matmul(part, basis, out=wave)
        np.abs(wave, out=wave)  # (series, time)
        i1 = np.argmax(wave, axis=1)
        # Gathers by flat index (np.take on 1-D is several times cheaper than 2-D indexing).
        flat, base = wave.reshape(-1), n * np.arange(wave.shape[0])
        top_value = flat.take(base + i1)
        sampled[lo : lo + chunk] = top_value
        offset[lo : lo + chunk] = _vertex(
            flat.take(base + (i1 - 1) % n), top_value, flat.take(base + (i1 + 1) % n)
        )
        others = outside.take(i1, axis=0)  # (series, time); |x| >= 0: zeros hide the 1st lobe
        np.multiply(others, wave, out=others)
        i2 = np.argmax(others, axis=1)
        first[lo : lo + chunk], second[lo : lo + chunk] = i1, i2
        runner_up[lo : lo + chunk] = others.reshape(-1).take(base + i2)
    re_x, im_x = np.ascontiguousarray(x.real.T), np.ascontiguousarray(x.imag.T)
    # The parabola's vertex starts within ~1e-3 rad of the top: after one Newton step the
    # next is ~1e-7 rad, small enough for the Taylor value (two waveform evaluations, not
    # four); the few others get full Newton steps from the sample.
    t0 = tau[first]
    best = np.maximum(sampled, _refine(re_x, im_x, harmonics, t0, h, t0 + h * offset))
    # The competing lobe needs refining only where it could win: a lobe of maximum M2 has a
    # sample within h / 2 of its top, at least M2 - DELTA max|x| (Bernstein), and
    # max|x| <= sampled / (1 - DELTA).
    bound = runner_up + DELTA * sampled / (1 - DELTA)
    need = np.flatnonzero(bound >= best)
    if need.size:
        best[need] = np.maximum(
            best[need],
            _refine(re_x[:, need], im_x[:, need], harmonics, tau[second[need]], h),
        )
    return best.reshape(shape)


