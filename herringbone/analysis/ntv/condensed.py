"""Newton matrices of the separated HB points with the meshes in contact condensed out.

At a separated point usually only some meshes lose contact (on sondkar2012 model II the
eight ring-planet meshes); the others keep ``h = 1`` over the whole period, where their
mesh force is affine in their motion and their Jacobian columns are the constant
full-contact ones ``G0_j = P diag(kbar - k_j) E (I + a w D)``. Split the unknowns into the
separating meshes ``S`` and the contact meshes ``C`` (Jacobian ``J = I - R G``, ``G``
block-diagonal per mesh, ``R`` the real-layout receptance):

    ``J = [[I - R_SS G_S, -R_SC G0_C], [-R_CS G_S, I - R_CC G0_C]]``.

Eliminating ``C`` (a Schur complement) leaves the Newton matrix of ``S`` alone,

    ``Sigma = I - R_eff G_S``,   ``R_eff = R_SS + R_SC G0_C (I - R_CC G0_C)^-1 R_CS``,

where ``R_eff`` (the receptance of the separating meshes with the linear time-varying contact
meshes attached) is fixed per point: it is built once, and each Newton matrix then costs
one ``|S|``-mesh product and LU instead of the full ``16 (2H + 1)`` LU (8x fewer flops at
half the meshes). The step is the exact block solve of ``J`` with those columns.

The contact flags come from the sampled derivatives: a mesh is condensed when its ``g_u``,
``g_v`` equal the full-contact ones to ``CONTACT_TOL`` of its stiffness at every sample. With
the smoothed contact (``eps > 0``) they equal them only approximately, so the condensed
matrix is an approximation of the Newton matrix: the chord iteration
(:class:`~herringbone.analysis.ntv.chord.Chord`) judges convergence on the true residual,
so this costs iterations, never accuracy.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dgetrf, dgetrs, sgetrs

CONTACT_TOL = 1e-2  # |g - g_contact| / max k_j at every sample: the mesh is condensed
NEAR_EXACT = 1e-3  # condensed meshes this close: the condensed matrix is the Newton matrix
MIN_CONDENSED = 2  # condense only when at least this many meshes stay in contact


def _lu(a: np.ndarray) -> tuple:
    lu, piv, info = dgetrf(a, overwrite_a=True)
    if info != 0:  # as np.linalg.solve in the reference
        raise np.linalg.LinAlgError(f"Newton matrix: LAPACK dgetrf info {info}")
    return lu, piv


class DenseFactor:
    """LU factors of a full Newton matrix; ``solve(rhs)`` (n,) -> (n,).

    ``precondition(rhs)`` applies the same factors rounded to single precision (half the
    memory traffic of the triangular solves, which are memory-bound): for a preconditioner
    from an earlier point (a few percent off the matrix) the rounding (1e-7) is immaterial,
    and the flexible GMRES of the sweep (:func:`~herringbone.analysis.ntv.chord._gmres`)
    judges convergence on the true double-precision residual.
    """

    condensed = False

    def __init__(self, a: np.ndarray):
        self.lu = _lu(a)
        self._single = None

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        return dgetrs(*self.lu, rhs)[0]

    def precondition(self, rhs: np.ndarray) -> np.ndarray:
        if self._single is None:
            self._single = self.lu[0].astype(np.float32)
        return sgetrs(self._single, self.lu[1], rhs.astype(np.float32))[0].astype(float)


def contact_deviation(g: tuple, k: np.ndarray, kbar: np.ndarray) -> np.ndarray:
    """How far each mesh's sampled derivatives ``g = (g_u, g_v)`` (time, mesh) are from the
    full-contact ones ``kbar - k``, as a fraction of ``max_t k_j``: (mesh,). Meshes at most
    ``CONTACT_TOL`` off are condensed."""
    g0 = kbar - k
    dev = np.maximum(np.abs(g[0] - g0).max(axis=0), np.abs(g[1] - g0).max(axis=0))
    return dev / np.abs(k).max(axis=0)


def mesh_blocks(hb, g_u: np.ndarray, g_v: np.ndarray, w: float) -> np.ndarray:
    """``G_j = P diag(g_u,j) E + a w P diag(g_v,j) E D`` per mesh, (mesh, basis, basis), of
    (time, mesh) samples (the diagonal blocks of ``dN/dx``)."""
    t = np.matmul(hb._p[None] * g_u.T[:, None, :], hb._e)
    pgv = np.matmul(hb._p[None] * g_v.T[:, None, :], hb._e)
    return t + (hb.system.a * w) * (pgv @ hb._d)


def real_receptance(r: np.ndarray, n_harmonics: int, rows, cols) -> np.ndarray:
    """The real-layout block of ``R`` (``x -> R x`` of ``HarmonicBalance._apply`` without
    the static offset) from meshes ``cols`` to meshes ``rows``: shape
    (basis * |rows|, basis * |cols|), both sides ordered (basis, mesh) like the unknowns."""
    h = n_harmonics
    nb = 2 * h + 1
    sub = r[: h + 1][:, rows][:, :, cols]  # (order, row, col)
    out = np.zeros((nb, len(rows), nb, len(cols)))
    re, im = np.arange(1, h + 1), np.arange(h + 1, nb)
    out[0, :, 0, :] = sub[0].real
    out[re, :, re, :] = sub[1:].real
    out[re, :, im, :] = -sub[1:].imag
    out[im, :, re, :] = sub[1:].imag
    out[im, :, im, :] = sub[1:].real
    return out.reshape(nb * len(rows), nb * len(cols))


def _times_blocks(a: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    """``a @ blockdiag(G)`` with columns ordered (basis, mesh): ``a`` (n, basis * mesh),
    ``blocks`` (mesh, basis, basis)."""
    nm, nb = blocks.shape[0], blocks.shape[1]
    out = np.matmul(a.reshape(a.shape[0], nb, nm).transpose(2, 0, 1), blocks)
    return out.transpose(1, 2, 0).reshape(a.shape[0], nb * nm)


class Condensation:
    """The per-point part: ``R_eff`` and the factors of the contact block, for one
    receptance ``r``, frequency and contact set.

    Parameters
    ----------
    hb : HarmonicBalance
    r : ndarray, shape (order, mesh, mesh), or MeshReceptance
    w : float
        Mesh angular frequency, rad/s.
    contact : ndarray of bool, shape (mesh,)
    """

    def __init__(self, hb, r, w: float, contact: np.ndarray):
        self.r, self.w = r, float(w)
        self.contact = contact.copy()
        s = hb.system
        h = hb.basis.n_harmonics
        dense = r if isinstance(r, np.ndarray) else r.dense()
        self.cc, self.ss = np.flatnonzero(contact), np.flatnonzero(~contact)
        cc, ss = self.cc, self.ss
        g0 = s.kbar[cc] - hb._k[:, cc]  # full-contact g_u = g_v, (time, contact mesh)
        t0 = mesh_blocks(hb, g0, g0, w)
        r_cs = real_receptance(dense, h, cc, ss)
        self.r_cs = r_cs
        j_cc = np.eye(r_cs.shape[0]) - _times_blocks(real_receptance(dense, h, cc, cc), t0)
        self.j_sc = -_times_blocks(real_receptance(dense, h, ss, cc), t0)
        self.lu_cc = _lu(j_cc)
        y = dgetrs(*self.lu_cc, r_cs)[0]  # J_CC^-1 R_CS
        self.r_eff = real_receptance(dense, h, ss, ss) - self.j_sc @ y

    def matches(self, r, w: float, contact: np.ndarray) -> bool:
        return r is self.r and w == self.w and np.array_equal(contact, self.contact)


class CondensedFactor:
    """Block-LU solve of the Newton matrix whose contact-mesh columns are the full-contact
    ones, at the separating meshes' current derivatives ``g_u, g_v`` (time, mesh)."""

    condensed = True

    def precondition(self, rhs: np.ndarray) -> np.ndarray:
        return self.solve(rhs)

    def __init__(self, hb, cond: Condensation, g: tuple, w: float, deviation: float = 0.0):
        self.cond, self.nm = cond, hb.system.kbar.size
        self.deviation = float(deviation)  # contact_deviation of the condensed meshes
        self.nb = hb.basis.size
        ss = cond.ss
        t_s = mesh_blocks(hb, g[0][:, ss], g[1][:, ss], w)
        sigma = np.eye(cond.r_eff.shape[0]) - _times_blocks(cond.r_eff, t_s)
        self.j_cs = -_times_blocks(cond.r_cs, t_s)
        self.lu_s = _lu(sigma)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``J^-1 rhs`` (n,) by block elimination of the contact meshes."""
        c = self.cond
        b = rhs.reshape(self.nb, self.nm)
        z_c = dgetrs(*c.lu_cc, b[:, c.cc].ravel())[0]
        d_s = dgetrs(*self.lu_s, b[:, c.ss].ravel() - c.j_sc @ z_c)[0]
        d_c = z_c - dgetrs(*c.lu_cc, self.j_cs @ d_s)[0]
        out = np.empty((self.nb, self.nm))
        out[:, c.ss] = d_s.reshape(self.nb, -1)
        out[:, c.cc] = d_c.reshape(self.nb, -1)
        return out.ravel()
