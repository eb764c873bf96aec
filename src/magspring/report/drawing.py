"""Drawing helpers shared by the report's figures.

A new pyplot-free figure, the line style of each model, panels that say "not computed", log axes that drop
non-positive values, long series as min/max envelopes, stacked time panels and (frequency, amplitude) maps.

Conventions: the paper's model as printed is drawn solid, the physical model dashed. Text that comes from data is
passed through ``_t`` (a ``$`` would start mathtext).
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

_MAX_POINTS = 4000  # per line: longer series are drawn as a min/max envelope of this many bins
_STYLE = {"paper": "-", "physical": "--"}
_LAYOUT = "constrained"


def _t(text: Any) -> str:
    """Data text safe for matplotlib: ``$`` would start mathtext (and can fail to parse)."""
    return str(text).replace("$", r"\$")


def _new(label: str, title: str, nrows: int = 1, ncols: int = 1, *, size: tuple[float, float] = (10.0, 6.0),
         sharex: bool = False) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=size, dpi=100, layout=_LAYOUT)
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=sharex)
    fig.set_label(label)
    fig.suptitle(_t(title), fontsize=11)
    return fig, axes


def _var(ds, name: str):
    """``ds[name]`` as a numeric DataArray, or None when it is missing or not numeric."""
    if ds is None or name not in getattr(ds, "variables", {}):
        return None
    da = ds[name]
    return da if da.dtype.kind in "iuf" else None


def _models(ds) -> list[Any]:
    if ds is not None and "model" in ds.dims:
        return [m.item() if hasattr(m, "item") else m for m in ds["model"].values]
    return [None]


def _sel(da, model):
    if da is None:
        return None
    if model is not None and "model" in da.dims:
        try:
            return da.sel(model=model)
        except (KeyError, ValueError):
            return None
    return da


def _label(da, fallback: str) -> str:
    if da is None:
        return fallback
    name = da.attrs.get("long_name") or da.name or fallback
    units = da.attrs.get("units")
    return _t(f"{name} [{units}]" if units else str(name))


def _not_computed(ax, what: str) -> None:
    ax.text(0.5, 0.5, _t(f"not computed: {what}"), ha="center", va="center", transform=ax.transAxes,
            fontsize=10, color="0.35")
    ax.set_xticks([])
    ax.set_yticks([])


def _style(model) -> str:
    return _STYLE.get(str(model), "-.")


def _mlabel(model) -> str:
    return {"paper": "paper model (as printed)", "physical": "physical model"}.get(str(model), _t(model))


def _decimate(x: np.ndarray, y: np.ndarray, n: int = _MAX_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """A min/max envelope of at most ~2n points that keeps every peak of a long series."""
    if x.size <= 2 * n:
        return x, y
    k = x.size // n
    m = (x.size // k) * k
    xb = x[:m].reshape(-1, k)
    yb = y[:m].reshape(-1, k)
    with np.errstate(invalid="ignore"):
        lo = np.nanmin(yb, axis=1) if np.isfinite(yb).any() else yb[:, 0]
        hi = np.nanmax(yb, axis=1) if np.isfinite(yb).any() else yb[:, 0]
    xs = np.repeat(xb[:, 0], 2)
    ys = np.column_stack([lo, hi]).ravel()
    return xs, ys


class _LogAxis:
    """Plot on a log axis only what is positive; say how many values were left out."""

    def __init__(self, ax, axis: str = "y") -> None:
        self.ax, self.axis, self.any_pos, self.dropped = ax, axis, False, 0

    def clean(self, v: np.ndarray) -> np.ndarray:
        v = np.asarray(v, dtype=float)
        bad = np.isfinite(v) & (v <= 0)
        self.dropped += int(np.count_nonzero(bad))
        self.any_pos |= bool(np.any(np.isfinite(v) & (v > 0)))
        return np.where(v > 0, v, np.nan)

    def finish(self) -> None:
        if self.any_pos:
            (self.ax.set_yscale if self.axis == "y" else self.ax.set_xscale)("log")
        if self.dropped:
            self.ax.text(0.99, 0.01, f"{self.dropped} non-positive value(s) not shown", ha="right", va="bottom",
                         transform=self.ax.transAxes, fontsize=7, color="0.4")


def _line_vars(ds, dim: str, preferred: Sequence[str]) -> list[str]:
    """Numeric variables over ``dim`` (and possibly ``model``): the preferred ones first, then the rest."""
    out = [v for v in preferred if _var(ds, v) is not None and dim in ds[v].dims]
    for v in ds.data_vars:
        da = ds[v]
        if v not in out and da.dtype.kind in "iuf" and dim in da.dims and set(da.dims) <= {dim, "model"}:
            out.append(str(v))
    return out


def _panel_labels(ax, da, fallback: str) -> None:
    """A stacked panel's quantity as its title (one line, the figure's width) and its unit as the y label.

    A long name as the y label of a short panel runs past the panel into its neighbours' labels (Figs. 10-11).
    """
    name = str(da.attrs.get("long_name") or da.name or fallback)
    units = da.attrs.get("units")
    ax.set_title(_t(textwrap.shorten(name, 150, placeholder=" ...")), fontsize=8, loc="left")
    ax.set_ylabel(_t(f"[{units}]") if units else "[-]", fontsize=8)


def _legend_below(fig: Figure, ax) -> None:
    """The models' legend outside the panels, under the last one: a dense record leaves no empty corner."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncols=len(handles), fontsize=8, frameon=False)


