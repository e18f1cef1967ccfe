"""A second, independent implementation of the fixed-carrier LTI gear-set model, for the tests.

Written from the model statement (docs/model.md, sections 1-7 and 9) and Sondkar (2012), not
from ``herringbone.model``: it shares with the package only the configuration loader and the
derived tooth geometry of ``herringbone.geometry.compute_geometry`` (radii, operating pressure
angles, base helix angle, planet angles, centre distance), because docs/model.md section 2
defines those quantities the same way and re-deriving the involute geometry is not what is
being checked here. Everything else (DOF order, elements, mass partition, assembly) is its own.

Own DOF order (deliberately not the package's): members ``planet N .. planet 1, carrier, sun,
ring`` outer, nodes ``M, L, R`` (double-helical) inner, and inside a node
``theta_z, theta_x, theta_y, x, y, z``.

Terms and where they come from:

- mesh row ``v = [n; (P - O_A) x n]`` of the central gear minus ``[n; (P - O_B) x n]`` of the
  planet, tooth normal ``n = cos(beta_b) d + sigma sin(beta_b) z`` (``-sigma`` ring-planet),
  transverse line of action ``d`` (docs/model.md section 3; Sondkar Eqs. 2.4, 2.9, with the
  base helix angle); ``K_mesh = V^T diag(k) V``;
- planet bearing between the carrier's pin point ``u_c + theta_c x C_i`` and the planet node:
  radial, tangential, axial translation and the two tilts, no torsion (section 4; Sondkar
  Eqs. 2.12-2.14);
- diagonal supports of the middle node of sun, ring and carrier (section 5; Eq. 2.20);
- connecting structure: Euler-Bernoulli beams with consistent mass (translation, rotary,
  axial, polar) and the Nelson-McVaugh gyroscopic matrix, integrated here from the Hermite
  shape functions by Gauss quadrature rather than typed from a table (section 6; Sondkar
  Eqs. 2.15-2.16, 3.9 and Appendix A);
- rigid side bodies ``diag(m, m, m, I_d, I_d, J_p)`` whose mass and inertia are the member's
  total minus the connecting structure, halved, a given diametral inertia being about the
  member's centre (section 6; Sondkar Sec. 2.2.4); gyroscopic coupling
  ``I_d theta_x'' + J_p W theta_y' = M_x``, ``I_d theta_y'' - J_p W theta_x' = M_y``
  (section 9; Sondkar Eqs. 3.1-3.8), speeds per unit sun speed for a held carrier
  (``W_p = -Z_s / Z_p``, ``W_r = -Z_s / Z_r``).

Not covered: a turning carrier (section 12), the elastic ring (section 13), and the package's
defaults for a missing ``connecting`` section or carrier diameter (the reference needs them
given; every bundled example gives them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from herringbone.geometry import compute_geometry

# Position of each DOF inside a node in this implementation (not the package's order).
TZ, TX, TY, UX, UY, UZ = range(6)
ROT = np.array([TX, TY, TZ])  # theta as a 3-vector (x, y, z)
TRA = np.array([UX, UY, UZ])  # u as a 3-vector (x, y, z)
EZ = np.array([0.0, 0.0, 1.0])


@dataclass
class Reference:
    """Matrices of the reference model (own DOF order).

    Attributes
    ----------
    M, K, G : ndarray, shape (dof, dof)
        Mass, stiffness and gyroscopic matrix per unit sun speed (rad/s).
    K_mesh : ndarray, shape (dof, dof)
        Mesh part of ``K``.
    V : ndarray, shape (mesh, dof)
        Mesh operator; ``k`` its stiffness vector, shape (mesh,).
    """

    M: np.ndarray
    K: np.ndarray
    G: np.ndarray
    K_mesh: np.ndarray
    V: np.ndarray
    k: np.ndarray
    normal: np.ndarray  # (mesh, 3) unit tooth normal, direction of the force on the planet
    labels: list  # (mesh,) names like "sp1L" (single-sided: "sp1")
    node: dict  # (member, side) -> first DOF index of that node
    position: dict  # (member, side) -> node centre (x, y, z), m


def _hermite(z: float, length: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cubic Hermite shape functions at ``z`` in [0, L]: values, first and second derivatives.

    Order ``(w1, w1', w2, w2')`` with ``'`` = d/dz. Each shape is shape (4,).
    """
    s, L = z / length, length
    n = np.array(
        [
            1 - 3 * s**2 + 2 * s**3,
            L * (s - 2 * s**2 + s**3),
            3 * s**2 - 2 * s**3,
            L * (-(s**2) + s**3),
        ]
    )
    d1 = np.array(
        [(-6 * s + 6 * s**2) / L, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / L, -2 * s + 3 * s**2]
    )
    d2 = np.array([(-6 + 12 * s) / L**2, (-4 + 6 * s) / L, (6 - 12 * s) / L**2, (-2 + 6 * s) / L])
    return n, d1, d2


