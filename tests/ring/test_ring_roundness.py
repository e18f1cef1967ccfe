"""Rim out-of-roundness on the elastic ring (errors.ring_roundness): the deviated rim's shape,
its installed shape in the supports (closed form of a ring on an elastic foundation) and the
mesh errors it makes."""

from __future__ import annotations

import numpy as np
import pytest
from ring_helpers import derive

from herringbone.config import load_gear_set
from herringbone.model.assembly import build_model
from herringbone.model.rim_roundness import installed_roundness, rim_deviation

A, PHASE = 1e-5, 0.3


@pytest.fixture(scope="module")
def foundation():
    """Single-helical thin rim with radial-only supports at every node (an axisymmetric
    foundation, so the average is exact)."""
    gs = load_gear_set("example:sondkar2012_thin_ring")
    return derive(gs, kind="single-helical", **{
        f"ring.elastic.supports.{name}": 0.0
        for name in ("tangential", "axial", "tilting", "torsional")
    } | {"ring.elastic.supports.count": 48})


def _radial(ring, z, j=0):
    node = ring.nodes[ring.interface[j]]
    e_r = np.array([np.cos(node.angle), np.sin(node.angle), 0.0])
    return node, e_r @ z[6 * j : 6 * j + 3]


def test_deviated_rim_turns_with_its_slope(foundation):
    """The free deviation w = a cos(k theta + phase): node rotations those of the smooth
    curve, theta_z = -w' / R, no out-of-plane rotation (condensed on the free rim)."""
    ring = build_model(derive(foundation, **{"ring.elastic.supports.radial": 1e6})).ring
    for k in (2, 3, 4):
        d = rim_deviation(ring, k, A, PHASE)
        for j in (0, 7, 20):
            w = A * np.exp(1j * (k * ring.nodes[j].angle + PHASE))
            assert abs(d[6 * j + 5] - (-1j * k * w / ring.radius)) < 0.01 * k * A / ring.radius
            assert np.abs(d[6 * j + 3 : 6 * j + 5]).max() < 1e-6 * k * A / ring.radius


def test_installed_shape_matches_ring_on_elastic_foundation(foundation):
    """Bolted into a radial foundation k_f = n k_r / (2 pi R) the k-th deviation keeps the
    fraction K_b / (K_b + k_f), K_b = E I (k^2 - 1)^2 / R^4 (inextensional ring); within 1 %
    (thin-ring theory ~(t/R)^2 and the 48-gon)."""
    for k_r in (1e6, 1e8):
        gs = derive(foundation, **{"ring.elastic.supports.radial": k_r})
        ring = build_model(gs).ring
        e_i = gs.material.youngs_modulus * ring.width * ring.thickness**3 / 12
        k_f = 48 * k_r / (2 * np.pi * ring.radius)
        for k in (2, 3, 4):
            node, radial = _radial(ring, installed_roundness(ring, k, A, PHASE))
            ratio = radial / (A * np.exp(1j * (k * node.angle + PHASE)))
            k_b = e_i * (k**2 - 1) ** 2 / ring.radius**4
            assert abs(ratio.imag) < 1e-6
            assert ratio.real == pytest.approx(k_b / (k_b + k_f), rel=0.01)


def test_roundness_error_on_elastic_ring(foundation):
    """The mesh errors: order k Z_s / Z_r of the sun turn, on the ring meshes only; on a soft
    foundation each is -v . d of the smooth deviated rim at the mesh node (radial
    a cos(k psi + phase), theta_z = -w' / R through the tooth lever), within 1 %."""
    from herringbone.config.errors import Errors
    from herringbone.model.errors import error_harmonics

    k = 3
    errors = Errors.model_validate({"ring_roundness": [{"order": k, "amplitude": A,
                                                        "phase": PHASE}]})
    model = build_model(derive(foundation, **{"ring.elastic.supports.radial": 100.0}))
    h = error_harmonics(model, errors)
    assert h.source == ("ring_roundness 3",)
    zs, zr = model.gear_set.sun.teeth, model.gear_set.ring.teeth
    assert h.order[0] == pytest.approx(k * zs / zr)
    rp = model.meshes.select(kind="rp")
    assert not np.any(h.amplitude[0][~rp])
    ring = model.ring
    for j in np.flatnonzero(rp):
        node = ring.nodes[ring.mesh_nodes[(int(model.meshes.planet[j]), "")]]
        w = A * np.exp(1j * (k * node.angle + PHASE))
        q = np.zeros(model.dofs.size, dtype=complex)
        dofs = model.dofs.node("ring", node.name)
        q[dofs[:3]] = w * np.array([np.cos(node.angle), np.sin(node.angle), 0.0])
        q[dofs[5]] = -1j * k * w / ring.radius
        assert abs(h.amplitude[0][j] + model.V[j] @ q) < 0.01 * abs(model.V[j] @ q)
