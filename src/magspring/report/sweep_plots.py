"""Maps of a finished sweep: one PNG per metric (and the statuses) from its dataset or its folder."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError

__all__ = ["plot_sweep"]


def plot_sweep(source: Any, out_dir: str | os.PathLike | None = None, *, metrics: Sequence[str] | None = None,
               dpi: int = 110) -> list[Path]:
    """Draw maps of a 2-D sweep (line plots of a 1-D one, scatter maps of a 2-parameter sampled design).

    Points that are not ok are drawn grey. Axes use log scales where the parameter was log-spaced; colour
    scales are logarithmic for positive metrics that span more than three decades.

    Parameters
    ----------
    source : xarray.Dataset or path
        A sweep dataset, a ``result.nc`` or a sweep folder [-].
    out_dir : str or os.PathLike, optional
        Folder for the PNG files (default: ``plots/`` in the sweep folder) [-].
    metrics : sequence of str, optional
        Metrics to draw (default: every numeric one) [-].
    dpi : int, optional
        Resolution [dots per inch].

    Returns
    -------
    list of pathlib.Path
        The files written (one per metric, plus ``status.png``).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    from magspring.io.results import atomic_savefig, read_result

    base: Path | None = None
    if isinstance(source, (str, os.PathLike)):
        p = Path(source)
        if p.is_dir():
            base = p
            p = p / "result.nc"
            if not p.is_file():
                raise InputError(f"{str(base)!r} has no result.nc yet (the sweep is not finished); finish it with "
                                 f"magspring sweep STUDY.toml --out {base} --resume")
        else:
            base = p.parent
        ds = read_result(p)
    else:
        ds = source
    if out_dir is None:
        if base is None:
            raise InputError("give out_dir=... to plot a dataset that did not come from a sweep folder")
        out_dir = base / "plots"
    od = Path(out_dir)
    od.mkdir(parents=True, exist_ok=True)
    dims = list(ds["status"].dims)
    ok = np.asarray(ds["status"].values).astype(str) == "ok"
    names = [m for m in (metrics or list(ds.data_vars)) if m in ds.data_vars and ds[m].dtype.kind == "f"]
    if metrics:
        bad = [m for m in metrics if m not in names]
        if bad:
            raise InputError(f"cannot plot {bad}: not numeric metrics of this sweep; numeric metrics: "
                             f"{', '.join(m for m in ds.data_vars if ds[m].dtype.kind == 'f')}")
    sampled = dims == ["point"]
    pnames = [c for c in ds.coords if c != "point" and ds[c].dims == ("point",)] if sampled else dims
    if (not sampled and len(dims) > 2) or (sampled and len(pnames) != 2) or (not sampled and not dims):
        raise InputError(f"maps need a 1-D or 2-D grid or a 2-parameter sampled design; this sweep has dimensions "
                         f"{dims} - select a slice in Python (ds.sel(...)) and plot it")

    def label(c: str) -> str:
        u = ds[c].attrs.get("units", "")
        return f"{c} [{u}]" if u else c

    def logscale(c: str) -> bool:
        return ds[c].attrs.get("spacing") == "log"

    written: list[Path] = []
    title = ds.attrs.get("study", "sweep")
    for m in [*names, "status"]:
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        try:
            if m == "status":
                codes, inv = np.unique(np.asarray(ds["status"].values).astype(str), return_inverse=True)
                z = inv.reshape(ds["status"].shape).astype(float)
                cmap = plt.get_cmap("tab10", max(len(codes), 1))
                norm = None
            else:
                z = np.asarray(ds[m].values, dtype=float).copy()
                z[~ok] = np.nan
                cmap = plt.get_cmap("viridis").with_extremes(bad="0.8")
                fin = z[np.isfinite(z)]
                norm = (LogNorm(vmin=fin.min(), vmax=fin.max()) if fin.size and fin.min() > 0 and
                        fin.max() / fin.min() > 1e3 else None)
            if sampled:
                x, y = (np.asarray(ds[c].values, dtype=float) for c in pnames)
                sc = ax.scatter(x, y, c=z, cmap=cmap, norm=norm, s=18, edgecolors="none", plotnonfinite=True)
                ax.set_xlabel(label(pnames[0]))
                ax.set_ylabel(label(pnames[1]))
                if logscale(pnames[0]):
                    ax.set_xscale("log")
                if logscale(pnames[1]):
                    ax.set_yscale("log")
                cb = fig.colorbar(sc, ax=ax)
            elif len(dims) == 1:
                x = np.asarray(ds[dims[0]].values)
                if m == "status":
                    ax.plot(x, z, "o")
                    ax.set_yticks(range(len(codes)), codes)
                else:
                    ax.plot(x, z, "o-", ms=3)
                    if norm is not None:
                        ax.set_yscale("log")
                    ax.set_ylabel(f"{m} [{ds[m].attrs.get('units', '')}]")
                ax.set_xlabel(label(dims[0]))
                if logscale(dims[0]) and x.dtype.kind in "fi":
                    ax.set_xscale("log")
                cb = None
            else:
                xcoord, ycoord = dims  # x: first parameter, y: second
                x = np.asarray(ds[xcoord].values)
                y = np.asarray(ds[ycoord].values)
                z = z.T
                if x.dtype.kind in "OU" or y.dtype.kind in "OU":
                    mesh = ax.imshow(z, cmap=cmap, norm=norm, aspect="auto", origin="lower")
                    ax.set_xticks(range(len(x)), [str(v) for v in x])
                    ax.set_yticks(range(len(y)), [str(v) for v in y])
                else:
                    mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(z), cmap=cmap, norm=norm, shading="nearest")
                    if logscale(xcoord):
                        ax.set_xscale("log")
                    if logscale(ycoord):
                        ax.set_yscale("log")
                ax.set_xlabel(label(xcoord))
                ax.set_ylabel(label(ycoord))
                cb = fig.colorbar(mesh, ax=ax)
            if cb is not None:
                if m == "status":
                    cb.set_ticks(range(len(codes)))
                    cb.set_ticklabels(list(codes))
                else:
                    cb.set_label(f"{m} [{ds[m].attrs.get('units', '')}]")
            ax.set_title(f"{title}: {m}" + ("" if m == "status" or ok.all() else " (grey: not ok)"), fontsize=9)
            fig.tight_layout()
            written.append(atomic_savefig(fig, od / f"{m}.png", dpi=dpi))
        finally:
            plt.close(fig)
    return written
