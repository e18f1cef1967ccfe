"""Elastic ring gear: rim finite elements condensed by Craig-Bampton into the model.

``ring.model = "elastic"`` replaces the ring's rigid side bodies, connecting beams and
support by:

* one rim of frame elements per side (:mod:`herringbone.model.ring_fe`), in the plane of
  the side's mesh nodes, at the rim's centroid radius; for a double-helical ring the two
  rims are joined by the connecting rim across the gap (axial strips through mid-plane
  nodes);
* supports (splines, bolts) from mid-plane (or rim) nodes at given angles to ground;
* the ring-planet meshes attached to the rim node at each planet's contact angle (the
  tooth is a rigid lever from that node to the mesh point).

The interface nodes (mesh and support nodes) stay physical DOFs of the model; the rest of
the rim is represented by the fixed-interface modes below ``ring.elastic.mode_limit``
(:mod:`herringbone.model.craig_bampton`), or kept in full with ``reduction = "none"``.
The rim's nodes are fixed in the model's frame (space-fixed with the carrier held,
carrier-fixed with it turning), so the meshes stay at their nodes; the rim material flows past
them, which gives the Eulerian gyroscopic and carrier-frame terms of
:mod:`herringbone.model.rim_motion`. With a turning carrier the ground supports, which turn
relative to that frame, are replaced by their average over the rim's rotations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse

from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError
from herringbone.geometry import Geometry
from herringbone.kinematics import kinematics
from herringbone.model.craig_bampton import Reduction, craig_bampton
from herringbone.model.elements import Element, LinearSpring
from herringbone.model.mass_properties import ring_outer_radius
from herringbone.model.rim_motion import (
    _rot6,
    averaged_supports,
    rim_generator,
    rim_spin,
    support_matrix,
    support_ripple,
)
from herringbone.model.ring_fe import (
    RimNode,
    Section,
    assemble_frames,
    rim_frames,
    strip_frames,
)
from herringbone.model.ring_supports import support_springs, support_stiffness

_FLIP = np.diag([1.0, 1.0, -1.0, -1.0, -1.0, 1.0])  # mirror z -> -z of (u, theta)
_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class MatrixElement(Element):
    """An element given by its (n_local, n_local) stiffness and mass (a reduced rim part)."""

    stiffness: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    mass: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    def K(self) -> np.ndarray:  # noqa: N802
        return self.stiffness

    def M(self) -> np.ndarray:  # noqa: N802
        return self.mass


@dataclass(frozen=True, eq=False)
class SpinElement(Element):
    """Gyroscopic coupling only (no stiffness, no mass): the turning rim's Eulerian spin terms."""

    gyroscopic: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    def G(self) -> np.ndarray:  # noqa: N802
        return self.gyroscopic


def _sym(a: np.ndarray) -> np.ndarray:
    return (a + a.T) / 2


