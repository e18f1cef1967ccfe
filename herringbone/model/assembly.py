"""Assemble the discrete model ``M q'' + (C + G) q' + K q = F`` of a gear set.

The model is a list of elements with one interface (see
:mod:`herringbone.model.elements`) scattered into global matrices once, plus the
mesh operator ``V`` through which all mesh physics flows:
``K = V^T diag(k) V + K_bearings + K_supports + K_beams``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.linalg

from herringbone.config.arrangement import arrangement_notes
from herringbone.config.schema import GearSet
from herringbone.errors import ArrangementNote
from herringbone.geometry import Geometry, compute_geometry
from herringbone.kinematics import Kinematics, kinematics
from herringbone.model.beam import beam_gyroscopic, beam_mass, beam_stiffness
from herringbone.model.damping import damping_matrix, deflated_stiffness, modal_damping_ratio
from herringbone.model.dofs import CENTRAL_MEMBERS, DofMap
from herringbone.model.eigen import ModalBasis, modal_basis
from herringbone.model.elastic_ring import ElasticRing, build_elastic_ring
from herringbone.model.element_forces import ELEMENT_CATEGORIES, element_operator, element_springs
from herringbone.model.elements import BeamElement, Element, LinearSpring, RigidBody, rigid_link
from herringbone.model.loads import static_mesh_load
from herringbone.model.mass_properties import member_parts
from herringbone.model.mesh_operator import MeshTable, build_mesh_operator
from herringbone.model.rotating_frame import (
    carrier_frame_terms,
    centrifugal_load,
    check_axisymmetric,
    frame_generator,
    preload_stiffness,
)
from herringbone.model.stiffness import mean_mesh_stiffness

# Stiffness factor of a rigid carrier's connecting beams: its modes move 100 x up (the
# lowest, 7.6 kHz in sondkar2012, beyond 500 kHz) while K stays well conditioned (the
# factor-scaled beam terms stay below 1e7 x the mesh stiffness).
RIGID_CARRIER_FACTOR = 1e4


@dataclass(frozen=True, eq=False)
class Model:
    """Assembled model of a gear set. Matrices are dense ``(dof, dof)`` (at most a few
    hundred DOFs); ``V`` is ``(mesh, dof)``.

    Attributes
    ----------
    gear_set : GearSet
    geometry : Geometry
    dofs : DofMap
    V : ndarray, shape (mesh, dof)
        Mesh operator: mesh deflections ``p = V q - e``.
    meshes : MeshTable
    elements : tuple of Element
        Every non-mesh element (bodies, beams, bearings, supports).
    node_z : dict
        Axial coordinate of each node name.
    ring : ElasticRing or None
        The elastic ring substructure (``ring.model = "elastic"``), else None.
    """

    gear_set: GearSet
    geometry: Geometry
    dofs: DofMap
    V: np.ndarray
    meshes: MeshTable
    elements: tuple[Element, ...]
    node_z: dict[str, float] = field(default_factory=dict)
    ring: ElasticRing | None = None

    @cached_property
    def K_mesh(self) -> np.ndarray:  # noqa: N802
        """Mesh stiffness ``V^T diag(k) V``."""
        return self.V.T @ (self.meshes.stiffness[:, None] * self.V)

    @cached_property
    def K(self) -> np.ndarray:  # noqa: N802
        """Total stiffness matrix, symmetric positive semi-definite."""
        return self.K_mesh + _scatter(self.dofs.size, self.elements, "K")

    @cached_property
    def M(self) -> np.ndarray:  # noqa: N802
        """Mass matrix, symmetric positive definite."""
        return _scatter(self.dofs.size, self.elements, "M")

    @cached_property
    def kinematics(self) -> Kinematics:
        return kinematics(self.gear_set)

    def input_speed(self, mesh_frequency_hz):
        """Input-member speed (rad/s, signed by ``operating.direction``) at a mesh frequency.

        Inverts ``w_m = kinematics.mesh |W_in|``; scalar or array like ``mesh_frequency_hz``.
        """
        sign = 1.0 if self.gear_set.operating.direction == "ccw" else -1.0
        f = np.asarray(mesh_frequency_hz, dtype=float)
        return sign * 2 * np.pi * f / self.kinematics.mesh

    def G(self, input_speed: float) -> np.ndarray:  # noqa: N802
        """Gyroscopic matrix (skew-symmetric) at ``input_speed`` rad/s of the input member.

        Each spinning element is scaled by its member's absolute speed from the kinematics;
        with a turning carrier the carrier-frame Coriolis terms are added
        (:mod:`herringbone.model.rotating_frame`).
        """
        return input_speed * self.G1

    @cached_property
    def G_spin(self) -> np.ndarray:  # noqa: N802
        """Spin gyroscopics per unit input speed, every member at its absolute speed ratio."""
        out = np.zeros((self.dofs.size, self.dofs.size))
        for e in self.spinning:
            out[np.ix_(e.dofs, e.dofs)] += self.kinematics.speed(e.spin_member) * e.G()
        return out

    @cached_property
    def _frame_terms(self) -> tuple[np.ndarray, np.ndarray]:
        r_c = self.kinematics.carrier
        n = self.dofs.size
        if r_c == 0.0:  # carrier held: no frame terms
            zero = np.zeros((n, n))
            return zero, zero.copy()
        J = scipy.linalg.block_diag(frame_generator(self.dofs.n_node_dofs),  # noqa: N806
                                    np.zeros((n - self.dofs.n_node_dofs,) * 2))
        ring = self.dofs.member("ring") if self.ring is not None else None
        if ring is not None:  # the elastic rim: its own generator (herringbone.model.rim_motion)
            J[ring, :], J[:, ring] = 0.0, 0.0
        coriolis, k2 = carrier_frame_terms(self.M, self.G_spin, J, r_c)
        if ring is not None:
            c_ring, k_ring = self.ring.carrier_frame_terms(r_c, self.kinematics.speed("ring"))
            coriolis[np.ix_(ring, ring)] = c_ring
            k2[np.ix_(ring, ring)] = k_ring
        carrier_nodes = [self.dofs.node("carrier", side) for side in self.gear_set.sides]
        k2 = k2 + r_c**2 * preload_stiffness(
            n, carrier_nodes, self.geometry.planet_angles,
            self.geometry.centre_distance, self.planet_mass,
        )
        return coriolis, k2

    @cached_property
    def planet_mass(self) -> float:
        """Mass of one whole planet (kg), from the assembled mass matrix."""
        x = self.dofs.select(members=("planet1",), dofs=("x",))
        return float(self.M[np.ix_(x, x)].sum())

    @cached_property
    def G1(self) -> np.ndarray:  # noqa: N802
        """Gyroscopic matrix per unit input speed: spin plus carrier-frame Coriolis."""
        return self.G_spin + self._frame_terms[0]

    @cached_property
    def K2(self) -> np.ndarray:  # noqa: N802
        """Speed-squared stiffness per unit input speed squared (zero, carrier held).

        Centripetal softening and the tilt term ``(J_p W - I_d W_c) W_c`` of the carrier frame.
        """
        return self._frame_terms[1]

    @property
    def turning_carrier(self) -> bool:
        """Whether the carrier turns (its speed ratio is not zero)."""
        return self.kinematics.carrier != 0.0

    def K_speed(self, input_speed: float) -> np.ndarray:  # noqa: N802
        """Stiffness at ``input_speed`` rad/s: ``K + W^2 K2`` (``K`` itself, carrier held)."""
        if not self.turning_carrier:
            return self.K
        return self.K + input_speed**2 * self.K2

    def centrifugal_load(self, input_speed) -> np.ndarray:
        """Static centrifugal load of one planet on its bearings (N), ``m_p W_c^2 r_c``."""
        carrier = self.kinematics.carrier * np.asarray(input_speed, dtype=float)
        return centrifugal_load(self.planet_mass, self.geometry.centre_distance, carrier)

    @cached_property
    def spinning(self) -> tuple[Element, ...]:
        return tuple(e for e in self.elements if e.spin_member is not None)

    def proportional_damping(self) -> np.ndarray:
        """``C = a K + b M`` from the gear set's damping coefficients."""
        d = self.gear_set.damping
        return d.stiffness_coefficient * self.K + d.mass_coefficient * self.M

    def member_motion(self, member: str, translation, rotation) -> np.ndarray:
        """DOF vector moving ``member`` rigidly, shape (dof,): every node of it translates by
        ``translation`` (3,) and turns by ``rotation`` (3,) about the member's own centre
        (planets: their pins; others: the set's axis). An elastic ring moves its interface
        nodes (``ElasticRing.rigid_motions``)."""
        u0, theta = np.asarray(translation, float), np.asarray(rotation, float)
        out = np.zeros(self.dofs.size)
        if member == "ring" and self.ring is not None:
            out[self.dofs.member("ring")] = self.ring.rigid_motions @ np.concatenate([u0, theta])
            return out
        for node in self.dofs.nodes_of(member):
            offset = np.array([0.0, 0.0, self.node_z[node]])  # side nodes sit on the axis
            out[self.dofs.node(member, node)] = np.concatenate([u0 + np.cross(theta, offset),
                                                                theta])
        return out

    def torque_vector(self, member: str) -> np.ndarray:
        """Unit torque about z on ``member``, shape (dof,): split equally over its side nodes
        (rigid members) or spread over the rim nodes of an elastic ring."""
        out = np.zeros(self.dofs.size)
        if member == "ring" and self.ring is not None:
            out[self.dofs.member("ring")] = self.ring.torque_vector()
            return out
        sides = self.gear_set.sides
        for side in sides:
            out[self.dofs.index(member, side, "theta_z")] += 1.0 / len(sides)
        return out
    # ------------------------------------------------------------ modes, damping, operators
    @cached_property
    def eigen(self) -> ModalBasis:
        """Undamped modes ``K Q = w^2 M Q`` (mass-normalised, rigid modes marked)."""
        return modal_basis(self.K, self.M)

    def modal_damping_ratio(self, omega) -> np.ndarray:
        """Damping ratio of modes of natural frequency ``omega`` (rad/s), shape like it."""
        return modal_damping_ratio(self.gear_set.damping, omega)

    def damping_matrix(self, modes=None) -> np.ndarray:
        """Viscous damping ``C`` (dof, dof) of the gear set's damping model.

        ``modes``: anything with ``shapes`` (dof, mode), ``elastic`` (mode,) and
        ``dataset["omega"]`` or ``omega`` (e.g. a ``ModalResult``), used by modal damping;
        default :attr:`eigen`. Modal damping is basis-independent inside degenerate
        eigenspaces, so any mass-normalised modes of this model give the same ``C``.
        """
        if self.gear_set.damping.model == "proportional":
            return self.proportional_damping()
        modes = self.eigen if modes is None else modes
        omega = modes.omega if hasattr(modes, "omega") else modes.dataset["omega"].values
        keep = np.asarray(modes.elastic)
        return damping_matrix(self.gear_set.damping, self.K, self.M, modes.shapes[:, keep],
                              np.asarray(omega)[keep])

    def deflated_stiffness(self, rigid_shapes=None) -> np.ndarray:
        """``K + M R R^T M`` with the rigid-body modes ``R`` (default: of :attr:`eigen`)."""
        if rigid_shapes is None:
            rigid_shapes = self.eigen.shapes[:, self.eigen.rigid]
        return deflated_stiffness(self.K, self.M, rigid_shapes)

    def element_springs(self, categories=ELEMENT_CATEGORIES) -> list:
        """The planet-bearing and support springs (``LinearSpring`` elements)."""
        return element_springs(self.elements, categories)

    def element_operator(self, springs) -> np.ndarray:
        """Stacked ``diag(k) B`` of ``springs``, shape (component, dof)."""
        return element_operator(self.dofs.size, springs)

    def static_mesh_load(self, torque: float | None = None) -> float:
        """Mean normal force of one mesh carrying the input torque with equal load sharing.

        ``W = T / (n_sides N r_b cos(beta_b))`` referred to the input member (sun, ring or
        carrier); N. ``torque`` (N m) defaults to ``operating.input_torque``.
        """
        return static_mesh_load(self.gear_set, self.geometry, torque)

    def mesh_excitation(self, torque: float | None = None, stagger: float | None = None):
        """The mesh excitation (:class:`herringbone.model.excitation.MeshExcitation`).

        ``torque`` (N m) selects a load case where the config has them and sets the static
        load; ``stagger`` (rad) overrides the gear set's. Cached per (torque, stagger). Both
        also take unit strings or pint quantities (``"2 kN*m"``, ``"90 deg"``).
        """
        from herringbone.units import optional_si

        key = (optional_si(torque, "torque", "torque"), optional_si(stagger, "angle", "stagger"))
        cache = self.__dict__.setdefault("_excitations", {})
        if key not in cache:
            from herringbone.model.excitation import mesh_excitation

            cache[key] = mesh_excitation(self, torque=key[0], stagger=key[1])
        return cache[key]


