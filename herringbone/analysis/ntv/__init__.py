"""Nonlinear time-varying (NTV) model of Sondkar (2012) Chapter 4 (docs/model.md section 9).

Time-varying mesh stiffness ``k_j(t)`` phased like the transmission error, tooth separation
(no back-side contact), static torque, damping ``C(t) = a K(t) + b M`` and gyroscopic terms;
mesh models I-IV (:mod:`~herringbone.analysis.ntv.mesh_models`).

Two solvers of the periodic steady state over a mesh-frequency sweep:

* ``method="hb"`` (default, fast): harmonic balance condensed to the mesh coordinates
  (:mod:`~herringbone.analysis.ntv.harmonic_balance`); exact for the linear time-varying
  case, AFT with Newton where teeth separate, BDF fallback flagged in ``fallback``;
* ``method="bdf"`` (reference, as published): BDF time integration, each point from the
  previous steady state, stopping on a periodicity criterion
  (:mod:`~herringbone.analysis.ntv.bdf`).

Both report the planet-bearing and support dynamic forces ``<element>_force_max`` as the LTI
response does: BDF samples ``diag(k) B q(t)`` from the full state, harmonic balance recovers
``q_l = H(l w) V^T N_l`` from the mesh-space force harmonics.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import xarray as xr
from threadpoolctl import threadpool_limits

from herringbone.analysis.ntv.mesh_models import DESCRIPTIONS, MESH_MODELS
from herringbone.analysis.ntv.operator import NtvSystem, ntv_system
from herringbone.analysis.ntv.periodic import N_HISTORY, PeriodicState, summaries
from herringbone.errors import ConfigError
from herringbone.geometry import mesh_helix_angle, sun_ring_phase
from herringbone.model.assembly import Model
from herringbone.model.element_layout import element_rows
from herringbone.results.metadata import damping_text, run_metadata
from herringbone.results.ntv import NtvResult, ntv_dataset
from herringbone.results.peaks import set_peaks

METHODS = ("hb", "bdf")
OUTPUT_HARMONICS = 12  # mesh orders kept in mesh_force / spectrum
PEAK_PROMINENCE = 0.02
# Periods a BDF fallback may take (Sondkar's fixed count); beyond it the point is flagged
# unconverged (no periodic steady state was found, e.g. quasi-periodic or chaotic motion).
FALLBACK_PERIODS = 500

__all__ = ["MESH_MODELS", "METHODS", "NtvResult", "NtvSystem", "ntv_response", "ntv_system"]


def _frequencies(mesh_frequency_hz) -> np.ndarray:
    f = np.atleast_1d(np.asarray(mesh_frequency_hz, dtype=float))
    if f.ndim != 1 or f.size == 0 or not np.isfinite(f).all() or (f <= 0).any():
        raise ConfigError("mesh_frequency", "need a 1-D array of finite frequencies > 0 Hz")
    from herringbone.limits import MAX_MESH_FREQUENCY_HZ, MAX_NTV_POINTS, check_count

    check_count(f.size, MAX_NTV_POINTS, "mesh_frequency", "mesh frequencies")
    if f.max() > MAX_MESH_FREQUENCY_HZ:
        raise ConfigError(
            "mesh_frequency", f"{f.max():g} Hz is above the limit {MAX_MESH_FREQUENCY_HZ:g} Hz"
        )
    return f


def ntv_response(
    model: Model,
    mesh_frequency_hz,
    *,
    mesh_model: str = "II",
    torque: float | None = None,
    method: str = "hb",
    stagger: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    gyroscopic: bool = True,
    checks: str = "separated",
    regime_check: bool = False,
    regime_periods: int | None = None,
    fast: bool = True,
) -> NtvResult:
    """Periodic steady-state NTV response over a mesh-frequency sweep.

    Parameters
    ----------
    model : Model
    mesh_frequency_hz : array_like, shape (mesh_frequency,)
        Mesh frequencies, Hz (> 0). Swept in the given order (BDF continues from the
        previous point, as published).
    mesh_model : {"I", "II", "III", "IV"}
        Sondkar Sec. 4.4 (see :mod:`~herringbone.analysis.ntv.mesh_models`).
    torque : float, str or pint.Quantity, optional
        Input torque (plain numbers N m, or ``"2 kN*m"``); selects the load case of
        Table 4.1. Default: operating torque.
    method : {"hb", "bdf"}
    stagger : float, str or pint.Quantity, optional
        Left-right stagger (plain numbers rad, or ``"90 deg"``).
    progress : callable, optional
        ``progress(done, total)`` after each point.
    gyroscopic : bool
        Include the gyroscopic terms (default, as in the dissertation).
    checks : {"separated", "all", "none"}
        Harmonic balance only: which points get the harmonic-count and Floquet stability
        checks (:mod:`~herringbone.analysis.ntv.checks`); "separated": where a mesh loses
        contact.
    regime_check : bool
        At every point left "unresolved" by the checks (unstable or under-resolved), integrate
        in time and classify the motion by its Poincare section and spectrum
        (:mod:`~herringbone.analysis.ntv.regime`): ``regime`` periodic / subharmonic /
        non-periodic and the force over the whole record replace the HB values
        (``hb_force_max`` keeps them). Costly: ``regime_periods`` BDF periods per point.
    regime_periods : int, optional
        Mesh periods of each regime check (default ``REGIME_PERIODS``).
    fast : bool
        Harmonic balance only: the fast sweep (reused Newton matrices, pole-residue
        receptances; :mod:`~herringbone.analysis.ntv.chord`), default; False runs the
        reference linear algebra (the same solutions to the Newton tolerance, slower).

    Returns
    -------
    NtvResult
        The response dataset layout plus ``separation``, ``spectrum``, ``mesh_force_time``,
        ``fallback`` (see :mod:`herringbone.results.ntv`).

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> from herringbone.model.assembly import build_model
    >>> model = build_model(load_gear_set("example:sondkar2012"))
    >>> result = ntv_response(model, [2000.0, 4000.0], mesh_model="II")
    >>> result.dataset["separation"].shape
    (2, 16)
    """
    if method not in METHODS:
        raise ConfigError("method", f"unknown method {method!r}; choose hb or bdf")
    from herringbone.analysis.ntv.checks import CHECKS

    if checks not in CHECKS:
        raise ConfigError("checks", f"unknown {checks!r}; choose one of {', '.join(CHECKS)}")
    from herringbone.units import optional_si

    f = _frequencies(mesh_frequency_hz)
    torque = optional_si(torque, "torque", "torque")
    stagger = optional_si(stagger, "angle", "stagger")
    # Thousands of 16-1000-sized dense solves: a threaded BLAS spends its time synchronising
    # (4-5x slower on a busy 2-core machine), so one thread inside, the caller's restored.
    with threadpool_limits(limits=1, user_api="blas"):
        result = _solve(model, f, mesh_model, torque, method, stagger, progress, gyroscopic,
                        checks, fast)
        if regime_check:
            result = _regimes(model, result, mesh_model, torque, stagger, gyroscopic,
                              regime_periods)
        return result


def _regimes(model, result, mesh_model, torque, stagger, gyroscopic, periods) -> NtvResult:
    """Time-integration regime checks at the unresolved points of ``result``."""
    from herringbone.analysis.ntv.regime import REGIME_PERIODS, apply_regimes
    from herringbone.analysis.ntv.regime import regime_check as check

    n = REGIME_PERIODS if periods is None else int(periods)
    if n < 4:
        raise ConfigError("regime_periods", f"need at least 4 periods, got {n}")
    ds = result.dataset
    todo = np.flatnonzero(ds["regime"].values.astype(str) == "unresolved")
    if todo.size == 0:
        return result
    system = ntv_system(model, mesh_model, torque=torque, stagger=stagger,
                        gyroscopic=gyroscopic)
    f = ds["mesh_frequency"].values
    checked = {int(i): check(system, float(f[i]), periods=n) for i in todo}
    return NtvResult(apply_regimes(ds, checked, float(np.mean(system.static_load))))


def _solve(model, f, mesh_model, torque, method, stagger, progress, gyroscopic,
           checks="separated", fast=True) -> NtvResult:
    from herringbone.analysis.ntv.checks import PointChecks, check_sweep, check_variables

    system = ntv_system(model, mesh_model, torque=torque, stagger=stagger,
                        gyroscopic=gyroscopic)
    # Planet-bearing and support springs, as in the LTI response (``element_force``).
    springs = model.element_springs()
    rows = element_rows(model, springs)[1] if springs else None  # summed per slot
    fallback = np.zeros(f.size, dtype=bool)
    if method == "hb":
        from herringbone.analysis.ntv.chord import fast_sweep
        from herringbone.analysis.ntv.harmonic_balance import Receptance, hb_sweep

        sweep = (fast_sweep if fast else hb_sweep)(system, f, progress=progress, rows=rows)
        states, converged = list(sweep.states), sweep.converged.copy()
        # The checks' block receptances (a second modal solve): only when they run.
        receptance = None if checks == "none" else Receptance(system, rows=rows)
        point_checks = check_sweep(system, receptance, f, states, sweep.coefficients, checks,
                                   fast=fast)
        periods, periodic = np.zeros(f.size, dtype=int), np.zeros(f.size, dtype=bool)
        failed = [i for i, s in enumerate(states) if s is None]
        if failed:
            from herringbone.analysis.ntv.bdf import bdf_sweep

            for i in failed:
                point = bdf_sweep(system, f[i : i + 1], max_periods=FALLBACK_PERIODS,
                                  rows=rows)[0]
                states[i], converged[i], fallback[i] = point.state, point.converged, True
                periods[i], periodic[i] = point.periods, point.converged
                point_checks.regime[i] = "periodic" if point.converged else "unresolved"
        iterations = sweep.iterations
    else:
        from herringbone.analysis.ntv.bdf import bdf_sweep

        points = bdf_sweep(system, f, progress=progress, rows=rows)
        states = [p.state for p in points]
        converged = np.array([p.converged for p in points])
        iterations = np.array([p.periods for p in points])
        periods, periodic = iterations.copy(), converged.copy()
        point_checks = PointChecks.empty(f.size)
        point_checks.regime[:] = np.where(converged, "periodic", "unresolved")
    ds = _dataset(system, f, states, method, fallback, converged, iterations, springs)
    ds = ds.assign(check_variables(point_checks, periods, periodic))
    ds.attrs["checks"] = checks if method == "hb" else "none"
    set_peaks(ds, find_peaks(ds))
    return NtvResult(ds)


def find_peaks(ds: xr.Dataset) -> list[dict]:
    """Resonance peaks of ``force_max`` on the planet-1 meshes, with the dominant mesh order.

    A peak needs a prominence of ``PEAK_PROMINENCE`` of the curve's maximum
    (:func:`herringbone.results.peaks.find_peaks`). Modal attribution as in the LTI response
    is not attempted: with ``k(t)`` the harmonics mix.
    """
    from herringbone.results.peaks import find_peaks as peak_indices

    f = ds["mesh_frequency"].values
    out = []
    for i, j in sorted(peak_indices(ds, PEAK_PROMINENCE), key=lambda ij: (ij[1], ij[0])):
        spec = ds["spectrum"].values[i, 1:, j]
        out.append({
            "mesh": str(ds["mesh"].values[j]),
            "mesh_frequency_hz": float(f[i]),
            "force_max_n": float(ds["force_max"].values[i, j]),
            "dominant_order": int(np.argmax(spec) + 1),
            "separation": bool(ds["separation"].values[i, j]),
        })
    return out

def _dataset(system: NtvSystem, f, states: list[PeriodicState], method, fallback, converged,
             iterations, springs=()) -> xr.Dataset:
    """The per-point states as arrays, laid out by :func:`herringbone.results.ntv.ntv_dataset`."""
    model = system.model
    n = OUTPUT_HARMONICS
    stack = np.stack
    given = system.extras.get("stagger")
    used_stagger = model.gear_set.excitation.stagger if given is None else float(given)
    attrs = {
        "analysis": "nonlinear time-varying",
        "method": method,
        "mesh_model": system.excitation.mesh_model,
        "mesh_model_description": DESCRIPTIONS[system.excitation.mesh_model],
        "torque_nm": float(system.excitation.torque),
        "gyroscopic": int(system.gyroscopic),
        "stagger_rad": float(used_stagger),
        "dynamic_factor_load": model.gear_set.conventions.dynamic_factor_load,
        "mesh_helix_angle": model.gear_set.conventions.mesh_helix_angle,
        "sun_ring_phase_rad": sun_ring_phase(model.gear_set, model.geometry),
        "sun_ring_phase_source": (
            "given" if model.gear_set.excitation.sun_ring_phase is not None else "derived"
        ),
        **run_metadata(
            model, analysis="nonlinear time-varying", method=method, stagger=used_stagger,
            torque=float(system.excitation.torque),
            speed=("the input speed follows each mesh frequency (gyroscopic terms)"
                   if system.gyroscopic else
                   "no gyroscopic terms: speed enters through the mesh frequency only"),
            damping=damping_text(model.gear_set.damping).replace("a K +", "a K(t) +"),
        ),
        "force_convention": "spring force k(t) h(p) p; max and RMS of f - mean f over a "
                            "period from time samples (all orders)",
    }
    arrays = {
        **summaries(states, n),
        "element_max": stack([s.element_max for s in states]) if springs else None,
        # The static element loads of the NTV's own static solution (mean stiffness).
        "element_static": (element_rows(model, springs)[1] @ system.static_q
                           if springs else None),
    }
    load = float(np.mean(system.static_load))
    # K_D divides by the normal load or, by `conventions`, the transverse one (Eq. 2.31).
    if model.gear_set.conventions.dynamic_factor_load == "transverse":
        load *= math.cos(mesh_helix_angle(model.gear_set, model.geometry))
    return ntv_dataset(model, f, arrays, load, springs,
                       fallback=fallback, converged=converged, iterations=iterations,
                       n_history=N_HISTORY, attrs=attrs)
