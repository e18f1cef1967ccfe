"""One periodic steady state sampled over a mesh period, and what is reported from it.

Both solvers end in the same place: the mesh displacement ``u = V q`` at ``N_FINE`` equally
spaced mesh phases. From these the reported mesh force, the spring force
``F_j = k_j(t) h(p_j) p_j`` (as in the LTI model, ``F = k p``; the mesh damping force
``a k h u'`` acts in the dynamics but is not part of the reported force, as in Sondkar's
Fig. 4.1 comparison), is formed pointwise (exact at the samples even with separation, where
``F`` has kinks) and reduced to the reported quantities. Element (planet-bearing, support)
forces ``diag(k) B q`` are reduced the same way, to their maximum about the period mean.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

N_FINE = 1024  # samples per mesh period for extremes, RMS and spectra
N_HISTORY = 128  # samples per mesh period kept as the time history


def fine_phase(n: int = N_FINE) -> np.ndarray:
    """Mesh phases ``tau = 2 pi k / n``, shape (time,)."""
    return 2 * np.pi * np.arange(n) / n


_SAMPLES: dict = {}  # id(excitation) -> (excitation, n, te, k): a sweep reuses them


def _samples(exc, n: int):
    """TE and stiffness of ``exc`` at ``fine_phase(n)``, (time, mesh) each (cached)."""
    hit = _SAMPLES.get(id(exc))
    if hit is None or hit[0] is not exc or hit[1] != n:
        phase = fine_phase(n)
        if len(_SAMPLES) > 16:
            _SAMPLES.clear()
        hit = _SAMPLES[id(exc)] = (exc, n, exc.te_samples(phase), exc.stiffness_samples(phase))
    return hit[2], hit[3]


@dataclass(frozen=True)
class PeriodicState:
    """Steady state over one mesh period at ``N_FINE`` phases.

    Attributes
    ----------
    force : ndarray, shape (time, mesh)
        Total mesh (spring) force ``k_j h_j p_j`` (mean load included), N.
    deflection : ndarray, shape (time, mesh)
        Total mesh deflection ``p_j = u_j - e_j``, m.
    element_max : ndarray, shape (component,), optional
        ``max_t |g - mean g|`` of the element (planet-bearing, support) spring forces
        ``g = diag(k) B q`` over the period, N; None when not requested.
    """

    force: np.ndarray
    deflection: np.ndarray
    element_max: np.ndarray | None = None

    @classmethod
    def from_motion(cls, system, u: np.ndarray,
                    elements: np.ndarray | None = None) -> PeriodicState:
        """From ``u`` (time, mesh) sampled at :func:`fine_phase`.

        ``elements`` (time, component): element spring forces at the same phases (any
        constant offset; only the fluctuation about the period mean is kept).
        """
        te, k = _samples(system.excitation, u.shape[0])
        p = u - te
        peak = None
        if elements is not None:
            peak = np.abs(elements - elements.mean(axis=0)).max(axis=0)
        return cls(np.where(p > 0, k * p, 0.0), p, peak)

    def harmonics(self, n_harmonics: int) -> np.ndarray:
        """``F_l`` for l = 0..n (``f = Re sum F_l exp(i l tau)``), shape (order, mesh)."""
        return spectrum(self.force, n_harmonics)

    def deflection_harmonics(self, n_harmonics: int) -> np.ndarray:
        return spectrum(self.deflection, n_harmonics)

    @property
    def mean_force(self) -> np.ndarray:
        return self.force.mean(axis=0)

    @property
    def force_max(self) -> np.ndarray:
        """``max_t |f - mean f|``, N, shape (mesh,)."""
        return _swing(self.force)

    @property
    def force_rms(self) -> np.ndarray:
        """True RMS of ``f - mean f`` (all orders), N, shape (mesh,)."""
        return self.force.std(axis=0)

    @property
    def dte_max(self) -> np.ndarray:
        return _swing(self.deflection)

    @property
    def min_deflection(self) -> np.ndarray:
        return self.deflection.min(axis=0)

    @property
    def separated(self) -> np.ndarray:
        """True where the mesh loses contact somewhere in the period, shape (mesh,)."""
        return self.min_deflection <= 0.0

    def history(self, n: int = N_HISTORY) -> np.ndarray:
        """Total force at ``n`` phases (``n`` divides ``N_FINE``), shape (time, mesh)."""
        step = self.force.shape[0] // n
        return self.force[::step][:n]


def spectrum(samples: np.ndarray, n_harmonics: int) -> np.ndarray:
    """``X_l`` for l = 0..n of ``x = Re sum X_l exp(i l tau)`` sampled at :func:`fine_phase`:
    samples (..., time, mesh) to (..., order, mesh)."""
    spec = np.fft.rfft(samples, axis=-2)[..., : n_harmonics + 1, :] / samples.shape[-2]
    spec[..., 1:, :] *= 2.0
    return spec


def _swing(samples: np.ndarray) -> np.ndarray:
    """``max_t |x - mean x|`` of samples (..., time, mesh): (..., mesh)."""
    return np.abs(samples - samples.mean(axis=-2, keepdims=True)).max(axis=-2)


def summaries(states: list[PeriodicState], n_harmonics: int,
              n_history: int = N_HISTORY, chunk: int = 8) -> dict:
    """The reported per-point quantities of many states, stacked over the points (first
    axis): ``spectra`` and ``deflection_harmonics`` (point, order 0..n, mesh),
    ``force_max``, ``force_rms``, ``dte_max``, ``separation``, ``min_deflection``,
    ``mesh_force_mean`` (point, mesh) and ``mesh_force_time`` (point, time, mesh): the
    reductions of the :class:`PeriodicState` properties, ``chunk`` points at a time (a
    chunk's samples stay in cache)."""
    parts = []
    for start in range(0, len(states), chunk):
        group = states[start : start + chunk]
        force = np.stack([s.force for s in group])
        deflection = np.stack([s.deflection for s in group])
        low = deflection.min(axis=1)
        step = force.shape[1] // n_history
        parts.append({
            "spectra": spectrum(force, n_harmonics),
            "deflection_harmonics": spectrum(deflection, n_harmonics),
            "force_max": _swing(force),
            "force_rms": force.std(axis=1),
            "dte_max": _swing(deflection),
            "separation": low <= 0.0,
            "min_deflection": low,
            "mesh_force_mean": force.mean(axis=1),
            "mesh_force_time": force[:, ::step][:, :n_history],
        })
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
