"""The mesh excitation of a model: one object every analysis reads (docs/model.md, section 8).

:func:`mesh_excitation` resolves the config's excitation tables (the base ``[excitation]`` or
the load case at a torque; TOML lists, CSV files, contact lines, ``W / k(t)``) per mesh type
(:func:`herringbone.excitation.mesh_excitation.mesh_type_excitation`) and phases them onto
every mesh: harmonic l of mesh j is ``X_jl = xhat_l exp(i (phi_l - l Gamma_j))``, ``Gamma_j``
from tooth counts, planet angles, the sun-ring phase and the left-right stagger. Arrays are
shaped (harmonic, mesh), ``x_j(t) = Re sum_l X_jl exp(i l w_m t)``.

The LTI and gyroscopic responses read the loaded transmission error
(:meth:`MeshExcitation.transmission_error`); the NTV mesh models I-IV choose fields
(:meth:`MeshExcitation.for_mesh_model`); ``herringbone excitation`` and the demo show
:attr:`MeshExcitation.mesh_types` (unphased, with where each series came from).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from herringbone.errors import ConfigError
from herringbone.excitation.gear_set import MESH_TYPES
from herringbone.excitation.harmonics import Harmonics
from herringbone.excitation.mesh_excitation import MeshTypeExcitation, mesh_type_excitation
from herringbone.excitation.transmission_error import kinematic_te
from herringbone.geometry import mesh_phase_angles

__all__ = [
    "DESCRIPTIONS", "KINEMATIC_ORDERS", "MESH_MODELS", "MeshExcitation", "PhasedExcitation",
    "excitation_tables", "mesh_excitation", "mesh_phases",
]

MESH_MODELS = ("I", "II", "III", "IV")
DESCRIPTIONS = {
    "I": "LTI: constant mesh stiffness, loaded TE",
    "II": "NTV: k(t), loaded TE",
    "III": "NTV: k(t), kinematic TE (loaded TE minus fluctuating W/k(t))",
    "IV": "NTV: k(t), no TE",
}
# Harmonics of W / k(t) kept in the derived kinematic error of model III: 1 / k(t) has all
# orders, falling like (khat / kbar)^l (~7 % per order for Table 4.1), so 8 orders leave
# < 1e-9 of the first.
KINEMATIC_ORDERS = 8


@dataclass(frozen=True)
class PhasedExcitation:
    """Complex harmonic amplitudes of one mesh quantity on every mesh (a plain value).

    Attributes
    ----------
    harmonics : ndarray of int, shape (harmonic,)
        Harmonic orders l (multiples of the mesh frequency).
    amplitudes : ndarray of complex, shape (harmonic, mesh)
        ``X_jl`` such that ``x_j(t) = Re sum_l X_jl exp(i l w_m t)``.
    """

    harmonics: np.ndarray
    amplitudes: np.ndarray

    def evaluate(self, mesh_phase: np.ndarray) -> np.ndarray:
        """Waveform at mesh phases ``tau = w_m t``, shape (time, mesh)."""
        rot = np.exp(1j * np.outer(mesh_phase, self.harmonics))
        return (rot @ self.amplitudes).real


def mesh_phases(model, stagger: float | None = None) -> np.ndarray:
    """Mesh phase angle ``Gamma_j`` of every mesh in ``V`` row order, rad, shape (mesh,)."""
    phases = mesh_phase_angles(model.gear_set, model.geometry)
    m = model.meshes
    keys = zip(m.kind, m.planet, m.side, strict=True)
    gamma = np.array([phases[(k, int(p), s)] for k, p, s in keys])
    if stagger is not None:
        gamma = gamma + np.where(m.side == "R", stagger - model.gear_set.excitation.stagger, 0.0)
    return gamma


def excitation_tables(model, torque: float | None = None):
    """The config tables the excitation comes from.

    Returns
    -------
    (str, dict, float or None)
        Config path (``"excitation"`` or ``"excitation.load_cases.<i>"``), the tables keyed
        ``"sp"`` / ``"rp"``, and the torque of the static load (the load case's, ``torque``,
        or None for the operating torque). ``torque`` selects a load case where there are any.
    """
    exc = model.gear_set.excitation
    if torque is None or not exc.load_cases:
        return "excitation", {"sp": exc.sun_planet, "rp": exc.ring_planet}, torque
    case_index = int(np.argmin([abs(c.torque - torque) for c in exc.load_cases]))
    case = exc.load_cases[case_index]
    if not np.isclose(case.torque, torque, rtol=1e-6):
        available = ", ".join(f"{c.torque:g}" for c in exc.load_cases)
        raise ConfigError("excitation.load_cases", f"no load case at {torque:g} N m ({available})")
    which = f"excitation.load_cases.{case_index}"
    return which, {"sp": case.sun_planet, "rp": case.ring_planet}, case.torque


def _phased(series: dict, orders_of: dict, gamma, kinds, n: int) -> np.ndarray:
    """Per-type unphased series onto the meshes, contiguous orders 1..n, (harmonic, mesh)."""
    out = np.zeros((n, kinds.size), dtype=complex)
    for kind, s in series.items():
        mask = kinds == kind
        for order in orders_of[kind]:
            if order <= s.n_harmonics:
                amp, phase = s.amplitudes[order - 1], s.phases[order - 1]
                out[order - 1, mask] = amp * np.exp(1j * (phase - order * gamma[mask]))
    return out


@dataclass(frozen=True, eq=False)
class MeshExcitation:
    """Mesh excitation of every mesh, shaped (harmonic, mesh), and where it came from.

    Attributes
    ----------
    harmonics : ndarray of int, shape (harmonic,)
        Orders ``1..L`` (contiguous; orders a series does not define are zero).
    te : ndarray of complex, shape (harmonic, mesh)
        Transmission error, m (loaded, unless :attr:`mesh_model` chose otherwise).
    stiffness : ndarray of complex, shape (harmonic, mesh)
        Mesh-stiffness harmonics ``K_jl``, N/m (zero for mesh model I).
    mean_stiffness : ndarray, shape (mesh,)
        ``kbar_j``, N/m (the model's mesh stiffness).
    static_load : ndarray, shape (mesh,)
        Static normal load ``W_j`` at :attr:`torque` (equal sharing), N.
    torque : float
        Input torque of the static load, N m.
    table : str
        Config table of the excitation (``"excitation"`` or ``"excitation.load_cases.<i>"``).
    mesh_types : dict of str to MeshTypeExcitation
        Unphased series per mesh type (``"sp"``, ``"rp"``) with their sources.
    te_orders, stiffness_orders : ndarray of int
        The orders each quantity defines (the LTI harmonics are ``te_orders``).
    mesh_model : str or None
        None for the excitation as configured; ``"I"``..``"IV"`` after
        :meth:`for_mesh_model`.
    """

    harmonics: np.ndarray
    te: np.ndarray
    stiffness: np.ndarray
    mean_stiffness: np.ndarray
    static_load: np.ndarray
    torque: float
    table: str
    mesh_types: dict[str, MeshTypeExcitation]
    te_orders: np.ndarray
    stiffness_orders: np.ndarray
    mesh_model: str | None = None

    # ------------------------------------------------------------------ LTI views
    def transmission_error(self) -> PhasedExcitation:
        """The loaded TE at the orders it defines, (harmonic, mesh), m."""
        if self.te_orders.size == 0:
            raise ConfigError(f"{self.table}.sun_planet.transmission_error",
                              "no harmonics given: the forced response needs at least one")
        return PhasedExcitation(self.te_orders.copy(), self.te[self.te_orders - 1])

    def stiffness_fluctuation(self) -> PhasedExcitation:
        """The stiffness harmonics at the orders they define, (harmonic, mesh), N/m."""
        if self.stiffness_orders.size == 0:
            raise ConfigError(f"{self.table}.sun_planet.stiffness",
                              "no harmonics given: the forced response needs at least one")
        return PhasedExcitation(self.stiffness_orders.copy(),
                                self.stiffness[self.stiffness_orders - 1])

    # ------------------------------------------------------------------ mesh models I-IV
    def for_mesh_model(self, mesh_model: str, static_load=None) -> MeshExcitation:
        """The fields mesh model I-IV uses (Sondkar 2012 Sec. 4.4).

        I: constant ``kbar``, loaded TE; II: ``k(t)``, loaded TE; III: ``k(t)``, kinematic
        TE ``e - fluct(W / k(t))`` (``static_load`` W_j, N, default :attr:`static_load`;
        at least :data:`KINEMATIC_ORDERS` orders); IV: ``k(t)``, no TE.
        """
        if mesh_model not in MESH_MODELS:
            raise ConfigError("mesh_model",
                              f"unknown mesh model {mesh_model!r}; choose I, II, III, IV")
        te = self.transmission_error()
        if mesh_model == "I":
            n = int(te.harmonics.max())
            e = _contiguous(te.harmonics, te.amplitudes, n)
            return self._with("I", n, e, np.zeros_like(e))
        try:
            ks = self.stiffness_fluctuation()
        except ConfigError as exc:
            raise ConfigError(
                "excitation.load_cases",
                f"mesh model {mesh_model} needs mesh-stiffness harmonics ({exc})",
            ) from None
        n = int(max(te.harmonics.max(), ks.harmonics.max()))
        if mesh_model == "III":
            n = max(n, KINEMATIC_ORDERS)
        e = _contiguous(te.harmonics, te.amplitudes, n)
        k = _contiguous(ks.harmonics, ks.amplitudes, n)
        if mesh_model == "IV":
            e = np.zeros_like(e)
        elif mesh_model == "III":
            load = self.static_load if static_load is None else static_load
            e = _kinematic(e, k, self.mean_stiffness, np.asarray(load, dtype=float))
        return self._with(mesh_model, n, e, k)

    def _with(self, mesh_model, n, te, stiffness) -> MeshExcitation:
        return dataclasses.replace(self, mesh_model=mesh_model, harmonics=np.arange(1, n + 1),
                                   te=te, stiffness=stiffness)

    # ------------------------------------------------------------------ samples
    def te_samples(self, phase: np.ndarray) -> np.ndarray:
        """``e_j`` at mesh phases ``tau = w t``, shape (time, mesh)."""
        return (np.exp(1j * np.outer(phase, self.harmonics)) @ self.te).real

    def stiffness_samples(self, phase: np.ndarray) -> np.ndarray:
        """``k_j`` at mesh phases, shape (time, mesh)."""
        rot = np.exp(1j * np.outer(phase, self.harmonics))
        return self.mean_stiffness + (rot @ self.stiffness).real


def _contiguous(orders: np.ndarray, amplitudes: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros((n, amplitudes.shape[1]), dtype=complex)
    out[np.asarray(orders) - 1] = amplitudes
    return out


def _harmonics(mean: float, amplitudes: np.ndarray) -> Harmonics:
    return Harmonics(mean, np.abs(amplitudes), np.angle(amplitudes))


def _kinematic(e: np.ndarray, k: np.ndarray, kbar: np.ndarray, load: np.ndarray) -> np.ndarray:
    """``e_k = e - fluct(W / k)`` per mesh, shape (harmonic, mesh)."""
    out = np.empty_like(e)
    n = e.shape[0]
    for j in range(e.shape[1]):
        loaded = _harmonics(0.0, e[:, j])
        stiffness = _harmonics(kbar[j], k[:, j])
        out[:, j] = kinematic_te(loaded, load[j], stiffness, n_harmonics=n).to_complex()
    return out


def mesh_excitation(model, torque: float | None = None,
                    stagger: float | None = None) -> MeshExcitation:
    """Resolve and phase the mesh excitation of ``model``.

    Parameters
    ----------
    model : herringbone.model.assembly.Model
    torque : float, optional
        Input torque, N m: selects the load case (where the config has them) and sets the
        static load; None: the base excitation at the operating torque.
    stagger : float, optional
        Left-right stagger, rad (overrides the gear set's).

    Returns
    -------
    MeshExcitation
    """
    which, tables, load_torque = excitation_tables(model, torque)
    types = {kind: mesh_type_excitation(model, kind, tables[kind], prefix=f"{which}.{name}",
                                        torque=load_torque)
             for kind, name in MESH_TYPES.items()}
    te_orders = sorted({o for t in types.values() for o in t.te_orders})
    k_orders = sorted({o for t in types.values() for o in t.stiffness_orders})
    n = max([0, *te_orders, *k_orders])
    gamma = mesh_phases(model, stagger)
    kinds = model.meshes.kind
    te = _phased({k: t.transmission_error for k, t in types.items()},
                 {k: t.te_orders for k, t in types.items()}, gamma, kinds, n)
    stiffness = _phased({k: t.stiffness for k, t in types.items()},
                        {k: t.stiffness_orders for k, t in types.items()}, gamma, kinds, n)
    used_torque = model.gear_set.operating.input_torque if load_torque is None else load_torque
    load = np.full(len(kinds), model.static_mesh_load(load_torque))
    out = MeshExcitation(
        harmonics=np.arange(1, n + 1), te=te, stiffness=stiffness,
        mean_stiffness=model.meshes.stiffness.astype(float), static_load=load,
        torque=float(used_torque), table=which, mesh_types=types,
        te_orders=np.asarray(te_orders, dtype=int),
        stiffness_orders=np.asarray(k_orders, dtype=int),
    )
    if k_orders:
        _check_positive_stiffness(model, out)
    return out


def _check_positive_stiffness(model, excitation: MeshExcitation) -> None:
    """Refuse stiffness harmonics that take ``k(t)`` of a mesh to zero or below.

    A mesh with no stiffness for part of its cycle has no tooth pair in contact; a negative one
    pulls the teeth together. Sampled at 1024 points per cycle of the highest harmonic: a
    minimum missed between samples is below ``(pi / 1024)^2 / 2`` (5e-6) of the fluctuation.
    """
    n_tau = 1024 * int(excitation.harmonics.max())
    tau = 2 * np.pi * np.arange(n_tau) / n_tau
    k_min = excitation.stiffness_samples(tau).min(axis=0)  # (mesh,)
    if (k_min <= 0).any():
        j = int(np.argmin(k_min))
        kind = MESH_TYPES[str(model.meshes.kind[j])]
        raise ConfigError(f"{excitation.table}.{kind}.stiffness",
                          f"k(t) of mesh {model.meshes.labels[j]} falls to "
                          f"{k_min[j] / 1e6:.4g} N/um over a mesh cycle (mean "
                          f"{excitation.mean_stiffness[j] / 1e6:.4g} N/um): the mesh stiffness "
                          "must stay > 0 (harmonic amplitudes too large)")