_NOTES_SAID: set[str] = set()


def say_arrangement_notes(gear_set: GearSet, stacklevel: int = 2) -> None:
    """The arrangement notes of ``gear_set`` (the rigid-body note ...) as
    :class:`ArrangementNote` warnings, each once per process (``build_model`` says them)."""
    for note in arrangement_notes(gear_set):
        if note not in _NOTES_SAID:
            _NOTES_SAID.add(note)
            warnings.warn(note, ArrangementNote, stacklevel=stacklevel)


def _scatter(size: int, elements, which: str) -> np.ndarray:
    out = np.zeros((size, size))
    for e in elements:
        out[np.ix_(e.dofs, e.dofs)] += getattr(e, which)()
    return out


def _support_springs(member: str, dofs: np.ndarray, support) -> list[LinearSpring]:
    """One spring per direction group, so strain energy splits by direction."""
    rows = np.eye(6)
    groups = (
        ("translational", [0, 1], support.radial),
        ("axial", [2], support.axial),
        ("tilting", [3, 4], support.tilting),
        ("torsional", [5], support.torsional),
    )
    return [
        LinearSpring(
            label=f"{member}.support.{name}",
            category="support",
            group=name,
            member=member,
            dofs=dofs,
            B=rows[idx],
            k=np.full(len(idx), k),
        )
        for name, idx, k in groups
        if k > 0
    ]


