"""The fast harmonic-balance sweep: reused Newton matrices and pole-residue receptances.

Same equations, residuals and convergence tests as the reference
:func:`herringbone.analysis.ntv.harmonic_balance.hb_sweep`; only the
linear algebra is cheaper, so every point equals the reference to the Newton tolerance:

* **chord steps**: the LU factors of the Newton matrix ``I - R dN/dx`` are kept and reused
  over iterations, smoothing stages and sweep points (the previous point's matrix is a close
  approximation of the next one's); a step that does not reduce the residual to ``SLOW`` of
  its value refactors at the current iterate and takes a full (line-searched) Newton step.
  Convergence is judged on the true residual, so a stale matrix costs iterations, never
  accuracy;
* **points in contact** (no mesh separates, the linear time-varying / Hill problem
  ``J x = b``): flexible GMRES right-preconditioned by the kept factors of an earlier
  point's ``J`` (applied in single precision), from the quadratic extrapolation of the
  previous solutions, to ``LINEAR_TOL``; a point that needs many iterations has its own
  ``J`` factorised for the next ones;
* **separated points**: the meshes that stay in contact are condensed out of the Newton
  matrix (:mod:`~herringbone.analysis.ntv.condensed`), and a retry with twice the
  harmonics starts its homotopy from the first stage of the failed one;
* **receptances** by the pole-residue form
  (:class:`~herringbone.analysis.ntv.poles.PoleReceptance`): the dense ``R_l`` of a point
  from one (mesh x pole x mesh) product per order instead of block solves, element forces
  from the same modal amplitudes (the separated points, few and with more orders, keep
  the block solves of the reference).

The unknowns stay the mesh-space harmonics (``16 (2H + 1)`` for 16 meshes): the structure
is condensed into ``R_l`` exactly, the Newton matrix never sees the DOF set.
"""

from __future__ import annotations

import numpy as np

from herringbone.analysis.ntv.condensed import (
    CONTACT_TOL,
    MIN_CONDENSED,
    NEAR_EXACT,
    Condensation,
    CondensedFactor,
    DenseFactor,
    contact_deviation,
)
from herringbone.analysis.ntv.harmonic_balance import (
    LINEAR_HARMONICS,
    NEWTON_MAX_ITER,
    NEWTON_TOL,
    NONLINEAR_HARMONICS,
    HarmonicBalance,
    HbPoint,
    HbSweep,
)
from herringbone.analysis.ntv.operator import NtvSystem
from herringbone.analysis.ntv.poles import PoleReceptance

SLOW = 0.5  # a chord step must cut the residual to this fraction, else refactor
CHORD_STEPS = 3  # steps allowed per Newton matrix the reference would factorise
STALL = 10  # Newton matrices after which a stage that has not cut its residual tenfold stops
LINEAR_TOL = 1e-12  # |residual| / |x| of the linear time-varying solve (round-off: ~1e-15)
GMRES_MAX = 25  # iterations before the point is solved with its own factorisation
GMRES_REFACTOR = 10  # more iterations than this: factorise this point's matrix for the next
POLE_MIN_POINTS = 48  # sweeps this long or longer use the pole-residue receptances


