"""Forced-response figures: maximum dynamic mesh force / dynamic factor against mesh frequency.

Figures only: they read :class:`~herringbone.results.response.ResponseResult` datasets
(any analysis with the shared layout) and compute no physics. A curve is the maximum over
the planets of one mesh kind and side (all planets coincide when they are equally spaced
and the stagger is 0 or 180 deg); resonance peaks are labelled ``l=1, 1259 Hz SP``.
"""

from __future__ import annotations

import numpy as np

from herringbone.plot.labels import place_labels
from herringbone.plot.style import figure
from herringbone.results.labels import mesh_for

QUANTITIES = {
    "force_max": ("max dynamic mesh force (N)", 1.0),
    "dynamic_factor": ("dynamic factor K_D", 1.0),
    "force_rms": ("RMS dynamic mesh force (N)", 1.0),
}
KIND_NAMES = {"sp": "sun-planet", "rp": "ring-planet"}
SIDE_NAMES = {"L": "left", "R": "right", "": ""}


def along_frequency(ds):
    """``ds`` in order of increasing mesh frequency (a sweep may be given in any order; its
    curves are drawn along frequency, not in the given order)."""
    if (np.diff(ds["mesh_frequency"].values) < 0).any():
        return ds.sortby("mesh_frequency")
    return ds


def mesh_curve(ds, quantity: str, kind: str, side: str) -> np.ndarray:
    """Max over planets of ``quantity`` on the meshes of ``kind`` and ``side``, (frequency,)."""
    mask = (ds["kind"].values == kind) & (ds["side"].values == side)
    if not mask.any():
        raise ValueError(f"no {kind} meshes on side {side!r}")
    return ds[quantity].values[:, mask].max(axis=1)


def mesh_name(mesh: str, labels=None) -> str:
    """``sp1L`` -> ``sp1L (left sun-planet 1)``: the label every table uses, then words.

    With the dataset's mesh ``labels``, a side default names the mesh of a single-sided set
    (``sp1L`` -> ``sp1 (sun-planet 1)``: no left or right where there is one side).
    """
    if labels is not None:
        mesh = mesh_for(labels, mesh)
    kind = "sun-planet" if mesh.startswith("sp") else "ring-planet"
    side = {"L": "left ", "R": "right "}.get(mesh[-1], "")
    number = mesh[2:-1] if side else mesh[2:]
    return f"{mesh} ({side}{kind} {number})"


def _panel_curve(ds, quantity: str, panel) -> np.ndarray:
    """The curve of one panel: a mesh label, or the max over planets of (kind, side)."""
    if isinstance(panel, str):
        return ds[quantity].sel(mesh=mesh_for(ds["mesh"].values, panel)).values
    return mesh_curve(ds, quantity, *panel)


def _panel_peaks(ds, panel) -> list[dict]:
    if isinstance(panel, str):
        from herringbone.results.peaks import peak_records, summarize

        mesh = mesh_for(ds["mesh"].values, panel)
        return [p for p in summarize(peak_records(ds)) if mesh in p.get("meshes", [])]
    return _peaks_on(ds, *panel)


def _peaks_on(ds, kind: str, side: str) -> list[dict]:
    from herringbone.results.peaks import peak_records, summarize

    peaks = summarize(peak_records(ds))
    kinds = ds["kind"].values
    sides = ds["side"].values
    labels = list(ds["mesh"].values)
    out = []
    for p in peaks:
        idx = [labels.index(m) for m in p["meshes"] if m in labels]
        if any(kinds[i] == kind and sides[i] == side for i in idx):
            out.append(p)
    return out


def _as_cases(results) -> dict:
    if hasattr(results, "dataset"):
        return {results.dataset.attrs.get("gear_set", "response"): results}
    return dict(results)


