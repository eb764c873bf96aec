"""The metrics a sweep can keep: the catalogue with units and descriptions, the defaults, and their validation."""

from __future__ import annotations

from magspring.errors import ConfigError
from magspring.io.schema import suggest

__all__ = ["DEFAULT_METRICS", "DERIVED_METRICS", "METRICS", "QUARTER_CAR_METRICS", "SE_METRICS", "STRING_METRICS",
           "SWEEP_STATUSES"]

SWEEP_STATUSES: dict[str, str] = {
    "invalid-input": "the point's parameters could not be built into a system/excitation (message says why)",
    "error": "an unexpected error while running the point (message says which)",
}
"""Statuses a sweep adds to :data:`magspring.result.STATUSES`."""


def _metric_catalogue() -> dict[str, tuple[str, str]]:
    cat: dict[str, tuple[str, str]] = {}
    for key, desc in (("input", "power delivered by the excitation"),
                      ("electrical", "electrical dissipation c_e v^2 (or i^2 R with a coil)"),
                      ("mechanical", "mechanical damping dissipation"), ("dissipated", "total dissipation"),
                      ("load", "power into the load resistor"),
                      ("recoverable", "recoverable power after the efficiency chain")):
        cat[f"mean_{key}_power_W"] = ("W", f"mean {desc}")
    stats = {"mean": "mean", "mean_abs": "mean magnitude", "rms": "RMS", "peak": "peak magnitude"}
    for sig, desc in (("relative_acceleration", "relative acceleration y''"),
                      ("body_acceleration", "absolute body acceleration"),
                      ("base_acceleration", "base acceleration")):
        for st, sd in stats.items():
            cat[f"{st}_{sig}_m_s2"] = ("m/s^2", f"{sd} of the {desc}")
    cat["peak_electrical_power_W"] = ("W", "peak electrical power")
    for st in ("mean", "mean_abs", "rms", "peak"):
        cat[f"{st}_eq11_power_W"] = ("W", f"{stats[st]} of the paper's Eq. (11) power (not harvestable)")
    for which in ("gap", "deviation"):
        for st in ("mean", "rms", "peak"):
            cat[f"{st}_eq13_power_{which}_W"] = ("W", f"{stats[st]} of the paper's Eq. (13) power, y = {which}")
    for st in ("mean_abs", "rms", "peak"):
        cat[f"{st}_relative_velocity_m_s"] = ("m/s", f"{stats[st]} of the relative velocity")
    cat.update({
        "samples_averaged": ("1", "samples in the averaging window"),
        "min_gap_m": ("m", "smallest gap to the bottom magnet"),
        "max_gap_m": ("m", "largest gap to the bottom magnet"),
        "max_travel_m": ("m", "largest excursion from the static gap"),
        "gap_margin_m": ("m", "smallest distance to either fixed magnet"),
        "peak_magnetic_force_N": ("N", "largest net magnet (spring) force reached"),
        "near_contact": ("1", "1 where the run came within the near-contact threshold of a magnet, else 0"),
        "near_contact_threshold_m": ("m", "near-contact threshold used (simulate's near_contact)"),
        "near_contact_side": ("", "magnet approached within the threshold: bottom or top (near contact only)"),
        "a_w_m_s2": ("m/s^2", "ISO 2631-1 Wk-weighted RMS of the absolute body acceleration"),
        "vdv_m_s175": ("m/s^1.75", "ISO 2631-1 vibration dose value"),
        "crest_factor_weighted": ("1", "crest factor of the weighted body acceleration"),
        "mean_eq11_recoverable_W": ("W", "efficiency chain x mean Eq. (11) power"),
        "mean_eq13_gap_recoverable_W": ("W", "efficiency chain x mean Eq. (13) power, y = gap"),
        "mean_eq13_deviation_recoverable_W": ("W", "efficiency chain x mean Eq. (13) power, y = deviation"),
        "contact_time_s": ("s", "time of magnet contact (NaN: none)"),
        "contact_speed_m_per_s": ("m/s", "relative speed at contact"),
        "contact_side": ("", "magnet touched: bottom or top"),
        "radicand_negative_time_s": ("s", "time the paper's Eq. (9) radicand turned negative (rule 'stop')"),
        "eq9_radicand_negative_fraction": ("1", "share of samples with a negative Eq. (9) radicand"),
        "bump_stop_first_s": ("s", "first time on an end stop"),
        "bump_stop_samples": ("1", "averaged samples on an end stop"),
        "bump_stop_events": ("1", "separate end-stop engagements (counted on the output samples)"),
        "mean_total_dissipation_W": ("W", "mean total dissipation: suspension (mechanical, electrical, end stops) "
                                          "and tyre damping; what the road bound limits"),
        "equilibrium_gap_m": ("m", "static gap"),
        "paper_comfort_band": ("", "paper Table 1 band of mean |y''|"),
        "iso_comfort_band": ("", "ISO 2631-1 band of a_w"),
        "duration_s": ("s", "simulated time reached"),
        "ledger_residual_rel": ("1", "relative residual of the energy ledger"),
        "mean_tyre_dissipation_W": ("W", "mean tyre damping dissipation (quarter car)"),
        "rms_dynamic_tyre_force_N": ("N", "RMS dynamic tyre force (quarter car)"),
        "static_tyre_load_N": ("N", "static tyre load (quarter car)"),
        "tyre_load_ratio_rms": ("1", "RMS dynamic tyre force / static load (quarter car)"),
        "tyre_liftoff_samples": ("1", "samples with the tyre off the road (quarter car)"),
        "tyre_liftoff_first_s": ("s", "first tyre lift-off (quarter car)"),
        "tyre_liftoff_events": ("1", "separate tyre lift-offs (quarter car; counted on the output samples)"),
        # the device as built (issue 17): device tables' losses, demagnetisation reached, the coil's current
        "mean_eddy_power_W": ("W", "mean eddy-current loss in conductive parts (device tables)"),
        "mean_friction_power_W": ("W", "mean guide friction loss (device tables)"),
        "demag_margin_min": ("1", "worst demagnetisation margin 1 - H_rev/H_cj reached (negative: irreversible "
                                  "loss expected)"),
        "demag_reverse_field_A_per_m": ("A/m", "reverse field at the worst demagnetisation point reached"),
        "demag_worst_gap_m": ("m", "gap of the worst demagnetisation point reached"),
        "demag_worst_magnet": ("", "magnet with the worst demagnetisation margin (bottom, moving, top)"),
        "demag_grade": ("", "magnet grade of the demagnetisation check"),
        "demag_temperature_C": ("degC", "magnet temperature of the demagnetisation check"),
        "coil_current_rms_A": ("A", "RMS coil current, sqrt(P_e / (R_c + R_L))"),
        "coil_loss_W": ("W", "mean copper loss in the coil"),
        "coil_current_density_A_per_mm2": ("A/mm^2", "RMS current density in the winding's copper"),
        "coil_temperature_rise_K": ("K", "steady temperature rise of the winding (natural convection)"),
    })
    return cat


