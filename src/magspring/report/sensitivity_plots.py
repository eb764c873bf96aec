"""Figure of the road-input sensitivity study: power against the profile band's upper edge, and the speed law.

Input: the dataset of :func:`magspring.studies.paper_sensitivity.band_sensitivity`. Drawn without pyplot, with the
conventions of :mod:`magspring.report.figures` (paper model solid, physical model dashed, log axes that drop
non-positive values and say so).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from magspring.report.drawing import _LogAxis, _new, _not_computed, _t, _var

__all__ = ["plot_sensitivity"]

_MODELS = (("paper", "paper model: 0.1125 mean |Eq. 11|", "-"), ("physical", "quarter car: load power", "--"))


def _legend_under(ax) -> None:
    """The legend under the axes (constrained layout makes room): it never covers the data."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=2, frameon=False)


def _band_panel(ax, ds) -> None:
    pw = _var(ds, "power")
    if pw is None or "choice" not in ds.coords or "case" not in pw.dims:
        _not_computed(ax, "power over the band cases")
        return
    rows = np.asarray(ds["choice"].values).astype(str) == "band x spacing"
    if not rows.any():
        _not_computed(ax, "band cases")
        return
    hi = np.asarray(ds["band_high"].values, float)
    dx = np.asarray(ds["dx"].values, float)
    speed = float(ds["speed"].values[0])
    lax = _LogAxis(ax)
    for m, lab, ls in _MODELS:
        y_all = np.asarray(pw.sel(model=m, speed=speed).values, float)
        for k, d in enumerate(sorted(set(dx[rows]), reverse=True)):
            sel = rows & (dx == d)
            order = np.argsort(hi[sel])
            ax.plot(hi[sel][order], lax.clean(y_all[sel][order]), ls, marker="os^v"[k % 4], ms=7 - 2 * (k % 3),
                    mfc="none" if k == 0 else f"C{k}", color=f"C{k}",
                    label=_t(f"{lab}, dx {d:g} m"))
        ax.plot([hi[0]], lax.clean(y_all[:1]), "k*", ms=11, label="base case (Table 3's road)" if m == "paper"
                else None)
    lax.finish()
    ax.set_xlabel("profile band upper edge [cycle/m]")
    ax.set_ylabel("mean power [W]")
    ax.set_title(_t(f"{speed:g} km/h, band from {float(ds['band_low'].values[0]):g} cycle/m"), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    _legend_under(ax)


def _law_panel(ax, ds) -> None:
    series = (("law_paper_accel", "paper model (Eq. 9), mean |y''|", "o-"),
              ("law_paper_rms", "paper model (Eq. 9), RMS y''", "^-"),
              ("law_tangent_rms", "paper model, tangent damping, RMS y''", "s--"),
              ("law_theory_rms", "linear response (derived), RMS", "k:"),
              ("law_road_accel", "road acceleration, mean |z''|", "x-."))
    got = [(n, lab, f) for n, lab, f in series if _var(ds, n) is not None and "law_speed" in ds[n].dims]
    if not got:
        _not_computed(ax, "the speed law")
        return
    x = np.asarray(ds["law_speed"].values, float)
    lax = _LogAxis(ax)
    for n, lab, f in got:
        ax.plot(x, lax.clean(ds[n].values), f, ms=4, lw=1.2, label=_t(lab))
    lax.finish()
    ax.set_xscale("log")
    p = ds.attrs.get("fitted_paper_accel_exponent")
    ax.set_title(_t(f"paper model mean |y''| ~ v^{float(p):.3g}" if p is not None else "speed law"), fontsize=9)
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("acceleration [m/s²]")
    ax.grid(True, which="both", alpha=0.3)
    _legend_under(ax)


def plot_sensitivity(ds) -> list[Figure]:
    """Road-input sensitivity: power against the band's upper edge (both models, log y), and the speed law.

    Parameters
    ----------
    ds : xarray.Dataset
        ``power`` [W] over ``case`` x ``model`` x ``speed`` with the case coordinates ``choice``,
        ``band_high`` [cycle/m], ``dx`` [m]; ``law_*`` [m/s^2] over ``law_speed`` [km/h] [-].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``sensitivity``).
    """
    fig, axes = _new("sensitivity", "Road-input sensitivity - the paper's equations with magspring's road input",
                     1, 2, size=(12.0, 6.0))
    if ds is None:
        _not_computed(axes[0, 0], "the dataset")
        _not_computed(axes[0, 1], "the dataset")
        return [fig]
    _band_panel(axes[0, 0], ds)
    _law_panel(axes[0, 1], ds)
    return [fig]
