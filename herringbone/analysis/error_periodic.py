"""Error-induced dynamics with tooth separation: the periodic steady state over the common
period of the members' rotations (``error-response --mesh-model ntv``).

Turning errors repeat every ``L = lcm(Z_m)`` mesh cycles over the members ``m`` that carry one
(sun ``Z_s``, planets ``Z_p``, ring ``Z_r``); the mesh stiffness ``k(t)`` repeats every mesh
cycle, so the whole excitation has period ``L`` mesh cycles. The structure is linear and
everything nonlinear lives in mesh space, so the problem is condensed to the mesh deflections
``u = V q`` at the harmonics ``n w_m / L``, ``n = 0..N = H L`` (``H`` mesh harmonics):

    ``U_0 = u_s + R_0 N_0``,   ``U_n = R(n w_m / L) N_n``,   ``n(t) = kbar u - f(t)``,
    ``f = k(t) max(u - e(t), 0)``

with ``R(W) = V H(W) V^T`` the mesh-space receptance of the LTI structure (mesh springs
``kbar``, damping of the LTI model, no gyroscopic terms: :class:`MeshReceptance`), ``R_0`` the
deflated static compliance, ``u_s`` the deflection of the input torque and ``e(t)`` the errors
(pins, thickness and apex as a constant, the turning errors as their lines). Where every mesh
stays in contact, ``n = kbar u - k(t)(u - e)`` and this is the linear superposition of
:mod:`herringbone.analysis.error_response` (``"ltv"``) plus the static load's own parametric
response at the mesh harmonics (integer orders, which the superposition leaves out).

The residual is formed by alternating frequency-time: the harmonics are synthesised on
``M >= 4 N`` samples of the common period (FFT), the contact force evaluated there and
analysed back (FFT). It is solved by a semi-smooth Newton method whose steps are solved by
GMRES with the exact Jacobian-vector product ``v - R FFT[(kbar - k h) IFFT v]`` (``h`` the
contact flags on the grid), preconditioned per harmonic by ``(I - R_n diag(g))^-1`` with ``g``
the time average of ``kbar - k h`` (the averaged Jacobian), and a backtracking line search.
Convergence: ``|residual| <= NEWTON_TOL |U|``. It converges in a few steps where every mesh
stays in contact (the linear time-varying problem); where teeth separate the iteration as built
stalls (ill-conditioned Jacobian where a planet nearly floats, cycling contact sets) and the
point is returned with ``converged`` False (docs/load_sharing.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse.linalg import LinearOperator, gmres

from herringbone.errors import ConfigError

DEFAULT_HARMONICS = 8  # mesh harmonics H (the contact force has kinks; see docs/errors.md)
MAX_LINES = 40_000  # N = H L: harmonics of the common period (memory ~ 2 x 16 x 16 x N complex)
NEWTON_TOL = 1e-9  # |residual| / |U|
NEWTON_MAX_ITER = 25
GMRES_RTOL = 1e-3  # inner tolerance (relative to the Newton residual), tightened near the end
GMRES_MAX = 5  # restarts of 60 GMRES iterations per Newton step


@dataclass(frozen=True)
class PeriodicProblem:
    """The frequency-independent data of one periodic error-response problem.

    Attributes
    ----------
    period : int
        ``L``: the common period, mesh cycles.
    harmonics : int
        ``H``: mesh harmonics kept (``N = H L`` harmonics of the period).
    kbar : ndarray, shape (mesh,)
        Mean mesh stiffness (the LTI springs of ``R``), N/m.
    stiffness : dict of int to ndarray
        ``kappa_l`` (mesh,) complex for ``l != 0``: ``k(t) = kbar + sum_l kappa_l e^(i l w t)``.
    mean_error : ndarray, shape (mesh,)
        Errors that do not turn, m.
    lines : list of (int, ndarray)
        Turning error terms: harmonic index ``n = mu L`` and complex amplitude (mesh,), m.
    torque_deflection : ndarray, shape (mesh,)
        ``u_s``: mesh deflection of the input torque, all meshes in contact (kbar), m.
    compliance : ndarray, shape (mesh, mesh)
        ``R_0``, m/N.
    """

    period: int
    harmonics: int
    kbar: np.ndarray
    stiffness: dict
    mean_error: np.ndarray
    lines: list
    torque_deflection: np.ndarray
    compliance: np.ndarray

    @property
    def size(self) -> int:
        """``N``: highest harmonic of the period."""
        return self.harmonics * self.period

    @property
    def n_time(self) -> int:
        """Samples of the period: a power of two, at least ``4 N`` (products of the motion
        with ``k(t)`` and the contact kinks are resolved without folding into the band)."""
        return int(2 ** math.ceil(math.log2(4 * self.size + 8)))

    def samples(self):
        """``k(t)`` and ``e(t)`` on the grid, shape (time, mesh)."""
        return self.samples_at(2 * np.pi * np.arange(self.n_time) / self.n_time)

    def samples_at(self, tau: np.ndarray):
        """``k(t)`` and ``e(t)`` at the phases ``tau`` of the period, shape (time, mesh)."""
        k = np.broadcast_to(self.kbar, (tau.size, self.kbar.size)).copy()
        for order, kap in self.stiffness.items():
            k += (np.exp(1j * order * self.period * tau)[:, None] * kap).real
        e = np.broadcast_to(self.mean_error, k.shape).copy()
        for n, amp in self.lines:
            e += (np.exp(1j * n * tau)[:, None] * amp).real
        return k, e


def check_size(period: int, harmonics: int, periods: dict[str, int]) -> None:
    """Refuse a common period too long to solve, in one line naming the errors behind it."""
    if harmonics * period <= MAX_LINES:
        return
    why = ", ".join(f"{name} (Z = {z})" for name, z in periods.items())
    fewer = "" if period > MAX_LINES else f"lower --harmonics (at most {MAX_LINES // period}), "
    raise ConfigError(
        "errors", f"the turning errors of {why} repeat every {period} mesh cycles: "
        f"{harmonics} x {period} harmonics exceed the limit {MAX_LINES} of the ntv solve; "
        f"keep fewer members with turning errors, {fewer}or use --mesh-model ltv "
        "(superposition)")


def synthesis(x: np.ndarray, n_time: int) -> np.ndarray:
    """Samples (time, mesh) of ``Re sum_n X_n e^(i n tau)``, ``X`` (harmonic, mesh)."""
    c = x * (n_time / 2.0)
    c[0] = x[0].real * n_time
    return np.fft.irfft(c, n=n_time, axis=0)


def analysis(samples: np.ndarray, size: int) -> np.ndarray:
    """Harmonics ``X_n`` (n = 0..size) of real samples (time, mesh)."""
    c = np.fft.rfft(samples, axis=0)[: size + 1] * (2.0 / samples.shape[0])
    c[0] = c[0].real / 2
    return c


@dataclass
class PeriodicState:
    """The solved periodic state at one mesh frequency.

    Attributes
    ----------
    deflection : ndarray of complex, shape (harmonic, mesh)
        ``U_n``, m.
    force : ndarray of complex, shape (harmonic, mesh)
        Contact-force harmonics ``F_n`` (``F_0`` the mean load), N.
    drive : ndarray of complex, shape (harmonic, mesh)
        Mesh-space force on the structure ``N_n``, N.
    force_samples : ndarray, shape (time, mesh)
        Contact force on the time grid, N (never negative).
    separation : ndarray, shape (mesh,)
        Fraction of the period each mesh is open.
    iterations : int
    converged : bool
    residual : float
        Final ``|residual| / |U|``.
    """

    deflection: np.ndarray
    force: np.ndarray
    drive: np.ndarray
    force_samples: np.ndarray
    separation: np.ndarray
    iterations: int
    converged: bool
    residual: float


class PeriodicSolver:
    """AFT harmonic balance of a :class:`PeriodicProblem` at one mesh frequency.

    Parameters
    ----------
    problem : PeriodicProblem
    receptance : ndarray of complex, shape (harmonic, mesh, mesh)
        ``R_n`` for n = 0..N (``R_0`` the static compliance).
    """

    def __init__(self, problem: PeriodicProblem, receptance: np.ndarray):
        self.p = problem
        self.r = receptance
        self.k, self.e = problem.samples()
        self.shape = (problem.size + 1, problem.kbar.size)

    def _apply_r(self, n: np.ndarray) -> np.ndarray:
        return np.einsum("hij,hj->hi", self.r, n)

    def forces(self, x: np.ndarray):
        """Contact force samples, contact flags and the mesh-space drive ``N`` of ``U``."""
        u = synthesis(x, self.p.n_time)
        p = u - self.e
        h = p > 0.0
        f = np.where(h, self.k * p, 0.0)
        return f, h, analysis(self.p.kbar * u - f, self.p.size)

    def residual(self, x: np.ndarray):
        f, h, n = self.forces(x)
        g = x - self._apply_r(n)
        g[0] -= self.p.torque_deflection
        g[0] = g[0].real + 1j * x[0].imag  # U_0 is real: its imaginary part is a dummy
        # unknown with the equation Im U_0 = 0 (identity in the Jacobian)
        return g, h

    def _preconditioner(self, gain: np.ndarray) -> np.ndarray:
        eye = np.eye(gain.size)
        return np.linalg.inv(eye[None] - self.r * gain[None, None, :])

    def newton(self, x: np.ndarray, tol: float = NEWTON_TOL, max_iter: int = NEWTON_MAX_ITER):
        """Semi-smooth Newton-GMRES from ``x`` (harmonic, mesh) complex."""
        n_real = 2 * x.size
        shape = self.shape + (2,)

        def view(v):
            return np.ascontiguousarray(v, dtype=float).reshape(shape).view(complex)[..., 0]

        def flat(c):
            return np.ascontiguousarray(c).view(float).ravel()

        g, h = self.residual(x)
        norm = np.linalg.norm(g)
        gain_prev = None
        for it in range(max_iter + 1):
            scale = max(np.linalg.norm(x), 1e-30)
            if norm <= tol * scale:
                return x, True, it, norm / scale
            if it == max_iter:
                break
            gain = (self.p.kbar - self.k * h)  # (time, mesh): dN/du on the grid
            mean_gain = gain.mean(axis=0)
            if gain_prev is None or not np.allclose(mean_gain, gain_prev, rtol=1e-3, atol=0):
                pre = self._preconditioner(mean_gain)
                gain_prev = mean_gain

            def jv(v, gain=gain):
                c = view(v)
                dn = analysis(gain * synthesis(c, self.p.n_time), self.p.size)
                out = c - self._apply_r(dn)
                out[0] = out[0].real + 1j * c[0].imag
                return flat(out)

            def mv(v, pre=pre):
                c = view(v)
                out = np.einsum("hij,hj->hi", pre, c)
                out[0] = out[0].real + 1j * c[0].imag
                return flat(out)

            jac = LinearOperator((n_real, n_real), matvec=jv, dtype=float)
            prec = LinearOperator((n_real, n_real), matvec=mv, dtype=float)
            rtol = min(GMRES_RTOL, 0.1 * tol * scale / norm) if norm < 1e3 * tol * scale \
                else GMRES_RTOL
            dx, _ = gmres(jac, -flat(g), M=prec, rtol=max(rtol, 1e-13), restart=60,
                          maxiter=GMRES_MAX)
            dx = view(dx)
            step = 1.0
            while True:
                trial = x + step * dx
                g_t, h_t = self.residual(trial)
                norm_t = np.linalg.norm(g_t)
                if norm_t < (1 - 1e-4 * step) * norm or step < 1e-3:
                    break
                step *= 0.5
            stalled = norm_t >= norm
            x, g, h, norm = trial, g_t, h_t, norm_t
            if stalled:  # no descent along the Newton direction: give up (flagged)
                break
        return x, False, max_iter, norm / max(np.linalg.norm(x), 1e-30)

    def initial(self) -> np.ndarray:
        """The LTI superposition (constant ``kbar``, all meshes in contact) as a start."""
        x = np.zeros(self.shape, dtype=complex)
        x[0] = self.p.torque_deflection + self.r[0].real @ (self.p.kbar * self.p.mean_error)
        for n, amp in self.p.lines:
            x[n] += self.r[n] @ (self.p.kbar * amp)
        return x

    def solve(self, guess: np.ndarray | None = None, retry: bool = True) -> PeriodicState:
        """Newton from ``guess`` (else the superposition); if that fails and ``retry``, again
        from the superposition."""
        x0 = self.initial() if guess is None else guess
        x, ok, its, res = self.newton(x0)
        if not ok and guess is not None and retry:  # a continued start may sit elsewhere
            x, ok, more, res = self.newton(self.initial())
            its += more
        f, h, n = self.forces(x)
        return PeriodicState(x, analysis(f, self.p.size), n, f, 1.0 - h.mean(axis=0),
                             its, ok, float(res))