def _se_metrics(cat: dict[str, tuple[str, str]]) -> tuple[str, ...]:
    """The time averages the engine gives a batch-means standard error (magspring.solve.assemble.summarize)."""
    out = [f"mean_{k}_power_W" for k in ("input", "electrical", "mechanical", "dissipated", "load", "recoverable")]
    out += ["mean_total_dissipation_W", "mean_tyre_dissipation_W", "a_w_m_s2", "rms_dynamic_tyre_force_N",
            "tyre_load_ratio_rms", "mean_eq11_recoverable_W", "mean_eq13_gap_recoverable_W",
            "mean_eq13_deviation_recoverable_W", "mean_eddy_power_W", "mean_friction_power_W"]
    for sig in ("relative_acceleration_m_s2", "body_acceleration_m_s2", "base_acceleration_m_s2", "eq11_power_W"):
        out += [f"mean_{sig}", f"mean_abs_{sig}", f"rms_{sig}"]
    out += ["mean_abs_relative_velocity_m_s", "rms_relative_velocity_m_s"]
    for which in ("gap", "deviation"):
        out += [f"mean_eq13_power_{which}_W", f"rms_eq13_power_{which}_W"]
    return tuple(dict.fromkeys(k for k in out if k in cat))


METRICS: dict[str, tuple[str, str]] = _metric_catalogue()
SE_METRICS: tuple[str, ...] = _se_metrics(METRICS)
"""Metrics with a batch-means standard error (random input): a sweep that keeps one also keeps ``<name>_se``."""
METRICS.update({f"{m}_se": (METRICS[m][0], f"batch-means standard error of the {METRICS[m][1]} (NaN where the "
                                           f"point has none: deterministic input or a run that stopped early)")
                for m in SE_METRICS})
