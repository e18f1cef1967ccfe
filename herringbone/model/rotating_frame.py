"""Equations of motion in the frame turning with the carrier (planetary, differential sets).

Every coordinate of the model is measured in the frame that turns with the carrier at its
nominal speed ``W_c`` about +z: planet positions, meshes and planet bearings are then fixed,
and a space-fixed isotropic support (sun, ring, carrier bearings) is unchanged by the rotation.
Each lateral pair (``x, y`` and ``theta_x, theta_y`` of every node) of an inertial-frame
coordinate ``u`` is the rotating-frame one turned by ``W_c t``: ``u = R(t) w`` with
``R' = W_c J R``, ``J`` the generator of that turn (``J (x, y) = (-y, x)`` on each pair, zero on
``z`` and ``theta_z``). For an axisymmetric element (``M``, ``G`` commute with ``J``) the
inertial ``M u'' + W_m G u'`` becomes, after ``R^T``,

    M w'' + (W_m G + 2 W_c M J) w' + (W_c^2 M J^2 + W_m W_c G J) w

with ``W_m`` the member's absolute spin. On a rigid body this is the Coriolis ``2 m W_c`` and
centripetal ``-m W_c^2`` of its translations and, for its tilts, the gyroscopic coefficient
``J_p W_m - 2 I_d W_c`` and the tilt stiffness ``(J_p W_m - I_d W_c) W_c``; on a connecting
beam the same substitution acts on its consistent mass and gyroscopic matrices. Every speed is
``ratio * W`` of the input speed ``W``, so the model is

    M q'' + (C + W G1) q' + (K + W^2 K2) q = F,

``G1 = G_spin + 2 r_c M J`` (skew) and ``K2 = r_c^2 M J^2 + r_c G_spin J`` (symmetric),
``G_spin`` the spin gyroscopics per unit input speed and ``r_c`` the carrier speed ratio.
With the carrier held ``r_c = 0`` exactly: ``G1 = G_spin`` and ``K2 = 0``, today's model.
The planets' centripetal acceleration at their pin radius ``r_c`` is a static centrifugal load
``F_0 = m_p W_c^2 r_c`` on their bearings. Its direction is fixed to the carrier, so a carrier
rotation ``theta`` turns it: the second-order motion of the pin, ``theta x (theta x C_i) / 2``,
against ``F_0`` adds the geometric stiffness ``F_0 r_c (z z^T + tau_i tau_i^T)`` on the
carrier's rotations (:func:`preload_stiffness`). Without it a rigid turn of a torsionally free
train would cost the spurious energy ``-m_p W_c^2 r_c^2 theta^2`` (the centripetal term of the
planets' tangential motion): with it that turn is exactly neutral, as it must be.

Damping ``C = a K + b M`` acts on the carrier-frame velocities (an assumption of the model).
An element that is neither fixed in the carrier frame (meshes, planet bearings, the carrier's
own bodies and beams) nor axisymmetric would make the system time-periodic in this frame: it is
refused. An elastic ring's rim takes the same substitution with its own rotation generator
(:mod:`herringbone.model.rim_motion`) and is not checked here.
"""

from __future__ import annotations

import numpy as np

from herringbone.errors import ConfigError

# Relative commutator ||X J - J X|| / ||X|| above which an element is not axisymmetric.
ISOTROPY_RTOL = 1e-9
# Elements fixed in the carrier frame: any anisotropy is fine there.
CARRIER_FIXED = ("mesh", "planet_bearing")


def node_generator() -> np.ndarray:
    """Rotation generator of one 6-DOF node, shape (6, 6): ``(x, y) -> (-y, x)``, same for tilts."""
    j = np.zeros((6, 6))
    for a, b in ((0, 1), (3, 4)):
        j[b, a], j[a, b] = 1.0, -1.0
    return j