@dataclass(frozen=True, eq=False)
class ElasticRing:
    """The ring substructure: full FE parts, interface, reduction and the model's view.

    Attributes
    ----------
    nodes : tuple of RimNode
        Every FE node (planes ``L``, ``M``, ``R`` double-helical, ``C`` single-sided).
    interface : ndarray of int
        Node indices kept physical, in the order of the reduced coordinates.
    parts : dict
        ``label -> (category, group, K, M)`` full FE matrices (6 n_nodes square).
    supports : tuple
        ``(label, group, B, k)`` support springs on full FE DOFs, ``B`` (springs, 6 n_nodes):
        the ground supports, or with a turning carrier their average over the rim's turns.
    ground_supports : tuple
        The discrete ground supports (same form).
    spin : scipy.sparse matrix
        Material-frame gyroscopic matrix ``G_r`` per unit ring speed, full FE DOFs.
    reduction : Reduction
        ``q_full = reduction.T q_ring``.
    mesh_nodes : dict
        ``(planet, side) -> node index`` of each ring-planet mesh.
    radius, thickness, width : float
        Rim centroid radius, radial thickness and axial width per rim, m.
    """

    nodes: tuple[RimNode, ...]
    interface: np.ndarray
    parts: dict
    supports: tuple
    reduction: Reduction
    mesh_nodes: dict
    radius: float
    thickness: float
    width: float
    n_elements: int
    ground_supports: tuple = ()
    spin: object = None

    @property
    def node_names(self) -> tuple[str, ...]:
        """Names of the interface nodes (the ring's nodes in the DOF map)."""
        return tuple(self.nodes[k].name for k in self.interface)

    @property
    def mode_labels(self) -> tuple[str, ...]:
        return tuple(f"ring.cb{j + 1}" for j in range(self.reduction.n_modes))

    @property
    def T(self) -> np.ndarray:  # noqa: N802
        return self.reduction.T

    @cached_property
    def M_full(self) -> np.ndarray:  # noqa: N802
        """Full FE mass (sparse), shape (6 n_nodes, 6 n_nodes)."""
        return sum(p[3] for p in self.parts.values())

    @cached_property
    def K_full(self) -> np.ndarray:  # noqa: N802
        """Full FE stiffness with the supports (dense), shape (6 n_nodes, 6 n_nodes)."""
        k = sum(p[2] for p in self.parts.values()).toarray()
        for _, _, b, kk in self.supports:
            k = k + b.T @ (kk[:, None] * b)
        return k

    def mesh_anchor(self, planet: int, side: str) -> tuple[str, np.ndarray]:
        """Interface node name and position of the ring-planet mesh of ``planet``, ``side``."""
        node = self.nodes[self.mesh_nodes[(planet, side)]]
        return node.name, node.position

    def elements(self, ring_dofs: np.ndarray) -> list[Element]:
        """Reduced rim parts and supports over the model's ring DOFs ``ring_dofs``."""
        t = self.T
        out: list[Element] = []
        for label, (category, group, k, m) in self.parts.items():
            out.append(MatrixElement(
                label=label, category=category, group=group, member="ring", dofs=ring_dofs,
                stiffness=_sym(t.T @ (k @ t)), mass=_sym(t.T @ (m @ t)),
            ))
        for label, group, b, k in self.supports:
            out.append(LinearSpring(
                label=label, category="support", group=group, member="ring", dofs=ring_dofs,
                B=b @ t, k=k,
            ))
        out.append(SpinElement(
            label="ring.spin", category="body", group="ring", member="ring", dofs=ring_dofs,
            spin_member="ring", gyroscopic=self.spin_gyroscopic(),
        ))
        return out

    @cached_property
    def rigid_motions(self) -> np.ndarray:
        """The six rigid-body motions (x, y, z, theta_x, theta_y, theta_z) in reduced
        coordinates, shape (n_ring, 6): interface nodes move rigidly, modal coordinates 0.
        With a held carrier the whole rim moves rigidly (the constraint modes of a rigid
        interface motion are rigid); with a turning carrier the averaged supports, part of
        the reduction, hold the interior back (the mesh nodes still move exactly)."""
        out = np.zeros((self.T.shape[1], 6))
        for j, k in enumerate(self.interface):
            x, y, z = self.nodes[k].position
            skew = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
            out[6 * j : 6 * j + 3] = np.hstack([np.eye(3), -skew])  # u0 + theta x X
            out[6 * j + 3 : 6 * j + 6, 3:] = np.eye(3)
        return out

    @cached_property
    def generator(self) -> np.ndarray:
        """Rotation generator ``L`` of the full rim field (:func:`rim_generator`)."""
        return rim_generator(self.nodes, self.n_elements)

    @cached_property
    def _eulerian_spin(self) -> np.ndarray:
        """``G_e = Pi^T (G_r - 2 M L) Pi`` on full FE DOFs (dense), ``Pi`` the M-orthogonal
        projector off the rim's rigid turn about z: its only coupling, the centrifugal load
        of a change of spin speed, goes with the other centrifugal terms (left out)."""
        r = np.zeros(6 * len(self.nodes))
        for k, p in enumerate(self.nodes):
            r[6 * k : 6 * k + 2] = (-p.position[1], p.position[0])
            r[6 * k + 5] = 1.0
        mr = self.M_full @ r
        pi = np.eye(r.size) - np.outer(r, mr) / (r @ mr)
        return pi.T @ (self.spin.toarray() - 2 * (self.M_full @ self.generator)) @ pi

    def _project(self, full: np.ndarray, skew: bool) -> np.ndarray:
        out = self.T.T @ (full @ self.T)
        return 0.5 * (out - out.T) if skew else 0.5 * (out + out.T)

    def spin_gyroscopic(self) -> np.ndarray:
        """Gyroscopic matrix per unit ring speed with the nodes held in space,
        (n_ring, n_ring): ``T^T (G_r - 2 M L) T``, the rim's material turning past the nodes
        (travelling-wave Coriolis terms); on a rigid rim it is the rigid ring's
        ``J_p [[0, 1], [-1, 0]]`` on the tilt."""
        return self._project(self._eulerian_spin, skew=True)

    def carrier_frame_terms(self, carrier_ratio: float, ring_ratio: float):
        """Carrier-frame Coriolis and speed-squared stiffness of the rim per unit input
        speed, (n_ring, n_ring) each: ``2 r_c M L`` (skew) and
        ``r_c^2 M L^2 + r_c r_r G_e L`` (symmetric), projected on the reduction."""
        ml = self.M_full @ self.generator
        coriolis = self._project(2 * carrier_ratio * ml, skew=True)
        k2 = carrier_ratio**2 * (ml @ self.generator)
        if ring_ratio != 0.0:
            k2 = k2 + carrier_ratio * ring_ratio * (self._eulerian_spin @ self.generator)
        return coriolis, self._project(k2, skew=False)

    def support_ripple(self) -> float:
        """``||K_s - K_avg|| / ||K_avg||`` of the ground supports (Frobenius, full FE): the
        support-pass ripple left out with a turning carrier."""
        return support_ripple(self.ground_supports, self.nodes, self.n_elements)

    def _reduced_operator(self, full_op: np.ndarray) -> np.ndarray | None:
        """``full_op`` (orthogonal on full FE DOFs) in reduced coordinates, if it maps the
        reduction basis onto itself (else None)."""
        t = self.T
        mt = self.M_full @ t
        out = np.linalg.solve(t.T @ mt, mt.T @ (full_op @ t))
        if np.abs(t @ out - full_op @ t).max() > 1e-8 * np.abs(t).max():
            return None
        return out

    def _node_operator(self, target, block) -> np.ndarray | None:
        n = len(self.nodes)
        index = {(p.plane, p.index): k for k, p in enumerate(self.nodes)}
        dst = [index.get(target(node)) for node in self.nodes]
        if any(d is None for d in dst):
            return None
        return scipy.sparse.kron(
            scipy.sparse.csr_matrix((np.ones(n), (dst, np.arange(n))), shape=(n, n)), block
        ).tocsr()

    def cyclic_operator(self, n_planets: int) -> np.ndarray | None:
        """Turn by ``2 pi / N`` in reduced coordinates (None if the rim lacks that symmetry)."""
        if self.n_elements % n_planets:
            return None
        step = self.n_elements // n_planets
        op = self._node_operator(
            lambda p: (p.plane, (p.index + step) % self.n_elements),
            _rot6(2 * np.pi / n_planets),
        )
        return None if op is None else self._reduced_operator(op)

    def mirror_operator(self) -> np.ndarray | None:
        """Reflection through z = 0 (rims L and R swap) in reduced coordinates."""
        swap = {"L": "R", "R": "L", "M": "M", "C": "C"}
        op = self._node_operator(lambda p: (swap[p.plane], p.index), _FLIP)
        return None if op is None else self._reduced_operator(op)

    def torque_vector(self) -> np.ndarray:
        """Unit torque about z spread evenly over the rim nodes, reduced, shape (n_ring,)."""
        f = np.zeros(6 * len(self.nodes))
        rims = [k for k, p in enumerate(self.nodes) if p.plane != "M"]
        for k in rims:
            a = self.nodes[k].angle
            f[6 * k : 6 * k + 2] = np.array([-math.sin(a), math.cos(a)]) / (len(rims) * self.radius)
        return self.T.T @ f

    def rim_displacement(self, q_ring: np.ndarray) -> np.ndarray:
        """Full FE displacements ``T q_ring``, shape (6 n_nodes, ...)."""
        return np.tensordot(self.T, q_ring, axes=1)


