"""Static planet-bearing and support loads under the operating torque, and the exact peak.

The static solution is ``(K + M R R^T M) q_s = F_s`` (the deflated static stiffness, so a set
with a rigid-body gear-train rotation has the elastic, M-orthogonal solution), with ``F_s`` the
input torque and the output member's reaction (:func:`herringbone.analysis.ntv.operator.
static_torque`); its sense is the one that compresses the meshes (``mean(V q_s) > 0``). The
element loads are the stacked spring forces ``diag(k) B q_s``. Manufacturing errors are not
included here (the NTV static solution includes the non-turning ones).
"""

from __future__ import annotations

import numpy as np

from herringbone.errors import ConfigError
from herringbone.results.response import periodic_extremes

STATIC_ROUND_OFF = 1e-9  # static loads below this fraction of the largest are round-off


def static_element_forces(model, rows: np.ndarray, torque: float | None = None):
    """Static spring forces ``rows @ q_s`` (row,), or None where no static solution exists.

    Parameters
    ----------
    model : Model
    rows : ndarray, shape (row, dof)
        Stacked ``diag(k) B`` (:meth:`Model.element_operator`).
    torque : float, optional
        Input torque, N m (default ``operating.input_torque``).
    """
    from herringbone.analysis.ntv.operator import rigid_modes, static_torque

    used = model.gear_set.operating.input_torque if torque is None else float(torque)
    if not np.isfinite(used):
        return None
    cache = model.__dict__.setdefault("_static_solutions", {})  # one solve per torque
    if used not in cache:
        rigid = rigid_modes(model)
        try:
            force = static_torque(model, used, rigid)
        except ConfigError:  # more free rigid-body motions than the output can balance
            cache[used] = None
        else:
            q_s = np.linalg.solve(model.deflated_stiffness(rigid), force)
            if np.mean(model.V @ q_s) < 0:  # the torque sense that loads the flanks V
                q_s = -q_s
            cache[used] = q_s
    return None if cache[used] is None else rows @ cache[used]


def periodic_element_forces(harmonics_rows: np.ndarray, harmonics: np.ndarray, static=None):
    """Dynamic amplitude and exact peak of ``g_s + Re sum_l G_l exp(i l tau)`` per row.

    Parameters
    ----------
    harmonics_rows : ndarray of complex, shape (mesh_frequency, harmonic, row)
    harmonics : ndarray of int, shape (harmonic,)
    static : ndarray, shape (row,), optional

    Returns
    -------
    dynamic, peak : ndarray, shape (mesh_frequency, row); ``peak`` None without ``static``.

    Notes
    -----
    Rows whose static load is round-off (below :data:`STATIC_ROUND_OFF` of the largest, e.g.
    radial bearing loads zero by symmetry) get ``|g_s| + dynamic`` (equal to the peak within
    that round-off) instead of a second periodic maximum: about a third of the rows of the
    example need one.
    """
    dynamic = periodic_extremes(harmonics_rows, harmonics, axis=1)
    if static is None:
        return dynamic, None
    static = np.asarray(static, dtype=float)
    peak = np.abs(static) + dynamic
    loaded = np.flatnonzero(np.abs(static) > STATIC_ROUND_OFF * np.abs(static).max(initial=0))
    if loaded.size:
        n = harmonics_rows.shape[0]
        mean = np.broadcast_to(static[loaded].astype(complex), (n, 1, loaded.size))
        both = np.concatenate([mean, harmonics_rows[:, :, loaded]], axis=1)
        peak[:, loaded] = periodic_extremes(both, np.concatenate([[0], harmonics]), axis=1)
    return dynamic, peak
