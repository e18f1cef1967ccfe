"""The Newmark recursion of :mod:`herringbone.analysis.error_time` in blocks of steps: the
same steps and the same active-set contact solve, with a fraction of the work per step.

With modal damping every mode is its own linear recursion. Newmark's average acceleration
with a consistent acceleration is the trapezoidal rule on ``x = (eta, eta')``,
``x' = F x + (0, p)``, ``F = [[0, 1], [-w^2, -c]]`` (per mode, ``p = Phi_V^T n`` its modal force):
``x_j = Phi x_(j-1) + gamma (p_(j-1) + p_j)`` with ``Phi = (I - dt/2 F)^-1 (I + dt/2 F)``,
``gamma = (I - dt/2 F)^-1 (0, dt/2)``. In terms of the state before the step's own force,
``xi_j = Phi x_j + gamma p_j``, it is ``xi_j = Phi xi_(j-1) + kappa p_j``, ``kappa = (Phi + I)
gamma``, the mesh deflection the history predicts is ``a_j = u_s + Phi_V [xi_(j-1)]_eta`` and
the step solves ``u_j = a_j + G n_j(u_j)``, ``G = Phi_V diag(gamma_eta) Phi_V^T``. Over a block
of ``b`` steps from ``xi_0``, exactly,

    ``a_i = u_s + Phi_V [Phi^(i-1) xi_0]_eta + sum_(k=0)^(i-2) H_k n_(i-1-k)``,
    ``H_k = Phi_V diag([Phi^k kappa]_eta) Phi_V^T`` (mesh, mesh)

    ``xi_b = Phi^b xi_0 + sum_(s=0)^(b-1) Phi^s kappa p_(b-s)``

(elementwise over the modes with the 2 x 2 powers), so the modal state is touched once per
block. Where every mesh is in contact the step is linear, ``n_i = (kbar - k_i) u_i + k_i e_i``:

    ``n_i = c_i + D_i M_i w_i``,   ``w_i = sum_k H_k n_(i-1-k)``,   ``M_i = (I - G D_i)^-1``,
    ``D_i = diag(kbar - k_i)``,   ``c_i = D_i M_i (a_i^free + G k_i e_i) + k_i e_i``

(``a_i^free`` the part of ``a_i`` from ``xi_0``): two small BLAS products per step, the
inverses computed for many steps at once. A block is first run on that assumption (every mesh
in contact, as at the previous step); its deflections ``u_i = a_i + G n_i`` are then checked
against the contact condition in one product. From the first step that opens a mesh, the
active-set iteration of the reference loop runs (flags from the all-in-contact try, a 16 x 16
solve per try), step by step until every mesh is in contact again. Memory: the samples and
inverses of a chunk of steps (or of the whole period where they fit); the caller keeps the
period's ``u``, ``n`` and contact force.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg.blas import dgemv

BLOCK = 32  # steps per block (the per-step product grows with it, the block work shrinks)
CHUNK = 2048  # steps whose samples and all-in-contact inverses are computed at once


class ModalBlocks:
    """The trapezoidal recursion of every mode for blocks of ``b`` steps.

    Parameters
    ----------
    vl : ndarray, shape (mesh, mode)
        ``Phi_V``.
    omega2, damping : ndarray, shape (mode,)
        ``w^2`` and the modal damping ``c`` (diagonal).
    dt : float
    n_time : int
        Steps per period; the block length divides it.
    """

    def __init__(self, vl: np.ndarray, omega2: np.ndarray, damping: np.ndarray, dt: float,
                 n_time: int):
        self.b = b = math.gcd(n_time, BLOCK)  # a power of two: n_time is 2^p x refine
        self.vl = vl
        n_mesh, m = vl.shape
        h = dt / 2
        f = np.zeros((m, 2, 2))
        f[:, 0, 1], f[:, 1, 0], f[:, 1, 1] = 1.0, -omega2, -damping
        eye = np.eye(2)[None]
        left = np.linalg.inv(eye - h * f)
        step = left @ (eye + h * f)  # Phi (mode, 2, 2)
        gamma = left[:, :, 1] * h  # (mode, 2)
        self.g = (vl * gamma[:, 0]) @ vl.T
        kappa = gamma + np.einsum("mij,mj->mi", step, gamma)
        powers = np.empty((b + 1, m, 2, 2))  # Phi^s, s = 0..b
        powers[0] = np.eye(2)
        for s in range(b):
            powers[s + 1] = step @ powers[s]
        self.free = powers[:b, :, 0, :]  # (b, mode, 2): [Phi^i]_eta row
        self.power = powers[b]
        self.kick = np.einsum("smij,mj->smi", powers[:b], kappa)  # Phi^s kappa (b, mode, 2)
        markov = [(vl * self.kick[k, :, 0]) @ vl.T for k in range(b - 1)]
        self.markov = np.asfortranarray(np.hstack(markov) if b > 1 else np.zeros((n_mesh, 0)))
        self.phi, self.gamma = step, gamma

    def state(self, eta: np.ndarray, vel: np.ndarray, p: np.ndarray) -> np.ndarray:
        """``xi = Phi x + gamma p`` (mode, 2) of the modal state ``x`` and force ``p`` at a
        step."""
        return np.einsum("mij,mj->mi", self.phi, np.stack([eta, vel], axis=1)) \
            + self.gamma * p[:, None]


def active_set_step(g: np.ndarray, kbar: np.ndarray, a: np.ndarray, k: np.ndarray,
                    e: np.ndarray, h: np.ndarray, max_tries: int, eye: np.ndarray):
    """The mesh deflection of one step, ``u = a + G n(u)``, ``n = kbar u - k h (u - e)``, by
    the active-set iteration: contact flags ``h`` from the guess, solve, repeat until the
    flags repeat.

    Returns ``u`` (mesh,), the flags (those ``u`` was solved with where they settled, else
    the last try's new ones) and whether they settled within ``max_tries`` (``eye``: the
    mesh identity, passed to keep it out of the step).
    """
    for _ in range(max_tries):
        kh = k * h
        u = np.linalg.solve(eye - g * (kbar - kh), a + g @ (kh * e))
        h_new = u > e
        if (h_new == h).all():
            return u, h, True
        h = h_new
    return u, h, False


def contact_inverses(g: np.ndarray, kbar: np.ndarray, k: np.ndarray, e: np.ndarray):
    """The all-in-contact step at samples ``k``, ``e`` (time, mesh): ``D M`` (time, mesh, mesh)
    and ``D M G (k e) + k e`` (``D = diag(kbar - k)``, ``M = (I - G D)^-1``)."""
    gain = kbar - k
    ke = k * e
    dm = gain[:, :, None] * np.linalg.inv(np.eye(kbar.size)[None] - g[None] * gain[:, None, :])
    return dm, np.einsum("tij,tj->ti", dm, ke @ g.T) + ke


def period_inverses(g: np.ndarray, kbar: np.ndarray, k: np.ndarray, e: np.ndarray):
    """:func:`contact_inverses` of every step, computed a chunk at a time into the result (its
    temporaries would double the peak of a whole-period call)."""
    n_time, n_mesh = k.shape
    dm, dke = np.empty((n_time, n_mesh, n_mesh)), np.empty((n_time, n_mesh))
    for lo in range(0, n_time, CHUNK):
        dm[lo:lo + CHUNK], dke[lo:lo + CHUNK] = contact_inverses(
            g, kbar, k[lo:lo + CHUNK], e[lo:lo + CHUNK])
    return dm, dke


def integrate_period(rec: ModalBlocks, xi: np.ndarray, h: np.ndarray, n_time: int, chunk,
                     kbar: np.ndarray, u_s: np.ndarray, us: np.ndarray, ns: np.ndarray,
                     fs: np.ndarray, max_tries: int):
    """Steps ``1 .. n_time`` of a period (index ``n_time`` stored at 0) from ``xi`` at 0.

    Parameters
    ----------
    rec : ModalBlocks
    xi : ndarray, shape (mode, 2)
        The state before the force of step 0 (:meth:`ModalBlocks.state`).
    h : ndarray of bool, shape (mesh,)
        Contact flags at ``t = 0``.
    chunk : callable
        ``chunk(index)`` -> ``k``, ``e`` (steps, mesh) and :func:`contact_inverses` of the
        steps ``index``.
    us, ns, fs : ndarray, shape (n_time, mesh)
        Filled with ``u``, ``n`` and the contact force at each step's index.

    Returns
    -------
    xi, h : the state and flags at ``t = T``.
    unsettled : int
        Steps whose active set still changed at its last try (``max_tries``).
    """
    b, n_mesh = rec.b, kbar.size
    g, vl = rec.g, rec.vl
    eye = np.eye(n_mesh)
    buf = np.zeros(b * n_mesh)  # n of the block's steps, step i at slot b - 1 - i
    rows = buf.reshape(b, n_mesh)[::-1]  # step i's force at row i (a view)
    slots = [rows[i] for i in range(b)]
    history = [(rec.markov[:, :n_mesh * i], buf[n_mesh * (b - i):]) for i in range(b)]
    w = np.zeros((b, n_mesh))  # the block history's deflection of each step
    unsettled = 0
    free, power, kick = rec.free, rec.power, rec.kick
    for lo in range(0, n_time, CHUNK):
        idx = (1 + np.arange(lo, min(lo + CHUNK, n_time))) % n_time
        k, e, (dm, dke) = chunk(idx)
        u_chunk = np.empty((idx.size, n_mesh))
        for blo in range(0, idx.size, b):
            eta_free = free[:, :, 0] * xi[:, 0] + free[:, :, 1] * xi[:, 1]  # (b, mode)
            base = u_s + eta_free @ vl.T  # a_i^free
            c = np.einsum("tij,tj->ti", dm[blo:blo + b], base) + dke[blo:blo + b]
            i = 0
            while i < b:
                if h.all():  # optimistic: every mesh in contact to the block's end
                    rows[i:] = c[i:]
                    for j in range(max(i, 1), b):
                        hist, past = history[j]
                        dgemv(1.0, hist, past, 0.0, w[j], overwrite_y=1)
                        dgemv(1.0, dm[blo + j].T, w[j], 1.0, slots[j], trans=1, overwrite_y=1)
                    if i == 0:
                        w[0] = 0.0
                    u = base[i:] + w[i:] + rows[i:] @ g.T
                    closed = u > e[blo + i:blo + b]
                    opened = np.flatnonzero(~closed.all(axis=1))
                    good = b - i if opened.size == 0 else int(opened[0])
                    u_chunk[blo + i:blo + i + good] = u[:good]
                    if opened.size == 0:
                        break
                    h = closed[good]  # the flags of the all-in-contact try at that step
                    i += good
                t = blo + i
                kt, et = k[t], e[t]
                hist, past = history[i]
                u, h, settled = active_set_step(g, kbar, base[i] + hist @ past, kt, et, h,
                                                max_tries, eye)
                unsettled += not settled
                slots[i][:] = (kbar - kt * h) * u + kt * h * et
                u_chunk[t] = u
                i += 1
            p = rows[::-1] @ vl  # modal forces, slot order (b, mode)
            xi = np.einsum("mij,mj->mi", power, xi) + np.einsum("smi,sm->mi", kick, p)
        f = np.where(u_chunk > e, k * (u_chunk - e), 0.0)
        us[idx], fs[idx], ns[idx] = u_chunk, f, kbar * u_chunk - f
    return xi, h, unsettled