#: Thinnest rim accepted, in normal modules (a backup ratio of about 0.2 tooth heights).
MIN_RIM_MODULES = 0.5


def _rim_dimensions(gear_set: GearSet, geometry: Geometry) -> tuple[float, float, float]:
    """Centroid radius, radial thickness and axial width of one rim."""
    el = gear_set.ring.elastic
    root = geometry.r_ring + gear_set.teeth.normal_module * (
        gear_set.teeth.dedendum_coefficient + gear_set.ring.profile_shift
    )
    if el.rim_thickness is not None:
        t = el.rim_thickness
    else:
        t = ring_outer_radius(gear_set, geometry) - root
        if t <= 0:
            raise ConfigError("ring.outer_diameter", "must exceed the ring's root diameter")
    module = gear_set.teeth.normal_module
    if t < MIN_RIM_MODULES * module:
        # a rim must carry the teeth: backup ratios (rim / tooth height) of thin aerospace
        # rings run 0.5-1.5, i.e. about 1-3.4 normal modules
        field_name = "ring.elastic.rim_thickness" if el.rim_thickness is not None \
            else "ring.outer_diameter"
        raise ConfigError(
            field_name, f"a rim of {t * 1e3:.4g} mm is under {MIN_RIM_MODULES:g} normal "
            f"modules ({MIN_RIM_MODULES * module * 1e3:.4g} mm): too thin to carry the teeth",
        )
    width = el.rim_width if el.rim_width is not None else gear_set.teeth.face_width
    return root + t / 2, t, width


