"""Out-of-roundness of an elastic ring's rim: the installed shape the meshes see.

A roundness term ``a cos(k phi + phase)`` (``errors.ring_roundness``, ``phi`` the ring's body
angle) is, on an elastic ring, a deviation ``d`` of the rim's stress-free shape: every rim
node (both rims and the connecting rim) displaced radially by it, the node rotations those of
the smooth deviated rim (statically condensed on the free rim). Bolted into its supports the
rim is pulled part of the way back to round. With ``q = q' + d~`` and the installed shape

    d~ = d - (K_rim + K_s)^+ K_s d

(the rim in its supports alone, no gears) every term linear in ``q'`` cancels, so the error
enters the model exactly as the mesh-space error ``e = -V d~``, like any rigid tooth error.
The supports are taken by their average round the rim (an axisymmetric foundation), so the
installed shape keeps the order ``k``; the ``k +- j n_s`` components discrete supports add are
left out (the support ripple, :func:`herringbone.model.rim_motion.support_ripple`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from herringbone.model.rim_motion import averaged_supports, support_matrix


def rim_deviation(ring, order: int, amplitude: float, phase: float) -> np.ndarray:
    """Free-rim deviation field ``d`` as a complex full-FE vector, shape (6 n_nodes,):
    ``Re(d)`` is the rim at position 0, radial ``amplitude cos(order theta + phase)``."""
    n = len(ring.nodes)
    d = np.zeros(6 * n, dtype=complex)
    for k, p in enumerate(ring.nodes):
        radial = np.array([np.cos(p.angle), np.sin(p.angle), 0.0])
        d[6 * k : 6 * k + 3] = amplitude * np.exp(1j * (order * p.angle + phase)) * radial
    k_free = sum(part[2] for part in ring.parts.values()).toarray()
    trans = (6 * np.arange(n)[:, None] + np.arange(3)).ravel()
    rot = (6 * np.arange(n)[:, None] + 3 + np.arange(3)).ravel()
    d[rot] = -scipy.linalg.lstsq(k_free[np.ix_(rot, rot)], k_free[np.ix_(rot, trans)] @ d[trans])[0]
    return d


def _pseudo_solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Minimum-norm solution of ``a x = b``, ``a`` symmetric semi-definite (a rim free in some
    rigid motions): no component along the null space, which ``b`` does not load."""
    w, v = scipy.linalg.eigh(a)
    keep = w > 1e-12 * w.max()
    return v[:, keep] @ ((v[:, keep].T @ b) / w[keep])


def installed_roundness(ring, order: int, amplitude: float, phase: float) -> np.ndarray:
    """Installed rim shape ``d~`` in the model's ring coordinates (interface nodes; modal
    coordinates 0, which no mesh row touches), complex, shape (n_ring,)."""
    d = rim_deviation(ring, order, amplitude, phase)
    k_free = sum(part[2] for part in ring.parts.values()).toarray()
    springs = averaged_supports(ring.ground_supports, ring.nodes, ring.n_elements)
    k_s = support_matrix(springs, k_free.shape[0])
    shape = d - _pseudo_solve(k_free + k_s, k_s @ d)
    out = np.zeros(ring.T.shape[1], dtype=complex)
    for j, k in enumerate(ring.interface):
        out[6 * j : 6 * j + 6] = shape[6 * k : 6 * k + 6]
    return out
