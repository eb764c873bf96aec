"""Table 3 forensics on the road: the road readings as base-motion signals, the searched suspensions, the runs.

* :data:`_ROAD_BUILDERS` turn the IRI series into a base-motion signal per road reading of
  :mod:`magspring.studies.forensics_readings` (the feature readings take a feature spacing [m]);
* :func:`stiffened_model` and :func:`with_damping_rule` build the suspensions the widened search tries: the paper
  model's magnet stack scaled to a target small-amplitude natural frequency, and Eq. 9's damping or a stated
  damping ratio;
* :func:`_variant_jobs` builds one road signal at one speed and the batches that run every suspension of the grid
  on it; :func:`_run_all` runs the batches of every signal on one pool of threads
  (:func:`magspring.solve.batch.run_batches`) and returns every power and acceleration reading of each run.
"""

from __future__ import annotations

import contextlib
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from magspring.errors import InputError, UnitsWarning

__all__ = ["OUTPUT_RATE", "decay_rate", "stiffened_model", "tangent_natural_frequency", "with_damping_rule"]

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


def _sig_elevation(table, speed: float, duration: float | None, _ctx: dict, _spacing: float):
    from magspring.excitation.signals import SampledSignal

    seg = _uniform_segments(table)
    z = table.iri * seg / 1000.0
    return SampledSignal(dt=seg / speed, displacement=z, name="IRI x segment length as elevation",
                         meta={"reading": "iri-elevation", "segment_m": seg})


def _sig_elevation_spline(table, speed: float, duration: float | None, _ctx: dict, _spacing: float):
    from magspring.excitation.roads import RoadProfile

    seg = _uniform_segments(table)
    prof = RoadProfile(distance=0.5 * (table.start + table.end), elevation=table.iri * seg / 1000.0,
                       name="IRI x segment length as elevation (spline)")
    full = prof.length / speed
    dur = None if duration is None or duration >= full else float(duration)
    return prof.at_speed(speed, points_per_wavelength=32, duration=dur)


def _sig_slope(table, speed: float, duration: float | None, _ctx: dict, _spacing: float):
    from magspring.excitation.signals import SampledSignal

    seg = _uniform_segments(table)
    dt = seg / speed
    vel = table.iri / 1000.0 * speed
    disp = np.concatenate([[0.0], np.cumsum(0.5 * (vel[1:] + vel[:-1]) * dt)])
    return SampledSignal(dt=dt, velocity=vel, displacement=disp, name="IRI as slope x speed",
                         meta={"reading": "iri-slope", "segment_m": seg})


def _sig_feature(table, speed: float, duration: float | None, ctx: dict, spacing: float, *, amplitude: str):
    from magspring.excitation.signals import SampledSignal

    seg = _uniform_segments(table)
    lam = float(spacing)
    f = speed / lam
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
                         name=f"feature sine every {lam:.4g} m, A = IRI x {length:.4g} m",
                         meta={"reading": "feature-sine" if amplitude == "slope" else "feature-sine-segment",
                               "frequency_Hz": f, "spacing_m": lam, "amplitude_length_m": length,
                               "deterministic": True})


def _sig_profile(table, speed: float, duration: float | None, ctx: dict, _spacing: float):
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
    "feature-sine": lambda t, v, d, c, s: _sig_feature(t, v, d, c, s, amplitude="slope"),
    "feature-sine-segment": lambda t, v, d, c, s: _sig_feature(t, v, d, c, s, amplitude="segment"),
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
"""Lowest output (averaging) rate of every run [Hz]: 17 samples per period of the paper-n52 model's tangent natural
frequency (2.88 Hz). A run whose suspension or feature frequency is higher samples at this rate doubled until it
has 17 samples per period of the higher one (the metrics are averaged over the output samples); the RK4 step is
set by the engine (<= 1/(25 f_n) and <= the input's sample interval), so the output rate never shortens it."""

# ----------------------------------------------------------------------------------------------------------------
# the searched suspensions
# ----------------------------------------------------------------------------------------------------------------


