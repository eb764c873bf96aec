"""The reproduction report's files: the figures, ``report.html`` and ``report.md`` written from the datasets.

:func:`render_figures` draws and saves one study's figures; :func:`build_report` turns the studies' datasets
(:mod:`magspring.studies.paper`) into

* ``report.html``: one self-contained file (figures embedded as base64 PNG, inline CSS, no script, no external
  URL) that opens in any browser;
* ``report.md``: the same content in Markdown, with the figures as ``figures/<stem>.png`` next to it;
* ``figures/<stem>.png`` and ``.svg`` for every figure (:mod:`magspring.report.figures`).

Organisation of the report
--------------------------
1. A header (magspring version, time, options) and the list of studies with their status.
2. **Summary**: every number the paper publishes (:data:`magspring.report.paper_values.PAPER_VALUES`), exactly as
   printed, with this run's paper-model value, the physical-model value, each one's ratio to the printed number,
   and the physical bound where one applies (grouped: results and claims, stated inputs, Tables 1-2, cited).
3. One section per study (Fig. 3, 5, 6, 7, 8, 9, 10-11, Table 3 / Fig. 12, Fig. 13, the Table 3 forensics): the
   published values with section and equation, this run's values, the figures, a paragraph on why the numbers
   differ, the interpretation choices, and the dataset's variables and attributes.
4. Tables 1 and 2 as printed, beside magspring's comfort bands.

:func:`~magspring.report.document.report_blocks` lays this out.

The rooms: this run's value of each published number (:mod:`magspring.report.ours`, reading the datasets through
``magspring.report.lookup`` and writing numbers with :mod:`magspring.report.numbers`), the paragraphs
(:mod:`magspring.report.explain`), the tables (:mod:`magspring.report.tables`), the document model and its outline
(:mod:`magspring.report.blocks`, :mod:`magspring.report.document`) and the two writers
(:mod:`magspring.report.html`, :mod:`magspring.report.markdown`). Their public names are re-exported here.

All text that comes from data (titles, attributes, choices, error messages) is escaped with :func:`html.escape`
(Markdown too, where a renderer would pass HTML through), so data is never markup. Values that a dataset lacks
are shown as "not computed"; inputs a dataset does not record as "not recorded".
"""

from __future__ import annotations

import datetime as _dt
import io
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from magspring.errors import InputError
from magspring.report.blocks import FigureImage, StudyInfo
from magspring.report.document import report_blocks
from magspring.report.explain import explanation
from magspring.report.html import render_html
from magspring.report.markdown import render_markdown
from magspring.report.numbers import NOT_COMPUTED, fmt_num
from magspring.report.ours import Ours, ours_for

__all__ = [
    "STUDY_ORDER",
    "FigureImage",
    "Ours",
    "ReportFiles",
    "StudyInfo",
    "build_report",
    "explanation",
    "fmt_num",
    "ordered",
    "ours_for",
    "render_figures",
    "render_html",
    "render_markdown",
    "report_blocks",
]

STUDY_ORDER: tuple[str, ...] = ("fig3", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "table3", "sensitivity",
                                "device", "fig13", "forensics", "spectral", "pays")
"""The report's order of the paper's studies (others follow in the order given)."""

_DEFAULT_TITLES: dict[str, tuple[str, str]] = {
    "fig3": ("Restoring force of the spring types", "Fig. 3, section 2.1"),
    "fig5": ("Sinusoidal excitation: comfort and recoverable power", "Fig. 5, section 3.2"),
    "fig6": ("Time response to a 10 m/s^2, 10 Hz sinusoid", "Fig. 6, section 3.2"),
    "fig7": ("Band-limited white noise", "Fig. 7, section 3.2"),
    "fig8": ("IRI of the road", "Fig. 8, section 3.3"),
    "fig9": ("Frequency of hitting a road feature", "Fig. 9, section 3.3"),
    "fig10": ("The road at 50 km/h in the time domain", "Figs. 10 and 11, section 3.3"),
    "table3": ("Average response and power against speed", "Table 3 and Fig. 12, section 3.3"),
    "sensitivity": ("Road-input sensitivity of the road studies", "Table 3, Figs. 10-13, section 3.3"),
    "device": ("The device as built", "issue 17, physical model"),
    "fig13": ("Average response against the mass", "Fig. 13, section 3.3"),
    "forensics": ("Table 3 forensics: which reading reproduces the table", "Table 3, section 3.3"),
    "spectral": ("Frequency domain: linearised PSD beside the time-domain Welch PSD", "issue 20, frequency domain"),
    "pays": ("Does the concept pay for itself?", "issue 18, net energy"),
}


@dataclass(frozen=True)
class ReportFiles:
    """The files :func:`build_report` wrote.

    Attributes
    ----------
    html : pathlib.Path
        ``report.html`` [-].
    markdown : pathlib.Path
        ``report.md`` [-].
    figures : tuple of pathlib.Path
        Every PNG and SVG [-].
    """

    html: Path
    markdown: Path
    figures: tuple[Path, ...] = ()


