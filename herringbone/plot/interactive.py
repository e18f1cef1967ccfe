"""Interactive (plotly) figures for the HTML report: forced-response sweeps, Campbell diagram.

Figures only, like the matplotlib modules beside them: they read results datasets and compute
no physics. Each returns a :class:`plotly.graph_objects.Figure`; the report embeds it with
:meth:`herringbone.report.html.Report.interactive`. The static PNG figures of the CLI
(``--plot FILE``) are :mod:`herringbone.plot.response` and :mod:`herringbone.plot.campbell`.
"""

from __future__ import annotations

import numpy as np

from herringbone.plot.campbell import FAMILY_COLOURS
from herringbone.plot.response import (
    KIND_NAMES,
    QUANTITIES,
    SIDE_NAMES,
    _peaks_on,
    along_frequency,
    mesh_curve,
)

DASHES = {"forward": "solid", "backward": "dash", "none": "dot"}


def sweep_figure(cases: dict, quantity: str = "force_max", panels=None, title: str = ""):
    """Cases overlaid against mesh frequency, one panel per (mesh kind, side).

    Parameters
    ----------
    cases : dict of str to ResponseResult
        Legend label -> result (any dataset with ``mesh_frequency`` and ``quantity`` over
        (mesh_frequency, mesh) and ``kind``/``side`` mesh coordinates).
    quantity : {"force_max", "dynamic_factor", "force_rms"}
    panels : list of (kind, side), optional
        Default ``[("sp", side), ("rp", side)]`` with the first mesh's side.
    title : str

    Returns
    -------
    plotly.graph_objects.Figure
    """
    from plotly.subplots import make_subplots

    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {', '.join(QUANTITIES)}")
    first = next(iter(cases.values())).dataset
    side0 = str(first["side"].values[0])
    panels = list(panels) if panels is not None else [("sp", side0), ("rp", side0)]
    names = [
        " ".join(s for s in (SIDE_NAMES[side], KIND_NAMES[kind]) if s) + " meshes "
        "(max over planets)"
        for kind, side in panels
    ]
    fig = make_subplots(rows=len(panels), cols=1, shared_xaxes=True, subplot_titles=names,
                        vertical_spacing=0.08)
    ylabel = QUANTITIES[quantity][0]
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]
    for row, (kind, side) in enumerate(panels, start=1):
        for k, (label, result) in enumerate(cases.items()):
            ds = along_frequency(result.dataset)
            colour = palette[k % len(palette)]
            f = ds["mesh_frequency"].values
            y = mesh_curve(ds, quantity, kind, side)
            fig.add_scatter(
                x=f, y=y, mode="lines", name=label, legendgroup=label, showlegend=row == 1,
                line={"width": 1.3, "color": colour},
                hovertemplate=f"{label}<br>f_m %{{x:.0f}} Hz<br>%{{y:.4g}}<extra></extra>",
                row=row, col=1,
            )
            # Resonance peaks as markers whose hover names the mode and harmonic (no text on
            # the plot, so nothing overlaps however the peaks crowd).
            peaks = _peaks_on(ds, kind, side)
            if peaks:
                at = [int(np.argmin(np.abs(f - p["mesh_frequency_hz"]))) for p in peaks]
                fig.add_scatter(
                    x=f[at], y=y[at], mode="markers", name=f"{label}: peaks",
                    legendgroup=label, showlegend=False,
                    marker={"color": colour, "size": 6, "symbol": "triangle-down"},
                    text=[p["label"] for p in peaks],
                    hovertemplate=f"{label}<br>peak %{{text}}<br>f_m %{{x:.0f}} Hz<br>"
                    "%{y:.4g}<extra></extra>",
                    row=row, col=1,
                )
        fig.update_yaxes(title_text=ylabel, row=row, col=1)
    fig.update_xaxes(title_text="mesh frequency (Hz)", row=len(panels), col=1)
    fig.update_layout(height=300 * len(panels) + 80, title=title, template="plotly_white",
                      margin={"l": 70, "r": 20, "t": 60, "b": 50}, hovermode="closest")
    return fig


def campbell_figure(result, max_frequency_hz: float | None = None, order_names=None):
    """Campbell diagram: tracked branches, order lines and crossings, with hover labels.

    Parameters
    ----------
    result : CampbellResult
    max_frequency_hz : float, optional
        Initial frequency range (zoom out with a double-click shows everything drawn).
    order_names : callable, optional
        ``order -> str`` legend name of an order line (default ``"mesh order l"``).

    Returns
    -------
    plotly.graph_objects.Figure
    """
    import plotly.graph_objects as go

    ds = result.dataset
    n = ds["speed"].values
    f = ds["frequency_hz"].values
    top = max_frequency_hz or ds.attrs.get("max_frequency_hz") or float(np.nanmax(f))
    name_of = order_names or (lambda order: f"mesh order {order}")
    fig = go.Figure()
    seen = set()
    for b in range(f.shape[1]):
        if np.nanmin(f[:, b]) > top:
            continue
        family = str(ds["family"].values[b])
        direction = str(ds["direction"].values[b])
        group = f"{family}, {direction}"
        fig.add_scatter(
            x=n, y=f[:, b], mode="lines", name=group, legendgroup=group,
            showlegend=group not in seen,
            line={"color": _css(FAMILY_COLOURS.get(family, "gray")), "width": 1.2,
                  "dash": DASHES.get(direction, "solid")},
            hovertemplate=f"branch {b + 1} ({family}, {direction})<br>%{{x:.0f}} rpm<br>"
            "%{y:.1f} Hz<extra></extra>",
        )
        seen.add(group)
    for k, order in enumerate(ds["order"].values):
        fig.add_scatter(
            x=n, y=ds["order_frequency_hz"].values[:, k], mode="lines", name=name_of(int(order)),
            line={"color": "rgb(150,150,150)", "width": 1},
            hovertemplate=f"{name_of(int(order))}<br>%{{x:.0f}} rpm<br>%{{y:.1f}} Hz"
            "<extra></extra>",
        )
    if ds.sizes.get("crossing", 0):
        ok = result.excitable
        custom = np.column_stack([ds["crossing_branch"].values, ds["crossing_order"].values])
        for keep, name, marker in (
            (ok, "crossings, excitable", {"color": "black", "size": 6}),
            (~ok, "crossings, not excited (selection rules)",
             {"color": "rgba(0,0,0,0)", "size": 5, "line": {"color": "gray", "width": 1}}),
        ):
            if not keep.any():
                continue
            fig.add_scatter(
                x=ds["crossing_speed_rpm"].values[keep],
                y=ds["crossing_frequency_hz"].values[keep],
                mode="markers", name=name, marker=marker, customdata=custom[keep],
                hovertemplate="branch %{customdata[0]} x mesh order %{customdata[1]}<br>"
                "%{x:.0f} rpm<br>%{y:.1f} Hz<extra></extra>",
            )
    member = ds.attrs.get("input_member", "input")
    fig.update_layout(
        title=f"{ds.attrs.get('gear_set', '')}: Campbell diagram",
        xaxis_title=f"input ({member}) speed (rpm)",
        yaxis_title="natural frequency (Hz)",
        yaxis_range=[0, top], xaxis_range=[float(n[0]), float(n[-1])],
        template="plotly_white", height=600, margin={"l": 70, "r": 20, "t": 60, "b": 50},
    )
    return fig


def _css(colour: str) -> str:
    """A matplotlib colour name as a CSS ``rgb()`` string."""
    from matplotlib.colors import to_rgb

    r, g, b = (int(round(255 * c)) for c in to_rgb(colour))
    return f"rgb({r},{g},{b})"
