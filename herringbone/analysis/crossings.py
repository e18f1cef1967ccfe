"""Crossings of tracked Campbell branches with straight order lines ``f = c * speed``."""

from __future__ import annotations

import numpy as np


def find_crossings(speed_rpm, frequency_hz, mesh_hz_per_rpm: float, orders) -> list[dict]:
    """Crossings of branch curves with the mesh-order lines ``f = l * mesh_hz_per_rpm * n``.

    Parameters
    ----------
    speed_rpm : ndarray, shape (speed,)
    frequency_hz : ndarray, shape (speed, branch)
    mesh_hz_per_rpm : float
        Mesh frequency per input rpm, Hz/rpm.
    orders : sequence of int

    Returns
    -------
    list of dict
        ``speed_rpm``, ``frequency_hz``, ``order``, ``branch`` (column index), sorted by
        speed; a branch point lying exactly on a line counts once.
    """
    out = []
    n = np.asarray(speed_rpm, dtype=float)
    f = np.asarray(frequency_hz, dtype=float)
    for order in orders:
        diff = f - (order * mesh_hz_per_rpm * n)[:, None]
        d0, d1 = diff[:-1], diff[1:]
        steps, branches = np.nonzero((d0 == 0) | (d0 * d1 < 0))  # (speed step, branch)
        a, b = d0[steps, branches], d1[steps, branches]
        t = np.where(a == 0, 0.0, a / np.where(a == 0, 1.0, a - b))
        speeds = n[steps] + t * (n[steps + 1] - n[steps])
        if n.size > 1:  # a branch ending exactly on the line
            last = np.flatnonzero(diff[-1] == 0)
            speeds = np.concatenate([speeds, np.full(last.size, n[-1])])
            branches = np.concatenate([branches, last])
        out += [
            {
                "speed_rpm": float(speed),
                "frequency_hz": float(order * mesh_hz_per_rpm * float(speed)),
                "order": int(order),
                "branch": int(branch),
            }
            for speed, branch in zip(speeds, branches, strict=True)
        ]
    return sorted(out, key=lambda c: (c["speed_rpm"], c["order"], c["branch"]))