@contextlib.contextmanager
def _quiet_units():
    """Silence :class:`~magspring.errors.UnitsWarning` (metre-long or millimetre stacks are meant here)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnitsWarning)
        yield


def tangent_natural_frequency(system) -> float:
    """Small-amplitude natural frequency ``sqrt(k(y0) / m) / (2 pi)`` of a paper model [Hz].

    ``k(y0)`` is the tangent stiffness of the model's spring (its own force law) at its static gap ``y0`` (Eq. 10
    with the model's gravity sign), ``m`` its mass.

    Parameters
    ----------
    system : PaperModel
        The paper's model (Eq. 10) [-].

    Returns
    -------
    float
        Natural frequency [Hz].
    """
    sp = system.effective_spring
    return math.sqrt(float(sp.stiffness(system.equilibrium_gap)) / system.mass) / (2.0 * math.pi)


def stiffened_model(system, natural_frequency: float):
    """The paper model with its magnet stack scaled so its small-amplitude natural frequency is the target.

    Construction (geometric similarity): every length of the stack (magnet radius and thickness, fixed magnets'
    too, and the travel L) is multiplied by ``lam = (f0 / f)^2`` and the remanence of every magnet divided by
    ``lam``, with ``f0`` = :func:`tangent_natural_frequency` of ``system`` and ``f`` the target. A pair force scales
    as ``mu0 M^2 x (length)^2`` (Eq. 1: ``K / y^2`` with ``K = pi mu0 M^2 r^4 / 4``; the charge model likewise), so
    at the same relative position ``y / L`` the force is unchanged: the static gap becomes ``lam y0`` (the same
    fraction of the travel, the same weight carried) and the tangent stiffness ``k0 / lam``, hence the natural
    frequency ``f0 / sqrt(lam) = f``. The shape of the force curve (its nonlinearity in ``y / L``), the mass, the
    damping ratios, the force law, gravity and Eq. 9's rule are those of ``system``. Eq. 9's radicand at the static
    gap, ``g / y0``, scales as ``1 / lam`` too. The result is checked: it raises if the built model's natural
    frequency misses the target by more than 1e-6 (relative). Lengths beyond a vehicle suspension's (soft targets
    need metres of travel, stiff ones millimetres) are what the construction asks for: the plausibility warning
    of the magnet classes is silenced here.

    Parameters
    ----------
    system : PaperModel
        The model to scale (e.g. ``PaperModel.from_preset("paper-n52", radicand_rule="abs")``, 2.88 Hz) [-].
    natural_frequency : float
        Target small-amplitude natural frequency [Hz], > 0.

    Returns
    -------
    PaperModel

    Raises
    ------
    InputError
        If the target is not a positive finite number, or the built model misses it.
    """
    f = natural_frequency
    if isinstance(f, bool) or not isinstance(f, (int, float, np.floating, np.integer)) or not (
            math.isfinite(float(f)) and float(f) > 0):
        raise InputError(f"natural frequency must be a positive number [Hz], got {f!r}")
    f = float(f)
    f0 = tangent_natural_frequency(system)
    lam = (f0 / f) ** 2
    sp = system.spring
    scaled = {k: getattr(sp, k) * lam for k in ("radius", "thickness", "travel", "fixed_radius", "fixed_thickness")
              if getattr(sp, k) is not None}
    scaled["remanence"] = sp.remanence / lam
    if sp.fixed_remanence is not None:
        scaled["fixed_remanence"] = sp.fixed_remanence / lam
    with _quiet_units():
        out = replace(system, spring=replace(sp, **scaled))
        got = tangent_natural_frequency(out)  # also builds (and keeps) its effective spring and static gap
    if abs(got / f - 1.0) > 1e-6:
        raise InputError(f"scaling the stack by {lam:.6g} gave {got:.6g} Hz, not the target {f:.6g} Hz; "
                         "choose a target nearer the model's own frequency")
    return out


def with_damping_rule(system, rule: str | float):
    """The paper model with Eq. 9's damping as printed, or a stated (constant) damping ratio.

    Parameters
    ----------
    system : PaperModel
        The model [-].
    rule : "eq9" or float
        ``"eq9"``: the model as given (Eq. 9 along the trajectory, ``damping_law="eq9"``, its own zeta). A number
        ``zeta`` > 0 [-]: constant damping ``c = 2 zeta m w_n`` (``damping_law="tangent"``, ``w_n`` the tangent
        natural frequency), split between mechanical, electrical and parasitic in the model's own shares
        (paper-n52: zeta_m = zeta_e, so ``zeta_e = zeta / 2``; Eq. 12).

    Returns
    -------
    PaperModel
    """
    from magspring.physics.transducer import DampingSplit

    if rule == "eq9":
        rule_kw: dict[str, Any] = {"damping_law": "eq9"}
    elif isinstance(rule, bool) or not isinstance(rule, (int, float, np.floating, np.integer)) or not (
            math.isfinite(float(rule)) and float(rule) > 0):
        raise InputError(f"damping rule must be 'eq9' or a damping ratio > 0 [-], got {rule!r}")
    else:
        d = system.damping
        k = float(rule) / d.total
        rule_kw = {"damping_law": "tangent",
                   "damping": DampingSplit(zeta_m=d.zeta_m * k, zeta_e=d.zeta_e * k, zeta_p=d.zeta_p * k)}
    with _quiet_units():
        out = replace(system, **rule_kw)
        _ = out.equilibrium_gap  # builds (and keeps) its effective spring while the warning is silenced
    return out


def decay_rate(system) -> float:
    """Free-decay rate of the linearised paper model about its static gap [1/s].

    ``zeta w`` with ``w`` the tangent natural frequency [rad/s] for constant damping (``damping_law="tangent"``),
    or Eq. 9's ``sqrt(|radicand|)`` at the static gap (``(F_top - F_bottom) / (m y0)``, which is ``g / y0`` for
    Eq. 10 as printed) for the Eq. 9 laws: Eq. 10's damping term per unit mass is ``2 zeta w y'``.

    Parameters
    ----------
    system : PaperModel
        The paper's model [-].

    Returns
    -------
    float
        Decay rate [1/s]; ``5 / rate`` is five time constants of the start-up transient.
    """
    z = system.damping.total
    if system.damping_law == "tangent":
        return z * 2.0 * math.pi * tangent_natural_frequency(system)
    sp = system.effective_spring
    y0 = system.equilibrium_gap
    rad = abs(float(sp.top_force(y0)) - float(sp.bottom_force(y0))) / (system.mass * y0)
    return z * math.sqrt(rad)


# ----------------------------------------------------------------------------------------------------------------
# the runs
# ----------------------------------------------------------------------------------------------------------------


def _output_rate(frequency: float) -> float:
    """Output rate for a run whose fastest frequency is ``frequency`` [Hz]: :data:`OUTPUT_RATE` doubled until it
    gives at least 17 samples per period [Hz] (few distinct rates, so the engine's weighting filters are designed
    once per rate)."""
    rate = OUTPUT_RATE
    while rate < 17.0 * frequency:
        rate *= 2.0
    return rate


_RUN_OPTIONS: dict[str, Any] = {"summary": "unweighted", "standard_errors": False}
"""What every forensics run computes: the full summary but the ISO 2631 weighting filter and the batch sums of the
standard errors, which no reading takes (the readings are the mean powers and the mean, RMS and peak relative
accelerations: unchanged, bit for bit, by leaving those two out; tests/test_batches.py)."""


@dataclass
class _SignalRuns:
    """The runs of one road signal at one speed: the batches (one per output rate) of :func:`_variant_jobs`."""

    sig: Any
    dur: float
    settle: float
    groups: list[list[int]]
    jobs: list[tuple[list, float, dict]]


def _variant_jobs(systems: Sequence[Any], road: str, spacing: float, table, speed: float, duration: float | None,
                  settle: float, ctx: dict) -> _SignalRuns:
    """Build one road signal at one speed [m/s] and the batches that run every system on it.

    The systems are batched by output rate (:func:`_output_rate` of the larger of the system's natural frequency
    and the feature frequency; one batch per rate); every run averages over the same window
    ``[min(settle, duration / 2), duration]``.
    """
    sig = _ROAD_BUILDERS[road](table, speed, duration, ctx, spacing)
    dur = sig.duration if duration is None else min(float(duration), sig.duration)
    st = min(settle, 0.5 * dur)
    f_sig = float((getattr(sig, "meta", None) or {}).get("frequency_Hz", 0.0))
    groups: dict[float, list[int]] = {}
    for i, s in enumerate(systems):
        groups.setdefault(_output_rate(max(tangent_natural_frequency(s), f_sig)), []).append(i)
    jobs = [([(systems[i], sig) for i in idx], dur, {"output_rate": rate, "settle": st, **_RUN_OPTIONS})
            for rate, idx in groups.items()]
    return _SignalRuns(sig, dur, st, list(groups.values()), jobs)


def _variant_results(systems: Sequence[Any], runs: _SignalRuns, results: list) -> tuple[list[dict], dict]:
    """Per-system metrics and the signal's own from the results of :func:`_variant_jobs`'s batches (in order).

    Runs that end early (contact, non-finite) give NaN.
    """
    from magspring.solve.packing import pack_excitation

    out: list[dict] = [{} for _ in systems]
    for idx, res in zip(runs.groups, results, strict=True):
        for i, r in zip(idx, res, strict=True):
            ok = r.status == "ok"
            d: dict[str, Any] = {"status": r.status}
            for k, key in _SIM_KEYS.items():
                d[k] = float(r.summary[key]) if ok and key in r.summary else math.nan
            pk = r.summary.get("peak_relative_acceleration_m_s2", math.nan) if ok else math.nan
            d["peak_accel"] = float(pk)
            out[i] = d
    sig, dur, st = runs.sig, runs.dur, runs.settle
    pex = pack_excitation(sig, dur)
    t = float(sig.t0) + float(sig.dt) * np.arange(pex.exa.size)
    win = (t >= st) & (t <= dur + 1e-9)
    has = bool(np.any(win))  # a run shorter than the input's sample interval has no sample to average
    common = {"duration": float(dur),
              "eq11-base-abs": float(systems[0].mass * np.mean(np.abs(pex.exa[win] * pex.exv[win])))
              if has else math.nan,
              "peak_base_acceleration": float(np.max(np.abs(pex.exa[win]))) if has else math.nan}
    return out, common


def _run_all(systems: Sequence[Any], runs: Sequence[_SignalRuns], workers: int | None) -> list[tuple[list[dict], dict]]:
    """Run the batches of every signal of ``runs`` on one pool of threads (:func:`magspring.solve.batch.run_batches`:
    the dearest runs first, so the few, unequal runs of each signal do not leave threads idle); per signal, the
    result of :func:`_variant_results`."""
    from magspring.solve.batch import run_batches

    jobs = [job for r in runs for job in r.jobs]
    with _quiet_units():
        res = run_batches(jobs, workers=workers)
    out, k = [], 0
    for r in runs:
        out.append(_variant_results(systems, r, res[k:k + len(r.jobs)]))
        k += len(r.jobs)
    return out