def beam_matrices(length, outer, inner, E, nu, rho):
    """Two-node Euler-Bernoulli shaft element along z, in this module's node DOF order.

    Slopes follow right-handed small rotations: ``dx/dz = theta_y``, ``dy/dz = -theta_x``.
    The section's rotations are ``theta_y = x'`` and ``theta_x = -y'``; rotary inertia and
    the gyroscopic couple act on them (Nelson and McVaugh 1976).

    Returns
    -------
    K, M, G : ndarray, shape (12, 12)
        Stiffness, consistent mass and gyroscopic matrix per unit spin speed.
    """
    A = math.pi / 4 * (outer**2 - inner**2)
    I = math.pi / 64 * (outer**4 - inner**4)  # noqa: E741
    Ip = 2 * I
    Gm = E / (2 * (1 + nu))
    K = np.zeros((12, 12))
    M = np.zeros((12, 12))
    G = np.zeros((12, 12))
    x_idx = [UX, TY, 6 + UX, 6 + TY]  # w = x, w' = theta_y
    y_idx = [UY, TX, 6 + UY, 6 + TX]  # w = y, w' = -theta_x
    y_sign = np.array([1.0, -1.0, 1.0, -1.0])
    gauss, weights = np.polynomial.legendre.leggauss(6)
    for g, wgt in zip(gauss, weights, strict=True):
        z = (g + 1) / 2 * length
        dz = wgt * length / 2
        n, d1, d2 = _hermite(z, length)
        bx, by = np.zeros(12), np.zeros(12)  # lateral displacement rows
        sx, sy = np.zeros(12), np.zeros(12)  # section-rotation rows theta_x(z), theta_y(z)
        cx, cy = np.zeros(12), np.zeros(12)  # curvature rows
        bx[x_idx], by[y_idx] = n, n * y_sign
        sy[x_idx], sx[y_idx] = d1, -d1 * y_sign
        cx[x_idx], cy[y_idx] = d2, d2 * y_sign
        K += dz * E * I * (np.outer(cx, cx) + np.outer(cy, cy))
        M += dz * rho * A * (np.outer(bx, bx) + np.outer(by, by))
        M += dz * rho * I * (np.outer(sx, sx) + np.outer(sy, sy))
        # distributed couple rho Ip W (theta_y', -theta_x') on (theta_x, theta_y)
        G += dz * rho * Ip * (np.outer(sx, sy) - np.outer(sy, sx))
    for dof, stiff, inertia in ((UZ, E * A, rho * A), (TZ, Gm * Ip, rho * Ip)):
        a, b = dof, 6 + dof
        K[np.ix_([a, b], [a, b])] += stiff / length * np.array([[1, -1], [-1, 1]])
        M[np.ix_([a, b], [a, b])] += inertia * length / 6 * np.array([[2, 1], [1, 2]])
    return K, M, G


def _annulus(gs, geo, member):
    """(inner, outer) radius of a member's side annulus, as docs/model.md section 6 reads."""
    if member == "sun":
        return gs.sun.bore / 2, geo.r_sun
    if member == "ring":
        return geo.r_ring, gs.ring.outer_diameter / 2
    if member == "carrier":
        return gs.carrier.inner_diameter / 2, gs.carrier.outer_diameter / 2
    return gs.planet.bore / 2, geo.r_planet


