"""Per-point checks of harmonic-balance solutions: harmonic count, Floquet stability, regime.

A harmonic-balance point is only an answer when (a) its harmonic count is adequate and
(b) it is stable; otherwise a time integration started near it goes elsewhere (another
periodic branch, a subharmonic, quasi-periodic or chaotic motion). Each checked point gets

* **harmonic adequacy**: the solution is recomputed with twice the harmonics and twice the
  AFT time samples, from the previous one, until the mesh forces ``max_t |f - mean f|``
  change by less than ``HARMONIC_TOL`` of their largest value (up to ``MAX_HARMONICS``);
  the finest solution is reported, ``harmonics_adequate`` False if the tolerance was not met;
* **stability**: Floquet multipliers (:func:`~herringbone.analysis.ntv.stability.
  periodic_stability`): ``stable``, ``max_multiplier``, ``bifurcation``;
* **regime**: "periodic" (stable and adequate), else "unresolved" -- the point is flagged,
  and :mod:`~herringbone.analysis.ntv.regime` can say what the motion does instead.

``checks="separated"`` (default) checks the points where a mesh loses contact, the
nonlinear ones; "all" also the linear time-varying points (parametric instability; costs a
monodromy per point); "none" skips the checks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from herringbone.analysis.ntv.harmonic_balance import EPS_FINAL, HarmonicBalance
from herringbone.analysis.ntv.stability import ModalStructure, periodic_stability

CHECKS = ("separated", "all", "none")
HARMONIC_TOL = 0.01
MAX_HARMONICS = 64


@dataclass
class PointChecks:
    """Per-point check results over a sweep (arrays shaped (mesh_frequency,))."""

    checked: np.ndarray
    harmonics: np.ndarray
    harmonic_change: np.ndarray
    harmonics_adequate: np.ndarray
    stable: np.ndarray
    max_multiplier: np.ndarray
    bifurcation: np.ndarray
    regime: np.ndarray

    @classmethod
    def empty(cls, n: int) -> PointChecks:
        return cls(np.zeros(n, bool), np.zeros(n, int), np.full(n, np.nan), np.ones(n, bool),
                   np.ones(n, bool), np.full(n, np.nan), np.full(n, "unknown", dtype=object),
                   np.full(n, "unchecked", dtype=object))


def refine_harmonics(system, receptance, mesh_frequency_hz: float, coefficients: np.ndarray,
                     tol: float = HARMONIC_TOL, max_harmonics: int = MAX_HARMONICS,
                     fast: bool = True):
    """Double the harmonic count until the mesh forces settle.

    Parameters
    ----------
    system : NtvSystem
    receptance : Receptance
    mesh_frequency_hz : float
    coefficients : ndarray of complex, shape (order, mesh)
        The solution to check.
    fast : bool
        Newton matrices reused (:class:`~herringbone.analysis.ntv.chord.Chord`); False:
        a fresh one every step (the reference).

    Returns
    -------
    point : HbPoint
        The finest solution computed (with its mesh-space forces).
    transfer : ndarray or None
        Output transfer of ``receptance.evaluate`` for that point's harmonic count.
    change : float
        Relative change of the mesh forces at the last doubling.
    adequate : bool
    """
    w = 2 * np.pi * mesh_frequency_hz
    scale = float(np.mean(system.static_deflection))
    coarse = _force_max(system, coefficients)
    h = coefficients.shape[0] - 1
    point, transfer, change = None, None, np.inf
    while 2 * h <= max_harmonics:
        h *= 2
        hb = HarmonicBalance(system, h, n_time=8 * h)
        if fast:  # the same solutions to the Newton tolerance, fewer factorisations
            from herringbone.analysis.ntv.chord import Chord

            hb.chord = Chord(hb)
        r, transfer = receptance.evaluate(mesh_frequency_hz, h)
        x0 = hb.basis.from_complex(coefficients)
        if (hb._e @ x0 - hb._te > 0).all():  # no separation near: the exact linear solve
            candidate = hb.solve_linear(r, w)
            separated = (hb._e @ hb.basis.from_complex(candidate.coefficients) - hb._te
                         <= 0).any()
        else:
            separated = True
        if separated:
            x, ok, its = hb.newton(x0, r, w, EPS_FINAL * scale)
            candidate = (hb._point(x, w, EPS_FINAL * scale, True, its) if ok
                         else hb.solve_nonlinear(r, w, coefficients))
        if not candidate.converged:
            break
        point, coefficients = candidate, candidate.coefficients
        fine = _force_max(system, coefficients)
        change = float(np.abs(fine - coarse).max() / max(np.abs(fine).max(), 1e-30))
        coarse = fine
        if change < tol:
            return point, transfer, change, True
    return point, transfer, change, False


def _force_max(system, coefficients: np.ndarray) -> np.ndarray:
    from herringbone.analysis.ntv.periodic import N_FINE, PeriodicState, fine_phase

    rot = np.exp(1j * np.outer(fine_phase(N_FINE), np.arange(coefficients.shape[0])))
    return PeriodicState.from_motion(system, (rot @ coefficients).real).force_max


def check_sweep(system, receptance, freqs: np.ndarray, states: list, coefficients: list,
                checks: str = "separated", progress=None, fast: bool = True):
    """Run the checks on an HB sweep; replaces refined points in ``states`` in place.

    ``coefficients`` (per point ``U_l`` or None where HB failed). Returns
    :class:`PointChecks`.
    """
    out = PointChecks.empty(freqs.size)
    if checks == "none":
        return out
    structure = None
    todo = [i for i, (s, c) in enumerate(zip(states, coefficients, strict=True))
            if c is not None and s is not None and (checks == "all" or s.separated.any())]
    for n, i in enumerate(todo):
        f = float(freqs[i])
        point, transfer, change, adequate = refine_harmonics(system, receptance, f,
                                                             coefficients[i], fast=fast)
        coeffs = coefficients[i]
        if point is not None:
            coeffs = point.coefficients
            states[i] = point.state(system, f, transfer)
            out.harmonics[i] = coeffs.shape[0] - 1
        if structure is None:
            structure = ModalStructure.of(system)
        res = periodic_stability(system, coeffs, f, structure)
        out.checked[i] = True
        out.harmonic_change[i], out.harmonics_adequate[i] = change, adequate
        out.stable[i], out.max_multiplier[i] = res.stable, res.max_multiplier
        out.bifurcation[i] = res.bifurcation
        out.regime[i] = "periodic" if res.stable and adequate else "unresolved"
        if progress is not None:
            progress(n + 1, len(todo))
    return out


def check_variables(pc: PointChecks, periods: np.ndarray, periodic: np.ndarray) -> dict:
    """Dataset variables (dims ``mesh_frequency``) of the checks and the BDF periodicity.

    ``periods`` (int): mesh periods a BDF run integrated at the point (0: none ran);
    ``periodic`` (bool): that run met its periodicity criterion.
    """
    dim = "mesh_frequency"
    return {
        "checked": (dim, pc.checked),
        "harmonics": (dim, pc.harmonics, {"long_name": "harmonics of the checked solution"}),
        "harmonic_change": (dim, pc.harmonic_change,
                            {"long_name": "relative force change at the last doubling"}),
        "harmonics_adequate": (dim, pc.harmonics_adequate),
        "stable": (dim, pc.stable),
        "max_multiplier": (dim, pc.max_multiplier,
                           {"long_name": "largest Floquet multiplier modulus"}),
        "bifurcation": (dim, np.asarray(pc.bifurcation, dtype=str)),
        "regime": (dim, np.asarray(pc.regime, dtype=str)),
        "bdf_periods": (dim, np.asarray(periods, dtype=int),
                        {"long_name": "mesh periods integrated by BDF (0: no BDF run)"}),
        "bdf_periodic": (dim, np.asarray(periodic, dtype=bool),
                         {"long_name": "BDF reached a periodic state"}),
    }
