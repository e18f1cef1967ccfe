"""The periodic maximum ``max_t |Re sum_l X_l exp(i l t)|`` of many short harmonic series.

Used for every dynamic force and deflection amplitude of a sweep (tens of thousands of series
of a few harmonics each), so it is written as a few whole-array passes:

1. Locate: sample each waveform at ``16 l_max`` points a period in single precision (one real
   matrix product per chunk, ``abs``, ``argmax``); the largest sample and its two neighbours
   give a parabola's vertex. The largest sample outside the top's lobe is the competing lobe.
2. Refine in double precision from that bracket: rotate the coefficients to the vertex,
   rounded to a tabulated phase (``exp(i l t)`` on a grid ``QUANTA`` times finer than the
   samples, so no ``cos`` / ``sin`` at run time), ``Z_l = X_l exp(i l t_q)``. Near ``t_q`` the
   waveform is its Taylor polynomial ``p(e) = sum_k c_k e^k`` with ``c_k = Re sum_l Z_l
   (i l)^k / k!`` (one small product), exact to ``(l_max |e|)^(K+1) / (K+1)! sum_l |X_l|``.
   A Halley-like step on ``p'(e) = 0`` from ``e = 0`` (the root of p's quadratic Taylor
   model), then the stationary value ``p - p'^2 / (2 p'')`` at that point, exact to
   ``O(p''' s^3)`` with ``s = -p'/p''`` the next Newton step.

A series whose refinement leaves doubt (next step not tiny, outside the model's range or the
sample bracket, not a maximum of ``|x|``) is refined by damped Newton steps on the waveform
itself from the sample (:func:`refine_from_samples`), and never falls below its sample. The
competing lobe is refined only where a Bernstein bound on the sampling error lets it win.
"""

from __future__ import annotations

from functools import lru_cache
from math import factorial

import numpy as np

# Samples per period, per highest harmonic order. The largest sample lies within
# (2 pi / 16)^2 / 8 ~ 2 % of the true maximum (Bernstein: |x''| <= l_max^2 max|x|).
SAMPLES_PER_HARMONIC = 16
DELTA = (2 * np.pi / SAMPLES_PER_HARMONIC) ** 2 / 8  # sampling error bound, relative
# Single-precision samples, cut to sort keys (below), are within ~1e-6 + 2^(bits - 23) of
# max|x|: the competing-lobe test adds this much (relative) to its bound.
SAMPLE_ROUND_OFF = 1e-5
CHUNK_VALUES = 1 << 17  # samples per chunk (512 KiB of float32 and as much int32: in L2)
QUANTA = 256  # tabulated phases per sample spacing (rounding the vertex moves it <= h / 512)
TAYLOR_ORDER = 8  # degree K of the local polynomial
# Model range: (l_max |e|)^9 / 9! <= 3e-17 for l_max |e| <= 0.06 (the vertex is ~0.02 off).
MODEL_RANGE = 0.06
STEP_TOL = 1e-4  # l_max |Newton step| below which the stationary value is exact to ~1e-12
NEWTON_STEPS = 80  # at most, in the fallback