def side_body(gs, geo, member, n_sides, half_length):
    """Mass, diametral and polar inertia of one rigid side body of ``member``.

    Given totals minus the connecting structure (two beams of ``half_length``), halved; a
    quantity not given follows from the side annulus (face width wide), scaled to the side
    mass. Returns ``(m, I_d about the side's own centre, J_p)``.
    """
    cfg = getattr(gs, member)
    rho, fw = gs.material.density, gs.teeth.face_width
    ri, ro = _annulus(gs, geo, member)
    if n_sides == 2 and cfg.connecting is not None:
        c = cfg.connecting
        A = math.pi / 4 * (c.outer_diameter**2 - c.inner_diameter**2)
        I = math.pi / 64 * (c.outer_diameter**4 - c.inner_diameter**4)  # noqa: E741
        length = 2 * half_length
        conn = (rho * A * length, rho * I * length + rho * A * length**3 / 12, 2 * rho * I * length)
    else:
        conn = (0.0, 0.0, 0.0)
    offset = half_length if n_sides == 2 else 0.0
    m_side = (
        (cfg.mass - conn[0]) / n_sides
        if cfg.mass is not None
        else (rho * math.pi * (ro**2 - ri**2) * fw)
    )
    j_side = (
        (cfg.polar_inertia - conn[2]) / n_sides
        if cfg.polar_inertia is not None
        else m_side * (ri**2 + ro**2) / 2
    )
    # a given diametral inertia is about the member's centre: the side bodies sit at
    # z = +-half_length and carry their parallel-axis share m h^2 as well
    i_side = (
        (cfg.diametral_inertia - conn[1] - n_sides * m_side * offset**2) / n_sides
        if cfg.diametral_inertia is not None
        else m_side * ((ri**2 + ro**2) / 4 + fw**2 / 12)
    )
    return m_side, i_side, j_side


