"""The periodic maximum ``max_t |Re sum_l X_l exp(i l t)|`` of many short harmonic series.

Used for every dynamic force and deflection amplitude of a sweep (tens of thousands of series
of a few harmonics each), so it is written as a few whole-array passes over (series,
harmonic) complex blocks:

1. Locate (:mod:`herringbone.results.periodic_locate`): sample each waveform at ``12 l_max``
   points a period in single precision, each sample's bits cut to an integer sort key
   holding the sample index, so one ``max`` over time gives the top sample and where it is;
   the top's lobe (a quarter wave of the top harmonic either side) hidden, the competing
   lobe's. The top sample and its two neighbours give a parabola's vertex; where the
   competing lobe can win, its vertex too.
2. Refine in double precision (:func:`_polish`), every top lobe and those competing lobes in
   one pass, with no ``cos``/``sin`` at run time: rotate the coefficients to a tabulated
   phase ``t_q`` (a grid ``QUANTA`` times finer than the samples), ``Z_l = X_l exp(i l
   t_q)``; near ``t_q`` the waveform is its Taylor polynomial ``p(e) = sum_k c_k e^k``,
   ``c_k = Re sum_l Z_l (i l)^k / k!`` (one small product), exact to ``(l_max |e|)^(K+1) /
   (K+1)! sum_l |X_l|``. First at the vertex, in single precision: ``c_1 .. c_3`` and a
   Halley-like step on ``p'(e) = 0``; then at the table point nearest its end, in double:
   the step again and the stationary value ``p - p'^2 / (2 p'')``, exact to ``|p'''| |s|^3
   / 6`` with ``s = -p'/p''`` the next Newton step (``p'`` and ``p''`` to the lower orders
   that leaves room for, :func:`_horner`).
3. Other lobes: refined, lobe after lobe, wherever their largest sample comes within the
   sampling error ``h^2/8 sum_l l^2 |X_l|`` (and float32 round-off) of the best maximum so
   far; a static part that keeps the waveform's sign is taken out first
   (:func:`_static_shift`).

Series beyond ``2^+-SAFE_EXPONENT`` (float32's range, in the locate pass) are scaled by a
power of two first (:func:`_extremes`). A series whose refinement leaves doubt (next step
not tiny, outside the model's range, not a maximum of ``|x|``) is refined by Newton steps on
the waveform itself from the sample
(:func:`herringbone.results.periodic_newton.refine_from_samples`), and never falls below its
sample. Not seen: a second maximum hidden within a quarter wave of the top harmonic from a
refined lobe's top sample, unless its own top sample is the hidden lobe's end or, lobe after
lobe, the flank of one (:func:`_peak_or_hidden_end`).
"""

from __future__ import annotations

from functools import lru_cache
from math import factorial

import numpy as np

from herringbone.results.periodic_locate import (
    CHUNK_VALUES,
    SAMPLES_PER_HARMONIC,
    _curvature_slack,
    _locate,
    _round_off,
    _vertex,
)
from herringbone.results.periodic_newton import refine_from_samples

QUANTA = 96  # tabulated phases per sample spacing (rounding a point moves it <= h / 192)
# The refinement (_polish_block). First stage: one Halley-like step from the vertex on the
# cubic Taylor model (the vertex is up to ~0.09 / l_max off with 12 samples a period of
# l_max), moved at most LOBE_RANGE / l_max (0.3 h: the maximum stays in the lobe of its
# sample, |vertex - sample| <= h / 2). Second stage, from the table point nearest that
# (within h / 192 = 0.0027 / l_max, and the first step's error, ~(l_max e)^3 <= 0.001 /
# l_max): |e| <= MODEL_RANGE / l_max, where the degree-K polynomial is exact to
# (l_max |e|)^(K+1) / (K+1)! sum_l |X_l| = 4e-19 of it (K = 6, 0.008).
LOBE_RANGE = 0.3 * 2 * np.pi / SAMPLES_PER_HARMONIC
MODEL_RANGE = 0.008
TAYLOR_ORDER = 6  # degree K of p
SLOPE_ORDER = 5  # p' exact in c_1 .. c_5 (see _horner for what that leaves)
BEND_ORDER = 3  # p''/2 exact in c_2 .. c_4
STEP_TOL = 2e-6  # l_max |next Newton step| accepted (the stationary value's error: below)
POLISH_SERIES = 1 << 15  # series per refinement block (a whole block of _extremes)
BLOCK_CHUNKS = 3  # locate chunks of series per block of the whole computation
SAFE_EXPONENT = 100  # series beyond 2^+-100 are scaled by a power of two (_extremes)


