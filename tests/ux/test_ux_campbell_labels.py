"""The Campbell figure's order names lie inside the axes, clear of each other and the legend."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest
from matplotlib.text import Annotation

import herringbone as hb
from herringbone.analysis.campbell import campbell


def _overlap(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


@pytest.mark.parametrize("config", ["example:sondkar2012", "example:sondkar2012_planetary"])
def test_order_names_inside_the_axes_and_apart(config):
    """The three mesh orders leave the top edge close together at low speed: their names were
    drawn over one another and under the legend."""
    model = hb.build_model(hb.load_gear_set(config))
    result = campbell(model, [0.0, 10_000.0, 20_000.0], max_frequency_hz=15_000.0)
    fig = result.plot()
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    frame = ax.get_window_extent(renderer)
    names = [t for t in ax.texts if isinstance(t, Annotation) and "x " in t.get_text()]
    assert len(names) >= 3
    boxes = [t.get_window_extent(renderer) for t in names]
    legend = ax.get_legend().get_window_extent(renderer)
    for box, text in zip(boxes, names, strict=True):
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1, text.get_text()
        assert frame.y0 <= box.y0 and box.y1 <= frame.y1, text.get_text()
        assert not _overlap(box, legend), text.get_text()
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            assert not _overlap(boxes[i], boxes[j]), (names[i].get_text(), names[j].get_text())
    plt.close(fig)