def build_reference(gs) -> Reference:
    """Assemble M, K, G (per unit sun speed), K_mesh, V for a held-carrier gear set."""
    geo = compute_geometry(gs)
    double = gs.kind == "double-helical"
    sides = ("M", "L", "R") if double else ("C",)
    n_planets = gs.planets.count
    members = [f"planet{i}" for i in range(n_planets, 0, -1)] + ["carrier", "sun", "ring"]
    node, at = {}, 0
    for mem in members:
        for side in sides:
            node[(mem, side)] = at
            at += 6
    ndof = at
    M, K, G, K_mesh = (np.zeros((ndof, ndof)) for _ in range(4))
    half = (gs.teeth.face_width + gs.teeth.gap) / 2
    zs, zp, zr = gs.sun.teeth, gs.planet.teeth, gs.ring.teeth
    speed = {"sun": 1.0, "ring": -zs / zr, "carrier": 0.0, "planet": -zs / zp}
    mat = gs.material

    def kind(mem):
        return "planet" if mem.startswith("planet") else mem

    def dofs(mem, side):
        return np.arange(node[(mem, side)], node[(mem, side)] + 6)

    # rigid side bodies and connecting beams
    body_sides = ("L", "R") if double else ("C",)
    for mem in members:
        m, i_d, j_p = side_body(gs, geo, kind(mem), len(body_sides), half)
        w = speed[kind(mem)]
        for side in body_sides:
            d = dofs(mem, side)
            for t in TRA:
                M[d[t], d[t]] += m
            M[d[TX], d[TX]] += i_d
            M[d[TY], d[TY]] += i_d
            M[d[TZ], d[TZ]] += j_p
            G[d[TX], d[TY]] += j_p * w
            G[d[TY], d[TX]] -= j_p * w
        conn = getattr(gs, kind(mem)).connecting
        if double and conn is not None:
            kb, mb, gb = beam_matrices(
                half,
                conn.outer_diameter,
                conn.inner_diameter,
                mat.youngs_modulus,
                mat.poissons_ratio,
                mat.density,
            )
            if kind(mem) == "carrier" and gs.carrier.rigid:
                kb = kb * 1e4
            for a, b in (("L", "M"), ("M", "R")):  # beam from lower z to higher z
                d = np.concatenate([dofs(mem, a), dofs(mem, b)])
                ix = np.ix_(d, d)
                K[ix] += kb
                M[ix] += mb
                G[ix] += gb * w

    # supports of the middle node (single-sided: the one node)
    mid = "M" if double else "C"
    for mem in ("sun", "ring", "carrier"):
        s = getattr(gs, mem).support
        d = dofs(mem, mid)
        for t, stiff in (
            (UX, s.radial),
            (UY, s.radial),
            (UZ, s.axial),
            (TX, s.tilting),
            (TY, s.tilting),
            (TZ, s.torsional),
        ):
            K[d[t], d[t]] += stiff

    # planet bearings, meshes
    b = gs.planet.bearing
    k_tan = b.radial if b.tangential is None else b.tangential
    a_c = geo.centre_distance
    a_sp, a_rp = geo.sun_planet_pressure_angle, geo.ring_planet_pressure_angle
    beta_b = geo.base_helix_angle
    rows, ks, normals, labels = [], [], [], []
    hand = -1.0 if gs.operating.direction == "cw" else 1.0
    for i in range(n_planets):
        phi = geo.planet_angles[i]
        e = np.array([math.cos(phi), math.sin(phi), 0.0])
        tau = np.cross(EZ, e)
        planet = f"planet{i + 1}"
        for side in body_sides:
            dc, dp = dofs("carrier", side), dofs(planet, side)
            pin = a_c * e  # planet centre relative to the carrier node (same axial plane)
            # relative translation u_p - (u_c + theta_c x pin), relative tilt theta_p - theta_c
            rel_u = np.zeros((3, ndof))
            rel_u[:, dp[TRA]] += np.eye(3)
            rel_u[:, dc[TRA]] -= np.eye(3)
            rel_u[:, dc[ROT]] -= -_skew(pin)  # theta x pin = -[pin]x theta
            rel_t = np.zeros((3, ndof))
            rel_t[:, dp[ROT]] += np.eye(3)
            rel_t[:, dc[ROT]] -= np.eye(3)
            for row, stiff in (
                (e @ rel_u, b.radial),
                (tau @ rel_u, k_tan),
                (EZ @ rel_u, b.axial),
                (e @ rel_t, b.tilting),
                (tau @ rel_t, b.tilting),
            ):
                K += stiff * np.outer(row, row)
            sigma = {"L": 1.0, "R": -1.0, "C": 1.0}[side]
            t_dir = hand * tau
            for central, alpha, sgn, rw, k in (
                ("sun", a_sp, 1.0, geo.rw_sun, gs.meshes.sun_planet_stiffness),
                ("ring", a_rp, -1.0, geo.rw_ring, gs.meshes.ring_planet_stiffness),
            ):
                d = math.cos(alpha) * t_dir + sgn * math.sin(alpha) * e
                n = math.cos(beta_b) * d + sgn * sigma * math.sin(beta_b) * EZ
                p_a = rw * e  # lever point relative to the central gear's node centre
                p_b = p_a - a_c * e  # and to the planet's
                if gs.lever_arm == "base_tangent":  # each gear's own base-circle tangent point
                    p_a = p_a - (p_a @ d) * d
                    p_b = p_b - (p_b @ d) * d
                v = np.zeros(ndof)
                da, db = dofs(central, side), dofs(planet, side)
                v[da[TRA]] += n
                v[da[ROT]] += np.cross(p_a, n)
                v[db[TRA]] -= n
                v[db[ROT]] -= np.cross(p_b, n)
                rows.append(v)
                ks.append(k)
                normals.append(n)
                name = "sp" if central == "sun" else "rp"
                labels.append(f"{name}{i + 1}{side if double else ''}")
    V, kv = np.array(rows), np.array(ks)
    K_mesh = V.T @ (kv[:, None] * V)
    K += K_mesh
    position = {}
    for mem, side in node:
        centre = np.zeros(3)
        if kind(mem) == "planet":
            phi = geo.planet_angles[int(mem[6:]) - 1]
            centre = a_c * np.array([math.cos(phi), math.sin(phi), 0.0])
        position[(mem, side)] = centre + {"M": 0.0, "L": -half, "R": half, "C": 0.0}[side] * EZ
    return Reference(
        M=M,
        K=K,
        G=G,
        K_mesh=K_mesh,
        V=V,
        k=kv,
        normal=np.array(normals),
        labels=labels,
        node=node,
        position=position,
    )


def _skew(a):
    """Cross-product matrix: ``_skew(a) @ b == a x b``; shape (3, 3)."""
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def eigenvalues(M, K):
    """Sorted ``w^2`` of ``K Q = w^2 M Q`` and mass-normalised modes, numpy only.

    Returns
    -------
    w2 : ndarray, shape (dof,)
    Q : ndarray, shape (dof, dof)
        Columns mass-normalised, ``Q^T M Q = I``.
    """
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
    A = Li @ K @ Li.T
    w2, Y = np.linalg.eigh((A + A.T) / 2)
    return w2, Li.T @ Y


def state_eigenvalues(M, K, C):
    """Eigenvalues of ``[[0, I], [-M^-1 K, -M^-1 C]]``, shape (2 dof,)."""
    n = M.shape[0]
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]])
    return np.linalg.eigvals(A)
