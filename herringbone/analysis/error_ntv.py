"""``error_response(..., mesh_model="ntv")``: the error-induced periodic steady state with
tooth separation over the common period of the members' rotations.

Builds the :class:`~herringbone.analysis.error_periodic.PeriodicProblem` of a gear set (the
static load of the input torque, the errors, the stiffness harmonics of the load case),
solves it over a mesh-frequency sweep (each point continued from the previous one) and lays
the result out like the superposition models (:mod:`herringbone.results.error_response`):
force and sensor lines at the harmonics ``n / L`` of the period (the significant ones),
planet-load maxima from the solved time grid, ``contact_loss`` and ``separation_fraction``
from the solved contact state. Where the superposition start separates, or the harmonic balance
does not converge, the point is integrated in time to its periodic state (the harmonic balance
is restarted from there only where the integration is not periodic); ``method`` says which
solution is reported and ``periodicity`` what the integration reached
(:mod:`herringbone.analysis.error_time`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from threadpoolctl import threadpool_limits

from herringbone.analysis.error_periodic import (
    NEWTON_TOL,
    PeriodicProblem,
    PeriodicSolver,
    PeriodicState,
    analysis,
    check_size,
)
from herringbone.analysis.error_time import NewmarkSolver
from herringbone.results.error_response import ErrorResponseResult, error_response_dataset

LINE_FLOOR = 1e-6  # lines below this fraction of the largest dynamic line are not reported
MAX_OUTPUT_LINES = 1024  # the largest lines kept in the dataset (the solve keeps all)


def _member(source: str) -> str:
    return "ring" if source.startswith("ring") else (
        "planet" if source.startswith("planet") else "sun")


def periodic_problem(model, system, h, mu, kappa, torque: float,
                     harmonics: int) -> PeriodicProblem:
    """The problem of one gear set and load case; ``mu`` the exact mesh orders of the terms."""
    period = math.lcm(*[m.denominator for m in mu])
    teeth = {"sun": model.gear_set.sun.teeth, "planet": model.gear_set.planet.teeth,
             "ring": model.gear_set.ring.teeth}
    groups: dict[str, list[str]] = {}
    for source in h.source:
        groups.setdefault(_member(source), []).append(source)
    check_size(period, harmonics,
               {", ".join(sorted(set(s))): teeth[m] for m, s in groups.items()})
    lines: dict[int, np.ndarray] = {}
    for m, amp in zip(mu, h.amplitude, strict=True):
        n = int(m * period)
        lines[n] = lines.get(n, 0) + amp
    if 0 in lines:  # a term of order 0 cannot arise (orders are > 0); kept for safety
        raise ValueError("a turning error term of order zero")
    if max(lines) > harmonics * period:
        raise ValueError("a turning error term above the harmonic truncation")
    return PeriodicProblem(
        period=period, harmonics=int(harmonics), kbar=model.meshes.stiffness.copy(),
        stiffness=dict(kappa), mean_error=np.asarray(h.mean, dtype=float),
        lines=sorted(lines.items()), torque_deflection=torque * system.unit_deflection,
        compliance=system.compliance)


def solve_sweep(problem: PeriodicProblem, receptance, springs, f,
                progress: Callable[[int, int], None] | None = None):
    """Periodic states (one per mesh frequency) and the sensor harmonics (freq, n, 2)."""
    n = np.arange(1, problem.size + 1)
    states, sensors, guess, methods, periodicities = [], [], None, [], []
    note = getattr(progress, "note", None)  # the CLI's bar: a long integration's periods
    with threadpool_limits(limits=1, user_api="blas"):  # many small products: one thread
        for i, freq in enumerate(f):
            w = 2 * np.pi * freq * n / problem.period
            r, t = receptance.batch(w, springs)
            r = np.concatenate([problem.compliance[None].astype(complex), r])
            solver = PeriodicSolver(problem, r)
            start = solver.initial()
            opens = not solver.forces(start)[1].all()  # the superposition start separates
            timed = bool(methods) and methods[-1] == "time integration"
            if opens and (guess is None or timed or problem.n_time > LONG_PERIOD_SAMPLES):
                # Newton-GMRES from a separating superposition stalls (for many minutes on a
                # long period), and where it failed at the previous point it fails again:
                # integrate in time directly (from the previous point's periodic state)
                state = _unsolved(solver, start if guess is None else guess)
            else:  # a continued start that fails is retried from a superposition in contact
                state = solver.solve(guess, retry=not opens)
            state, how, periodicity = _fallback(problem, solver, state, receptance, freq,
                                                _period_note(note, i, len(f)))
            guess = state.deflection if state.converged else None
            states.append(state)
            methods.append(how)
            periodicities.append(periodicity)
            sensors.append(np.einsum("hrm,hm->hr", t, state.drive[1:]))
            if progress is not None:
                progress(i + 1, len(f))
            if note is not None:
                note(None)  # the point's integration is done
    return states, np.array(sensors), methods, np.array(periodicities)


#: Time samples of a common period beyond which a separating start goes straight to time
#: integration (and is not refined by harmonic balance afterwards).
LONG_PERIOD_SAMPLES = 16_384


def _unsolved(solver: PeriodicSolver, x: np.ndarray) -> PeriodicState:
    """The state of ``x`` as an unconverged harmonic-balance result (a start to integrate)."""
    f, h, n = solver.forces(x)
    return PeriodicState(x, analysis(f, solver.p.size), n, f, 1.0 - h.mean(axis=0),
                         0, False, math.nan)


def _period_note(note, i: int, n: int):
    """``period(periods, bound)`` for the time integration of point ``i``, writing through
    ``note(text)`` (None without one)."""
    if note is None:
        return None

    def period(periods: int, bound: float) -> None:
        shown = f"{bound:.0e}" if math.isfinite(bound) else "-"
        note(f"point {i + 1}/{n} integrating: period {periods}, periodicity {shown}")

    return period


def _fallback(problem, solver, state, receptance, freq, note=None):
    """Where the harmonic balance did not converge: time integration to the periodic state
    (:mod:`herringbone.analysis.error_time`) from it; where that is not periodic to its
    tolerance, harmonic balance again from the integrated state. A periodic integration is
    kept: it resolves the contact kinks on its fine step, which the harmonic balance truncates
    at ``H`` mesh harmonics. ``note(periods, bound)`` follows the integration period by
    period. Returns the state, its method and the measured periodicity (NaN where no time
    integration ran)."""
    if state.converged:
        return state, "harmonic balance", math.nan
    integrator = NewmarkSolver(problem, receptance, freq)
    if not integrator.feasible:  # the period is too long to integrate three times
        if state.iterations == 0 and problem.n_time <= LONG_PERIOD_SAMPLES:  # a start only:
            state = solver.solve(state.deflection)  # the harmonic balance is all there is
        return state, "harmonic balance", math.nan
    timed = integrator.integrate(state.drive, progress=note)
    if timed.converged or problem.n_time > LONG_PERIOD_SAMPLES:  # (Newton stalls at that size)
        return timed.state, "time integration", timed.periodicity
    refined = solver.solve(timed.state.deflection, retry=False)  # the superposition failed
    if refined.converged:
        return refined, "harmonic balance from time integration", timed.periodicity
    return timed.state, "time integration", timed.periodicity


def ntv_result(f, states, sensors, problem: PeriodicProblem, static, planet_rows, labels,
               attrs: dict, methods=None, periodicity=None) -> ErrorResponseResult:
    """The dataset of a solved sweep (the significant lines of the period)."""
    force = np.array([s.force[1:] for s in states])  # (freq, n, mesh)
    amp = np.abs(force).max(axis=(0, 2))
    keep = np.flatnonzero(amp >= LINE_FLOOR * max(amp.max(), 1e-300))
    if keep.size > MAX_OUTPUT_LINES:
        keep = np.sort(keep[np.argsort(amp[keep])[::-1][:MAX_OUTPUT_LINES]])
    orders = (keep + 1) / problem.period
    planet_time = np.array([s.force_samples @ planet_rows.T for s in states])
    separation = np.array([s.separation for s in states])
    solved = {
        "planet_load_max": planet_time.max(axis=1),
        "contact_loss": (separation > 0).any(axis=1),
        "separation_fraction": (("mesh_frequency", "mesh"), separation),
        "mean_mesh_force": (("mesh_frequency", "mesh"),
                            np.array([s.force[0].real for s in states])),
        "newton_iterations": (("mesh_frequency",), np.array([s.iterations for s in states])),
        "converged": (("mesh_frequency",), np.array([s.converged for s in states])),
        "residual": (("mesh_frequency",), np.array([s.residual for s in states])),
        "method": (("mesh_frequency",), np.array(methods or ["harmonic balance"] * len(f))),
        "periodicity": (("mesh_frequency",), np.full(len(f), np.nan) if periodicity is None
                        else np.asarray(periodicity, dtype=float)),
    }
    return ErrorResponseResult(error_response_dataset(
        f, orders, force[:, keep], sensors[:, keep], static, planet_rows, labels,
        window=problem.period, samples_per_cycle=0, solved=solved,
        attrs={**attrs, "harmonics": problem.harmonics, "time_samples": problem.n_time,
               "newton_tol": NEWTON_TOL, "line_floor": LINE_FLOOR}))