@lru_cache(maxsize=8)
def _tables(harmonics: tuple, n: int):
    """Sampling bases, the fine phase table and the Taylor operator of one harmonic set.

    Returns
    -------
    basis_t : ndarray of float32, shape (n, 2 harmonic)
        Columns interleaved ``(cos l t, -sin l t)``: ``basis_t @ pairs`` samples
        ``Re sum_l X_l e^{ilt}``, ``pairs`` (2 harmonic, series) the rows ``Re X_l, Im X_l``
        (the transpose of a complex (series, harmonic) array viewed as float).
    basis : ndarray, shape (2 harmonic, n)
        The same in double precision, transposed.
    phase : ndarray of complex, shape ((n + 2) QUANTA, harmonic)
        ``exp(i l t)`` on the fine grid ``t = 2 pi m / (n QUANTA)``, ``m = -QUANTA .. (n + 1)
        QUANTA - 1`` (row ``m + QUANTA``: a point up to a spacing outside the period needs
        no ``mod``).
    taylor : ndarray, shape (TAYLOR_ORDER + 1, 2 harmonic)
        ``c_k = Re sum_l Z_l (i l)^k / k!`` as ``taylor @ Z.view(float).T`` for complex ``Z``
        (series, harmonic): ``Re[(a + i b) i^k] = a, -b, -a, b`` for ``k = 0, 1, 2, 3 (mod 4)``.
    phase32, slope32 : ndarray of complex64, float32
        ``phase`` and rows 1 .. 3 of ``taylor`` in single precision (the first step's guess).
    """
    order = np.asarray(harmonics, dtype=float)
    tau = 2 * np.pi * np.arange(n) / n
    arg = np.outer(order, tau)
    basis = np.stack([np.cos(arg), -np.sin(arg)], axis=1).reshape(-1, n)
    basis_t = np.ascontiguousarray(basis.T, dtype=np.float32)  # (n, 2 harmonic)
    fine = np.arange(-QUANTA, (n + 1) * QUANTA) % (n * QUANTA)
    phase = np.exp(1j * np.outer(2 * np.pi * fine / (n * QUANTA), order))
    k = np.arange(TAYLOR_ORDER + 1)
    scale = order[None, :] ** k[:, None] / np.array([factorial(int(j)) for j in k])[:, None]
    taylor = np.zeros((k.size, order.size, 2))
    taylor[:, :, 0] = scale * np.array([1.0, 0.0, -1.0, 0.0])[k % 4, None]
    taylor[:, :, 1] = scale * np.array([0.0, -1.0, 0.0, 1.0])[k % 4, None]
    taylor = taylor.reshape(k.size, -1)
    tables = (basis_t, basis, phase, taylor, phase.astype(np.complex64),
              taylor[1:4].astype(np.float32))
    for table in tables:
        table.flags.writeable = False
    return tables


def _polish(x, harmonics, n, tables, sample, offset, x32=None):
    """Exact ``max |x|`` of the lobe around ``sample`` (series,) of each series.

    ``x`` (series, harmonic) complex, C-contiguous, and ``x32`` the same in complex64 (made
    here if not given). ``offset`` is the vertex in sample spacings. Returns (series,)
    values; the series the local polynomial leaves in doubt get :func:`refine_from_samples`.
    Blocks of :data:`POLISH_SERIES` series.
    """
    if x32 is None:
        x32 = x.astype(np.complex64)
    count = sample.size
    if count <= POLISH_SERIES:
        return _polish_block(x, x32, harmonics, n, tables, sample, offset)
    best = np.empty(count)
    for lo in range(0, count, POLISH_SERIES):
        part = slice(lo, lo + POLISH_SERIES)
        best[part] = _polish_block(x[part], x32[part], harmonics, n, tables, sample[part],
                                   offset[part])
    return best


