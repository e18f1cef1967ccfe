"""Time integration to the error-induced periodic steady state (the separated case of
``error-response --mesh-model ntv``): the independent check of, and fallback for, the
harmonic balance of :mod:`herringbone.analysis.error_periodic`.

Same problem, same structure, same damping: the LTI structure with the mean mesh springs
``kbar`` in its elastic modal basis (the basis of :class:`MeshReceptance`: the rigid rotation
left out, modal damping matrix ``c`` of the LTI model), driven in mesh space by
``n(t) = kbar u - k(t) max(u - e(t), 0)``:

    ``eta'' + c eta' + Omega^2 eta = Phi_V^T n``,   ``u = u_s + Phi_V eta``

``Phi_V = V phi`` (mesh, mode): all elastic modes (the full-DOF model less its rigid rotation,
which no mesh force excites). The damping is the modal ``c`` of the harmonic balance (not the
time-varying Rayleigh damping of the ``ntv`` BDF solver, :mod:`herringbone.analysis.ntv.bdf`).

Implicit Newmark, average acceleration (trapezoidal, energy conserving, second order), with
``S = Omega^2 + (2/dt) c + (4/dt^2) I``. Per step the modal update is
``eta = eta_pred + S^-1 Phi^T n``, so the mesh deflection obeys the small mesh-space system

    ``u = a + G n(u)``,   ``G = Phi_V S^-1 Phi_V^T``,  ``a = u_s + Phi_V eta_pred``

solved exactly by an active-set iteration: for the contact flags ``h`` of the guess,
``(I - G diag(kbar - k h)) u = a + G (k h e)``; the flags are recomputed from ``u`` until they
repeat (a 16 x 16 solve per try). With modal damping the steps run in blocks
(:mod:`herringbone.analysis.error_blocks`: the same steps, the all-in-contact solves from
inverses computed for many steps at once); the stepwise loop is kept as the reference
(``integrate(..., stepwise=True)``) and for a non-modal damping matrix.

The step is the harmonic balance's time grid refined an integer number of times (the grid
points coincide, so the two solutions compare sample by sample), at least ``REFINE`` and so
that the stiffest mode has ``omega dt <= OMEGA_DT``: the trapezoidal rule is only neutrally
stable for unresolved stiff modes, and the contact switching pumps them (holding the stiff
modes quasi-static would allow longer steps; it is not done: care is needed where a mesh opens,
since a mode held up by the mesh springs then floats). Started from a harmonic-balance state
(converged or not: it is close) mapped to the modal state at ``t = 0``, it integrates whole
periods until the measured periodicity is reached, as in :mod:`ntv.bdf`: after each period the
largest change of ``u`` from the previous period ``d_n`` and its contraction ``rho = d_n /
d_(n-1)`` bound the remaining transient by ``d_n / (1 - rho)``; it must be below
``PERIODIC_TOL`` times the dynamic deflection amplitude. ``MAX_PERIODS`` (and ``MAX_STEPS``)
cap it; the state is then flagged not converged, as it is where a step's active set still
changed at its last try (``MAX_ACTIVE_SET``) in the final period. ``feasible`` is False
where three periods exceed ``MAX_STEPS`` (the caller then keeps the flagged harmonic balance).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from herringbone.analysis.error_periodic import PeriodicProblem, PeriodicState, analysis
from herringbone.limits import check_memory

REFINE = 2  # at least this many time steps per harmonic-balance sample
OMEGA_DT = 4.0  # largest omega dt (the stiffest elastic mode)
PERIODIC_TOL = 1e-6  # remaining transient / dynamic deflection amplitude
MIN_PERIODS = 2
MAX_PERIODS = 60
MAX_STEPS = 3_000_000  # steps over all periods of one point (~10-25 us each)
MAX_ACTIVE_SET = 30  # active-set tries per step
INVERSE_BYTES = 256 * 2**20  # all-in-contact step inverses kept for a whole period up to this


def _modal(c: np.ndarray) -> bool:
    """Whether the modal damping matrix is diagonal (to round-off)."""
    off = c - np.diag(np.diag(c))
    return bool(np.abs(off).max(initial=0.0) <= 1e-12 * np.abs(c).max(initial=1e-300))


@dataclass
class TimeState:
    """The periodic state found by time integration, with its measured periodicity."""

    state: PeriodicState
    periodicity: float  # bound on the remaining transient / dynamic amplitude
    periods: int
    converged: bool


class NewmarkSolver:
    """Newmark (average acceleration) with an exact active-set contact solve per step.

    Parameters
    ----------
    problem : PeriodicProblem
    receptance : MeshReceptance
        The modal basis (``phi``, ``omega2``, ``c``, ``vphi``) of the harmonic balance.
    mesh_frequency : float
        Hz.
    """

    def __init__(self, problem: PeriodicProblem, receptance, mesh_frequency: float):
        self.p = problem
        self.k = self.e = None  # the samples on the integration's grid (where feasible)
        period_s = problem.period / mesh_frequency
        # steps per period: a multiple of the harmonic-balance grid, fine enough that the
        # stiffest mode is resolved to OMEGA_DT (the trapezoidal rule is only neutrally stable
        # for the stiff modes, and the contact switching pumps them if they are not resolved)
        w_max = float(np.sqrt(receptance.omega2.max()))
        # a period too long to integrate three times (a low mesh frequency: inf at ~0 Hz) is
        # refused before anything is allocated (the caller keeps the harmonic balance)
        self.feasible = 3 * max(REFINE * problem.n_time, w_max * period_s / OMEGA_DT) \
            <= MAX_STEPS
        if not self.feasible:
            return
        refine = max(REFINE, math.ceil(w_max * period_s / OMEGA_DT / problem.n_time))
        self.n_time = problem.n_time * refine
        self.refine = refine
        self.dt = period_s / self.n_time
        self.feasible = 3 * self.n_time <= MAX_STEPS
        self.w_period = 2 * np.pi / period_s
        self.vl = receptance.vphi  # (mesh, mode)
        self.om2 = receptance.omega2
        self.c = receptance.c
        if not self.feasible:  # (the exact count, refined by an integer): sample nothing
            return
        self._check_memory(problem, mesh_frequency)
        dt = self.dt
        s = np.diag(self.om2 + 4 / dt**2) + (2 / dt) * self.c
        self.s_inv = np.linalg.inv(s)
        self.s_inv_b = self.s_inv @ self.vl.T  # (mode_l, mesh)
        self.g = self.vl @ self.s_inv_b  # (mesh, mesh)
        tau = 2 * np.pi * np.arange(self.n_time) / self.n_time
        self.k, self.e = problem.samples_at(tau)

    def memory_bytes(self) -> int:
        """Estimated peak bytes of :meth:`integrate`: eight (time, mesh) arrays (the samples
        ``k``, ``e``; ``u``, ``n``, the contact force and the previous period's ``u``; the
        temporaries of the sampling and of the spectra) and the all-in-contact step inverses
        (kept for the period, or a chunk of steps with its temporaries)."""
        n_mesh = self.p.kbar.size
        inverses = self.n_time * n_mesh**2 * 8
        if inverses > INVERSE_BYTES:
            from herringbone.analysis.error_blocks import CHUNK

            inverses = 3 * CHUNK * n_mesh**2 * 8
        return 8 * self.n_time * n_mesh * 8 + inverses

    def _check_memory(self, problem: PeriodicProblem, mesh_frequency: float) -> None:
        """Refuse, in one line, an integration that would not fit in memory."""
        check_memory(
            self.memory_bytes(), "mesh_frequency",
            f"the time integration of the separated point at {mesh_frequency:g} Hz "
            f"({self.n_time:,} steps over the common period of {problem.period} mesh cycles)",
            advice="raise the mesh frequency, keep fewer members with turning errors, or use "
                   "--mesh-model ltv (superposition)")

    def start(self, drive: np.ndarray):
        """Modal state ``(eta, eta')`` at ``t = 0`` of a periodic drive ``N_n`` (harmonic, mesh)."""
        b = drive @ self.vl  # (harmonic, mode_l): Phi^T N_n
        eta = b[0].real / self.om2
        vel = np.zeros_like(eta)
        w = self.w_period * np.arange(1, drive.shape[0])
        cd = np.diag(self.c)
        modal = _modal(self.c)
        for lo in range(0, w.size, 256):
            ww = w[lo:lo + 256]
            if modal:  # elementwise modal responses
                x = b[1 + lo:1 + lo + 256] / (self.om2 - ww[:, None] ** 2 + 1j * ww[:, None] * cd)
            else:
                a = (np.diag(self.om2)[None] - (ww**2)[:, None, None] * np.eye(self.om2.size)
                     + 1j * ww[:, None, None] * self.c[None])
                x = np.linalg.solve(a, b[1 + lo:1 + lo + 256][..., None])[..., 0]
            eta += x.real.sum(axis=0)
            vel += (1j * ww[:, None] * x).real.sum(axis=0)
        return eta, vel

    def integrate(self, drive: np.ndarray,
                  progress: Callable[[int, float], None] | None = None,
                  stepwise: bool = False) -> TimeState:
        """Whole periods from the state of ``drive`` until periodic (or capped).

        ``stepwise``: the reference loop (one Python step at a time) instead of the block
        recursion of :mod:`herringbone.analysis.error_blocks` (the same steps)."""
        if not self.feasible:
            raise ValueError("the period is too long to integrate (feasible is False)")
        p = self.p
        eta, vel = self.start(drive)
        n_mesh = p.kbar.size
        u = p.torque_deflection + self.vl @ eta
        acc = -self.om2 * eta - self.c @ vel + self.vl.T @ self._n(u, 0)
        us = np.empty((self.n_time, n_mesh))
        ns = np.empty((self.n_time, n_mesh))
        fs = np.empty((self.n_time, n_mesh))
        prev, d_prev = None, None
        max_periods = min(MAX_PERIODS, max(MIN_PERIODS, MAX_STEPS // self.n_time))
        h = u - self.e[0] > 0
        if stepwise or not _modal(self.c):  # the reference loop (dense damping: its step matrices)
            one_period = self._stepwise(eta, vel, acc, h, us, ns, fs)
        else:
            one_period = self._blocks(eta, vel, h, us, ns, fs)
        bound, periods = np.inf, 0
        for periods in range(1, max_periods + 1):
            unsettled = one_period()  # steps whose contact set did not settle
            # us holds t = dt..T (index 0 is t = T = 0 of the next period)
            amp = max(float(np.ptp(us, axis=0).max()) / 2, 1e-300)
            if prev is not None:  # (in place: at a long period each array is ~100 MB)
                np.subtract(prev, us, out=prev)
                d = float(np.abs(prev, out=prev).max())
                if d_prev is not None and d_prev > 0:
                    rho = min(d / d_prev, 0.999)
                    bound = d / (1 - rho) / amp
                elif d == 0:
                    bound = 0.0
                d_prev = d
            if progress is not None:
                progress(periods, bound)
            if periods >= MIN_PERIODS and bound <= PERIODIC_TOL and not unsettled:
                break
            if prev is None:
                prev = us.copy()
            else:
                prev[...] = us
        state = PeriodicState(
            deflection=analysis(us, p.size), force=analysis(fs, p.size), drive=analysis(ns, p.size),
            force_samples=fs[::self.refine].copy(), separation=1.0 - (fs > 0).mean(axis=0),
            iterations=periods, converged=bool(bound <= PERIODIC_TOL and not unsettled),
            residual=float(bound))
        return TimeState(state, float(bound), periods, state.converged)

    def _blocks(self, eta, vel, h, us, ns, fs):
        """One period of the block recursion (:mod:`error_blocks`) per call."""
        from herringbone.analysis.error_blocks import (
            ModalBlocks,
            contact_inverses,
            integrate_period,
            period_inverses,
        )

        rec = ModalBlocks(self.vl, self.om2, np.diag(self.c), self.dt, self.n_time)
        g, kbar = rec.g, self.p.kbar
        if self.n_time * kbar.size**2 * 8 <= INVERSE_BYTES:  # once for all periods
            every = period_inverses(g, kbar, self.k, self.e)

            def chunk(idx):
                return self.k[idx], self.e[idx], tuple(x[idx] for x in every)
        else:  # again each period, a chunk at a time

            def chunk(idx):
                k, e = self.k[idx], self.e[idx]
                return k, e, contact_inverses(g, kbar, k, e)
        state = {"xi": rec.state(eta, vel, self.vl.T @ self._n(self.p.torque_deflection
                                                              + self.vl @ eta, 0)), "h": h}

        def one_period():
            state["xi"], state["h"], unsettled = integrate_period(
                rec, state["xi"], state["h"], self.n_time, chunk, kbar,
                self.p.torque_deflection, us, ns, fs, MAX_ACTIVE_SET)
            return unsettled
        return one_period

    def _stepwise(self, eta, vel, acc, h, us, ns, fs):
        """One period of the reference loop per call (one Python step at a time)."""
        from herringbone.analysis.error_blocks import active_set_step

        p = self.p
        n_mesh = p.kbar.size
        eye = np.eye(n_mesh)
        g, kbar = self.g, p.kbar
        diagonal = _modal(self.c)
        if diagonal:  # modal damping: the modal recursions are elementwise
            cd, a0, a1, b4 = np.diag(self.c), 4 / self.dt**2, 2 / self.dt, 4 / self.dt
            sd = 1.0 / (self.om2 + a0 + a1 * cd)
            coef_e, coef_v, sb, vl = sd * (a0 + a1 * cd), sd * (b4 + cd), self.s_inv_b, self.vl
        else:
            step, drive_z, predict = self._step_matrices()
        st = {"eta": eta, "vel": vel, "acc": acc, "h": h,
              "z": None if diagonal else np.concatenate([eta, vel, acc])}

        def one_period():
            eta, vel, acc, h, z = st["eta"], st["vel"], st["acc"], st["h"], st["z"]
            unsettled = 0
            for j in range(self.n_time):
                jj = (j + 1) % self.n_time
                kt, et = self.k[jj], self.e[jj]
                if diagonal:
                    eta_pred = coef_e * eta + coef_v * vel + sd * acc
                    a = p.torque_deflection + vl @ eta_pred
                else:
                    a = p.torque_deflection + predict @ z  # u of the Newmark history alone
                u, h, settled = active_set_step(g, kbar, a, kt, et, h, MAX_ACTIVE_SET, eye)
                unsettled += not settled
                f = np.where(h, kt * (u - et), 0.0)
                n = kbar * u - f
                if diagonal:
                    eta_new = eta_pred + sb @ n
                    d_eta = eta_new - eta
                    acc = a0 * d_eta - b4 * vel - acc
                    vel = a1 * d_eta - vel
                    eta = eta_new
                else:
                    z = step @ z + drive_z @ n
                us[jj], ns[jj], fs[jj] = u, n, f
            st.update(eta=eta, vel=vel, acc=acc, h=h, z=z)
            return unsettled
        return one_period

    def _step_matrices(self):
        """One Newmark step as ``z' = A z + B n`` on ``z = [eta, eta', eta'']`` and the
        predicted mesh deflection ``Phi eta_pred = P z`` (without the step's contact drive)."""
        m, dt = self.om2.size, self.dt
        eye, zero = np.eye(m), np.zeros((m, m))
        a0, a1 = 4 / dt**2, 2 / dt
        pqr = self.s_inv @ np.hstack([a0 * eye + a1 * self.c, (4 / dt) * eye + self.c, eye])
        shift = np.hstack([eye, zero, zero])
        step = np.vstack([pqr, a1 * (pqr - shift) - np.hstack([zero, eye, zero]),
                          a0 * (pqr - shift) - np.hstack([zero, (4 / dt) * eye, eye])])
        drive = np.vstack([self.s_inv_b, a1 * self.s_inv_b, a0 * self.s_inv_b])
        return step, drive, self.vl @ pqr

    def _n(self, u, j):
        f = np.where(u > self.e[j], self.k[j] * (u - self.e[j]), 0.0)
        return self.p.kbar * u - f
