"""The Markdown writer: the report as Markdown (:func:`render_markdown`).

The figures are referenced as their PNG files; text is HTML-escaped (renderers pass HTML through) with table pipes
and newlines neutralised. Sections carry an ``<a id>`` so that the findings' links reach them.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

from magspring.report.blocks import _H, _P, _Details, _Fig, _Findings, _Pre, _Table

__all__ = ["render_markdown"]


def _m(text: Any) -> str:
    """Markdown-safe text: HTML escaped (renderers pass HTML through), table pipes and newlines neutralised."""
    return html.escape(str(text), quote=False).replace("|", "\\|").replace("\r", " ").replace("\n", " ")


def _md_block(bl: Any, out: list[str]) -> None:
    if isinstance(bl, _H):
        if bl.anchor:  # the target of the findings' links (renderers pass the HTML through)
            out.append(f'<a id="{html.escape(bl.anchor, quote=True)}"></a>\n')
        out.append(f"{'#' * bl.level} {_m(bl.text)}\n")
    elif isinstance(bl, _Findings):
        out.append(f'<a id="{html.escape(bl.anchor, quote=True)}"></a>\n')
        out.append(f"## {_m(bl.title)}\n")
        for i, (text, anchor, label) in enumerate(bl.items, start=1):
            out.append(f"{i}. {_m(text)} ([{_m(label)}](#{anchor}))")
        out.append("")
    elif isinstance(bl, _P):
        out.append(f"{_m(bl.text)}\n")
    elif isinstance(bl, _Table):
        if bl.caption:
            out.append(f"**{_m(bl.caption)}**\n")
        out.append("| " + " | ".join(_m(h) or " " for h in bl.header) + " |")
        out.append("|" + "|".join("---" for _ in bl.header) + "|")
        for r in bl.rows:
            out.append("| " + " | ".join(_m(c) for c in r) + " |")
        out.append("")
    elif isinstance(bl, _Fig):
        im = bl.image
        target = im.png_path or f"figures/{im.stem}.png"
        out.append(f"![{_m(im.stem)}: {_m(im.caption)}]({target})\n")
        out.append(f"*{_m(im.stem)}: {_m(im.caption)}*" + (f" (SVG: [{im.svg_path}]({im.svg_path}))"
                                                            if im.svg_path else "") + "\n")
    elif isinstance(bl, _Pre):
        out.append("```\n" + str(bl.text).replace("```", "'''") + "\n```\n")
    elif isinstance(bl, _Details):
        out.append(f"**{_m(bl.summary)}**\n")
        for sub in bl.blocks:
            _md_block(sub, out)
    else:  # pragma: no cover
        raise TypeError(f"unknown report block {bl!r}")


def render_markdown(blocks: Sequence[Any]) -> str:
    """The report as Markdown; figures are referenced as their PNG files (``figures/<stem>.png``).

    Parameters
    ----------
    blocks : sequence
        Output of :func:`~magspring.report.document.report_blocks` [-].

    Returns
    -------
    str
    """
    out: list[str] = []
    for bl in blocks:
        _md_block(bl, out)
    return "\n".join(out).rstrip() + "\n"