def _halley(c1, c2, c3):
    """Root of ``p'(e) = c1 + 2 c2 e + 3 c3 e^2`` near 0: the Newton step ``-c1 / (2 c2)``,
    then one fixed-point pass on the quadratic (error O(e^3) instead of O(e^2)). Not finite
    where ``c2`` or the denominator vanishes (the caller's tests catch it)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        e = -0.5 * c1 / c2
        e *= 3.0 * c3
        e += 2.0 * c2
        return np.divide(-c1, e, out=e)


def _horner(c, e):
    """``p``, ``p'`` and ``p''/2`` of ``p(e) = sum_k c_k e^k`` (c: (K + 1, series)) at ``e``.

    One synthetic-division pass; ``p'`` accumulates over the last :data:`SLOPE_ORDER` steps
    only and ``p''/2`` over the last :data:`BEND_ORDER`, which gives ``p' = sum_k min(k, S)
    c_k e^(k-1)`` and ``p''/2`` alike: with ``|c_k| <= l_max^k / k! sum_l |X_l|`` the terms
    dropped are below ``(l_max |e|)^S / (S + 1)! l_max sum_l |X_l|`` (p') and ``(l_max
    |e|)^B / (2 B!) l_max^2 sum_l |X_l|`` (p''/2). They enter only the correction ``-p'^2 /
    (2 p'') = p' s / 2`` (``s = -p'/p''``, ``l_max |s| <= STEP_TOL``), as ``|s| |dp'|`` and
    ``s^2 |d(p''/2)|``: at most 2e-6 * 0.008^5 / 6! and 4e-12 * 0.008^3 / 12, both below
    2e-19 of ``sum_l |X_l|`` (p itself is exact to 4e-19, see MODEL_RANGE).
    """
    p = c[-1].copy()
    d1, d2 = np.zeros_like(p), np.zeros_like(p)
    for k in range(c.shape[0] - 2, -1, -1):
        if k < BEND_ORDER:
            d2 *= e
            d2 += d1
        if k < SLOPE_ORDER:
            d1 *= e
            d1 += p
        p *= e
        p += c[k]
    return p, d1, d2


def _newton_step(d1, d2):
    """The next Newton step ``s = -p'/p'' = -d1 / (2 d2)`` on ``p'(e) = 0`` (``d1 = p'``,
    ``d2 = p''/2``, as :func:`_horner` returns them). Not finite where ``d2 = 0`` (a
    constant waveform, ``c_1 = c_2 = 0``, among them): the caller's tests fail there."""
    with np.errstate(divide="ignore", invalid="ignore"):
        step = np.divide(d1, d2)
    step *= -0.5
    return step


def _stationary_value(p, d1, step):
    """``p - p'^2 / (2 p'') = p + p' s / 2`` with ``s`` the next Newton step: the value at
    the stationary point of the local quadratic (exact for a quadratic ``p``)."""
    correction = d1 * step
    correction *= 0.5
    return np.add(p, correction, out=correction)


def _polish_block(x, x32, harmonics, n, tables, sample, offset):
    """:func:`_polish` of one block of series.

    Two rotations to tabulated phases (no ``cos``/``sin`` at run time), ``Z_l = X_l e^{i l
    t_q}``, each giving the Taylor coefficients of the waveform there by one small product:
    at the vertex, ``c_1 .. c_3`` and the Halley-like step (:func:`_halley`), in single
    precision (a guess: the second stage's tests judge the result); at the table
    point nearest its end, ``c_0 .. c_K``, the step again, and at its end ``p - p'^2 /
    (2 p'')``, the stationary value, exact to ``|p'''| |s|^3 / 6 <= STEP_TOL^3 / 6 sum_l
    |X_l|`` with ``s = -p'/p''`` the next step (``|p'''| <= l_max^3 sum_l |X_l|``).
    """
    _, _, phase, taylor, phase32, slope32 = tables
    top = max(int(np.max(harmonics)), 1)
    cells = n * QUANTA
    at = np.rint((sample + offset) * QUANTA).astype(np.intp)  # the vertex on the fine grid
    at += QUANTA  # the table's rows start a spacing early
    z32 = x32 * phase32.take(at, axis=0)
    e = _halley(*(slope32 @ z32.view(np.float32).T))
    reach = np.floor(LOBE_RANGE / top * cells / (2 * np.pi))
    e *= np.float32(cells / (2 * np.pi))
    np.fmax(np.fmin(e, reach, out=e), -reach, out=e)  # NaN (a flat point) moves by reach
    at += np.rint(e, out=e).astype(np.intp)
    z = x * phase.take(at, axis=0)
    c = taylor @ z.view(float).T  # (K + 1, series)
    e = _halley(c[1], c[2], c[3])
    p, d1, d2 = _horner(c, e)
    step = _newton_step(d1, d2)
    done = np.abs(step) < STEP_TOL / top
    done &= np.abs(e) <= MODEL_RANGE / top
    done &= p * d2 < 0  # a maximum of |x|
    best = np.abs(_stationary_value(p, d1, step))
    rest = np.flatnonzero(~done)
    if rest.size:
        best[rest] = refine_from_samples(x[rest].view(float).T, harmonics, n, sample[rest],
                                         offset[rest])
    return best


