"""``magspring reproduce``: run the paper's studies and write the reproduction report.

Examples::

    magspring reproduce                          # everything, into ./magspring-report
    magspring reproduce --quick --out /tmp/rep   # short runs, a check in minutes
    magspring reproduce --only fig5,table3       # some studies only
    magspring reproduce --scheduler tcp://host:8786

Writes ``report.html`` (self-contained), ``report.md``, ``manifest.json``, ``data/<study>.nc`` and
``figures/<stem>.png|svg`` (:mod:`magspring.report.reproduce`). Exits non-zero with one error line if a study
failed (the report is still written and marks it "not computed").
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from magspring.cli.app import app
from magspring.cli.common import console
from magspring.errors import SolverError

__all__ = ["reproduce_cmd"]


@app.command("reproduce")
def reproduce_cmd(
    out: Annotated[str, typer.Option(help="output folder (created if missing)")] = "magspring-report",
    quick: Annotated[bool, typer.Option("--quick", help="short runs and coarse grids: a check in minutes")] = False,
    only: Annotated[Optional[str], typer.Option(help="run these studies only, e.g. fig5,table3")] = None,  # noqa: UP045
    scheduler: Annotated[Optional[str], typer.Option(help="Dask scheduler address for the sweeps (default: local threads)")] = None,  # noqa: UP045, E501
) -> None:
    """Reproduce the paper: every figure and table with the paper model, the physical model and the bounds.

    Prints each study's status and the files written. The report (report.html, report.md) lists every number the
    paper publishes beside this run's values and their ratios.
    """
    from rich.table import Table

    from magspring.report.reproduce import reproduce

    res = reproduce(Path(out), quick=quick, only=only, scheduler=scheduler, progress=True)
    t = Table(title="magspring reproduce", show_header=True, header_style="bold")
    t.add_column("study")
    t.add_column("paper")
    t.add_column("status")
    t.add_column("time", justify="right")
    for s in res.studies:
        t.add_row(s.name, s.paper_ref, s.status if s.error is None else f"{s.status}: {s.error}",
                  f"{s.elapsed_s:.1f} s")
    console.print(t)
    print("written:")
    for f in res.files:
        print(f"  {f}")
    sys.stdout.flush()
    if res.failed:
        names = ", ".join(f"{s.name} ({s.error})" for s in res.failed)
        raise SolverError(f"{len(res.failed)} of {len(res.studies)} studies failed: {names}; the report "
                          f"{res.report_html} marks them 'not computed'")
