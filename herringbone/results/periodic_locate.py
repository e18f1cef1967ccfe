"""Locating the lobes of many short harmonic series: the first pass of the periodic maximum.

Every waveform ``Re sum_l X_l exp(i l t)`` is sampled at ``SAMPLES_PER_HARMONIC l_max``
points a period in single precision, time-major (one real matrix product per chunk of
series), each sample's float32 bits cut to an integer sort key holding the sample index, so
that integer ``max`` over time gives the top sample and where it is, the competing lobe's
with the top's lobe hidden, and the third's (:func:`_locate`). The refinement in double
precision is :mod:`herringbone.results.periodic_max`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

# Samples per period, per highest harmonic order. The largest sample lies within
# (2 pi / S)^2 / 8 of the true maximum, relative (Bernstein: |x''| <= l_max^2 max|x|).
SAMPLES_PER_HARMONIC = 12
DELTA = (2 * np.pi / SAMPLES_PER_HARMONIC) ** 2 / 8  # sampling error bound, relative
# Single-precision samples, cut to sort keys (below), are within ~1e-6 + 2^(bits - 23) of
# max|x|: the competing-lobe test adds this much (relative) to its bound.
SAMPLE_ROUND_OFF = 1e-5
CHUNK_VALUES = 1 << 17  # samples per chunk (512 KiB of float32 and as much int32: in L2)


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


def _curvature_slack(x32, harmonics, n):
    """How far a lobe's top can exceed its nearest sample, (series,): ``h^2 / 8 max|x''|``.

    ``x32`` (series, harmonic) complex64. The nearest sample is within ``h / 2`` of the top,
    where ``x' = 0``, and ``|x''| <= sum_l l^2 |X_l|`` (a static part, l = 0, adds nothing).
    Much tighter than ``DELTA max|x|`` where a static load or a low harmonic dominates. In
    single precision (~1e-6 relative, covered by the factor 1 + 1e-6).
    """
    h = 2 * np.pi / n
    weight = (1 + 1e-6) * (h * h / 8) * np.asarray(harmonics, dtype=float) ** 2
    return np.abs(x32) @ weight.astype(np.float32)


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


@lru_cache(maxsize=8)
def _sample_rows(n: int, width: int) -> np.ndarray:
    """(n, width) int32: the sample index of every entry of a locate chunk, written out (a
    broadcast (n, 1) operand is buffered, twice as slow)."""
    rows = np.repeat(np.arange(n, dtype=np.int32), width).reshape(n, width)
    rows.flags.writeable = False
    return rows


@lru_cache(maxsize=16)
def _chunk_tables(n: int, width: int):
    """Flat-index tables of a time-major (n, width) locate chunk, kept between calls.

    Returns ``column`` (width,) ``arange``; ``before``, ``after`` (n,) the flat offsets of
    the samples before and after sample ``i`` (cyclic); ``lobe`` (n, 2 gap + 1) those of the
    lobe around ``i`` (:func:`_lobe_rows`). Add ``column`` to get an entry's flat index.
    """
    sample = np.arange(n)
    tables = (np.arange(width, dtype=np.intp), ((sample - 1) % n * width).astype(np.intp),
              ((sample + 1) % n * width).astype(np.intp),
              (_lobe_rows(n) * width).astype(np.intp))
    for table in tables:
        table.flags.writeable = False
    return tables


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
    second : ndarray of float32, shape (series,)
        Where the second comes within ``slack`` of the top: the vertex of the lobe to refine
        for it (:func:`_second_lobe`), or NaN where it is the flank of the top's lobe; inf
        elsewhere.
    at_second : ndarray of intp, shape (series,)
        That lobe's top sample (where ``second`` is finite).
    """
    count = pairs32t.shape[1]
    index_bits = (1 << _key_bits(n)) - 1
    key_mask = np.int32(0x7FFFFFFF & ~index_bits)  # sign bit and index bits cleared
    keys = np.zeros((3, count), np.int32)
    second = np.full(count, np.inf, np.float32)
    at_second = np.zeros(count, np.intp)
    left, right = np.empty(count, np.float32), np.empty(count, np.float32)
    close = np.float32(1 - 2 * _round_off(n))
    # Chunks keep the (time, series) samples in cache (large fresh arrays cost page faults).
    chunk = max(1, CHUNK_VALUES // n)
    buffer = np.empty(n * min(chunk, count), np.float32)
    rows = _sample_rows(n, min(chunk, count))
    close_by = []
    ends = np.array([0, 1, -2, -1])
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
        column, before, after, lobe = _chunk_tables(n, width)
        flat = wave.reshape(-1)
        left[part] = flat.take(before.take(i1) + column)
        right[part] = flat.take(after.take(i1) + column)
        # The first lobe hidden (key 0) for the competing lobe, in place: the samples are
        # not read again. One scattered write of 2 gap + 1 entries a column.
        at = lobe.take(i1, axis=0)
        at += column[:, None]
        window = flat.take(at)  # (width, 2 gap + 1): the hidden lobe, kept
        key.reshape(-1)[at] = 0
        k2 = key.max(axis=0)
        keys[0, part], keys[1, part] = k1, k2
        near = np.flatnonzero((k2 & key_mask).view(np.float32) + slack[part]
                              >= close * (k1 & key_mask).view(np.float32))
        if near.size:  # the second lobe can win, and a third only where the second can
            i2 = k2.take(near) & index_bits
            third = key.take(near, axis=1)
            _hide_lobe(third, i2, np.arange(near.size, dtype=np.int32), n)
            keys[2, lo + near] = third.max(axis=0)
            # The second's neighbours; one in the hidden lobe is that lobe's end.
            close_by.append((lo + near, flat.take(before.take(i2) + near),
                             flat.take(after.take(i2) + near),
                             window.take(near, axis=0)[:, ends]))
    if close_by:
        _second_lobe(second, at_second, keys, n, *(np.concatenate(y) for y in
                                                     zip(*close_by, strict=True)))
    value = (keys & ~index_bits).view(np.float32)
    offset = _vertex((left.view(np.int32) & ~index_bits).view(np.float32), value[0],
                     (right.view(np.int32) & ~index_bits).view(np.float32))
    return (keys & index_bits).astype(np.intp), value, offset, second, at_second


def _second_lobe(second, at_second, keys, n, near, y0, y2, ends):
    """The lobe to refine for the competing one, in place: ``second``, ``at_second``.

    ``near`` (m,) the series whose second lobe comes close; ``y0``, ``y2`` (m,) the sort keys
    (as float32) before and after its largest sample ``i2``; ``ends`` (m, 4) those of the
    two outer samples a side of the top's hidden lobe, taken before it was hidden. A
    neighbour in the hidden lobe reads its end. ``i2`` is refined where it is a local maximum
    of the samples; where it is the flank of a hidden end that is itself a local maximum,
    that end is (a separate lobe within a spacing or two of the window: the top's own lobe
    falls monotonically to its ends); otherwise it is the flank of the top's lobe (NaN).
    Float32's error counts for a maximum.
    """
    index_bits = (1 << _key_bits(n)) - 1
    gap = (_lobe_rows(n).shape[1] - 1) // 2
    i1, i2 = keys[0, near] & index_bits, keys[1, near] & index_bits
    high = i2 == (i1 + gap + 1) % n  # the sample before i2 is the hidden lobe's upper end
    low = i2 == (i1 - gap - 1) % n  # the sample after i2 is its lower end
    np.copyto(y0, ends[:, 3], where=high)
    np.copyto(y2, ends[:, 0], where=low)
    y0, y1, y2, ends = ((y.view(np.int32) & ~index_bits).view(np.float32)
                        for y in (y0, keys[1, near].view(np.float32), y2, ends))
    tol = np.float32(1 + 2 * _round_off(n))
    peak = (y1 * tol >= y0) & (y1 * tol >= y2)
    second[near] = np.where(peak, _vertex(y0, y1, y2), np.nan)
    at_second[near] = i2
    # The upper end (after the inner sample i1 + gap - 1, before i2), the lower (after i2).
    for side, end, inner, centre, after in ((high, y0, ends[:, 2], i1 + gap, False),
                                            (low, y2, ends[:, 1], i1 - gap, True)):
        up = np.flatnonzero(side & ~peak & (end * tol >= inner))
        left, right = (y1[up], inner[up]) if after else (inner[up], y1[up])
        second[near[up]] = _vertex(left, end[up], right)
        at_second[near[up]] = centre[up] % n