def _other_lobes(x, harmonics, n, tables, best, slack, refined):
    """``best`` (series,) raised to the maxima of the other lobes that can beat it.

    ``x`` (series, harmonic) complex. Lobe after lobe, in double precision: the largest sample
    outside the windows of the lobes looked at so far (``refined``, a list of (series,)
    sample indices) is refined where it comes within ``slack`` (the sampling error bound,
    (series,)) of ``best`` and is a local maximum of the samples (not the flank of a lobe
    already refined), until no sample outside can win (a pure harmonic l has 2 l equal
    lobes; rounding, not the sampling, then decides which is the top).
    """
    wave = np.abs(x.view(float) @ tables[1])  # (series, time)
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
        centre = _peak_or_hidden_end(wave, hidden, live, top)
        peak = np.flatnonzero(centre >= 0)  # not a flank
        y = wave[live[peak, None], (centre[peak, None] + np.arange(-1, 2)) % n]
        best[live[peak]] = np.maximum(best[live[peak]], _polish(
            x[live[peak]], harmonics, n, tables, centre[peak], _vertex(*y.T)))
        refined = [top]
    return best


def _peak_or_hidden_end(wave, hidden, live, top):
    """The sample to refine for the largest sample ``top`` (live,) outside the hidden lobes.

    ``top`` where it is a local maximum of the samples ``wave`` (series, time); where it is
    the flank of a neighbour that is hidden (the end of a lobe refined before) and itself a
    local maximum, that neighbour (a separate hump just inside the window: next to a twin
    lobe, where ``|x|`` repeats each half period, the competing-lobe pass sees only the
    twin); -1 for a plain flank.
    """
    n = wave.shape[1]
    y = wave[live[:, None], (top[:, None] + np.arange(-2, 3)) % n]
    centre = np.where((y[:, 2] >= y[:, 1]) & (y[:, 2] >= y[:, 3]), top, -1)
    for side in (-1, 1):
        end = (top + side) % n
        up = ((centre < 0) & (y[:, 2 + side] > y[:, 2]) & (y[:, 2 + side] >= y[:, 2 + 2 * side])
              & hidden[live, end])
        centre[up] = end[up]
    return centre


def _static_shift(x, harmonics):
    """Take out a static part that keeps the waveform's sign; returns what to add back.

    ``x`` (series, harmonic) complex. Where ``|X_0| >= C = sum_{l > 0} |X_l|`` the waveform
    never changes sign ``s``, and ``max |x| = |X_0| - C + max |C + s d(t)|`` with ``d`` the
    fluctuating part: ``x`` (changed in place) then holds ``C`` and ``s X_l``, whose samples
    float32 resolves (a static load far above the fluctuation would leave its lobes below
    float32's resolution). Returns the (series,) shift ``|X_0| - C`` (0 elsewhere), or None
    without a harmonic 0.
    """
    zero = np.flatnonzero(np.asarray(harmonics) == 0)
    if zero.size != 1:
        return None
    j = int(zero[0])
    mean = x[:, j].real.copy()
    live = np.asarray(harmonics) != 0
    swing = np.abs(x[:, live]).sum(axis=1)
    fixed = np.abs(mean) >= swing
    x[:, j] = np.where(fixed, swing, mean)
    x[:, live] *= np.where(fixed & (mean < 0), -1.0, 1.0)[:, None]
    return np.where(fixed, np.abs(mean) - swing, 0.0)


def _power_of_two(x):
    """Scale, in place, each series of ``x`` (series, harmonic) complex to ``max |Re, Im|`` in
    [1/2, 1) by a power of two (exact); returns the (series,) exponents to scale its maxima
    back by (:func:`numpy.ldexp`). Zero and non-finite series are left alone (exponent 0)."""
    big = np.abs(x.view(float)).max(axis=1, initial=0.0)
    exponent = np.where(np.isfinite(big), np.frexp(big)[1], 0)
    x *= np.ldexp(1.0, -exponent)[:, None]
    return exponent


