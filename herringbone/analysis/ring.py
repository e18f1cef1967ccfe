"""Elastic-ring analyses: Craig-Bampton convergence, rim mode shapes, nodal diameters.

The elastic ring is a model-level feature (``ring.model = "elastic"``): modes, forced
response, Campbell and NTV run on it unchanged. This module adds what only the elastic ring
has: how many fixed-interface modes the reduction needs (a convergence report against the
full finite-element model) and the rim's deflection in each mode (recovered from the
reduced coordinates), with its nodal-diameter content. For equally spaced planets the
nodal diameters n of a mode's rim deflection follow its family (Parker and Wu 2008):
``n = 0 mod N`` rotational-axial, ``n = +-1 mod N`` translational-tilting, others planet.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from herringbone.analysis.modal import RIGID_RTOL, modes_of
from herringbone.config.io import parse_gear_set
from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError
from herringbone.model.assembly import Model, build_model
from herringbone.results.modal import ModalResult
from herringbone.results.ring import RimShapes, RingConvergence

DEFAULT_LIMITS_HZ = (5e3, 10e3, 20e3, 40e3)


def elastic_variant(gear_set: GearSet, **elastic) -> GearSet:
    """``gear_set`` with ``ring.model = "elastic"`` and ``[ring.elastic]`` fields replaced.

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> model = build_model(elastic_variant(load_gear_set("example:sondkar2012"), elements=24))
    >>> len(model.ring.node_names)  # 2 sides x 4 planets mesh nodes + 8 support nodes
    16
    >>> model.dofs.labels[-1].startswith("ring.cb")
    True
    """
    data = gear_set.model_dump()
    data["ring"]["model"] = "elastic"
    data["ring"]["elastic"].update(elastic)
    return parse_gear_set(data, "ring.elastic")


def _elastic_frequencies(model: Model) -> np.ndarray:
    w2 = scipy.linalg.eigh(model.K, model.M, eigvals_only=True)
    w2 = w2[w2 > RIGID_RTOL * max(float(w2.max()), 1.0)]
    return np.sqrt(w2) / (2 * np.pi)


def ring_convergence(
    gear_set: GearSet,
    limits_hz=DEFAULT_LIMITS_HZ,
    max_frequency_hz: float = 5000.0,
    progress=None,
) -> RingConvergence:
    """Craig-Bampton convergence: system frequencies at each mode limit against full FE.

    Parameters
    ----------
    gear_set : GearSet
        Its ``[ring.elastic]`` block is used (with ``ring.model`` set to elastic).
    limits_hz : sequence of float
        Fixed-interface mode limits to try, Hz.
    max_frequency_hz : float
        Compare the elastic system frequencies up to this, Hz.
    progress : callable, optional
        ``progress(done, total)`` after the full model and after each limit.

    Returns
    -------
    RingConvergence
        Per limit: retained modes, model DOFs, lowest mode left out and the largest relative
        frequency error below ``max_frequency_hz``.
    """
    limits = np.asarray(sorted(float(x) for x in limits_hz))
    if limits.size == 0 or not np.all(np.isfinite(limits)) or limits.min() <= 0:
        raise ConfigError("--limits", "need one or more positive, finite frequencies")
    if not np.isfinite(max_frequency_hz) or max_frequency_hz <= 0:
        raise ConfigError("--max-frequency", "must be a positive frequency")
    total = limits.size + 1
    full = build_model(elastic_variant(gear_set, reduction="none"))
    reference = _elastic_frequencies(full)
    if progress is not None:
        progress(1, total)
    n_ref = int(np.sum(reference <= max_frequency_hz))
    if n_ref == 0:
        raise ConfigError("--max-frequency", "no elastic mode of the full model lies below it")
    rows = []
    for limit in limits:
        try:
            variant = elastic_variant(gear_set, reduction="craig-bampton", mode_limit=limit)
        except ConfigError as exc:
            if exc.field != "ring.elastic.mode_limit":
                raise
            raise ConfigError("--limits", f"{limit:g} Hz: {exc.problem}") from None
        model = build_model(variant)
        f = _elastic_frequencies(model)[:n_ref]
        if f.size < n_ref:
            raise ConfigError(
                "--max-frequency",
                f"the {limit:g} Hz reduction has {f.size} elastic modes, fewer than the "
                f"{n_ref} of the full model below {max_frequency_hz:g} Hz: lower --max-frequency "
                "or raise --limits")
        error = np.abs(f / reference[:n_ref] - 1.0)
        red = model.ring.reduction
        rows.append((limit, red.n_modes, model.dofs.size, red.next_hz, float(error.max())))
        if progress is not None:
            progress(len(rows) + 1, total)
    ring = full.ring
    return RingConvergence.from_rows(
        rows,
        full_dof=full.dofs.size,
        reference_hz=reference[:n_ref],
        max_frequency_hz=max_frequency_hz,
        rim={"radius": ring.radius, "thickness": ring.thickness, "width": ring.width,
             "elements": ring.n_elements},
        gear_set=gear_set.name,
    )


def _polar(ring, q_full: np.ndarray) -> np.ndarray:
    """Radial, tangential, axial displacement of every FE node, shape (node, 3, mode)."""
    n = len(ring.nodes)
    u = q_full.reshape(n, 6, -1)[:, :3]
    a = np.array([p.angle for p in ring.nodes])
    radial = np.cos(a)[:, None] * u[:, 0] + np.sin(a)[:, None] * u[:, 1]
    tangential = -np.sin(a)[:, None] * u[:, 0] + np.cos(a)[:, None] * u[:, 1]
    return np.stack([radial, tangential, u[:, 2]], axis=1)


def rim_shapes(model: Model, modal: ModalResult | None = None, modes=None) -> RimShapes:
    """Rim deflection of modes of an elastic-ring model, recovered from the reduction.

    Parameters
    ----------
    modes : sequence of int, optional
        1-based mode numbers (default every mode).

    Returns
    -------
    RimShapes
        ``displacement`` (mode, plane, angle, component) with components radial,
        tangential, axial (m per unit modal coordinate, mass-normalised shapes), and the
        ``nodal_diameter`` energy fractions (mode, n) of the rims' deflection.
    """
    if model.ring is None:
        raise ConfigError("ring.model", "rim shapes need ring.model = 'elastic'")
    modal = modes_of(model, modal)
    numbers = modal.dataset["mode"].values if modes is None else np.asarray(modes, dtype=int)
    index = np.searchsorted(modal.dataset["mode"].values, numbers)
    q = modal.shapes[:, index][model.dofs.member("ring")]
    ring = model.ring
    disp = _polar(ring, ring.rim_displacement(q))  # (node, 3, mode)
    planes = tuple(dict.fromkeys(p.plane for p in ring.nodes))
    n_el = ring.n_elements
    per_plane = disp.reshape(len(planes), n_el, 3, -1)  # nodes are plane-major
    rims = [j for j, p in enumerate(planes) if p != "M"]
    spectrum = np.abs(np.fft.rfft(per_plane[rims], axis=1)) ** 2  # (rim, n, 3, mode)
    power = spectrum.sum(axis=(0, 2))  # (n, mode)
    total = power.sum(axis=0)
    fractions = power / np.where(total > 0, total, 1.0)
    angles = np.array([p.angle for p in ring.nodes[:n_el]])
    return RimShapes.from_arrays(
        mode=numbers,
        frequency_hz=modal.frequency_hz[index],
        family=modal.family[index],
        planes=planes,
        angles=angles,
        displacement=np.moveaxis(per_plane, -1, 0),
        nodal_fraction=fractions.T,
        radius=ring.radius,
        n_planets=model.gear_set.planets.count,
    )
