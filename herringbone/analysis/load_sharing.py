"""Quasi-static planet load sharing with manufacturing errors and tooth contact loss.

The static equilibrium ``K_b q + V^T f = F`` with the mesh forces ``f_j = k_j max(p_j, 0)``,
``p = V q - e`` (errors from :mod:`herringbone.model.errors`) and ``F`` the input torque on the
input member balanced by the torsional supports of the fixed and output members (or by a
reaction torque on a torsionally free output member), is solved exactly in mesh space as a
linear complementarity problem (:mod:`herringbone.analysis.contact`): a mesh, one side of a
planet or a whole planet may unload. Everything that does not depend on the errors or the
torque (``R = V K^+ V^T``, the deflection per unit torque) is computed once per gear set by
:class:`StaticContactSystem` and reused across torques, positions and tolerance samples.

Reported per planet: its load (the sun-planet normal mesh forces summed over its sides), the
load sharing factor (planet load / mean planet load, ISO 6336-1's K_gamma is the largest), the
left-side share (double-helical sets) and which meshes stay in contact.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from herringbone.analysis.contact import ContactError, solve_contact
from herringbone.analysis.ntv.operator import rigid_modes, static_torque
from herringbone.config.arrangement import sun_and_ring_float
from herringbone.config.errors import Errors
from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError
from herringbone.limits import check_plausible
from herringbone.model.assembly import Model, build_model
from herringbone.model.errors import error_harmonics
from herringbone.results.load_sharing import LoadSharingResult, load_sharing_dataset

_CACHE: OrderedDict[str, StaticContactSystem] = OrderedDict()
_CACHE_SIZE = 8
CONTACT_RTOL = 1e-10  # mesh deflection below this fraction of the largest: no force
RESIDUAL_MAX = 1e-6  # a relative equilibrium residual above this is a lost solution


@dataclass(frozen=True, eq=False)
class StaticSolution:
    """One static solution.

    Attributes
    ----------
    q : ndarray, shape (dof,)
        DOFs (error-shifted: ``p = V q - e``), M-orthogonal to the rigid-body modes, m / rad.
    mesh_force : ndarray, shape (mesh,)
        Normal mesh forces ``k max(p, 0)``, N.
    deflection : ndarray, shape (mesh,)
        Mesh deflections ``p`` (negative: open), m.
    force : ndarray, shape (dof,)
        The static load vector ``F``.
    """

    q: np.ndarray
    mesh_force: np.ndarray
    deflection: np.ndarray
    force: np.ndarray

    @property
    def in_contact(self) -> np.ndarray:
        return self.mesh_force > 0


def _mechanism_error(gear_set: GearSet, count: int) -> ConfigError:
    """One line for a train with more free rigid-body motions than the gear-train rotation,
    naming the support that is missing."""
    cannot = f"the gear train cannot carry torque: {count} free rigid-body motions"
    fixed = gear_set.operating.fixed_member
    if not getattr(getattr(gear_set, fixed).support, "torsional", 0):
        return ConfigError(f"{fixed}.support.torsional",
                           f"{cannot} (the fixed member {fixed!r} needs a torsional support)")
    if sun_and_ring_float(gear_set):
        # The sun and the ring translating together, the planets turning on their pins,
        # strain no mesh: a mechanism (two motions in the plane).
        return ConfigError("ring.support.radial",
                           f"{cannot}: the sun and the ring both float radially "
                           "(sun.support.radial = ring.support.radial = 0), a mechanism with "
                           "the planets turning on their pins; give one of them a radial support")
    return ConfigError("supports", f"{cannot} (`herringbone modes CONFIG` lists them as rigid "
                       "modes); give the member that floats a support")


class StaticContactSystem:
    """Error- and torque-independent part of the static contact problem of one model.

    Parameters
    ----------
    model : Model
    """

    def __init__(self, model: Model):
        self.model = model
        rigid = rigid_modes(model)
        if rigid.shape[1] > 1:
            raise _mechanism_error(model.gear_set, rigid.shape[1])
        self.rigid = rigid
        self.deflated = model.deflated_stiffness(rigid)
        unit = static_torque(model, 1.0, rigid)
        solve = np.linalg.solve(self.deflated, np.column_stack([unit, model.V.T]))
        p_unit = model.V @ solve[:, 0]
        if np.mean(p_unit) < 0:  # the torque sense that loads the flanks V is built for
            unit, p_unit, solve[:, 0] = -unit, -p_unit, -solve[:, 0]
        self.unit_force = unit  # (dof,) per N m of input torque
        self.unit_q = solve[:, 0]
        self.mesh_q = solve[:, 1:]  # K^+ V^T, (dof, mesh)
        self.unit_deflection = p_unit  # (mesh,) all meshes in contact
        k = model.meshes.stiffness
        self.compliance = model.V @ self.mesh_q  # R, (mesh, mesh)
        self.compliance = (self.compliance + self.compliance.T) / 2
        self.lcp = np.diag(1.0 / k) - self.compliance
        self.error_map = self.compliance * k - np.eye(k.size)  # p_lin = T p_unit + (R D - I) e

    def linear_deflection(self, torque: float, errors: np.ndarray) -> np.ndarray:
        """All-in-contact mesh deflections ``p_lin`` (mesh,), m."""
        return torque * self.unit_deflection + self.error_map @ errors

    def solve(self, torque: float, errors: np.ndarray | None = None, dofs: bool = True):
        """Static solution at input ``torque`` (N m, >= 0) with mesh errors ``errors`` (m).

        Returns
        -------
        StaticSolution
            ``q`` is computed only with ``dofs`` (the mesh forces need only mesh space).
        """
        k = self.model.meshes.stiffness
        e = np.zeros(k.size) if errors is None else np.asarray(errors, dtype=float)
        with np.errstate(all="ignore"):  # an overflow is refused below, in one line
            p_lin = self.linear_deflection(torque, e)
            try:
                gap = solve_contact(self.lcp, p_lin)
            except ContactError as exc:
                raise ConfigError("torque", f"{torque:g} N m: the contact solve failed "
                                  f"({exc}); torque or errors out of range") from None
            w = p_lin + self.lcp @ gap
            # A mesh at zero force to round-off (e.g. the sun mesh of a planet whose ring mesh
            # opened: the free planet turns until it just touches) carries nothing: exactly 0.
            scale = max(float(np.max(np.abs(p_lin))), float(np.max(np.abs(w))), 1e-300)
            force = k * np.where(w > CONTACT_RTOL * scale, w, 0.0)
        if not (np.isfinite(force).all() and force.any()):  # underflow/overflow: no answer
            raise ConfigError("torque", f"{torque:g} N m is too small or too large against "
                              "the errors for the static contact solve (no mesh force resolved)")
        deflection = p_lin - self.compliance @ gap
        q = None
        if dofs:
            q = torque * self.unit_q + self.mesh_q @ (k * e - gap)
        return StaticSolution(q, force, deflection, torque * self.unit_force)

    def residual(self, solution: StaticSolution, errors: np.ndarray) -> float:
        """Relative equilibrium residual ``|K_b q + V^T f - F| / (|F| + |V^T f|)``."""
        m = self.model
        k_b = self.structure_stiffness
        vf = m.V.T @ solution.mesh_force
        r = k_b @ solution.q + vf - solution.force
        return float(np.linalg.norm(r) / (np.linalg.norm(solution.force) + np.linalg.norm(vf)))

    @cached_property
    def structure_stiffness(self) -> np.ndarray:
        """``K_b``: everything but the meshes (dof, dof)."""
        return self.model.K - self.model.K_mesh

    @cached_property
    def planet_rows(self) -> np.ndarray:
        """Sun-planet meshes of each planet, summed: (planet, mesh) 0/1."""
        t = self.model.meshes
        n = self.model.gear_set.planets.count
        return np.array([(t.kind == "sp") & (t.planet == i) for i in range(1, n + 1)], float)

    @cached_property
    def left_rows(self) -> np.ndarray:
        t = self.model.meshes
        return self.planet_rows * (t.side == "L")


def static_contact_system(gear_set: GearSet) -> StaticContactSystem:
    """The (cached) static contact system of ``gear_set`` without its errors.

    The errors do not change the model, so tolerance samples of one design share it.
    """
    key = gear_set.model_dump_json(exclude={"errors"})
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    bare = gear_set.model_copy(update={"errors": Errors()})
    system = StaticContactSystem(build_model(bare))
    _CACHE[key] = system
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return system


def _check_torques(torque) -> np.ndarray:
    t = np.atleast_1d(np.asarray(torque, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.isfinite(t).all() or (t <= 0).any():
        raise ConfigError("torque", f"input torques must be finite and > 0 N m, got {torque!r}")
    check_plausible(float(t.max()), "torque", "torque")
    return t


def _check_angle(angle) -> float:
    """The position ``angle`` (rad) as a finite float, or one line naming ``angle``."""
    try:
        value = float(angle)
    except (TypeError, ValueError):
        raise ConfigError("angle", f"expected a number (rad), got {angle!r}") from None
    if not np.isfinite(value):
        raise ConfigError("angle", f"must be finite, got {angle!r}")
    return value


def load_sharing(
    model_or_gear_set: Model | GearSet,
    torque=None,
    *,
    angle: float = 0.0,
    errors: Errors | None = None,
) -> LoadSharingResult:
    """Quasi-static planet load sharing at input torques ``torque``.

    Parameters
    ----------
    model_or_gear_set : Model or GearSet
        The gear set (its ``[errors]`` are used unless ``errors`` is given).
    torque : float or array_like, shape (torque,)
        Input torques on the input member, N m (> 0). Default: ``operating.input_torque``.
    angle : float
        Position: the sun's rotation relative to the carrier, rad (errors that turn with a
        member are evaluated there).
    errors : Errors, optional
        Errors to use instead of the gear set's.

    Returns
    -------
    LoadSharingResult
        Dims torque, planet, mesh (see :mod:`herringbone.results.load_sharing`).

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> result = load_sharing(load_gear_set("example:sondkar2012"), [500.0, 2000.0])
    >>> [round(float(k), 12) for k in result.dataset["k_gamma"].values]
    [1.0, 1.0]
    """
    if isinstance(model_or_gear_set, Model):
        gear_set = model_or_gear_set.gear_set
        system = static_contact_system(gear_set)
    else:
        gear_set = model_or_gear_set
        system = static_contact_system(gear_set)
    torques = _check_torques(gear_set.operating.input_torque if torque is None else torque)
    angle = _check_angle(angle)
    errs = gear_set.errors if errors is None else errors
    e = error_harmonics(system.model, errs).at(angle)
    forces, residual = [], []
    for t in torques:
        s = system.solve(float(t), e)
        forces.append(s.mesh_force)
        residual.append(system.residual(s, e))
        if not residual[-1] <= RESIDUAL_MAX:
            raise ConfigError("torque", f"{t:g} N m is out of the range the static contact "
                              f"solve resolves (equilibrium residual {residual[-1]:.3g})")
    return load_sharing_dataset_result(system, torques, np.array(forces), np.array(residual),
                                       angle)


def load_sharing_dataset_result(system, torques, forces, residual, angle) -> LoadSharingResult:
    """Wrap mesh forces (torque, mesh) into a :class:`LoadSharingResult`."""
    planet = forces @ system.planet_rows.T
    left = forces @ system.left_rows.T if system.model.gear_set.kind == "double-helical" else None
    ds = load_sharing_dataset(
        torques, system.model.meshes.labels, forces, planet, left, residual,
        {"angle_rad": float(angle), "gear_set": system.model.gear_set.name},
    )
    return LoadSharingResult(ds)


def k_gamma(gear_set: GearSet, torque: float | None = None, angle: float = 0.0) -> float:
    """K_gamma of one case (fast path for tolerance studies: mesh space only)."""
    system = static_contact_system(gear_set)
    t = float(_check_torques(gear_set.operating.input_torque if torque is None else torque)[0])
    e = error_harmonics(system.model, gear_set.errors).at(_check_angle(angle))
    planet = system.planet_rows @ system.solve(t, e, dofs=False).mesh_force
    return float(planet.max() / planet.mean())