class Chord:
    """Newton iterations of one :class:`HarmonicBalance` with a kept LU factorisation.

    Attach with ``hb.chord = Chord(hb)``: ``hb.newton`` and ``hb.solve_linear`` then run
    here. ``factorizations`` and ``steps`` count the work (reported by the benchmark).
    """

    def __init__(self, hb: HarmonicBalance, slow: float = SLOW):
        self.hb = hb
        self.slow = float(slow)
        self.factor = None
        self.factorizations = 0
        self.steps = 0
        self._history = []  # the last three linear solutions: the next start, extrapolated
        self._condensation = None  # the per-point part of the condensed Newton matrices
        self._exact = None  # the receptance at which condensed steps were too slow
        self.most_smoothed = None  # (eps, x) of the most smoothed converged solve, newton()

    def _refactor(self, g, r, w) -> None:
        """Factorise the Newton matrix at the sampled derivatives ``g``: with the meshes
        in contact condensed out (:mod:`~herringbone.analysis.ntv.condensed`) when at least
        ``MIN_CONDENSED`` of them, and some others, are; the full matrix otherwise."""
        hb = self.hb
        dev = contact_deviation(g, hb._k, hb.system.kbar)
        contact = dev <= CONTACT_TOL
        if MIN_CONDENSED <= contact.sum() < contact.size and self._exact is not r:
            cond = self._condensation
            if cond is None or not cond.matches(r, w, contact):
                cond = self._condensation = Condensation(hb, r, w, contact)
            self.factor = CondensedFactor(hb, cond, g, w, dev[contact].max())
        else:
            self.factor = DenseFactor(hb.jacobian(g, r, w))
        self.factorizations += 1

    def _solve(self, rhs: np.ndarray) -> np.ndarray:
        return self.factor.solve(rhs)

    def iterate(self, x, r, w, eps=0.0, contact=None, tol=None, max_iter=None):
        """Chord / Newton iterations from ``x`` (basis, mesh); returns (x, ok, steps).

        ``max_iter`` bounds the Newton matrices factorised, as it bounds the Newton steps
        of the reference; the steps are bounded by ``CHORD_STEPS`` times it. A stage that
        has not cut its residual tenfold after ``STALL`` matrices stops as failed (the
        semi-smooth Newton cycles between contact patterns there; the reference runs on to
        ``max_iter`` and fails the same way on the tested sweeps).
        """
        hb = self.hb
        tol = NEWTON_TOL if tol is None else tol
        max_iter = NEWTON_MAX_ITER if max_iter is None else max_iter
        shape = x.shape
        self._exact = None  # each stage tries the condensed matrices again
        res, g = hb.residual(x, r, w, contact, eps)
        norm = np.linalg.norm(res)
        fresh, steps, factors, start = False, 0, 0, norm
        while True:
            if norm <= tol * max(np.linalg.norm(x), 1e-30):
                return x, True, steps
            if steps >= CHORD_STEPS * max_iter or (self.factor is None and factors >= max_iter):
                return x, False, steps
            if self.factor is None and factors >= STALL and not norm <= 0.1 * start:
                return x, False, steps  # stalled: Newton is cycling between contact patterns
            if self.factor is None:
                self._refactor(g, r, w)
                fresh, factors = True, factors + 1
            dx = -self._solve(res.ravel()).reshape(shape)
            trial = x + dx
            res_t, g_t = hb.residual(trial, r, w, contact, eps)
            norm_t = np.linalg.norm(res_t)
            if not fresh and not norm_t <= self.slow * norm:
                self.factor = None  # stale matrix: refactor here and take a Newton step
                continue
            if (fresh and self.factor.condensed and self.factor.deviation > NEAR_EXACT
                    and not norm_t <= self.slow * norm):
                self._exact = r  # the condensed matrix is too rough here: full ones
            if fresh:  # a full Newton step: backtrack as the reference does
                step = 1.0
                while not (norm_t < (1 - 1e-4 * step) * norm or step < 1e-3):
                    step *= 0.5
                    trial = x + step * dx
                    res_t, g_t = hb.residual(trial, r, w, contact, eps)
                    norm_t = np.linalg.norm(res_t)
            x, res, g, norm = trial, res_t, g_t, norm_t
            fresh = False
            steps += 1
            self.steps += 1

    def newton(self, x, r, w, eps, max_iter=None):
        """As :meth:`HarmonicBalance.newton`: (x, converged, iterations); the converged
        solve of the largest ``eps`` since the caller last reset ``most_smoothed`` to None
        is kept there as ``(eps, x)``."""
        x, ok, its = self.iterate(x, r, w, eps=eps, max_iter=max_iter)
        if ok and (self.most_smoothed is None or eps > self.most_smoothed[0]):
            self.most_smoothed = (eps, x)
        return x, ok, its

    def solve_linear(self, r, w) -> HbPoint:
        """The linear time-varying solution (full contact) of ``J x = b``.

        GMRES (right-preconditioned by the kept LU factors of an earlier point's ``J``,
        started from the quadratic extrapolation of the last three solutions), to
        ``LINEAR_TOL``; when it needs more than ``GMRES_REFACTOR`` iterations, ``J`` of
        this point is factorised for the next points, and without convergence in
        ``GMRES_MAX`` the point is solved with that factorisation directly.
        """
        hb = self.hb
        shape = (hb.basis.size, hb.system.kbar.size)
        hill = _Hill(hb, r, w)
        past = self._history
        x0 = (3 * past[2] - 3 * past[1] + past[0] if len(past) == 3 else
              2 * past[1] - past[0] if len(past) == 2 else past[0] if past
              else np.zeros(shape)).ravel()
        x, its = None, 0
        if self.factor is not None:
            x, its = _gmres(hill.matvec, self.factor.precondition, hill.b, x0, LINEAR_TOL,
                            GMRES_MAX)
        if x is None or its > GMRES_REFACTOR:
            contact = np.ones_like(hb._k, dtype=bool)
            _, g = hb.residual(np.zeros(shape), r, w, contact)
            self._refactor(g, r, w)
            if x is None:
                x = self._solve(hill.b)
                its += 1
        self.steps += its
        x = x.reshape(shape)
        self._history = [*self._history[-2:], x]
        n = hill.forces(x)
        # Reported as one iteration (one linear solve), as the reference does.
        return HbPoint(hb.basis.to_complex(x), False, True, 1, hb.basis.to_complex(n))