"""Summary keys a sweep can keep -> (units, description). Quarter-car-only keys are listed in
:data:`QUARTER_CAR_METRICS`; the string-valued ones in :data:`STRING_METRICS`; ``<name>_se`` is the standard error
of a metric in :data:`SE_METRICS`."""

STRING_METRICS: tuple[str, ...] = ("contact_side", "paper_comfort_band", "iso_comfort_band", "near_contact_side",
                                   "demag_worst_magnet", "demag_grade")
"""Metrics stored as strings (empty where the summary has None)."""

QUARTER_CAR_METRICS: tuple[str, ...] = ("mean_tyre_dissipation_W", "rms_dynamic_tyre_force_N", "static_tyre_load_N",
                                        "tyre_load_ratio_rms", "tyre_liftoff_samples", "tyre_liftoff_first_s",
                                        "tyre_liftoff_events", "mean_tyre_dissipation_W_se",
                                        "rms_dynamic_tyre_force_N_se", "tyre_load_ratio_rms_se")
"""Metrics only the quarter car has."""

DERIVED_METRICS: dict[str, tuple[str, str]] = {
    "road_bound_W": ("W", "road bound pi^2 k_t Gd(n0) n0^2 V: mean total dissipation of a linear quarter car on an "
                          "ISO 8608 road with w = 2 (Zuo & Zhang 2013); NaN for a measured profile"),
}
"""Metrics a sweep computes beside the engine's summary (quarter car on a synthetic ISO 8608 road)."""

DEFAULT_METRICS: tuple[str, ...] = (
    "mean_electrical_power_W", "mean_load_power_W", "mean_recoverable_power_W", "mean_dissipated_power_W",
    "peak_electrical_power_W", "mean_abs_relative_acceleration_m_s2", "rms_body_acceleration_m_s2", "a_w_m_s2",
    "max_travel_m", "contact_time_s",
)
"""Metrics kept when ``[study] metrics`` is not given (plus ``rms_dynamic_tyre_force_N`` and
``tyre_load_ratio_rms`` for the quarter car)."""

_ALWAYS = {"status": ("", "run status (ok, contact, radicand-negative, ..., invalid-input, error)"),
           "message": ("", "what happened at a point that is not ok (empty when ok)")}


def _with_se(metrics: tuple[str, ...]) -> tuple[str, ...]:
    """The metrics, each one in :data:`SE_METRICS` followed by its standard error ``<name>_se``."""
    out: list[str] = []
    for m in metrics:
        out.append(m)
        if m in SE_METRICS and f"{m}_se" not in metrics:
            out.append(f"{m}_se")
    return tuple(out)


def _check_metrics(metrics: tuple[str, ...] | None, sys_kind: str) -> tuple[str, ...]:
    two = sys_kind == "quarter-car"
    if metrics is None:
        base = DEFAULT_METRICS + (("rms_dynamic_tyre_force_N", "tyre_load_ratio_rms") if two else ())
        return _with_se(tuple(base))
    if not metrics:
        raise ConfigError("[study] metrics is empty; list the summary keys to keep (or remove it for the defaults)")
    valid = [m for m in METRICS if two or m not in QUARTER_CAR_METRICS] + (list(DERIVED_METRICS) if two else [])
    out: list[str] = []
    for m in metrics:
        if not isinstance(m, str):
            raise ConfigError(f"[study] metrics must be names (strings), got {m!r}")
        if m in ("status", "message"):
            continue  # always kept
        if m not in METRICS and m not in DERIVED_METRICS:
            raise ConfigError(f"unknown metric {m!r} in [study] metrics{suggest(m, valid)}; valid metrics: "
                              f"{', '.join(valid)}")
        if (m in QUARTER_CAR_METRICS or m in DERIVED_METRICS) and not two:
            raise ConfigError(f"metric {m!r} in [study] metrics applies to the quarter car only (this study's "
                              f"system is {sys_kind!r})")
        if m in out:
            raise ConfigError(f"metric {m!r} is listed twice in [study] metrics")
        out.append(m)
    return _with_se(tuple(out))
