"""Running a study: the work estimate and its confirmation, the progress tracker, and the sweep's orchestration.

:func:`run_sweep` validates the study, estimates the work (:func:`estimate_sweep`), opens the store, sends the
chunks still to compute to the local or Dask executor (:mod:`magspring.studies.sweep.execute`), writes each
finished chunk as it arrives and assembles the dataset (:mod:`magspring.studies.sweep.assemble`).
"""

from __future__ import annotations

import math
import os
import sys
import threading
import time
import uuid
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.studies.sweep.assemble import _assemble, _units
from magspring.studies.sweep.build import _builder
from magspring.studies.sweep.execute import _dask_executor, _local_executor, _run_group
from magspring.studies.sweep.spec import SweepSpec
from magspring.studies.sweep.store import _open_store, _points_stored

__all__ = ["CONFIRM_POINTS", "CONFIRM_SECONDS", "confirm_hint", "estimate_sweep", "run_sweep"]


class _Tracker:
    """Counts points and failures, drives an optional rich progress bar."""

    def __init__(self, total: int, done: int, failed: int, show: bool, label: str) -> None:
        self.total, self.done, self.failed = total, done, failed
        self.start_done = done
        self.t0 = time.perf_counter()
        self.bar = None
        if show:
            from rich.console import Console
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                                TextColumn("{task.completed}/{task.total} points"),
                                TextColumn("failed {task.fields[failed]}"),
                                TextColumn("{task.fields[rate]} pts/s"), TimeElapsedColumn(),
                                TextColumn("ETA"), TimeRemainingColumn(), transient=False,
                                console=Console(stderr=True))
            self.bar.start()
            self.task = self.bar.add_task(label, total=total, completed=done, failed=failed, rate="-")

    def add(self, n: int, failed: int) -> None:
        self.done += n
        self.failed += failed
        if self.bar is not None:
            dt = time.perf_counter() - self.t0
            rate = (self.done - self.start_done) / dt if dt > 0 else 0.0
            self.bar.update(self.task, completed=self.done, failed=self.failed, rate=f"{rate:.4g}")

    def note(self, msg: str) -> None:
        """One line of information above the bar (or on stderr without one)."""
        if self.bar is not None:
            self.bar.console.print(f"magspring: {msg}", markup=False, highlight=False)
        else:
            sys.stderr.write(f"magspring: {msg}\n")

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()


CONFIRM_POINTS = 1_000_000
"""Sweeps of more points than this (still to compute) run only when confirmed (``confirm=True`` / ``--yes``)."""

CONFIRM_SECONDS = 600.0
"""Sweeps estimated to compute for longer than this run only when confirmed (``confirm=True`` / ``--yes``) [s]."""


def _fmt_duration(s: float) -> str:
    if s < 1.0:
        return f"{s * 1e3:.3g} ms"
    if s < 120.0:
        return f"{s:.3g} s"
    if s < 7200.0:
        return f"{s / 60:.3g} min"
    if s < 2 * 86400.0:
        return f"{s / 3600:.3g} h"
    return f"{s / 86400:.3g} days"


