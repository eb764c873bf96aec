"""Maps of a finished sweep: one PNG per metric (and the statuses) from its dataset or its folder."""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError

__all__ = ["given_units", "plot_sweep"]

_UNIT = re.compile(r"^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*(\S.*?)\s*$")


def _tick(v: Any) -> str:
    """A tick label: numbers to 4 significant digits (30 km/h, not 30.000000000000004), text as it is."""
    return f"{v:.4g}" if isinstance(v, (float, np.floating)) else str(v)


def given_units(ds) -> dict[str, tuple[str, float]]:
    """The unit the study gave each swept parameter in, from its TOML (``spec_toml``), where it is not the SI one.

    A speed given as ``"36km/h"`` is stored in m/s (10.0); the maps show it in km/h again. The first quantity
    string of a parameter's values, range ends or bounds names its unit; a parameter given as bare numbers (SI)
    or in its SI unit is left out.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep dataset [-].

    Returns
    -------
    dict of str to (str, float)
        Coordinate name -> (unit as the study wrote it, size of that unit in the coordinate's SI unit).
    """
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib  # type: ignore[no-redef]

    from magspring.units import UNITS

    try:
        params = tomllib.loads(str(ds.attrs.get("spec_toml", ""))).get("parameters", {})
    except (tomllib.TOMLDecodeError, TypeError):
        return {}
    out: dict[str, tuple[str, float]] = {}
    for c in ds.coords:
        path = ds[c].attrs.get("path")
        body = params.get(path) if isinstance(params, dict) and path else None
        if isinstance(body, list):
            body = {"values": body}
        if not isinstance(body, dict):
            continue
        rng = body.get("range") if isinstance(body.get("range"), dict) else {}
        given = [*list(body.get("values") or ()), rng.get("start"), rng.get("stop"), *list(body.get("bounds") or ())]
        unit = next((m.group(1) for v in given if isinstance(v, str) and (m := _UNIT.match(v))), None)
        si = str(ds[c].attrs.get("units", "")).replace("^", "").lower()
        for table in UNITS.values():
            names = {k.replace("^", "").lower(): f for k, f in table.items()}
            base = next((k for k, f in names.items() if f == 1.0), None)
            if unit is not None and base == si and unit.replace("^", "").lower() in names:
                factor = float(table.get(unit, names[unit.replace("^", "").lower()]))
                if factor != 1.0:
                    out[str(c)] = (unit, factor)
                break
    return out


def plot_sweep(source: Any, out_dir: str | os.PathLike | None = None, *, metrics: Sequence[str] | None = None,
               dpi: int = 110, skipped: list[str] | None = None) -> list[Path]:
    """Draw maps of a 2-D sweep (line plots of a 1-D one, scatter maps of a 2-parameter sampled design).

    Points that are not ok are drawn grey. Axes use log scales where the parameter was log-spaced; colour
    scales are logarithmic for positive metrics that span more than three decades. Parameters are shown in the
    unit the study gave them in (:func:`given_units`: a speed given in km/h is labelled in km/h, not in m/s). A
    metric without one finite value at the ok points gets no (empty) map: it is named in ``skipped`` and in a
    :class:`UserWarning` instead.

    Parameters
    ----------
    source : xarray.Dataset or path
        A sweep dataset, a ``result.nc`` or a sweep folder [-].
    out_dir : str or os.PathLike, optional
        Folder for the PNG files (default: ``plots/`` in the sweep folder) [-].
    metrics : sequence of str, optional
        Metrics to draw (default: every numeric one except the ``<metric>_se`` standard errors, which are drawn
        only when named here) [-].
    dpi : int, optional
        Resolution [dots per inch].
    skipped : list of str, optional
        If given, a note for each metric whose map was not drawn (every ok point NaN) is appended to it [-].

    Returns
    -------
    list of pathlib.Path
        The files written (one per drawn metric, plus ``status.png``).
    """
    import warnings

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
    default = [m for m in ds.data_vars if not (str(m).endswith("_se") and str(m)[:-3] in ds.data_vars)]
    names = [m for m in (metrics or default) if m in ds.data_vars and ds[m].dtype.kind == "f"]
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

    shown = given_units(ds)

    def label(c: str) -> str:
        u = shown[c][0] if c in shown else ds[c].attrs.get("units", "")
        return f"{c} [{u}]" if u else c

    def coord(c: str) -> np.ndarray:
        """A parameter's values in the unit the study gave."""
        v = np.asarray(ds[c].values)
        return v / shown[c][1] if c in shown and v.dtype.kind in "fi" else v

    def logscale(c: str) -> bool:
        return ds[c].attrs.get("spacing") == "log"

    written: list[Path] = []
    title = ds.attrs.get("study", "sweep")
    for m in [*names, "status"]:
        if m != "status" and not np.isfinite(np.where(ok, np.asarray(ds[m].values, dtype=float), np.nan)).any():
            note = (f"{m}: no map drawn - no finite value at the {int(ok.sum())} ok point(s) of {ok.size} "
                    f"(see status.png and the message variable)")
            if skipped is not None:
                skipped.append(note)
            warnings.warn(note, UserWarning, stacklevel=2)
            continue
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
                x, y = (np.asarray(coord(c), dtype=float) for c in pnames)
                sc = ax.scatter(x, y, c=z, cmap=cmap, norm=norm, s=18, edgecolors="none", plotnonfinite=True)
                ax.set_xlabel(label(pnames[0]))
                ax.set_ylabel(label(pnames[1]))
                if logscale(pnames[0]):
                    ax.set_xscale("log")
                if logscale(pnames[1]):
                    ax.set_yscale("log")
                cb = fig.colorbar(sc, ax=ax)
            elif len(dims) == 1:
                x = coord(dims[0])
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
                x = coord(xcoord)
                y = coord(ycoord)
                z = z.T
                if x.dtype.kind in "OU" or y.dtype.kind in "OU":
                    mesh = ax.imshow(z, cmap=cmap, norm=norm, aspect="auto", origin="lower")
                    ax.set_xticks(range(len(x)), [_tick(v) for v in x])
                    ax.set_yticks(range(len(y)), [_tick(v) for v in y])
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
