"""Campbell diagram figure: tracked branches, mesh-order lines and their crossings."""

from __future__ import annotations

import numpy as np

from herringbone.plot.style import figure
from herringbone.results.labels import mesh_for

FAMILY_COLOURS = {
    "translational-tilting": "tab:blue",
    "rotational-axial": "tab:red",
    "planet": "tab:green",
}
DIRECTION_STYLES = {"forward": "-", "backward": "--", "none": ":"}


def plot_campbell(result, ax=None, max_frequency_hz: float | None = None):
    """Draw a :class:`~herringbone.results.campbell.CampbellResult`.

    Branches are coloured by family (blue translational-tilting, red rotational-axial,
    green planet) and styled by direction (solid forward, dashed backward, dotted not
    moving); grey lines are the mesh orders ``l f_m``, each named with the shaft order of
    the input member it equals (with a turning carrier also the carrier orders, dotted, and
    planet-pass orders, dash-dotted); dots mark crossings (filled: excitable by the selection
    rules, open: not); red bands are speed ranges of instability; a purple dashed line marks
    ``operating.input_speed`` (diamonds: the branch frequencies there).

    Returns
    -------
    matplotlib.figure.Figure
    """
    ds = result.dataset
    if ax is None:
        fig, ax = figure(figsize=(8, 6))
    else:
        fig = ax.figure
    n = ds["speed"].values
    f = ds["frequency_hz"].values
    top = max_frequency_hz or (ds.attrs.get("max_frequency_hz") or float(np.nanmax(f)))
    for b in range(f.shape[1]):
        fam = str(ds["family"].values[b])
        ax.plot(
            n,
            f[:, b],
            DIRECTION_STYLES.get(str(ds["direction"].values[b]), "-"),
            color=FAMILY_COLOURS.get(fam, "tab:gray"),
            lw=1.0,
        )
    names = []  # order names, kept apart once the layout is known
    for k, order in enumerate(ds["order"].values):
        line = ds["order_frequency_hz"].values[:, k]
        ax.plot(n, line, "-", color="0.6", lw=0.8)
        end = _exit(n, line, top)
        if end is not None:
            # Name the line where it leaves the axes, inside them (top or right edge).
            names.append(ax.annotate(
                result.order_name(int(order)), end, fontsize=8, color="0.35",
                xytext=(-3, -3), textcoords="offset points", ha="right", va="top",
                rotation=0, annotation_clip=True,
            ))
    n_planets = int(ds.attrs.get("planets", 0))
    for name, style in (("carrier", ":"), ("planet_pass", "-.")):
        per_rpm = float(ds.attrs.get(f"{name}_hz_per_rpm", 0.0))
        for order in ds["order"].values if per_rpm > 0 else ():
            label = f"{order}x carrier" if name == "carrier" else f"{order * n_planets}x carrier"
            line = order * per_rpm * n
            ax.plot(n, line, style, color="0.45", lw=0.7)
            end = _exit(n, line, top)
            if end is not None:
                names.append(ax.annotate(
                    label, end, fontsize=7, color="0.4",
                    xytext=(-3, -3), textcoords="offset points", ha="right", va="top"))
    for i in range(ds.sizes.get("instability", 0)):
        ax.axvspan(float(ds["instability_start_rpm"].values[i]),
                   float(ds["instability_stop_rpm"].values[i]), color="tab:red", alpha=0.15,
                   lw=0, label=str(ds["instability_kind"].values[i]))
    if ds.sizes["crossing"]:
        ok = result.excitable
        x, y = ds["crossing_speed_rpm"].values, ds["crossing_frequency_hz"].values
        ax.plot(x[ok], y[ok], "o", ms=3.5, color="k")
        ax.plot(x[~ok], y[~ok], "o", ms=3, mfc="none", mec="0.5", mew=0.6)
    marker = []
    if "operating_frequency_hz" in ds:  # operating.input_speed: vertical line, branch points
        op = float(ds.attrs["operating_speed_rpm"])
        ax.axvline(op, color="tab:purple", lw=1.0, ls="--")
        ax.plot(np.full(ds.sizes["branch"], op), ds["operating_frequency_hz"].values, "D",
                ms=3, color="tab:purple")
        marker = [ax.plot([], [], "--", color="tab:purple",
                          label=f"operating speed {op:g} rpm")[0]]
    handles = [
        ax.plot([], [], "-", color=c, label=name)[0] for name, c in FAMILY_COLOURS.items()
    ] + [ax.plot([], [], s, color="k", label=d)[0] for d, s in DIRECTION_STYLES.items()] + [
        ax.plot([], [], "o", ms=3.5, color="k", label="crossing, excitable")[0],
        ax.plot([], [], "o", ms=3, mfc="none", mec="0.5", label="crossing, not excited")[0],
    ] + marker
    # Beside the axes: inside, it hid the order names and the low branches.
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set(
        ylabel="natural frequency (Hz)",
        ylim=(0, top),
        xlim=(n[0], n[-1]),
        title=f"{ds.attrs.get('gear_set', '')}: Campbell diagram",
    )
    ax.set_xlabel(f"input ({ds.attrs.get('input_member', 'input')}) speed (rpm)")
    _keep_apart(ax, names)
    return fig


