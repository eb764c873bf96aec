"""Table 3 forensics on the road: each road reading of the IRI series as a base-motion signal, and one run of it.

:func:`_run_road` simulates one road reading at one speed with the paper's model and returns every power and
acceleration reading of :mod:`magspring.studies.forensics_readings` read off that run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.studies.forensics_readings import FEATURE_DENSITY

__all__ = ["OUTPUT_RATE"]

# ----------------------------------------------------------------------------------------------------------------
# road readings -> SampledSignal
# ----------------------------------------------------------------------------------------------------------------


def _uniform_segments(table) -> float:
    lengths = np.asarray(table.end - table.start, dtype=float)
    if not table.is_contiguous or np.ptp(lengths) > 1e-9 * lengths.max():
        raise InputError(
            f"IRI table {table.name!r} must have contiguous segments of one length for the sampled readings "
            f"(lengths {lengths.min():g}-{lengths.max():g} m); resample the table first"
        )
    return float(lengths[0])


def _drive_time(table, speed: float, duration: float | None) -> float:
    full = float(table.end[-1] - table.start[0]) / speed
    return full if duration is None else min(float(duration), full)


def _sig_elevation(table, speed: float, duration: float | None, _ctx: dict):
    from magspring.excitation.signals import SampledSignal

    seg = _uniform_segments(table)
    z = table.iri * seg / 1000.0
    return SampledSignal(dt=seg / speed, displacement=z, name="IRI x segment length as elevation",
                         meta={"reading": "iri-elevation", "segment_m": seg})


def _sig_elevation_spline(table, speed: float, duration: float | None, _ctx: dict):
    from magspring.excitation.roads import RoadProfile

    seg = _uniform_segments(table)
    prof = RoadProfile(distance=0.5 * (table.start + table.end), elevation=table.iri * seg / 1000.0,
                       name="IRI x segment length as elevation (spline)")
    full = prof.length / speed
    dur = None if duration is None or duration >= full else float(duration)
    return prof.at_speed(speed, points_per_wavelength=32, duration=dur)


def _sig_slope(table, speed: float, duration: float | None, _ctx: dict):
    from magspring.excitation.signals import SampledSignal

    seg = _uniform_segments(table)
    dt = seg / speed
    vel = table.iri / 1000.0 * speed
    disp = np.concatenate([[0.0], np.cumsum(0.5 * (vel[1:] + vel[:-1]) * dt)])
    return SampledSignal(dt=dt, velocity=vel, displacement=disp, name="IRI as slope x speed",
                         meta={"reading": "iri-slope", "segment_m": seg})


def _sig_feature(table, speed: float, duration: float | None, ctx: dict, *, amplitude: str):
    from magspring.excitation.signals import SampledSignal

    seg = _uniform_segments(table)
    lam = 1.0 / FEATURE_DENSITY
    f = speed * FEATURE_DENSITY
    w = 2.0 * math.pi * f
    fs = 32.0 * f
    t_end = _drive_time(table, speed, duration)
    t = np.arange(math.floor(t_end * fs + 1e-9) + 1) / fs
    x = table.start[0] + speed * t
    idx = np.minimum(np.searchsorted(table.end, x, side="right"), table.n - 1)
    length = lam / 4.0 if amplitude == "slope" else seg
    amp = table.iri[idx] / 1000.0 * length
    c, s = np.cos(w * t), np.sin(w * t)
    return SampledSignal(dt=1.0 / fs, displacement=amp * c, velocity=-amp * w * s, acceleration=-amp * w * w * c,
                         name=f"feature sine, A = IRI x {length:.4g} m",
                         meta={"reading": "feature-sine" if amplitude == "slope" else "feature-sine-segment",
                               "frequency_Hz": f, "amplitude_length_m": length, "deterministic": True})


def _sig_profile(table, speed: float, duration: float | None, ctx: dict):
    from magspring.excitation.iri import profile_from_iri

    if "profile" not in ctx:
        ctx["profile"] = profile_from_iri(table, seed=ctx["seed"], dx=0.25)
    prof = ctx["profile"]
    full = prof.length / speed
    dur = None if duration is None or duration >= full else float(duration)
    return prof.at_speed(speed, duration=dur)


_ROAD_BUILDERS: dict[str, Callable] = {
    "iso8608-profile": _sig_profile,
    "iri-elevation": _sig_elevation,
    "iri-elevation-spline": _sig_elevation_spline,
    "iri-slope": _sig_slope,
    "feature-sine": lambda t, v, d, c: _sig_feature(t, v, d, c, amplitude="slope"),
    "feature-sine-segment": lambda t, v, d, c: _sig_feature(t, v, d, c, amplitude="segment"),
}

_SIM_KEYS: dict[str, str] = {
    "electrical": "mean_electrical_power_W",
    "eq11-mean": "mean_eq11_power_W",
    "eq11-abs": "mean_abs_eq11_power_W",
    "eq11-rms": "rms_eq11_power_W",
    "eq13-gap": "mean_eq13_power_gap_W",
    "eq13-deviation": "mean_eq13_power_deviation_W",
    "mean-abs": "mean_abs_relative_acceleration_m_s2",
    "rms": "rms_relative_acceleration_m_s2",
}

OUTPUT_RATE: float = 50.0
"""Output (averaging) rate of every run [Hz]: 17 samples per period of the paper-n52 model's tangent natural
frequency (2.88 Hz); the RK4 step is set by the engine (<= 1/(25 f_n) and <= the input's sample interval)."""


def _run_road(system, road: str, table, speed: float, duration: float | None, settle: float, ctx: dict) -> dict:
    """Simulate one road reading at one speed; return the metrics (NaN when the run did not finish)."""
    from magspring.solve.api import simulate
    from magspring.solve.packing import pack_excitation

    sig = _ROAD_BUILDERS[road](table, speed, duration, ctx)
    dur = sig.duration if duration is None else min(float(duration), sig.duration)
    res = simulate(system, sig, dur, store=False, output_rate=OUTPUT_RATE, settle=min(settle, 0.5 * dur))
    status, summary = res.status, res.summary
    out: dict[str, Any] = {"status": status, "duration": float(dur)}
    ok = status == "ok"
    for k, key in _SIM_KEYS.items():
        out[k] = float(summary[key]) if ok and key in summary else math.nan
    pex = pack_excitation(sig, dur)
    t = float(sig.t0) + float(sig.dt) * np.arange(pex.exa.size)
    win = (t >= min(settle, 0.5 * dur)) & (t <= dur + 1e-9)
    out["eq11-base-abs"] = float(system.mass * np.mean(np.abs(pex.exa[win] * pex.exv[win])))
    out["peak_base_acceleration"] = float(np.max(np.abs(pex.exa[win])))
    pk = summary.get("peak_relative_acceleration_m_s2", math.nan) if ok else math.nan
    out["peak_accel"] = float(pk)
    return out