class _Hill:
    """The full-contact (linear time-varying, Hill) problem ``J x = b`` at one frequency.

    ``N(x) = P (kbar - k) E (I + a w D) x + P k e``, so ``J x = x - R (P (kbar - k) E
    (I + a w D) x)`` (``R`` without the static offset) and ``b = R (P k e) + V q_s``: the
    residual of :meth:`HarmonicBalance.residual` with every contact flag set is ``J x - b``.
    """

    def __init__(self, hb: HarmonicBalance, r, w: float):
        s = hb.system
        self.hb, self.r = hb, r
        self.shape = (hb.basis.size, s.kbar.size)
        self._m = hb._e + (s.a * w) * (hb._e @ hb._d)  # (time, basis)
        self._dk = s.kbar - hb._k  # (time, mesh)
        self._n0 = hb._p @ (hb._k * hb._te)  # (basis, mesh)
        self.b = hb._apply(r, self._n0).ravel()

    def forces(self, x: np.ndarray) -> np.ndarray:
        """``N(x)`` (basis, mesh) of ``x`` (basis, mesh)."""
        return self.hb._p @ (self._dk * (self._m @ x)) + self._n0

    def matvec(self, v: np.ndarray) -> np.ndarray:
        x = v.reshape(self.shape)
        n = self.hb._p @ (self._dk * (self._m @ x))
        out = x - self.hb._apply(self.r, n)
        out[0] += self.hb._static  # _apply adds the static deflection: not part of J
        return out.ravel()


def _gmres(matvec, precondition, b, x0, tol, max_iter):
    """Right-preconditioned GMRES for ``A x = b`` from ``x0``: ``(x, iterations)``, x None
    when ``|b - A x| <= tol |x|`` is not reached in ``max_iter`` iterations (Saad,
    *Iterative Methods for Sparse Linear Systems*, alg. 9.6, flexible GMRES: the
    preconditioned vectors are kept, so the preconditioner may be inexact, e.g. single
    precision; Givens rotations, classical Gram-Schmidt applied twice)."""
    r0 = b - matvec(x0)
    beta = np.linalg.norm(r0)
    scale = max(np.linalg.norm(x0), np.linalg.norm(b), 1e-300)
    if beta <= tol * scale:
        return x0, 0
    basis = np.empty((max_iter + 1, b.size))
    z = np.empty((max_iter, b.size))
    h = np.zeros((max_iter + 1, max_iter))
    cs, sn = np.zeros(max_iter), np.zeros(max_iter)
    g = np.zeros(max_iter + 1)
    g[0] = beta
    basis[0] = r0 / beta
    for k in range(max_iter):
        z[k] = precondition(basis[k])
        v = matvec(z[k])
        for _ in range(2):
            c = basis[: k + 1] @ v
            h[: k + 1, k] += c
            v = v - c @ basis[: k + 1]
        h[k + 1, k] = norm_v = np.linalg.norm(v)
        for i in range(k):  # previous rotations on the new column
            h[i, k], h[i + 1, k] = (cs[i] * h[i, k] + sn[i] * h[i + 1, k],
                                    -sn[i] * h[i, k] + cs[i] * h[i + 1, k])
        rho = np.hypot(h[k, k], h[k + 1, k])
        cs[k], sn[k] = h[k, k] / rho, h[k + 1, k] / rho
        h[k, k], h[k + 1, k] = rho, 0.0
        g[k + 1], g[k] = -sn[k] * g[k], cs[k] * g[k]
        done = abs(g[k + 1]) <= 0.5 * tol * scale or rho == 0.0
        if done or k + 1 == max_iter:
            y = np.linalg.solve(np.triu(h[: k + 1, : k + 1]), g[: k + 1])
            x = x0 + y @ z[: k + 1]
            if np.linalg.norm(b - matvec(x)) <= tol * max(np.linalg.norm(x), 1e-300):
                return x, k + 1
            return None, k + 1
        basis[k + 1] = v / norm_v
    return None, max_iter