def _bearing_springs(gear_set: GearSet, geometry: Geometry, dofs: DofMap) -> list[LinearSpring]:
    """Carrier pin to planet, per side: translations radial/tangential/axial, two tilts."""
    bearing = gear_set.planet.bearing
    k_tan = bearing.tangential if bearing.tangential is not None else bearing.radial
    out = []
    for i, psi in enumerate(geometry.planet_angles, start=1):
        e = np.array([math.cos(psi), math.sin(psi), 0.0])
        t = np.array([-math.sin(psi), math.cos(psi), 0.0])
        z = np.array([0.0, 0.0, 1.0])
        pin = rigid_link(geometry.centre_distance * e)  # carrier node -> pin point
        for side in gear_set.sides:
            local = np.concatenate([dofs.node("carrier", side), dofs.node(f"planet{i}", side)])
            # Relative translation u_p - (u_c + theta_c x C_i) and rotation theta_p - theta_c.
            trans = np.hstack([-pin, np.hstack([np.eye(3), np.zeros((3, 3))])])
            rot = np.hstack([np.zeros((3, 3)), -np.eye(3), np.zeros((3, 3)), np.eye(3)])
            groups = (
                ("translational", np.vstack([e @ trans, t @ trans]), [bearing.radial, k_tan]),
                ("axial", (z @ trans)[None, :], [bearing.axial]),
                ("tilting", np.vstack([e @ rot, t @ rot]), [bearing.tilting] * 2),
            )
            for name, b, k in groups:
                if max(k) <= 0:
                    continue
                out.append(
                    LinearSpring(
                        label=f"planet{i}{'.' + side if side else ''}.bearing.{name}",
                        category="planet_bearing",
                        group=name,
                        member=f"planet{i}",
                        dofs=local,
                        B=b,
                        k=np.asarray(k, dtype=float),
                    )
                )
    return out


