"""Per-speed eigen-solutions of one symmetry block of the Campbell sweep (``method="full"``).

Each speed is solved on its own (:class:`~herringbone.analysis.complex_modes.ModalBasis`
block eigensolvers) and the modes are tracked afterwards with
:func:`~herringbone.analysis.tracking.track`. This is the reference for the continuation in
speed (:mod:`herringbone.analysis.campbell_continuation`), which starts from
:func:`solve_speed` at the first speed and falls back to it.
"""

from __future__ import annotations

import numpy as np

from herringbone.analysis.complex_modes import ModalBasis
from herringbone.analysis.tracking import frequency_clusters, track


def split_degenerate(lam, right, left, d_a):
    """Rotate clusters of equal eigenvalues onto the first-order perturbation eigenvectors."""
    right, left = right.copy(), left.copy()
    for group in frequency_clusters(lam.imag):
        if np.ptp(lam.real[group]) > 1e-9 * np.abs(lam[group]).max():
            continue
        p = left[:, group].T @ d_a @ right[:, group]
        _, x = np.linalg.eig(p)
        if np.linalg.cond(x) > 1e8:
            continue
        right[:, group] = right[:, group] @ x
        left[:, group] = np.linalg.solve(x, left[:, group].T).T
    return right, left


def rest_derivative(basis: ModalBasis, index: int) -> np.ndarray:
    """``dA/dW`` at ``W = 0`` of block ``index``, shape (2 m, 2 m) (``z`` and ``y`` alike)."""
    b = basis.blocks[index]
    m = b.size
    d_a = np.zeros((2 * m, 2 * m))
    d_a[m:, m:] = -basis.g[np.ix_(b, b)]
    return d_a


def solve_speed(basis: ModalBasis, index: int, w: float, first: bool, d_a: np.ndarray):
    """One block at one input speed: eigenvalues, energy-coordinate vectors, slopes.

    Parameters
    ----------
    basis : ModalBasis
    index : int
        Block.
    w : float
        Signed input speed, rad/s.
    first : bool
        First speed of the sweep: degenerate clusters are split by first-order perturbation.
    d_a : ndarray, shape (2 m, 2 m)
        :func:`rest_derivative` of the block.

    Returns
    -------
    lam : ndarray of complex, shape (m,)
        One eigenvalue of each pair (``Im > 0`` first).
    y : ndarray of complex, shape (2 m, m)
        Unit vectors in the rest energy coordinates ``[Omega eta; eta']``.
    slope : ndarray, shape (m,)
        ``d Im(lambda) / dW``.
    """
    b = basis.blocks[index]
    m = b.size
    om = basis.omega[b]
    g = basis.g[np.ix_(b, b)]
    k2 = basis.k2[np.ix_(b, b)]
    fast = None
    if basis.turning and not basis.damped:
        fast = basis.conservative_block_eig(index, w)
    if fast is not None:
        omega, y, slope = fast
        lam = 1j * omega
        if first:  # at W = 0 this is the held-carrier S, left eigenvectors conj(y)
            y, _ = split_degenerate(lam, y, y.conj(), d_a)
    elif basis.damped or basis.turning:
        lam, right, left = basis.block_eig(index, w)
        # One of each pair: Im > 0 first; a divergent real pair gives its growing root.
        pick = np.lexsort((-lam.real, -lam.imag))[:m]
        lam, right, left = lam[pick], right[:, pick], left[:, pick]
        if first:
            right, left = split_degenerate(lam, right, left, d_a)
        # d(lambda)/dW = l^T (dA/dW) r, dA/dW = [[0, 0], [-2 W k2, -g]].
        d_low = -2 * w * k2 @ right[:m] - g @ right[m:]
        slope = np.einsum("im,im->m", left[m:], d_low).imag
        y = np.vstack([om[:, None] * right[:m], right[m:]])
    else:
        omega, y = basis.undamped_block_eig(index, w)
        lam = 1j * omega
        if first:  # left eigenvectors of the skew-symmetric S are conj(y)
            y, _ = split_degenerate(lam, y, y.conj(), d_a)
        # d(omega)/dW = Im(y^H dS/dW y) = -2 u^T g v for y_2 = u + i v (g skew).
        u, v = y[m:].real, y[m:].imag
        slope = -2 * np.sum(u * (g @ v), axis=0)
    return lam, y / np.linalg.norm(y, axis=0), slope


def branch_arrays(basis: ModalBasis, index: int, lam_t, slope_t, first_y, min_mac) -> dict:
    """The per-block sweep dictionary from branch-ordered eigenvalues (step, branch)."""
    b = basis.blocks[index]
    m = b.size
    om = basis.omega[b]
    z0 = np.vstack([first_y[:m] / om[:, None], first_y[m:]])  # back to z = [eta; eta']
    return {
        "frequency": np.abs(lam_t.imag) / (2 * np.pi),
        "damping": -lam_t.real / np.maximum(np.abs(lam_t), 1e-300),
        "slope": slope_t,
        "z0": z0,
        "min_mac": min_mac,
    }


def block_sweep(basis: ModalBasis, index: int, speeds: np.ndarray, on_step=None) -> dict:
    """Tracked branches of one block: frequency, damping ratio, slope and step-0 vector.

    Vectors are compared in the energy coordinates ``y = [Omega eta; eta']`` of the block.

    Returns
    -------
    dict
        ``frequency``, ``damping``, ``slope`` (step, branch); ``z0`` (2 m, branch) the first
        vectors in ``z = [eta; eta']``; ``min_mac`` (branch,).
    """
    m = basis.blocks[index].size
    d_a = rest_derivative(basis, index)
    steps = speeds.size
    lam_all = np.empty((steps, m), dtype=complex)
    slope = np.empty((steps, m))
    vec = np.empty((steps, 2 * m, m), dtype=complex)
    for s, w in enumerate(speeds):
        lam_all[s], vec[s], slope[s] = solve_speed(basis, index, w, s == 0, d_a)
        if on_step is not None:
            on_step()
    freq = np.abs(lam_all.imag) / (2 * np.pi)
    order, _, min_mac = track(freq, vec, speeds)
    take = np.take_along_axis
    return branch_arrays(
        basis, index, take(lam_all, order, axis=1), take(slope, order, axis=1), vec[0], min_mac
    )
