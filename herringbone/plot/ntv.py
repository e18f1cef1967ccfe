"""Figures of the nonlinear time-varying response (like Sondkar 2012 Figs. 4.1-4.8).

Figures only: every function takes results objects and returns a matplotlib Figure.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from herringbone.plot.response import mesh_name as _mesh_name
from herringbone.plot.response import plot_sweep as sweep
from herringbone.plot.style import figure
from herringbone.results.labels import mesh_for


def plot_sweep(results: Mapping[str, object], quantity: str = "force_max",
               meshes=("sp1L", "rp1L"), title: str | None = None):
    """One panel per mesh: ``quantity`` against mesh frequency for each labelled result.

    :func:`herringbone.plot.response.plot_sweep` with the dissertation's NTV panels (left
    sp1L and rp1L, Figs. 4.2, 4.5-4.8); separation is marked with crosses.

    Parameters
    ----------
    results : mapping of label to NtvResult or ResponseResult
    quantity : {"force_max", "force_rms", "dynamic_factor"}
    meshes : sequence of str
        Mesh labels, one panel each (default: sp1L and rp1L, as in the dissertation).
    """
    return sweep(results, quantity, panels=list(meshes), title=title, label_peaks=False)


def plot_time_history(result, mesh_frequency_hz: float, mesh: str = "sp1L", cycles: int = 4,
                      max_order: int = 5):
    """Steady-state mesh force over ``cycles`` mesh periods and its spectrum (Figs. 4.3-4.4).

    Separation (zero force) shows as flat segments at 0 N. The spectrum shows orders
    1..``max_order``; the mean (order 0) is given in the panel title.
    """
    frequency, cycle, force = result.time_history(mesh_frequency_hz, mesh)
    ds = result.dataset
    i = int(np.argmin(np.abs(ds["mesh_frequency"].values - frequency)))
    spec = ds["spectrum"].isel(mesh_frequency=i).sel(mesh=mesh_for(ds["mesh"].values, mesh))
    fig, (ax1, ax2) = figure(2, 1, figsize=(7.0, 5.2))
    t = np.concatenate([cycle + c for c in range(cycles)] + [[cycles]])
    ax1.plot(t, np.concatenate([np.tile(force, cycles), force[:1]]), lw=1.2)
    ax1.set_xlabel("mesh cycles")
    ax1.set_ylabel("mesh force (N)")
    name = _mesh_name(mesh, ds["mesh"].values)
    ax1.set_title(f"{name} at {frequency:g} Hz, model {ds.attrs.get('mesh_model')} "
                  f"({ds.attrs.get('method')})", fontsize=9, loc="left")
    ax1.grid(alpha=0.3)
    orders = spec["order"].values
    keep = (orders >= 1) & (orders <= max_order)
    ax2.bar(orders[keep], spec.values[keep], width=0.15)
    ax2.set_xlim(0, max_order + 0.5)
    ax2.set_title(f"spectrum (mean, order 0: {float(spec.values[0]):.0f} N, not drawn)",
                  fontsize=9, loc="left")
    ax2.set_xlabel("mesh order")
    ax2.set_ylabel("amplitude (N)")
    ax2.grid(alpha=0.3)
    return fig
