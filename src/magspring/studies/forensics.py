"""Table 3 forensics: which reading of the paper's road pipeline reproduces its speed sweep.

The paper's Table 3 (section 3.3) lists, for 10-130 km/h on its IRI-rated road, an "average response
acceleration" that rises as about v^4 and an "average recoverable power" that rises as about v^3
(log-log fit of the printed values: 4.02 and 3.01). The paper does not say how its IRI series became a base
acceleration, nor what "average" means. This module states each candidate reading as a quotation or paraphrase of
the paper's text, simulates it with the paper's model (Eq. 10 as printed, :class:`~magspring.PaperModel`), and
compares every row with the printed table.

An interpretation is four independent readings (:data:`ROAD_READINGS` x :data:`POWER_READINGS` x
:data:`EFFICIENCY_READINGS` x :data:`ACCEL_READINGS`); :data:`INTERPRETATIONS` holds every combination, so no
combination is left out by hand. Each number a reading needs is either the paper's (400 kg, the 0.5 x 0.9 x 0.25
chain, the 0.1-10 Hz hit-frequency range), the bundled table's (segment length), or a value the paper does not
state. Those unstated values form a search grid (:class:`Variant`): the magnet stack's natural frequency (the
``paper-n52`` geometry by default, :func:`stiffened_model` for a target), the damping rule (Eq. 9 as printed, or a
stated damping ratio: :func:`with_damping_rule`) and the feature spacing of the :data:`FEATURE_ROADS`. Each axis
searched with more than one value is one fitted parameter (``n_fitted`` in the dataset). Each road signal is
built once per speed (and spacing) and every suspension of the grid runs on it in one batch; every power /
acceleration / efficiency reading is read off the same run. Combinations rank by :func:`rms_log10_score`
(decades; per column and for both).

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
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magspring.errors import InputError
from magspring.studies.forensics_readings import (
    ACCEL_READINGS,
    EFFICIENCY_READINGS,
    FEATURE_DENSITY,
    FEATURE_ROADS,
    INTERPRETATIONS,
    PAPER_SPEEDS_KMH,
    PAPER_TABLE3,
    POWER_READINGS,
    ROAD_READINGS,
    Interpretation,
    Reading,
    Variant,
    fit_exponent,
    log10_offset,
    paper_exponents,
    rms_log10_score,
)
from magspring.studies.forensics_roads import (
    _SIM_KEYS,
    OUTPUT_RATE,
    _run_all,
    _variant_jobs,
    decay_rate,
    stiffened_model,
    tangent_natural_frequency,
    with_damping_rule,
)

__all__ = [
    "ACCEL_READINGS",
    "EFFICIENCY_READINGS",
    "FEATURE_DENSITY",
    "FEATURE_ROADS",
    "INTERPRETATIONS",
    "PAPER_SECTION32",
    "PAPER_SPEEDS_KMH",
    "PAPER_TABLE3",
    "POWER_READINGS",
    "ROAD_READINGS",
    "BestMatch",
    "Interpretation",
    "Reading",
    "Variant",
    "best_match",
    "fit_exponent",
    "log10_offset",
    "paper_exponents",
    "rms_log10_score",
    "stiffened_model",
    "table3_forensics",
    "white_noise_check",
    "with_damping_rule",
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


def _axis(name: str, values, check: Callable[[Any], Any], example: str) -> tuple:
    vals = [check(v) for v in ([values] if isinstance(values, (str, int, float)) or values is None else values)]
    out = tuple(dict.fromkeys(vals))  # order kept, duplicates dropped
    if not out:
        raise InputError(f"{name} is empty; give at least one value, e.g. {example}")
    return out


def _frequency(v):
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not (
            math.isfinite(float(v)) and float(v) > 0):
        raise InputError(f"a natural frequency must be None (the model's own) or > 0 [Hz], got {v!r}")
    return float(v)


def _damping(v):
    if v == "eq9":
        return "eq9"
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not (
            math.isfinite(float(v)) and float(v) > 0):
        raise InputError(f"a damping rule must be 'eq9' (Eq. 9 as printed) or a damping ratio > 0 [-], got {v!r}")
    return float(v)


def _spacing(v):
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not (
            math.isfinite(float(v)) and float(v) > 0):
        raise InputError(f"a feature spacing must be None (1 / FEATURE_DENSITY = 3.61 m) or > 0 [m], got {v!r}")
    return float(v)


def table3_forensics(
    speeds: Iterable[float] = PAPER_SPEEDS_KMH,
    *,
    interpretations: Iterable[str | Interpretation] | None = None,
    natural_frequencies: Iterable[float | None] = (None,),
    damping_rules: Iterable[str | float] = ("eq9",),
    feature_spacings: Iterable[float | None] = (None,),
    duration: float | None = None,
    seed: int = 20240308,
    table=None,
    system=None,
    workers: int | None = None,
):
    """Simulate the paper's Table 3 sweep under each interpretation and grid point; compare row by row.

    A combination is one interpretation (four readings, :data:`INTERPRETATIONS`) and one :class:`Variant` of the
    values the paper does not state: the magnet stack's natural frequency, the damping rule and, for the
    :data:`FEATURE_ROADS`, the feature spacing. Every combination of the given axes is simulated (the defaults,
    one value per axis, are the pre-search forensics: paper-n52, Eq. 9, 3.61 m). Each road signal is built once
    per speed and spacing and every suspension of the grid is run on it in one batch
    (:func:`magspring.solve.batch.run_batch`); every power / acceleration / efficiency reading is read off the
    same run.

    Parameters
    ----------
    speeds : iterable of float
        Vehicle speeds [km/h], each one of Table 3's (10, 20, ..., 130) so it has a paper value.
    interpretations : iterable of str or Interpretation, optional
        Names in :data:`INTERPRETATIONS` (default: all 168) [-].
    natural_frequencies : iterable of float or None, optional
        Small-amplitude natural frequencies of the magnet stack [Hz]; each builds
        :func:`~magspring.studies.forensics_roads.stiffened_model` of ``system`` (its stack scaled geometrically;
        see there). None: ``system`` as given (paper-n52: 2.88 Hz). Default ``(None,)``.
    damping_rules : iterable of "eq9" or float, optional
        ``"eq9"``: Eq. 9 along the trajectory as printed (the model's zeta, 0.3 for paper-n52); a number: that
        damping ratio [-] as constant damping ``2 zeta m w_n``
        (:func:`~magspring.studies.forensics_roads.with_damping_rule`). Default ``("eq9",)``.
    feature_spacings : iterable of float or None, optional
        Feature spacing of the feature readings [m] (the feature frequency is ``V / spacing``); None:
        ``1 / FEATURE_DENSITY`` (3.61 m, the paper's 10 Hz at 130 km/h). Default ``(None,)``.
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
    workers : int, optional
        Threads of each batch (default: the number of CPUs) [-].

    Returns
    -------
    xarray.Dataset
        Dims ``interpretation`` (one per combination; a default-grid combination keeps its interpretation's name, the
        others add the non-default values: ``"road/power/efficiency/accel [f_n 5 Hz; zeta 0.3 constant; spacing 1 m]"``)
        x ``speed`` [km/h]. Variables: ``accel`` [m/s^2] and ``power`` [W] predicted, ``paper_accel`` [m/s^2] and
        ``paper_power`` [W] (Table 3, kW x 1e3), ``ratio_accel`` and ``ratio_power`` [-] (predicted / paper), ``status``
        (the run's status per row), ``peak_base_acceleration`` and ``peak_accel`` (peak ``|y''|``) [m/s^2]; per
        combination ``accel_exponent`` and ``power_exponent`` [-], ``score_accel``, ``score_power``, ``score_both``
        (:func:`rms_log10_score`) and ``offset_accel``, ``offset_power`` (:func:`log10_offset`) [decades], the reading
        names ``reading``, ``road``, ``power_reading``, ``efficiency``, ``accel_reading``, the grid values
        ``natural_frequency_Hz`` (as built) [Hz], ``damping_rule``, ``damping_ratio`` [-], ``feature_spacing_m`` [m]
        (NaN where it does not apply), ``n_fitted`` (grid axes searched with more than one value that apply to the
        combination; ``n_fitted_power`` those that enter its power column: the suspension's axes do not enter
        ``eq11-base-abs``, read off the excitation alone) and ``n_changed`` (grid values away from the default) [-].
        Attrs: the paper's exponents, every interpretation's exponents at the default grid point as JSON
        (``exponents_json``), the grid (``grid_*``, ``n_combinations``), the runs that did not finish (``n_runs_not_ok``
        of ``n_runs``, the first 100 in ``runs_not_ok``), and the model, table, duration, seed, settle and output-rate
        choices.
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
    nfs = _axis("natural_frequencies", natural_frequencies, _frequency, "(None, 1.0, 10.0)")
    drs = _axis("damping_rules", damping_rules, _damping, "('eq9', 0.3)")
    sps = _axis("feature_spacings", feature_spacings, _spacing, "(None, 1.0)")
    if table is None:
        from magspring.io.roads import load_brisbane_like_table

        table = load_brisbane_like_table()
    if system is None:
        system = PaperModel.from_preset("paper-n52", radicand_rule="abs")
    if not isinstance(system, PaperModel):
        raise InputError(f"system must be a PaperModel (the paper's Eq. 10), got {type(system).__name__}")
    keys = [(f, d) for f in nfs for d in drs]
    stacks = {f: system if f is None else stiffened_model(system, f) for f in nfs}
    systems = [with_damping_rule(stacks[f], d) for f, d in keys]
    # averaging starts after 5 free-decay time constants of the slowest-decaying suspension of the grid (the
    # state starts at rest in the static equilibrium), the same window for every suspension at one speed
    settle = max(5.0 / decay_rate(s) for s in systems)
    ctx: dict[str, Any] = {"seed": int(seed)}
    roads_needed = sorted({it.road for it in its}, key=list(ROAD_READINGS).index)
    # every road signal at every speed, then all their runs on one pool of threads (dearest first)
    planned = {}
    for road in roads_needed:
        for spc in (sps if road in FEATURE_ROADS else (None,)):
            lam = 1.0 / FEATURE_DENSITY if spc is None else spc
            for s in sp:
                planned[road, spc, s] = _variant_jobs(systems, road, lam, table, s / 3.6, duration, settle, ctx)
    runs: dict[tuple[str, float | None, float], tuple[list[dict], dict]] = dict(
        zip(planned, _run_all(systems, list(planned.values()), workers), strict=True))

    combos = []
    for it in its:
        for k, (f, d) in enumerate(keys):
            for spc in (sps if it.road in FEATURE_ROADS else (None,)):
                combos.append((it, k, Variant(f, d, spc)))
    n_i, n_s = len(combos), len(sp)
    acc, pw, peak, peak_acc = (np.full((n_i, n_s), np.nan) for _ in range(4))
    status = np.empty((n_i, n_s), dtype=object)
    for i, (it, k, var) in enumerate(combos):
        eff = system.efficiency.total if it.efficiency == "chain" else 1.0
        for j, s in enumerate(sp):
            per, common = runs[it.road, var.spacing, s]
            r = per[k]
            acc[i, j] = r[it.accel]
            pw[i, j] = (common[it.power] if it.power == "eq11-base-abs" else r[it.power]) * eff
            peak[i, j] = common["peak_base_acceleration"]
            peak_acc[i, j] = r["peak_accel"]
            status[i, j] = r["status"]
    paper_a = np.array([PAPER_TABLE3[int(s)][0] for s in sp])
    paper_p = np.array([PAPER_TABLE3[int(s)][1] * 1e3 for s in sp])
    exp_a, exp_p = _exponents(sp, acc), _exponents(sp, pw)
    sc_a, off_a = _scores(acc, paper_a)
    sc_p, off_p = _scores(pw, paper_p)
    sc_b, _ = _scores(np.concatenate([acc, pw], axis=1), np.r_[paper_a, paper_p])
    names = [it.name + var.suffix() for it, _, var in combos]
    fn_built = [tangent_natural_frequency(s) for s in systems]
    n_fit = [int(len(nfs) > 1) + int(len(drs) > 1) + int(len(sps) > 1 and it.road in FEATURE_ROADS)
             for it, _, _ in combos]
    # the power column of eq11-base-abs is read off the excitation alone: the suspension's axes do not enter it
    n_fit_p = [n - (int(len(nfs) > 1) + int(len(drs) > 1)) * (it.power == "eq11-base-abs")
               for n, (it, _, _) in zip(n_fit, combos, strict=True)]

    def spacing_of(it, var):
        if it.road not in FEATURE_ROADS:
            return math.nan
        return 1.0 / FEATURE_DENSITY if var.spacing is None else var.spacing

    not_ok = sorted(f"{road}{'' if spc is None else f'@{spc:g}m'}@{s:g}km/h"
                    f"{'' if keys[k][0] is None else f'/f_n {keys[k][0]:g} Hz'}"
                    f"{'' if keys[k][1] == 'eq9' else f'/zeta {keys[k][1]:g}'}:{r['status']}"
                    for (road, spc, s), (per, _) in runs.items() for k, r in enumerate(per) if r["status"] != "ok")
    pe = paper_exponents()
    dec = {"units": "decades"}
    ic = ("interpretation",)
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
            "accel_exponent": (ic, exp_a, {"units": "-"}),
            "power_exponent": (ic, exp_p, {"units": "-"}),
            "score_accel": (ic, sc_a, {**dec, "long_name": "RMS over speeds of log10(model / printed), accel."}),
            "score_power": (ic, sc_p, {**dec, "long_name": "RMS over speeds of log10(model / printed), power"}),
            "score_both": (ic, sc_b, {**dec, "long_name": "RMS of log10(model / printed) over both columns"}),
            "offset_accel": (ic, off_a, {**dec, "long_name": "mean log10(model / printed), acceleration"}),
            "offset_power": (ic, off_p, {**dec, "long_name": "mean log10(model / printed), power"}),
            "reading": (ic, [it.name for it, _, _ in combos]),
            "road": (ic, [it.road for it, _, _ in combos]),
            "power_reading": (ic, [it.power for it, _, _ in combos]),
            "efficiency": (ic, [it.efficiency for it, _, _ in combos]),
            "accel_reading": (ic, [it.accel for it, _, _ in combos]),
            "natural_frequency_Hz": (ic, [fn_built[k] for _, k, _ in combos],
                                     {"units": "Hz", "long_name": "small-amplitude natural frequency (as built)"}),
            "damping_rule": (ic, [_damping_label(var.damping) for _, _, var in combos]),
            "damping_ratio": (ic, [systems[k].damping.total for _, k, _ in combos], {"units": "-"}),
            "feature_spacing_m": (ic, [spacing_of(it, var) for it, _, var in combos], {"units": "m"}),
            "n_fitted": (ic, np.array(n_fit, dtype=np.int64), {"units": "-", "long_name": "grid axes searched "
                                                               "(more than one value) that apply"}),
            "n_fitted_power": (ic, np.array(n_fit_p, dtype=np.int64), {"units": "-", "long_name": "grid axes "
                                                                       "searched that enter the power column"}),
            "n_changed": (ic, np.array([var.changed() for _, _, var in combos], dtype=np.int64),
                          {"units": "-", "long_name": "grid values away from the default"}),
        },
        coords={"interpretation": names, "speed": ("speed", sp, {"units": "km/h"})},
    )
    ds.attrs.update({
        "paper_accel_exponent": pe["accel"],
        "paper_power_exponent": pe["power"],
        "exponents_json": json.dumps({n: [exp_a[i], exp_p[i]] for i, n in enumerate(names)
                                      if combos[i][2].is_default}),
        "model": json.dumps({k: v for k, v in system.describe().items()}),
        "model_natural_frequency_Hz": tangent_natural_frequency(system),
        "efficiency_chain": float(system.efficiency.total),
        "mass_kg": float(system.mass),
        "table": f"{table.name}: {table.source}",
        "duration_s": "whole table" if duration is None else float(duration),
        "settle_s": settle,
        "output_rate_Hz": OUTPUT_RATE,
        "seed": int(seed),
        "feature_density_per_m": FEATURE_DENSITY,
        "grid_natural_frequencies_Hz": json.dumps([f if f is not None else "model" for f in nfs]),
        "grid_damping_rules": json.dumps(list(drs)),
        "grid_feature_spacings_m": json.dumps([x if x is not None else 1.0 / FEATURE_DENSITY for x in sps]),
        "grid_stiffness_construction": "stack scaled geometrically: lengths x (f0/f)^2, remanence x (f/f0)^2",
        "n_interpretations": len(its),
        "n_combinations": n_i,
        "n_runs": sum(len(per) for per, _ in runs.values()),
        "n_runs_not_ok": len(not_ok),
        "runs_not_ok": json.dumps(not_ok[:100]),
    })
    return ds


def _exponents(speeds, values: np.ndarray) -> np.ndarray:
    """:func:`fit_exponent` of every row of ``values`` (n_rows x n_speeds) at once [-]."""
    x = np.log(np.asarray(speeds, dtype=float))[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        ok = np.isfinite(values) & (values > 0)
        y = np.log(np.where(ok, values, 1.0))
        n = ok.sum(axis=1)
        xm = np.where(ok, x, 0.0).sum(axis=1) / np.maximum(n, 1)
        ym = np.where(ok, y, 0.0).sum(axis=1) / np.maximum(n, 1)
        dx = np.where(ok, x - xm[:, None], 0.0)
        slope = (dx * (y - ym[:, None])).sum(axis=1) / (dx * dx).sum(axis=1)
    return np.where(n >= 3, slope, np.nan)


def _scores(values: np.ndarray, printed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`rms_log10_score` and :func:`log10_offset` of every row of ``values`` against ``printed`` [decades]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        r = values / printed[None, :]
        ok = np.isfinite(r) & (r > 0)
        e = np.where(ok, np.log10(np.where(ok, r, 1.0)), 0.0)
        n = ok.sum(axis=1)
        rms = np.where(n > 0, np.sqrt((e * e).sum(axis=1) / np.maximum(n, 1)), np.nan)
        off = np.where(n > 0, e.sum(axis=1) / np.maximum(n, 1), np.nan)
    return rms, off


def _damping_label(d) -> str:
    return "Eq. 9" if d == "eq9" else f"zeta {float(d):g} constant"


# ----------------------------------------------------------------------------------------------------------------
# ranking
# ----------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BestMatch:
    """The best combination and its per-row error.

    Attributes
    ----------
    name : str
        Combination (interpretation) name [-].
    score : float
        Its metric value (see :func:`best_match`): decades for ``rms_log10``, a sum of exponent differences for
        ``exponent`` [-].
    n_invalid : int
        Rows (of the quantities scored) with no positive prediction [-].
    per_row : xarray.Dataset
        Over ``speed`` [km/h]: predicted and paper values, ratios and ``log10_error_accel`` /
        ``log10_error_power`` [-] (log10 of predicted / paper).
    ranking : tuple of (str, int, float)
        Every combination as (name, n_invalid, score), best first [-].
    n_fitted : int
        Grid axes searched with more than one value that apply to it (0 for a dataset without a grid) [-].
    parameters : dict
        Its reading and grid values: ``reading``, ``natural_frequency_Hz`` in Hz, ``damping_rule``,
        ``feature_spacing_m`` in m (those the dataset holds) [-].
    n_tied : int
        Combinations with the same invalid count and score (to 1e-12 relative), itself included: e.g. every
        power / efficiency reading ties on the acceleration column, which they do not enter [-].
    """

    name: str
    score: float
    n_invalid: int
    per_row: Any
    ranking: tuple[tuple[str, int, float], ...]
    n_fitted: int = 0
    parameters: dict = field(default_factory=dict)
    n_tied: int = 1


def best_match(ds, *, quantity: str = "both", metric: str = "rms_log10") -> BestMatch:
    """Rank the combinations of a :func:`table3_forensics` dataset against the paper's Table 3.

    Metric ``"rms_log10"`` (default): :func:`rms_log10_score`, the RMS over rows of ``log10(predicted / paper)``
    for the scored quantities (both: 2 x n_speed values), i.e. the typical error in decades, magnitude and speed
    dependence together. Metric ``"exponent"``: ``|n_accel - n_accel,paper| + |n_power - n_power,paper|`` (the
    scored ones), the shape only. Rows whose prediction is not finite and positive (failed runs, a negative mean
    power) are invalid; combinations rank by (number of invalid rows, metric, number of grid values away from the
    default, name), so a reading that cannot produce a row never beats one that can, an equal score goes to the
    combination nearest the pre-search setting, and remaining ties break alphabetically (deterministic).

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
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.concatenate([np.asarray(ds[f"ratio_{q}"].values, dtype=float).reshape(len(names), -1) for q in qs],
                           axis=1)
        ok = np.isfinite(r) & (r > 0)
        bad = np.count_nonzero(~ok, axis=1)
        if metric == "rms_log10":
            e2 = np.where(ok, np.log10(np.where(ok, r, 1.0)) ** 2, 0.0)
            n_ok = np.count_nonzero(ok, axis=1)
            score = np.where(n_ok > 0, np.sqrt(e2.sum(axis=1) / np.maximum(n_ok, 1)), np.inf)
        else:
            d = sum(np.abs(np.asarray(ds[f"{q}_exponent"].values, dtype=float)
                           - float(ds.attrs[f"paper_{q}_exponent"])) for q in qs)
            score = np.where(np.isfinite(d), d, np.inf)
    changed = (np.asarray(ds["n_changed"].values, dtype=int) if "n_changed" in ds
               else np.zeros(len(names), dtype=int))
    order = sorted(range(len(names)), key=lambda i: (int(bad[i]), float(score[i]), int(changed[i]), names[i]))
    scored = tuple((names[i], int(bad[i]), float(score[i])) for i in order)
    best, nbad, sc = scored[0]
    sel = ds.sel(interpretation=best)
    with np.errstate(divide="ignore", invalid="ignore"):
        per_row = sel[["accel", "paper_accel", "ratio_accel", "power", "paper_power", "ratio_power", "status"]]
        per_row = per_row.assign(log10_error_accel=np.log10(sel["ratio_accel"]),
                                 log10_error_power=np.log10(sel["ratio_power"]))
    params = {}
    for k in ("reading", "natural_frequency_Hz", "damping_rule", "feature_spacing_m"):
        if k in ds:
            v = sel[k].values.item()
            params[k] = float(v) if isinstance(v, (float, np.floating)) else str(v) if isinstance(v, str) else v
    var = "n_fitted_power" if quantity == "power" and "n_fitted_power" in ds else "n_fitted"
    nfit = int(sel[var].values) if var in ds else 0
    tied = sum(1 for _, b, x in scored if b == nbad and (x == sc or abs(x - sc) <= 1e-12 * abs(sc)))
    return BestMatch(name=best, score=sc, n_invalid=nbad, per_row=per_row, ranking=scored, n_fitted=nfit,
                     parameters=params, n_tied=tied)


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