@lru_cache(maxsize=32)
def _tables(harmonics: tuple, n: int):
    """Sampling basis, fine phase table and Taylor operator of one harmonic set.

    Returns
    -------
    basis_t : ndarray of float32, shape (n, 2 harmonic)
        Columns interleaved ``(cos l t, -sin l t)``: ``basis_t @ pairs.T`` samples
        ``Re X e^{ilt}`` with ``pairs`` the (re, im) view of the complex amplitudes.
    phases : ndarray of complex, shape (n QUANTA, harmonic)
        ``exp(i l t)`` on the fine grid ``t = 2 pi m / (n QUANTA)``.
    taylor : ndarray, shape (TAYLOR_ORDER + 1, 2 harmonic)
        ``c = taylor @ pairs(Z)``: ``c_k = Re sum_l Z_l (i l)^k / k!``.
    outside : ndarray of int32, shape (n, n)
        ``outside[i]`` is -1 (all bits set) at the samples of another lobe than sample i's
        (farther than a quarter wave of the top harmonic), 0 on its own.
    """
    order = np.asarray(harmonics, dtype=float)
    tau = 2 * np.pi * np.arange(n) / n
    arg = np.outer(order, tau)
    basis = np.stack([np.cos(arg), -np.sin(arg)], axis=1).reshape(-1, n)
    basis_t = np.ascontiguousarray(basis.T, dtype=np.float32)  # (n, 2 harmonic)
    fine = 2 * np.pi * np.arange(n * QUANTA) / (n * QUANTA)
    phases = np.exp(1j * np.outer(fine, order))
    k = np.arange(TAYLOR_ORDER + 1)
    scale = order[None, :] ** k[:, None] / np.array([factorial(int(j)) for j in k])[:, None]
    # Re[(a + i b) i^k] = a, -b, -a, b for k = 0, 1, 2, 3 (mod 4)
    taylor = np.empty((k.size, 2 * order.size))
    taylor[:, 0::2] = scale * np.array([1.0, 0.0, -1.0, 0.0])[k % 4, None]
    taylor[:, 1::2] = scale * np.array([0.0, -1.0, 0.0, 1.0])[k % 4, None]
    gap = SAMPLES_PER_HARMONIC // 4
    lag = np.arange(n)[:, None] - np.arange(n)[None, :]
    outside = np.where(np.abs((lag + n // 2) % n - n // 2) > gap, -1, 0).astype(np.int32)
    for table in (basis_t, phases, taylor, outside):
        table.flags.writeable = False
    return basis_t, phases, taylor, outside


def _vertex(y_left, y_mid, y_right):
    """Offset of the parabola vertex through three equally spaced samples, in spacings.

    ``y_mid`` is the largest of the three, so the offset lies in [-1/2, 1/2].
    """
    curvature = y_left - 2.0 * y_mid + y_right
    step = np.zeros_like(y_mid)
    np.divide(0.5 * (y_left - y_right), curvature, out=step, where=curvature < 0)
    return np.clip(step, -0.5, 0.5, out=step)


def _key_bits(n: int) -> int:
    """Low mantissa bits that hold a sample index below ``n``."""
    return max(1, (n - 1).bit_length())


def _locate(pairs32t, n, basis_t, outside):
    """Top sample, its vertex offset, and the competing lobe's top sample, per series.

    ``pairs32t`` (2 harmonic, series) float32. The samples are kept time-major (time,
    series), where the reductions over time run along contiguous rows, and each sample's
    float32 bits are turned into a sort key: the sign bit and the low 6 mantissa bits cleared
    (``|x|`` to within 2^-17 relative), the sample index written into those 6 bits. One
    integer ``max`` over time then gives the largest sample and where it is.

    Returns ``first, offset, sampled, second, runner_up`` (series,) each.
    """
    count = pairs32t.shape[1]
    index_bits = (1 << _key_bits(n)) - 1
    key_mask = np.int32(0x7FFFFFFF & ~index_bits)  # sign bit and index bits cleared
    keys1, keys2 = np.empty(count, np.int32), np.empty(count, np.int32)
    left, right = np.empty(count, np.float32), np.empty(count, np.float32)
    # Chunks keep the (time, series) samples in cache (large fresh arrays cost page faults).
    chunk = max(1, CHUNK_VALUES // n)
    size = n * min(chunk, count)
    buffer, masked = np.empty(size, np.float32), np.empty(size, np.int32)
    rows = np.arange(n, dtype=np.int32)[:, None]
    for lo in range(0, count, chunk):
        width = min(chunk, count - lo)
        wave = buffer[: n * width].reshape(n, width)
        np.matmul(basis_t, pairs32t[:, lo : lo + width], out=wave)
        key = wave.view(np.int32)
        np.bitwise_and(key, key_mask, out=key)  # |x| to 2^-17, low bits free
        np.bitwise_or(key, rows, out=key)  # ... holding the sample index
        k1 = key.max(axis=0)
        i1 = k1 & index_bits
        # Gathers by flat index (np.take on 1-D is several times cheaper than 2-D indexing).
        flat, column = wave.reshape(-1), np.arange(width)
        left[lo : lo + width] = flat.take(((i1 - 1) % n) * width + column)
        right[lo : lo + width] = flat.take(((i1 + 1) % n) * width + column)
        # The first lobe hidden (key 0) for the competing lobe: ``outside`` is symmetric,
        # so its rows i1 are the (time,) masks of the columns.
        other = masked[: n * width].reshape(n, width)
        np.bitwise_and(key, outside.take(i1, axis=0).T, out=other)
        keys1[lo : lo + width], keys2[lo : lo + width] = k1, other.max(axis=0)
    sampled = (keys1 & ~index_bits).view(np.float32)
    offset = _vertex((left.view(np.int32) & ~index_bits).view(np.float32), sampled,
                     (right.view(np.int32) & ~index_bits).view(np.float32))
    runner_up = (keys2 & ~index_bits).view(np.float32)
    return (keys1 & index_bits).astype(np.intp), offset, sampled, \
        (keys2 & index_bits).astype(np.intp), runner_up


def _polish(x, harmonics, n, phases, taylor, sample, offset):
    """Exact ``max |x|`` of the lobe around ``sample`` (series,) of each series ``x``.

    ``offset`` is the vertex in sample spacings. Returns (series,) values; the series the
    local polynomial leaves in doubt get :func:`refine_from_samples`.
    """
    top = max(int(np.max(harmonics)), 1)
    h = 2 * np.pi / n
    quanta = np.rint(offset * QUANTA).astype(np.intp)  # in [-QUANTA/2, QUANTA/2]
    z = x * phases.take((sample * QUANTA + quanta) % (n * QUANTA), axis=0)
    # (K + 1, series): p(e) = sum_k c_k e^k around t_q (a row-major product: numpy does a
    # product with a transposed operand without BLAS, ~50 times slower)
    c = (z.view(float) @ taylor.T).T
    with np.errstate(divide="ignore", invalid="ignore"):
        # p'(e) = c_1 + 2 c_2 e + 3 c_3 e^2 + ... = 0: the Newton step from e = 0, then one
        # fixed-point pass on the quadratic (Halley-like, error O(e^3) instead of O(e^2)).
        e = -0.5 * c[1] / c[2]
        e *= 3.0 * c[3]
        e += 2.0 * c[2]
        np.divide(-c[1], e, out=e)
    e[~np.isfinite(e)] = 0.0
    # p, p' and p''/2 at e by one Horner pass over the coefficients.
    p, d1, d2 = c[-1].copy(), np.zeros_like(e), np.zeros_like(e)
    for k in range(c.shape[0] - 2, -1, -1):
        d2 *= e
        d2 += d1
        d1 *= e
        d1 += p
        p *= e
        p += c[k]
    with np.errstate(divide="ignore", invalid="ignore"):
        step = -0.5 * d1 / d2  # next Newton step
    flat = (d1 == 0) & (d2 == 0)  # constant waveform (harmonic 0 alone, or zero)
    done = flat | (
        (top * np.abs(step) < STEP_TOL)
        & (top * np.abs(e) <= MODEL_RANGE)
        & (np.abs(quanta / QUANTA + e / h) <= 1.0)  # inside the bracket of the sample's neighbours
        & (p * d2 < 0)  # a maximum of |x|
    )
    best = np.abs(np.where(flat, p, p + 0.5 * d1 * step))  # p - p'^2 / (2 p'')
    rest = np.flatnonzero(~done)
    if rest.size:
        best[rest] = refine_from_samples(x[rest], harmonics, n, sample[rest], offset[rest])
    return best


def _other_lobes(x, harmonics, n, tables, best, slack, refined):
    """``best`` (series,) raised to the maxima of the other lobes that can beat it.

    Lobe after lobe, in double precision: the largest sample outside the windows of the lobes
    refined so far (``refined``, a list of (series,) sample indices) is refined where it
    comes within ``slack`` (the sampling error bound, (series,)) of ``best``, until no
    sample outside can (a pure harmonic l has 2 l equal lobes; rounding, not the sampling,
    then decides which is the top).
    """
    phases, taylor = tables
    wave = np.abs((x @ phases[::QUANTA].T).real)  # (series, time)
    gap = SAMPLES_PER_HARMONIC // 4
    lag = np.arange(-gap, gap + 1)
    hidden = np.zeros(wave.shape, dtype=bool)
    rows = np.arange(x.shape[0])[:, None]
    live = np.arange(x.shape[0])
    for _ in range(n):
        for centre in refined:  # hide the lobes refined so far (series of ``live``)
            hidden[live[:, None], (centre[:, None] + lag) % n] = True
        masked = np.where(hidden[live], 0.0, wave[live])
        top = np.argmax(masked, axis=1)
        can = np.flatnonzero(masked[rows[: live.size, 0], top] + slack[live] >= best[live])
        if can.size == 0:
            break
        live, top = live[can], top[can]
        y = wave[live[:, None], (top[:, None] + np.arange(-1, 2)) % n]
        best[live] = np.maximum(best[live], _polish(
            x[live], harmonics, n, phases, taylor, top, _vertex(y[:, 0], y[:, 1], y[:, 2])))
        refined = [top]
    return best


def periodic_extremes(amplitudes: np.ndarray, harmonics: np.ndarray, axis: int = -2):
    """Max of ``|Re sum_l X_l exp(i l tau)|`` over one period.

    Parameters
    ----------
    amplitudes : ndarray of complex, harmonics along ``axis``.
    harmonics : ndarray of int, shape (harmonic,)

    Returns
    -------
    ndarray
        ``amplitudes`` with ``axis`` reduced: the true maximum to round-off (checked against
        dense sampling), unless a third lobe comes within the sampling error (~2 %) of the
        top. See the module notes for the method.
    """
    harmonics = np.asarray(harmonics)
    x = np.moveaxis(np.asarray(amplitudes, dtype=complex), axis, -1)
    shape = x.shape[:-1]
    x = np.ascontiguousarray(x.reshape(-1, x.shape[-1]))
    if x.shape[0] == 0 or harmonics.size == 0:
        return np.zeros(shape)
    n = SAMPLES_PER_HARMONIC * max(int(np.max(harmonics)), 1)
    basis_t, phases, taylor, outside = _tables(tuple(int(h) for h in harmonics), n)
    pairs32t = x.view(float).T.astype(np.float32, order="C")  # (2 harmonic, series)
    first, offset, sampled, second, runner_up = _locate(pairs32t, n, basis_t, outside)
    best = _polish(x, harmonics, n, phases, taylor, first, offset)
    # The competing lobe needs refining only where it could win: a lobe of maximum M2 has a
    # sample within h / 2 of its top, at least M2 - DELTA max|x| (Bernstein), and
    # max|x| <= sampled / (1 - DELTA).
    margin = DELTA / (1 - DELTA) + SAMPLE_ROUND_OFF + 2.0 ** (_key_bits(n) - 22)
    need = np.flatnonzero(runner_up + margin * sampled >= best)
    if need.size:
        best[need] = _other_lobes(x[need], harmonics, n, (phases, taylor), best[need],
                                  margin * sampled[need], [first[need]])
    return best.reshape(shape)


# -- the fallback: damped Newton steps on the waveform itself -------------------------------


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


def _newton(re_x, im_x, harmonics, t0, h):
    """Refine ``t0`` (series,) to the nearby maximum of ``|x|`` (within ``h``); returns ``|x|``.

    Newton steps on ``x' = 0``, clipped to ``t0 +- h``, until ``l_max |step| < 1e-9`` (a few
    steps; a degenerate top with ``x'' = 0``, e.g. ``9 cos t - cos 3t`` at 0, converges only
    linearly, by 2/3 a step, so up to :data:`NEWTON_STEPS`).
    """
    t = t0.copy()
    lo, hi = t0 - h, t0 + h
    top = max(int(np.max(harmonics)), 1)
    for _ in range(NEWTON_STEPS):
        _, dx, ddx = _waves(re_x, im_x, harmonics, t)
        ddx[ddx == 0] = 1.0  # flat: no step (dx is zero there too, or the clip bounds it)
        step = dx / ddx
        t -= step
        np.minimum(t, hi, out=t)
        np.maximum(t, lo, out=t)
        if top * np.max(np.abs(step), initial=0.0) < 1e-9:
            break
    return np.abs(_waves(re_x, im_x, harmonics, t, derivatives=False))


def refine_from_samples(x, harmonics, n, sample, offset):
    """``max |x|`` near sample ``sample`` of ``n`` a period (series,), in double precision.

    One Newton step from the vertex ``t0 + offset h``, then at ``t`` with next step
    ``s = -x'/x''`` the stationary value ``x - x'^2 / (2 x'')`` where ``l_max |s| <
    STEP_TOL``; the other series get Newton steps from the sample until converged
    (:func:`_newton`), clipped to one spacing. Never below the (double precision) sample value.
    """
    re_x, im_x = np.ascontiguousarray(x.real.T), np.ascontiguousarray(x.imag.T)
    h = 2 * np.pi / n
    t0 = h * sample
    t = t0 + h * offset
    _, dx, ddx = _waves(re_x, im_x, harmonics, t)
    ddx[ddx == 0] = 1.0
    t -= dx / ddx
    np.clip(t, t0 - h, t0 + h, out=t)
    value, dx, ddx = _waves(re_x, im_x, harmonics, t)
    top = max(int(np.max(harmonics)), 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        step = -dx / ddx
        done = (top * np.abs(step) < STEP_TOL) & (np.abs(t + step - t0) <= h)
    best = np.abs(np.where(done, value + 0.5 * dx * step, value))
    rest = np.flatnonzero(~done)
    if rest.size:
        best[rest] = _newton(re_x[:, rest], im_x[:, rest], harmonics, t0[rest], h)
    return np.maximum(best, np.abs(_waves(re_x, im_x, harmonics, t0, derivatives=False)))
