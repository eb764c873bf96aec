"""``magspring sweep``: run a study file over local threads or a Dask cluster, resumably; draw its maps.

Examples::

    magspring sweep examples/fig5-grid.toml --out fig5
    magspring sweep examples/fig5-grid.toml --out fig5 --resume          # after an interruption
    magspring sweep examples/quarter-car-speed-class.toml --out qc --scheduler tcp://10.0.0.5:8786
    magspring sweep --plot fig5                                           # maps of a finished 2-D sweep
    magspring sweep big.toml --out big --yes                              # run a large sweep without asking

Before computing, the estimated work (points x the run time of one calibration point) is printed on stderr; a
sweep above :data:`~magspring.studies.sweep.CONFIRM_POINTS` points or an estimated
:data:`~magspring.studies.sweep.CONFIRM_SECONDS` of computing asks for confirmation on a terminal, and is refused
without ``--yes`` when stdin is not a terminal. A damaged chunk piece found on ``--resume`` is named in a warning
on stderr and recomputed. The maps are drawn by :func:`magspring.report.sweep_plots.plot_sweep`.

The study format is described in :mod:`magspring.studies.sweep`; the folder layout in
:mod:`magspring.io.sweepstore`.
"""

from __future__ import annotations

import sys
import warnings
from typing import Annotated, Optional

import typer

from magspring.cli.app import app
from magspring.cli.common import console, fmt, print_json, print_table
from magspring.errors import InputError

__all__ = ["sweep_cmd"]


