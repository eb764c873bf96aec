"""The paper's Table 3 as printed and the candidate readings of its road pipeline, combined into interpretations.

Each :class:`Reading` quotes or paraphrases the paper's text and says what magspring computes for it; an
:class:`Interpretation` picks one reading per step. :mod:`magspring.studies.forensics` simulates them.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from magspring.errors import InputError

__all__ = [
    "ACCEL_READINGS",
    "EFFICIENCY_READINGS",
    "FEATURE_DENSITY",
    "FEATURE_ROADS",
    "INTERPRETATIONS",
    "PAPER_SPEEDS_KMH",
    "PAPER_TABLE3",
    "POWER_READINGS",
    "ROAD_READINGS",
    "Interpretation",
    "Reading",
    "Variant",
    "fit_exponent",
    "log10_offset",
    "paper_exponents",
    "rms_log10_score",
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


FEATURE_ROADS: tuple[str, ...] = ("feature-sine", "feature-sine-segment")
"""The road readings that turn the IRI into features hit at ``V / spacing``: the ones the feature-spacing axis
of the search applies to (default spacing ``1 / FEATURE_DENSITY`` = 3.61 m)."""


def _log10_ratios(model, printed) -> np.ndarray:
    m = np.asarray(model, dtype=float)
    p = np.asarray(printed, dtype=float)
    if m.shape != p.shape:
        raise InputError(f"model and printed values need the same shape, got {m.shape} and {p.shape}")
    ok = np.isfinite(m) & (m > 0) & np.isfinite(p) & (p > 0)
    return np.log10(m[ok] / p[ok])


def rms_log10_score(model: Sequence[float], printed: Sequence[float]) -> float:
    """The search's score: RMS over the rows of ``log10(model / printed)`` [decades].

    It holds magnitude and speed dependence at once: its square is the squared mean of the log ratio (the
    magnitude offset, :func:`log10_offset`) plus its variance over speed (zero only when the model has the printed
    speed exponent and shape). For several columns, pass them concatenated (the RMS over all their rows).

    Parameters
    ----------
    model : sequence of float
        Predicted values, one per row, in the unit of ``printed``; rows that are not finite and positive are
        skipped (count them separately) [any].
    printed : sequence of float
        The paper's values, in the unit of ``model`` [any].

    Returns
    -------
    float
        The score [decades]; NaN when no row is usable.

    Examples
    --------
    >>> round(rms_log10_score([10.0, 1.0], [1.0, 1.0]), 6)  # errors of 1 and 0 decades
    0.707107
    """
    e = _log10_ratios(model, printed)
    return float(np.sqrt(np.mean(e * e))) if e.size else math.nan


def log10_offset(model: Sequence[float], printed: Sequence[float]) -> float:
    """Mean over the rows of ``log10(model / printed)`` [decades]: the magnitude part of :func:`rms_log10_score`.

    Parameters
    ----------
    model : sequence of float
        Predicted values, one per row, in the unit of ``printed`` (as for :func:`rms_log10_score`) [any].
    printed : sequence of float
        The paper's values, in the unit of ``model`` [any].

    Returns
    -------
    float
        Mean log ratio [decades] (> 0: the model is above the paper); NaN when no row is usable.
    """
    e = _log10_ratios(model, printed)
    return float(np.mean(e)) if e.size else math.nan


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
# the search grid: values the paper does not state
# ----------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Variant:
    """One point of the search grid over what the paper does not state (beside the readings).

    Parameters
    ----------
    natural_frequency : float or None
        Small-amplitude natural frequency of the magnet stack [Hz]
        (:func:`magspring.studies.forensics_roads.stiffened_model`); None: the model as given (paper-n52:
        2.88 Hz).
    damping : "eq9" or float
        ``"eq9"``: Eq. 9 as printed with the model's zeta; a number: that damping ratio as constant damping [-].
    spacing : float or None
        Feature spacing of the :data:`FEATURE_ROADS` [m]; None: ``1 / FEATURE_DENSITY`` (3.61 m), and always None
        for the other roads (the axis does not apply to them).
    """

    natural_frequency: float | None = None
    damping: str | float = "eq9"
    spacing: float | None = None

    @property
    def is_default(self) -> bool:
        """True for today's (pre-search) setting: the model as given, Eq. 9, the 3.61 m spacing [-]."""
        return self.natural_frequency is None and self.damping == "eq9" and self.spacing is None

    def changed(self) -> int:
        """How many of the three values differ from the default [-]."""
        return int(self.natural_frequency is not None) + int(self.damping != "eq9") + int(self.spacing is not None)

    def suffix(self) -> str:
        """The non-default values, for a combination's name: ``" [f_n 5 Hz; zeta 0.3 constant; spacing 1 m]"``."""
        parts = []
        if self.natural_frequency is not None:
            parts.append(f"f_n {self.natural_frequency:g} Hz")
        if self.damping != "eq9":
            parts.append(f"zeta {float(self.damping):g} constant")
        if self.spacing is not None:
            parts.append(f"spacing {self.spacing:g} m")
        return f" [{'; '.join(parts)}]" if parts else ""
