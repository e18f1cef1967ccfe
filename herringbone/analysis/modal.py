"""Natural modes: ``K Q = w^2 M Q``, rigid-body detection, families, mirror symmetry.

Degenerate eigenspaces are handled as subspaces. Where the model has cyclic symmetry
(equally spaced identical planets) each cluster of equal frequencies is split by the
family projectors of :mod:`herringbone.analysis.symmetry`, and where it is
mirror-symmetric by the parity projectors, so every returned shape lies in exactly
one family and parity. Without symmetry, a shape is classified by which central-member
DOFs it moves.
"""

from __future__ import annotations

import weakref

import numpy as np

from herringbone.analysis.strain_energy import component_labels, strain_energy
from herringbone.analysis.symmetry import family_projectors, parity_projectors
from herringbone.errors import ConfigError
from herringbone.model.assembly import Model
from herringbone.model.eigen import RIGID_RTOL  # noqa: F401  (re-export)
from herringbone.results.metadata import run_metadata
from herringbone.results.modal import ModalResult

# Eigenvalue spacing below which modes count as one degenerate cluster: relative 1e-11
# plus 1e4 x the round-off of a dense solve (eps x largest eigenvalue). Degenerate pairs
# of a symmetric model agree to round-off; weakly coupled planet-local modes of different
# families can come within ~1e-10 and are kept apart.
CLUSTER_RTOL = 1e-11
CLUSTER_ATOL_EPS = 1e4
# Relative content below which a set of DOFs counts as still (fallback classification).
STILL_RTOL = 1e-10
# Given modes belong to a model if ``|K q - w^2 M q| <= MODES_RTOL |K| |q|`` for every mode
# (round-off of the eigen solve: <= 2e-16 on the bundled examples; another gear set, 1e-6).
MODES_RTOL = 1e-10


def clusters(eigvals: np.ndarray, rtol: float = CLUSTER_RTOL) -> list[np.ndarray]:
    """Group sorted eigenvalues ``w^2`` into runs of values equal to round-off."""
    groups, start = [], 0
    atol = CLUSTER_ATOL_EPS * np.finfo(float).eps * max(float(np.max(np.abs(eigvals))), 1.0)
    for i in range(1, len(eigvals) + 1):
        if i == len(eigvals) or eigvals[i] - eigvals[i - 1] > rtol * abs(eigvals[i - 1]) + atol:
            groups.append(np.arange(start, i))
            start = i
    return groups


def _split(shapes, mass, projectors):
    """Re-basis an M-orthonormal cluster so each vector lies in one projector's range."""
    basis, names = [], []
    for name, proj in projectors.items():
        c = shapes.T @ mass @ proj @ shapes
        vals, vecs = np.linalg.eigh((c + c.T) / 2)
        keep = vals > 0.5
        basis.append(shapes @ vecs[:, keep])
        names += [name] * int(keep.sum())
    if len(names) != shapes.shape[1]:
        return None
    return np.hstack(basis), names


def _content_family(model: Model, shape: np.ndarray) -> str:
    """Family from which central-member DOFs move (used without cyclic symmetry)."""
    dofs = model.dofs
    central = ("sun", "ring", "carrier")
    axial = dofs.select(members=central, dofs=("z", "theta_z"))
    lateral = dofs.select(members=central, dofs=("x", "y", "theta_x", "theta_y"))
    total = np.sum(shape**2)
    a, b = np.sum(shape[axial] ** 2) / total, np.sum(shape[lateral] ** 2) / total
    if a < STILL_RTOL and b < STILL_RTOL:
        return "planet"
    if b < STILL_RTOL * max(a, 1.0):
        return "rotational-axial"
    if a < STILL_RTOL * max(b, 1.0):
        return "translational-tilting"
    return "mixed"


def _content_symmetry(model: Model, shape: np.ndarray) -> str:
    if model.gear_set.kind != "double-helical":
        return "none"
    p = model.V @ shape
    left, right = p[model.meshes.side == "L"], p[model.meshes.side == "R"]
    scale = max(np.abs(p).max(), 1e-300)
    if np.abs(left - right).max() < 1e-8 * scale:
        return "symmetric"
    if np.abs(left + right).max() < 1e-8 * scale:
        return "antisymmetric"
    return "none"


