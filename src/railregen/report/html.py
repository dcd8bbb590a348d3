"""Self-contained offline HTML report (tables and PNGs side by side in one folder)."""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from pathlib import Path

from railregen import __version__

_STYLE = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 8px;
text-align:right}th{background:#f3f3f3}td:first-child{text-align:left}
img{max-width:540px;margin:4px;border:1px solid #ddd}h2{border-bottom:1px solid #ccc}"""


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return html.escape(str(v))


def table(rows: Sequence[Sequence], header: Sequence[str]) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{_fmt(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def write_report(path: Path, title: str, sections: Mapping[str, Sequence[str]]) -> Path:
    """Write ``report.html``; each section is a list of HTML fragments or image file names."""
    parts = [f"<h1>{html.escape(title)}</h1>",
             f"<p>railregen {html.escape(__version__)}</p>"]
    for name, items in sections.items():
        parts.append(f"<h2>{html.escape(name)}</h2>")
        for item in items:
            if item.endswith(".png"):
                parts.append(f'<img src="{html.escape(item)}" alt="{html.escape(item)}">')
            else:
                parts.append(item)
    text = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
            f"</title><style>{_STYLE}</style></head><body>{''.join(parts)}</body></html>")
    path.write_text(text, encoding="utf-8")
    return path
