"""The frequency domain against the time domain: the quarter car's output PSDs from a simulation and in closed form.

:func:`spectral_check` drives the physical medium-car quarter car (:meth:`QuarterCar.from_preset("medium-car")
<magspring.dynamics.quarter_car.QuarterCar.from_preset>`) over a synthetic ISO 8608 road at a constant speed
(:func:`magspring.roads.iso8608_profile`, random-phase synthesis in the ISO band 0.011-2.83 cycle/m), estimates the
one-sided PSDs of its absolute body acceleration and its suspension travel with Welch's method (Welch, 1967: Hann
window, 50 % overlap, mean removed per segment) and puts beside them, on the same frequencies,

* the closed-form PSD of the car linearised at its static point (``road_response(linearise(car))``,
  :mod:`magspring.spectral`) over the same spatial band;
* when :mod:`magspring.spectral.equivalent` is installed, the PSD of the equivalent (Gaussian statistical)
  linearisation, with its validity verdict;

and the three methods' a_w, RMS values and mean powers side by side (the time domain with its batch-means standard
error). The statistical error of one Welch bin of a Gaussian record is ``sqrt(xi / K)`` of the estimate for ``K``
segments, ``xi = 1 + 2 c(1/2)^2 = 1.056`` for a Hann window at 50 % overlap (Welch, 1967, Table 1; ``c = 0.167``).
A random-phase road (fixed amplitudes) scatters less than that: the error is conservative.

Returns data only (an :class:`xarray.Dataset`); the report draws it (:func:`magspring.report.spectral_plots.
plot_spectral_check`).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from magspring._validate import check_positive
from magspring.errors import InputError

__all__ = ["HANN_OVERLAP_FACTOR", "SPECTRAL_CHECK_QUICK", "band_agreement", "spectral_check", "validity_text"]

HANN_OVERLAP_FACTOR: float = 1.0 + 2.0 * 0.167**2
"""Variance factor ``xi`` of a Welch estimate with a Hann window at 50 % overlap (Welch, 1967) [-]."""

SPECTRAL_CHECK_QUICK: dict[str, Any] = {"quick": True}
"""Keyword arguments of the quick study (``magspring reproduce --quick``, tests) [-]."""

_OUTPUTS = (("body_acceleration", "body_acceleration", "(m/s^2)^2/Hz", "absolute body acceleration"),
            ("suspension_travel", "gap", "m^2/Hz", "suspension travel (gap minus its mean)"))
_METRICS = (("a_w", "a_w_m_s2", "m/s^2", "ISO 2631-1 W_k-weighted RMS body acceleration"),
            ("rms_body_acceleration", "rms_body_acceleration_m_s2", "m/s^2", "RMS body acceleration"),
            ("rms_travel", "rms_travel_m", "m", "RMS suspension travel"),
            ("rms_dynamic_tyre_force", "rms_dynamic_tyre_force_N", "N", "RMS dynamic tyre force"),
            ("mean_load_power", "mean_load_power_W", "W", "mean load power"),
            ("mean_total_dissipation", "mean_total_dissipation_W", "W", "mean dissipated power"))
_HANN_BIN_CORRELATION = 2.0 * (4.0 / 9.0) + 2.0 * (1.0 / 36.0)
# squared correlation of a Hann periodogram's bins one and two apart (window spectrum 1/2, -1/4: rho = -2/3, 1/6)


def _loglog_interp(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """``fp(xp)`` at ``x``, interpolated in log-log, 0 outside ``[xp[0], xp[-1]]`` (the road's band)."""
    out = np.zeros(x.size)
    keep = (x >= xp[0]) & (x <= xp[-1])
    pos = fp > 0
    if np.any(keep) and np.count_nonzero(pos) >= 2:
        out[keep] = np.exp(np.interp(np.log(x[keep]), np.log(xp[pos]), np.log(fp[pos])))
    return out


def _equivalent(car, road: str, speed: float, band: tuple[float, float]):
    """The equivalent linearisation, or (None, why) when :mod:`magspring.spectral.equivalent` is not there."""
    try:
        from magspring.spectral.equivalent import equivalent_linearisation
    except ImportError:
        return None, "not available (magspring.spectral.equivalent is not installed)"
    eq = equivalent_linearisation(car, road=road, speed=speed, band=band)
    return eq, validity_text(eq)


def validity_text(eq) -> str:
    """One line on an equivalent linearisation's validity: mean gap, its spread, the Gaussian exceedance
    probabilities and the iteration [-].

    Parameters
    ----------
    eq : EquivalentResult
        From :func:`magspring.spectral.equivalent.equivalent_linearisation` [-].

    Returns
    -------
    str
    """
    exc = ", ".join(f"{k} {float(p):.2g}" for k, p in dict(eq.exceedance).items()) or "none"
    words = "valid" if eq.valid else "NOT valid"
    text = (f"{words}: mean gap {1e3 * eq.mean_gap:.4g} mm (static {1e3 * eq.static_gap:.4g} mm), gap standard "
            f"deviation {1e3 * eq.gap_std:.3g} mm; Gaussian probabilities of reaching: {exc}; "
            f"{eq.iterations} iterations ({'converged' if eq.converged else 'not converged'})")
    if eq.warnings:
        text += "; " + "; ".join(eq.warnings)
    return text


def spectral_check(*, road: str = "C", speed: float = 100.0 / 3.6, duration: float | None = None,
                   segment: float = 8.0, seed: int = 1, settle: float = 2.0, f_max: float = 50.0,
                   quick: bool = False, equivalent: bool = True):
    """The medium-car quarter car's Welch PSDs from a time-domain run beside the linearised closed-form PSDs
    (module docstring).

    Parameters
    ----------
    road : str, optional
        ISO 8608 class 'A'..'H' (its geometric-mean level, waviness 2) [-].
    speed : float, optional
        Constant speed [m/s] (default 100 km/h).
    duration : float, optional
        Simulated time [s] (default 120 s; 40 s with ``quick``), the first ``settle`` seconds discarded.
    segment : float, optional
        Welch segment length [s] (resolution ``1 / segment`` [Hz]).
    seed : int, optional
        Seed of the synthetic road [-].
    settle : float, optional
        Start of the analysed window [s].
    f_max : float, optional
        Highest frequency kept [Hz].
    quick : bool, optional
        The short run (40 s) [-].
    equivalent : bool, optional
        Add the equivalent linearisation when :mod:`magspring.spectral.equivalent` is installed [-].

    Returns
    -------
    xarray.Dataset
        Over ``frequency`` [Hz] (the Welch bins in ``(0, f_max]``): ``welch_body_acceleration``,
        ``welch_suspension_travel`` and the same as ``linear_*`` (and ``equivalent_*``) [unit^2/Hz]; over
        ``estimate`` ("time domain", "linearised"(, "equivalent")): ``a_w`` [m/s^2], ``rms_body_acceleration``
        [m/s^2], ``rms_travel`` [m], ``rms_dynamic_tyre_force`` [N], ``mean_load_power`` and
        ``mean_total_dissipation`` [W], each with ``<name>_se`` (batch means; NaN for the closed forms);
        scalars ``welch_relative_se`` (one bin's relative standard error) [-], ``welch_segments`` [-],
        ``road_bound`` [W] and ``body_mode_Hz`` [Hz]. Attributes: ``psd_convention``, ``welch`` (window, overlap,
        segment, K), ``equivalent_validity``, ``choices`` (JSON) and the study's name and title.
    """
    import xarray as xr
    from scipy import signal

    from magspring import roads
    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.solve.api import simulate
    from magspring.spectral import linearise, road_response
    from magspring.studies.paper_common import _version

    v = check_positive("speed", speed, "[m/s]")
    dur = (40.0 if quick else 120.0) if duration is None else check_positive("duration", duration, "[s]")
    seg = check_positive("segment", segment, "[s]")
    st = float(settle)
    if not (0.0 <= st and dur - st >= 2.0 * seg):
        raise InputError(f"the analysed window ({dur:g} s - settle {st:g} s) must hold at least two Welch segments "
                         f"of {seg:g} s; lengthen duration or shorten segment")
    fmax = check_positive("f_max", f_max, "[Hz]")
    cls = str(road).strip().upper()
    car = QuarterCar.from_preset("medium-car")
    length = v * (dur + 1.0) + 10.0
    prof = roads.iso8608_profile(cls, length=length, dx=0.05, seed=seed)
    band = tuple(float(x) for x in prof.meta["band_cycle_per_m"])
    band = (max(band[0], 1.0 / length), band[1])
    res = simulate(car, prof.at_speed(v), dur, settle=st, signals=("gap", "body_acceleration", "tyre_force"))
    if res.status != "ok":
        raise InputError(f"the time-domain run ended with status {res.status!r} ({res.message}); choose a smoother "
                         f"road or a lower speed")
    t = np.asarray(res.time)
    win = t >= st
    fs = 1.0 / float(np.median(np.diff(t)))
    nper = int(round(seg * fs))
    welch, K = {}, 0
    for key, sig, _unit, _ln in _OUTPUTS:
        x = np.asarray(res.signals[sig], float)[win]
        fw, pw = signal.welch(x, fs=fs, window="hann", nperseg=nper, noverlap=nper // 2, detrend="constant")
        welch[key] = pw
        K = (x.size - nper) // (nper - nper // 2) + 1
    keep = (fw > 0) & (fw <= fmax)
    f = fw[keep]
    lin = linearise(car)
    lresp = road_response(lin, cls, speed=v, band=band)
    models = {"linearised": lresp}
    eq, validity = (None, "not computed (equivalent=False)")
    if equivalent:
        eq, validity = _equivalent(car, cls, v, band)
        if eq is not None:
            models["equivalent"] = eq.response
    s = res.summary
    gap = np.asarray(res.signals["gap"], float)[win]
    td = {"a_w": s.get("a_w_m_s2"), "rms_body_acceleration": s.get("rms_body_acceleration_m_s2"),
          "rms_travel": float(np.std(gap)), "rms_dynamic_tyre_force": s.get("rms_dynamic_tyre_force_N"),
          "mean_load_power": s.get("mean_load_power_W"), "mean_total_dissipation": s.get("mean_total_dissipation_W")}
    td_se = {"a_w": s.get("a_w_m_s2_se"), "rms_body_acceleration": s.get("rms_body_acceleration_m_s2_se"),
             "rms_dynamic_tyre_force": s.get("rms_dynamic_tyre_force_N_se"),
             "mean_load_power": s.get("mean_load_power_W_se"),
             "mean_total_dissipation": s.get("mean_total_dissipation_W_se")}
    methods = ["time domain", *models]
    data: dict[str, Any] = {}
    for key, _sig, unit, ln in _OUTPUTS:
        data[f"welch_{key}"] = (("frequency",), welch[key][keep], {"units": unit, "long_name": f"Welch PSD, {ln}"})
        for mname, resp in models.items():
            pre = "linear" if mname == "linearised" else "equivalent"
            data[f"{pre}_{key}"] = (("frequency",), _loglog_interp(f, resp.frequency, resp.psd[key]),
                                    {"units": unit, "long_name": f"{mname} closed-form PSD, {ln}"})
    nan = math.nan
    for key, skey, unit, ln in _METRICS:
        vals = [float(td[key]) if td.get(key) is not None else nan]
        vals += [float(r.summary().get(skey, nan)) for r in models.values()]
        data[key] = (("estimate",), vals, {"units": unit, "long_name": ln})
        se = td_se.get(key)
        data[f"{key}_se"] = (("estimate",), [nan if se is None else float(se)] + [nan] * len(models),
                             {"units": unit, "long_name": f"standard error of the {ln} (batch means)"})
    body_mode = next(m["frequency_Hz"] for m in lin.modes() if m["dominant"] == "body_displacement")
    rel_se = math.sqrt(HANN_OVERLAP_FACTOR / K)
    data.update({
        "welch_relative_se": ((), rel_se, {"units": "-", "long_name": "relative standard error of one Welch bin "
                                                                      "(Gaussian record)"}),
        "welch_segments": ((), int(K), {"units": "-", "long_name": "Welch segments averaged"}),
        "road_bound": ((), float(lresp.bound) if lresp.bound is not None else nan,
                       {"units": "W", "long_name": "road bound pi^2 k_t Gd(n0) n0^2 V (Zuo & Zhang, 2013)"}),
        "body_mode_Hz": ((), float(body_mode), {"units": "Hz", "long_name": "body mode of the linearised car"}),
    })
    ds = xr.Dataset(data, coords={"frequency": ("frequency", f, {"units": "Hz"}), "estimate": methods})
    convention = (f"one-sided PSD per Hz (variance = integral over f > 0); Welch, Hann window, 50 % overlap, "
                  f"segment {seg:g} s ({nper} samples at {fs:.5g} Hz, resolution {1.0 / seg:.4g} Hz), "
                  f"{K} segments, mean removed per segment; one bin's relative standard error "
                  f"sqrt({HANN_OVERLAP_FACTOR:.3f}/K) = {rel_se:.3f}")
    choices = {
        "car": "QuarterCar.from_preset('medium-car') (physical model: exact magnet force, coil, device tables)",
        "road": f"ISO 8608 class {cls} (geometric-mean level, w = 2), random-phase synthesis, seed {int(seed)}, "
                f"band {band[0]:.4g}-{band[1]:.4g} cycle/m, {length:.0f} m",
        "speed": f"{v:.4g} m/s ({3.6 * v:.4g} km/h), constant",
        "time_domain": f"magspring.simulate, {dur:g} s, analysed after {st:g} s",
        "linearised": "road_response(linearise(car)) over the same spatial band (tangent stiffness at the static "
                      "gap; end stops, friction, lift-off and the spring's curvature left out)",
        "equivalent": validity,
        "road_filter": "the road at speed is low-passed at 4 cycle/m (zero-phase Butterworth) beyond the "
                       "synthesis band's 2.83 cycle/m; the closed forms do not include that filter (it cuts the "
                       "top of the band by about 10 %, far above the body mode)",
        "psd_convention": convention,
    }
    ds.attrs.update({
        "study": "spectral", "title": "Frequency domain: linearised PSD beside the time-domain Welch PSD",
        "paper_ref": "issue 20, frequency domain", "road_class": cls, "speed_m_per_s": v, "duration_s": dur,
        "settle_s": st, "seed": int(seed), "psd_convention": convention,
        "welch": json.dumps({"window": "hann", "overlap": 0.5, "segment_s": seg, "nperseg": nper,
                             "sample_rate_Hz": fs, "segments": int(K), "detrend": "constant"}),
        "equivalent_validity": validity, "time_domain_status": res.status,
        "choices": json.dumps(choices), "magspring_version": _version(),
    })
    return ds


def band_agreement(ds, output: str = "body_acceleration", band: tuple[float, float] | None = None,
                   method: str = "linear") -> dict[str, float]:
    """Ratio of the Welch PSD to a closed-form PSD summed over a band, with the ratio's standard error [-].

    The error of the band sum of ``n`` Welch bins of a locally flat spectrum is ``sqrt(xi / K) sqrt(r / n)`` of
    it, ``r = 1 + 2 (4/9) + 2 (1/36)`` the Hann periodogram's correlation between neighbouring bins (its window
    spectrum ``1/2, -1/4``: squared correlations 4/9 one bin apart, 1/36 two apart).

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`spectral_check` [-].
    output : {"body_acceleration", "suspension_travel"}, optional
        [-].
    band : (float, float), optional
        Frequencies [Hz] (default 0.6 to 1.6 times the body mode).
    method : {"linear", "equivalent"}, optional
        Which closed form [-].

    Returns
    -------
    dict
        ``ratio`` (Welch over closed form) [-], ``standard_error`` of the ratio [-], ``bins`` [-] and the
        ``band`` [Hz].
    """
    if f"welch_{output}" not in ds or f"{method}_{output}" not in ds:
        raise InputError(f"the dataset has no welch_{output} or {method}_{output}; output is body_acceleration or "
                         f"suspension_travel, method linear or equivalent (when computed)")
    fb = float(ds["body_mode_Hz"].values)
    lo, hi = (0.6 * fb, 1.6 * fb) if band is None else (float(band[0]), float(band[1]))
    f = np.asarray(ds["frequency"].values, float)
    sel = (f >= lo) & (f <= hi)
    n = int(np.count_nonzero(sel))
    if n < 2:
        raise InputError(f"the band {lo:g}-{hi:g} Hz holds {n} Welch bins; widen it (resolution "
                         f"{f[1] - f[0]:.3g} Hz)")
    w = np.asarray(ds[f"welch_{output}"].values, float)[sel].sum()
    g = np.asarray(ds[f"{method}_{output}"].values, float)[sel].sum()
    se = float(ds["welch_relative_se"].values) * math.sqrt((1.0 + _HANN_BIN_CORRELATION) / n)
    return {"ratio": float(w / g), "standard_error": se, "bins": n, "band": (lo, hi)}