def render_figures(name: str, ds, fig_dir: str | Path | None = None, *, rel_to: str | Path | None = None,
                   dpi: int = 100) -> list[FigureImage]:
    """Plot study ``name`` and return its PNGs; with ``fig_dir``, also write ``<stem>.png`` and ``.svg`` there.

    Parameters
    ----------
    name : str
        Study name [-].
    ds : xarray.Dataset
        Its dataset [-].
    fig_dir : str or Path, optional
        Folder for the PNG and SVG files (created if missing) [-].
    rel_to : str or Path, optional
        Folder the recorded paths are relative to (the report folder; default ``fig_dir``'s parent) [-].
    dpi : int, optional
        PNG resolution [dots per inch].

    Returns
    -------
    list of FigureImage
        A study whose plot function fails gives one placeholder figure that says so.
    """
    from magspring.io.results import atomic_savefig, atomic_write_bytes
    from magspring.report import figures as F
    from magspring.report.drawing import _new, _not_computed

    try:
        figs = F.plot_study(name, ds)
    except Exception as exc:  # a plot defect must not lose the report
        fig, axes = _new(name, f"{name}: figure {NOT_COMPUTED}", size=(8.0, 2.5))
        _not_computed(axes[0, 0], f"{type(exc).__name__}: {exc}")
        figs = [fig]
    out: list[FigureImage] = []
    seen: set[str] = set()
    folder = Path(fig_dir) if fig_dir is not None else None
    if folder is not None:
        folder.mkdir(parents=True, exist_ok=True)
    base = Path(rel_to) if rel_to is not None else (folder.parent if folder is not None else None)
    for i, fig in enumerate(figs):
        stem = re.sub(r"[^A-Za-z0-9_.-]", "_", fig.get_label() or f"{name}_{i + 1}")
        if stem in seen:
            stem = f"{stem}_{i + 1}"
        seen.add(stem)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        png = buf.getvalue()
        # the layout is solved by the PNG draw; keep it for the SVG instead of solving it again
        fig.set_layout_engine("none")
        png_rel = svg_rel = None
        if folder is not None:
            p_png = atomic_write_bytes(folder / f"{stem}.png", png)
            p_svg = atomic_savefig(fig, folder / f"{stem}.svg", dpi=dpi)
            png_rel = p_png.relative_to(base).as_posix() if base is not None else p_png.as_posix()
            svg_rel = p_svg.relative_to(base).as_posix() if base is not None else p_svg.as_posix()
        out.append(FigureImage(study=name, stem=stem, caption=F.figure_caption(fig), png=png, png_path=png_rel,
                               svg_path=svg_rel))
    return out


def _study_info(name: str, ds) -> StudyInfo:
    t, r = _DEFAULT_TITLES.get(name, (name, ""))
    if ds is not None:
        t = str(ds.attrs.get("title", t))
        r = str(ds.attrs.get("paper_ref", r))
    return StudyInfo(name=name, title=t, paper_ref=r, status="ok" if ds is not None else "not run")


def ordered(names: Sequence[str]) -> list[str]:
    """Study names in report order (:data:`STUDY_ORDER` first, then the rest as given).

    Parameters
    ----------
    names : sequence of str
        Study names [-].

    Returns
    -------
    list of str
    """
    known = [n for n in STUDY_ORDER if n in names]
    return known + [n for n in names if n not in STUDY_ORDER]


def build_report(out_dir: str | Path, datasets: Mapping[str, Any], *,
                 figures: Mapping[str, Sequence[FigureImage]] | None = None,
                 studies: Mapping[str, StudyInfo] | None = None,
                 run_info: Mapping[str, Any] | None = None,
                 include_missing: bool = True) -> ReportFiles:
    """Write ``report.html`` and ``report.md`` (and the figures, unless given) into ``out_dir``.

    Parameters
    ----------
    out_dir : str or Path
        Report folder (created if missing) [-].
    datasets : mapping of str to xarray.Dataset
        The studies' datasets by name; a value of None is a study without a dataset [-].
    figures : mapping of str to sequence of FigureImage, optional
        Pre-rendered figures by study (:func:`render_figures`); default: render every dataset's figures into
        ``out_dir/figures`` [-].
    studies : mapping of str to StudyInfo, optional
        Status, titles and timings by study; default from the datasets' attributes [-].
    run_info : mapping, optional
        Header facts (options, times) [-].
    include_missing : bool, optional
        Also give a "not computed" section to the paper's studies that are not in ``datasets`` [-].

    Returns
    -------
    ReportFiles
    """
    import xarray as xr

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"report folder {str(out)!r} is a file; give a folder")
    out.mkdir(parents=True, exist_ok=True)
    for k, v in datasets.items():
        if v is not None and not isinstance(v, xr.Dataset):
            raise InputError(f"dataset {k!r} must be an xarray.Dataset, got {type(v).__name__}")
    names = list(datasets)
    if studies is not None:
        names += [n for n in studies if n not in names]
    if include_missing:
        names += [n for n in STUDY_ORDER if n not in names]
    infos: dict[str, StudyInfo] = {}
    for n in ordered(names):
        infos[n] = (studies or {}).get(n) or _study_info(n, datasets.get(n))
    written: list[Path] = []
    if figures is None:
        figures = {}
        for n in infos:
            if datasets.get(n) is not None:
                figures[n] = render_figures(n, datasets[n], out / "figures", rel_to=out)
        for imgs in figures.values():
            for im in imgs:
                written += [out / p for p in (im.png_path, im.svg_path) if p]
    info = {"created (UTC)": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            **dict(run_info or {})}
    blocks = report_blocks(datasets, figures, infos, info)
    from magspring.io.results import atomic_write_text

    h = atomic_write_text(out / "report.html", render_html(blocks))
    m = atomic_write_text(out / "report.md", render_markdown(blocks))
    return ReportFiles(html=h, markdown=m, figures=tuple(written))
