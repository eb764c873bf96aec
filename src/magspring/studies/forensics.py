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

import json
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.studies.forensics_readings import (
    ACCEL_READINGS,
    EFFICIENCY_READINGS,
    FEATURE_DENSITY,
    INTERPRETATIONS,
    PAPER_SPEEDS_KMH,
    PAPER_TABLE3,
    POWER_READINGS,
    ROAD_READINGS,
    Interpretation,
    Reading,
    fit_exponent,
    paper_exponents,
)
from magspring.studies.forensics_roads import _SIM_KEYS, OUTPUT_RATE, _run_road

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
