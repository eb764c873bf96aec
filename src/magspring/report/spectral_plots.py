"""Figures of the frequency domain (:mod:`magspring.spectral`): Bode plots, output PSDs, and the report's check of
the linearised PSD against the time-domain Welch PSD (:func:`magspring.studies.spectral_check.spectral_check`).

* :func:`draw_bode`: magnitude and phase of the body acceleration, the suspension travel (the gap of a 1-DOF model),
  the dynamic tyre force and the coil current per unit road velocity (per unit base acceleration for a 1-DOF model),
  with the load-power gain ``sum_k w_k |H_k|^2`` and, on the body-acceleration panel, the ISO 2631-1 ``W_k``
  weighting (ISO 2631-1:1997, Annex A) and the weighted transfer function ``|W_k H|``;
* :func:`draw_response_psd`: the one-sided output PSDs per Hz of a
  :class:`~magspring.spectral.response.SpectralResponse` (log-log), with the ``W_k``-weighted body-acceleration PSD
  whose integral is ``a_w^2``;
* :func:`plot_spectral_check` and :func:`spectral_check_blocks`: the report's figure and table of the study.

Pure drawing functions: data in, a :class:`matplotlib.figure.Figure` out, no pyplot (safe under Agg); legends
under the axes (the conventions of :mod:`magspring.report.figures`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from magspring.report.drawing import _new, _not_computed, _t, _var

__all__ = ["bode_channels", "bode_figure", "draw_bode", "draw_response_psd", "frf_frequencies", "frf_input",
           "frf_peaks", "plot_spectral_check", "psd_figure", "spectral_check_blocks", "spectral_check_explanation"]

_BODY = ("body_acceleration", "heave_acceleration")
_TRAVEL = ("suspension_travel", "gap")
_LABELS = {"body_acceleration": "body acceleration (absolute)", "heave_acceleration": "body heave acceleration",
           "suspension_travel": "suspension travel", "gap": "gap (relative displacement)",
           "tyre_force": "dynamic tyre force", "coil_current": "coil current", "load_power": "load power"}


def _first(model, names: tuple[str, ...], corner: str | None) -> str | None:
    for n in names:
        if n in model.outputs:
            return n
        if corner is not None and f"{n}:{corner}" in model.outputs:
            return f"{n}:{corner}"
    return None


def frf_input(model) -> str:
    """The input quantity the frequency-domain figures use for ``model`` [-].

    Parameters
    ----------
    model : LinearModel
        [-].

    Returns
    -------
    str
        ``"velocity"`` (road velocity under a tyre) for a car, ``"acceleration"`` (base acceleration) for a 1-DOF
        model.
    """
    return "acceleration" if tuple(model.inputs) == ("base",) else "velocity"


def bode_channels(model) -> list[tuple[str, str]]:
    """The outputs the Bode plot and the peak table show, and their labels [-].

    Parameters
    ----------
    model : LinearModel
        [-].

    Returns
    -------
    list of (str, str)
        ``(output, label)``: the body (or heave) acceleration, the suspension travel (the gap of a 1-DOF model),
        the dynamic tyre force and the coil current where the model has them (a body car's of its first corner),
        then ``("load_power", ...)`` when the model has a load power.
    """
    corner = model.meta.get("corners", (None,))[0] if model.meta.get("corners") else None
    out = []
    for names in (_BODY, _TRAVEL, ("tyre_force",), ("coil_current",)):
        name = _first(model, names, corner)
        if name is not None:
            base, _, c = name.partition(":")
            out.append((name, _LABELS.get(base, base) + (f" ({c})" if c else "")))
    if "load_power" in model.powers:
        out.append(("load_power", "load power gain"))
    return out


def frf_frequencies(model, n: int = 1500) -> np.ndarray:
    """A geometric frequency grid for Bode plots and peaks: 0.1-100 Hz, widened to a decade below the slowest and
    five times the fastest oscillatory mode [Hz].

    Parameters
    ----------
    model : LinearModel
        [-].
    n : int, optional
        Number of frequencies [-].

    Returns
    -------
    ndarray
        Frequencies [Hz].
    """
    osc = [m["frequency_Hz"] for m in model.modes() if m["damped_frequency_Hz"] > 0.0]
    lo = min([0.1] + [0.1 * f for f in osc])
    hi = max([100.0] + [5.0 * f for f in osc])
    return np.geomspace(lo, hi, int(n))


def _gains(model, f: np.ndarray, kind: str) -> dict[str, np.ndarray]:
    """Complex FRF of each channel from the first input (the load power: its real gain ``sum w |H|^2``)."""
    H = model.frf(f, input=kind)[:, :, 0]
    out: dict[str, np.ndarray] = {}
    for name, _label in bode_channels(model):
        if name == "load_power":
            g = np.zeros(f.size)
            for o, w in model.powers["load_power"]:
                g = g + w * np.abs(H[:, model.output_index(o)]) ** 2
            out[name] = g
        else:
            out[name] = H[:, model.output_index(name)]
    return out


def _per(kind: str) -> str:
    return "m/s" if kind == "velocity" else "m/s^2"


def _unit(model, name: str, kind: str) -> str:
    if name == "load_power":
        return f"W/({_per(kind)})^2"
    return f"{model.units.get(name, '-')}/({_per(kind)})"


def frf_peaks(model, f: Any = None) -> list[dict[str, Any]]:
    """Resonance peaks (local maxima of ``|H|``) of each channel of :func:`bode_channels` [-].

    Parameters
    ----------
    model : LinearModel
        [-].
    f : array_like, optional
        Frequencies [Hz] (default :func:`frf_frequencies`).

    Returns
    -------
    list of dict
        ``output``, ``frequency_Hz`` [Hz], ``magnitude`` (per unit road velocity or base acceleration, see
        ``unit``), ``phase_deg`` [deg] (None for the load-power gain) and ``unit``; a channel with no interior
        maximum gives one row at its largest value with ``edge`` True.
    """
    ff = frf_frequencies(model) if f is None else np.asarray(f, dtype=float)
    kind = frf_input(model)
    rows = []
    for name, g in _gains(model, ff, kind).items():
        mag = np.abs(g)
        idx = [i for i in range(1, mag.size - 1) if mag[i] > mag[i - 1] and mag[i] >= mag[i + 1]]
        edge = not idx
        if edge:
            idx = [int(np.argmax(mag))]
        for i in idx:
            rows.append({"output": name, "frequency_Hz": float(ff[i]), "magnitude": float(mag[i]),
                         "phase_deg": None if name == "load_power" else float(np.degrees(np.angle(g[i]))),
                         "unit": _unit(model, name, kind), "edge": edge})
    return rows


def draw_bode(model, f: Any = None, *, title: str | None = None) -> Figure:
    """Bode plot of a linear model (module docstring): magnitude (log-log) over phase per channel, the ``W_k``
    weighting and ``|W_k H|`` on the body-acceleration panel.

    Parameters
    ----------
    model : LinearModel
        [-].
    f : array_like, optional
        Frequencies [Hz] (default :func:`frf_frequencies`).
    title : str, optional
        Figure title [-].

    Returns
    -------
    matplotlib.figure.Figure
        Labelled ``frf_bode``.
    """
    from magspring.metrics.weighting import weighting

    ff = frf_frequencies(model) if f is None else np.asarray(f, dtype=float)
    kind = frf_input(model)
    chans = bode_channels(model)
    gains = _gains(model, ff, kind)
    src = "road velocity" if kind == "velocity" else "base acceleration"
    if len(model.inputs) > 1:
        src += f" at contact {model.inputs[0]}"
    fig, axes = _new("frf_bode", title or f"{model.name}: transfer functions per unit {src}", 2, len(chans),
                     size=(3.3 * len(chans) + 1.0, 6.2), sharex=True)
    modes = [m["frequency_Hz"] for m in model.modes() if m["damped_frequency_Hz"] > 0.0]
    for j, (name, label) in enumerate(chans):
        ax, px = axes[0, j], axes[1, j]
        g = gains[name]
        mag = np.abs(g)
        ok = mag > 0
        ax.loglog(ff[ok], mag[ok], color="C0", lw=1.3, label="|H|" if name != "load_power" else "sum w |H|^2")
        ax.set_title(_t(label), fontsize=9)
        ax.set_ylabel(_t(f"[{_unit(model, name, kind)}]"), fontsize=8)
        for fm in modes:
            ax.axvline(fm, color="0.6", lw=0.6, ls=":")
        ax.grid(True, which="major", alpha=0.25)
        if name in _BODY or name.startswith("body_acceleration:"):
            wk = weighting(ff, "Wk")
            ax.loglog(ff[ok], (mag * wk)[ok], color="C3", lw=1.0, ls="--", label="|W_k H| (ISO 2631-1)")
            tw = ax.twinx()
            tw.semilogx(ff, wk, color="C2", lw=0.9, alpha=0.8, label="W_k weighting")
            tw.set_ylim(0.0, 1.25)
            tw.set_ylabel("|W_k| [-]", fontsize=8, color="C2")
            tw.tick_params(axis="y", labelsize=7, colors="C2")
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = tw.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.04), ncols=1,
                      frameon=False)
        ax.tick_params(labelsize=7)
        if name == "load_power":
            px.set_visible(False)
            ax.tick_params(labelbottom=True)
            ax.set_xlabel("frequency [Hz]", fontsize=8)
            continue
        px.semilogx(ff, np.degrees(np.unwrap(np.angle(g))), color="C1", lw=1.1)
        px.set_ylabel("phase [deg]", fontsize=8)
        px.set_xlabel("frequency [Hz]", fontsize=8)
        px.grid(True, which="major", alpha=0.25)
        px.tick_params(labelsize=7)
        for fm in modes:
            px.axvline(fm, color="0.6", lw=0.6, ls=":")
    return fig


def _masked(f: np.ndarray, y: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    keep = (f >= lo) & (f <= hi) & (y > 0) & np.isfinite(y)
    return f[keep], y[keep]


def draw_response_psd(resp, *, band: tuple[float, float] | None = None, title: str | None = None) -> Figure:
    """Output PSDs of a random response (module docstring): one-sided per Hz, log-log, the body acceleration with
    its ``W_k``-weighted PSD (integral ``a_w^2``), the travel, the tyre force and the load-power density.

    Parameters
    ----------
    resp : SpectralResponse
        From :func:`magspring.spectral.road_response` or another response function [-].
    band : (float, float), optional
        Frequencies drawn [Hz] (default :func:`frf_frequencies`' span, within the response's grid).
    title : str, optional
        Figure title [-].

    Returns
    -------
    matplotlib.figure.Figure
        Labelled ``frf_psd``.
    """
    model = resp.model
    f = np.asarray(resp.frequency, float)
    if band is None:
        grid = frf_frequencies(model, 8)
        band = (max(float(f[0]), float(grid[0])), min(float(f[-1]), float(grid[-1])))
    lo, hi = band
    chans = [(n, lab) for n, lab in bode_channels(model) if n != "load_power" and n != "coil_current"]
    if "load_power" in model.powers:
        chans.append(("load_power", "load power density"))
    s = resp.summary()
    exc = resp.excitation
    what = exc.get("level", exc.get("kind", ""))
    if "speed_m_per_s" in exc:
        what += f" at {3.6 * float(exc['speed_m_per_s']):.4g} km/h"
    head = f"{model.name}: output PSDs on {what}"
    if "a_w_m_s2" in s:
        head += f"; a_w {s['a_w_m_s2']:.3g} m/s^2"
    if "mean_load_power_W" in s:
        head += f", load power {s['mean_load_power_W']:.4g} W"
    fig, axes = _new("frf_psd", title or head, 1, len(chans), size=(3.4 * len(chans) + 0.8, 4.4))
    for j, (name, label) in enumerate(chans):
        ax = axes[0, j]
        if name == "load_power":
            g = np.zeros(f.size)
            for o, w in model.powers["load_power"]:
                g = g + w * resp.psd[o]
            unit = "W/Hz"
            total = resp.powers.get("load_power", math.nan)
            sub = f"mean {total:.4g} W"
        else:
            g = np.asarray(resp.psd[name], float)
            u = model.units.get(name, "-")
            unit = f"{u}^2/Hz" if "/" not in u and "^" not in u else f"({u})^2/Hz"
            sub = f"RMS {math.sqrt(resp.variance[name]):.3g} {model.units.get(name, '')}" \
                if math.isfinite(resp.variance[name]) else "RMS diverges (unbounded band)"
        x, y = _masked(f, g, lo, hi)
        if x.size:
            ax.loglog(x, y, color="C0", lw=1.3, label="PSD")
        else:
            _not_computed(ax, f"{name}: no positive PSD in the band")
            continue
        if name in resp.weighted_psd:
            xw, yw = _masked(f, np.asarray(resp.weighted_psd[name], float), lo, hi)
            if xw.size:
                ax.loglog(xw, yw, color="C3", lw=1.0, ls="--", label="W_k-weighted (area a_w^2)")
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=1, frameon=False)
        ax.set_title(_t(f"{label}\n{sub}"), fontsize=9)
        ax.set_xlabel("frequency [Hz]", fontsize=8)
        ax.set_ylabel(_t(f"one-sided PSD [{unit}]"), fontsize=8)
        ax.grid(True, which="major", alpha=0.25)
        ax.tick_params(labelsize=7)
    return fig


def bode_figure(model, path: str | Path, **kw: Any) -> Path:
    """Draw :func:`draw_bode` and write it atomically to ``path`` (PNG, SVG or PDF by suffix).

    Parameters
    ----------
    model : LinearModel
        [-].
    path : str or Path
        Output file [-].
    **kw
        Passed to :func:`draw_bode` [-].

    Returns
    -------
    Path
        The file written [-].
    """
    from magspring.io.results import atomic_savefig

    return Path(atomic_savefig(draw_bode(model, **kw), Path(path), dpi=150))


def psd_figure(resp, path: str | Path, **kw: Any) -> Path:
    """Draw :func:`draw_response_psd` and write it atomically to ``path`` (PNG, SVG or PDF by suffix).

    Parameters
    ----------
    resp : SpectralResponse
        [-].
    path : str or Path
        Output file [-].
    **kw
        Passed to :func:`draw_response_psd` [-].

    Returns
    -------
    Path
        The file written [-].
    """
    from magspring.io.results import atomic_savefig

    return Path(atomic_savefig(draw_response_psd(resp, **kw), Path(path), dpi=150))


# -- the report ---------------------------------------------------------------------------------------------------
_CHECK = (("body_acceleration", "body acceleration (absolute)", "(m/s^2)^2/Hz"),
          ("suspension_travel", "suspension travel", "m^2/Hz"))
_METRICS = (("a_w", "a_w [m/s^2]"), ("rms_body_acceleration", "RMS body acceleration [m/s^2]"),
            ("rms_travel", "RMS travel [m]"), ("rms_dynamic_tyre_force", "RMS dynamic tyre force [N]"),
            ("mean_load_power", "mean load power [W]"), ("mean_total_dissipation", "mean dissipated power [W]"))


def plot_spectral_check(ds) -> list[Figure]:
    """The report's frequency-domain check: the time-domain Welch PSD of the body acceleration and the suspension
    travel with its 95 % interval, beside the linearised (and the equivalent-linearised) closed-form PSD.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.spectral_check.spectral_check`: ``welch_<x>``, ``linear_<x>`` and
        ``equivalent_<x>`` over ``frequency`` [unit^2/Hz], ``welch_relative_se`` [-] [-].

    Returns
    -------
    list of matplotlib.figure.Figure
        One figure (``spectral_check``).
    """
    title = "Linearised PSD beside the time-domain Welch PSD: quarter car on an ISO 8608 road"
    if ds is not None and "road_class" in ds.attrs:
        title = (f"Linearised PSD beside the time-domain Welch PSD: quarter car, ISO 8608 class "
                 f"{ds.attrs['road_class']} at {float(ds.attrs.get('speed_m_per_s', math.nan)) * 3.6:.4g} km/h")
    fig, axes = _new("spectral_check", title, 1, 2, size=(11.0, 4.8))
    if ds is None or "frequency" not in getattr(ds, "dims", {}):
        for ax in axes.ravel():
            _not_computed(ax, "the frequency-domain check's dataset")
        return [fig]
    f = np.asarray(ds["frequency"].values, float)
    se = float(ds["welch_relative_se"].values) if "welch_relative_se" in ds else math.nan
    for ax, (name, label, unit) in zip(axes[0], _CHECK, strict=True):
        w = _var(ds, f"welch_{name}")
        if w is None:
            _not_computed(ax, f"the Welch PSD of the {label}")
            continue
        y = np.asarray(w.values, float)
        keep = (y > 0) & (f > 0)
        ax.loglog(f[keep], y[keep], color="0.25", lw=1.0, label="time domain (Welch)")
        if math.isfinite(se):
            ax.fill_between(f[keep], y[keep] * max(1.0 - 2.0 * se, 1e-3), y[keep] * (1.0 + 2.0 * se),
                            color="0.6", alpha=0.35, lw=0, label="Welch +-2 SE")
        for key, color, ls, lab in (("linear", "C0", "-", "linearised (tangent)"),
                                    ("equivalent", "C3", "--", "equivalent linearisation")):
            da = _var(ds, f"{key}_{name}")
            if da is None:
                continue
            g = np.asarray(da.values, float)
            ok = (g > 0) & (f > 0)
            ax.loglog(f[ok], g[ok], color=color, ls=ls, lw=1.3, label=lab)
        ax.set_title(_t(label), fontsize=9)
        ax.set_xlabel("frequency [Hz]", fontsize=8)
        ax.set_ylabel(_t(f"one-sided PSD [{unit}]"), fontsize=8)
        ax.grid(True, which="major", alpha=0.25)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=2, frameon=False)
    return [fig]


def spectral_check_blocks(ds) -> list[Any]:
    """The report's table of the check: a_w, RMS and mean powers by method, the time domain with its standard
    error, and the PSD convention [-].

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.spectral_check.spectral_check` [-].

    Returns
    -------
    list
        Report blocks (:mod:`magspring.report.blocks`).
    """
    from magspring.report.blocks import _P, _Table
    from magspring.report.numbers import NOT_COMPUTED, fmt_num

    if ds is None or "estimate" not in getattr(ds, "dims", {}):
        return [_P(f"Frequency-domain check: {NOT_COMPUTED}.")]
    methods = [str(m) for m in ds["estimate"].values]
    rows = []
    for key, label in _METRICS:
        if key not in ds:
            continue
        cells = []
        for m in methods:
            v = float(ds[key].sel({"estimate": m}).values)
            s = float(ds[f"{key}_se"].sel({"estimate": m}).values) if f"{key}_se" in ds else math.nan
            txt = fmt_num(v, 4) if math.isfinite(v) else NOT_COMPUTED
            cells.append(f"{txt} ± {fmt_num(s, 2)}" if math.isfinite(s) and math.isfinite(v) else txt)
        rows.append((label, *cells))
    out = [_Table(("Quantity", *methods), tuple(rows),
                  caption="Time domain (± batch-means standard error) against the closed-form spectral response")]
    if "psd_convention" in ds.attrs:
        out.append(_P(f"PSD convention: {ds.attrs['psd_convention']}."))
    if ds.attrs.get("equivalent_validity"):
        out.append(_P(f"Equivalent linearisation: {ds.attrs['equivalent_validity']}."))
    return out


def spectral_check_explanation(ds) -> str:
    """The report's paragraph on why the time-domain and the closed-form numbers differ, read from the check's
    dataset [-].

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`magspring.studies.spectral_check.spectral_check` [-].

    Returns
    -------
    str
        Plain text.
    """
    from magspring.report.numbers import NOT_COMPUTED, fmt_num

    if ds is None or "estimate" not in getattr(ds, "dims", {}):
        return f"The frequency-domain check was {NOT_COMPUTED}."

    def val(name: str, est: str) -> float:
        return float(ds[name].sel({"estimate": est}).values) if est in list(ds["estimate"].values) else math.nan

    td, lin = val("a_w", "time domain"), val("a_w", "linearised")
    se = val("a_w_se", "time domain")
    eq = val("a_w", "equivalent")
    off = abs(td - lin) / se if math.isfinite(se) and se > 0 else math.nan
    text = (f"The closed form integrates the linearised car's output PSDs over the road's band; the time-domain run "
            f"is one {fmt_num(float(ds.attrs.get('duration_s', math.nan)), 3)} s realisation of the nonlinear car "
            f"(the exact magnet force, end stops, friction, tyre lift-off). Its a_w is {fmt_num(abs(td - lin), 2)} "
            f"m/s^2 {'above' if td >= lin else 'below'} the linearised car's, {fmt_num(off, 2)} of the run's "
            f"standard errors: the scatter of a finite "
            f"record, and the spring's curvature that the tangent stiffness leaves out.")
    if math.isfinite(eq):
        text += (f" The equivalent linearisation, which replaces the tangent by the stiffness that fits the spring "
                 f"over the response's own Gaussian spread (and moves the mean gap), gives {fmt_num(eq, 4)} m/s^2.")
    text += (" The Welch estimate scatters by its own statistical error around the closed-form PSD (the shaded band "
             "is 2 standard errors of one bin); below the road's lowest frequency the Welch PSD shows the Hann "
             "window's leakage, not road content.")
    return text
