"""Figure of the device study: demagnetisation margins, ride height against temperature, K_t over the stroke and
the stray field.

Input: the dataset of :func:`magspring.studies.device.device_study`. Drawn without pyplot, with the conventions of
:mod:`magspring.report.figures` (legends under the axes, never over the data).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from magspring.report.drawing import _new, _not_computed, _t, _var

__all__ = ["plot_device"]


def _legend_under(ax, ncols: int = 2) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=ncols, frameon=False)


def _margin_panel(ax, ds) -> None:
    m = _var(ds, "worst_margin")
    if m is None or not {"grade", "point", "temperature"} <= set(m.dims):
        _not_computed(ax, "demagnetisation margins")
        return
    points = [str(p) for p in ds["point"].values]
    x = np.arange(len(points))
    grades, temps = [str(g) for g in ds["grade"].values], [float(t) for t in ds["temperature"].values]
    width = 0.8 / max(len(grades) * len(temps), 1)
    k = 0
    for g in grades:
        for t in temps:
            y = np.asarray(m.sel(grade=g, temperature=t).transpose("point").values, float)
            xs = x + (k - 0.5 * (len(grades) * len(temps) - 1)) * width
            ax.bar(xs, y, width, label=_t(f"{g} at {t:g} C"), color=f"C{k}")
            for xi, yi in zip(xs, y, strict=True):  # the value on each bar (a margin near 0 has no visible bar)
                if np.isfinite(yi):
                    ax.annotate(f"{yi:+.2g}", (xi, yi), xytext=(0, 2 if yi >= 0 else -2), textcoords="offset points",
                                ha="center", va="bottom" if yi >= 0 else "top", fontsize=6, rotation=90)
            k += 1
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(x, [_t(p.replace("_", " ")) for p in points], fontsize=7)
    ax.set_ylabel("margin 1 - H_rev / H_cj [-]")
    ax.set_title("demagnetisation margin (< 0: irreversible loss)", fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    _legend_under(ax)


def _ride_panel(ax, ds) -> None:
    rh = _var(ds, "ride_height")
    if rh is None or "ride_temperature" not in rh.dims:
        _not_computed(ax, "ride height")
        return
    t = np.asarray(ds["ride_temperature"].values, float)
    for k, g in enumerate(ds["grade"].values if "grade" in rh.dims else [None]):
        y = rh.sel(grade=g).values if g is not None else rh.values
        ax.plot(t, np.asarray(y, float) * 1e3, "o-", color=f"C{2 * k}", label=_t(f"{g}" if g is not None else ""))
    ax.set_xlabel("magnet temperature [C]")
    ax.set_ylabel("static gap at 400 kg [mm]")
    ax.set_title("ride height against temperature", fontsize=9)
    ax.grid(True, alpha=0.3)
    _legend_under(ax)


def _kt_panel(ax, ds) -> None:
    kt = _var(ds, "k_t")
    if kt is None or "kt_gap" not in kt.dims:
        _not_computed(ax, "K_t over the stroke")
        return
    y = np.asarray(ds["kt_gap"].values, float) * 1e3
    ax.plot(y, np.asarray(kt.values, float), "s-", color="C0", label="winding K_t(y)")
    gap = _var(ds, "gap")
    if gap is not None and {"grade", "point", "temperature"} <= set(gap.dims):
        g0, t0 = str(ds["grade"].values[0]), float(ds["temperature"].values[0])
        y0 = float(gap.sel(grade=g0, point="static", temperature=t0).values)
        ax.axvline(y0 * 1e3, color="0.5", ls=":", label=_t(f"static gap ({g0}, {t0:g} C)"))
    ax.set_xlabel("gap y [mm]")
    ax.set_ylabel("K_t [N/A]")
    ax.set_title("coil coupling over the stroke", fontsize=9)
    ax.grid(True, alpha=0.3)
    _legend_under(ax)


def _stray_panel(ax, ds) -> None:
    sf = _var(ds, "stray_field")
    if sf is None or not {"direction", "distance"} <= set(sf.dims):
        _not_computed(ax, "stray field")
        return
    d = np.asarray(ds["distance"].values, float)
    for k, w in enumerate(ds["direction"].values):
        ax.plot(d, np.asarray(sf.sel(direction=w).values, float) * 1e3, "o-", color=f"C{k}",
                label=_t(f"{w}"))
    ax.axhline(0.5, color="r", ls="--", lw=1, label="0.5 mT implant guidance")
    ax.set_yscale("log")
    ax.set_xlabel("distance from the stack [m]")
    ax.set_ylabel("|B| [mT]")
    ax.set_title("stray field", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    _legend_under(ax, ncols=3)


def plot_device(ds) -> list[Figure]:
    """The device as built: margins, ride height, K_t(y) and stray field (four panels).

    Parameters
    ----------
    ds : xarray.Dataset
        ``worst_margin`` [-] over ``grade`` x ``point`` x ``temperature``; ``ride_height`` [m] over ``grade`` x
        ``ride_temperature`` [C]; ``k_t`` [N/A] over ``kt_gap`` [m]; ``stray_field`` [T] over ``direction`` x
        ``distance`` [m] [-].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``device``).
    """
    fig, axes = _new("device", "The device as built - the paper's N52 stack and a grade that survives", 2, 2,
                     size=(12.0, 10.0))
    if ds is None:
        for ax in axes.ravel():
            _not_computed(ax, "the dataset")
        return [fig]
    _margin_panel(axes[0, 0], ds)
    _ride_panel(axes[0, 1], ds)
    _kt_panel(axes[1, 0], ds)
    _stray_panel(axes[1, 1], ds)
    return [fig]
