"""A self-contained HTML report: a table of contents, key numbers, text, tables and figures.

Static figures (matplotlib) are embedded as base64 PNG; interactive figures (plotly) as
``<div>`` elements drawn by one inline copy of plotly.js in the page head, so the report is one
file that opens anywhere, offline included. Every :meth:`Report.heading` gets an anchor and a
line in the table of contents; :meth:`Report.key` adds a row to the summary at the top.
"""

from __future__ import annotations

import base64
import html
import io
import re
from dataclasses import dataclass, field
from pathlib import Path

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }
h1 { border-bottom: 2px solid #444; } h2 { margin-top: 2em; border-bottom: 1px solid #bbb; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
table { border-collapse: collapse; font-size: 0.85em; } td, th { border: 1px solid #ccc;
padding: 2px 6px; text-align: right; } th { background: #eee; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }
.note { color: #555; font-size: 0.9em; }
nav.toc { background: #f6f6f6; padding: 0.5em 1.2em; border: 1px solid #ddd; }
nav.toc ol { margin: 0.3em 0; } nav.toc a { text-decoration: none; }
table.summary td:first-child { text-align: left; font-weight: 600; }
table.summary td { text-align: left; }
.interactive { border: 1px solid #ddd; margin: 0.5em 0; }
"""


@dataclass
class Report:
    """Collects sections and writes one HTML file.

    Attributes
    ----------
    title : str
        Page title (``<h1>``).
    parts : list of str
        HTML fragments of the body, in order.
    sections : list of (str, str)
        ``(anchor, heading)`` of every heading, for the table of contents.
    keys : list of (str, str)
        ``(quantity, value)`` rows of the summary at the top.
    """

    title: str
    parts: list[str] = field(default_factory=list)
    sections: list[tuple[str, str]] = field(default_factory=list)
    keys: list[tuple[str, str]] = field(default_factory=list)
    interactive_count: int = 0

    def heading(self, text: str) -> str:
        """Add a section heading; returns its anchor (``id``)."""
        anchor = _slug(text)
        taken = {a for a, _ in self.sections}
        base, k = anchor, 2
        while anchor in taken:
            anchor, k = f"{base}-{k}", k + 1
        self.sections.append((anchor, text))
        self.parts.append(f'<h2 id="{anchor}">{html.escape(text)}</h2>')
        return anchor

    def key(self, quantity: str, value: str) -> None:
        """Add one row (quantity, value) to the summary of key numbers at the top."""
        self.keys.append((quantity, value))

    def text(self, text: str, css: str = "") -> None:
        cls = f' class="{css}"' if css else ""
        self.parts.append(f"<p{cls}>{html.escape(text)}</p>")

    def preformatted(self, text: str) -> None:
        self.parts.append(f"<pre>{html.escape(text)}</pre>")

    def table(self, header: list[str], rows: list[list]) -> None:
        head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(_fmt(c))}</td>" for c in row) + "</tr>"
            for row in rows
        )
        self.parts.append(f"<table><tr>{head}</tr>{body}</table>")

    def figure(self, fig, caption: str = "") -> None:
        """Embed a matplotlib figure as a PNG (and close it)."""
        import matplotlib.pyplot as plt

        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
        plt.close(fig)
        data = base64.b64encode(buffer.getvalue()).decode("ascii")
        self.parts.append(f'<img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">')
        if caption:
            self.text(caption, css="note")

    def interactive(self, fig, caption: str = "") -> None:
        """Embed a plotly figure (zoom, pan, hover); plotly.js is inlined once per page."""
        self.interactive_count += 1
        div = fig.to_html(
            full_html=False,
            include_plotlyjs=False,
            div_id=f"interactive-{self.interactive_count}",
            config={"displaylogo": False, "responsive": True},
        )
        self.parts.append(f'<div class="interactive">{div}</div>')
        if caption:
            self.text(caption + " Interactive: drag to zoom, double-click to reset, hover "
                      "for values, click a legend entry to hide it.", css="note")

    def html(self) -> str:
        """The whole page as one string."""
        head = f"<meta charset='utf-8'><title>{html.escape(self.title)}</title>"
        head += f"<style>{STYLE}</style>"
        if self.interactive_count:
            from plotly.offline import get_plotlyjs

            head += f"<script type='text/javascript'>{get_plotlyjs()}</script>"
        top = [f"<h1>{html.escape(self.title)}</h1>"]
        if self.keys:
            rows = "".join(
                f"<tr><td>{html.escape(q)}</td><td>{html.escape(v)}</td></tr>"
                for q, v in self.keys
            )
            top.append(f'<h2 id="summary">Summary</h2><table class="summary">{rows}</table>')
        if self.sections:
            items = "".join(
                f'<li><a href="#{a}">{html.escape(t)}</a></li>' for a, t in self.sections
            )
            top.append(f'<nav class="toc" id="contents"><b>Contents</b><ol>{items}</ol></nav>')
        body = "\n".join(top + self.parts)
        return f"<!DOCTYPE html><html><head>{head}</head><body>{body}</body></html>"

    def write(self, path: Path) -> Path:
        """Write the page atomically (a run killed while writing keeps the previous page)."""
        from herringbone.files import write_text_atomic

        return write_text_atomic(path, self.html())


def _slug(text: str) -> str:
    """An HTML anchor from a heading: lower case, words joined by '-'."""
    slug = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    return slug or "section"


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)