def _calibrate(spec: SweepSpec) -> tuple[float | None, int | None]:
    """Run time of one point of the study [s] and its index (after a brief warm-up run); (None, None) if none ran."""
    from magspring.solve.batch import run_batch

    b = _builder(spec)
    n = spec.n_points
    for i in dict.fromkeys((n // 2, 0, n - 1)):
        try:
            pt = b.build(b.r.values_of(int(i)))
        except Exception:  # an invalid point: try another
            continue
        o = pt.options
        if spec.method == "spectral":  # no runs: time the point's equivalent linearisation (twice: imports)
            from magspring.studies.sweep.execute import _spectral_point

            _spectral_point(pt)
            t0 = time.perf_counter()
            res = _spectral_point(pt)
            if not isinstance(res, BaseException):
                return time.perf_counter() - t0, int(i)
            continue
        try:  # loads the compiled kernels, so that the timing is the point's own
            run_batch([(pt.system, pt.excitation)], min(0.05, o.duration), workers=1, method=o.method)
        except Exception:
            pass
        key = (o.duration, o.method, o.rtol, o.output_rate, o.settle, o.max_step, o.max_steps)
        t0 = time.perf_counter()
        res = _run_group(key, [pt])
        dt = time.perf_counter() - t0
        if res and not isinstance(res[0], BaseException):
            return dt, int(i)
    return None, None


def estimate_sweep(spec: SweepSpec | str | os.PathLike, out: str | os.PathLike | None = None, *,
                   resume: bool = False, workers: int | None = None, scheduler: Any = None,
                   calibrate: bool = True) -> dict[str, Any]:
    """Estimate the work of a sweep before running it: points to compute x the run time of one calibration point.

    Parameters
    ----------
    spec : SweepSpec or path
        The study (or its TOML file) [-].
    out : str or os.PathLike, optional
        Its output folder; with ``resume`` the points of the chunk pieces stored there are not counted [-].
    resume : bool, optional
        The sweep continues the one stored in ``out`` [-].
    workers : int, optional
        Local threads (default: all CPUs) [-].
    scheduler : optional
        A Dask scheduler: the estimate is then the serial compute time (the cluster's size is not known) [-].
    calibrate : bool, optional
        Time one point (the middle one, after a short warm-up run); without it only the point count is known [-].

    Returns
    -------
    dict
        ``n_points``, ``n_todo`` (points still to compute), ``seconds_per_point`` [s] (None if not calibrated),
        ``calibration_point``, ``parallel`` (threads used; None with Dask), ``estimated_cpu_s`` and
        ``estimated_wall_s`` [s] (None if not calibrated), ``needs_confirm`` (more than :data:`CONFIRM_POINTS`
        points or more than :data:`CONFIRM_SECONDS` of estimated wall time) and ``summary`` (one line of text).
    """
    if not isinstance(spec, SweepSpec):
        spec = SweepSpec.from_toml(spec)
    n = spec.n_points
    n_todo = n - (_points_stored(spec, out) if (resume and out is not None) else 0)
    if scheduler is not None:
        parallel = None
    else:
        nw = int(workers or os.cpu_count() or 1)
        parallel = max(1, min(nw, math.ceil(n_todo / spec.effective_chunk_size)))
    if calibrate and n_todo > 0:
        from magspring.solve.jit import announce_compile

        announce_compile()  # the calibration run is the first kernel call of a fresh install: say why it waits
    t_pt, i_pt = _calibrate(spec) if (calibrate and n_todo > 0) else (None, None)
    cpu = None if t_pt is None else n_todo * t_pt
    wall = None if cpu is None else cpu / (parallel or 1)
    needs = n_todo > CONFIRM_POINTS or (wall is not None and wall > CONFIRM_SECONDS)
    what = f"{n_todo:,} of {n:,} points to compute" if n_todo != n else f"{n:,} points to compute"
    if wall is None:
        summary = f"{what} (no calibration run)"
    else:
        where = f"on {parallel} thread{'s' if parallel != 1 else ''}" if parallel else "serially (Dask: divide by " \
                                                                                      "its worker threads)"
        summary = (f"{what}, estimated {_fmt_duration(wall)} {where} ({_fmt_duration(t_pt)} per point, from a "
                   f"calibration run of point {i_pt})")
    return {"n_points": n, "n_todo": int(n_todo), "seconds_per_point": t_pt, "calibration_point": i_pt,
            "parallel": parallel, "estimated_cpu_s": cpu, "estimated_wall_s": wall, "needs_confirm": bool(needs),
            "summary": summary}


def confirm_hint(est: Mapping[str, Any]) -> str:
    """Why a sweep needs a confirmation, in one phrase (for the refusal and the question of ``magspring sweep``).

    Parameters
    ----------
    est : mapping
        An estimate from :func:`estimate_sweep` (``n_todo``, ``summary``) [-].

    Returns
    -------
    str
        ``"this sweep has <summary>; that is more than ..."``.
    """
    why = (f"more than {CONFIRM_POINTS:,} points" if est["n_todo"] > CONFIRM_POINTS
           else f"more than {_fmt_duration(CONFIRM_SECONDS)} of computing")
    return f"this sweep has {est['summary']}; that is {why}"


def run_sweep(spec: SweepSpec | str | os.PathLike, out: str | os.PathLike | None = None, *, scheduler: Any = None,
              workers: int | None = None, resume: bool = False, overwrite: bool = False, progress: bool = True,
              on_chunk: Callable[[int, int, int], None] | None = None, confirm: bool = False):
    """Run a sweep and return its dataset; with ``out``, store it (resumable) under that folder.

    Before computing, the work is estimated (:func:`estimate_sweep`: the points still to compute x the run time of
    one calibration point); a sweep of more than :data:`CONFIRM_POINTS` points or more than
    :data:`CONFIRM_SECONDS` of estimated computing is refused unless ``confirm=True``.

    Parameters
    ----------
    spec : SweepSpec or path
        The study (or its TOML file) [-].
    out : str or os.PathLike, optional
        Output folder: ``manifest.json``, ``chunks/`` and ``result.nc`` (:mod:`magspring.io.sweepstore`) [-].
        Without it the sweep runs in memory.
    scheduler : str, dask Client or cluster, optional
        Dask scheduler address (``"tcp://host:8786"``), client or cluster; default: local threads [-].
    workers : int, optional
        Local threads (default: all CPUs); ignored with a scheduler [-].
    resume : bool, optional
        Continue the sweep stored in ``out`` (same spec): finished chunks are read, not recomputed [-].
    overwrite : bool, optional
        Clear an existing sweep folder first [-].
    progress : bool, optional
        Show a progress bar (points done, failures, rate, ETA) [-].
    on_chunk : callable, optional
        Called as ``on_chunk(points_done, points_total, failures)`` after each chunk [-].
    confirm : bool, optional
        Run a large sweep without the estimate and its refusal (``magspring sweep --yes``) [-].

    Returns
    -------
    xarray.Dataset
        One dimension per parameter (grids) or ``point`` (sampled), one variable per metric, ``status`` and
        ``message``; units and provenance in attrs.

    Raises
    ------
    InputError
        For bad arguments, a folder that cannot be used (:meth:`magspring.io.sweepstore.SweepStore.open`), or a
        large sweep without ``confirm=True``.

    Warns
    -----
    magspring.io.sweepstore.SweepStoreWarning
        When a stored chunk piece is damaged (it is recomputed, never used).
    """
    if not isinstance(spec, SweepSpec):
        spec = SweepSpec.from_toml(spec)
    else:
        spec.validate()
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError(f"workers must be an integer >= 1, got {workers!r}")
    if (resume or overwrite) and out is None:
        raise InputError("resume and overwrite need an output folder (out=DIR / --out DIR)")
    if resume and overwrite:
        raise InputError("give either --resume (continue the stored sweep) or --overwrite (start over), not both")
    if not confirm:
        est = estimate_sweep(spec, out, resume=resume, workers=workers, scheduler=scheduler)
        if est["needs_confirm"]:
            raise InputError(f"{confirm_hint(est)}: pass confirm=True (magspring sweep --yes) to run it, or make "
                             f"the study smaller (fewer values, a shorter run.duration)")
    nw = int(workers or os.cpu_count() or 1)
    chunks = spec.chunks
    session = uuid.uuid4().hex[:12]
    units = _units(spec)
    records: dict[int, dict[str, Any]] = {}
    store = None
    t0 = time.perf_counter()
    executor = {"executor": "dask", "scheduler": str(scheduler)} if scheduler is not None else {
        "executor": "threads", "workers": nw}
    if out is not None:
        store, records = _open_store(spec, out, units=units, executor=executor, session=session, resume=resume,
                                     overwrite=overwrite)
    todo = [c for c in range(len(chunks)) if c not in records]
    failed0 = sum(int(np.sum(r["strings"]["status"] != "ok")) for r in records.values())
    done0 = sum(len(r["points"]) for r in records.values())
    tracker = _Tracker(spec.n_points, done0, failed0, bool(progress), spec.name)
    lock = threading.Lock()
    from magspring.solve.jit import compile_announcer

    announcer = compile_announcer(tracker.note)
    announcer.__enter__()  # a first compile while the bar runs is said inside it (closed with the tracker)

    def sink(rec: dict[str, Any]) -> None:
        with lock:
            if store is not None:
                store.write_chunk(rec)
            records[int(rec["chunk_id"])] = rec
            nf = int(np.sum(rec["strings"]["status"] != "ok"))
            tracker.add(len(rec["points"]), nf)
            if on_chunk is not None:
                on_chunk(tracker.done, tracker.total, tracker.failed)

    status: str | None = "failed"
    try:
        if todo:
            if scheduler is not None:
                executor.update(_dask_executor(spec, todo, scheduler, sink))
            else:
                _local_executor(spec, todo, nw, sink)
        ds = _assemble(spec, records, units)
        ds.attrs["wall_time_s"] = float(time.perf_counter() - t0)
        ds.attrs["chunks_computed"] = len(todo)
        ds.attrs["chunks_reused"] = len(chunks) - len(todo)
        if store is not None:
            store.finish(ds, records)
            ds.attrs["result_file"] = str(Path(store.path) / "result.nc")
        status = None
        return ds
    except KeyboardInterrupt:
        status = "interrupted"
        raise
    finally:
        announcer.__exit__(None, None, None)
        tracker.stop()
        if store is not None:
            store.close(status)

