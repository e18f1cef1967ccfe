"""Supports (splines, bolts) of an elastic ring's rim: per-support stiffness and springs."""

from __future__ import annotations

import math

import numpy as np

from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError


def support_stiffness(gear_set: GearSet, n: int, radius: float) -> dict[str, float]:
    """Per-support stiffness: given, else derived so n rigid-rim supports add up to
    ``[ring.support]`` (radial K_r, axial K_a, tilting K_t, torsional K_z)."""
    s, rigid = gear_set.ring.elastic.supports, gear_set.ring.support
    tangential = s.tangential if s.tangential is not None else rigid.torsional / (n * radius**2)
    radial = s.radial if s.radial is not None else 2 * rigid.radial / n - tangential
    axial = s.axial if s.axial is not None else rigid.axial / n
    tilting = (
        s.tilting if s.tilting is not None else (rigid.tilting - n * axial * radius**2 / 2) / n
    )
    for name, value in (("radial", radial), ("tilting", tilting)):
        if value < 0:
            raise ConfigError(
                f"ring.elastic.supports.{name}",
                f"derived from [ring.support] it would be negative ({value:.3g}); give it",
            )
    return {"radial": radial, "tangential": tangential, "axial": axial, "tilting": tilting,
            "torsional": s.torsional}


def support_springs(nodes, support_nodes, stiffness, n_nodes) -> tuple:
    """Support springs ``(label, group, B, k)`` on full FE DOFs at ``support_nodes``, in each
    node's local radial / tangential / axial frame, one entry per direction group."""
    groups = {"translational": [], "axial": [], "tilting": [], "torsional": []}
    for k in support_nodes:
        a = nodes[k].angle
        e = np.array([math.cos(a), math.sin(a), 0.0])
        tau = np.array([-math.sin(a), math.cos(a), 0.0])
        z = np.array([0.0, 0.0, 1.0])
        zero = np.zeros(3)
        rows = (
            ("translational", np.concatenate([e, zero]), stiffness["radial"]),
            ("translational", np.concatenate([tau, zero]), stiffness["tangential"]),
            ("axial", np.concatenate([z, zero]), stiffness["axial"]),
            ("tilting", np.concatenate([zero, e]), stiffness["tilting"]),
            ("tilting", np.concatenate([zero, tau]), stiffness["tilting"]),
            ("torsional", np.concatenate([zero, z]), stiffness["torsional"]),
        )
        for group, local, k_value in rows:
            if k_value > 0:
                row = np.zeros(6 * n_nodes)
                row[6 * k : 6 * k + 6] = local
                groups[group].append((row, k_value))
    return tuple(
        (f"ring.support.{g}", g, np.array([r for r, _ in rows]), np.array([k for _, k in rows]))
        for g, rows in groups.items()
        if rows
    )