def _normalize(x):
    """:func:`_power_of_two` of ``x`` where some part of it lies above ``2^SAFE_EXPONENT``.

    The locate pass samples in single precision: a series above ~1e38 overflows there (and
    ``p p''`` of the refinement in double beyond ~1e150), and then refines the wrong lobe,
    silently low. Two whole-array reductions decide; returns the exponents, or None.
    """
    v = x.view(float)
    limit = 2.0**SAFE_EXPONENT
    if v.size == 0 or (v.max() <= limit and -v.min() <= limit):
        return None
    return _power_of_two(x)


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
    a = np.moveaxis(np.asarray(amplitudes, dtype=complex), axis, -1)  # (..., harmonic)
    shape = a.shape[:-1]
    if a.size == 0 or harmonics.size == 0:
        return np.zeros(shape)
    n = SAMPLES_PER_HARMONIC * max(int(np.max(harmonics)), 1)
    tables = _tables(tuple(int(h) for h in harmonics), n)
    if not shape:
        return _extremes(a.reshape(1, -1).copy(), 1, harmonics, n, tables).reshape(shape)
    # Blocks along the first axis of about BLOCK_CHUNKS locate chunks of series: every
    # temporary stays small, in cache and reused (fresh megabyte arrays cost page faults).
    inner = int(np.prod(shape[1:], dtype=np.int64))
    rows = max(1, BLOCK_CHUNKS * max(1, CHUNK_VALUES // n) // max(inner, 1))
    best = np.empty(shape)
    for lo in range(0, shape[0], rows):
        part = a[lo:lo + rows]
        count = part.size // harmonics.size
        space = _space(count, harmonics.size)  # a copy (changed there)
        space[:count].reshape(part.shape)[...] = part
        best[lo:lo + rows] = _extremes(space, count, harmonics, n,
                                       tables).reshape(part.shape[:-1])
    return best


def _space(count: int, size: int) -> np.ndarray:
    """Room for ``count`` series of ``size`` harmonics (complex) and for the copies of their
    competing lobes after them (a tenth of the series on the sweeps; more take a
    concatenation in :func:`_extremes`)."""
    return np.empty((count + count // 4 + 1, size), complex)


def _extremes(space, count, harmonics, n, tables, scaled=False):
    """:func:`periodic_extremes` of ``space[:count]`` (series, harmonic) complex (changed):
    (series,). The rows after ``count`` are room for the competing lobes' copies. Series far
    above float32's range are scaled first (:func:`_normalize`); those whose maximum comes
    out below ``2^-SAFE_EXPONENT`` (their float32 samples losing bits, or zero) are done
    again scaled (``scaled``: already, no second check)."""
    x = space[:count]
    exponent = None if scaled else _normalize(x)
    shift = _static_shift(x, harmonics)
    space32 = np.empty(space.shape, np.complex64)
    x32 = space32[:count]
    x32[...] = x
    # A lobe outside the refined ones can win only if its largest sample comes within
    # ``slack`` of the best maximum so far (see _curvature_slack and _round_off).
    curvature = _curvature_slack(x32, harmonics, n)
    pairs32 = x32.view(np.float32).T.copy()  # (2 harmonic, series): a contiguous operand
    index, value, offset, second, at_second = _locate(pairs32, n, tables[0], curvature)
    # The competing lobe can win only if its largest sample comes within ``slack`` of the
    # best maximum, which is at least the top sample (to the float32 round-off): those
    # series (``second`` finite where not a flank) get it refined in the same pass as every
    # top lobe, their rows copied after the others.
    peak = np.flatnonzero(np.isfinite(second))
    end = count + peak.size
    if end <= space.shape[0]:
        space[count:end], space32[count:end] = x[peak], x32[peak]
        rows, rows32 = space[:end], space32[:end]
    else:
        rows, rows32 = np.concatenate([x, x[peak]]), np.concatenate([x32, x32[peak]])
    both = _polish(rows, harmonics, n, tables, np.concatenate([index[0], at_second[peak]]),
                   np.concatenate([offset, second[peak]]), rows32)
    best = both[:count]
    best[peak] = np.maximum(best[peak], both[count:])
    need = np.flatnonzero(second != np.inf)
    if need.size:
        slack = curvature[need] + _round_off(n) * value[0, need]
        third = value[2, need] + slack >= best[need]
        more = need[third]
        if more.size:  # a third lobe, and perhaps more (a pure harmonic l has 2 l)
            best[more] = _other_lobes(x[more], harmonics, n, tables, best[more], slack[third],
                                      [index[0, more], index[1, more]])
    if not scaled:
        low = np.flatnonzero(best < 2.0**-SAFE_EXPONENT)
        low = low[np.any(x[low] != 0, axis=1)]
        if low.size:
            again = _space(low.size, harmonics.size)
            again[:low.size] = x[low]
            power = _power_of_two(again[:low.size])
            best[low] = np.ldexp(_extremes(again, low.size, harmonics, n, tables, True), power)
    if shift is not None:
        best += shift
    if exponent is not None:
        best = np.ldexp(best, exponent)
    return best
