"""What this run says for each number the paper publishes (:func:`ours_for`).

For each published number, :class:`Ours` holds the paper model's and the physical model's values, read out of the
studies' datasets, with the physical bound that applies.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from magspring.report import paper_values as PV
from magspring.report.lookup import (
    _attr,
    _choice,
    _coord_range,
    _fig3_spread,
    _finite,
    _hit_range,
    _paper_spacing,
    _range,
    _scalar,
    _series,
    _share_below,
    _spacing,
    _stat,
    _trend,
)
from magspring.report.numbers import _DASH, NOT_COMPUTED, Value, _span, fmt_num, fmt_power

__all__ = ["Ours", "ours_for"]

_G = 9.80665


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
    paper_se, physical_se : float, optional
        Batch-means standard error of ``paper`` / ``physical`` where it is a time average from random input
        (:mod:`magspring.solve.uncertainty`), in the value's unit [SI]; None where none applies.
    """

    paper: Value = None
    physical: Value = None
    bound: str = ""
    note: str = ""
    paper_se: float | None = None
    physical_se: float | None = None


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
    rb_text = f"road bound {fmt_power(rb)}" if rb is not None else f"road bound {NOT_COMPUTED}"
    return f"{rb_text}; propulsion of a 1600 kg car {fmt_power(pp)} (scale)"


def _crossing(speeds: np.ndarray, power: np.ndarray, level: float) -> Value:
    ok = np.isfinite(power) & np.isfinite(speeds)
    s, p = speeds[ok], power[ok]
    if not s.size:
        return None
    above = np.flatnonzero(p >= level)
    if not above.size:
        return f"not reached (at most {fmt_power(np.max(p))} up to {fmt_num(np.max(s), 3)} km/h)"
    i = int(above[0])
    if i == 0:
        return f"at or below {fmt_num(s[0], 3)} km/h"
    s0, s1, p0, p1 = s[i - 1], s[i], p[i - 1], p[i]
    if p0 > 0 and p1 > 0:
        frac = (math.log(level) - math.log(p0)) / (math.log(p1) - math.log(p0))
    else:
        frac = (level - p0) / (p1 - p0)
    return float(s0 + frac * (s1 - s0))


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


def _spacing_note(f9) -> str:
    lo, hi = _paper_spacing()
    paper = f"the paper's 0.1 Hz at 1 km/h and 10 Hz at 130 km/h imply {fmt_num(lo, 3)}–{fmt_num(hi, 3)} m"
    sp = _spacing(f9)
    if sp is None:
        return f"Fig. 9 hit frequency, all definitions; feature spacing {NOT_COMPUTED} ({paper})"
    ours = "; ".join(f"{k or 'features'} every {_span(a, b)} m" for k, (a, b) in sp.items())
    return f"Fig. 9 hit frequency, all definitions; feature spacing (speed / hit frequency): {ours}; {paper}"


def _fig10_accel(ds, model: str, var: str, fn) -> float | None:
    return _stat(ds, var, lambda v: fn(np.abs(v)), model=model)


def _efficiency() -> float:
    from magspring.physics.transducer import Efficiency

    return Efficiency().total


def ours_for(pv: PV.PaperValue, datasets: Mapping[str, Any]) -> Ours:
    """This run's values for the published number ``pv``; a paper-model value on the road names the road band.

    The paper states no band for its road profile, and the paper model's road numbers depend on it (the
    ``sensitivity`` study), so every Table 3, Figs. 10-11 and Fig. 13 row's note names the band of the dataset.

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
    o = _ours_for(pv, datasets)
    study = pv.study or pv.key.partition(".")[0]
    ds = datasets.get(study) if study in ("table3", "fig10", "fig13") else None
    band = _choice(ds, "profile_band_cycles_per_m") if ds is not None else None
    if band and o.paper is not None:
        note = f"paper model on magspring's road input, profile band {band} cycles/m"
        o = replace(o, note="; ".join(x for x in (o.note, note) if x))
    return o


def _ours_for(pv: PV.PaperValue, datasets: Mapping[str, Any]) -> Ours:
    """:func:`ours_for` before the road band is named: the values read out of the datasets, key by key."""
    d = datasets
    key = pv.key
    group, _, rest = key.partition(".")
    t3, f5, f7, f8, f9, f10, f13 = (d.get(n) for n in ("table3", "fig5", "fig7", "fig8", "fig9", "fig10", "fig13"))
    if group == "table3" and rest.startswith(("accel.", "power.")):
        what, _, s = rest.partition(".")
        sp = float(s)
        if what == "accel":
            return Ours(_scalar(t3, "paper_model_accel", speed=sp), _scalar(t3, "physical_a_w", speed=sp),
                        paper_se=_scalar(t3, "paper_model_accel_se", speed=sp),
                        physical_se=_scalar(t3, "physical_a_w_se", speed=sp))
        return Ours(_scalar(t3, "paper_model_power", speed=sp), _scalar(t3, "physical_power", speed=sp),
                    bound=_speed_bound(d, sp), paper_se=_scalar(t3, "paper_model_power_se", speed=sp),
                    physical_se=_scalar(t3, "physical_power_se", speed=sp))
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
        phys: Value = ("not applied: the coil model splits the power between coil and load resistance (load "
                       "power i^2 R_L; docs/physics/energy.md)") if key == "sec31.matching" else v
        return Ours(v, phys, note="magspring.physics.transducer.Efficiency")
    if key == "fig3.equivalent":
        f3 = d.get("fig3")
        return Ours(_fig3_spread(f3, "magnetic_eq1"), _fig3_spread(f3, "magnetic"),
                    note="spread of the nonlinear curves at x = 0.25")
    if key == "sec31.freq":
        r = _hit_range(f9)
        return Ours(r, "(same road)" if r is not None else None, note=_spacing_note(f9))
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
                    note="physical: electrical power x the efficiency chain",
                    paper_se=_scalar(f7, f"{var}_se", model="paper"),
                    physical_se=_scalar(f7, f"{var}_se", model="physical"))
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
                    note="paper: mean |ÿ| (relative); physical: ISO 2631-1 a_w of the body",
                    paper_se=_attr(f10, "paper_mean_abs_relative_acceleration_m_s2_se"),
                    physical_se=_attr(f10, "physical_a_w_m_s2_se"))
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
        pse, phse = _attr(f10, "paper_mean_recoverable_power_W_se"), _attr(f10, "physical_mean_load_power_W_se")
        return Ours(None if p is None else k * p, None if ph is None else k * ph, bound=bound,
                    note="x 4 suspensions" if k == 4.0 else "physical: load power",
                    paper_se=None if pse is None else k * pse, physical_se=None if phse is None else k * phse)
    if key == "fig10.power_peaks":
        p = _stat(f10, "power", np.max, model="paper")
        ph = _stat(f10, "power", np.max, model="physical")
        return Ours(None if p is None else f"peak {fmt_power(p)}", None if ph is None else f"peak {fmt_power(ph)}")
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
            bound = f"road bound at {fmt_num(sp[-1], 3)} km/h: {fmt_power(rb[-1])}"
        return Ours(out[0], out[1], bound=bound, note="one suspension, interpolated in log power")
    return Ours(_DASH, _DASH)
