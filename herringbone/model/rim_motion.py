"""Eulerian terms of a turning elastic rim: the rim material flowing past frame-fixed nodes.

The rim's finite-element nodes stay at fixed angles of the model's frame (space-fixed for a
held carrier, carrier-fixed for a turning one), where the meshes are. The rim material moves
past them: at the ring's speed ``W_r`` in the space frame, at ``W_r - W_c`` in the carrier
frame. The free rim is cyclically symmetric, so its nodal field has an exact rotation
generator ``L`` (:func:`rim_generator`): ``exp(a L)`` turns the field by the angle ``a``
(moves the pattern round the rim and turns its vectors), ``L = log(P) / dtheta`` for the
one-element shift ``P`` on the principal branch (nodal diameters ``|n| < n_e / 2``; the
Nyquist diameter, which a rim of ``n_e`` elements cannot resolve, gets 0). ``L`` is real,
skew-symmetric and commutes with the rim's ``M`` and ``K`` (it is a function of ``P``).

In the ring's own (material) frame, turning at ``W_r``, the rim is an ordinary rotating
structure with the gyroscopic matrix ``W_r G_r`` (:func:`rim_spin`: the Coriolis forces of
its translations and the gyroscopic moments of its spinning sections). Writing the material
field as the frame field turned back, ``u_m = exp(-s t L) u`` with ``s`` the material's speed
relative to the frame, gives

    M u'' + (W_r G_r - 2 s M L) u' + (K + s^2 M L^2 - s W_r G_r L + O(W_r^2)) u = F,

so the space-frame (held carrier) gyroscopic matrix per unit ring speed is
``G_e = G_r - 2 M L`` and the carrier frame adds, per the substitution of every other member
with ``L`` in place of the node generator, ``2 W_c M L`` and ``W_c^2 M L^2 + W_r W_c G_e L``.
Terms in ``W_r^2`` alone (centrifugal softening and hoop prestress of a spinning rim) are left
out, as the stationary-carrier model has no speed-squared stiffness. For a rigid rim the
terms reduce to the rigid ring's (``L`` acts on rigid motions as the node generator ``J``,
``G_e`` on the rigid tilt as ``J_p [[0, 1], [-1, 0]]``).

Supports fixed in the ground turn relative to a turning carrier's frame: they are replaced by
their average over the rim's rotations, ``K_avg = (1 / n_e) sum_k P^-k K_s P^k``
(:func:`averaged_supports`), exact for an axisymmetric foundation; the support-pass ripple at
``n_s W_c`` is left out (:func:`support_ripple` gives its size).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse

from herringbone.model.ring_fe import RimNode, Section, frame_transform

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)
_Z = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # z x (.)


def _rot6(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.kron(np.eye(2), np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def shape_functions(xi: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Translation and section-rotation interpolation of a frame element at ``s = xi L``.

    Returns
    -------
    n_u, n_r : ndarray, shape (3, 12) each
        Local ``(u, v, w)`` and ``(rx, ry, rz)`` from the local DOFs of
        :mod:`herringbone.model.ring_fe` (axial and torsion linear; ``v`` with ``rz = v'``
        and ``w`` with ``ry = -w'`` cubic Hermite).
    """
    lin = np.array([1.0 - xi, xi])
    h = np.array([1 - 3 * xi**2 + 2 * xi**3, length * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3, length * (-(xi**2) + xi**3)])
    dh = np.array([-6 * xi + 6 * xi**2, length * (1 - 4 * xi + 3 * xi**2),
                   6 * xi - 6 * xi**2, length * (-2 * xi + 3 * xi**2)]) / length
    flip = np.array([1.0, -1.0, 1.0, -1.0])
    n_u, n_r = np.zeros((3, 12)), np.zeros((3, 12))
    n_u[0, [0, 6]] = lin
    n_u[1, [1, 5, 7, 11]] = h
    n_u[2, [2, 4, 8, 10]] = h * flip
    n_r[0, [3, 9]] = lin
    n_r[1, [2, 4, 8, 10]] = -dh * flip
    n_r[2, [1, 5, 7, 11]] = dh
    return n_u, n_r


def frame_spin(length: float, section: Section, rho: float, e1, e3) -> np.ndarray:
    """Gyroscopic matrix (12, 12), global DOFs, of a frame element spinning about +z at unit
    speed, in its own (co-rotating) frame.

    Translations: the Coriolis ``2 rho A int N^T Z N``; sections (inertia
    ``rho diag(i2 + i3, i2, i3)`` per length): ``I Z + Z I - [I z]x`` on their rotation
    (the last term the precession of the section's own spin momentum), ``Z = [z]x``.
    """
    t = frame_transform(e1, e3)
    lam = t[:3, :3]
    z_loc = lam @ _Z @ lam.T
    rho = rho * section.mass_factor
    inertia = rho * np.diag([section.i2 + section.i3, section.i2, section.i3])
    rot = inertia @ z_loc + z_loc @ inertia - _skew(inertia @ lam[:, 2])
    g = np.zeros((12, 12))
    for x, w in zip(_GAUSS_X, _GAUSS_W, strict=True):
        n_u, n_r = shape_functions((x + 1) / 2, length)
        g += (w * length / 2) * (2 * rho * section.area * n_u.T @ z_loc @ n_u
                                 + n_r.T @ rot @ n_r)
    return t.T @ g @ t