def chord_solver(system: NtvSystem, n_harmonics: int, n_time: int | None = None):
    """A :class:`HarmonicBalance` whose Newton steps run through a :class:`Chord`."""
    hb = HarmonicBalance(system, n_harmonics, n_time=n_time)
    hb.chord = Chord(hb)
    return hb


def fast_sweep(system: NtvSystem, mesh_frequency_hz, progress=None,
               linear_harmonics: int = LINEAR_HARMONICS,
               nonlinear_harmonics: int = NONLINEAR_HARMONICS,
               rows: np.ndarray | None = None) -> HbSweep:
    """:func:`~herringbone.analysis.ntv.harmonic_balance.hb_sweep` (same arguments and
    outcomes) with chord steps, GMRES and pole-residue receptances."""
    freqs = np.asarray(mesh_frequency_hz, dtype=float)
    poles = PoleReceptance(system, rows=rows)
    blocks = poles.blocks  # separated points: the block solves (few points, more orders)
    # The eigen solves of the poles cost about POLE_MIN_POINTS block evaluations.
    use_poles = freqs.size >= POLE_MIN_POINTS
    linear = chord_solver(system, linear_harmonics)
    solvers = {}  # harmonic count -> HarmonicBalance, built on first separation
    states, flags, ok, iters, coeffs = [], [], [], [], []
    previous = None  # last separated solution (continuation)
    for n, f in enumerate(freqs):
        w = 2 * np.pi * f
        if use_poles:
            op = poles.at(f, linear_harmonics)
            point = full_contact = linear.solve_linear(op, w)
            elements = op.element_harmonics(point.forces) if poles.has_rows else None
            state = point.state(system, f, element_harmonics=elements)
        else:
            r, t = blocks.evaluate(f, linear_harmonics)
            point = full_contact = linear.solve_linear(r, w)
            state = point.state(system, f, t)
        if state.separated.any():
            # Retry with twice the harmonics before giving up (to the BDF fallback).
            start = full_contact.coefficients
            for count in (nonlinear_harmonics, 2 * nonlinear_harmonics):
                if count not in solvers:
                    solvers[count] = chord_solver(system, count, n_time=8 * count)
                r, t = blocks.evaluate(f, count)
                point = None
                if previous is not None:
                    point = solvers[count].solve_nonlinear(r, w, previous, continued=True)
                if point is None or not point.converged:
                    solvers[count].chord.most_smoothed = None
                    point = solvers[count].solve_nonlinear(r, w, start)
                    if not point.converged and start is not full_contact.coefficients:
                        # As the reference: the homotopy from the full-contact solution.
                        point = solvers[count].solve_nonlinear(r, w, full_contact.coefficients)
                if point.converged:
                    break
                start = _first_stage(solvers[count], start)
            previous = point.coefficients if point.converged else None
            state = point.state(system, f, t) if point.converged else None
        else:
            previous = None
        states.append(state)
        coeffs.append(point.coefficients if state is not None else None)
        flags.append(point.nonlinear)
        ok.append(point.converged)
        iters.append(point.iterations)
        if progress is not None:
            progress(n + 1, freqs.size)
    return HbSweep(states, np.array(flags), np.array(ok), np.array(iters), coeffs)


def _first_stage(hb: HarmonicBalance, default: np.ndarray) -> np.ndarray:
    """Start of the retry's smoothing homotopy: the first (most smoothed) stage solution of
    the failed homotopy of ``hb`` (order, mesh), else ``default``.

    The heavily smoothed first stage is a regularised problem whose solution the retry with
    more harmonics reaches in a step or two from the fewer-harmonic one (from the
    full-contact solution it costs about as much as all later stages together); the later
    stages continue from it as in the reference, and a retry that fails from there runs
    again from the full-contact solution.
    """
    if hb.chord.most_smoothed is None:
        return default
    return hb.basis.to_complex(hb.chord.most_smoothed[1])