def frame_generator(n_dofs: int) -> np.ndarray:
    """Block-diagonal generator ``J`` over ``n_dofs / 6`` nodes, shape (dof, dof)."""
    if n_dofs % 6:
        raise ValueError(f"a DOF count of whole 6-DOF nodes is needed, got {n_dofs}")
    return np.kron(np.eye(n_dofs // 6), node_generator())


def _commutes(x: np.ndarray, j: np.ndarray) -> bool:
    scale = np.abs(x).max(initial=0.0)
    return scale == 0 or np.abs(x @ j - j @ x).max() <= ISOTROPY_RTOL * scale


def check_axisymmetric(elements) -> None:
    """Refuse elements that would turn relative to the carrier frame and are not axisymmetric.

    Raises
    ------
    ConfigError
        Naming the element's member and category, e.g. an anisotropic space-fixed support.
    """
    j6 = node_generator()
    for e in elements:
        # The carrier's own bodies and beams turn with the frame; its supports do not.
        if e.category in CARRIER_FIXED or (e.member == "carrier" and e.category != "support"):
            continue
        j = np.kron(np.eye(len(e.dofs) // 6), j6)
        for which in ("K", "M", "G"):
            if not _commutes(getattr(e, which)(), j):
                field = f"{e.member}.support" if e.category == "support" else e.member
                raise ConfigError(
                    field,
                    f"{e.label} is not axisymmetric ({which}); with a turning carrier it makes "
                    "the equations time-periodic in the carrier frame (not modelled): make it "
                    "isotropic or hold the carrier",
                )


def carrier_frame_terms(
    M: np.ndarray, G_spin: np.ndarray, J: np.ndarray, carrier_ratio: float  # noqa: N803
) -> tuple[np.ndarray, np.ndarray]:
    """Coriolis and speed-squared stiffness of the carrier frame, per unit input speed.

    Parameters
    ----------
    M : ndarray, shape (dof, dof)
        Mass matrix (commutes with ``J``).
    G_spin : ndarray, shape (dof, dof)
        Spin gyroscopic matrix per unit input speed, every member at its absolute speed ratio.
    J : ndarray, shape (dof, dof)
        Frame generator (:func:`frame_generator`).
    carrier_ratio : float
        Carrier speed per unit input speed, ``r_c``.

    Returns
    -------
    coriolis : ndarray, shape (dof, dof)
        ``2 r_c M J``, skew-symmetric; add to ``G_spin`` for ``G1``.
    k2 : ndarray, shape (dof, dof)
        ``r_c^2 M J^2 + r_c G_spin J``, symmetric: ``K(W) = K + W^2 k2``.
    """
    r = float(carrier_ratio)
    if r == 0.0:
        zero = np.zeros_like(M)
        return zero, zero.copy()
    mj = M @ J
    coriolis = 2 * r * mj
    k2 = r * r * (mj @ J) + r * (G_spin @ J)
    # Exact symmetry (the commutation holds to round-off, checked on the elements).
    return 0.5 * (coriolis - coriolis.T), 0.5 * (k2 + k2.T)


def centrifugal_load(planet_mass: float, pin_radius: float, carrier_speed) -> np.ndarray:
    """Static centrifugal load ``m_p W_c^2 r_c`` of one planet on its bearings, N.

    Parameters
    ----------
    planet_mass : float
        Whole planet, kg.
    pin_radius : float
        Carrier pin radius (centre distance), m.
    carrier_speed : float or array_like
        ``W_c``, rad/s.
    """
    w = np.asarray(carrier_speed, dtype=float)
    return planet_mass * w**2 * pin_radius


def preload_stiffness(
    n_dofs: int,
    carrier_nodes,
    planet_angles,
    pin_radius: float,
    planet_mass: float,
) -> np.ndarray:
    """Geometric stiffness of the planets' centrifugal preload, per unit carrier speed squared.

    Parameters
    ----------
    n_dofs : int
        Model size.
    carrier_nodes : sequence of ndarray of int, each shape (6,)
        Global DOFs of the carrier nodes that carry the planet bearings (one per side); each
        side carries ``1 / len(carrier_nodes)`` of every planet's load.
    planet_angles : sequence of float
        Planet position angles ``psi_i``, rad.
    pin_radius : float
        ``r_c``, m.
    planet_mass : float
        Whole planet, kg.

    Returns
    -------
    ndarray, shape (dof, dof)
        ``sum_i sum_side (m_p / n_sides) r_c^2 (z z^T + tau_i tau_i^T)`` on the carrier
        rotations; multiply by ``W_c^2``.
    """
    out = np.zeros((n_dofs, n_dofs))
    share = planet_mass * pin_radius**2 / len(carrier_nodes)
    for psi in planet_angles:
        tau = np.array([-np.sin(psi), np.cos(psi), 0.0])
        block = share * (np.outer(tau, tau) + np.diag([0.0, 0.0, 1.0]))
        for node in carrier_nodes:
            rot = node[3:6]
            out[np.ix_(rot, rot)] += block
    return out