def modes_of(model: Model, modal: ModalResult | None = None) -> ModalResult:
    """``modal`` if given (checked to belong to ``model``), else ``modal_analysis(model)``."""
    if modal is None:
        return modal_analysis(model)
    if modal.shapes.shape[0] != model.dofs.size:
        raise ConfigError("modal", "the modal result belongs to a different model (DOF count)")
    checked = modal.__dict__.get("_checked_for")
    if checked is not None and checked.model() is model:
        return modal
    # Same DOF count is not the same model (another gear set, another stiffness): the
    # shapes must solve this model's eigenproblem, K q = w^2 M q, to round-off.
    q = modal.shapes
    omega = modal.dataset["omega"].values
    residual = np.abs(model.K @ q - (model.M @ q) * omega**2).max(axis=0)
    scale = np.abs(model.K).sum(axis=1).max() * np.abs(q).max(axis=0)
    if not (residual <= MODES_RTOL * scale).all():
        raise ConfigError(
            "modal", "the modal result belongs to a different model (its shapes do not solve "
            f"this model's K q = w^2 M q; worst relative residual "
            f"{float(np.max(residual / scale)):.1e})"
        )
    modal.__dict__["_checked_for"] = PerModel(model)
    return modal


class PerModel:
    """Something derived from one model, kept on a modal result: a weak reference to the model
    (so another model never reads it) and ``value``; dropped when the result is pickled or
    copied (rebuilt on use)."""

    __slots__ = ("model", "value")

    def __init__(self, model: Model, value=None):
        self.model, self.value = weakref.ref(model), value

    def __reduce__(self):
        return type(None), ()


def modal_analysis(model: Model) -> ModalResult:
    """Undamped natural modes of ``model``, classified, with strain-energy split.

    Returns
    -------
    ModalResult
        Frequencies (ascending), mass-normalised shapes ``Q^T M Q = I`` and per-mode
        family, symmetry, multiplicity and normalised strain energies.

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> from herringbone.model.assembly import build_model
    >>> modes = modal_analysis(build_model(load_gear_set("example:sondkar2012")))
    >>> modes.frequency_hz.size
    126
    """
    M = model.M
    basis = model.eigen  # the model's eigen-solution; re-based here inside clusters
    eigvals, shapes, rigid = basis.eigvals, basis.shapes.copy(), basis.rigid
    omega = basis.omega.copy()

    families = family_projectors(model)
    parities = parity_projectors(model)
    combined = None
    if families is not None or parities is not None:
        fam = families or {"": np.eye(model.dofs.size)}
        par = parities or {"": np.eye(model.dofs.size)}
        combined = {(f, s): pf @ ps for f, pf in fam.items() for s, ps in par.items()}

    family = np.empty(len(omega), dtype=object)
    symmetry = np.empty(len(omega), dtype=object)
    multiplicity = np.zeros(len(omega), dtype=int)
    for group in clusters(np.where(rigid, 0.0, eigvals)):
        multiplicity[group] = len(group)
        split = _split(shapes[:, group], M, combined) if combined is not None else None
        if split is not None:
            shapes[:, group], names = split
            for idx, (f, s) in zip(group, names, strict=True):
                family[idx] = f or _content_family(model, shapes[:, idx])
                symmetry[idx] = s or _content_symmetry(model, shapes[:, idx])
        else:
            for idx in group:
                family[idx] = _content_family(model, shapes[:, idx])
                symmetry[idx] = _content_symmetry(model, shapes[:, idx])
    family[rigid] = "rigid"
    # Fix the sign of each shape (largest component positive) so results are repeatable.
    pivot = np.argmax(np.abs(shapes), axis=0)
    shapes *= np.sign(shapes[pivot, np.arange(shapes.shape[1])])

    mesh_energy, comp_energy = strain_energy(model, shapes)
    result = ModalResult.from_arrays(
        model=model,
        omega=omega,
        shapes=shapes,
        family=family.astype(str),
        symmetry=symmetry.astype(str),
        multiplicity=multiplicity,
        rigid=rigid,
        mesh_energy=mesh_energy,
        component_labels=component_labels(model),
        component_energy=comp_energy,
    )
    result.dataset.attrs.update(run_metadata(
        model, analysis="natural modes", method="eigen (K q = w^2 M q)",
        speed="at rest (no gyroscopic terms)", damping="undamped",
    ))
    return result
