"""Continuation in speed of the undamped Campbell branches of one block (``method="continuation"``).

Undamped, each symmetry block is ``y' = S(W) y`` with ``S = [[0, L^T], [-L, -W g]]`` real
skew-symmetric, ``K(W) = Omega^2 + W^2 k2 = L L^T`` (``L = Omega`` with the carrier held) and
``y = [L^T eta; eta']``. ``H = i S`` is Hermitian: the positive-frequency branches are the
eigenvectors ``x_k`` with ``H x_k = -omega_k x_k``; their conjugates carry ``+omega_k``.

The first speed is a full block solve
(:func:`~herringbone.analysis.campbell_sweep.solve_speed`, degenerate pairs split as in the
reference). At every later speed the branch vectors ``X`` of the previous speeds are
extrapolated linearly, orthonormalised, and refined by perturbation iterations in their own
basis: with ``B = X^H H X`` and ``N = X^T H X`` (coupling to the conjugates) the first-order
corrections ``x_k += sum_j B_jk / (mu_k - mu_j) x_j + N_jk / (mu_k - omega_j) conj(x_j)``
converge quadratically, and the eigenvalue is the Rayleigh quotient plus its second-order
term. A step is accepted when that second-order term is below ``EIG_RTOL`` and the vector
correction below ``VEC_TOL``. This is a Rayleigh-quotient (inverse-iteration-like) refinement
done for all branches at once with matrix products instead of one factorisation per branch.

Gap test: where a coupling is not small against its frequency gap
(``|B_jk| > GAP_RATIO |omega_j - omega_k|``), the branches come close (a crossing or a
veering inside the block): that cluster is solved exactly in its subspace (Rayleigh-Ritz,
a small Hermitian eigensolve) and its vectors are assigned to its branches with the cost of
:func:`~herringbone.analysis.tracking.track` (``1 - MAC`` plus the relative miss of the linear
frequency predictor). A step that does not converge in ``MAX_ITER`` iterations is solved in
full and assigned the same way. Exactly degenerate pairs that do not split (couplings at
round-off, ``COUPLING_FLOOR``) keep their vectors, as the tracker's cluster alignment does.

A turning carrier whose ``K(W)`` is not positive definite somewhere in the sweep (divergence)
and the damped problem are not Hermitian: :func:`continuation_sweep` returns ``None`` and the
caller uses the per-speed solve.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dtrtri
from scipy.optimize import linear_sum_assignment
from scipy.sparse.csgraph import connected_components

from herringbone.analysis.campbell_sweep import branch_arrays, rest_derivative, solve_speed
from herringbone.analysis.complex_modes import ModalBasis
from herringbone.analysis.tracking import FREQUENCY_WEIGHT, mac

GAP_RATIO = 0.1  # coupling / frequency gap above which two branches are "close"
COUPLING_FLOOR = 1e-13  # couplings below this times the largest frequency are round-off
EIG_RTOL = 1e-9  # accepted second-order eigenvalue term (the error is ~ its square root
#                   times itself: ~1e-13 relative), relative to the frequency
VEC_TOL = 1e-4  # accepted first-order vector correction (the result is then ~VEC_TOL^2)
MAX_ITER = 8


class _Block:
    """Matrices of one block in the coordinates ``x = [L^T eta; eta']`` at each speed."""

    def __init__(self, basis: ModalBasis, index: int):
        b = basis.blocks[index]
        self.m = b.size
        self.om = basis.omega[b]
        self.g = basis.g[np.ix_(b, b)]
        self.k2 = basis.k2[np.ix_(b, b)]
        self.turning = basis.turning

    def upper(self, w: float):
        """``(L^T, L^-T)`` at speed ``w`` (None with the carrier held: ``L = Omega``), or False
        where ``K(W)`` is not positive definite."""
        if not self.turning:
            return None
        try:
            lt = np.linalg.cholesky(np.diag(self.om**2) + w**2 * self.k2).T
        except np.linalg.LinAlgError:
            return False
        return lt, dtrtri(lt, lower=0)[0]

    def apply(self, w: float, lt, ab: np.ndarray) -> np.ndarray:
        """``S(W) [a b]`` for real ``ab`` (2 m, k), using the block structure of ``S``."""
        m = self.m
        top, bot = ab[:m], ab[m:]
        if lt is None:
            return np.vstack([self.om[:, None] * bot, -self.om[:, None] * top - w * (self.g @ bot)])
        return np.vstack([lt[0] @ bot, -(lt[0].T @ top) - w * (self.g @ bot)])

    def to_x(self, y: np.ndarray, lt) -> np.ndarray:
        """Rest energy coordinates ``[Omega eta; eta']`` to ``x``."""
        if lt is None:
            return y.copy()
        return np.vstack([lt[0] @ (y[: self.m] / self.om[:, None]), y[self.m:]])

    def to_rest(self, x: np.ndarray, lt) -> np.ndarray:
        """``x`` to unit vectors in the rest energy coordinates."""
        if lt is not None:
            eta = lt[1] @ x[: self.m]
            x = np.vstack([self.om[:, None] * eta, x[self.m:]])
        return x / np.linalg.norm(x, axis=0)


def _real(x: np.ndarray) -> np.ndarray:
    """``[Re x, Im x]``, shape (2 m, 2 m)."""
    return np.hstack([x.real, x.imag])


def _complex(ab: np.ndarray) -> np.ndarray:
    m = ab.shape[1] // 2
    return ab[:, :m] + 1j * ab[:, m:]


def _orthonormal(ab: np.ndarray) -> np.ndarray:
    """Make ``[x, conj(x)]`` orthonormal (``x^H x = I``, ``x^T x = 0``), ``ab = [Re x, Im x]``.

    That is ``sqrt 2 ab`` orthogonal. Newton-Schulz steps ``ab (3/2 - ab^T ab)`` (products
    only; each squares the error) when ``ab`` is nearly so, else Cholesky QR (order kept).
    """
    gram = ab.T @ ab
    err = np.abs(2.0 * gram - np.eye(ab.shape[1])).max()
    if err > 1e-2:
        r_inv, _ = dtrtri(np.linalg.cholesky(2.0 * gram).T, lower=0)
        return ab @ r_inv
    while True:
        ab = ab @ (1.5 * np.eye(ab.shape[1]) - gram)
        err = err * err
        if err < 1e-15:
            return ab
        gram = ab.T @ ab


def _assign(prev_rest, new_rest, f_new, f_pred) -> np.ndarray:
    """Column of ``new`` for each previous branch: the cost of ``track``."""
    scale = np.maximum(np.abs(f_pred), 1e-300)[:, None]
    cost = (1.0 - mac(prev_rest, new_rest)) + FREQUENCY_WEIGHT * np.abs(
        f_new[None, :] - f_pred[:, None]) / scale
    rows, cols = linear_sum_assignment(cost)
    return cols[np.argsort(rows)]


def _refine(blk: _Block, w: float, lt, ab, prev_rest, f_pred):
    """Perturbation iterations at one speed from orthonormal ``ab = [Re x, Im x]``.

    Returns (omega, x) or None when not converged in ``MAX_ITER`` iterations.
    """
    m = blk.m
    eye = np.eye(m)
    rot = np.empty((2 * m, 2 * m))
    for _ in range(MAX_ITER):
        t = ab.T @ blk.apply(w, lt, ab)  # [a b]^T S [a b]
        taa, tab, tba, tbb = t[:m, :m], t[:m, m:], t[m:, :m], t[m:, m:]
        b = 1j * ((taa + tbb) + 1j * (tab - tba))  # x^H H x, H = i S, x = a + i b
        n = 1j * ((taa - tbb) + 1j * (tab + tba))  # x^T H x: coupling to the conjugates
        mu = b.diagonal().real.copy()
        omega = -mu
        floor = COUPLING_FLOOR * np.abs(mu).max()
        off = b.copy()
        np.fill_diagonal(off, 0.0)
        gap = mu[None, :] - mu[:, None]  # mu_k - mu_j at (j, k)
        big = np.abs(off) > floor
        close = big & (np.abs(off) > GAP_RATIO * np.abs(gap))
        if close.any():  # branches come close: solve each cluster in its subspace
            x = _complex(ab)
            _, label = connected_components(close | close.T, directed=False)
            for lab in np.unique(label[close.any(axis=0) | close.any(axis=1)]):
                c = np.flatnonzero(label == lab)
                val, vec = np.linalg.eigh(b[np.ix_(c, c)])
                new = x[:, c] @ vec
                pick = _assign(prev_rest[:, c], blk.to_rest(new, lt), -val / (2 * np.pi),
                               f_pred[c])
                x[:, c] = new[:, pick]
            ab = _orthonormal(_real(x))
            continue
        c_pp = np.where(big, off, 0.0) / np.where(big, gap, 1.0)
        conj_gap = mu[None, :] - omega[:, None]  # conjugates at +omega_j
        d_np = n / conj_gap
        second = np.sum(np.abs(c_pp) ** 2 * gap, axis=0) + np.sum(
            np.abs(d_np) ** 2 * conj_gap, axis=0)
        step = max(np.abs(c_pp).max(initial=0.0), np.abs(d_np).max(initial=0.0))
        # x <- x (I + C) + conj(x) D, in real form.
        cr, ci, dr, di = c_pp.real, c_pp.imag, d_np.real, d_np.imag
        rot[:m, :m], rot[:m, m:] = eye + cr + dr, ci + di
        rot[m:, :m], rot[m:, m:] = di - ci, eye + cr - dr
        ab = ab @ rot
        if step > 1e-7:  # the orthonormality error is ~step^2: negligible below
            ab = _orthonormal(ab)
        if (np.abs(second) <= EIG_RTOL * np.abs(omega)).all() and step <= VEC_TOL:
            return -(mu + second), _complex(ab)
    return None


def _slopes(blk: _Block, w: np.ndarray, omega: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``d omega / dW`` (step, branch) of unit rest-coordinate vectors ``y`` (step, 2 m, m)."""
    m = blk.m
    if not blk.turning:  # -2 u^T g v for y_2 = u + i v (g skew), as the reference
        u, v = y[:, m:].real, y[:, m:].imag
        return -2 * np.sum(u * (blk.g @ v), axis=1)
    eta = y[:, :m] / blk.om[None, :, None]
    lam = 1j * omega
    eg = np.sum(eta.conj() * (blk.g @ eta), axis=1)
    ek = np.sum(eta.conj() * (blk.k2 @ eta), axis=1)
    num = eg * lam + 2 * w[:, None] * ek
    den = 2 * lam * np.sum(np.abs(eta) ** 2, axis=1) + w[:, None] * eg
    return (-num / den).imag


def continuation_sweep(basis: ModalBasis, index: int, speeds: np.ndarray, on_step=None):
    """Tracked branches of one block by continuation in speed (see the module docstring).

    Parameters
    ----------
    basis : ModalBasis
    index : int
        Block.
    speeds : ndarray, shape (step,)
        Signed input speeds, rad/s, increasing.
    on_step : callable, optional
        Called after each speed.

    Returns
    -------
    dict or None
        As :func:`~herringbone.analysis.campbell_sweep.block_sweep`; ``None`` when the
        problem is not Hermitian somewhere (damped, or ``K(W)`` not positive definite).
    """
    if basis.damped:
        return None
    blk = _Block(basis, index)
    uppers = [blk.upper(w) for w in speeds]
    if any(u is False for u in uppers):
        return None
    d_a = rest_derivative(basis, index)
    steps, m = speeds.size, blk.m
    omega = np.empty((steps, m))
    rest = np.empty((steps, 2 * m, m), dtype=complex)
    lam0, rest[0], slope0 = solve_speed(basis, index, speeds[0], True, d_a)
    omega[0] = lam0.imag
    if on_step is not None:
        on_step()
    for s in range(1, steps):
        lt = uppers[s]
        pred = rest[s - 1]
        f_pred = omega[s - 1] / (2 * np.pi)
        if s >= 2:
            rho = (speeds[s] - speeds[s - 1]) / (speeds[s - 1] - speeds[s - 2])
            pred = rest[s - 1] + rho * (rest[s - 1] - rest[s - 2])
            f_pred = f_pred + rho * (omega[s - 1] - omega[s - 2]) / (2 * np.pi)
        ab = _orthonormal(_real(blk.to_x(pred, lt)))
        done = _refine(blk, speeds[s], lt, ab, rest[s - 1], f_pred)
        if done is None:  # no convergence: full solve, assigned as the tracker does
            lam, y, _ = solve_speed(basis, index, speeds[s], False, d_a)
            pick = _assign(rest[s - 1], y, lam.imag / (2 * np.pi), f_pred)
            omega[s], y = lam.imag[pick], y[:, pick]
        else:
            omega[s], y = done[0], blk.to_rest(done[1], lt)
        # Keep the phase of each branch continuous (for the linear predictor).
        p = np.einsum("im,im->m", rest[s - 1].conj(), y)
        rest[s] = y * np.where(np.abs(p) > 0, p.conj() / np.maximum(np.abs(p), 1e-300), 1.0)
        if on_step is not None:
            on_step()
    slope = _slopes(blk, speeds, omega, rest)
    slope[0] = slope0
    macs = np.abs(np.einsum("sim,sim->sm", rest[:-1].conj(), rest[1:])) ** 2
    min_mac = macs.min(axis=0, initial=1.0)
    return branch_arrays(basis, index, 1j * omega, slope, rest[0], min_mac)