def _exit(n: np.ndarray, line: np.ndarray, top: float):
    """Where a (straight, rising) order line leaves the axes: ``(rpm, Hz)``, or None.

    Interpolated to the top edge between speeds, so a coarse sweep does not put the name
    at the last speed below the top (the origin, for three speeds).
    """
    above = np.flatnonzero(line > top)
    if not above.size:
        return float(n[-1]), float(line[-1])
    j = int(above[0])
    if j == 0:
        return None
    t = (top - line[j - 1]) / (line[j] - line[j - 1])
    return float(n[j - 1] + t * (n[j] - n[j - 1])), float(top)


def _keep_apart(ax, names) -> None:
    """Move the order names inside the axes and off one another.

    Each name sits just inside where its line leaves the axes; one that would run out at
    the left starts at that point instead, and one that would cover a name already placed
    steps down by its own height (the lines leave the top edge close together at low speed).
    """
    fig = ax.figure
    fig.canvas.draw()  # the final layout: positions in pixels
    renderer = fig.canvas.get_renderer()
    frame = ax.get_window_extent(renderer)
    points = 72.0 / fig.dpi
    taken = []
    for text in names:
        box = text.get_window_extent(renderer)
        if box.x0 < frame.x0:
            text.set_ha("left")
            text.xyann = (3.0, text.xyann[1])
            box = text.get_window_extent(renderer)
        step = -1.0
        if box.y0 < frame.y0:  # a line leaving low at the right edge: name it above the end
            text.set_va("bottom")
            text.xyann = (text.xyann[0], 3.0)
            box = text.get_window_extent(renderer)
            step = 1.0
        start = text.xyann
        for direction in (step, -step):
            text.xyann = start
            box = text.get_window_extent(renderer)
            while any(_overlap(box, other) for other in taken) and \
                    frame.y0 < box.y0 + direction * box.height and \
                    box.y1 + direction * box.height < frame.y1:
                text.xyann = (text.xyann[0],
                              text.xyann[1] + direction * (box.height + 2.0) * points)
                box = text.get_window_extent(renderer)
            if not any(_overlap(box, other) for other in taken):
                break
        taken.append(box)


def _overlap(a, b, pad: float = 1.0) -> bool:
    return a.x0 < b.x1 + pad and b.x0 < a.x1 + pad and a.y0 < b.y1 + pad and b.y0 < a.y1 + pad


def plot_gyroscopic_comparison(lti, gyroscopic, meshes=("sp1L", "rp1L")):
    """Fig. 3.5 layout: maximum dynamic mesh force with and without gyroscopic effects.

    Parameters
    ----------
    lti, gyroscopic : ResponseResult
        Sweeps over the same mesh frequencies.
    meshes : sequence of str
        One panel per mesh label.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = figure(len(meshes), 1, figsize=(8, 3.2 * len(meshes)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, mesh in zip(axes, meshes, strict=True):
        for result, style, label in (
            (lti, "-", "without gyroscopic effect"),
            (gyroscopic, "--", "with gyroscopic effect"),
        ):
            ds = result.dataset
            ax.plot(
                ds["mesh_frequency"].values,
                ds["force_max"].sel(mesh=mesh_for(ds["mesh"].values, mesh)).values,
                style,
                lw=1.0,
                label=label,
            )
        ax.set(ylabel=f"max dynamic force {mesh} (N)")
        ax.legend(fontsize=8)
    axes[-1].set(xlabel="mesh frequency (Hz)")
    return fig
