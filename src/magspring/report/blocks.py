"""The report's document model: the blocks both writers render and the records they carry.

The blocks are a heading, a paragraph, a table, a figure, preformatted text, collapsible details and the findings
(a numbered list whose items link to sections); the records a rendered figure (:class:`FigureImage`) and a study's
status (:class:`StudyInfo`).

:mod:`magspring.report.document` arranges the blocks; :mod:`magspring.report.html` and
:mod:`magspring.report.markdown` write them. Block text is plain text: the writers escape it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

__all__ = ["FigureImage", "StudyInfo"]


@dataclass(frozen=True)
class StudyInfo:
    """What the report knows about one study besides its dataset.

    Parameters
    ----------
    name : str
        Study name (``"fig5"``) [-].
    title : str
        Title [-].
    paper_ref : str
        Where in the paper (``"Fig. 5, section 3.2"``) [-].
    status : str
        ``"ok"``, ``"failed"`` or ``"not run"`` [-].
    error : str, optional
        The error of a failed study [-].
    elapsed_s : float, optional
        Wall time of the study [s].
    files : tuple of str, optional
        Files written for it, relative to the report folder [-].
    """

    name: str
    title: str
    paper_ref: str
    status: str = "ok"
    error: str | None = None
    elapsed_s: float | None = None
    files: tuple[str, ...] = ()


@dataclass(frozen=True)
class FigureImage:
    """One rendered figure.

    Parameters
    ----------
    study : str
        Study name [-].
    stem : str
        File stem (``"fig5a"``) [-].
    caption : str
        Caption (the figure's title) [-].
    png : bytes
        The PNG image [-].
    png_path : str, optional
        PNG file relative to the report folder [-].
    svg_path : str, optional
        SVG file relative to the report folder [-].
    """

    study: str
    stem: str
    caption: str
    png: bytes = field(repr=False)
    png_path: str | None = None
    svg_path: str | None = None


@dataclass(frozen=True)
class _H:
    level: int
    text: str
    anchor: str = ""


@dataclass(frozen=True)
class _P:
    text: str
    cls: str = ""


@dataclass(frozen=True)
class _Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""


@dataclass(frozen=True)
class _Fig:
    image: FigureImage


@dataclass(frozen=True)
class _Pre:
    text: str


@dataclass(frozen=True)
class _Details:
    summary: str
    blocks: tuple[Any, ...]


@dataclass(frozen=True)
class _Findings:
    """The findings: ``items`` are (sentence, anchor of the section it links to, link text)."""

    title: str
    items: tuple[tuple[str, str, str], ...]
    anchor: str = "findings"


def _anchor(name: str) -> str:
    """The HTML id of study ``name``'s section (``"study-table3"``)."""
    return "study-" + re.sub(r"[^a-z0-9_-]", "-", name.lower())
