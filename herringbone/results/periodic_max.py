"""The periodic maximum ``max_t |Re sum_l X_l exp(i l t)|`` of many short harmonic series.

Used for every dynamic force and deflection amplitude of a sweep (tens of thousands of series
of a few harmonics each), so it is written as a few whole-array passes:

1. Locate (:func:`_locate`): sample each waveform at ``16 l_max`` points a period in single
   precision, time-major (one real matrix product per chunk), each sample's bits cut to an
   integer sort key holding the sample index, so one ``max`` over time gives the top sample
   and where it is; the top's lobe masked, the competing lobe's. The top sample and its two
   neighbours give a parabola's vertex.
2. Refine in double precision from that bracket (:func:`_polish`): rotate the coefficients
   to the vertex, rounded to a tabulated phase (``cos``, ``sin`` on a grid ``QUANTA`` times
   finer than the samples, so none at run time), ``Z_l = X_l exp(i l t_q)``. Near ``t_q``
   the waveform is its Taylor polynomial ``p(e) = sum_k c_k e^k`` with ``c_k = Re sum_l Z_l
   (i l)^k / k!`` (two small products), exact to ``(l_max |e|)^(K+1) / (K+1)! sum_l |X_l|``.
   A Halley-like step on ``p'(e) = 0`` from ``e = 0`` (the root of p's quadratic Taylor
   model), then the stationary value ``p - p'^2 / (2 p'')`` at that point, exact to
   ``O(p''' s^3)`` with ``s = -p'/p''`` the next Newton step.
3. Other lobes: refined, lobe after lobe, wherever their largest sample comes within the
   sampling error ``h^2/8 sum_l l^2 |X_l|`` (and float32 round-off) of the best maximum so
   far (:func:`_curvature_slack`); a static part that keeps the waveform's sign is taken out
   first (:func:`_static_shift`).

A series whose refinement leaves doubt (next step not tiny, outside the model's range, not a
maximum of ``|x|``) is refined by Newton steps on the waveform itself from the sample
(:func:`refine_from_samples`), and never falls below its sample. Not seen: a second maximum
hidden within a quarter wave of the top harmonic from a refined lobe's top sample.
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
QUANTA = 64  # tabulated phases per sample spacing (rounding the vertex moves it <= h / 128)
TAYLOR_ORDER = 8  # degree K of the local polynomial
# Model range: (l_max |e|)^9 / 9! <= 3e-17 for l_max |e| <= 0.06 (the vertex is ~0.02 off).
MODEL_RANGE = 0.06
STEP_TOL = 1e-4  # l_max |Newton step| below which the stationary value is exact to ~1e-12
NEWTON_STEPS = 80  # at most, in the fallback
POLISH_SERIES = 4096  # series per refinement block (its temporaries, ~1 MiB, in cache)
BLOCK_CHUNKS = 3  # locate chunks of series per block of the whole computation


@lru_cache(maxsize=8)
def _tables(harmonics: tuple, n: int):
    """Sampling bases, fine phase tables and Taylor operators of one harmonic set.

    Returns
    -------
    basis_t : ndarray of float32, shape (n, 2 harmonic)
        Columns interleaved ``(cos l t, -sin l t)``: ``basis_t @ pairs`` samples
        ``Re sum_l X_l e^{ilt}``, ``pairs`` (2 harmonic, series) the rows ``Re X_l, Im X_l``.
    basis : ndarray, shape (2 harmonic, n)
        The same in double precision, transposed.
    cos_fine, sin_fine : ndarray, shape (harmonic, n QUANTA)
        ``cos l t``, ``sin l t`` on the fine grid ``t = 2 pi m / (n QUANTA)``.
    even, odd : ndarray, shape (TAYLOR_ORDER // 2 + 1, harmonic), (TAYLOR_ORDER // 2 ..)
        ``c_k = Re sum_l Z_l (i l)^k / k!``: ``c_even = even @ Re Z``, ``c_odd = odd @ Im Z``
        (``Re[(a + i b) i^k] = a, -b, -a, b`` for ``k = 0, 1, 2, 3 (mod 4)``).
    """
    order = np.asarray(harmonics, dtype=float)
    tau = 2 * np.pi * np.arange(n) / n
    arg = np.outer(order, tau)
    basis = np.stack([np.cos(arg), -np.sin(arg)], axis=1).reshape(-1, n)
    basis_t = np.ascontiguousarray(basis.T, dtype=np.float32)  # (n, 2 harmonic)
    fine = np.outer(order, 2 * np.pi * np.arange(n * QUANTA) / (n * QUANTA))
    cos_fine, sin_fine = np.cos(fine), np.sin(fine)
    k = np.arange(TAYLOR_ORDER + 1)
    scale = order[None, :] ** k[:, None] / np.array([factorial(int(j)) for j in k])[:, None]
    even = scale[0::2] * np.where(k[0::2] % 4 == 0, 1.0, -1.0)[:, None]
    odd = scale[1::2] * np.where(k[1::2] % 4 == 1, -1.0, 1.0)[:, None]
    tables = (basis_t, basis, cos_fine, sin_fine, even, odd)
    for table in tables:
        table.flags.writeable = False
    return tables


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


def _curvature_slack(pairs, harmonics, n):
    """How far a lobe's top can exceed its nearest sample, (series,): ``h^2 / 8 max|x''|``.

    The nearest sample is within ``h / 2`` of the top, where ``x' = 0``, and
    ``|x''| <= sum_l l^2 |X_l|`` (a static part, l = 0, adds nothing). Much tighter than
    ``DELTA max|x|`` where a static load or a low harmonic dominates.
    """
    h = 2 * np.pi / n
    return (h * h / 8) * (np.asarray(harmonics, dtype=float) ** 2 @ _sizes(pairs))


def _sizes(pairs):
    """``|X_l|`` (harmonic, series) of the (Re, Im) rows (``np.hypot`` is three times slower)."""
    size = pairs[0::2] * pairs[0::2]
    size += pairs[1::2] * pairs[1::2]
    return np.sqrt(size, out=size)


def _round_off(n: int) -> float:
    """Relative error of the float32 sort keys (6 products of float32 round-off, ~1e-6,
    and the cleared index bits, 2^(bits - 23))."""
    return SAMPLE_ROUND_OFF + 2.0 ** (_key_bits(n) - 22)


@lru_cache(maxsize=8)
def _lobe_rows(n: int) -> np.ndarray:
    """(n, 2 gap + 1) int32: the samples of the lobe around each sample ``i``, ``i + lag``
    (mod ``n``) for ``|lag| <= gap = SAMPLES_PER_HARMONIC // 4`` (a quarter wave of the top
    harmonic)."""
    gap = SAMPLES_PER_HARMONIC // 4
    rows = (np.arange(n)[:, None] + np.arange(-gap, gap + 1)[None, :]) % n
    rows = rows.astype(np.int32)
    rows.flags.writeable = False
    return rows


def _hide_lobe(keys, centre, columns, n):
    """Zero, in place, the sort keys of the lobe around sample ``centre`` of each column.

    ``keys`` (n, width) time-major, C-contiguous; ``centre`` (width,) sample indices;
    ``columns`` (width,) int32 ``arange(width)``. One scattered write of ``2 gap + 1``
    entries a column (cheaper than masking all ``n`` samples, and no transposed read).
    """
    at = _lobe_rows(n).take(centre, axis=0)  # (width, 2 gap + 1)
    at *= keys.shape[1]
    at += columns[:, None]
    keys.reshape(-1)[at] = 0


def _locate(pairs32t, n, basis_t, slack):
    """The three largest lobes' top samples per series, and the top's vertex offset.

    ``pairs32t`` (2 harmonic, series) float32. The samples are kept time-major (time,
    series), where the reductions over time run along contiguous rows, and each sample's
    float32 bits are turned into a sort key: the sign bit and the low mantissa bits cleared
    (``|x|`` to within 2^-17 relative for 48 samples), the sample index written into those
    bits. One integer ``max`` over time then gives the largest sample and where it is; with
    the top's lobe hidden, the competing lobe's; with that one's hidden too (only where it
    comes within ``slack`` (series,) of the top), the third's.

    Returns
    -------
    index : ndarray of intp, shape (3, series)
        Sample index of the top, second and third lobe's largest sample.
    value : ndarray of float32, shape (3, series)
        Their ``|x|`` (the third 0 where not looked for).
    offset : ndarray of float32, shape (series,)
        The top's parabola vertex, in sample spacings.
    """
    count = pairs32t.shape[1]
    index_bits = (1 << _key_bits(n)) - 1
    key_mask = np.int32(0x7FFFFFFF & ~index_bits)  # sign bit and index bits cleared
    keys = np.zeros((3, count), np.int32)
    left, right = np.empty(count, np.float32), np.empty(count, np.float32)
    close = np.float32(1 - 2 * _round_off(n))
    # Chunks keep the (time, series) samples in cache (large fresh arrays cost page faults).
    chunk = max(1, CHUNK_VALUES // n)
    size = n * min(chunk, count)
    buffer = np.empty(size, np.float32)
    # The sample index of every entry, written out (a broadcast (n, 1) operand is buffered,
    # twice as slow).
    rows = np.repeat(np.arange(n, dtype=np.int32), min(chunk, count)).reshape(n, -1)
    for lo in range(0, count, chunk):
        width = min(chunk, count - lo)
        part = slice(lo, lo + width)
        wave = buffer[: n * width].reshape(n, width)
        np.matmul(basis_t, pairs32t[:, part], out=wave)
        key = wave.view(np.int32)
        np.bitwise_and(key, key_mask, out=key)  # |x| to 2^-17, low bits free
        np.bitwise_or(key, rows[:, :width], out=key)  # ... holding the sample index
        k1 = key.max(axis=0)
        i1 = k1 & index_bits
        # Gathers by flat index (np.take on 1-D is several times cheaper than 2-D indexing).
        flat, column = wave.reshape(-1), np.arange(width, dtype=np.int32)
        left[part] = flat.take(((i1 - 1) % n) * width + column)
        right[part] = flat.take(((i1 + 1) % n) * width + column)
        # The first lobe hidden (key 0) for the competing lobe, in place: the samples are
        # not read again.
        _hide_lobe(key, i1, column, n)
        k2 = key.max(axis=0)
        keys[0, part], keys[1, part] = k1, k2
        near = np.flatnonzero((k2 & key_mask).view(np.float32) + slack[part]
                              >= close * (k1 & key_mask).view(np.float32))
        if near.size:  # a third lobe can win only where the second comes this close
            third = key.take(near, axis=1)
            _hide_lobe(third, k2.take(near) & index_bits, np.arange(near.size, dtype=np.int32), n)
            keys[2, lo + near] = third.max(axis=0)
    value = (keys & ~index_bits).view(np.float32)
    offset = _vertex((left.view(np.int32) & ~index_bits).view(np.float32), value[0],
                     (right.view(np.int32) & ~index_bits).view(np.float32))
    return (keys & index_bits).astype(np.intp), value, offset


def _polish(pairs, harmonics, n, tables, sample, offset):
    """Exact ``max |x|`` of the lobe around ``sample`` (series,) of each series.

    ``pairs`` (2 harmonic, series): rows ``Re X_l, Im X_l``. ``offset`` is the vertex in
    sample spacings. Returns (series,) values; the series the local polynomial leaves in
    doubt get :func:`refine_from_samples`. Blocks of :data:`POLISH_SERIES` series: the
    (Taylor order, series) temporaries stay in cache and their memory is reused.
    """
    count = sample.size
    if count <= POLISH_SERIES:
        return _polish_block(pairs, harmonics, n, tables, sample, offset)
    best = np.empty(count)
    for lo in range(0, count, POLISH_SERIES):
        part = slice(lo, lo + POLISH_SERIES)
        best[part] = _polish_block(pairs[:, part], harmonics, n, tables, sample[part],
                                   offset[part])
    return best


def _polish_block(pairs, harmonics, n, tables, sample, offset):
    """:func:`_polish` of one block of series."""
    _, _, cos_fine, sin_fine, even, odd = tables
    top = max(int(np.max(harmonics)), 1)
    quanta = np.rint(offset * QUANTA).astype(np.intp)  # in [-QUANTA/2, QUANTA/2]
    at = (sample * QUANTA + quanta) % (n * QUANTA)
    cos_l, sin_l = cos_fine.take(at, axis=1), sin_fine.take(at, axis=1)  # (harmonic, series)
    re, im = pairs[0::2], pairs[1::2]
    # Z_l = X_l exp(i l t_q), and p(e) = sum_k c_k e^k around t_q: (K + 1, series)
    z_re, z_im = re * cos_l, re * sin_l
    z_re -= im * sin_l
    z_im += im * cos_l
    c = np.empty((TAYLOR_ORDER + 1, z_re.shape[1]))
    np.matmul(even, z_re, out=c[0::2])
    np.matmul(odd, z_im, out=c[1::2])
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
    for k in range(TAYLOR_ORDER - 1, -1, -1):
        d2 *= e
        d2 += d1
        d1 *= e
        d1 += p
        p *= e
        p += c[k]
    with np.errstate(divide="ignore", invalid="ignore"):
        step = -0.5 * d1 / d2  # next Newton step
    flat = (d1 == 0) & (d2 == 0)  # constant waveform (harmonic 0 alone, or zero)
    # |e| <= MODEL_RANGE / l_max is well inside the sample's bracket (+- h / 2 from t_q).
    done = flat | (
        (np.abs(step) < STEP_TOL / top) & (np.abs(e) <= MODEL_RANGE / top) & (p * d2 < 0)
    )
    best = np.abs(np.where(flat, p, p + 0.5 * d1 * step))  # p - p'^2 / (2 p'')
    rest = np.flatnonzero(~done)
    if rest.size:
        best[rest] = refine_from_samples(pairs[:, rest], harmonics, n, sample[rest],
                                         offset[rest])
    return best


def _sample_values(pairs, sample, tables):
    """``Re sum_l X_l exp(i l t)`` at sample ``sample`` (series,) of the grid, double precision."""
    at = sample * QUANTA
    return (pairs[0::2] * tables[2].take(at, axis=1)
            - pairs[1::2] * tables[3].take(at, axis=1)).sum(axis=0)


def _other_lobes(pairs, harmonics, n, tables, best, slack, refined):
    """``best`` (series,) raised to the maxima of the other lobes that can beat it.

    Lobe after lobe, in double precision: the largest sample outside the windows of the lobes
    looked at so far (``refined``, a list of (series,) sample indices) is refined where it
    comes within ``slack`` (the sampling error bound, (series,)) of ``best`` and is a local
    maximum of the samples (not the flank of a lobe already refined), until no sample outside
    can win (a pure harmonic l has 2 l equal lobes; rounding, not the sampling, then decides
    which is the top).
    """
    wave = np.abs(pairs.T @ tables[1])  # (series, time)
    gap = SAMPLES_PER_HARMONIC // 4
    lag = np.arange(-gap, gap + 1)
    hidden = np.zeros(wave.shape, dtype=bool)
    live = np.arange(wave.shape[0])
    for _ in range(n):
        for centre in refined:  # hide the lobes refined so far (series of ``live``)
            hidden[live[:, None], (centre[:, None] + lag) % n] = True
        masked = np.where(hidden[live], 0.0, wave[live])
        top = np.argmax(masked, axis=1)
        can = np.flatnonzero(masked[np.arange(live.size), top] + slack[live] >= best[live])
        if can.size == 0:
            break
        live, top = live[can], top[can]
        y = wave[live[:, None], (top[:, None] + np.arange(-1, 2)) % n]
        peak = np.flatnonzero((y[:, 1] >= y[:, 0]) & (y[:, 1] >= y[:, 2]))  # not a flank
        best[live[peak]] = np.maximum(best[live[peak]], _polish(
            pairs[:, live[peak]], harmonics, n, tables, top[peak], _vertex(*y[peak].T)))
        refined = [top]
    return best


def _static_shift(pairs, harmonics):
    """Take out a static part that keeps the waveform's sign; returns what to add back.

    Where ``|X_0| >= C = sum_{l > 0} |X_l|`` the waveform never changes sign ``s``, and
    ``max |x| = |X_0| - C + max |C + s d(t)|`` with ``d`` the fluctuating part: ``pairs``
    (changed in place) then holds ``C`` and ``s X_l``, whose samples float32 resolves (a
    static load far above the fluctuation would leave its lobes below float32's
    resolution). Returns the (series,) shift ``|X_0| - C`` (0 elsewhere), or None without
    a harmonic 0.
    """
    zero = np.flatnonzero(np.asarray(harmonics) == 0)
    if zero.size != 1:
        return None
    j = int(zero[0])
    mean = pairs[2 * j].copy()
    live = np.asarray(harmonics) != 0
    swing = _sizes(pairs)[live].sum(axis=0)
    fixed = np.abs(mean) >= swing
    sign = np.where(mean < 0, -1.0, 1.0)
    pairs[2 * j] = np.where(fixed, swing, mean)
    pairs[2 * j + 1] = 0.0
    flip = np.repeat(live, 2)
    pairs[flip] *= np.where(fixed, sign, 1.0)
    return np.where(fixed, np.abs(mean) - swing, 0.0)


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
        dense sampling polished from every nearly-top lobe). See the module notes for the
        method.
    """
    harmonics = np.asarray(harmonics)
    a = np.moveaxis(np.asarray(amplitudes, dtype=complex), axis, 0)  # (harmonic, ...)
    shape = a.shape[1:]
    if a.size == 0 or harmonics.size == 0:
        return np.zeros(shape)
    n = SAMPLES_PER_HARMONIC * max(int(np.max(harmonics)), 1)
    tables = _tables(tuple(int(h) for h in harmonics), n)
    if not shape:
        return _extremes(a[:, None], harmonics, n, tables).reshape(shape)
    # Blocks along the first axis of about BLOCK_CHUNKS locate chunks of series: every
    # temporary stays small, in cache and reused (fresh megabyte arrays cost page faults).
    inner = int(np.prod(shape[1:], dtype=np.int64))
    rows = max(1, BLOCK_CHUNKS * max(1, CHUNK_VALUES // n) // max(inner, 1))
    best = np.empty(shape)
    for lo in range(0, shape[0], rows):
        part = a[:, lo:lo + rows]
        best[lo:lo + rows] = _extremes(part, harmonics, n, tables).reshape(part.shape[1:])
    return best


def _extremes(a, harmonics, n, tables):
    """:func:`periodic_extremes` of ``a`` (harmonic, ...) complex, flattened: (series,)."""
    split = np.empty((harmonics.size, 2) + a.shape[1:])
    split[:, 0], split[:, 1] = a.real, a.imag
    pairs = split.reshape(2 * harmonics.size, -1)  # (2 harmonic, series): Re X_l, Im X_l
    shift = _static_shift(pairs, harmonics)
    # A lobe outside the refined ones can win only if its largest sample comes within
    # ``slack`` of the best maximum so far (see _curvature_slack and _round_off).
    curvature = _curvature_slack(pairs, harmonics, n)
    index, value, offset = _locate(pairs.astype(np.float32), n, tables[0],
                                   curvature.astype(np.float32))
    # The competing lobe can win only if its largest sample comes within ``slack`` of the
    # best maximum, which is at least the top sample (to the float32 round-off): those
    # series get it refined in the same pass as every top lobe (one call, not two).
    round_off = _round_off(n)
    slack = curvature + round_off * value[0]
    need = np.flatnonzero(value[1] + slack >= (1 - 2 * round_off) * value[0])
    sub, at = pairs[:, need], index[1, need]
    y = np.abs([_sample_values(sub, (at + j) % n, tables) for j in (-1, 0, 1)])
    peak = np.flatnonzero((y[1] >= y[0]) & (y[1] >= y[2]))  # not a flank of the top's
    count = index.shape[1]
    both = _polish(np.concatenate([pairs, sub[:, peak]], axis=1), harmonics, n, tables,
                   np.concatenate([index[0], at[peak]]),
                   np.concatenate([offset, _vertex(*y[:, peak])]))
    best = both[:count]
    best[need[peak]] = np.maximum(best[need[peak]], both[count:])
    if need.size:
        more = need[value[2, need] + slack[need] >= best[need]]
        if more.size:  # a third lobe, and perhaps more (a pure harmonic l has 2 l)
            best[more] = _other_lobes(pairs[:, more], harmonics, n, tables, best[more],
                                      slack[more], [index[0, more], index[1, more]])
    if shift is not None:
        best += shift
    return best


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

    Newton steps on ``x' = 0``, clipped to ``t0 +- h``, each series until it moves less than
    ``1e-9 / l_max`` (a few steps; a degenerate top with ``x'' = 0``, e.g. ``9 cos t - cos 3t``
    at 0, converges only linearly, by 2/3 a step, so up to :data:`NEWTON_STEPS`).
    """
    t = t0.copy()
    lo, hi = t0 - h, t0 + h
    top = max(int(np.max(harmonics)), 1)
    live = np.arange(t.size)
    for _ in range(NEWTON_STEPS):
        _, dx, ddx = _waves(re_x[:, live], im_x[:, live], harmonics, t[live])
        ddx[ddx == 0] = 1.0  # flat: no step (dx is zero there too, or the clip bounds it)
        new = np.clip(t[live] - dx / ddx, lo[live], hi[live])
        moved = np.abs(new - t[live])
        t[live] = new
        live = live[top * moved >= 1e-9]  # a series held at the bracket's end stops too
        if live.size == 0:
            break
    return np.abs(_waves(re_x, im_x, harmonics, t, derivatives=False))


def refine_from_samples(pairs, harmonics, n, sample, offset):
    """``max |x|`` near sample ``sample`` of ``n`` a period (series,), in double precision.

    ``pairs`` (2 harmonic, series): rows ``Re X_l, Im X_l``. One Newton step from the vertex
    ``t0 + offset h``, then at ``t`` with next step ``s = -x'/x''`` the stationary value
    ``x - x'^2 / (2 x'')`` where ``l_max |s| < STEP_TOL``; the other series get Newton steps
    from the sample until converged (:func:`_newton`), clipped to one spacing. Never below
    the (double precision) sample value.
    """
    re_x, im_x = np.ascontiguousarray(pairs[0::2]), np.ascontiguousarray(pairs[1::2])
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
