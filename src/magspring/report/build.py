"""The reproduction report: the paper's published numbers beside this run's, as HTML and Markdown.

:func:`build_report` turns the studies' datasets (:mod:`magspring.studies.paper`) into

* ``report.html``: one self-contained file (figures embedded as base64 PNG, inline CSS, no script, no external
  URL) that opens in any browser;
* ``report.md``: the same content in Markdown, with the figures as ``figures/<stem>.png`` next to it;
* ``figures/<stem>.png`` and ``.svg`` for every figure (:mod:`magspring.report.figures`).

Organisation of the report
--------------------------
1. A header (magspring version, time, options) and the list of studies with their status.
2. **Summary**: every number the paper publishes (:data:`magspring.report.paper_values.PAPER_VALUES`), exactly as
   printed, with this run's paper-model value, the physical-model value, each one's ratio to the printed number,
   and the physical bound where one applies (grouped: results and claims, stated inputs, Tables 1-2, cited).
3. One section per study (Fig. 3, 5, 6, 7, 8, 9, 10-11, Table 3 / Fig. 12, Fig. 13, the Table 3 forensics): the
   published values with section and equation, this run's values, the figures, a paragraph on why the numbers
   differ, the interpretation choices, and the dataset's variables and attributes.
4. Tables 1 and 2 as printed, beside magspring's comfort bands.

All text that comes from data (titles, attributes, choices, error messages) is escaped with :func:`html.escape`
(Markdown too, where a renderer would pass HTML through), so data is never markup. Values that a dataset lacks
are shown as "not computed"; inputs a dataset does not record as "not recorded".
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import io
import json
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.report import paper_values as PV

__all__ = [
    "STUDY_ORDER",
    "FigureImage",
    "Ours",
    "ReportFiles",
    "StudyInfo",
    "build_report",
    "explanation",
    "fmt_num",
    "ordered",
    "ours_for",
    "render_figures",
    "render_html",
    "render_markdown",
    "report_blocks",
]

STUDY_ORDER: tuple[str, ...] = ("fig3", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "table3", "fig13",
                                "forensics")
"""The report's order of the paper's studies (others follow in the order given)."""

_DEFAULT_TITLES: dict[str, tuple[str, str]] = {
    "fig3": ("Restoring force of the spring types", "Fig. 3, section 2.1"),
    "fig5": ("Sinusoidal excitation: comfort and recoverable power", "Fig. 5, section 3.2"),
    "fig6": ("Time response to a 10 m/s^2, 10 Hz sinusoid", "Fig. 6, section 3.2"),
    "fig7": ("Band-limited white noise", "Fig. 7, section 3.2"),
    "fig8": ("IRI of the road", "Fig. 8, section 3.3"),
    "fig9": ("Frequency of hitting a road feature", "Fig. 9, section 3.3"),
    "fig10": ("The road at 50 km/h in the time domain", "Figs. 10 and 11, section 3.3"),
    "table3": ("Average response and power against speed", "Table 3 and Fig. 12, section 3.3"),
    "fig13": ("Average response against the mass", "Fig. 13, section 3.3"),
    "forensics": ("Table 3 forensics: which reading reproduces the table", "Table 3, section 3.3"),
}
NOT_COMPUTED = "not computed"
NOT_RECORDED = "not recorded"
_DASH = "—"
_G = 9.80665


# ------------------------------------------------------------------------------------------------------------------
# records
# ------------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StudyInfo:
    """What the report knows about one study besides its dataset.

    Parameters
    ----------
    name : str
        Study name (``"fig5"``) [-].
    title : str
        Title [-].
    paper_ref : str
        Where in the paper (``"Fig. 5, section 3.2"``) [-].
    status : str
        ``"ok"``, ``"failed"`` or ``"not run"`` [-].
    error : str, optional
        The error of a failed study [-].
    elapsed_s : float, optional
        Wall time of the study [s].
    files : tuple of str, optional
        Files written for it, relative to the report folder [-].
    """

    name: str
    title: str
    paper_ref: str
    status: str = "ok"
    error: str | None = None
    elapsed_s: float | None = None
    files: tuple[str, ...] = ()


@dataclass(frozen=True)
class FigureImage:
    """One rendered figure.

    Parameters
    ----------
    study : str
        Study name [-].
    stem : str
        File stem (``"fig5a"``) [-].
    caption : str
        Caption (the figure's title) [-].
    png : bytes
        The PNG image [-].
    png_path : str, optional
        PNG file relative to the report folder [-].
    svg_path : str, optional
        SVG file relative to the report folder [-].
    """

    study: str
    stem: str
    caption: str
    png: bytes = field(repr=False)
    png_path: str | None = None
    svg_path: str | None = None


@dataclass(frozen=True)
class ReportFiles:
    """The files :func:`build_report` wrote.

    Attributes
    ----------
    html : pathlib.Path
        ``report.html`` [-].
    markdown : pathlib.Path
        ``report.md`` [-].
    figures : tuple of pathlib.Path
        Every PNG and SVG [-].
    """

    html: Path
    markdown: Path
    figures: tuple[Path, ...] = ()


Value = float | tuple[float, float] | str | None


@dataclass(frozen=True)
class Ours:
    """This run's values for one published number.

    Parameters
    ----------
    paper : float, (float, float), str or None
        The paper model as printed: a value [SI], a range [SI], a text, or None (not computed) [-].
    physical : float, (float, float), str or None
        The physical model, as ``paper`` [-].
    bound : str, optional
        The physical bound and the scale that apply, as text [-].
    note : str, optional
        How the value was read [-].
    """

    paper: Value = None
    physical: Value = None
    bound: str = ""
    note: str = ""


# ------------------------------------------------------------------------------------------------------------------
# number formatting
# ------------------------------------------------------------------------------------------------------------------
def fmt_num(x: Any, sig: int = 4) -> str:
    """A number in the paper's style: ``0.005213``, ``10480``, ``7.812 × 10^-6`` [-].

    Parameters
    ----------
    x : float
        The number [-]; None or non-finite gives ``"not computed"``.
    sig : int, optional
        Significant digits [-].

    Returns
    -------
    str
    """
    try:
        v = float(x)
    except (TypeError, ValueError):
        return NOT_COMPUTED
    if not math.isfinite(v):
        return NOT_COMPUTED if math.isnan(v) else ("∞" if v > 0 else "-∞")
    if v == 0.0:
        return "0"
    e = math.floor(math.log10(abs(v)))
    if e < -3 or e >= 7:
        m = v / 10.0**e
        if round(abs(m), sig - 1) >= 10.0:
            m, e = m / 10.0, e + 1
        return f"{m:.{sig - 1}f} × 10^{e}"
    return f"{v:.{max(0, sig - 1 - e)}f}"


def _fmt_value(v: Value, pv: PV.PaperValue) -> str:
    unit = pv.unit if pv.unit else ("" if pv.si_unit in ("", "-") else pv.si_unit)
    scale = pv.scale if pv.unit else 1.0
    if v is None:
        return NOT_RECORDED if pv.kind == "input" else NOT_COMPUTED
    if isinstance(v, str):
        return v
    if isinstance(v, tuple):
        lo, hi = v
        return f"{fmt_num(lo / scale, 3)}–{fmt_num(hi / scale, 3)} {unit}".strip()
    if pv.si_unit == "share":
        return f"{fmt_num(100 * v, 3)} %"
    return f"{fmt_num(v / scale)} {unit}".strip()


def _ratio(v: Value, pv: PV.PaperValue) -> str:
    """Ratio ours / printed, with the verdict of a bound or a range."""
    if v is None or isinstance(v, str) or pv.si is None or pv.relation == "text":
        return _DASH
    if pv.relation == "range":
        lo, hi = pv.si, pv.si_high if pv.si_high is not None else pv.si
        a, b = (v if isinstance(v, tuple) else (float(v), float(v)))
        if not (math.isfinite(a) and math.isfinite(b)):
            return _DASH
        if a >= lo and b <= hi:
            return "within"
        if b < lo:
            return "below"
        if a > hi:
            return "above"
        return "overlaps"
    x = float(v[1] if isinstance(v, tuple) else v)
    if not math.isfinite(x) or pv.si == 0:
        return _DASH
    r = fmt_num(x / pv.si, 3)
    if pv.relation == "<":
        return f"{r} ({'holds' if x < pv.si else 'fails'})"
    if pv.relation == ">":
        return f"{r} ({'holds' if x > pv.si else 'fails'})"
    return r


# ------------------------------------------------------------------------------------------------------------------
# reading values out of the datasets
# ------------------------------------------------------------------------------------------------------------------
def _num(ds, name: str):
    if ds is None or name not in ds.variables:
        return None
    da = ds[name]
    return da if da.dtype.kind in "iuf" else None


def _finite(x: Any) -> float | None:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _attr(ds, *names: str) -> float | None:
    if ds is None:
        return None
    for n in names:
        if n in ds.attrs:
            v = _finite(np.asarray(ds.attrs[n]).ravel()[0]) if np.size(ds.attrs[n]) else None
            if v is not None:
                return v
    return None


def _choice(ds, key: str) -> Any:
    """A top-level entry of the dataset's ``choices`` JSON, or None."""
    raw = ds.attrs.get("choices") if ds is not None else None
    try:
        obj = json.loads(raw) if isinstance(raw, str) else raw
    except (TypeError, ValueError):
        return None
    return obj.get(key) if isinstance(obj, dict) else None


def _pick(da, **sel):
    """``da`` at the given coordinate values (numeric: to 1e-6), or None."""
    if da is None:
        return None
    for dim, val in sel.items():
        if dim not in da.dims:
            continue
        coord = da[dim].values
        if coord.dtype.kind in "iuf" and isinstance(val, (int, float)):
            idx = np.flatnonzero(np.abs(coord.astype(float) - float(val)) < 1e-6)
        else:
            idx = np.flatnonzero(coord.astype(str) == str(val))
        if not idx.size:
            return None
        da = da.isel({dim: int(idx[0])})
    return da


def _scalar(ds, name: str, **sel) -> float | None:
    da = _pick(_num(ds, name), **sel)
    if da is None or da.ndim != 0:
        return None
    return _finite(da.values)


def _series(ds, name: str, **sel) -> np.ndarray | None:
    da = _pick(_num(ds, name), **sel)
    if da is None:
        return None
    v = np.asarray(da.values, dtype=float).ravel()
    return v if np.isfinite(v).any() else None


def _stat(ds, name: str, fn: Callable[[np.ndarray], float], **sel) -> float | None:
    v = _series(ds, name, **sel)
    if v is None:
        return None
    v = v[np.isfinite(v)]
    return _finite(fn(v)) if v.size else None


def _range(ds, name: str, **sel) -> tuple[float, float] | None:
    v = _series(ds, name, **sel)
    if v is None:
        return None
    v = v[np.isfinite(v)]
    return (float(v.min()), float(v.max())) if v.size else None


def _coord_range(ds, name: str) -> tuple[float, float] | None:
    if ds is None or name not in ds.coords or ds[name].dtype.kind not in "iuf" or ds[name].size == 0:
        return None
    v = np.asarray(ds[name].values, dtype=float)
    return float(np.nanmin(v)), float(np.nanmax(v))


def _speed_bound(d: Mapping[str, Any], speed_kmh: float) -> str:
    from magspring.metrics.bound import propulsion_power

    t3, f10 = d.get("table3"), d.get("fig10")
    at10 = f10 is not None and _attr(f10, "speed_kmh") == speed_kmh
    rb = _attr(f10, "road_bound_W") if at10 else None
    if rb is None:
        rb = _scalar(t3, "road_bound", speed=speed_kmh)
    pp = _attr(f10, "propulsion_power_W") if at10 else None
    if pp is None:
        pp = _scalar(t3, "propulsion_power", speed=speed_kmh)
    if pp is None:
        pp = propulsion_power(speed_kmh / 3.6)
    rb_text = f"road bound {fmt_num(rb / 1e3, 3)} kW" if rb is not None else f"road bound {NOT_COMPUTED}"
    return f"{rb_text}; propulsion of a 1600 kg car {fmt_num(pp / 1e3, 3)} kW (scale)"


def _crossing(speeds: np.ndarray, power: np.ndarray, level: float) -> Value:
    ok = np.isfinite(power) & np.isfinite(speeds)
    s, p = speeds[ok], power[ok]
    if not s.size:
        return None
    above = np.flatnonzero(p >= level)
    if not above.size:
        return f"not reached (at most {fmt_num(np.max(p) / 1e3, 3)} kW up to {fmt_num(np.max(s), 3)} km/h)"
    i = int(above[0])
    if i == 0:
        return f"at or below {fmt_num(s[0], 3)} km/h"
    s0, s1, p0, p1 = s[i - 1], s[i], p[i - 1], p[i]
    if p0 > 0 and p1 > 0:
        frac = (math.log(level) - math.log(p0)) / (math.log(p1) - math.log(p0))
    else:
        frac = (level - p0) / (p1 - p0)
    return float(s0 + frac * (s1 - s0))


def _trend(ds, name: str) -> Value:
    da = _num(ds, name)
    if da is None or "mass" not in da.dims:
        return None
    parts = []
    speeds = [s.item() for s in ds["speed"].values] if "speed" in da.dims else [None]
    for s in speeds:
        y = np.asarray((da.sel(speed=s) if s is not None else da).values, dtype=float).ravel()
        y = y[np.isfinite(y)]
        if y.size < 2:
            continue
        d = np.diff(y)
        word = "increases" if np.all(d >= 0) else "decreases" if np.all(d <= 0) else "not monotone"
        parts.append(f"{word} ({fmt_num(y[0], 3)}→{fmt_num(y[-1], 3)} W)" + (f" at {s:g} km/h" if s is not None
                                                                             else ""))
    return "; ".join(parts) if parts else None


def _share_below(ds, name: str, thr: float) -> float | None:
    v = _series(ds, name)
    if v is None:
        return None
    v = v[np.isfinite(v)]
    return float(np.mean(v < thr)) if v.size else None


def _hit_range(ds) -> Value:
    da = _num(ds, "hit_frequency")
    if da is None:
        return None
    v = np.asarray(da.values, dtype=float)
    v = v[np.isfinite(v)]
    return (float(v.min()), float(v.max())) if v.size else None


def _noise_text(ds) -> str | None:
    c = _choice(ds, "noise")
    return f"choices: {c}" if isinstance(c, str) else None


def _psd(ds) -> Value:
    if ds is None:
        return None
    for k, raw in ds.attrs.items():
        if "psd" in k.lower():
            v = _finite(np.asarray(raw).ravel()[0]) if np.size(raw) else None
            if v is not None:
                return v * _G**2 if "g2" in k.lower() else v
    return _noise_text(ds)


def _band(ds) -> Value:
    if ds is None:
        return None
    for k in ds.attrs:
        if "band" in k.lower():
            v = _attr(ds, k)
            if v is not None:
                return (0.0, v)
    return _noise_text(ds)


def _record(ds) -> float | None:
    v = _attr(ds, "duration_s", "record_s", "record_length_s")
    if v is None:
        v = _finite(_choice(ds, "duration_s"))
    if v is not None:
        return v
    r = _coord_range(ds, "time_bin")
    if r is None:
        return None
    n = ds["time_bin"].size
    return r[1] - r[0] + ((r[1] - r[0]) / (n - 1) if n > 1 else 0.0)


def _fig10_accel(ds, model: str, var: str, fn) -> float | None:
    return _stat(ds, var, lambda v: fn(np.abs(v)), model=model)


def _efficiency() -> float:
    from magspring.physics.transducer import Efficiency

    return Efficiency().total


def ours_for(pv: PV.PaperValue, datasets: Mapping[str, Any]) -> Ours:
    """This run's values for the published number ``pv``.

    Parameters
    ----------
    pv : PaperValue
        The published number [-].
    datasets : mapping of str to xarray.Dataset
        The studies' datasets by name (missing studies simply give "not computed") [-].

    Returns
    -------
    Ours
    """
    d = datasets
    key = pv.key
    group, _, rest = key.partition(".")
    t3, f5, f7, f8, f9, f10, f13 = (d.get(n) for n in ("table3", "fig5", "fig7", "fig8", "fig9", "fig10", "fig13"))
    if group == "table3" and rest.startswith(("accel.", "power.")):
        what, _, s = rest.partition(".")
        sp = float(s)
        if what == "accel":
            return Ours(_scalar(t3, "paper_model_accel", speed=sp), _scalar(t3, "physical_a_w", speed=sp))
        return Ours(_scalar(t3, "paper_model_power", speed=sp), _scalar(t3, "physical_power", speed=sp),
                    bound=_speed_bound(d, sp))
    if key in ("abstract.comfort", "table3.comfort"):
        return Ours(_stat(t3, "paper_model_accel", np.max), _stat(t3, "physical_a_w", np.max),
                    note="largest value over the speeds of Table 3")
    if key == "abstract.power":
        return Ours(_range(t3, "paper_model_power"), _range(t3, "physical_power"),
                    bound=_speed_bound(d, 130.0) + " at 130 km/h", note="range over the speeds of Table 3")
    if key == "eq1.mu0":
        from magspring.constants import MU_0, PAPER_MU_0

        return Ours(PAPER_MU_0, MU_0, note="paper model: the printed value; physical: CODATA 2018")
    if key == "sec31.mass":
        m = _attr(t3, "mass_kg", "sprung_mass_kg") or _attr(d.get("forensics"), "mass_kg")
        return Ours(m, _attr(t3, "physical_mass_kg", "physical_sprung_mass_kg", "sprung_mass_kg"))
    if key in ("sec31.matching", "sec31.mppt", "sec31.system"):
        from magspring.physics.transducer import Efficiency

        v = getattr(Efficiency(), key.split(".")[1])
        phys: Value = "coil model split instead (DESIGN.md section 4)" if key == "sec31.matching" else v
        return Ours(v, phys, note="magspring.physics.transducer.Efficiency")
    if key == "fig3.equivalent":
        f3 = d.get("fig3")
        return Ours(_fig3_spread(f3, "magnetic_eq1"), _fig3_spread(f3, "magnetic"),
                    note="spread of the nonlinear curves at x = 0.25")
    if key == "sec31.freq":
        r = _hit_range(f9)
        return Ours(r, "(same road)" if r is not None else None, note="Fig. 9 hit frequency, all definitions")
    if key == "sec31.majority":
        thr = _attr(f5, "comfort_threshold_m_s2") or 0.315
        return Ours(_share_below(f5, "mean_abs_relative_acceleration", thr), _share_below(f5, "a_w", thr),
                    note="share of the Fig. 5 grid below 0.315 m/s^2 (paper: mean |ÿ|; physical: ISO a_w)")
    if key in ("fig5.freq", "fig5.amp"):
        r = _coord_range(f5, "frequency" if key == "fig5.freq" else "amplitude")
        return Ours(r, r)
    if key in ("fig6.amp", "fig6.freq"):
        v = _attr(d.get("fig6"), "amplitude_m_s2" if key == "fig6.amp" else "frequency_Hz")
        return Ours(v, v)
    if key == "sec32.psd":
        v = _psd(f7)
        return Ours(v, v)
    if key == "sec32.band":
        v = _band(f7)
        return Ours(v, v)
    if key == "sec32.record":
        v = _record(f7)
        return Ours(v, v)
    if key == "sec32.zoom":
        r = _coord_range(f7, "time")
        v = r[1] - r[0] if r is not None else None
        return Ours(v, v)
    if key in ("sec32.mean_power", "sec32.peak_power"):
        var = "mean_recoverable_power" if key == "sec32.mean_power" else "peak_recoverable_power"
        b = _attr(f7, "white_noise_bound_W")
        bound = (f"input power m G/4 = {fmt_num(b, 3)} W for any spring and damper" if b is not None
                 else f"m G/4 {NOT_COMPUTED}")
        return Ours(_scalar(f7, var, model="paper"), _scalar(f7, var, model="physical"), bound=bound,
                    note="physical: electrical power x the efficiency chain")
    if key == "fig8.mean_iri":
        v = _attr(f8, "mean_iri_m_per_km")
        if v is None:
            s, e, iri = _series(f8, "start"), _series(f8, "end"), _series(f8, "iri")
            if s is not None and e is not None and iri is not None and np.sum(e - s) > 0:
                v = float(np.sum(iri * (e - s)) / np.sum(e - s))
        synth = bool(_attr(f8, "synthetic"))
        return Ours(v, "(same road)" if v is not None else None,
                    note="synthetic stand-in road" if synth else "")
    if key in ("fig8.spike1", "fig8.spike2"):
        iri = _series(f8, "iri")
        if iri is None:
            return Ours()
        top = np.sort(iri[np.isfinite(iri)])[::-1]
        i = 0 if key.endswith("1") else 1
        v = float(top[i]) if top.size > i else None
        return Ours(v, "(same road)" if v is not None else None)
    if key == "fig9.speeds":
        r = _coord_range(f9, "speed")
        return Ours(r, r)
    if key == "fig10.speed":
        v = _attr(f10, "speed_kmh")
        return Ours(v, v)
    if key == "fig10.mean_accel":
        p = _attr(f10, "paper_mean_abs_relative_acceleration_m_s2")
        if p is None:
            p = _fig10_accel(f10, "paper", "relative_acceleration", np.mean)
        return Ours(p, _attr(f10, "physical_a_w_m_s2"),
                    note="paper: mean |ÿ| (relative); physical: ISO 2631-1 a_w of the body")
    if key == "fig10.peaks":
        q = lambda v: np.percentile(v, 99)  # noqa: E731
        return Ours(_fig10_accel(f10, "paper", "relative_acceleration", q),
                    _fig10_accel(f10, "physical", "body_acceleration", q),
                    note="99th percentile of |acceleration| (paper: relative; physical: body)")
    if key == "fig10.max_accel":
        p = _fig10_accel(f10, "paper", "relative_acceleration", np.max)
        ph = _fig10_accel(f10, "physical", "body_acceleration", np.max)
        return Ours(p if p is not None else _attr(f10, "paper_peak_relative_acceleration_m_s2"),
                    ph if ph is not None else _attr(f10, "physical_peak_body_acceleration_m_s2"),
                    note="largest |acceleration| (paper: relative; physical: body)")
    if key in ("fig10.mean_power", "fig10.car_power"):
        p = _attr(f10, "paper_mean_recoverable_power_W")
        if p is None:
            p = _stat(f10, "power", np.mean, model="paper")
        ph = _attr(f10, "physical_mean_load_power_W")
        if ph is None:
            ph = _stat(f10, "power", np.mean, model="physical")
        k = 4.0 if key == "fig10.car_power" else 1.0
        bound = _speed_bound(d, 50.0) + (" (one suspension; x 4 for the car)" if k == 4.0 else "")
        return Ours(None if p is None else k * p, None if ph is None else k * ph, bound=bound,
                    note="x 4 suspensions" if k == 4.0 else "physical: load power")
    if key == "fig10.power_peaks":
        p = _stat(f10, "power", np.max, model="paper")
        ph = _stat(f10, "power", np.max, model="physical")
        return Ours(None if p is None else f"peak {fmt_num(p / 1e3, 3)} kW",
                    None if ph is None else f"peak {fmt_num(ph / 1e3, 3)} kW")
    if key == "fig13.mass":
        r = _coord_range(f13, "mass")
        txt = None if r is None else f"swept {fmt_num(r[0], 3)}–{fmt_num(r[1], 3)} kg on one suspension"
        return Ours(txt, txt)
    if key == "fig13.speeds":
        if f13 is None or "speed" not in f13.coords:
            return Ours()
        txt = " and ".join(f"{float(s):g} km/h" for s in f13["speed"].values)
        return Ours(txt, txt)
    if key == "fig13.trend":
        return Ours(_trend(f13, "paper_model_power"), _trend(f13, "physical_power"))
    if key.startswith("table1."):
        from magspring.metrics.comfort import ISO_COMFORT_BANDS, PAPER_COMFORT_BANDS

        i = int(key.split(".")[1]) - 1
        pb, ib = PAPER_COMFORT_BANDS[i], ISO_COMFORT_BANDS[i]
        return Ours((pb.lower, pb.upper), (ib.lower, ib.upper),
                    note=f"magspring bands: paper \"{pb.label}\", ISO 2631-1 \"{ib.label}\"")
    if key == "sec4.efficiency":
        e = _attr(d.get("forensics"), "efficiency_chain") or _attr(t3, "efficiency_chain") or _efficiency()
        return Ours(e, e, note="0.5 x 0.9 x 0.25")
    if key == "sec4.speed_100kW":
        if t3 is None or "speed" not in t3.coords:
            return Ours()
        sp = np.asarray(t3["speed"].values, dtype=float)
        out = []
        for name in ("paper_model_power", "physical_power"):
            v = _series(t3, name)
            out.append(_crossing(sp, v, 100e3) if v is not None and v.size == sp.size else None)
        rb = _series(t3, "road_bound")
        bound = ""
        if rb is not None and rb.size == sp.size:
            bound = f"road bound at {fmt_num(sp[-1], 3)} km/h: {fmt_num(rb[-1] / 1e3, 3)} kW"
        return Ours(out[0], out[1], bound=bound, note="one suspension, interpolated in log power")
    return Ours(_DASH, _DASH)


# ------------------------------------------------------------------------------------------------------------------
# explanations (facts measured by the magspring team; each says where it comes from)
# ------------------------------------------------------------------------------------------------------------------
def _fig3_spread(ds, magnetic: str) -> float | None:
    """(max - min) / max of the second-order, Duffing and ``magnetic`` curves at x = 0.25 [-]."""
    f = _num(ds, "force") if ds is not None else None
    if f is None or "x" not in f.dims or "spring" not in f.dims:
        return None
    try:
        at = f.sel(x=0.25, method="nearest")
        vals = np.array([float(at.sel(spring=n)) for n in ("second_order", "duffing", magnetic)])
    except (KeyError, ValueError, TypeError):
        return None
    if not (np.all(np.isfinite(vals)) and np.max(np.abs(vals)) > 0):
        return None
    return float((vals.max() - vals.min()) / np.max(np.abs(vals)))


def _fig3_text(ds) -> str:
    extra = ""
    s_exact, s_eq1 = _fig3_spread(ds, "magnetic"), _fig3_spread(ds, "magnetic_eq1")
    if s_exact is not None:
        extra = (f" In this run the second-order, Duffing and exact magnetic curves differ by {100 * s_exact:.0f} % "
                 f"of the largest of them at x = 0.25" + (f" ({100 * s_eq1:.0f} % with the magnetic curve of Eq. (1) "
                                                           f"as printed)" if s_eq1 is not None else "")
                 + " (the paper: \"roughly equivalent\" within 25 % of normalised displacement).")
    return ("Fig. 3 compares normalised force shapes, so its curves carry no physical scale. The magnetic curve "
            "rests on the paper's Eq. (1), which prints +2/(y+h)^2 where the dipole law between coaxial cylinders "
            "(Vokoun et al., 2009) has -2/(y+h)^2; both dipole forms diverge at contact, whereas the exact "
            "surface-charge model of two cylinders is finite at contact and far weaker at close range "
            "(magspring.physics.magnets, checked against magpylib in tests/test_magnets_magpylib.py). The "
            "\"exceptionally high restoring force at larger displacements\" is therefore a property of the point-"
            "dipole approximation near contact, not of real magnets." + extra)


def _fig5_text(ds) -> str:
    thr = _attr(ds, "comfort_threshold_m_s2") or 0.315
    sp, sa = _share_below(ds, "mean_abs_relative_acceleration", thr), _share_below(ds, "a_w", thr)
    extra = ""
    if sp is not None or sa is not None:
        extra = (f" In this run {fmt_num(100 * sp, 3) + ' %' if sp is not None else NOT_COMPUTED} of the grid "
                 f"is below {thr:g} m/s^2 on the paper's reading (mean |ÿ|) and "
                 f"{fmt_num(100 * sa, 3) + ' %' if sa is not None else NOT_COMPUTED} on the ISO 2631-1 a_w of the "
                 f"physical model.")
    return ("The paper model is Eq. (10) as printed. Eq. (10) adds +g and +a(t): gravity pushes the moving magnet "
            "towards the top magnet, and a(t) enters as a forcing; with it, the printed Eq. (11) averages to "
            "minus the input power (its mean is negative for the paper's own model). Eq. (9)'s radicand "
            "(F_mag + F_magTop)/(m y) is negative below mid-travel, so the damping's square root is imaginary "
            "there and the paper model needs a stated rule (see the choices below). The power of Eq. (13) lacks "
            "the square on (ζ_m + ζ_e) of Williams & Yates (1996); with y read as the gap it gives about 800 W "
            "regardless of the excitation (magspring measurement, studies.forensics). The physical model "
            "harvests c_e v^2 in the coil and judges comfort by the ISO 2631-1 weighted RMS a_w of the absolute "
            "body acceleration, not by the unweighted mean |ÿ| of the relative motion that the paper reads "
            "against Table 1." + extra)


def _fig6_text(ds) -> str:
    parts = []
    for m in ("paper", "physical"):
        r = _stat(ds, "recoverable_power", np.mean, model=m)
        e = _stat(ds, "electrical_power", np.mean, model=m)
        if r is not None or e is not None:
            parts.append(f"{m} model: mean recoverable {fmt_num(r, 3)} W, mean electrical {fmt_num(e, 3)} W")
    extra = (" In this run: " + "; ".join(parts) + ".") if parts else ""
    return ("A harmonic input gives a harmonic response, as the paper says. Eq. (11)'s first term, "
            "-m a(t) ∫a dt, is the reactive power of the base motion: it swings with large instantaneous peaks at "
            "twice the excitation frequency and averages to about zero over whole periods, so it is not "
            "harvestable. With a(t) as a forcing (Eq. (10)), the printed Eq. (11) averages to minus the input "
            "power. Eq. (13) with y = the gap gives about 800 W regardless of the excitation (magspring "
            "measurement). The physical electrical power c_e v^2 is non-negative at every instant and its mean "
            "is what a load can receive." + extra)


def _fig7_text(ds) -> str:
    b = _attr(ds, "white_noise_bound_W")
    pm = _scalar(ds, "mean_recoverable_power", model="paper")
    extra = ""
    if b is not None:
        extra = (f" This run's input gives m G/4 = {fmt_num(b, 3)} W; the paper's 3.7 kW is "
                 f"{fmt_num(3.7e3 / b, 3)} times the power the input delivers.")
        if pm is not None:
            extra += f" The paper model here gives {fmt_num(pm, 3)} W."
    return ("A mass driven by a white base acceleration of one-sided PSD G receives m G/4 on average, for any "
            "spring and damper (Crandall & Mark, 1963; magspring.metrics.bound.white_noise_bound): "
            "0.0943 (m/s^2)^2/Hz x 400 kg / 4 = 9.4 W for Fig. 7's input (9.8 × 10^-4 g^2/Hz), against the "
            "paper's 3.7 kW average. No suspension can dissipate, let alone recover, more than it receives. "
            "Eq. (11)'s ∫a dt of white noise is a random walk whose mean magnitude grows as the square root of "
            "the record length, so readings of Eq. (11) depend on the 500 s record and the seed; the electrical "
            "power does not." + extra)


def _fig8_text(ds) -> str:
    v = _attr(ds, "mean_iri_m_per_km")
    extra = f" This road's mean IRI is {fmt_num(v, 3)} m/km." if v is not None else ""
    return ("The paper used Queensland Government IRI records of a road near Brisbane [31]. That record is not "
            "available, so magspring uses a SYNTHETIC stand-in with the paper's stated statistics (mean "
            "2.79 m/km, isolated spikes of 19.95 and 13.45 m/km; data/roads/brisbane-like/PROVENANCE.md). The "
            "IRI is a per-segment statistic [m/km], not a profile: every road result depends on how the IRI is "
            "turned into an excitation, which the paper does not state (magspring's choice is recorded in each "
            "road study's choices)." + extra)


def _fig9_text(ds) -> str:
    r = _hit_range(ds)
    extra = (f" Over this run's speeds the hit frequency spans {fmt_num(r[0], 3)}–{fmt_num(r[1], 3)} Hz."
             if r is not None else "")
    return ("The paper does not define a \"roughness feature\"; each definition here is a stated choice (see the "
            "choices). For any definition the hit frequency is proportional to speed (features per metre x "
            "speed), which is what the paper's 0.1 Hz–10 Hz over 1-130 km/h implies." + extra)


def _fig10_text(ds, d) -> str:
    rb = _attr(ds, "road_bound_W")
    if rb is None:
        rb = _scalar(d.get("table3"), "road_bound", speed=50.0)
    p = _attr(ds, "paper_mean_recoverable_power_W")
    extra = ""
    if rb is not None:
        extra = (f" This run's road bound at 50 km/h is {fmt_num(rb, 3)} W; the paper's 10.48 kW is "
                 f"{fmt_num(10.48e3 / rb, 3)} times it.")
    if p is not None:
        extra += f" The paper model here gives {fmt_num(p, 3)} W."
    return ("On an ISO 8608 road (waviness w = 2) a quarter car dissipates π^2 k_t G_d(n0) n0^2 V in total, "
            "independent of its suspension (Zuo & Zhang, 2013; magspring.metrics.bound.road_bound, checked by "
            "simulation in tests/test_quarter_car.py): about 140 W at 100 km/h on a class C road with a 200 kN/m tyre, "
            "half of that at 50 km/h. What a harvester recovers is a part of that dissipation. The paper's "
            "\"response acceleration\" is the relative ÿ of Eq. (10); ride comfort after ISO 2631-1 is the "
            "weighted RMS of the absolute body acceleration (the physical a_w)." + extra)


def _table3_text(ds, d) -> str:
    from magspring.metrics.bound import propulsion_power
    from magspring.studies.forensics import fit_exponent, paper_exponents

    pe = paper_exponents()
    extra = []
    if ds is not None and "speed" in ds.coords:
        sp = np.asarray(ds["speed"].values, dtype=float)
        for name, label in (("paper_model_power", "paper-model power"), ("paper_model_accel",
                                                                         "paper-model acceleration"),
                            ("physical_power", "physical load power"), ("road_bound", "road bound")):
            v = _series(ds, name)
            if v is not None and v.size == sp.size:
                n = fit_exponent(sp, v)
                if math.isfinite(n):
                    extra.append(f"{label} ~ v^{n:.2f}")
    rb = _scalar(ds, "road_bound", speed=100.0)
    tail = (" In this run: " + ", ".join(extra) + ".") if extra else ""
    if rb is not None:
        tail += f" Road bound at 100 km/h here: {fmt_num(rb, 3)} W."
    return ("Table 3's power rises as v^" + f"{pe['power']:.2f}" + " and its acceleration as v^"
            + f"{pe['accel']:.2f}" + " (log-log fit of the printed rows, studies.forensics.paper_exponents); a "
            "dissipated power on an ISO 8608 road rises as v. The physical bound: a quarter car on a class C "
            "road with a 200 kN/m tyre dissipates about 140 W at 100 km/h in total, whatever its suspension "
            "(Zuo & Zhang, 2013), against the paper's 83.64 kW; the propulsion power of a 1600 kg car at "
            f"100 km/h is about {fmt_num(propulsion_power(100 / 3.6) / 1e3, 2)} kW "
            "(magspring.metrics.bound.propulsion_power), so 83 kW from ONE wheel would exceed the whole car's "
            "propulsion. The v^3 power is reproduced by the first, reactive term of Eq. (11), |m a ∫a dt|, times "
            "the 0.1125 chain, for a sinusoidal feature model of the road (studies.forensics): reactive "
            "kinematic power, not dissipated power. No single reading reproduces both columns (see the "
            "forensics section)." + tail)


def _fig13_text(ds) -> str:
    t = _trend(ds, "road_bound")
    extra = f" This run's road bound against mass: {t}." if t else ""
    return ("The road bound π^2 k_t G_d(n0) n0^2 V does not depend on the mass on the suspension: it is set by the "
            "tyre stiffness, the road and the speed (Zuo & Zhang, 2013). More power with more mass is therefore "
            "not more energy available from the road. (Under an imposed base acceleration, as in Fig. 7, the "
            "input m G/4 does grow with mass, because the acceleration is imposed whatever the mass.)" + extra)


def _forensics_text(ds) -> str:
    from magspring.studies.forensics import best_match, paper_exponents

    pe = paper_exponents()
    head = (f"The printed Table 3 scales as power ~ v^{pe['power']:.2f} and acceleration ~ v^{pe['accel']:.2f}. "
            "Each interpretation is one reading of each unstated step (road model, power, efficiency, "
            "\"average\"), simulated with the paper's model; none is fitted. ")
    try:
        parts = []
        for q, label in (("both", "both columns"), ("power", "power alone"), ("accel", "acceleration alone")):
            b = best_match(ds, quantity=q)
            # the shape beside the magnitude: a reading can win on decades while being flat in speed
            shape = [f"{w} ~ v^{n:.2f}" for w, n in (("power", _scalar(ds, "power_exponent", interpretation=b.name)),
                                                     ("accel", _scalar(ds, "accel_exponent", interpretation=b.name)))
                     if n is not None and math.isfinite(n)]
            parts.append(f"best for {label}: {b.name} (RMS error {fmt_num(b.score, 3)} decades"
                         + (f", {b.n_invalid} invalid rows" if b.n_invalid else "")
                         + (f"; {', '.join(shape)}" if shape else "") + ")")
        body = "; ".join(parts) + ". "
        base = "feature-sine/eq11-base-abs/chain/mean-abs"
        if "interpretation" in ds.coords and base in [str(x) for x in ds["interpretation"].values]:
            n = _scalar(ds, "power_exponent", interpretation=base)
            if n is not None:
                body += (f"The reactive reading {base} gives power ~ v^{n:.2f}. ")
    except Exception as exc:  # partial dataset
        body = f"Best matches {NOT_COMPUTED} ({type(exc).__name__}: {exc}). "
    return (head + body + "The v^3 power is reproduced by the first, reactive term of Eq. (11), |m a ∫a dt|, times "
            "the 0.1125 chain, for a sinusoidal feature model - reactive kinematic power, not dissipated power; "
            "no single reading reproduces both columns.")


def explanation(name: str, datasets: Mapping[str, Any]) -> str:
    """The paragraph on why this run's numbers differ from the paper's, for study ``name`` [-].

    Parameters
    ----------
    name : str
        Study name [-].
    datasets : mapping of str to xarray.Dataset
        All datasets (some explanations use another study's numbers) [-].

    Returns
    -------
    str
        Plain text (escaped by the renderers).
    """
    ds = datasets.get(name)
    fn: dict[str, Callable[[], str]] = {
        "fig3": lambda: _fig3_text(ds), "fig5": lambda: _fig5_text(ds), "fig6": lambda: _fig6_text(ds),
        "fig7": lambda: _fig7_text(ds), "fig8": lambda: _fig8_text(ds), "fig9": lambda: _fig9_text(ds),
        "fig10": lambda: _fig10_text(ds, datasets), "table3": lambda: _table3_text(ds, datasets),
        "fig13": lambda: _fig13_text(ds), "forensics": lambda: _forensics_text(ds),
    }
    if name not in fn:
        return "No explanation is written for this study."
    try:
        return fn[name]()
    except Exception as exc:  # never let a paragraph break the report
        return f"Explanation {NOT_COMPUTED} ({type(exc).__name__}: {exc})."


# ------------------------------------------------------------------------------------------------------------------
# document model: blocks rendered to HTML and Markdown
# ------------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _H:
    level: int
    text: str
    anchor: str = ""


@dataclass(frozen=True)
class _P:
    text: str
    cls: str = ""


@dataclass(frozen=True)
class _Table:
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""


@dataclass(frozen=True)
class _Fig:
    image: FigureImage


@dataclass(frozen=True)
class _Pre:
    text: str


@dataclass(frozen=True)
class _Details:
    summary: str
    blocks: tuple[Any, ...]


_SUMMARY_HEADER = ("Where", "Quantity", "Published (as printed)", "Paper model (this run)", "Ratio",
                   "Physical model (this run)", "Ratio", "Physical bound / scale", "Notes")
_SECTION_HEADER = ("Quantity", "Published (as printed)", "Where", "Equation", "Paper model", "Ratio",
                   "Physical model", "Ratio", "Physical bound / scale")


def _row(pv: PV.PaperValue, o: Ours, *, section: bool = False) -> tuple[str, ...]:
    note = "; ".join(x for x in (o.note, pv.note) if x)
    if section:
        return (pv.quantity, pv.display, pv.ref, pv.equation, _fmt_value(o.paper, pv), _ratio(o.paper, pv),
                _fmt_value(o.physical, pv), _ratio(o.physical, pv), o.bound or _DASH)
    return (pv.ref, pv.quantity, pv.display, _fmt_value(o.paper, pv), _ratio(o.paper, pv),
            _fmt_value(o.physical, pv), _ratio(o.physical, pv), o.bound or _DASH, note or _DASH)


def _attr_text(v: Any, limit: int = 400) -> str:
    if isinstance(v, np.ndarray):
        v = v.tolist()
    s = v if isinstance(v, str) else json.dumps(v, default=str) if isinstance(v, (list, dict)) else str(v)
    return s if len(s) <= limit else s[:limit] + f" ... ({len(s)} characters)"


def _choices_blocks(ds) -> list[Any]:
    raw = ds.attrs.get("choices") if ds is not None else None
    if raw is None:
        return [_P("Interpretation choices: not recorded in the dataset.")]
    try:
        obj = json.loads(raw) if isinstance(raw, str) else raw
    except (TypeError, ValueError):
        return [_P("Interpretation choices (text):"), _Pre(str(raw))]
    if isinstance(obj, dict):
        rows = tuple((str(k), _attr_text(v, 1000)) for k, v in obj.items())
        return [_Table(("Choice", "Value"), rows, caption="Interpretation choices")]
    return [_P("Interpretation choices:"), _Pre(json.dumps(obj, indent=1, default=str))]


def _dataset_blocks(ds) -> list[Any]:
    rows = []
    for name in list(ds.coords) + list(ds.data_vars):
        da = ds[name]
        rows.append((str(name), "coordinate" if name in ds.coords else "variable", ", ".join(map(str, da.dims)),
                     str(da.attrs.get("units", "")), _attr_text(da.attrs.get("long_name", ""), 200)))
    attrs = tuple((str(k), _attr_text(v)) for k, v in ds.attrs.items() if k != "choices")
    return [_Details("Dataset: variables and attributes", (
        _Table(("Name", "Kind", "Dimensions", "Units", "Long name"), tuple(rows)),
        _Table(("Attribute", "Value"), attrs),
    ))]


def _table3_blocks(ds, d) -> list[Any]:
    from magspring.metrics.bound import propulsion_power

    rows = []
    for s, (pa, pp) in PV.TABLE3_PRINTED.items():
        sp = float(s)

        def g(name: str, scale: float = 1.0, _sp: float = sp) -> str:
            v = _scalar(ds, name, speed=_sp)
            return NOT_COMPUTED if v is None else fmt_num(v / scale)

        prop = _scalar(ds, "propulsion_power", speed=sp)
        prop = propulsion_power(sp / 3.6) if prop is None else prop
        rows.append((f"{s}", pa, g("paper_model_accel"), g("physical_a_w"), pp, g("paper_model_power", 1e3),
                     g("physical_power", 1e3), g("physical_dissipated", 1e3), g("road_bound", 1e3),
                     fmt_num(prop / 1e3)))
    return [_Table(("Speed [km/h]", "Published accel. [m/s^2]", "Paper model accel. [m/s^2]",
                    "Physical a_w [m/s^2]", "Published power [kW]", "Paper model power [kW]",
                    "Physical load power [kW]", "Physical dissipated [kW]", "Road bound [kW]",
                    "Propulsion, 1600 kg car [kW]"), tuple(rows),
                   caption="Table 3 row by row (one suspension, 400 kg)")]


def _forensics_blocks(ds) -> list[Any]:
    try:
        from magspring.studies.forensics import best_match

        b = best_match(ds)
    except Exception as exc:
        return [_P(f"Ranking {NOT_COMPUTED} ({type(exc).__name__}: {exc}).", "nc")]
    rows = tuple((str(i + 1), n, str(bad), fmt_num(score, 3)) for i, (n, bad, score) in enumerate(b.ranking[:10]))
    out = [_Table(("Rank", "Interpretation (road/power/efficiency/average)", "Invalid rows", "RMS log10 error"),
                  rows, caption="The ten best interpretations (both columns)")]
    # row by row: the best reading for both columns, and the best for each column alone (a reading can win on
    # both columns with the right magnitude and the wrong speed dependence)
    seen = set()
    for q, label in (("both", "both columns"), ("power", "power alone"), ("accel", "acceleration alone")):
        try:
            bq = b if q == "both" else best_match(ds, quantity=q)
        except Exception:  # a partial dataset: the table is left out, the ranking above stands
            continue
        if bq.name in seen:
            continue
        seen.add(bq.name)
        per = bq.per_row
        prow = []
        for j, s in enumerate(per["speed"].values):
            prow.append((fmt_num(float(s), 3), fmt_num(per["paper_accel"].values[j]),
                         fmt_num(per["accel"].values[j]), fmt_num(per["ratio_accel"].values[j], 3),
                         fmt_num(per["paper_power"].values[j] / 1e3), fmt_num(per["power"].values[j] / 1e3),
                         fmt_num(per["ratio_power"].values[j], 3)))
        out.append(_Table(("Speed [km/h]", "Published accel. [m/s^2]", "Best reading [m/s^2]", "Ratio",
                           "Published power [kW]", "Best reading [kW]", "Ratio"), tuple(prow),
                          caption=f"Best interpretation for {label}, row by row: {bq.name}"))
    return out


def _anchor(name: str) -> str:
    return "study-" + re.sub(r"[^a-z0-9_-]", "-", name.lower())


def report_blocks(datasets: Mapping[str, Any], images: Mapping[str, Sequence[FigureImage]],
                  studies: Mapping[str, StudyInfo], run_info: Mapping[str, Any]) -> list[Any]:
    """The report as a list of blocks (headings, paragraphs, tables, figures) for both renderers.

    Parameters
    ----------
    datasets : mapping of str to xarray.Dataset
        The datasets by study name [-].
    images : mapping of str to sequence of FigureImage
        The figures by study name [-].
    studies : mapping of str to StudyInfo
        Every study of the report (run or not), in report order [-].
    run_info : mapping
        Header facts (version, options...) [-].

    Returns
    -------
    list
    """
    from magspring import __version__

    b: list[Any] = [_H(1, "magspring reproduction report")]
    info = {"magspring version": __version__, **{str(k): str(v) for k, v in run_info.items()}}
    b.append(_P("Paper: \"An Analytical and Numerical Study of Magnetic Spring Suspension with Energy Recovery "
                "Capabilities\". The paper model is the paper's equations as printed; the physical model is the "
                "corrected one (DESIGN.md section 4). Every published number is shown exactly as printed."))
    b.append(_Table(("Run", ""), tuple(info.items())))
    srows = []
    for name, st in studies.items():
        srows.append((name, st.title, st.paper_ref, st.status + (f": {st.error}" if st.error else ""),
                      "" if st.elapsed_s is None else f"{st.elapsed_s:.1f} s"))
    b.append(_Table(("Study", "Title", "Paper", "Status", "Time"), tuple(srows), caption="Studies"))

    # summary ------------------------------------------------------------------------------------------------
    b.append(_H(2, "Summary: every published number beside this run's", "summary"))
    b.append(_P("Ratio = this run / published. For a bound (<, >) the ratio is to the bound, with whether it "
                "holds; for a range, whether this run's value lies within it. \"not computed\": the study did "
                "not run or its dataset lacks the variable; \"not recorded\": the dataset does not record that "
                "input. Unless a note says otherwise, the physical model's acceleration is the ISO 2631-1 "
                "weighted RMS a_w of the absolute body acceleration and its power the load power of the quarter "
                "car (Table 3, Figs. 10-13) or the electrical power times the efficiency chain (Figs. 5-7); the "
                "paper model's values follow the paper's own definitions as recorded in each study's choices."))
    groups = (("Results and claims", ("result", "claim")), ("Inputs the paper states", ("input",)),
              ("Tables 1 and 2", ("table",)), ("Numbers the paper cites", ("cited",)))
    for title, kinds in groups:
        b.append(_H(3, title))
        pvs = PV.values_for(kinds=kinds)
        if kinds == ("cited",):  # nothing of this run to put beside them
            rows = tuple((pv.ref, pv.quantity, pv.display, pv.note or _DASH) for pv in pvs)
            b.append(_Table(("Where", "Quantity", "Published (as printed)", "Notes"), rows))
            continue
        if kinds == ("table",):
            rows = []
            for pv in pvs:
                o = ours_for(pv, datasets)
                rows.append((pv.ref, pv.quantity, pv.display, _fmt_value(o.paper, pv), _ratio(o.paper, pv),
                             _fmt_value(o.physical, pv), _ratio(o.physical, pv)))
            b.append(_Table(("Where", "Quantity", "Published (as printed)", "magspring: paper reading", "Check",
                             "magspring: ISO 2631-1", "Check"), tuple(rows),
                            caption="Classification tables: magspring's bands beside the printed limits"))
            continue
        rows = tuple(_row(pv, ours_for(pv, datasets)) for pv in pvs)
        b.append(_Table(_SUMMARY_HEADER, rows))

    # per study ------------------------------------------------------------------------------------------------
    for name, st in studies.items():
        ds = datasets.get(name)
        title = st.title
        b.append(_H(2, f"{title} ({st.paper_ref})", _anchor(name)))
        if ds is None:
            why = f"failed: {st.error}" if st.status == "failed" else st.status
            b.append(_P(f"Study {name}: {NOT_COMPUTED} ({why}).", "nc"))
        pvs = PV.values_for(name)
        if pvs:
            rows = tuple(_row(pv, ours_for(pv, datasets), section=True) for pv in pvs if pv.kind != "cited")
            b.append(_Table(_SECTION_HEADER, rows, caption="Published values and this run"))
        if ds is not None and name == "table3":
            b.extend(_table3_blocks(ds, datasets))
        if ds is not None and name == "forensics":
            b.extend(_forensics_blocks(ds))
        for img in images.get(name, ()):
            b.append(_Fig(img))
        b.append(_H(3, "Why the numbers differ"))
        b.append(_P(explanation(name, datasets)))
        if ds is not None:
            b.extend(_choices_blocks(ds))
            b.extend(_dataset_blocks(ds))

    # tables 1 and 2 -------------------------------------------------------------------------------------------
    from magspring.metrics.comfort import ISO_COMFORT_BANDS, PAPER_COMFORT_BANDS

    b.append(_H(2, "Tables 1 and 2 as printed", "tables"))
    rows = tuple((printed, label, f"{pb.label}: {fmt_num(pb.lower, 3)}–{fmt_num(pb.upper, 3)}",
                  f"{ib.label}: {fmt_num(ib.lower, 3)}–{fmt_num(ib.upper, 3)}")
                 for (printed, label, _, _), pb, ib in zip(PV.TABLE1_ROWS, PAPER_COMFORT_BANDS, ISO_COMFORT_BANDS,
                                                                       strict=True))
    b.append(_Table(("Acceleration (m/s^2), as printed", "Comfort level", "magspring: paper reading (mean |ÿ|)",
                     "magspring: ISO 2631-1 C.2.3 (a_w)"), rows,
                    caption="Table 1 (section 3.1). The paper prints strict inequalities; magspring closes the "
                            "limits as ISO 2631-1 does."))
    b.append(_Table(("IRI (m/km)", "Example road type", "Comment"), PV.TABLE2_ROWS,
                    caption="Table 2 (section 3.3) [32,34]"))
    return b


# ------------------------------------------------------------------------------------------------------------------
# renderers
# ------------------------------------------------------------------------------------------------------------------
_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,Helvetica,Arial,sans-serif;margin:2em auto;max-width:1300px;
padding:0 1em;color:#1b1b1b;line-height:1.45}
h1{border-bottom:2px solid #333}h2{border-bottom:1px solid #aaa;margin-top:2em}
table{border-collapse:collapse;margin:0.8em 0;font-size:0.85em}
th,td{border:1px solid #bbb;padding:3px 6px;vertical-align:top;text-align:left}
th{background:#eef}caption{caption-side:top;text-align:left;font-weight:600;padding:4px 0}
td.nc,p.nc{color:#9a3b00}td.num{text-align:right;white-space:nowrap}
figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:0.9em;color:#333}pre{background:#f6f6f6;padding:0.6em;overflow-x:auto;font-size:0.85em}
nav ul{columns:2}details{margin:0.6em 0}summary{cursor:pointer;font-weight:600}
""".strip()


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _html_block(bl: Any, out: list[str]) -> None:
    if isinstance(bl, _H):
        aid = f' id="{_e(bl.anchor)}"' if bl.anchor else ""
        out.append(f"<h{bl.level}{aid}>{_e(bl.text)}</h{bl.level}>")
    elif isinstance(bl, _P):
        cls = f' class="{_e(bl.cls)}"' if bl.cls else ""
        out.append(f"<p{cls}>{_e(bl.text)}</p>")
    elif isinstance(bl, _Table):
        out.append("<table>")
        if bl.caption:
            out.append(f"<caption>{_e(bl.caption)}</caption>")
        out.append("<thead><tr>" + "".join(f"<th>{_e(h)}</th>" for h in bl.header) + "</tr></thead><tbody>")
        for r in bl.rows:
            cells = []
            for c in r:
                cls = ' class="nc"' if str(c).startswith((NOT_COMPUTED, NOT_RECORDED)) else ""
                cells.append(f"<td{cls}>{_e(c)}</td>")
            out.append("<tr>" + "".join(cells) + "</tr>")
        out.append("</tbody></table>")
    elif isinstance(bl, _Fig):
        im = bl.image
        data = base64.b64encode(im.png).decode("ascii")
        out.append(f'<figure id="figure-{_e(im.stem)}"><img src="data:image/png;base64,{data}" '
                   f'alt="{_e(im.caption)}"><figcaption>{_e(im.stem)}: {_e(im.caption)}</figcaption></figure>')
    elif isinstance(bl, _Pre):
        out.append(f"<pre>{_e(bl.text)}</pre>")
    elif isinstance(bl, _Details):
        out.append(f"<details><summary>{_e(bl.summary)}</summary>")
        for sub in bl.blocks:
            _html_block(sub, out)
        out.append("</details>")
    else:  # pragma: no cover - programming error
        raise TypeError(f"unknown report block {bl!r}")


def render_html(blocks: Sequence[Any]) -> str:
    """The report as one self-contained HTML page (no script, no external resource).

    Parameters
    ----------
    blocks : sequence
        Output of :func:`report_blocks` [-].

    Returns
    -------
    str
        HTML text; all text is escaped with :func:`html.escape`.
    """
    title = next((bl.text for bl in blocks if isinstance(bl, _H) and bl.level == 1), "magspring report")
    toc = [f'<li><a href="#{_e(bl.anchor)}">{_e(bl.text)}</a></li>' for bl in blocks
           if isinstance(bl, _H) and bl.level == 2 and bl.anchor]
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           '<meta name="viewport" content="width=device-width, initial-scale=1">',
           f"<title>{_e(title)}</title><style>{_CSS}</style></head><body>"]
    body: list[str] = []
    for bl in blocks:
        _html_block(bl, body)
    # table of contents after the first heading
    out.append(body[0])
    out.append("<nav><ul>" + "".join(toc) + "</ul></nav>")
    out.extend(body[1:])
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def _m(text: Any) -> str:
    """Markdown-safe text: HTML escaped (renderers pass HTML through), table pipes and newlines neutralised."""
    return html.escape(str(text), quote=False).replace("|", "\\|").replace("\r", " ").replace("\n", " ")


def _md_block(bl: Any, out: list[str]) -> None:
    if isinstance(bl, _H):
        out.append(f"{'#' * bl.level} {_m(bl.text)}\n")
    elif isinstance(bl, _P):
        out.append(f"{_m(bl.text)}\n")
    elif isinstance(bl, _Table):
        if bl.caption:
            out.append(f"**{_m(bl.caption)}**\n")
        out.append("| " + " | ".join(_m(h) or " " for h in bl.header) + " |")
        out.append("|" + "|".join("---" for _ in bl.header) + "|")
        for r in bl.rows:
            out.append("| " + " | ".join(_m(c) for c in r) + " |")
        out.append("")
    elif isinstance(bl, _Fig):
        im = bl.image
        target = im.png_path or f"figures/{im.stem}.png"
        out.append(f"![{_m(im.stem)}: {_m(im.caption)}]({target})\n")
        out.append(f"*{_m(im.stem)}: {_m(im.caption)}*" + (f" (SVG: [{im.svg_path}]({im.svg_path}))"
                                                            if im.svg_path else "") + "\n")
    elif isinstance(bl, _Pre):
        out.append("```\n" + str(bl.text).replace("```", "'''") + "\n```\n")
    elif isinstance(bl, _Details):
        out.append(f"**{_m(bl.summary)}**\n")
        for sub in bl.blocks:
            _md_block(sub, out)
    else:  # pragma: no cover
        raise TypeError(f"unknown report block {bl!r}")


def render_markdown(blocks: Sequence[Any]) -> str:
    """The report as Markdown; figures are referenced as their PNG files (``figures/<stem>.png``).

    Parameters
    ----------
    blocks : sequence
        Output of :func:`report_blocks` [-].

    Returns
    -------
    str
    """
    out: list[str] = []
    for bl in blocks:
        _md_block(bl, out)
    return "\n".join(out).rstrip() + "\n"


# ------------------------------------------------------------------------------------------------------------------
# figures and the whole report
# ------------------------------------------------------------------------------------------------------------------
def render_figures(name: str, ds, fig_dir: str | Path | None = None, *, rel_to: str | Path | None = None,
                   dpi: int = 100) -> list[FigureImage]:
    """Plot study ``name`` and return its PNGs; with ``fig_dir``, also write ``<stem>.png`` and ``.svg`` there.

    Parameters
    ----------
    name : str
        Study name [-].
    ds : xarray.Dataset
        Its dataset [-].
    fig_dir : str or Path, optional
        Folder for the PNG and SVG files (created if missing) [-].
    rel_to : str or Path, optional
        Folder the recorded paths are relative to (the report folder; default ``fig_dir``'s parent) [-].
    dpi : int, optional
        PNG resolution [dots per inch].

    Returns
    -------
    list of FigureImage
        A study whose plot function fails gives one placeholder figure that says so.
    """
    from magspring.io.results import atomic_savefig, atomic_write_bytes
    from magspring.report import figures as F

    try:
        figs = F.plot_study(name, ds)
    except Exception as exc:  # a plot defect must not lose the report
        fig, axes = F._new(name, f"{name}: figure {NOT_COMPUTED}", size=(8.0, 2.5))
        F._not_computed(axes[0, 0], f"{type(exc).__name__}: {exc}")
        figs = [fig]
    out: list[FigureImage] = []
    seen: set[str] = set()
    folder = Path(fig_dir) if fig_dir is not None else None
    if folder is not None:
        folder.mkdir(parents=True, exist_ok=True)
    base = Path(rel_to) if rel_to is not None else (folder.parent if folder is not None else None)
    for i, fig in enumerate(figs):
        stem = re.sub(r"[^A-Za-z0-9_.-]", "_", fig.get_label() or f"{name}_{i + 1}")
        if stem in seen:
            stem = f"{stem}_{i + 1}"
        seen.add(stem)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        png = buf.getvalue()
        # the layout is solved by the PNG draw; keep it for the SVG instead of solving it again
        fig.set_layout_engine("none")
        png_rel = svg_rel = None
        if folder is not None:
            p_png = atomic_write_bytes(folder / f"{stem}.png", png)
            p_svg = atomic_savefig(fig, folder / f"{stem}.svg", dpi=dpi)
            png_rel = p_png.relative_to(base).as_posix() if base is not None else p_png.as_posix()
            svg_rel = p_svg.relative_to(base).as_posix() if base is not None else p_svg.as_posix()
        out.append(FigureImage(study=name, stem=stem, caption=F.figure_caption(fig), png=png, png_path=png_rel,
                               svg_path=svg_rel))
    return out


def _study_info(name: str, ds) -> StudyInfo:
    t, r = _DEFAULT_TITLES.get(name, (name, ""))
    if ds is not None:
        t = str(ds.attrs.get("title", t))
        r = str(ds.attrs.get("paper_ref", r))
    return StudyInfo(name=name, title=t, paper_ref=r, status="ok" if ds is not None else "not run")


def ordered(names: Sequence[str]) -> list[str]:
    """Study names in report order (:data:`STUDY_ORDER` first, then the rest as given).

    Parameters
    ----------
    names : sequence of str
        Study names [-].

    Returns
    -------
    list of str
    """
    known = [n for n in STUDY_ORDER if n in names]
    return known + [n for n in names if n not in STUDY_ORDER]


def build_report(out_dir: str | Path, datasets: Mapping[str, Any], *,
                 figures: Mapping[str, Sequence[FigureImage]] | None = None,
                 studies: Mapping[str, StudyInfo] | None = None,
                 run_info: Mapping[str, Any] | None = None,
                 include_missing: bool = True) -> ReportFiles:
    """Write ``report.html`` and ``report.md`` (and the figures, unless given) into ``out_dir``.

    Parameters
    ----------
    out_dir : str or Path
        Report folder (created if missing) [-].
    datasets : mapping of str to xarray.Dataset
        The studies' datasets by name; a value of None is a study without a dataset [-].
    figures : mapping of str to sequence of FigureImage, optional
        Pre-rendered figures by study (:func:`render_figures`); default: render every dataset's figures into
        ``out_dir/figures`` [-].
    studies : mapping of str to StudyInfo, optional
        Status, titles and timings by study; default from the datasets' attributes [-].
    run_info : mapping, optional
        Header facts (options, times) [-].
    include_missing : bool, optional
        Also give a "not computed" section to the paper's studies that are not in ``datasets`` [-].

    Returns
    -------
    ReportFiles
    """
    import xarray as xr

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"report folder {str(out)!r} is a file; give a folder")
    out.mkdir(parents=True, exist_ok=True)
    for k, v in datasets.items():
        if v is not None and not isinstance(v, xr.Dataset):
            raise InputError(f"dataset {k!r} must be an xarray.Dataset, got {type(v).__name__}")
    names = list(datasets)
    if studies is not None:
        names += [n for n in studies if n not in names]
    if include_missing:
        names += [n for n in STUDY_ORDER if n not in names]
    infos: dict[str, StudyInfo] = {}
    for n in ordered(names):
        infos[n] = (studies or {}).get(n) or _study_info(n, datasets.get(n))
    written: list[Path] = []
    if figures is None:
        figures = {}
        for n in infos:
            if datasets.get(n) is not None:
                figures[n] = render_figures(n, datasets[n], out / "figures", rel_to=out)
        for imgs in figures.values():
            for im in imgs:
                written += [out / p for p in (im.png_path, im.svg_path) if p]
    info = {"created (UTC)": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            **dict(run_info or {})}
    blocks = report_blocks(datasets, figures, infos, info)
    from magspring.io.results import atomic_write_text

    h = atomic_write_text(out / "report.html", render_html(blocks))
    m = atomic_write_text(out / "report.md", render_markdown(blocks))
    return ReportFiles(html=h, markdown=m, figures=tuple(written))
