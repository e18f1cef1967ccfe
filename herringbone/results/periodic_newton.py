"""Newton steps on the waveform itself: the fallback of the periodic maximum.

Where the tabulated Taylor refinement of :mod:`herringbone.results.periodic_max` leaves
doubt (next step not tiny, outside its model's range, not a maximum of ``|x|``, flat tops
with ``x'' = 0``), the lobe is refined here from its sample, in double precision, with
``cos`` and ``sin`` evaluated at run time.
"""

from __future__ import annotations

import numpy as np

from herringbone.results.periodic_locate import SAMPLES_PER_HARMONIC

STEP_TOL = 1e-4  # l_max |Newton step| below which the stationary value is exact to ~1e-12
NEWTON_STEPS = 80  # at most
DENSE = 16  # points per sample spacing of the window search (_window_search)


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
    """Refine ``t0`` (series,) to the nearby maximum of ``|x|`` (within ``h``, a scalar or
    (series,)); returns ``|x|``.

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


def _window_search(re_x, im_x, harmonics, t0, h):
    """``max |x|`` over the lobe window ``t0 +- (gap + 1) h`` (gap: a quarter wave of the top
    harmonic, the part of the samples hidden around a top), (series,).

    :data:`DENSE` points a spacing in double precision, then Newton steps from the largest,
    clipped to one of those spacings. A flat or double-humped top (``x''`` near 0, e.g. ``cos
    t + a cos 3t`` with ``a`` near ``-1/9``) can hold a higher hump between the samples beside
    the one refined, which Newton steps from the sample miss. Every value returned is
    ``|x|`` somewhere, so never above the true maximum.
    """
    reach = SAMPLES_PER_HARMONIC // 4 + 1
    step = h / DENSE
    offsets = step * np.arange(-reach * DENSE, reach * DENSE + 1)
    count = t0.size
    tau = (t0[:, None] + offsets).ravel()  # (series * point,)
    wave = np.abs(_waves(np.repeat(re_x, offsets.size, axis=1),
                         np.repeat(im_x, offsets.size, axis=1), harmonics, tau,
                         derivatives=False)).reshape(count, offsets.size)
    top = np.argmax(wave, axis=1)
    start = t0 + offsets[top]
    return np.maximum(wave[np.arange(count), top],
                      _newton(re_x, im_x, harmonics, start, np.full(count, step)))


def refine_from_samples(pairs, harmonics, n, sample, offset):
    """``max |x|`` near sample ``sample`` of ``n`` a period (series,), in double precision.

    ``pairs`` (2 harmonic, series): rows ``Re X_l, Im X_l``. One Newton step from the vertex
    ``t0 + offset h``, then at ``t`` with next step ``s = -x'/x''`` the stationary value
    ``x - x'^2 / (2 x'')`` where ``l_max |s| < STEP_TOL``; the other series get Newton steps
    from the sample until converged (:func:`_newton`), clipped to one spacing. Never below
    the (double precision) sample value, nor the lobe window's densely sampled maximum
    (:func:`_window_search`).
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
    best = np.maximum(best, np.abs(_waves(re_x, im_x, harmonics, t0, derivatives=False)))
    return np.maximum(best, _window_search(re_x, im_x, harmonics, t0, h))
