"""Mesh-space receptances of the NTV sweep in pole-residue form (one eigen solve per order).

For harmonic ``l`` at mesh frequency ``w`` the modal block matrix of
:class:`~herringbone.analysis.ntv.harmonic_balance.Receptance` is a quadratic in ``w``
(the input speed is ``alpha w``, proportional to the mesh frequency):

    ``A_l(w) = diag(w_v^2) + w (i l c) + w^2 Q_l``,
    ``Q_l = -l^2 I + i l alpha g + alpha^2 k2``.

Its linearisation ``z = [x; w x]`` with ``C_l = [[0, I], [-Q^-1 Omega^2, -Q^-1 i l c]]``
(eigenpairs ``C_l S = S Lambda``) gives ``A_l(w)^-1 = S_top (w - Lambda)^-1 S^-1 [0; Q^-1]``,
so with ``Y = V Phi S_top`` (mesh, pole) and ``Z = S^-1 [0; Q^-1] (V Phi)^T`` (pole, mesh)

    ``R_l(w) = Y diag(1 / (w - lambda)) Z``

for every frequency (Tisseur and Meerbergen, *SIAM Review* 43, 2001, sec. 3.4): one
(mesh x pole x mesh) product per order and point instead of the block solves, and the
element-force harmonics ``rows Phi S_top (d * (Z N))`` from the same modal amplitudes.
Equal to the block solves to round-off times the eigenvector conditioning (tested against
``Receptance(basis="dof")``). The eigen solves (orders x blocks of ``2 m`` companions) cost
about as much as that many points of block solves, so only long sweeps use this.
"""

from __future__ import annotations

import numpy as np

from herringbone.analysis.ntv.harmonic_balance import Receptance
from herringbone.analysis.ntv.operator import NtvSystem


class PoleReceptance:
    """``R_l(w)`` of every order and frequency from per-order eigen decompositions.

    Parameters
    ----------
    system : NtvSystem
    rows : ndarray, shape (row, dof), optional
        Output rows (stacked element springs), as for :class:`Receptance`.
    """

    def __init__(self, system: NtvSystem, rows: np.ndarray | None = None):
        self.system = system
        self.blocks = Receptance(system, rows=rows)
        self.static = self.blocks.static
        self.has_rows = rows is not None
        # Input speed per unit mesh angular frequency (speed = alpha w).
        self.alpha = (system.input_speed(1.0) / (2 * np.pi)) if system.gyroscopic else 0.0
        self._orders: dict = {}

    def order(self, l: int) -> tuple:  # noqa: E741 (the harmonic order, as in the docs)
        """Poles ``lambda`` (pole,), ``Y`` (mesh, pole), ``Z`` (pole, mesh), ``rows Phi S_top``
        (row, pole) or None, of harmonic ``l >= 1`` (cached)."""
        if l not in self._orders:
            lam, ys, zs, rs = [], [], [], []
            for vphi, omega2, c, g, rphi, k2 in self.blocks._blocks:
                m = omega2.size
                eye = np.eye(m)
                q = -(l**2) * eye + 1j * l * self.alpha * g + self.alpha**2 * k2
                q_inv = np.linalg.inv(q)
                comp = np.zeros((2 * m, 2 * m), dtype=complex)
                comp[:m, m:] = eye
                comp[m:, :m] = -q_inv * omega2[None, :]
                comp[m:, m:] = -q_inv @ (1j * l * c)
                poles, s = np.linalg.eig(comp)
                right = np.linalg.solve(s, np.vstack([np.zeros((m, m)), q_inv]))  # (pole, m)
                lam.append(poles)
                ys.append(vphi @ s[:m])
                zs.append(right @ vphi.T)
                rs.append(None if rphi is None else rphi @ s[:m])
            self._orders[l] = (np.concatenate(lam), np.hstack(ys), np.vstack(zs),
                               None if rs[0] is None else np.hstack(rs))
        return self._orders[l]

    def stacked(self, n_harmonics: int) -> tuple:
        """:meth:`order` of l = 1..n stacked: poles (order-1, pole), ``Y`` (order-1, mesh,
        pole), ``Z`` (order-1, pole, mesh), rows (order-1, row, pole) or None (cached)."""
        key = ("stack", n_harmonics)
        if key not in self._orders:
            orders = [self.order(order) for order in range(1, n_harmonics + 1)]
            self._orders[key] = tuple(
                None if orders[0][i] is None else np.stack([o[i] for o in orders])
                for i in range(4)
            )
        return self._orders[key]

    def at(self, mesh_frequency_hz: float, n_harmonics: int) -> MeshReceptance:
        """The receptance operator at one mesh frequency, orders 0..n."""
        return MeshReceptance(self, 2 * np.pi * mesh_frequency_hz, n_harmonics)


class MeshReceptance:
    """``R_l`` (l = 0..n) at one mesh frequency, applied in pole-residue form.

    Stands in for the (order, mesh, mesh) array of :meth:`Receptance.evaluate` in
    :class:`~herringbone.analysis.ntv.harmonic_balance.HarmonicBalance`: ``apply`` gives
    ``R_l N_l``, ``dense`` the array itself (built once, on first use).
    """

    def __init__(self, poles: PoleReceptance, w: float, n_harmonics: int):
        self.poles = poles
        self.w = float(w)
        self.n_harmonics = int(n_harmonics)
        self.static = poles.static
        lam, self._y, self._z, self._rows = poles.stacked(self.n_harmonics)
        self._d = 1.0 / (self.w - lam)  # (order-1, pole)
        self._dense = None

    @property
    def shape(self) -> tuple[int, int, int]:
        n = self.static.shape[0]
        return (self.n_harmonics + 1, n, n)

    def modal(self, forces: np.ndarray) -> np.ndarray:
        """``d * (Z_l N_l)`` (order-1, pole) of complex ``N_l`` (order-1, mesh), l >= 1."""
        return self._d * np.matmul(self._z, forces[:, :, None])[:, :, 0]

    def apply(self, forces: np.ndarray) -> np.ndarray:
        """``R_l N_l`` for l = 1..n, complex (order-1, mesh), of ``N_l`` (order-1, mesh).

        By the dense ``R_l`` (one (mesh x pole x mesh) product per order, built once): a
        point takes several products, and the small dense ones are the cheapest.
        """
        return np.einsum("lij,lj->li", self.dense()[1:], forces)

    def dense(self) -> np.ndarray:
        """``R_l`` for l = 0..n, complex, shape (order, mesh, mesh)."""
        if self._dense is None:
            out = np.empty(self.shape, dtype=complex)
            out[0] = self.static
            out[1:] = np.matmul(self._y * self._d[:, None, :], self._z)
            self._dense = out
        return self._dense

    def element_harmonics(self, forces: np.ndarray) -> np.ndarray:
        """Output rows' harmonics ``T_l N_l`` (order, row), order 0 zero, of the mesh-space
        force harmonics ``N_l`` (order, mesh), l = 0..n."""
        g = np.matmul(self._rows, self.modal(forces[1 : self.n_harmonics + 1])[:, :, None])[:, :, 0]
        return np.vstack([np.zeros((1, g.shape[1]), complex), g])
