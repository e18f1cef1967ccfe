"""Star against planetary arrangement: Campbell diagrams and forced responses side by side."""

from __future__ import annotations

import numpy as np

from herringbone.plot.campbell import plot_campbell
from herringbone.plot.response import along_frequency
from herringbone.plot.style import figure
from herringbone.results.labels import mesh_for


def plot_campbell_pair(star, planetary, max_frequency_hz: float | None = None):
    """Two Campbell diagrams (:class:`CampbellResult`) on one row; returns the Figure."""
    fig, axes = figure(1, 2, figsize=(13, 5.2), sharey=True)
    for ax, result, name in zip(axes, (star, planetary), ("star (carrier held)",
                                                          "planetary (ring held)"), strict=True):
        plot_campbell(result, ax=ax, max_frequency_hz=max_frequency_hz)
        ax.set_title(f"{name}: {result.dataset.attrs.get('gear_set', '')}", fontsize=9)
    return fig


def plot_response_pair(star, planetary, meshes=("sp1L", "rp1L")):
    """Maximum dynamic mesh force of two responses (:class:`ResponseResult`) per mesh panel."""
    fig, axes = figure(len(meshes), 1, figsize=(8, 3.2 * len(meshes)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, mesh in zip(axes, meshes, strict=True):
        for result, style, label in ((star, "-", "star"), (planetary, "--", "planetary")):
            ds = along_frequency(result.dataset)
            curve = ds["force_max"].sel(mesh=mesh_for(ds["mesh"].values, mesh)).values
            ax.plot(ds["mesh_frequency"].values, curve, style, lw=1.0,
                    label=f"{label} ({ds.attrs.get('gear_set', '')})")
        ax.set(ylabel=f"max dynamic force {mesh} (N)")
        ax.legend(fontsize=8)
    axes[-1].set(xlabel="mesh frequency (Hz)")
    return fig
