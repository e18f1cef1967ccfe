"""How manufacturing and assembly errors enter the mesh deflection ``p = V q - e``.

Every error of the ``[errors]`` table is a small rigid displacement ``d`` of a gear's teeth
relative to the node that carries them, as one mesh sees it (a shifted pin hole or an
eccentric gear translates the teeth; an indexing error turns one tooth; a thicker planet
tooth moves both its flanks). Shifting the DOFs by ``d`` turns the imposed bearing or
support deflection into a mesh-space error, so each mesh gets

    ``e_j = -v_j . d_j``     (``v_j`` the row of ``V``: compression positive)

and ``p = V q - e`` with ``q`` the DOFs of the nodes. For a pin-hole error this is exact:
the bearing spring ``k (B q - delta)`` with ``q = q' + d`` becomes ``k B q'`` and the meshes
``V q' - (-V d)`` (tested against the bearing-offset solve).

Errors tied to a rotating member turn with it. The position of the set is the sun's rotation
``angle`` relative to the carrier; a member ``m`` has then turned ``angle (W_m - W_c) /
(W_s - W_c)`` (Willis: ring ``-Z_s/Z_r``, planets ``-Z_s/Z_p``). A term of order ``k`` of
member ``m`` varies as ``exp(i k ratio_m angle)``; :func:`error_harmonics` gives each term's
complex amplitude per mesh, :func:`mesh_errors` their sum at given positions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from herringbone.errors import ConfigError
from herringbone.model.assembly import Model
from herringbone.model.rim_roundness import installed_roundness


@dataclass(frozen=True)
class ErrorHarmonics:
    """Mesh-space errors as ``e(angle) = mean + Re sum_t amplitude[t] exp(i order[t] angle)``.

    Attributes
    ----------
    mean : ndarray, shape (mesh,)
        Errors that do not turn with a member (pins, tooth thickness, apex), m.
    order : ndarray, shape (term,)
        Non-negative orders of the sun's rotation relative to the carrier (the member order
        times its speed ratio; not integer for ring and planets).
    amplitude : ndarray of complex, shape (term, mesh)
    source : tuple of str, shape (term,)
        What each term is, e.g. ``"sun_runout"``, ``"ring_indexing 3"``, ``"planet2 runout"``.
    """

    mean: np.ndarray
    order: np.ndarray
    amplitude: np.ndarray
    source: tuple[str, ...]

    def at(self, angle) -> np.ndarray:
        """Errors at sun positions ``angle`` (rad), shape ``angle.shape + (mesh,)``."""
        a = np.asarray(angle, dtype=float)
        phase = np.exp(1j * a[..., None] * self.order)  # (..., term)
        return self.mean + np.real(phase @ self.amplitude)


def _translation(model: Model, member: str, vector) -> np.ndarray:
    """DOF vector translating every node of ``member`` by ``vector`` (3,), shape (dof,)."""
    return model.member_motion(member, vector, np.zeros(3))


def _rotation(model: Model, member: str, angle: float) -> np.ndarray:
    """DOF vector turning every node of ``member`` by ``angle`` about z, shape (dof,)."""
    return model.member_motion(member, np.zeros(3), np.array([0.0, 0.0, angle]))


def speed_ratios(model: Model) -> dict[str, float]:
    """Rotation of sun, ring, carrier frame and planets per unit sun rotation, relative to
    the carrier."""
    zs, zp, zr = (model.gear_set.sun.teeth, model.gear_set.planet.teeth,
                  model.gear_set.ring.teeth)
    return {"sun": 1.0, "ring": -zs / zr, "planet": -zs / zp}


def error_harmonics(model: Model, errors=None) -> ErrorHarmonics:
    """Mesh-space error terms of ``errors`` (default ``model.gear_set.errors``; an
    :class:`herringbone.config.errors.Errors`), see the module docstring."""
    gs, g, v = model.gear_set, model.geometry, model.V
    err = gs.errors if errors is None else errors
    n_mesh = v.shape[0]
    planets = model.meshes.planet
    ratio = speed_ratios(model)
    mean = np.zeros(n_mesh)
    terms: list[tuple[float, np.ndarray, str]] = []

    def add(order: float, amplitude: np.ndarray, source: str) -> None:
        if not np.any(amplitude):
            return
        if order < 0:  # Re(A exp(-i w a)) = Re(conj(A) exp(i w a))
            order, amplitude = -order, np.conj(amplitude)
        terms.append((order, amplitude, source))

    def eccentricity(member: str, radial, tangential, mask=None) -> np.ndarray:
        """``-v . d`` for a unit eccentricity turned to angle phi, as ``Re(A exp(i phi))``:
        A = -(v.d_radial - i v.d_tangential) (radial, tangential unit vectors)."""
        a = -(v @ _translation(model, member, radial)) + 1j * (
            v @ _translation(model, member, tangential))
        return a if mask is None else np.where(mask, a, 0.0)

    x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    if err.carrier_eccentricity:  # every pin moves by one vector, constant in the carrier
        a = sum(eccentricity(f"planet{i}", x, y) for i in range(1, gs.planets.count + 1))
        mean += np.real(err.carrier_eccentricity * np.exp(1j * err.carrier_eccentricity_phase) * a)
    for p in err.planets:
        i, psi = p.planet, g.planet_angles[p.planet - 1]
        radial = np.array([math.cos(psi), math.sin(psi), 0.0])
        tangential = np.array([-math.sin(psi), math.cos(psi), 0.0])  # carrier's +theta_z
        mine = planets == i
        pin = p.pin_radial * radial + p.pin_tangential * tangential
        mean -= np.where(mine, v @ _translation(model, f"planet{i}", pin), 0.0)
        # Thicker planet teeth: each loaded flank moves out by ds cos(alpha_n) / 2 along n.
        mean -= np.where(mine, p.tooth_thickness * math.cos(gs.teeth.normal_pressure_angle) / 2,
                         0.0)
        if p.runout:  # direction runout_phase from the planet's radial line, turning with it
            a = p.runout * np.exp(1j * p.runout_phase) * eccentricity(
                f"planet{i}", radial, tangential, mine)
            add(ratio["planet"], a, f"planet{i} runout")
    if err.apex_offset:
        mean -= v @ _translation(model, "sun", np.array([0.0, 0.0, err.apex_offset]))
    for member in ("sun", "ring"):
        runout = getattr(err, f"{member}_runout")
        if runout:
            a = runout * np.exp(1j * getattr(err, f"{member}_runout_phase")) * eccentricity(
                member, x, y)
            add(ratio[member], a, f"{member}_runout")
    # Tooth-local terms: the tooth of member m in mesh with planet i sits at body angle
    # psi_i - theta_m, so a term cos(k phi_body + phase) is Re(c exp(i (k psi_i + phase))
    # exp(-i k theta_m)).
    psi = g.planet_angles[planets - 1]
    for member, radius in (("sun", g.r_sun), ("ring", g.r_ring)):
        turn = v @ _rotation(model, member, 1.0)  # mesh deflection per unit tooth rotation
        for h in getattr(err, f"{member}_indexing"):
            a = -turn * h.amplitude / radius * np.exp(1j * (h.order * psi + h.phase))
            add(-h.order * ratio[member], a, f"{member}_indexing {h.order}")
    outward = np.stack([v[j] @ _translation(model, "ring", [math.cos(t), math.sin(t), 0.0])
                        for j, t in enumerate(psi)])
    for i, h in enumerate(err.ring_roundness):
        if model.ring is not None and 4 * h.order > model.ring.n_elements:
            # n_e rim nodes cannot tell order k from n_e - k; below 4 elements per wave the
            # polygon's slope and bending of the wave are off by several per cent
            raise ConfigError(
                f"errors.ring_roundness.{i}.order",
                f"order {h.order} is too fine for the elastic ring's {model.ring.n_elements} "
                f"rim elements: it needs 4 per wave (ring.elastic.elements >= {4 * h.order})")
        if model.ring is None:
            a = -outward * h.amplitude * np.exp(1j * (h.order * psi + h.phase))
        else:  # the rim's installed out-of-round shape (herringbone.model.rim_roundness)
            shape = np.zeros(model.dofs.size, dtype=complex)
            shape[model.dofs.member("ring")] = installed_roundness(
                model.ring, h.order, h.amplitude, h.phase)
            a = -(v @ shape)
        add(-h.order * ratio["ring"], a, f"ring_roundness {h.order}")
    order = np.array([t[0] for t in terms], dtype=float)
    amplitude = (np.array([t[1] for t in terms], dtype=complex) if terms
                 else np.zeros((0, n_mesh), dtype=complex))
    return ErrorHarmonics(mean, order, amplitude, tuple(t[2] for t in terms))


def mesh_errors(model: Model, angle=0.0, errors=None) -> np.ndarray:
    """Static mesh-space errors ``e`` (m) at sun positions ``angle`` (rad, relative to the
    carrier), shape ``angle.shape + (mesh,)``; zero without errors.

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> from herringbone.model.assembly import build_model
    >>> model = build_model(load_gear_set("example:sondkar2012"))
    >>> float(abs(mesh_errors(model)).max())
    0.0
    """
    return error_harmonics(model, errors).at(angle)


def static_error_force(model: Model, errors=None) -> np.ndarray:
    """Static load (dof,) equivalent to the errors that do not turn with a member.

    With ``q = q' + d`` and ``V d = e`` (``d`` the least-norm solution; ``V`` has full row
    rank), ``p = V q - e = V q'`` and the structure's ``K_b q`` becomes ``K_b q' + K_b d``: the
    constant errors are the force ``-K_b d`` on an error-free model whose DOFs are ``q'``
    (inertia and damping see no constant shift). ``K_b d`` is orthogonal to the rigid-body
    modes (``K_b r = K r - V^T D V r = 0``). Used by the NTV model; rotating errors are not
    constant and are refused there.

    Raises
    ------
    ConfigError
        If an error turns with a member (runout, indexing, roundness).
    """

    h = error_harmonics(model, errors)
    if h.order.size:
        raise ConfigError(
            "errors", f"{h.source[0]}: the NTV model takes only the errors that do not turn "
            "(pins, tooth thickness, carrier eccentricity, apex offset); for the rotating ones "
            "use herringbone error-response")
    if not np.any(h.mean):
        return np.zeros(model.dofs.size)
    d = np.linalg.lstsq(model.V, h.mean, rcond=None)[0]
    return -(model.K - model.K_mesh) @ d
