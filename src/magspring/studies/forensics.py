"""Table 3 forensics: which reading of the paper's road pipeline reproduces its speed sweep.

The paper's Table 3 (section 3.3) lists, for 10-130 km/h on its IRI-rated road, an "average response
acceleration" that rises as about v^4 and an "average recoverable power" that rises as about v^3
(log-log fit of the printed values: 4.02 and 3.01). The paper does not say how its IRI series became a base
acceleration, nor what "average" means. This module states each candidate reading as a quotation or paraphrase of
the paper's text, simulates it with the paper's model (Eq. 10 as printed, :class:`~magspring.PaperModel`), and
compares every row with the printed table. No constant is fitted: each number a reading needs is either the
paper's (400 kg, the 0.5 x 0.9 x 0.25 chain, the 0.1-10 Hz hit-frequency range), the bundled table's (segment
length), or the chosen ``paper-n52`` geometry (the paper gives none), and is recorded in the dataset.

An interpretation is four independent readings (:data:`ROAD_READINGS` x :data:`POWER_READINGS` x
:data:`EFFICIENCY_READINGS` x :data:`ACCEL_READINGS`); :data:`INTERPRETATIONS` holds every combination, so no
combination is left out by hand. Each road reading is simulated once per speed and every power / acceleration /
efficiency reading is read off the same run.

Conventions: SI units inside (speeds in m/s, power in W); speeds are labelled in km/h as in the paper; the
paper's powers are in kW as printed (:data:`PAPER_TABLE3`) and converted to W for the comparison.

Examples
--------
>>> from magspring.studies.forensics import table3_forensics, best_match
>>> ds = table3_forensics(speeds=(20, 60, 120), duration=60.0, seed=1)  # doctest: +SKIP
>>> best_match(ds).name  # doctest: +SKIP
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magspring.errors import InputError

__all__ = [
    "ACCEL_READINGS",
    "EFFICIENCY_READINGS",
    "FEATURE_DENSITY",
    "INTERPRETATIONS",
    "PAPER_SECTION32",
    "PAPER_SPEEDS_KMH",
    "PAPER_TABLE3",
    "POWER_READINGS",
    "ROAD_READINGS",
    "BestMatch",
    "Interpretation",
    "Reading",
    "best_match",
    "fit_exponent",
    "paper_exponents",
    "table3_forensics",
    "white_noise_check",
]

# ----------------------------------------------------------------------------------------------------------------
# the paper's numbers, exactly as printed
# ----------------------------------------------------------------------------------------------------------------

PAPER_TABLE3: dict[int, tuple[float, float]] = {
    10: (7.77e-6, 0.08),
    20: (1.37e-4, 0.67),
    30: (6.93e-4, 2.26),
    40: (0.0022, 5.36),
    50: (0.0052, 10.48),
    60: (0.0109, 18.13),
    70: (0.0201, 28.74),
    80: (0.0349, 43.08),
    90: (0.0561, 61.15),
    100: (0.0853, 83.64),
    110: (0.1245, 111.20),
    120: (0.1792, 144.29),
    130: (0.2467, 183.32),
}
"""The paper's Table 3 as printed: vehicle speed [km/h] -> (average response acceleration [m/s^2], average
recoverable power [kW])."""

PAPER_SPEEDS_KMH: tuple[int, ...] = tuple(PAPER_TABLE3)
"""The 13 speeds of Table 3 [km/h]."""

FEATURE_DENSITY: float = 10.0 / (130.0 / 3.6)
"""Roughness features per metre [1/m] implied by the paper: section 3.1 says "0.1 Hz-10 Hz is a good
approximation for excitation frequency at varying vehicle speeds", and Fig. 9 spans 1-130 km/h; 10 Hz at
130 km/h is 0.277 features/m (one every 3.61 m; 0.077 Hz at 1 km/h, consistent with the 0.1 Hz end)."""


def fit_exponent(speeds: Sequence[float], values: Sequence[float]) -> float:
    """Least-squares slope of log(value) against log(speed) [-] over the finite, positive values.

    Parameters
    ----------
    speeds : sequence of float
        Speeds, > 0 [any unit] (the slope does not depend on the unit).
    values : sequence of float
        Values [any unit]; non-finite or non-positive entries are skipped.

    Returns
    -------
    float
        The exponent n of ``value ~ speed^n`` [-]; NaN with fewer than 3 usable points.
    """
    v = np.asarray(speeds, dtype=float)
    y = np.asarray(values, dtype=float)
    if v.shape != y.shape:
        raise InputError(f"speeds and values need the same shape, got {v.shape} and {y.shape}")
    ok = np.isfinite(y) & (y > 0) & np.isfinite(v) & (v > 0)
    if np.count_nonzero(ok) < 3:
        return math.nan
    return float(np.polyfit(np.log(v[ok]), np.log(y[ok]), 1)[0])


def paper_exponents() -> dict[str, float]:
    """Log-log exponents of the paper's Table 3 over its 13 rows [-].

    Returns
    -------
    dict
        ``{"accel": 4.02..., "power": 3.01...}`` (speed exponent of the acceleration and of the power).
    """
    v = np.array(PAPER_SPEEDS_KMH, dtype=float)
    acc = np.array([PAPER_TABLE3[s][0] for s in PAPER_SPEEDS_KMH])
    pw = np.array([PAPER_TABLE3[s][1] for s in PAPER_SPEEDS_KMH])
    return {"accel": fit_exponent(v, acc), "power": fit_exponent(v, pw)}


# ----------------------------------------------------------------------------------------------------------------
# readings
# ----------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Reading:
    """One reading of one step of the paper's pipeline.

    Parameters
    ----------
    name : str
        Short name [-].
    text : str
        The paper's sentence it reads (quoted, with section), or a paraphrase marked as such [-].
    pipeline : str
        What magspring computes for it [-].
    """

    name: str
    text: str
    pipeline: str


def _registry(*readings: Reading) -> dict[str, Reading]:
    return {r.name: r for r in readings}


ROAD_READINGS: dict[str, Reading] = _registry(
    Reading(
        "iso8608-profile",
        'Sec. 3.3: "The IRI data were converted to acceleration data, for corresponding vehicle speeds"; read as '
        "the standard route (DESIGN.md section 4): a random road profile whose per-segment IRI equals the table.",
        "roads.profile_from_iri(table, seed, dx=0.25 m): an ISO 8608 w=2 profile scaled per segment to the "
        "table's IRI; RoadProfile.at_speed(V) (point contact, 0.5 m shortest wavelength, cubic spline "
        "derivatives) gives base acceleration V^2 z''.",
    ),
    Reading(
        "iri-elevation",
        'Sec. 3.3: "The IRI data were converted to acceleration data, for corresponding vehicle speeds"; read '
        "literally: the IRI series is a displacement record, each segment's IRI [m/km] x its length [km] being "
        "the vertical displacement [m] at that station, sampled in time as the car passes the stations.",
        "SampledSignal(dt = segment length / V, displacement = IRI_i x L_i / 1000); the engine differentiates it "
        "twice by central differences (complete_samples).",
    ),
    Reading(
        "iri-elevation-spline",
        "As iri-elevation (IRI x segment length read as the displacement at each station), differentiated twice "
        "through a smooth interpolant instead of finite differences (the roads layer's own route for a profile).",
        "RoadProfile(stations = segment midpoints, elevation = IRI_i x L_i / 1000).at_speed(V, "
        "points_per_wavelength=32): cubic-spline derivatives V^2 z''(x), no low-pass (shortest wavelength 2 L).",
    ),
    Reading(
        "iri-slope",
        "Sec. 3.3 and Table 2 give IRI in m/km; read literally as a slope (metres of rise per kilometre "
        "travelled), so that at speed V it is a vertical velocity IRI x V.",
        "SampledSignal(dt = segment length / V, velocity = IRI_i / 1000 x V, displacement its integral); the "
        "engine differentiates the velocity by central differences to get the base acceleration.",
    ),
    Reading(
        "feature-sine",
        'Sec. 3.2: "the displacement amplitude A remains the same for a given road roughness profile. Assuming a '
        'sinusoidal model, this correlates to: a(t) = -A w^2 cos(wt + phi)"; Fig. 9 / sec. 3.1: features are hit '
        'at a speed-proportional frequency, "0.1 Hz-10 Hz" over 1-130 km/h. A from the IRI read as a mean '
        "absolute slope: a sinusoid of amplitude A and wavelength lambda has mean |slope| 4 A / lambda.",
        "Per segment a harmonic base motion at f = V x FEATURE_DENSITY (0.277 /m, from 10 Hz at 130 km/h) with "
        "A_i = IRI_i / 1000 x lambda / 4, lambda = 1 / FEATURE_DENSITY = 3.61 m; a = -A w^2 cos(w t), "
        "32 samples per period, phase continuous across segments.",
    ),
    Reading(
        "feature-sine-segment",
        'Sec. 3.2 as for feature-sine ("a(t) = -A w^2 cos(wt + phi)", A fixed by the road), with A read as the '
        "IRI [m/km] times the reported segment length [km]: the displacement the IRI accumulates over a segment.",
        "As feature-sine but A_i = IRI_i x L_i / 1000 (0.28 m for 2.79 m/km over 100 m).",
    ),
)
"""How the IRI series becomes a base acceleration (name -> :class:`Reading`)."""

POWER_READINGS: dict[str, Reading] = _registry(
    Reading(
        "electrical",
        'Sec. 2.2: "Energy from the mechanical domain can then be fed into the electrical domain"; Eq. 12: the '
        "zeta_e share of the Eq. 9 damping is electrical.",
        "mean of c_e y'^2 (the zeta_e / zeta share of Eq. 9's damping force times the relative velocity).",
    ),
    Reading(
        "eq11-mean",
        'Sec. 2.2: "The total power transfer P(t) possible from the source ... Equation (11)"; "average" read as '
        "the time mean.",
        "time mean of Eq. 11 as printed, -m a int(a) dt - m a y' (a = the excitation of Eq. 10).",
    ),
    Reading(
        "eq11-abs",
        "Eq. 11 as for eq11-mean; \"average\" read as the mean magnitude (a power 'level', sign ignored).",
        "time mean of |Eq. 11|.",
    ),
    Reading(
        "eq11-rms",
        "Eq. 11 as for eq11-mean; \"average\" read as the root mean square.",
        "RMS of Eq. 11 over the run.",
    ),
    Reading(
        "eq11-base-abs",
        "Eq. 11's first term alone, -m a int(a) dt: the power of the source (base) motion, which is what Eq. 11 "
        "reduces to when the suspension velocity is small next to the base velocity; \"average\" as mean |.|.",
        "mean |m a v_base| from the excitation samples alone (needs no valid run: available where the spring "
        "cannot hold the input).",
    ),
    Reading(
        "eq13-gap",
        'Sec. 2.2: "the maximum theoretical raw power recoverable can be represented by Equation (13)", with y '
        'the gap ("y is the displacement and the distance between the magnets", Eq. 1) and w_n from Eq. 9.',
        "time mean of m zeta_e w_n^3 y^2 / (4 (zeta_m + zeta_e)), y = gap, w_n = sqrt(|Eq. 9 radicand|).",
    ),
    Reading(
        "eq13-deviation",
        "Eq. 13 as for eq13-gap, with y read as the oscillation displacement (deviation from the static gap).",
        "time mean of Eq. 13 with y = gap - static gap, w_n from Eq. 9.",
    ),
)
"""What "average recoverable power" is (name -> :class:`Reading`)."""

EFFICIENCY_READINGS: dict[str, Reading] = _registry(
    Reading(
        "chain",
        'Sec. 3.1: "50% loss in the transducer conversion ... 90% efficiency for a typical maximum power point '
        'tracking system and an overall 25% system efficiency"; sec. 4: "All the simulation results here take '
        'into account an effective 11% efficiency".',
        "power x 0.5 x 0.9 x 0.25 = 0.1125 (the model's Efficiency.total).",
    ),
    Reading(
        "raw",
        'Sec. 2.2 calls Eq. 13 "the maximum theoretical raw power"; read as: Table 3 reports the raw power.',
        "power x 1.",
    ),
)
"""Whether the efficiency chain is applied (name -> :class:`Reading`)."""

ACCEL_READINGS: dict[str, Reading] = _registry(
    Reading(
        "mean-abs",
        'Sec. 3.1: "The response acceleration of the unsprung mass can be monitored" (Table 1: y\'\'(t)); '
        '"average" read as the mean magnitude.',
        "time mean of |y''| (relative acceleration, the paper's response acceleration).",
    ),
    Reading(
        "rms",
        "As mean-abs, with \"average\" read as the RMS (the ISO 2631-1 statistic the comfort table comes from).",
        "RMS of y''.",
    ),
)
"""What "average response acceleration" is (name -> :class:`Reading`)."""


@dataclass(frozen=True)
class Interpretation:
    """One complete reading of how the paper computed a Table 3 row.

    Parameters
    ----------
    name : str
        ``"road/power/efficiency/accel"`` [-].
    road, power, efficiency, accel : str
        Keys of :data:`ROAD_READINGS`, :data:`POWER_READINGS`, :data:`EFFICIENCY_READINGS`,
        :data:`ACCEL_READINGS` [-].
    text : str
        The paper's sentences this interpretation reads (one per step) [-].
    """

    name: str
    road: str
    power: str
    efficiency: str
    accel: str
    text: str = field(repr=False)

    def describe(self) -> str:
        """The pipeline, one step a line [-]."""
        return "\n".join(
            f"{what}: {reg[key].name}: {reg[key].pipeline}"
            for what, reg, key in (("road", ROAD_READINGS, self.road), ("power", POWER_READINGS, self.power),
                                   ("efficiency", EFFICIENCY_READINGS, self.efficiency),
                                   ("acceleration", ACCEL_READINGS, self.accel))
        )


def _build_interpretations() -> dict[str, Interpretation]:
    out = {}
    for r, p, e, a in itertools.product(ROAD_READINGS, POWER_READINGS, EFFICIENCY_READINGS, ACCEL_READINGS):
        name = f"{r}/{p}/{e}/{a}"
        text = " | ".join(f"{k}: {reg[v].text}" for k, reg, v in (
            ("road", ROAD_READINGS, r), ("power", POWER_READINGS, p), ("efficiency", EFFICIENCY_READINGS, e),
            ("acceleration", ACCEL_READINGS, a)))
        out[name] = Interpretation(name=name, road=r, power=p, efficiency=e, accel=a, text=text)
    return out


INTERPRETATIONS: dict[str, Interpretation] = _build_interpretations()
"""Every combination of the four readings (6 x 7 x 2 x 2 = 168), by name ``road/power/efficiency/accel``."""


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
                               "frequency_Hz": f, "amplitude_length_m": length})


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
    from magspring.dynamics.packing import pack_excitation
    from magspring.solve.api import simulate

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


# ----------------------------------------------------------------------------------------------------------------
# the study
# ----------------------------------------------------------------------------------------------------------------


def _resolve(interpretations) -> list[Interpretation]:
    if interpretations is None:
        return list(INTERPRETATIONS.values())
    out = []
    for it in interpretations:
        if isinstance(it, Interpretation):
            out.append(it)
        elif isinstance(it, str) and it in INTERPRETATIONS:
            out.append(INTERPRETATIONS[it])
        else:
            raise InputError(f"unknown interpretation {it!r}; names look like "
                             f"'{next(iter(INTERPRETATIONS))}' (see INTERPRETATIONS)")
    if not out:
        raise InputError("interpretations is empty; pass None for all of them")
    return out


def table3_forensics(
    speeds: Iterable[float] = PAPER_SPEEDS_KMH,
    *,
    interpretations: Iterable[str | Interpretation] | None = None,
    duration: float | None = None,
    seed: int = 20240308,
    table=None,
    system=None,
):
    """Simulate the paper's Table 3 sweep under each interpretation and compare it row by row.

    Parameters
    ----------
    speeds : iterable of float
        Vehicle speeds [km/h], each one of Table 3's (10, 20, ..., 130) so it has a paper value.
    interpretations : iterable of str or Interpretation, optional
        Names in :data:`INTERPRETATIONS` (default: all 168) [-]. Each road reading is simulated once per speed.
    duration : float, optional
        Simulated time per speed [s]. Default None: the time to drive the whole table once (as the paper drove
        its road; 3.6e3 s at 10 km/h, 277 s at 130 km/h for the bundled 10 km table). A number caps every run, so
        low speeds then cover less road (and may miss the IRI spikes): for quick checks only.
    seed : int, optional
        Seed of the random profile of the ``iso8608-profile`` reading [-] (the other readings are
        deterministic).
    table : IriTable, optional
        The IRI series [m, m/km]; default :func:`magspring.roads.load_brisbane_like_table` (SYNTHETIC, with the
        paper's stated statistics: mean 2.79 m/km, spikes 19.95 and 13.45 m/km; 100 x 100 m segments assumed) [-].
    system : PaperModel, optional
        The suspension; default ``PaperModel.from_preset("paper-n52", radicand_rule="abs")``: Eq. 10 as printed
        (paper force law, gravity as printed, Eq. 9 damping along the trajectory) with the magnitude of Eq. 9's
        radicand where it turns negative, because the default rule "stop" ends the profile runs at the IRI
        spike (from 50 km/h) [-]. Runs that still end early (contact) give NaN for their simulated metrics.

    Returns
    -------
    xarray.Dataset
        Dims ``interpretation`` x ``speed`` [km/h]. Variables: ``accel`` [m/s^2] and ``power`` [W] predicted,
        ``paper_accel`` [m/s^2] and ``paper_power`` [W] (Table 3, kW x 1e3), ``ratio_accel`` and
        ``ratio_power`` [-] (predicted / paper), ``status`` (the run's status per row),
        ``peak_base_acceleration`` and ``peak_accel`` (peak ``|y''|``) [m/s^2], ``accel_exponent`` and
        ``power_exponent`` [-] per interpretation, and the reading names ``road``, ``power_reading``,
        ``efficiency``, ``accel_reading``. Attrs: the paper's exponents
        (``paper_accel_exponent``, ``paper_power_exponent``), every interpretation's exponents as JSON
        (``exponents_json``), and the model, table, duration, seed, settle and output-rate choices.
    """
    import xarray as xr

    from magspring.dynamics.paper_1dof import PaperModel

    sp = [float(s) for s in speeds]
    if not sp:
        raise InputError("speeds is empty; give Table 3 speeds in km/h, e.g. (10, 50, 130)")
    for s in sp:
        if s not in PAPER_TABLE3:
            raise InputError(f"speed {s:g} km/h is not a Table 3 row; choose from {PAPER_SPEEDS_KMH}")
    if duration is not None and not (isinstance(duration, (int, float)) and duration > 0):
        raise InputError(f"duration must be > 0 [s] or None (whole road), got {duration!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise InputError(f"seed must be an int, got {seed!r}")
    its = _resolve(interpretations)
    if table is None:
        from magspring.io.roads import load_brisbane_like_table

        table = load_brisbane_like_table()
    if system is None:
        system = PaperModel.from_preset("paper-n52", radicand_rule="abs")
    if not isinstance(system, PaperModel):
        raise InputError(f"system must be a PaperModel (the paper's Eq. 10), got {type(system).__name__}")
    # averaging starts after 5 free-decay time constants 1/(zeta w_n) of the tangent linearisation, so the
    # start-up transient (the state starts at rest in the static equilibrium) is not averaged
    spring = system.effective_spring
    wn = math.sqrt(float(spring.stiffness(system.equilibrium_gap)) / system.mass)
    settle = 5.0 / (system.damping.total * wn)
    ctx: dict[str, Any] = {"seed": int(seed)}
    roads_needed = sorted({it.road for it in its}, key=list(ROAD_READINGS).index)
    runs: dict[tuple[str, float], dict] = {}
    for road in roads_needed:
        for s in sp:
            runs[road, s] = _run_road(system, road, table, s / 3.6, duration, settle, ctx)

    n_i, n_s = len(its), len(sp)
    acc = np.full((n_i, n_s), np.nan)
    pw = np.full((n_i, n_s), np.nan)
    peak = np.full((n_i, n_s), np.nan)
    peak_acc = np.full((n_i, n_s), np.nan)
    status = np.empty((n_i, n_s), dtype=object)
    for i, it in enumerate(its):
        eff = system.efficiency.total if it.efficiency == "chain" else 1.0
        for j, s in enumerate(sp):
            r = runs[it.road, s]
            acc[i, j] = r[it.accel]
            pw[i, j] = r[it.power] * eff
            peak[i, j] = r["peak_base_acceleration"]
            peak_acc[i, j] = r["peak_accel"]
            status[i, j] = r["status"]
    paper_a = np.array([PAPER_TABLE3[int(s)][0] for s in sp])
    paper_p = np.array([PAPER_TABLE3[int(s)][1] * 1e3 for s in sp])
    exp_a = np.array([fit_exponent(sp, acc[i]) for i in range(n_i)])
    exp_p = np.array([fit_exponent(sp, pw[i]) for i in range(n_i)])
    names = [it.name for it in its]
    pe = paper_exponents()
    ds = xr.Dataset(
        {
            "accel": (("interpretation", "speed"), acc, {"units": "m/s^2", "long_name": "predicted average "
                                                         "response acceleration"}),
            "power": (("interpretation", "speed"), pw, {"units": "W", "long_name": "predicted average "
                                                        "recoverable power"}),
            "paper_accel": ("speed", paper_a, {"units": "m/s^2", "long_name": "Table 3 as printed"}),
            "paper_power": ("speed", paper_p, {"units": "W", "long_name": "Table 3 as printed (kW x 1e3)"}),
            "ratio_accel": (("interpretation", "speed"), acc / paper_a, {"units": "-"}),
            "ratio_power": (("interpretation", "speed"), pw / paper_p, {"units": "-"}),
            "status": (("interpretation", "speed"), status.astype(str), {"long_name": "run status"}),
            "peak_base_acceleration": (("interpretation", "speed"), peak, {"units": "m/s^2"}),
            "peak_accel": (("interpretation", "speed"), peak_acc, {"units": "m/s^2", "long_name": "peak |y''| "
                                                                  "(sec. 3.3 at 50 km/h: frequent 0.1-0.2, >2 at "
                                                                  "the depression)"}),
            "accel_exponent": ("interpretation", exp_a, {"units": "-"}),
            "power_exponent": ("interpretation", exp_p, {"units": "-"}),
            "road": ("interpretation", [it.road for it in its]),
            "power_reading": ("interpretation", [it.power for it in its]),
            "efficiency": ("interpretation", [it.efficiency for it in its]),
            "accel_reading": ("interpretation", [it.accel for it in its]),
        },
        coords={"interpretation": names, "speed": ("speed", sp, {"units": "km/h"})},
    )
    ds.attrs.update({
        "paper_accel_exponent": pe["accel"],
        "paper_power_exponent": pe["power"],
        "exponents_json": json.dumps({n: [exp_a[i], exp_p[i]] for i, n in enumerate(names)}),
        "model": json.dumps({k: v for k, v in system.describe().items()}),
        "efficiency_chain": float(system.efficiency.total),
        "mass_kg": float(system.mass),
        "table": f"{table.name}: {table.source}",
        "duration_s": "whole table" if duration is None else float(duration),
        "settle_s": settle,
        "output_rate_Hz": OUTPUT_RATE,
        "seed": int(seed),
        "feature_density_per_m": FEATURE_DENSITY,
        "runs_not_ok": json.dumps(sorted({f"{road}@{s:g}km/h:{r['status']}" for (road, s), r in runs.items()
                                          if r["status"] != "ok"})),
    })
    return ds


# ----------------------------------------------------------------------------------------------------------------
# ranking
# ----------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BestMatch:
    """The best interpretation and its per-row error.

    Attributes
    ----------
    name : str
        Interpretation name [-].
    score : float
        Its metric value (see :func:`best_match`) [-].
    n_invalid : int
        Rows (of the quantities scored) with no positive prediction [-].
    per_row : xarray.Dataset
        Over ``speed`` [km/h]: predicted and paper values, ratios and ``log10_error_accel`` /
        ``log10_error_power`` [-] (log10 of predicted / paper).
    ranking : tuple of (str, int, float)
        Every interpretation as (name, n_invalid, score), best first [-].
    """

    name: str
    score: float
    n_invalid: int
    per_row: Any
    ranking: tuple[tuple[str, int, float], ...]


def best_match(ds, *, quantity: str = "both", metric: str = "rms_log10") -> BestMatch:
    """Rank the interpretations of a :func:`table3_forensics` dataset against the paper's Table 3.

    Metric ``"rms_log10"`` (default): the RMS over rows of ``log10(predicted / paper)`` for the scored
    quantities (both: 2 x n_speed values), i.e. the typical error in decades, scale included. Metric
    ``"exponent"``: ``|n_accel - n_accel,paper| + |n_power - n_power,paper|`` (the scored ones), the shape only.
    Rows whose prediction is not finite and positive (failed runs, a negative mean power) are invalid;
    interpretations rank by (number of invalid rows, metric, name), so a reading that cannot produce a row never
    beats one that can, and ties break alphabetically (deterministic).

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`table3_forensics` [-].
    quantity : {"both", "accel", "power"}, optional
        What to score [-].
    metric : {"rms_log10", "exponent"}, optional
        Ranking metric [-].

    Returns
    -------
    BestMatch
    """
    if quantity not in ("both", "accel", "power"):
        raise InputError(f"quantity must be 'both', 'accel' or 'power', got {quantity!r}")
    if metric not in ("rms_log10", "exponent"):
        raise InputError(f"metric must be 'rms_log10' or 'exponent', got {metric!r}")
    qs = ("accel", "power") if quantity == "both" else (quantity,)
    names = [str(n) for n in ds["interpretation"].values]
    scored = []
    with np.errstate(divide="ignore", invalid="ignore"):
        for i, n in enumerate(names):
            errs, bad = [], 0
            for q in qs:
                r = np.asarray(ds[f"ratio_{q}"].values[i], dtype=float)
                ok = np.isfinite(r) & (r > 0)
                bad += int(np.count_nonzero(~ok))
                errs.append(np.log10(r[ok]))
            e = np.concatenate(errs)
            if metric == "rms_log10":
                score = float(np.sqrt(np.mean(e * e))) if e.size else math.inf
            else:
                d = [abs(float(ds[f"{q}_exponent"].values[i]) - float(ds.attrs[f"paper_{q}_exponent"])) for q in qs]
                score = float(sum(d)) if all(np.isfinite(d)) else math.inf
            scored.append((n, bad, score))
    scored.sort(key=lambda x: (x[1], x[2], x[0]))
    best, bad, score = scored[0]
    sel = ds.sel(interpretation=best)
    with np.errstate(divide="ignore", invalid="ignore"):
        per_row = sel[["accel", "paper_accel", "ratio_accel", "power", "paper_power", "ratio_power", "status"]]
        per_row = per_row.assign(log10_error_accel=np.log10(sel["ratio_accel"]),
                                 log10_error_power=np.log10(sel["ratio_power"]))
    return BestMatch(name=best, score=score, n_invalid=bad, per_row=per_row, ranking=tuple(scored))


# ----------------------------------------------------------------------------------------------------------------
# section 3.2 cross-check (independent of the road pipeline)
# ----------------------------------------------------------------------------------------------------------------

PAPER_SECTION32: dict[str, float] = {
    "psd_g2_per_Hz": 9.8e-4,
    "band_Hz": 2000.0,
    "record_s": 500.0,
    "mean_power_kW": 3.7,
    "peak_power_kW": 15.0,
}
"""Section 3.2 / Fig. 7 as printed: band-limited (0-2 kHz) white noise of 9.8e-4 g^2/Hz, a 500 s view, "average
power recoverable ... 3.7 kW, with instantaneous peaks attaining 15 kW"."""


def white_noise_check(*, duration: float = 500.0, seed: int = 1, system=None) -> dict[str, float]:
    """The section 3.2 white-noise case under each power reading, with the efficiency chain [W].

    This case needs no road pipeline, so it tests the power readings alone. Note that Eq. 11's ``int(a) dt`` of
    white noise is a random walk: its mean ``|.|`` grows as sqrt(duration), so the record length (the paper's
    Fig. 7a spans 500 s) and the seed matter for the Eq. 11 readings; the electrical reading does not depend on
    them (for a linear 1-DOF under white base acceleration the mean dissipated power is m G0 / 4, G0 the
    one-sided PSD).

    Parameters
    ----------
    duration : float, optional
        Record length [s] (default 500 s, Fig. 7a).
    seed : int, optional
        Noise seed [-].
    system : PaperModel, optional
        Default ``PaperModel.from_preset("paper-n52", radicand_rule="abs")`` [-].

    Returns
    -------
    dict
        ``status``; ``<reading>_W`` for electrical, eq11-abs, eq11-rms, eq13-gap, eq13-deviation (chain applied)
        and ``eq11_peak_W``; ``paper_mean_W`` and ``paper_peak_W`` (3.7 and 15 kW); ``electrical_closed_form_W``
        (m G0 / 4 x zeta_e / zeta x chain) [W].
    """
    from magspring.dynamics.paper_1dof import PaperModel
    from magspring.excitation.signals import WhiteNoise
    from magspring.solve.api import simulate

    if not (isinstance(duration, (int, float)) and duration > 1.0):
        raise InputError(f"duration must be > 1 s, got {duration!r}")
    if system is None:
        system = PaperModel.from_preset("paper-n52", radicand_rule="abs")
    noise = WhiteNoise.from_g2(PAPER_SECTION32["psd_g2_per_Hz"], PAPER_SECTION32["band_Hz"], seed=int(seed))
    res = simulate(system, noise, float(duration), store=False, settle=min(1.0, 0.1 * duration))
    eff = system.efficiency.total
    out: dict[str, Any] = {"status": res.status, "duration_s": float(duration), "seed": int(seed)}
    for k in ("electrical", "eq11-abs", "eq11-rms", "eq13-gap", "eq13-deviation"):
        out[f"{k}_W"] = float(res.summary[_SIM_KEYS[k]]) * eff if res.ok else math.nan
    out["eq11_peak_W"] = float(res.summary["peak_eq11_power_W"]) * eff if res.ok else math.nan
    out["electrical_closed_form_W"] = (system.mass * float(noise.psd) / 4.0 * system.damping.zeta_e
                                       / system.damping.total * eff)
    out["paper_mean_W"] = PAPER_SECTION32["mean_power_kW"] * 1e3
    out["paper_peak_W"] = PAPER_SECTION32["peak_power_kW"] * 1e3
    return out