def build_model(gear_set: GearSet, geometry: Geometry | None = None) -> Model:
    """Build the discrete model of ``gear_set`` (docs/model.md sections 1-7).

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> model = build_model(load_gear_set("example:sondkar2012"))
    >>> model.dofs.size, len(model.meshes)
    (126, 16)
    """
    geometry = geometry if geometry is not None else compute_geometry(gear_set)
    say_arrangement_notes(gear_set, stacklevel=3)
    double = gear_set.kind == "double-helical"
    nodes = ("L", "M", "R") if double else ("",)
    half = (gear_set.teeth.face_width + gear_set.teeth.gap) / 2 if double else 0.0
    node_z = {"L": -half, "M": 0.0, "R": half} if double else {"": 0.0}
    ring = None
    if gear_set.ring.model == "elastic":
        ring = build_elastic_ring(gear_set, geometry, node_z)
        dofs = DofMap(gear_set.planets.count, nodes, ring.node_names, ring.mode_labels)
    else:
        dofs = DofMap(gear_set.planets.count, nodes)

    k_sp, k_rp = mean_mesh_stiffness(gear_set, geometry)
    anchor = ring.mesh_anchor if ring is not None else None
    V, meshes = build_mesh_operator(gear_set, geometry, dofs, node_z, k_sp, k_rp, anchor)

    elements: list[Element] = []
    material = gear_set.material
    shear = material.youngs_modulus / (2 * (1 + material.poissons_ratio))
    rigid_central = [m for m in CENTRAL_MEMBERS if not (m == "ring" and ring is not None)]
    members = [(m, m) for m in rigid_central] + [(p, "planet") for p in dofs.planets]
    part_kinds = (*rigid_central, "planet")
    parts = {kind: member_parts(gear_set, geometry, kind) for kind in part_kinds}
    for member, kind in members:
        part = parts[kind]
        spin = member
        side_nodes = ("L", "R") if double else ("",)
        for side in side_nodes:
            elements.append(
                RigidBody(
                    label=f"{member}{'.' + side if side else ''}.body",
                    category="body",
                    group=member,
                    member=member,
                    dofs=dofs.node(member, side),
                    spin_member=spin,
                    mass=part.side_mass,
                    diametral_inertia=part.side_diametral_inertia,
                    polar_inertia=part.side_polar_inertia,
                )
            )
        if double:
            k_e = beam_stiffness(part.half_length, part.connecting, material.youngs_modulus, shear)
            if member == "carrier" and gear_set.carrier.rigid:
                k_e = RIGID_CARRIER_FACTOR * k_e  # `carrier.rigid`: tube rigid in the band
            m_e = beam_mass(part.half_length, part.connecting, material.density)
            g_e = beam_gyroscopic(part.half_length, part.connecting, material.density)
            for a, b in (("L", "M"), ("M", "R")):
                elements.append(
                    BeamElement(
                        label=f"{member}.beam.{a}{b}",
                        category="connecting",
                        group=member,
                        member=member,
                        dofs=np.concatenate([dofs.node(member, a), dofs.node(member, b)]),
                        spin_member=spin,
                        stiffness=k_e,
                        mass=m_e,
                        gyroscopic=g_e,
                    )
                )
    support_node = "M" if double else ""
    for member in rigid_central:
        support = getattr(gear_set, member).support
        elements += _support_springs(member, dofs.node(member, support_node), support)
    elements += _bearing_springs(gear_set, geometry, dofs)
    if ring is not None:
        elements += ring.elements(dofs.member("ring"))
    if kinematics(gear_set).carrier != 0.0:  # an elastic ring has its own exact frame terms
        check_axisymmetric([e for e in elements if ring is None or e.member != "ring"])
    return Model(
        gear_set=gear_set,
        geometry=geometry,
        dofs=dofs,
        V=V,
        meshes=meshes,
        elements=tuple(elements),
        node_z=node_z,
        ring=ring,
    )
