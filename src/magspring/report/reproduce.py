"""The driver of ``magspring reproduce``: run the paper's studies, write their data, figures, report and manifest.

Output folder layout (``out``)::

    report.html          self-contained report (figures embedded), see magspring.report.build
    report.md            the same in Markdown, referencing figures/*.png
    manifest.json        what ran: per study the status, error, wall time, compiled integrators used and files;
                         options; version
    data/<study>.nc      each study's xarray.Dataset as NetCDF-4 (written atomically)
    figures/<stem>.png   each figure as PNG ...
    figures/<stem>.svg   ... and SVG

A study that raises is recorded as failed (its error in the manifest and the report, which shows its values as
"not computed") and the others still run. Every file is written to a temporary name and moved into place, so an
interrupted run leaves complete files only. Which studies run (``--only`` and its aliases) is
:mod:`magspring.studies.reproduce`'s.

Examples
--------
>>> from pathlib import Path
>>> from magspring.report.reproduce import run_reproduce
>>> run_reproduce(Path("magspring-report"), quick=True, only="fig5,table3")  # doctest: +SKIP
PosixPath('magspring-report/report.html')
"""

from __future__ import annotations

import contextlib
import json
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from magspring.errors import InputError
from magspring.report.build import StudyInfo, build_report, render_figures
from magspring.studies.reproduce import kernels_for, parse_only

__all__ = ["ReproduceOutcome", "StudyOutcome", "reproduce", "run_reproduce"]


@dataclass(frozen=True)
class StudyOutcome:
    """What happened to one study.

    Attributes
    ----------
    name : str
        Study name [-].
    title, paper_ref : str
        From the study spec (or its dataset) [-].
    status : str
        ``"ok"``, ``"partial"`` (ran, but its NetCDF could not be written) or ``"failed"`` [-].
    error : str or None
        The error, one line [-].
    elapsed_s : float
        Wall time of the study and its NetCDF [s]; its figures are drawn in a thread of their own while the next
        study runs (``figures_s`` in the manifest).
    files : tuple of pathlib.Path
        Files written for it [-].
    """

    name: str
    title: str
    paper_ref: str
    status: str
    error: str | None
    elapsed_s: float
    files: tuple[Path, ...] = ()


@dataclass(frozen=True)
class ReproduceOutcome:
    """Everything :func:`reproduce` wrote.

    Attributes
    ----------
    out : pathlib.Path
        The output folder [-].
    report_html, report_md, manifest : pathlib.Path
        The report files and the manifest [-].
    studies : tuple of StudyOutcome
        In run order [-].
    """

    out: Path
    report_html: Path
    report_md: Path
    manifest: Path
    studies: tuple[StudyOutcome, ...] = field(default_factory=tuple)

    @property
    def failed(self) -> tuple[StudyOutcome, ...]:
        """The studies that did not complete [-]."""
        return tuple(s for s in self.studies if s.status == "failed")

    @property
    def files(self) -> tuple[Path, ...]:
        """Every file written: the report, the manifest, then each study's [-]."""
        return (self.report_html, self.report_md, self.manifest, *(f for s in self.studies for f in s.files))


def _one_line(exc: BaseException) -> str:
    return " ".join(f"{type(exc).__name__}: {exc}".split())


def _load_studies() -> Mapping[str, Any]:
    try:
        from magspring.studies.paper import STUDIES
    except ImportError as exc:
        raise InputError(f"the paper's studies are not available (magspring.studies.paper: {exc}); this "
                         f"installation cannot reproduce the paper") from None
    return STUDIES


class _Display:
    """Per-study progress: a rich progress display on a terminal, one line per event elsewhere."""

    def __init__(self, names: Sequence[str], titles: Mapping[str, str], enabled: bool) -> None:
        from rich.console import Console

        self.enabled = enabled
        self.console = Console(stderr=True, highlight=False)
        self.live = enabled and self.console.is_terminal
        self.tasks: dict[str, Any] = {}
        self.progress = None
        if self.live:
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

            # data text (titles, error messages) is never markup
            self.progress = Progress(SpinnerColumn(), TextColumn("{task.description}", markup=False),
                                     TextColumn("{task.fields[state]}", style="bold", markup=False),
                                     TimeElapsedColumn(), console=self.console, transient=False)
            for n in names:
                self.tasks[n] = self.progress.add_task(f"{n}: {titles.get(n, '')}", total=1, start=False,
                                                       state="waiting")

    def __enter__(self) -> _Display:
        if self.progress is not None:
            self.progress.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        if self.progress is not None:
            self.progress.stop()

    def note(self, msg: str) -> None:
        """One line of information printed above the live display (or as its own line; with progress off, too)."""
        if self.progress is not None:
            self.progress.console.print(f"magspring: {msg}", markup=False)
        else:
            self.console.print(f"magspring: {msg}", markup=False)

    def update(self, name: str, state: str, *, done: bool = False) -> None:
        if not self.enabled:
            return
        if self.progress is not None:
            tid = self.tasks.get(name)
            if tid is None:
                tid = self.tasks[name] = self.progress.add_task(name, total=1, start=False, state=state)
            if state == "running":
                self.progress.start_task(tid)
            self.progress.update(tid, state=state, completed=1 if done else 0)
            if done:
                self.progress.stop_task(tid)
        else:
            self.console.print(f"magspring reproduce: {name}: {state}", markup=False)


