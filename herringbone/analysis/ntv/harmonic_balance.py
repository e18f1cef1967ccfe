"""Fast periodic steady state: harmonic balance condensed to mesh space.

The structure is linear; only the mesh springs vary and separate. With the mesh-space force
``n = kbar (u + a u') - f`` (:mod:`herringbone.analysis.ntv.operator`) the mesh displacement
``u = V q`` of a T-periodic steady state satisfies, harmonic by harmonic,

    ``U_0 = V q_s + R_0 N_0``,   ``U_l = R_l N_l``,   ``R_l = V H(l w) V^T``  (mesh x mesh)

with ``H(W) = (K - W^2 M + i W (C + W_in G1))^-1`` the LTI receptance (gyroscopics included)
and ``R_0`` the deflated static receptance (``V`` annihilates the rigid-body modes). Only the
16 mesh coordinates remain: ``16 (2H + 1)`` real unknowns for ``H`` harmonics.

* Linear time-varying (no separation, ``h = 1``): ``n = -(k - kbar)(u + a u') + k e`` is
  affine in ``u``; one linear solve gives the periodic solution, exact up to harmonic
  truncation (products of ``k`` and ``u`` are formed by sampling above the Nyquist rate of
  the product, so no aliasing).
* Separation: if the total deflection ``p = u - e`` reaches zero anywhere in the period, the
  nonlinear problem is solved by alternating frequency-time (AFT) harmonic balance with a
  semi-smooth Newton method (Jacobian from ``h`` at the time samples), more harmonics, a
  backtracking line search, and continuation from the previous separated point. If Newton
  fails, the caller falls back to BDF and flags the point.

Fourier layout: ``x(t) = Re sum_l X_l exp(i l tau)``; real unknowns ``(basis, mesh)`` with
basis ``[X_0, Re X_1..X_H, Im X_1..X_H]``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from herringbone.analysis.frf import dof_dynamic_stiffness, modal_block_stiffness
from herringbone.analysis.ntv.operator import NtvSystem
from herringbone.analysis.ntv.periodic import N_FINE, PeriodicState, fine_phase

LINEAR_HARMONICS = 12  # harmonics of the linear time-varying solve (k has 3: 4 products deep)
NONLINEAR_HARMONICS = 16  # with separation (the contact force has kinks; 16-48 agree to 0.1 %)
NEWTON_TOL = 1e-10  # |residual| / |x|
NEWTON_MAX_ITER = 30
EPS_START, EPS_FINAL, EPS_STAGES = 0.3, 1e-5, 10  # smoothing homotopy, x static deflection


class Receptance:
    """Mesh-space receptances ``R_l = V H(l w) V^T`` of the LTI structure with gyroscopics.

    Evaluated in the undamped elastic modal basis (:class:`ModalBasis`): with mass-normalised
    modes ``Phi``, ``R_l = (V Phi) A_l^-1 (V Phi)^T`` and ``A_l = diag(w_v^2) - W^2 I +
    i W (Phi^T C Phi + W_in Phi^T G1 Phi)``. This is exact (all elastic modes are kept; the
    rigid rotation has ``V r = 0`` and does not couple through ``C`` or ``G``), and ``A_l`` is
    block-diagonal by symmetry, so each block is solved alone: about ten times less work than
    solving ``K - W^2 M + i W (C + W_in G1)`` on the full DOF set
    (``basis="dof"``, kept as the reference).
    """

    def __init__(self, system: NtvSystem, basis: str = "modal", rows: np.ndarray | None = None):
        m = system.model
        self.system = system
        self._k, self._m, self._v = m.K, m.M, m.V
        self._c = m.proportional_damping()  # C = a K + b M (the NTV model needs it)
        deflated = m.deflated_stiffness(system.rigid)
        self.static = m.V @ np.linalg.solve(deflated, m.V.T)  # (mesh, mesh)
        self.basis = basis
        # Output rows (e.g. stacked element springs diag(k) B), shape (row, dof).
        self.rows = None if rows is None else np.asarray(rows, dtype=float)
        if basis == "modal":
            from herringbone.analysis.complex_modes import ModalBasis

            modal = ModalBasis(m, damping=self._c)
            vphi = m.V @ modal.phi
            rphi = self.rows @ modal.phi if self.rows is not None else None
            k2 = modal.k2 if system.gyroscopic else np.zeros_like(modal.k2)
            # Per block: (V Phi_b, omega_b^2, c_b, g_b, rows Phi_b or None, k2_b).
            self._blocks = [
                (vphi[:, b], modal.omega[b] ** 2, modal.c[np.ix_(b, b)], modal.g[np.ix_(b, b)],
                 None if rphi is None else rphi[:, b], k2[np.ix_(b, b)])
                for b in modal.blocks
            ]
        elif basis != "dof":
            raise ValueError(f"basis must be 'modal' or 'dof', got {basis!r}")

    def __call__(self, mesh_frequency_hz: float, n_harmonics: int) -> np.ndarray:
        """``R_l`` for l = 0..n, complex, shape (order, mesh, mesh)."""
        return self.evaluate(mesh_frequency_hz, n_harmonics, transfer=False)[0]

    def evaluate(self, mesh_frequency_hz: float, n_harmonics: int, transfer: bool = True):
        """``R_l`` and the output transfer ``T_l = rows H(l w) V^T`` for l = 0..n.

        The DOF response of a mesh-space force harmonic is ``q_l = H(l w) V^T N_l``
        (``M q'' + (C + W_in G1) q' + K q = F_s + V^T n``), so the output rows carry
        ``rows q_l = T_l N_l``. ``T_l`` reuses the modal solves of ``R_l``:
        ``T_l = sum_b (rows Phi_b) A_b^-1 (V Phi_b)^T``. ``T_0`` is left zero (the mean is
        not needed for the dynamic part).

        Returns
        -------
        r : ndarray of complex, shape (order, mesh, mesh)
        t : ndarray of complex, shape (order, row, mesh), or None without rows or
            when ``transfer`` is False.
        """
        n_mesh = self._v.shape[0]
        out = np.empty((n_harmonics + 1, n_mesh, n_mesh), dtype=complex)
        out[0] = self.static
        want = transfer and self.rows is not None
        t = np.zeros((n_harmonics + 1, self.rows.shape[0], n_mesh), complex) if want else None
        w = 2 * np.pi * mesh_frequency_hz
        speed = self.system.input_speed(mesh_frequency_hz) if self.system.gyroscopic else 0.0
        big_w = w * np.arange(1, n_harmonics + 1)
        if self.basis == "modal":
            out[1:] = 0.0
            for vphi, omega2, c, g, rphi, k2 in self._blocks:
                a = modal_block_stiffness(omega2, c + speed * g, big_w)
                a = a + speed**2 * k2[None]  # carrier-frame stiffness (zero, carrier held)
                rhs = np.broadcast_to(vphi.T.astype(complex), (big_w.size,) + vphi.T.shape)
                x = np.linalg.solve(a, rhs)  # A_b^-1 (V Phi_b)^T, (order, mode, mesh)
                out[1:] += vphi[None] @ x
                if want:
                    t[1:] += rphi[None] @ x
            return out, t
        damping = self._c + speed * self.system.G1
        vt = self._v.T.astype(complex)
        for order, ww in enumerate(big_w, start=1):
            a = dof_dynamic_stiffness(self._k + speed**2 * self.system.K2, self._m, damping, ww)
            x = np.linalg.solve(a, vt)  # H V^T, (dof, mesh)
            out[order] = self._v @ x
            if want:
                t[order] = self.rows @ x
        return out, t


@dataclass(frozen=True)
class Basis:
    """Real trigonometric basis of ``H`` harmonics sampled at ``n`` phases."""

    n_harmonics: int
    n_time: int

    @property
    def size(self) -> int:
        return 2 * self.n_harmonics + 1

    def phase(self) -> np.ndarray:
        return 2 * np.pi * np.arange(self.n_time) / self.n_time

    def synthesis(self, phase: np.ndarray | None = None) -> np.ndarray:
        """``E`` (time, basis): samples ``x = E X``."""
        tau = self.phase() if phase is None else phase
        lt = np.outer(tau, np.arange(1, self.n_harmonics + 1))
        return np.hstack([np.ones((tau.size, 1)), np.cos(lt), -np.sin(lt)])

    def analysis(self) -> np.ndarray:
        """``P`` (basis, time): coefficients from samples, ``P E = I``."""
        e = self.synthesis()
        weights = np.full(self.size, 2.0 / self.n_time)
        weights[0] = 1.0 / self.n_time
        return weights[:, None] * e.T

    def derivative(self) -> np.ndarray:
        """``D`` (basis, basis): d/dtau in coefficients (``X_l -> i l X_l``)."""
        h = self.n_harmonics
        d = np.zeros((self.size, self.size))
        orders = np.arange(1, h + 1)
        d[1 : h + 1, h + 1 :] = np.diag(-orders)  # Re X'_l = -l Im X_l
        d[h + 1 :, 1 : h + 1] = np.diag(orders)  # Im X'_l = l Re X_l
        return d

    def to_complex(self, x: np.ndarray) -> np.ndarray:
        """(basis, mesh) real to (order, mesh) complex ``X_l``, l = 0..H."""
        h = self.n_harmonics
        out = np.empty((h + 1, x.shape[1]), dtype=complex)
        out[0] = x[0]
        out[1:] = x[1 : h + 1] + 1j * x[h + 1 :]
        return out

    def from_complex(self, c: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`to_complex`, truncating or zero-padding orders."""
        h = self.n_harmonics
        x = np.zeros((self.size, c.shape[1]))
        n = min(h, c.shape[0] - 1)
        x[0] = c[0].real
        x[1 : n + 1] = c[1 : n + 1].real
        x[h + 1 : h + 1 + n] = c[1 : n + 1].imag
        return x


@lru_cache(maxsize=8)
def _rotation(n_orders: int) -> tuple[np.ndarray, np.ndarray]:
    """``cos(l tau)``, ``sin(l tau)`` at the fine phases, (time, order) each, l = 0..n-1
    (read-only): ``Re sum X_l exp(i l tau) = cos @ Re X - sin @ Im X``."""
    lt = np.outer(fine_phase(N_FINE), np.arange(n_orders))
    parts = np.cos(lt), np.sin(lt)
    parts[0].flags.writeable = parts[1].flags.writeable = False
    return parts


@dataclass
class HbPoint:
    """Solution at one mesh frequency: complex ``U_l`` (order, mesh) of ``u = V q``.

    ``forces`` holds the mesh-space force harmonics ``N_l`` (order, mesh) of the solution
    (``U_l = R_l N_l``), from which the DOF response ``q_l = H(l w) V^T N_l`` follows.
    """

    coefficients: np.ndarray
    nonlinear: bool
    converged: bool
    iterations: int
    forces: np.ndarray | None = None

    def state(self, system: NtvSystem, mesh_frequency_hz: float,
              transfer: np.ndarray | None = None,
              element_harmonics: np.ndarray | None = None) -> PeriodicState:
        """Fine-grid samples of the steady state (:class:`PeriodicState`).

        ``transfer`` (order, row, mesh), ``T_l`` of :meth:`Receptance.evaluate` for the same
        harmonic count: the output rows' dynamic part ``sum_(l>=1) Re T_l N_l e^(i l tau)``
        is sampled too (``element_max``); or ``element_harmonics`` ``T_l N_l`` (order, row).
        """
        cos, sin = _rotation(self.coefficients.shape[0])
        g, elements = element_harmonics, None  # (order, row)
        if g is None and transfer is not None and self.forces is not None:
            g = np.einsum("lrm,lm->lr", transfer, self.forces)
        if g is not None:
            elements = cos[:, 1:] @ g[1:].real - sin[:, 1:] @ g[1:].imag
        u = cos @ self.coefficients.real - sin @ self.coefficients.imag
        return PeriodicState.from_motion(system, u, elements=elements)


class HarmonicBalance:
    """Mesh-space harmonic balance for one :class:`NtvSystem` and harmonic count."""

    chord = None  # a Chord (herringbone.analysis.ntv.chord): reused Newton matrices

    def __init__(self, system: NtvSystem, n_harmonics: int, n_time: int | None = None):
        exc = system.excitation
        order = int(exc.harmonics.max())
        if n_time is None:
            # Above the Nyquist rate of (degree-H motion) x (degree-L stiffness) products.
            n_time = int(2 ** np.ceil(np.log2(2 * (2 * n_harmonics + order) + 2)))
        self.system = system
        self.basis = Basis(n_harmonics, n_time)
        self._e = self.basis.synthesis()
        self._p = self.basis.analysis()
        self._d = self.basis.derivative()
        tau = self.basis.phase()
        self._te = exc.te_samples(tau)
        self._k = exc.stiffness_samples(tau)
        self._static = system.static_deflection

    def _mesh_force(self, x, w, contact=None, eps=0.0):
        """Mesh-space force coefficients ``N`` (basis, mesh) and its sampled derivatives.

        ``contact`` forces the contact flags (True: linear time-varying); otherwise the
        contact function is ``max(p, 0)``, smoothed to ``(p + sqrt(p^2 + eps^2)) / 2`` for
        ``eps > 0`` (homotopy). Returns ``N`` and ``(g_u, g_v)``, the derivatives of the
        sampled ``n`` with respect to ``u`` and ``a u'``, shape (time, mesh).
        """
        s = self.system
        u = self._e @ x
        ud = w * (self._e @ (self._d @ x))
        p = u - self._te
        if contact is not None:
            h = np.broadcast_to(contact, p.shape).astype(float)
            sp, dh = h * p, 0.0
        elif eps > 0:
            root = np.sqrt(p**2 + eps**2)
            h = 0.5 * (1 + p / root)
            sp = 0.5 * (p + root)
            dh = 0.5 * eps**2 / root**3
        else:
            h = (p > 0.0).astype(float)
            sp, dh = h * p, 0.0
        f = self._k * (sp + s.a * h * ud)
        n = s.kbar * (u + s.a * ud) - f
        g_u = s.kbar - self._k * (h + s.a * ud * dh)
        g_v = s.kbar - self._k * h
        return self._p @ n, (g_u, g_v)

    def _apply(self, r, n: np.ndarray) -> np.ndarray:
        """``R N`` in the real layout, (basis, mesh); ``r`` (order, mesh, mesh) or a
        :class:`~herringbone.analysis.ntv.poles.MeshReceptance`."""
        h = self.basis.n_harmonics
        out = np.empty_like(n)
        if isinstance(r, np.ndarray):
            out[0] = r[0].real @ n[0]
            c = np.einsum("lij,lj->li", r[1:], n[1 : h + 1] + 1j * n[h + 1 :])
        else:
            out[0] = r.static @ n[0]
            c = r.apply(n[1 : h + 1] + 1j * n[h + 1 :])
        out[1 : h + 1], out[h + 1 :] = c.real, c.imag
        out[0] += self._static
        return out

    def residual(self, x, r, w, contact=None, eps=0.0):
        n, g = self._mesh_force(x, w, contact, eps)
        return x - self._apply(r, n), g

    def jacobian(self, g, r, w) -> np.ndarray:
        """``I - R dN/dx`` with ``dN = g_u du + a g_v du'`` (sampled); shape (n, n)."""
        s = self.system
        hh = self.basis.n_harmonics
        g_u, g_v = g
        r = r if isinstance(r, np.ndarray) else r.dense()
        # Per mesh j: P diag(g_j) E, one batched BLAS product, shape (mesh, basis, basis).
        t = np.matmul(self._p[None] * g_u.T[:, None, :], self._e)
        pgv = np.matmul(self._p[None] * g_v.T[:, None, :], self._e)
        t = np.moveaxis(t + s.a * w * (pgv @ self._d), 0, -1)  # (basis, basis, mesh)
        nb, nm = self.basis.size, s.kbar.size
        rt = np.empty((nb, nm, nb, nm))
        rt[0] = r[0].real[:, None, :] * t[0][None, :, :]
        z = r[1:, :, None, :] * (t[1 : hh + 1] + 1j * t[hh + 1 :])[:, None, :, :]
        rt[1 : hh + 1], rt[hh + 1 :] = z.real, z.imag
        return np.eye(nb * nm) - rt.reshape(nb * nm, nb * nm)

    def solve_linear(self, r: np.ndarray, w: float) -> HbPoint:
        """The linear time-varying solution (full contact), one linear solve."""
        if self.chord is not None:  # the fast path (herringbone.analysis.ntv.chord)
            return self.chord.solve_linear(r, w)
        shape = (self.basis.size, self.system.kbar.size)
        x0 = np.zeros(shape)
        contact = np.ones_like(self._k, dtype=bool)
        res, g = self.residual(x0, r, w, contact)
        x = x0 - np.linalg.solve(self.jacobian(g, r, w), res.ravel()).reshape(shape)
        n, _ = self._mesh_force(x, w, contact)
        return HbPoint(self.basis.to_complex(x), False, True, 1, self.basis.to_complex(n))

    def newton(self, x, r, w, eps, max_iter=NEWTON_MAX_ITER):
        """Damped Newton at smoothing ``eps``; returns (x, converged, iterations)."""
        if self.chord is not None:
            return self.chord.newton(x, r, w, eps, max_iter)
        shape = x.shape
        res, g = self.residual(x, r, w, eps=eps)
        norm = np.linalg.norm(res)
        for it in range(max_iter + 1):
            if norm <= NEWTON_TOL * max(np.linalg.norm(x), 1e-30):
                return x, True, it
            if it == max_iter:
                break
            dx = np.linalg.solve(self.jacobian(g, r, w), -res.ravel()).reshape(shape)
            step = 1.0
            while True:
                trial = x + step * dx
                res_t, g_t = self.residual(trial, r, w, eps=eps)
                norm_t = np.linalg.norm(res_t)
                if norm_t < (1 - 1e-4 * step) * norm or step < 1e-3:
                    break
                step *= 0.5
            x, res, g, norm = trial, res_t, g_t, norm_t
        return x, False, max_iter

    def solve_nonlinear(self, r: np.ndarray, w: float, guess: np.ndarray,
                        continued: bool = False) -> HbPoint:
        """Periodic solution with separation from ``guess`` (order, mesh) complex.

        A continued ``guess`` (the previous separated point) is tried first at the final
        smoothing; otherwise (or if that fails) the smoothing homotopy runs from
        ``EPS_START`` down to ``EPS_FINAL`` (fractions of the mean static deflection),
        each stage starting from the last. The final smoothing error in the contact force
        is below ``EPS_FINAL / 2`` of the mean load.
        """
        scale = float(np.mean(self.system.static_deflection))
        x = self.basis.from_complex(guess)
        total = 0
        if continued:
            xc, ok, its = self.newton(x, r, w, EPS_FINAL * scale, max_iter=12)
            total += its
            if ok:
                return self._point(xc, w, EPS_FINAL * scale, True, total)
        eps_list = EPS_START * scale * np.logspace(0, np.log10(EPS_FINAL / EPS_START),
                                                   EPS_STAGES)
        ok = False
        for eps in eps_list:
            x_new, ok, its = self.newton(x, r, w, eps)
            total += its
            if not ok:
                break
            x = x_new
        return self._point(x, w, eps_list[-1], ok, total)

    def _point(self, x, w, eps, converged, iterations) -> HbPoint:
        """A separated solution with its mesh-space force harmonics (at smoothing ``eps``)."""
        n, _ = self._mesh_force(x, w, eps=eps)
        return HbPoint(self.basis.to_complex(x), True, converged, iterations,
                       self.basis.to_complex(n))


@dataclass
class HbSweep:
    """Per-point outcomes of :func:`hb_sweep`."""

    states: list  # PeriodicState or None (needs BDF fallback)
    nonlinear: np.ndarray  # (mesh_frequency,) bool
    converged: np.ndarray
    iterations: np.ndarray
    coefficients: list | None = None  # U_l (order, mesh) per point, None where failed


def hb_sweep(system: NtvSystem, mesh_frequency_hz, progress=None,
             linear_harmonics: int = LINEAR_HARMONICS,
             nonlinear_harmonics: int = NONLINEAR_HARMONICS,
             rows: np.ndarray | None = None) -> HbSweep:
    """Harmonic balance over a sweep; points where Newton fails come back as ``None``.

    ``rows`` (row, dof): output operator (stacked element springs) whose dynamic part is
    recovered from the mesh-space forces, ``rows q_l = rows H(l w) V^T N_l``, and reported
    as the states' ``element_max``. Block-solve receptances and a fresh Newton matrix every
    step: the reference of :func:`herringbone.analysis.ntv.chord.fast_sweep`.
    """
    freqs = np.asarray(mesh_frequency_hz, dtype=float)
    receptance = Receptance(system, rows=rows)
    linear = HarmonicBalance(system, linear_harmonics)
    solvers = {}  # harmonic count -> HarmonicBalance, built on first separation
    states, flags, ok, iters, coeffs = [], [], [], [], []
    previous = None  # last separated solution (continuation)
    for n, f in enumerate(freqs):
        w = 2 * np.pi * f
        r, t = receptance.evaluate(f, linear_harmonics)
        point = linear.solve_linear(r, w)
        state = point.state(system, f, t)
        if state.separated.any():
            # Retry with twice the harmonics before giving up (to the BDF fallback).
            for count in (nonlinear_harmonics, 2 * nonlinear_harmonics):
                if count not in solvers:
                    solvers[count] = HarmonicBalance(system, count, n_time=8 * count)
                r, t = receptance.evaluate(f, count)
                point = None
                if previous is not None:
                    point = solvers[count].solve_nonlinear(r, w, previous, continued=True)
                if point is None or not point.converged:
                    guess = linear_point_guess(linear, r, w)
                    point = solvers[count].solve_nonlinear(r, w, guess)
                if point.converged:
                    break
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


def linear_point_guess(linear: HarmonicBalance, r: np.ndarray, w: float) -> np.ndarray:
    """The full-contact solution as a Newton starting point (order, mesh)."""
    n = linear.basis.n_harmonics
    return linear.solve_linear(r[: n + 1], w).coefficients
