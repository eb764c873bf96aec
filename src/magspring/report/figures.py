"""Figures of the reproduction report: one function per study, ``plot_<name>(ds) -> list[Figure]``.

Each function takes the study's :class:`xarray.Dataset` (the schema of :mod:`magspring.studies.paper`) and returns
one or more :class:`matplotlib.figure.Figure` objects, built without pyplot (no global figure state, no backend
needed: they render with Agg when saved). Every figure has a file stem in its label (``fig.get_label()``, e.g.
``"fig5a"``, ``"fig11"``) and a title naming the paper figure it re-draws. A variable missing from the dataset
gives a panel that says "not computed" instead of an error, so a partial study still has its figures. The drawing
helpers they share (styles, panels, log axes, maps) are in ``magspring.report.drawing``.

Conventions: the paper's model as printed is drawn solid, the physical model dashed; published values are markers;
bounds are dotted. Log axes drop non-positive values (the paper model's Eq. (11) mean can be negative); the
panel then says how many values were not shown.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from magspring.report.device_plots import plot_device
from magspring.report.drawing import (
    _grid_figure,
    _label,
    _legend_outside,
    _LogAxis,
    _mlabel,
    _models,
    _new,
    _not_computed,
    _sel,
    _style,
    _t,
    _time_panels,
    _var,
)
from magspring.report.pays_plots import plot_pays
from magspring.report.sensitivity_plots import plot_sensitivity
from magspring.report.spectral_plots import plot_spectral_check

__all__ = [
    "FIGURES",
    "figure_caption",
    "plot_fig3",
    "plot_fig5",
    "plot_fig6",
    "plot_fig7",
    "plot_fig8",
    "plot_fig9",
    "plot_fig10",
    "plot_fig13",
    "plot_forensics",
    "plot_generic",
    "plot_study",
    "plot_table3",
]

COMFORT = 0.315


def figure_caption(fig: Figure) -> str:
    """The title of a report figure (its caption in the report).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure of this module [-].

    Returns
    -------
    str
    """
    st = getattr(fig, "_suptitle", None)
    return st.get_text().replace(r"\$", "$") if st is not None else fig.get_label()


# ------------------------------------------------------------------------------------------------------------------
# one function per study
# ------------------------------------------------------------------------------------------------------------------
def plot_fig3(ds) -> list[Figure]:
    """Fig. 3: restoring force against normalised displacement for the four kinds of spring.

    Parameters
    ----------
    ds : xarray.Dataset
        ``force`` [-] over ``spring`` and ``x`` [-].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``fig3``).
    """
    fig, axes = _new("fig3", "Fig. 3 - restoring force of linear, 2nd-order, Duffing and magnetic springs",
                     size=(8.0, 5.0))
    ax = axes[0, 0]
    f = _var(ds, "force")
    if f is None or "x" not in f.dims:
        _not_computed(ax, "force")
        return [fig]
    x = np.asarray(ds["x"].values, dtype=float)
    springs = [s.item() for s in ds["spring"].values] if "spring" in f.dims else [None]
    names = {"linear": "linear", "second_order": "2nd order (x + x^2)", "duffing": "Duffing (x + x^3)",
             "magnetic": "magnetic, exact charge model", "magnetic_eq1": "magnetic, Eq. (1) as printed"}
    top = 0.0
    for s in springs:
        y = np.asarray((f.sel(spring=s) if s is not None else f).values, dtype=float)
        ax.plot(x, y, lw=1.5, ls="--" if s == "magnetic_eq1" else "-",
                label=_t(names.get(str(s), s)) if s is not None else None)
        if s != "magnetic_eq1" and np.isfinite(y).any():
            top = max(top, float(np.nanmax(y)))
    if top > 0:  # Eq. (1) diverges at contact: keep the scale of the finite curves (it leaves the frame)
        ax.set_ylim(min(0.0, float(np.nanmin(f.values))) - 0.05 * top, 1.15 * top)
    lo = -0.25 if np.nanmin(x) < 0 else 0.0
    ax.axvspan(lo, 0.25, color="0.9", zorder=0, label="|x| < 25 % (paper: roughly equivalent)")
    ax.set_xlabel(_label(ds["x"], "normalised displacement x [-]"))
    ax.set_ylabel(_label(f, "restoring force [-]"))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return [fig]


def plot_fig5(ds) -> list[Figure]:
    """Fig. 5: mean response over the sinusoidal (frequency, amplitude) grid, comfort and power.

    Parameters
    ----------
    ds : xarray.Dataset
        ``mean_abs_relative_acceleration``, ``a_w`` [m/s^2] and ``recoverable_power``, ``electrical_power`` [W]
        over ``model``, ``frequency`` [Hz] and ``amplitude`` [m/s^2].

    Returns
    -------
    list of matplotlib.figure.Figure
        ``fig5a`` (comfort: the paper's mean ``|y''|`` and the ISO a_w, 0.315 m/s^2 contour) and ``fig5b`` (power).
    """
    thr = float(ds.attrs.get("comfort_threshold_m_s2", COMFORT)) if ds is not None else COMFORT
    a = _grid_figure(ds, "fig5a", "Fig. 5a - response acceleration (comfort level); white line: "
                     f"{thr:g} m/s² threshold; blank cells: no value (run ended early, see status)",
                     [("mean_abs_relative_acceleration", thr), ("a_w", thr)])
    b = _grid_figure(ds, "fig5b", "Fig. 5b - recoverable power; blank cells: no value (run ended early, see "
                     "status)", [("recoverable_power", None), ("electrical_power", None)])
    return [a, b]


def plot_fig6(ds) -> list[Figure]:
    """Fig. 6: time-domain response to a 10 m/s^2, 10 Hz sinusoid.

    Parameters
    ----------
    ds : xarray.Dataset
        ``excitation``, ``gap``, ``relative_acceleration``, ``recoverable_power``, ``electrical_power`` over
        ``model`` and ``time`` [s].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``fig6``).
    """
    f = ds.attrs.get("frequency_Hz", "?") if ds is not None else "?"
    a = ds.attrs.get("amplitude_m_s2", "?") if ds is not None else "?"
    pref = ("excitation", "gap", "relative_acceleration", "recoverable_power", "electrical_power")
    return [_time_panels("fig6", f"Fig. 6 - time response to a sinusoid of {a} m/s² at {f} Hz", ds, "time", pref,
                         required=pref)]


def plot_fig7(ds) -> list[Figure]:
    """Fig. 7: band-limited white noise, (a) the 500 s envelope and (b) a 0.5 s zoom.

    Parameters
    ----------
    ds : xarray.Dataset
        ``excitation_min``/``_max`` and ``recoverable_power_min``/``_max`` over ``model`` and ``time_bin``; the
        zoom's signals over ``model`` and ``time`` [s]; per-model means and peaks; attr ``white_noise_bound_W``.

    Returns
    -------
    list of matplotlib.figure.Figure
        ``fig7a`` (envelope, with the mean powers and the m G/4 bound) and ``fig7b`` (zoom).
    """
    fig, axes = _new("fig7a", "Fig. 7a - white noise 0-2 kHz, 9.8e-4 g²/Hz: envelope over the record", 2, 1,
                     size=(10.0, 6.0), sharex=True)
    bound = ds.attrs.get("white_noise_bound_W") if ds is not None else None
    for i, base in enumerate(("excitation", "recoverable_power")):
        ax = axes[i, 0]
        lo, hi = _var(ds, f"{base}_min"), _var(ds, f"{base}_max")
        if lo is None or hi is None or "time_bin" not in lo.dims:
            _not_computed(ax, f"{base}_min / {base}_max")
            continue
        tb = ds["time_bin"]
        x = np.asarray(tb.values, dtype=float) if tb.dtype.kind in "iuf" else np.arange(tb.size, dtype=float)
        for m in _models(ds):
            l_, h_ = _sel(lo, m), _sel(hi, m)
            if l_ is None or h_ is None:
                continue
            ax.fill_between(x, np.asarray(l_.values, float), np.asarray(h_.values, float), alpha=0.45,
                            label=_mlabel(m) if m is not None else None, step="mid")
            if base == "recoverable_power":
                mean = _sel(_var(ds, "mean_recoverable_power"), m)
                if mean is not None and mean.ndim == 0 and np.isfinite(float(mean)):
                    ax.axhline(float(mean), ls=_style(m), color="k", lw=0.8,
                               label=f"mean, {_mlabel(m)}: {float(mean):.4g} W")
        if base == "recoverable_power":
            ax.axhline(3.7e3, color="C3", ls="--", lw=1.0, label="paper: mean 3.7 kW")
            ax.axhline(15e3, color="C3", ls=":", lw=1.0, label="paper: peaks 15 kW")
            if isinstance(bound, (int, float, np.floating)) and math.isfinite(float(bound)):
                ax.axhline(float(bound), ls=":", color="C2", lw=1.2, label=f"bound m G/4 = {float(bound):.3g} W")
        units = hi.attrs.get("units")
        ax.set_ylabel(_t(f"{base.replace('_', ' ')}, min-max per bin" + (f" [{units}]" if units else "")),
                      fontsize=8)
        ax.grid(True, alpha=0.3)
        _legend_outside(ax)
    axes[1, 0].set_xlabel(_label(ds["time_bin"], "time [s]") if ds is not None and "time_bin" in ds.coords
                          else "time [s]")
    pref = ("excitation", "gap", "relative_acceleration", "recoverable_power", "electrical_power")
    span = ""
    if ds is not None and "time" in ds.coords and ds["time"].size > 1:
        t = np.asarray(ds["time"].values, dtype=float)
        span = f" ({t[-1] - t[0]:.3g} s)"
    zoom = _time_panels("fig7b", f"Fig. 7b - zoomed view{span}", ds, "time", pref, required=("excitation",))
    return [fig, zoom]


def plot_fig8(ds) -> list[Figure]:
    """Fig. 8: IRI per segment along the road.

    Parameters
    ----------
    ds : xarray.Dataset
        ``start``, ``end`` [m] and ``iri`` [m/km] over ``segment``; attrs ``mean_iri_m_per_km``, ``synthetic``.

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``fig8``).
    """
    synth = bool(ds.attrs.get("synthetic", 0)) if ds is not None else False
    title = "Fig. 8 - IRI of the road" + (" (SYNTHETIC stand-in: the paper's Queensland record is not available)"
                                          if synth else "")
    fig, axes = _new("fig8", title, size=(10.0, 4.5))
    ax = axes[0, 0]
    s, e, iri = _var(ds, "start"), _var(ds, "end"), _var(ds, "iri")
    if s is None or e is None or iri is None:
        _not_computed(ax, "start / end / iri")
        return [fig]
    s_km, e_km = np.asarray(s.values, float) / 1e3, np.asarray(e.values, float) / 1e3
    v = np.asarray(iri.values, float)
    ax.hlines(v, s_km, e_km, lw=1.5)
    mean = ds.attrs.get("mean_iri_m_per_km")
    if isinstance(mean, (int, float, np.floating)):
        ax.axhline(float(mean), color="C1", ls="--", lw=1, label=f"mean {float(mean):.3g} m/km (paper: 2.79)")
    for val in (19.95, 13.45):
        ax.axhline(val, color="C3", ls=":", lw=0.8)
    ax.plot([], [], "C3:", label="paper's spikes 19.95, 13.45 m/km")
    ax.set_xlabel("distance [km]")
    ax.set_ylabel(_label(iri, "IRI [m/km]"))
    ax.grid(True, alpha=0.3)
    _legend_outside(ax, fontsize=8)
    return [fig]


def plot_fig9(ds) -> list[Figure]:
    """Fig. 9: average frequency of hitting a roughness feature against speed.

    Parameters
    ----------
    ds : xarray.Dataset
        ``hit_frequency`` [Hz] over ``definition`` and ``speed`` [km/h].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``fig9``).
    """
    fig, axes = _new("fig9", "Fig. 9 - frequency of hitting a road feature against speed", size=(8.0, 5.0))
    ax = axes[0, 0]
    hf = _var(ds, "hit_frequency")
    if hf is None or "speed" not in hf.dims:
        _not_computed(ax, "hit_frequency")
        return [fig]
    x = np.asarray(ds["speed"].values, float)
    defs = [d.item() for d in ds["definition"].values] if "definition" in hf.dims else [None]
    for d in defs:
        y = hf.sel(definition=d) if d is not None else hf
        ax.plot(x, np.asarray(y.values, float), lw=1.5, label=_t(d) if d is not None else None)
    ax.axhspan(0.1, 10.0, color="0.92", zorder=0, label="paper: 0.1 Hz-10 Hz")
    ax.set_xlabel(_label(ds["speed"], "speed [km/h]"))
    ax.set_ylabel(_label(hf, "hit frequency [Hz]"))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return [fig]


def plot_fig10(ds) -> list[Figure]:
    """Figs. 10 and 11: the road at 50 km/h in the time domain, whole run and zoom (attr ``zoom_s``).

    Parameters
    ----------
    ds : xarray.Dataset
        ``excitation``, ``relative_acceleration``, ``body_acceleration`` [m/s^2] and ``power`` [W] over
        ``model`` and ``time`` [s].

    Returns
    -------
    list of matplotlib.figure.Figure
        ``fig10`` and ``fig11`` (the zoom; "not computed" without ``zoom_s``).
    """
    v = ds.attrs.get("speed_kmh", 50) if ds is not None else 50
    pref = ("excitation", "relative_acceleration", "body_acceleration", "power")
    a = _time_panels("fig10", f"Fig. 10 - one suspension on the road at {v} km/h", ds, "time", pref,
                     required=pref)
    z = ds.attrs.get("zoom_s") if ds is not None else None
    if isinstance(z, str):  # a dataset read back from netCDF keeps the list as its JSON text
        try:
            z = json.loads(z)
        except ValueError:
            z = None
    try:
        t0, t1 = (float(q) for q in np.asarray(z, dtype=float).ravel()[:2])
        ok = math.isfinite(t0) and math.isfinite(t1) and t1 > t0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        fig, axes = _new("fig11", "Fig. 11 - zoomed view", size=(10.0, 3.0))
        _not_computed(axes[0, 0], "the zoom window (attr zoom_s)")
        return [a, fig]
    b = _time_panels("fig11", f"Fig. 11 - zoomed view, {t0:g}-{t1:g} s", ds, "time", pref, window=(t0, t1),
                     required=pref)
    return [a, b]


def plot_table3(ds) -> list[Figure]:
    """Fig. 12 / Table 3: average response acceleration and power against speed, with the physical bounds.

    Parameters
    ----------
    ds : xarray.Dataset
        Over ``speed`` [km/h]: ``paper_accel``, ``paper_model_accel``, ``physical_a_w`` [m/s^2];
        ``paper_power``, ``paper_model_power``, ``physical_power``, ``physical_dissipated``, ``road_bound``,
        ``propulsion_power`` [W].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``fig12``).
    """
    fig, axes = _new("fig12", "Fig. 12 / Table 3 - average response acceleration and power against speed "
                     "(one suspension, 400 kg)", 1, 2, size=(12.0, 5.0))
    if ds is None or "speed" not in ds.coords:
        _not_computed(axes[0, 0], "the speed axis")
        _not_computed(axes[0, 1], "the speed axis")
        return [fig]
    x = np.asarray(ds["speed"].values, float)
    panels = (
        (axes[0, 0], (("paper_accel", "published (Table 3)", "ko", None), ("paper_model_accel",
                      "paper model (as printed)", "-", None), ("physical_a_w", "physical model, ISO a_w", "--",
                                                               None)), "acceleration [m/s²]", True),
        (axes[0, 1], (("paper_power", "published (Table 3)", "ko", None), ("paper_model_power",
                      "paper model (as printed)", "-", None), ("physical_power", "physical: load power", "--", None),
                      ("physical_dissipated", "physical: all dissipation", "--", None),
                      ("road_bound", "road bound (Zuo & Zhang)", ":", None),
                      ("propulsion_power", "propulsion, 1600 kg car", "-.", None)), "power [W]", False),
    )
    for ax, series, ylabel, comfort in panels:
        lax = _LogAxis(ax)
        missing = []
        for name, lab, fmt, _ in series:
            da = _var(ds, name)
            if da is None or da.dims != ("speed",):
                missing.append(name)
                continue
            ax.plot(x, lax.clean(da.values), fmt, lw=1.3, ms=4, label=lab)
        if comfort:
            ax.axhline(COMFORT, color="C3", lw=0.8, ls=":", label="0.315 m/s² (Table 1)")
            lax.any_pos = True
        lax.finish()
        if missing:
            ax.text(0.01, 0.99, _t("not computed: " + ", ".join(missing)), transform=ax.transAxes, va="top",
                    fontsize=7, color="0.35")
        ax.set_xlabel(_label(ds["speed"], "speed [km/h]"))
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        _legend_outside(ax)
    return [fig]


def plot_fig13(ds) -> list[Figure]:
    """Fig. 13: average response acceleration and power against the mass on one suspension, 50 and 100 km/h.

    Parameters
    ----------
    ds : xarray.Dataset
        ``paper_model_accel``, ``physical_a_w`` [m/s^2], ``paper_model_power``, ``physical_power``,
        ``road_bound`` [W] over ``speed`` [km/h] and ``mass`` [kg].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``fig13``).
    """
    fig, axes = _new("fig13", "Fig. 13 - average response against the mass on one suspension", 1, 2,
                     size=(12.0, 5.0))
    if ds is None or "mass" not in ds.coords:
        _not_computed(axes[0, 0], "the mass axis")
        _not_computed(axes[0, 1], "the mass axis")
        return [fig]
    x = np.asarray(ds["mass"].values, float)
    speeds = [s.item() for s in ds["speed"].values] if "speed" in ds.dims else [None]
    for ax, series, ylabel in (
        (axes[0, 0], (("paper_model_accel", "paper model", "-"), ("physical_a_w", "physical a_w", "--")),
         "acceleration [m/s²]"),
        (axes[0, 1], (("paper_model_power", "paper model", "-"), ("physical_power", "physical load power", "--"),
                      ("road_bound", "road bound", ":")), "power [W]"),
    ):
        lax = _LogAxis(ax)
        missing = []
        for name, lab, fmt in series:
            da = _var(ds, name)
            if da is None or "mass" not in da.dims:
                missing.append(name)
                continue
            for k, s in enumerate(speeds):
                y = da.sel(speed=s) if s is not None and "speed" in da.dims else da
                if y.ndim != 1:
                    continue
                ax.plot(x, lax.clean(y.values), fmt, color=f"C{k}", lw=1.3,
                        label=f"{lab}, {s:g} km/h" if s is not None else lab)
        lax.finish()
        if missing:
            ax.text(0.01, 0.99, _t("not computed: " + ", ".join(missing)), transform=ax.transAxes, va="top",
                    fontsize=7, color="0.35")
        ax.set_xlabel(_label(ds["mass"], "mass [kg]"))
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        _legend_outside(ax)
    return [fig]


def plot_forensics(ds) -> list[Figure]:
    """Table 3 forensics: every interpretation's speed exponents, and the best one against the printed table.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.forensics.table3_forensics` [-].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``forensics``).
    """
    fig, axes = _new("forensics", "Table 3 forensics - which reading of the paper reproduces its speed sweep",
                     1, 2, size=(12.0, 5.0))
    ax = axes[0, 0]
    ea, ep = _var(ds, "accel_exponent"), _var(ds, "power_exponent")
    if ea is None or ep is None:
        _not_computed(ax, "accel_exponent / power_exponent")
    else:
        ax.scatter(np.asarray(ea.values, float), np.asarray(ep.values, float), s=12, alpha=0.6,
                   label="interpretations")
        pa, pp = ds.attrs.get("paper_accel_exponent"), ds.attrs.get("paper_power_exponent")
        if pa is not None and pp is not None:
            ax.plot([float(pa)], [float(pp)], "r*", ms=14, label=f"paper: v^{float(pa):.2f}, v^{float(pp):.2f}")
        ax.set_xlabel("acceleration exponent n (a ~ v^n) [-]")
        ax.set_ylabel("power exponent n (P ~ v^n) [-]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    ax = axes[0, 1]
    try:
        from magspring.studies.forensics import best_match

        best = best_match(ds)
        per = best.per_row
    except Exception as exc:  # a partial dataset: say so in the panel
        _not_computed(ax, f"best match ({type(exc).__name__})")
        return [fig]
    x = np.asarray(per["speed"].values, float)
    lax = _LogAxis(ax)
    for name, lab, fmt in (("ratio_accel", "acceleration / printed", "o-"), ("ratio_power", "power / printed",
                                                                                "s--")):
        ax.plot(x, lax.clean(per[name].values), fmt, ms=4, label=lab)
    ax.axhline(1.0, color="k", lw=0.8)
    lax.any_pos = True
    lax.finish()
    ax.set_title(_t(f"best: {best.name}"), fontsize=8)
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("ratio to Table 3 [-]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return [fig]


def plot_generic(ds, name: str = "study") -> list[Figure]:
    """A fallback for a study without its own plot: up to six numeric variables against their first axis.

    Parameters
    ----------
    ds : xarray.Dataset
        Any dataset [-].
    name : str, optional
        File stem of the figure [-].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (label ``name``).
    """
    names = [str(v) for v in ds.data_vars if ds[v].dtype.kind in "iuf" and ds[v].ndim >= 1][:6]
    fig, axes = _new(name, _t(ds.attrs.get("title", name)), max(1, len(names)), 1,
                     size=(9.0, 2.2 * max(1, len(names)) + 1))
    if not names:
        _not_computed(axes[0, 0], "numeric variables")
        return [fig]
    for i, v in enumerate(names):
        da = ds[v]
        dim = da.dims[-1]
        x = np.asarray(da[dim].values, float) if da[dim].dtype.kind in "iuf" else np.arange(da.sizes[dim])
        y = np.asarray(da.values, float).reshape(-1, da.sizes[dim])[:8]
        for row in y:
            axes[i, 0].plot(x, row, lw=1)
        axes[i, 0].set_ylabel(_label(da, v), fontsize=8)
        axes[i, 0].set_xlabel(_t(dim), fontsize=8)
    return [fig]


FIGURES: dict[str, Callable[[Any], list[Figure]]] = {
    "fig3": plot_fig3,
    "fig5": plot_fig5,
    "fig6": plot_fig6,
    "fig7": plot_fig7,
    "fig8": plot_fig8,
    "fig9": plot_fig9,
    "fig10": plot_fig10,
    "table3": plot_table3,
    "sensitivity": plot_sensitivity,
    "device": plot_device,
    "fig13": plot_fig13,
    "forensics": plot_forensics,
    "pays": plot_pays,
    "spectral": plot_spectral_check,
}
"""The plot function of each study, by study name."""


def plot_study(name: str, ds) -> list[Figure]:
    """The figures of study ``name`` (:data:`FIGURES`, or :func:`plot_generic` for an unknown study).

    Parameters
    ----------
    name : str
        Study name [-].
    ds : xarray.Dataset
        Its dataset [-].

    Returns
    -------
    list of matplotlib.figure.Figure
    """
    fn = FIGURES.get(name)
    return fn(ds) if fn is not None else plot_generic(ds, name)