def _run_studies(names, specs, titles, quick, scheduler, folder, disp, painter, datasets, kernels_used, done,
                 drawing) -> None:
    """Run each study in turn; write its NetCDF, queue its figures on ``painter``, and record it in ``done``."""
    import xarray as xr

    from magspring.io.results import write_dataset
    from magspring.solve.jit import recording

    for n in names:
        spec = specs[n]
        title, ref = titles[n], str(getattr(spec, "paper_ref", ""))
        disp.update(n, "running")
        t0 = time.perf_counter()
        files: list[Path] = []
        status, error = "ok", None
        try:
            with recording() as kernels_used[n]:
                ds = spec.run(quick=quick, scheduler=scheduler)
            if not isinstance(ds, xr.Dataset):
                raise TypeError(f"study {n} returned {type(ds).__name__}, not an xarray.Dataset")
        except Exception as exc:  # one failed study must not lose the others
            ds, status, error = None, "failed", _one_line(exc)
        if ds is not None:
            title = str(ds.attrs.get("title", title))
            ref = str(ds.attrs.get("paper_ref", ref))
            datasets[n] = ds
            try:
                files.append(write_dataset(ds, folder / "data" / f"{n}.nc"))
            except Exception as exc:
                status, error = "partial", f"NetCDF not written: {_one_line(exc)}"
            drawing[n] = painter.submit(_draw, n, ds, folder)
        dt = time.perf_counter() - t0
        done.append((n, title, ref, status, error, dt, files))
        disp.update(n, f"{status} ({dt:.1f} s)" if status != "failed" else f"FAILED: {error}", done=True)


def _draw(name: str, ds: Any, folder: Path) -> tuple[list, float]:
    """Draw and write study ``name``'s figures (in the figure thread); return them and the time it took [s]."""
    t0 = time.perf_counter()
    imgs = render_figures(name, ds, folder / "figures", rel_to=folder)
    return imgs, time.perf_counter() - t0


@contextlib.contextmanager
def _compile_ahead(names: Sequence[str], note: Any) -> Iterator[None]:
    """On a fresh cache, compile in a second process the integrators the studies ``names`` will need after the
    first one, while this process compiles that one and runs the studies (:func:`magspring.solve.jit.
    background_compile`; on 2 cores the first reproduction's compiles then overlap its work). Not with a Dask
    scheduler: its workers compile for themselves."""
    from magspring.solve import kernels as K
    from magspring.solve.jit import background_compile, compile_pending

    by_name = {d.py_func.__name__: d for d in K.ENTRIES.values()}
    todo = [k for k in kernels_for(names) if k in by_name and compile_pending([by_name[k]])]
    with background_compile(todo[1:]) as bg:
        if bg is not None:
            note(f"compiling {len(todo)} integrators, once: {todo[0]} here, and {', '.join(bg.names)} in a second "
                 f"process while the studies run")
        yield


