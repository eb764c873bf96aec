"""The HTML writer: the report as one self-contained page (:func:`render_html`).

Inline CSS, figures as base64 PNG, no script, no external URL; all text escaped with :func:`html.escape`. The page
opens with a ``<header>`` (title and introduction), then the findings (``<section id="findings">``), then the table
of contents and the rest.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from typing import Any

from magspring.report.blocks import _H, _P, _Details, _Fig, _Findings, _Pre, _Table
from magspring.report.numbers import NOT_COMPUTED, NOT_RECORDED

__all__ = ["render_html"]

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,Helvetica,Arial,sans-serif;margin:2em auto;max-width:1300px;
padding:0 1em;color:#1b1b1b;line-height:1.45}
h1{border-bottom:2px solid #333}h2{border-bottom:1px solid #aaa;margin-top:2em}
table{border-collapse:collapse;margin:0.8em 0;font-size:0.85em}
th,td{border:1px solid #bbb;padding:3px 6px;vertical-align:top;text-align:left}
th{background:#eef}caption{caption-side:top;text-align:left;font-weight:600;padding:4px 0}
td.nc,p.nc{color:#9a3b00}td.num{text-align:right;white-space:nowrap}
figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:0.9em;color:#333}pre{background:#f6f6f6;padding:0.6em;overflow-x:auto;font-size:0.85em}
nav ul{columns:2}details{margin:0.6em 0}summary{cursor:pointer;font-weight:600}
section.findings{background:#f4f7fb;border-left:4px solid #35a;padding:0.2em 1em 0.4em;margin:1em 0}
section.findings li{margin:0.35em 0}
""".strip()


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _html_block(bl: Any, out: list[str]) -> None:
    if isinstance(bl, _H):
        aid = f' id="{_e(bl.anchor)}"' if bl.anchor else ""
        out.append(f"<h{bl.level}{aid}>{_e(bl.text)}</h{bl.level}>")
    elif isinstance(bl, _P):
        cls = f' class="{_e(bl.cls)}"' if bl.cls else ""
        out.append(f"<p{cls}>{_e(bl.text)}</p>")
    elif isinstance(bl, _Table):
        out.append("<table>")
        if bl.caption:
            out.append(f"<caption>{_e(bl.caption)}</caption>")
        out.append("<thead><tr>" + "".join(f"<th>{_e(h)}</th>" for h in bl.header) + "</tr></thead><tbody>")
        for r in bl.rows:
            cells = []
            for c in r:
                cls = ' class="nc"' if str(c).startswith((NOT_COMPUTED, NOT_RECORDED)) else ""
                cells.append(f"<td{cls}>{_e(c)}</td>")
            out.append("<tr>" + "".join(cells) + "</tr>")
        out.append("</tbody></table>")
    elif isinstance(bl, _Fig):
        im = bl.image
        data = base64.b64encode(im.png).decode("ascii")
        out.append(f'<figure id="figure-{_e(im.stem)}"><img src="data:image/png;base64,{data}" '
                   f'alt="{_e(im.caption)}"><figcaption>{_e(im.stem)}: {_e(im.caption)}</figcaption></figure>')
    elif isinstance(bl, _Pre):
        out.append(f"<pre>{_e(bl.text)}</pre>")
    elif isinstance(bl, _Findings):
        out.append(f'<section class="findings" id="{_e(bl.anchor)}"><h2>{_e(bl.title)}</h2><ol>')
        for text, anchor, label in bl.items:
            out.append(f'<li>{_e(text)} <a href="#{_e(anchor)}">({_e(label)})</a></li>')
        out.append("</ol></section>")
    elif isinstance(bl, _Details):
        out.append(f"<details><summary>{_e(bl.summary)}</summary>")
        for sub in bl.blocks:
            _html_block(sub, out)
        out.append("</details>")
    else:  # pragma: no cover - programming error
        raise TypeError(f"unknown report block {bl!r}")


def render_html(blocks: Sequence[Any]) -> str:
    """The report as one self-contained HTML page (no script, no external resource).

    Parameters
    ----------
    blocks : sequence
        Output of :func:`~magspring.report.document.report_blocks` [-].

    Returns
    -------
    str
        HTML text; all text is escaped with :func:`html.escape`.
    """
    title = next((bl.text for bl in blocks if isinstance(bl, _H) and bl.level == 1), "magspring report")
    toc = [f'<li><a href="#{_e(bl.anchor)}">{_e(bl.text)}</a></li>' for bl in blocks
           if isinstance(bl, _H) and bl.level == 2 and bl.anchor]
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           '<meta name="viewport" content="width=device-width, initial-scale=1">',
           f"<title>{_e(title)}</title><style>{_CSS}</style></head><body>"]
    nav = "<nav><ul>" + "".join(toc) + "</ul></nav>"
    k = next((i for i, bl in enumerate(blocks) if isinstance(bl, _Findings)), None)
    if k is None:  # table of contents after the first heading
        body: list[str] = []
        for bl in blocks:
            _html_block(bl, body)
        out.append(body[0])
        out.append(nav)
        out.extend(body[1:])
    else:  # the header (title, introduction), the findings, then the table of contents and the rest
        head: list[str] = []
        for bl in blocks[:k]:
            _html_block(bl, head)
        out.append("<header>" + "\n".join(head) + "</header>")
        _html_block(blocks[k], out)
        out.append(nav)
        for bl in blocks[k + 1:]:
            _html_block(bl, out)
    out.append("</body></html>")
    return "\n".join(out) + "\n"