def _legend_outside(ax, fontsize: float = 7) -> None:
    """The legend to the right of the axes (constrained layout makes room): it never covers the data."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=fontsize, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def _time_panels(fig_label: str, title: str, ds, dim: str, preferred: Sequence[str], *,
                 window: tuple[float, float] | None = None, required: Sequence[str] = ()) -> Figure:
    names = _line_vars(ds, dim, preferred)
    missing = [v for v in required if v not in names]
    rows = max(1, len(names) + (1 if missing else 0))
    fig, axes = _new(fig_label, title, rows, 1, size=(10.0, 1.9 * rows + 1.0), sharex=bool(names))
    if dim not in ds.coords and dim not in ds.dims:
        _not_computed(axes[0, 0], f"the {dim} axis")
        return fig
    x_all = np.asarray(ds[dim].values, dtype=float)
    sel = np.ones(x_all.size, dtype=bool)
    if window is not None:
        sel = (x_all >= window[0]) & (x_all <= window[1])
    for i, v in enumerate(names):
        ax = axes[i, 0]
        drawn = False
        for m in _models(ds):
            da = _sel(ds[v], m)
            if da is None or dim not in da.dims or da.ndim != 1:
                continue
            y = np.asarray(da.values, dtype=float)[sel]
            if not np.isfinite(y).any():
                continue
            xs, ys = _decimate(x_all[sel], y)
            ax.plot(xs, ys, _style(m), lw=0.8, label=_mlabel(m) if m is not None else None)
            drawn = True
        if not drawn:
            _not_computed(ax, f"{v} (no finite values)")
            continue
        _panel_labels(ax, ds[v], v)
        ax.grid(True, alpha=0.3)
        if i == 0 and len(_models(ds)) > 1:
            _legend_below(fig, ax)
    if missing:
        _not_computed(axes[len(names), 0], ", ".join(missing))
    if names:
        axes[len(names) - 1, 0].set_xlabel(_label(ds[dim], dim))
    return fig


def _map(ax, da, xdim: str, ydim: str, *, threshold: float | None = None, log: bool = True) -> None:
    z = np.asarray(da.transpose(ydim, xdim).values, dtype=float)
    x = np.asarray(da[xdim].values, dtype=float)
    y = np.asarray(da[ydim].values, dtype=float)
    from matplotlib.colors import LogNorm

    pos = z[np.isfinite(z) & (z > 0)]
    if not pos.size:
        _not_computed(ax, f"{da.name} (no positive finite values)")
        return
    log = log and pos.max() > 10.0 * pos.min()  # a log colour scale only over more than a decade
    norm = LogNorm(vmin=pos.min(), vmax=pos.max()) if log else None
    zz = np.where(np.isfinite(z) & (z > 0), z, np.nan) if log else z
    mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(zz), shading="nearest", norm=norm, cmap="viridis")
    units = da.attrs.get("units")  # the quantity is in the panel title: the bar carries only the unit
    cb = ax.figure.colorbar(mesh, ax=ax, label=_t(f"[{units}]") if units else None, shrink=0.9)
    cb.ax.minorticks_off()
    if threshold is not None and x.size > 1 and y.size > 1 and np.nanmin(z) < threshold < np.nanmax(z):
        cs = ax.contour(x, y, np.ma.masked_invalid(z), levels=[threshold], colors="w", linewidths=1.2)
        ax.clabel(cs, fmt=lambda v: f"{v:g} m/s²", fontsize=7)
    if x.size > 1 and np.all(x > 0):
        ax.set_xscale("log")
    if y.size > 1 and np.all(y > 0):
        ax.set_yscale("log")
    ax.minorticks_off()  # minor log ticks on every panel and colour bar cost seconds of layout
    ax.set_xlabel(_label(da[xdim], xdim))
    ax.set_ylabel(_label(da[ydim], ydim))


def _grid_figure(ds, label: str, title: str, rows: Sequence[tuple[str, float | None]]) -> Figure:
    models = _models(ds)
    fig, axes = _new(label, title, len(rows), len(models), size=(5.2 * len(models) + 0.6, 3.6 * len(rows)))
    for i, (v, thr) in enumerate(rows):
        for j, m in enumerate(models):
            ax = axes[i, j]
            da = _sel(_var(ds, v), m)
            if da is None or not {"frequency", "amplitude"} <= set(da.dims) or da.ndim != 2:
                _not_computed(ax, v if m is None else f"{v} ({m})")
                continue
            _map(ax, da, "frequency", "amplitude", threshold=thr)
            what = str(da.attrs.get("long_name") or v)
            head = f"{_mlabel(m)}: {what}" if m is not None else what
            ax.set_title(_t(textwrap.fill(head, 60)), fontsize=9)
    return fig