def reproduce(out: str | Path, *, quick: bool = False, only: str | Iterable[str] | None = None,
              scheduler: Any = None, progress: bool = True,
              studies: Mapping[str, Any] | None = None) -> ReproduceOutcome:
    """Run the paper's studies, write their datasets and figures, then ``report.html`` and ``report.md``.

    Parameters
    ----------
    out : str or Path
        Output folder (created if missing; existing files of the same names are replaced) [-].
    quick : bool, optional
        Passed to every study: short runs and coarse grids, for a check in minutes [-].
    only : str or iterable of str, optional
        Run these studies only (``"fig5,table3"``) [-]; unknown names raise InputError listing the valid ones.
    scheduler : object, optional
        Passed to every study: a Dask scheduler address (or client) for the sweeps; None runs locally [-].
    progress : bool, optional
        Show a progress display per study on stderr (rich) [-].
    studies : mapping of str to StudySpec, optional
        The studies to choose from; default :data:`magspring.studies.paper.STUDIES` [-]. Each has ``.title``,
        ``.paper_ref`` and ``.run(quick=..., scheduler=...) -> xarray.Dataset``.

    Returns
    -------
    ReproduceOutcome
    """

    from magspring import __version__
    from magspring.io.results import atomic_write_text

    if not isinstance(quick, bool):
        raise InputError(f"quick must be True or False, got {quick!r}")
    specs = _load_studies() if studies is None else studies
    if not specs:
        raise InputError("no studies to run (the STUDIES registry is empty)")
    names = parse_only(only, list(specs))
    folder = Path(out).expanduser()
    if folder.exists() and not folder.is_dir():
        raise InputError(f"--out {str(folder)!r} is a file; give a folder for the report")
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "data").mkdir(exist_ok=True)
    titles = {n: str(getattr(specs[n], "title", n)) for n in names}

    datasets: dict[str, Any] = {}
    images: dict[str, list] = {}
    infos: dict[str, StudyInfo] = {}
    outcomes: list[StudyOutcome] = []
    t_all = time.perf_counter()
    from magspring.solve.jit import announce_compile, compile_announcer

    kernels_used: dict[str, list[str]] = {}
    done: list[tuple[str, str, str, str, str | None, float, list[Path]]] = []
    drawing: dict[str, Future] = {}
    # the figures are drawn in one thread of their own (matplotlib is used from that thread only) while the next
    # study runs: the studies' compiled loops release the GIL, so the drawing fills the cores they leave idle
    with _Display(names, titles, progress) as disp, compile_announcer(disp.note), \
            _compile_ahead(names if studies is None and scheduler is None else (), disp.note), \
            ThreadPoolExecutor(max_workers=1, thread_name_prefix="magspring-figures") as painter:
        announce_compile()  # the first run on a machine compiles the kernels: say so before it looks hung
        try:
            _run_studies(names, specs, titles, quick, scheduler, folder, disp, painter, datasets, kernels_used,
                         done, drawing)
        except BaseException:  # Ctrl-C or a bug: do not draw what is still queued
            painter.shutdown(wait=False, cancel_futures=True)
            raise
        disp.update("report", "drawing the last figures" if any(not f.done() for f in drawing.values())
                    else "running")
        figure_s: dict[str, float] = {}
        for n, title, ref, status, error, dt, files in done:
            if n in drawing:
                try:
                    images[n], figure_s[n] = drawing[n].result()
                except Exception as exc:  # a figure that cannot be written must not lose the report
                    images[n] = []
                    if status == "ok":
                        status, error = "partial", f"figures not written: {_one_line(exc)}"
                for im in images[n]:
                    files += [folder / p for p in (im.png_path, im.svg_path) if p]
            infos[n] = StudyInfo(name=n, title=title, paper_ref=ref, status=status, error=error, elapsed_s=dt,
                                 files=tuple(f.relative_to(folder).as_posix() for f in files))
            outcomes.append(StudyOutcome(name=n, title=title, paper_ref=ref, status=status, error=error,
                                         elapsed_s=dt, files=tuple(files)))
        disp.update("report", "running")
        not_run = [s for s in specs if s not in names]
        for s in not_run:
            infos[s] = StudyInfo(name=s, title=str(getattr(specs[s], "title", s)),
                                 paper_ref=str(getattr(specs[s], "paper_ref", "")), status="not run (--only)")
        run_info = {"options": f"quick={quick}, only={','.join(names) if only is not None else 'all'}, "
                               f"scheduler={scheduler if scheduler is not None else 'local'}",
                    "studies run": f"{len(names)} ({sum(o.status != 'failed' for o in outcomes)} completed)",
                    "wall time": f"{time.perf_counter() - t_all:.1f} s"}
        rep = build_report(folder, datasets, figures=images, studies=infos, run_info=run_info,
                           include_missing=only is None)
        manifest = {
            "magspring_version": __version__,
            "quick": quick,
            "only": names if only is not None else None,
            "scheduler": None if scheduler is None else str(scheduler),
            "report_html": rep.html.name,
            "report_md": rep.markdown.name,
            "studies": [{"name": o.name, "title": o.title, "paper_ref": o.paper_ref, "status": o.status,
                         "error": o.error, "elapsed_s": round(o.elapsed_s, 3),
                         "figures_s": round(figure_s.get(o.name, 0.0), 3),
                         "kernels": kernels_used.get(o.name, []),
                         "files": [f.relative_to(folder).as_posix() for f in o.files]} for o in outcomes],
        }
        man = atomic_write_text(folder / "manifest.json", json.dumps(manifest, indent=2) + "\n")
        disp.update("report", "done", done=True)
    return ReproduceOutcome(out=folder, report_html=rep.html, report_md=rep.markdown, manifest=man,
                            studies=tuple(outcomes))


def run_reproduce(out: Path, *, quick: bool = False, only: str | Iterable[str] | None = None,
                  scheduler: Any = None, progress: bool = True,
                  studies: Mapping[str, Any] | None = None) -> Path:
    """Run every study (or ``only`` some), write datasets, figures and the report; return ``report.html``.

    Parameters
    ----------
    out : pathlib.Path
        Output folder [-].
    quick : bool, optional
        Short runs for a quick check [-].
    only : str or iterable of str, optional
        Study names, e.g. ``"fig5,table3"`` [-].
    scheduler : object, optional
        Dask scheduler address for the sweeps [-].
    progress : bool, optional
        Show progress per study [-].
    studies : mapping of str to StudySpec, optional
        Default :data:`magspring.studies.paper.STUDIES` [-].

    Returns
    -------
    pathlib.Path
        The ``report.html`` written. Failed studies are listed in ``manifest.json`` and marked in the report;
        :func:`reproduce` returns them directly.
    """
    return reproduce(out, quick=quick, only=only, scheduler=scheduler, progress=progress,
                     studies=studies).report_html