def plot_sweep(
    results,
    quantity: str = "force_max",
    panels=None,
    title: str | None = None,
    label_peaks: bool = True,
    peak_label_min: float = 0.05,
):
    """Curves of several cases overlaid, one panel per (kind, side).

    Parameters
    ----------
    results : ResponseResult or dict of str to ResponseResult
        Cases to overlay (legend labels are the keys).
    quantity : {"force_max", "dynamic_factor", "force_rms"}
    panels : list of (kind, side) or of mesh labels, optional
        A (kind, side) panel draws the maximum over the planets; a mesh label (``"sp1L"``)
        that mesh. Default ``[("sp", "L"), ("rp", "L")]`` (side ``""`` for single-sided sets).
    label_peaks : bool
        Annotate the resonance peaks stored in each dataset (its ``peak`` dimension).
    peak_label_min : float
        Label only peaks at least this fraction of the panel's largest value (above 1 for
        dynamic factors), so small bumps do not clutter the figure.

    Notes
    -----
    The one sweep figure of the package (LTI, gyroscopic and NTV results alike); points where
    a mesh loses contact (an NTV ``separation`` variable) are marked with crosses, NTV points
    whose ``regime`` is flagged (unstable or under-resolved, not periodic) with red circles.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {', '.join(QUANTITIES)}")
    cases = _as_cases(results)
    first = next(iter(cases.values())).dataset
    side0 = str(first["side"].values[0])
    panels = list(panels) if panels is not None else [("sp", side0), ("rp", side0)]
    fig, axes = figure(len(panels), 1, figsize=(9, 3.2 * len(panels)), sharex=True, squeeze=False)
    ylabel = QUANTITIES[quantity][0]
    offset = 1.0 if quantity == "dynamic_factor" else 0.0
    pending = []
    for ax, panel in zip(axes[:, 0], panels, strict=True):
        top = 0.0
        curves = []
        for name, result in cases.items():
            ds = along_frequency(result.dataset)
            y = _panel_curve(ds, quantity, panel)
            f = ds["mesh_frequency"].values
            (line,) = ax.plot(f, y, lw=1.2, label=name)
            curves.append((ds, y, line.get_color()))
            top = max(top, float(np.nanmax(y)))
            if "separation" in ds:
                sep = _separated(ds, panel)
                if sep.any():
                    ax.plot(f[sep], y[sep], "x", ms=4, color=line.get_color())
            if "regime" in ds:  # NTV points flagged unresolved / not periodic
                bad = np.isin(ds["regime"].values.astype(str),
                              ("unresolved", "subharmonic", "non-periodic"))
                if bad.any():
                    ax.plot(f[bad], y[bad], "o", ms=7, mfc="none", color="C3")
        if label_peaks:
            marks = []
            for ds, y, colour in curves:
                f = ds["mesh_frequency"].values
                for p in _panel_peaks(ds, panel):
                    i = int(np.argmin(np.abs(f - p["mesh_frequency_hz"])))
                    if y[i] - offset < peak_label_min * (top - offset):
                        continue
                    marks.append((f[i], y[i], p["label"], colour))
            pending.append((ax, marks))
        ax.set_ylim(offset if quantity == "dynamic_factor" else 0, offset + 1.6 * (top - offset))
        if isinstance(panel, str):
            ax.set_title(f"{mesh_name(panel, curves[0][0]['mesh'].values)} mesh", fontsize=10)
        else:
            kind, side = panel
            where = " ".join(s for s in (SIDE_NAMES[side], KIND_NAMES[kind]) if s)
            ax.set_title(f"{where} meshes (max over planets)", fontsize=10)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if len(cases) > 1:
            ax.legend(fontsize=8, loc="upper left")
    axes[-1, 0].set_xlabel("mesh frequency (Hz)")
    if title:
        fig.suptitle(title)
    _label(fig, pending)
    return fig


def _label(fig, pending) -> None:
    """Place peak labels once the layout is final (display coordinates), then freeze it."""
    if not any(marks for _, marks in pending):
        return
    fig.canvas.draw()
    fig.set_layout_engine("none")
    key = []
    for ax, marks in pending:
        if marks:
            x, y, texts, colours = zip(*marks, strict=True)
            key += place_labels(ax, x, y, texts, colours, first_number=len(key) + 1)[1]
    if key:  # below the figure; bbox_inches="tight" keeps it on the page
        fig.text(0.01, 0.0, "peaks: " + "; ".join(key), fontsize=7, va="top", ha="left",
                 wrap=True)


def _separated(ds, panel) -> np.ndarray:
    sep = ds["separation"].values.astype(bool)
    if isinstance(panel, str):
        return sep[:, list(ds["mesh"].values).index(mesh_for(ds["mesh"].values, panel))]
    kind, side = panel
    mask = (ds["kind"].values == kind) & (ds["side"].values == side)
    return sep[:, mask].any(axis=1)


def plot_response(result, title: str | None = None):
    """One result: force and dynamic factor, sun-planet and ring-planet, left and right.

    Returns
    -------
    matplotlib.figure.Figure
        2 x 2 panels (rows: max force, dynamic factor; columns: sp, rp); right-side meshes
        dashed when the set is double-helical.
    """
    ds = along_frequency(result.dataset)
    sides = list(dict.fromkeys(str(s) for s in ds["side"].values))
    fig, axes = figure(2, 2, figsize=(12, 6.5), sharex=True)
    f = ds["mesh_frequency"].values
    pending = []
    for col, kind in enumerate(("sp", "rp")):
        for row, quantity in enumerate(("force_max", "dynamic_factor")):
            ax = axes[row, col]
            for side, style in zip(sides, ("-", "--"), strict=False):
                y = mesh_curve(ds, quantity, kind, side)
                ax.plot(f, y, style, lw=1.2, label=f"{SIDE_NAMES[side] or kind} side")
            if row == 0:
                ymax = float(np.nanmax(ds[quantity].values))
                y = mesh_curve(ds, quantity, kind, sides[0])
                marks = []
                for p in _peaks_on(ds, kind, sides[0]):
                    i = int(np.argmin(np.abs(f - p["mesh_frequency_hz"])))
                    if y[i] >= 0.05 * ymax:
                        marks.append((f[i], y[i], p["label"], "k"))
                pending.append((ax, marks))
                ax.set_ylim(0, 1.6 * ymax)
            ax.set_ylabel(QUANTITIES[quantity][0])
            ax.set_title(KIND_NAMES[kind], fontsize=10)
            ax.grid(alpha=0.3)
            if len(sides) > 1:
                ax.legend(fontsize=8, loc="upper left")
        axes[1, col].set_xlabel("mesh frequency (Hz)")
    stagger = ds.attrs.get("stagger_deg")
    default = f"{ds.attrs.get('gear_set', '')}" + (
        f", stagger {stagger:g} deg" if stagger is not None else ""
    )
    fig.suptitle(title or default)
    _label(fig, pending)
    return fig