@app.command("sweep")
def sweep_cmd(
    study: Annotated[Optional[str], typer.Argument(help="TOML study file (see magspring.studies.sweep)")] = None,  # noqa: UP045
    out: Annotated[Optional[str], typer.Option(help="output folder: manifest.json, chunks/, result.nc")] = None,  # noqa: UP045
    scheduler: Annotated[Optional[str], typer.Option(help="Dask scheduler address, e.g. tcp://127.0.0.1:8786 (default: local threads)")] = None,  # noqa: UP045, E501
    resume: Annotated[bool, typer.Option("--resume", help="continue the sweep stored in --out (finished chunks are kept)")] = False,  # noqa: E501
    overwrite: Annotated[bool, typer.Option("--overwrite", help="clear the sweep stored in --out and start over")] = False,  # noqa: E501
    workers: Annotated[Optional[int], typer.Option(help="local threads (default: all CPUs)")] = None,  # noqa: UP045
    plot: Annotated[Optional[str], typer.Option(help="draw maps of the finished sweep in this folder (DIR/plots/*.png)")] = None,  # noqa: UP045, E501
    json_out: Annotated[bool, typer.Option("--json", help="print one JSON object instead of tables")] = False,
    yes: Annotated[bool, typer.Option("--yes", "-y", help="run a large sweep (see the estimate) without asking")] = False,  # noqa: E501
    spectral: Annotated[bool, typer.Option("--spectral", help="the spectral fast path (as [study] method = \"spectral\"): each quarter-car point on an ISO 8608 road by its equivalent linearisation, no time-domain runs")] = False,  # noqa: E501
) -> None:
    """Run a parameter sweep from a study file, or draw the maps of a finished one (--plot DIR).

    Each finished chunk is written atomically under --out; an interrupted sweep continues with --resume and loses
    nothing. A progress bar shows points done, failures, rate and ETA; a table summarises statuses and metric
    ranges at the end. Points that fail (contact, divergence, invalid parameters) are recorded with their status.
    The estimated work is printed first; a large sweep needs --yes (or a yes on a terminal).
    """
    from magspring.studies.sweep import estimate_sweep, run_sweep, sweep_summary

    if study is None and plot is None:
        raise InputError("give a STUDY.toml to run (with --out DIR), or --plot DIR to draw a finished sweep")
    rep: dict = {}
    if study is not None:
        if out is None:
            raise InputError("give --out DIR: the folder that holds the sweep's chunks and result.nc")
        if workers is not None and workers < 1:
            raise InputError(f"--workers must be >= 1, got {workers}")
        from magspring.io.sweepstore import SweepStoreWarning
        from magspring.studies.sweep import SweepSpec

        spec = SweepSpec.from_toml(study)
        if spectral:
            from dataclasses import replace

            spec = replace(spec, method="spectral")
        show = bool(not json_out and sys.stderr.isatty())
        est = estimate_sweep(spec, out, resume=resume, workers=workers, scheduler=scheduler)
        _confirm(est, yes)
        with warnings.catch_warnings():
            warnings.simplefilter("always", SweepStoreWarning)
            warnings.showwarning = _show_warning
            ds = run_sweep(spec, out, scheduler=scheduler, workers=workers, resume=resume, overwrite=overwrite,
                           progress=show, confirm=True)
        summ = sweep_summary(ds)
        rep = {"study": spec.name, "out": str(out), "result": ds.attrs.get("result_file"),
               "dims": {d: int(n) for d, n in ds.sizes.items()}, "n_points": summ["n_points"],
               "n_failed": int(ds.attrs["n_failed"]), "status_counts": summ["status_counts"],
               "chunks_computed": int(ds.attrs["chunks_computed"]), "chunks_reused": int(ds.attrs["chunks_reused"]),
               "wall_time_s": float(ds.attrs["wall_time_s"]), "executor": "dask" if scheduler else "threads",
               "metrics": summ["metrics"], "estimate": {k: est[k] for k in (
                   "n_todo", "seconds_per_point", "estimated_wall_s", "needs_confirm", "summary")}}
        wall = rep["wall_time_s"]
        computed_pts = summ["n_points"] if rep["chunks_reused"] == 0 else None
        rep["rate_points_per_s"] = (computed_pts / wall) if computed_pts and wall > 0 else None
    if plot is not None:
        from magspring.report.sweep_plots import plot_sweep  # the report layer loads only to draw

        files = plot_sweep(plot)
        rep["plots"] = [str(f) for f in files]
    if json_out:
        print_json(rep)
        return
    if study is not None:
        shape = " x ".join(f"{d} {n}" for d, n in rep["dims"].items())
        rows = [("study", rep["study"]), ("points", f"{rep['n_points']} ({shape})"),
                ("status", ", ".join(f"{k} {v}" for k, v in rep["status_counts"].items())),
                ("chunks", f"{rep['chunks_computed']} computed, {rep['chunks_reused']} reused"),
                ("executor", rep["executor"] + (f" ({scheduler})" if scheduler else "")),
                ("wall time", fmt(rep["wall_time_s"], "s", 4)),
                ("rate", fmt(rep["rate_points_per_s"], "points/s", 4)),
                ("result", str(rep["result"]))]
        print_table("magspring sweep", rows)
        from rich.table import Table

        t = Table(show_header=True, header_style="bold", title="metrics over the ok points")
        for c in ("metric", "min", "median", "max"):
            t.add_column(c, justify="left" if c == "metric" else "right")
        for name, m in rep["metrics"].items():
            t.add_row(name, fmt(m["min"], m["units"], 4), fmt(m["median"], m["units"], 4),
                      fmt(m["max"], m["units"], 4))
        console.print(t)
    if plot is not None:
        console.print(f"maps written: {len(rep['plots'])} files in {rep['plots'][0].rsplit('/', 1)[0]}")


def _confirm(est: dict, yes: bool) -> None:
    """Print the estimated work on stderr; for a large sweep, ask (terminal) or refuse (no --yes, no terminal)."""
    from magspring.studies.sweep import confirm_hint

    sys.stderr.write(f"magspring sweep: {est['summary']}\n")
    sys.stderr.flush()
    if not est["needs_confirm"] or yes:
        return
    hint = confirm_hint(est)
    if not (sys.stdin is not None and sys.stdin.isatty()):
        raise InputError(f"{hint}: pass --yes to run it (stdin is not a terminal, so nobody can be asked), or make "
                         f"the study smaller")
    if not typer.confirm(f"{hint}. Run it?", default=False, err=True):
        raise InputError(f"{hint}: not confirmed, nothing computed; pass --yes to run it without asking")


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings of the sweep (a damaged chunk recomputed) as one line on stderr."""
    sys.stderr.write(f"magspring: warning: {' '.join(str(message).split())}\n")
    sys.stderr.flush()