def rim_spin(n_nodes: int, frames, rho: float) -> scipy.sparse.csr_matrix:
    """Material-frame gyroscopic matrix ``G_r`` per unit ring speed of ``frames``
    (``(node_a, node_b, e1, e3, L, Section)``, as :func:`herringbone.model.ring_fe.assemble_frames`
    takes them), sparse, shape (6 n_nodes, 6 n_nodes)."""
    rows, cols, vals = [], [], []
    for a, b, e1, e3, length, section in frames:
        idx = np.concatenate([np.arange(6 * a, 6 * a + 6), np.arange(6 * b, 6 * b + 6)])
        r, c = np.meshgrid(idx, idx, indexing="ij")
        rows.append(r.ravel())
        cols.append(c.ravel())
        vals.append(frame_spin(length, section, rho, e1, e3).ravel())
    n = 6 * n_nodes
    return scipy.sparse.coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    ).tocsr()


def spectral_derivative(n: int) -> np.ndarray:
    """``d/dtheta`` on ``n`` equally spaced periodic samples, (n, n), real skew; harmonics
    ``|k| < n / 2`` exactly, the Nyquist harmonic (even ``n``) sent to 0."""
    k = np.fft.fftfreq(n, 1.0 / n)
    if n % 2 == 0:
        k[n // 2] = 0.0
    d = np.real(np.fft.ifft(1j * k[:, None] * np.fft.fft(np.eye(n), axis=0), axis=0))
    return 0.5 * (d - d.T)


def rim_generator(nodes: tuple[RimNode, ...], n_elements: int) -> np.ndarray:
    """Rotation generator ``L`` of the rim's nodal field, (6 n_nodes, 6 n_nodes), real skew.

    In each node's local polar frame the one-element turn is a pure shift of the nodes, so
    ``L = B (-D x I6) B^T`` per plane, ``B`` the nodes' polar-to-global turns and ``D`` the
    spectral derivative round the rim (:func:`spectral_derivative`, step ``2 pi / n_e``).
    """
    n = len(nodes)
    out = np.zeros((6 * n, 6 * n))
    d = spectral_derivative(n_elements)
    planes: dict[str, list[int]] = {}
    for j, p in enumerate(nodes):
        planes.setdefault(p.plane, [None] * n_elements)[p.index] = j
    for members in planes.values():
        turns = np.stack([_rot6(nodes[j].angle) for j in members])  # (n_e, 6, 6)
        blocks = -d[:, :, None, None] * np.einsum("aij,bkj->abik", turns, turns)
        dofs = (6 * np.asarray(members)[:, None] + np.arange(6)).ravel()
        out[np.ix_(dofs, dofs)] = blocks.transpose(0, 2, 1, 3).reshape(dofs.size, dofs.size)
    return 0.5 * (out - out.T)


def shift_operator(nodes: tuple[RimNode, ...], n_elements: int, steps: int = 1):
    """The rim field turned by ``steps`` elements (node k -> k + steps, vectors turned),
    sparse orthogonal, (6 n_nodes, 6 n_nodes)."""
    n = len(nodes)
    index = {(p.plane, p.index): j for j, p in enumerate(nodes)}
    dst = [index[(p.plane, (p.index + steps) % n_elements)] for p in nodes]
    perm = scipy.sparse.csr_matrix((np.ones(n), (dst, np.arange(n))), shape=(n, n))
    return scipy.sparse.kron(perm, _rot6(2 * np.pi * steps / n_elements)).tocsr()


def averaged_supports(supports: tuple, nodes: tuple[RimNode, ...], n_elements: int) -> tuple:
    """Supports ``(label, group, B, k)`` averaged over the rim's ``n_elements`` turns: rows
    ``B P^j`` with stiffness ``k / n_e`` for every turn ``j`` (``K_avg = mean P^-j K P^j``)."""
    out = []
    shifts = [shift_operator(nodes, n_elements, j) for j in range(n_elements)]
    for label, group, b, k in supports:
        rows = np.vstack([(p.T @ b.T).T for p in shifts])
        out.append((label, group, rows, np.tile(k, n_elements) / n_elements))
    return tuple(out)


def support_matrix(supports: tuple, n_dofs: int) -> np.ndarray:
    """Stiffness ``sum B^T diag(k) B`` of supports ``(label, group, B, k)``, dense, shape
    (n_dofs, n_dofs); zero when there are none (every support stiffness given as 0)."""
    out = np.zeros((n_dofs, n_dofs))
    for _, _, b, k in supports:
        out += b.T @ (k[:, None] * b)
    return out


def support_ripple(supports: tuple, nodes: tuple[RimNode, ...], n_elements: int) -> float:
    """Size of the support-pass ripple a turning carrier's frame sees:
    ``||K_s - K_avg||_F / ||K_avg||_F`` over the full rim DOFs (0 for an axisymmetric
    foundation, and for a rim without supports)."""
    n = 6 * len(nodes)
    k_s = support_matrix(supports, n)
    k_avg = support_matrix(averaged_supports(supports, nodes, n_elements), n)
    scale = np.linalg.norm(k_avg)
    return float(np.linalg.norm(k_s - k_avg) / scale) if scale > 0 else 0.0
