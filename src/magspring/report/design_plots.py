"""Draw a design search and write its files: the power vs a_w trade-off plot, the design folder with ``tradeoff.png``.

Moved up from :mod:`magspring.studies.design` (studies return data; drawing is the report's job): the old paths
``magspring.studies.design.plot_tradeoff``, ``DesignResult.plot`` and ``DesignResult.write`` still work, with a
``DeprecationWarning``, until magspring 0.4.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from magspring.errors import InputError

if TYPE_CHECKING:
    from magspring.studies.design import DesignResult

__all__ = ["plot_tradeoff", "write_design"]


def plot_tradeoff(result: DesignResult, ax=None):
    """Harvested power [W] against ride comfort a_w [m/s^2]: every evaluated design, the Pareto front, the best
    design, the conventional baselines, the comfort limit and the physical road bound.

    Parameters
    ----------
    result : DesignResult
        From :func:`optimise_design` [-].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on [-] (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(10.0, 5.2))
    else:
        fig = ax.figure
    measure = result.limits.get("aw_measure", "exposure")
    ev = result.evaluations
    xs: list[float] = [float(result.limits["max_aw_m_s2"])]
    if not ev.empty:
        sim = ev[ev["simulated"].astype(bool)]
        ok = sim[sim["feasible_but_comfort"].astype(bool)] if "feasible_but_comfort" in sim else sim
        bad = sim.drop(ok.index)
        ax.scatter(bad["a_w_m_s2"], bad["mean_load_power_W"], s=8, c="0.8", marker="x",
                   label="evaluated: travel or road holding violated")
        ax.scatter(ok["a_w_m_s2"], ok["mean_load_power_W"], s=12, c="0.45", label="evaluated: other constraints met")
        xs += list(ok["a_w_m_s2"].dropna())
    pf = result.pareto
    if not pf.empty:
        ax.plot(pf["a_w_m_s2"], pf["mean_load_power_W"], "-o", c="tab:blue", ms=4, label="Pareto front")
    if result.feasible:
        ax.plot([result.a_w_m_s2], [result.mean_load_power_W], "*", c="tab:red", ms=14, label="best design")
    markers = iter(["s", "D", "^", "v", "P"])
    for name, row in result.baselines.iterrows():
        if str(name).startswith("magnetic"):
            continue
        x = row["a_w_exposure_m_s2"] if measure == "exposure" else row["a_w_worst_m_s2"]
        xs.append(float(x))
        ax.plot([x], [row["mean_load_power_W"]], next(markers, "o"), ms=7, mfc="none", label=f"baseline: {name}")
    ax.axhline(result.road_bound_W, ls="--", c="k",
               label=f"road bound {result.road_bound_W:.0f} W\n(Zuo & Zhang: pi^2 k_t Gd(n0) n0^2 V)")
    ax.axvline(result.limits["max_aw_m_s2"], ls=":", c="tab:red",
               label=f"a_w limit {result.limits['max_aw_m_s2']:g} m/s^2")
    finite = [x for x in xs if np.isfinite(x)]
    ax.set_xlim(0.0, 1.25 * max(finite))
    ax.set_xlabel(f"ISO 2631-1 a_w of the body [m/s^2] ({measure} over the speeds)")
    ax.set_ylabel("mean harvested (load) power [W], time-weighted")
    r = result.road
    ax.set_title(f"{result.limits['mass_kg']:g} kg corner, {r['road']}, "
                 f"{', '.join(f'{v:.0f}' for v in r['speeds_km_h'])} km/h")
    ax.set_ylim(bottom=0.0, top=1.1 * result.road_bound_W)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    return fig


def write_design(result: DesignResult, out_dir: str | os.PathLike) -> dict[str, str]:
    """Write a design atomically to ``out_dir``: ``design.json``, ``pareto.csv``, ``evaluations.csv``,
    ``runs.csv``, ``per_speed.csv``, ``baselines.csv``, ``design.nc`` (everything, NetCDF) and ``tradeoff.png``.

    Parameters
    ----------
    result : DesignResult
        From :func:`~magspring.studies.design.optimise_design` [-].
    out_dir : str or os.PathLike
        Existing or new folder [-] (created if its parent exists).

    Returns
    -------
    dict
        Paths written, by kind.
    """
    import json

    import matplotlib

    from magspring.io.results import atomic_savefig, atomic_write, atomic_write_text, to_jsonable, write_dataset

    d = Path(out_dir)
    if d.exists() and not d.is_dir():
        raise InputError(f"--out {str(d)!r} exists and is not a folder; give a folder for the design files")
    if not d.parent.is_dir():
        raise InputError(f"folder {str(d.parent)!r} for the design output does not exist; create it first")
    d.mkdir(exist_ok=True)
    out = {}
    out["json"] = str(atomic_write_text(d / "design.json", json.dumps(to_jsonable(result.to_dict()), indent=2,
                                                                       allow_nan=False)))
    for name, df in (("pareto", result.pareto), ("evaluations", result.evaluations), ("runs", result.runs),
                     ("per_speed", result.per_speed), ("baselines", result.baselines.reset_index())):
        out[name] = str(atomic_write(d / f"{name}.csv", lambda tmp, df=df: df.to_csv(tmp, index=False)))
    out["netcdf"] = str(write_dataset(result.to_dataset(), d / "design.nc"))
    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plot_tradeoff(result)
    try:
        out["plot"] = str(atomic_savefig(fig, d / "tradeoff.png"))
    finally:
        plt.close(fig)
    return out