def _grid_index(angle: float, start: float, n: int, field_name: str, what: str) -> int:
    x = ((angle - start) / (2 * np.pi) * n) % n
    k = int(round(x)) % n
    if abs(x - round(x)) > 1e-6:
        raise ConfigError(
            field_name,
            f"{n} rim elements put no node at {what} ({math.degrees(angle):g} deg); "
            "choose ring.elastic.elements so that every planet and support angle is a node",
        )
    return k


def build_elastic_ring(
    gear_set: GearSet, geometry: Geometry, node_z: dict[str, float]
) -> ElasticRing:
    """The ring substructure of ``gear_set`` (``ring.model = "elastic"``)."""
    el = gear_set.ring.elastic
    turning = kinematics(gear_set).carrier != 0.0  # nodes fixed in the carrier frame
    radius, thick, width = _rim_dimensions(gear_set, geometry)
    material = el.material if el.material is not None else gear_set.material
    E, rho = material.youngs_modulus, material.density
    G = E / (2 * (1 + material.poissons_ratio))
    n_el = el.elements
    start = geometry.planet_angles[0]
    double = gear_set.kind == "double-helical"
    rim_planes = ("L", "R") if double else ("C",)
    planes = ("L", "M", "R") if double else ("C",)
    plane_z = {"L": node_z.get("L", 0.0), "R": node_z.get("R", 0.0), "M": 0.0, "C": 0.0}

    nodes = []
    for plane in planes:
        for k in range(n_el):
            a = start + 2 * np.pi * k / n_el
            pos = np.array([radius * math.cos(a), radius * math.sin(a), plane_z[plane]])
            nodes.append(RimNode(f"{plane}{k}", plane, k, a, pos))
    idx = {(p.plane, p.index): j for j, p in enumerate(nodes)}
    # Where meshes and supports attach (checked before any assembly).
    mesh_nodes = {}
    for i, psi in enumerate(geometry.planet_angles, start=1):
        k = _grid_index(psi, start, n_el, "ring.elastic.elements", f"planet {i}")
        for side in gear_set.sides:
            mesh_nodes[(i, side)] = idx[("C" if side == "" else side, k)]

    angles = el.supports.angles
    field_name = "ring.elastic.supports.angles"
    if angles is None:
        angles = [start + 2 * np.pi * j / el.supports.count for j in range(el.supports.count)]
        field_name = "ring.elastic.supports.count"
    support_plane = "M" if double else "C"
    support_nodes = sorted({
        idx[(support_plane, _grid_index(a, start, n_el, field_name, f"support {j + 1}"))]
        for j, a in enumerate(angles)
    })

    rim = Section(depth=thick, width=width)
    parts = {}
    frames = []
    for plane in rim_planes:
        frames += rim_frames(nodes, [idx[(plane, k)] for k in range(n_el)], rim)
        fs = assemble_frames(len(nodes), frames[-n_el:], E, G, rho)
        label = f"ring.rim.{plane}" if double else "ring.rim"
        parts[label] = ("ring_rim", plane if double else "rim", fs.K, fs.M)
    if double:
        length = 2 * abs(plane_z["R"])
        gap = length - width
        if gap <= _TOL * length:
            raise ConfigError(
                "ring.elastic.rim_width",
                "an elastic double-helical ring needs a gap between its two rims "
                "(rim_width below teeth.face_width + teeth.gap)",
            )
        strip = Section(depth=thick, width=2 * np.pi * radius / n_el, mass_factor=gap / length)
        pairs = [
            (idx[(a, k)], idx[(b, k)]) for k in range(n_el) for a, b in (("L", "M"), ("M", "R"))
        ]
        frames += strip_frames(nodes, pairs, strip)
        fs = assemble_frames(len(nodes), frames[-len(pairs):], E, G, rho)
        parts["ring.connecting"] = ("connecting", "ring", fs.K, fs.M)

    stiffness = support_stiffness(gear_set, len(angles), radius)
    ground = support_springs(nodes, support_nodes, stiffness, len(nodes))
    # A turning carrier's frame sees the supports turn: their rotational average, spread
    # over every rim node (docs/ring.md); the support nodes are then no interface.
    supports = averaged_supports(ground, tuple(nodes), n_el) if turning else ground
    held = [] if turning else support_nodes

    if el.reduction == "none":
        interface = np.arange(len(nodes))
        limit = None
    else:
        interface = np.array(sorted(set(mesh_nodes.values()) | set(held)))
        limit = el.mode_limit
    k_free = sum(p[2] for p in parts.values())
    if turning:  # the averaged supports act on interior nodes: reduce with them
        k_free = k_free + scipy.sparse.csr_matrix(support_matrix(supports, 6 * len(nodes)))
    m_full = sum(p[3] for p in parts.values())
    boundary = (6 * interface[:, None] + np.arange(6)).ravel()
    if el.reduction == "none":
        n = 6 * len(nodes)
        reduction = Reduction(
            T=np.eye(n), boundary=np.arange(n), fixed_interface_hz=np.zeros(0), next_hz=np.inf
        )
    else:
        reduction = craig_bampton(k_free, m_full, boundary, limit)
    return ElasticRing(
        nodes=tuple(nodes), interface=interface, parts=parts, supports=supports,
        reduction=reduction, mesh_nodes=mesh_nodes, radius=radius, thickness=thick,
        width=width, n_elements=n_el, ground_supports=ground,
        spin=rim_spin(len(nodes), frames, rho),
    )
