"""The paper's road studies: IRI (Fig. 8), feature hits (Fig. 9), ride (Figs. 10-11), speed (Table 3), mass (Fig. 13).

The road is the bundled *synthetic* Brisbane-like IRI table turned into an ISO 8608 profile (the choices of
:mod:`magspring.studies.paper`); :func:`_road` builds it once per length and seed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from magspring.errors import InputError
from magspring.metrics.bound import propulsion_power, realised_road_bound, road_bound
from magspring.solve.api import simulate
from magspring.solve.batch import run_batches
from magspring.studies.paper_common import (
    CHAIN,
    SE_ESTIMATOR,
    _attrs,
    _num,
    _paper_choices,
    _paper_power,
    _se,
    _se_var,
    _var,
    paper_model,
    quarter_car,
)

__all__ = ["fig8_road_iri", "fig9_hit_frequency", "fig10_road_response", "fig13_mass_sweep", "table3_speed_sweep"]

TABLE3_SPEEDS = (10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130)


# --- the road ---------------------------------------------------------------------------------------------------
@dataclass
class _Road:
    table: Any
    profile: Any
    gd_mean: float


_ROAD_CACHE: dict[tuple, _Road] = {}


def _road(length: float | None = None, seed: int = 1, *, band: tuple[float, float] | None = None,
          dx: float = 0.125, cache: bool = True) -> _Road:
    """The synthetic Brisbane-like table, its IRI-conditioned profile (first ``length`` metres) and mean Gd.

    ``band`` [cycle/m] and ``dx`` [m] go to :func:`magspring.roads.profile_from_iri` (defaults: the ISO 8608 band
    0.011-2.83 cycle/m clipped to the record, 0.125 m: the road of Table 3 and Figs. 8-13); the cache is keyed on
    them (``cache=False``: build it without keeping it, for one-off roads). The mean Gd is that of the default
    band (the bound's convention), whatever ``band`` is."""
    key = (length, seed, None if band is None else (float(band[0]), float(band[1])), float(dx))
    if key in _ROAD_CACHE:
        return _ROAD_CACHE[key]
    from magspring import roads

    table = roads.load_brisbane_like_table()
    if length is not None and length < float(table.end[-1]):
        keep = table.end <= table.start[0] + length + 1e-9
        table = type(table)(start=table.start[keep], end=table.end[keep], iri=table.iri[keep], name=table.name,
                            source=table.source, meta=dict(table.meta))
    prof = roads.profile_from_iri(table, seed=seed, dx=dx, band=band)
    w = table.end - table.start
    gd = np.array([roads.gd_from_iri(float(i)) for i in table.iri])
    out = _Road(table, prof, float(np.sum(gd * w) / np.sum(w)))
    if cache:
        _ROAD_CACHE[key] = out
    return out


def _road_choices(road: _Road) -> dict[str, Any]:
    return {"road": "SYNTHETIC Brisbane-like IRI table (bundled; NOT the paper's Queensland data): 100 m segments, "
                    "mean 2.79 m/km, spikes 19.95 and 13.45 m/km",
            "profile": f"magspring.roads.profile_from_iri (ISO 8608 w = 2, scaled per segment, seed "
                       f"{road.profile.meta.get('seed')}, dx {road.profile.dx:g} m)",
            "profile_band_cycles_per_m": "-".join(f"{n:g}" for n in road.profile.meta["band_cycle_per_m"]),
            "road_length_m": float(road.table.end[-1] - road.table.start[0]),
            "paper_model_input": "base acceleration of the profile at speed",
            "physical_input": "profile elevation under the tyre of the medium-car quarter car",
            "bound_gd0_m3": road.gd_mean,
            "bound": "pi^2 k_t Gd(n0) n0^2 V, Gd the length-weighted mean of the segments' levels"}


def fig8_road_iri(*, length: float | None = None) -> xr.Dataset:
    """Fig. 8: the road's IRI along its length (the synthetic stand-in), with the IRI of the profile built from it.

    Parameters
    ----------
    length : float, optional
        Road length to use [m] (default: the whole 10 km table).

    Returns
    -------
    xarray.Dataset
        Over ``segment``: ``start``, ``end`` [m], ``iri`` (table) and ``iri_profile`` (recomputed from the
        synthesised profile) [m/km].
    """
    from magspring import roads

    rd = _road(length)
    seg = roads.iri_segments(rd.profile, float(rd.table.end[0] - rd.table.start[0]))
    n = min(seg.n, rd.table.n)
    return xr.Dataset(
        {"start": _var(rd.table.start[:n], ("segment",), "m", "segment start"),
         "end": _var(rd.table.end[:n], ("segment",), "m", "segment end"),
         "iri": _var(rd.table.iri[:n], ("segment",), "m/km", "IRI of the table"),
         "iri_profile": _var(seg.iri[:n], ("segment",), "m/km", "IRI of the synthesised profile")},
        coords={"segment": np.arange(n)},
        attrs=_attrs("fig8", "Road roughness (IRI) along the road", "Fig. 8, section 3.3", _road_choices(rd),
                     mean_iri_m_per_km=float(np.sum(rd.table.iri * (rd.table.end - rd.table.start))
                                             / np.sum(rd.table.end - rd.table.start)),
                     synthetic=1),
    )


def fig9_hit_frequency(*, speeds=None, length: float | None = 2000.0) -> xr.Dataset:
    """Fig. 9: mean frequency of hitting a roughness feature vs speed, 1-130 km/h.

    Parameters
    ----------
    speeds : array_like, optional
        Speeds [km/h] (default 1-130 in 1 km/h steps).
    length : float, optional
        Road length used to count features [m].

    Returns
    -------
    xarray.Dataset
        ``hit_frequency`` [Hz] over ``definition`` (peaks: crests of the band-passed profile; upcrossings: mean-
        level up-crossings) x ``speed`` [km/h].
    """
    from magspring import roads

    sp = np.arange(1.0, 131.0) if speeds is None else np.asarray(speeds, dtype=float)
    rd = _road(length)
    defs = ["peaks", "upcrossings"]
    hf = np.vstack([roads.feature_hit_frequency(rd.profile, sp, unit="km/h", definition=d) for d in defs])
    return xr.Dataset(
        {"hit_frequency": _var(hf, ("definition", "speed"), "Hz", "mean feature-hit frequency")},
        coords={"definition": defs, "speed": ("speed", sp, {"units": "km/h"})},
        attrs=_attrs("fig9", "Feature-hit frequency vs speed", "Fig. 9, section 3.3",
                     {**_road_choices(rd), "feature": "peaks: local maxima of the detrended profile band-passed "
                      "to 0.011-2.83 cycle/m; upcrossings: upward crossings of its mean level"}),
    )


def _road_runs(speed_kmh: float, *, length: float | None, store: bool, masses=None):
    rd = _road(length)
    v = speed_kmh / 3.6
    exc = rd.profile.at_speed(v, unit="m/s")
    dur = exc.duration
    settle = min(2.0, 0.1 * dur)
    keep = ("excitation", "relative_acceleration", "body_acceleration", "eq11_power", "load_power",
            "electrical_power")
    kw = {"store": store, "settle": settle, "signals": keep if store else None}
    return rd, exc, dur, {"paper": simulate(paper_model(), exc, dur, **kw),
                          "physical": simulate(quarter_car(), exc, dur, **kw)}


_SE_MISSING = ("NaN where the run has no standard error: it stopped early (see the status) or its value is NaN")


def _road_se_attrs() -> dict[str, Any]:
    """What the standard errors of a road-driven study mean (its road: :func:`magspring.roads.profile_from_iri`)."""
    return {"standard_error": SE_ESTIMATOR,
            "standard_error_conservative": 1,
            "standard_error_road": (
                "the road is magspring.roads.profile_from_iri: ISO 8608 random-phase synthesis (fixed amplitudes "
                "sqrt(2 Gd dn), independent uniform phases), its slope scaled per segment so that every segment's "
                "IRI matches the table; such a road's time averages vary far less between seeds than a Gaussian "
                "road's, and the batch means also see the table's IRI varying along the road (the same for every "
                "seed), so the batch-means SE is conservative here: an upper estimate of the seed-to-seed spread, "
                "not the spread itself")}


def fig10_road_response(*, speed: float = 50.0, length: float | None = None, zoom: float = 2.0) -> xr.Dataset:
    """Figs. 10-11: time response on the road at 50 km/h (full record and a zoom on the roughest segment).

    Parameters
    ----------
    speed : float, optional
        Speed [km/h].
    length : float, optional
        Road length [m] (default: the whole table).
    zoom : float, optional
        Zoom window length [s], centred on the roughest segment.

    Returns
    -------
    xarray.Dataset
        Over ``model`` x ``time``: ``excitation`` (base acceleration) [m/s^2], ``relative_acceleration``,
        ``body_acceleration`` [m/s^2], ``power`` [W] (paper: 0.1125 ``|Eq. 11|``; physical: load power); summary attrs,
        each time average with its batch-means standard error ``<key>_se`` (same unit; NaN if the run has none).
    """
    rd, _exc, _dur, runs = _road_runs(speed, length=length, store=True)
    n = min(r.time.size for r in runs.values())
    t = runs["paper"].time[:n]
    i_max = int(np.argmax(rd.table.iri))
    x_mid = 0.5 * (rd.table.start[i_max] + rd.table.end[i_max]) - rd.table.start[0]
    t_mid = x_mid / (speed / 3.6)
    z = [max(0.0, t_mid - zoom / 2), min(float(t[-1]), t_mid + zoom / 2)]
    pw = np.vstack([CHAIN * np.abs(runs["paper"]["eq11_power"][:n]), runs["physical"]["load_power"][:n]])
    ps, qs = runs["paper"].summary, runs["physical"].summary
    attrs = {"speed_kmh": speed, "zoom_s": [float(x) for x in z],
             "paper_status": runs["paper"].status, "physical_status": runs["physical"].status,
             "paper_mean_abs_relative_acceleration_m_s2": _num(ps.get("mean_abs_relative_acceleration_m_s2")),
             "paper_peak_relative_acceleration_m_s2": _num(ps.get("peak_relative_acceleration_m_s2")),
             "paper_mean_recoverable_power_W": _paper_power(ps),
             "physical_a_w_m_s2": _num(qs.get("a_w_m_s2")),
             "physical_mean_abs_relative_acceleration_m_s2": _num(qs.get("mean_abs_relative_acceleration_m_s2")),
             "physical_peak_body_acceleration_m_s2": _num(qs.get("peak_body_acceleration_m_s2")),
             "physical_mean_load_power_W": _num(qs.get("mean_load_power_W")),
             "physical_mean_dissipated_power_W": _num(qs.get("mean_dissipated_power_W")),
             "road_bound_W": road_bound(gd0=rd.gd_mean, speed=speed / 3.6, tyre_stiffness=quarter_car().tyre_stiffness),
             "propulsion_power_W": propulsion_power(speed / 3.6)}
    # batch-means standard errors of the time averages above, "<key>_se" in the key's unit (NaN: the run has none);
    # peaks have none
    se = {"paper_mean_abs_relative_acceleration_m_s2": _se(ps, "mean_abs_relative_acceleration_m_s2"),
          "paper_mean_recoverable_power_W": _se(ps, "mean_abs_eq11_power_W", CHAIN),
          "physical_a_w_m_s2": _se(qs, "a_w_m_s2"),
          "physical_mean_abs_relative_acceleration_m_s2": _se(qs, "mean_abs_relative_acceleration_m_s2"),
          "physical_mean_load_power_W": _se(qs, "mean_load_power_W"),
          "physical_mean_dissipated_power_W": _se(qs, "mean_dissipated_power_W")}
    attrs.update({f"{k}_se": v for k, v in se.items()})
    attrs.update(_road_se_attrs())
    attrs["standard_error_missing"] = _SE_MISSING + "; the peaks and the bounds have none"
    return xr.Dataset(
        {"excitation": _var(np.vstack([r["excitation"][:n] for r in runs.values()]), ("model", "time"), "m/s^2",
                            "excitation: base acceleration (paper model) / road acceleration (quarter car)"),
         "relative_acceleration": _var(np.vstack([r["relative_acceleration"][:n] for r in runs.values()]),
                                       ("model", "time"), "m/s^2", "relative acceleration y''"),
         "body_acceleration": _var(np.vstack([r["body_acceleration"][:n] for r in runs.values()]),
                                   ("model", "time"), "m/s^2", "absolute body acceleration"),
         "power": _var(pw, ("model", "time"), "W", "recoverable (paper) / load (physical) power")},
        coords={"model": ["paper", "physical"], "time": ("time", t, {"units": "s"})},
        attrs=_attrs("fig10", f"Road response at {speed:g} km/h", "Figs. 10-11, section 3.3",
                     {**_paper_choices(paper_model(), "quarter-car"), **_road_choices(rd),
                      "physical_power": "load power i^2 R_L of the medium-car coil"}, **attrs),
    )


def table3_speed_sweep(*, speeds=TABLE3_SPEEDS, length: float | None = None, workers: int | None = None) -> xr.Dataset:
    """Table 3 and Fig. 12: average response acceleration and recoverable power at 10-130 km/h, both models.

    Parameters
    ----------
    speeds : sequence of float, optional
        Speeds [km/h].
    length : float, optional
        Road length [m] (default: the whole 10 km table, driven once at every speed, as the paper did).
    workers : int, optional
        Threads [-].

    Returns
    -------
    xarray.Dataset
        Over ``speed`` [km/h]: the printed values ``paper_accel`` [m/s^2], ``paper_power`` [W]; the paper model
        ``paper_model_accel`` (mean ``|y''|``) [m/s^2], ``paper_model_power`` (0.1125 mean ``|Eq. 11|``) [W];
        the physical quarter car ``physical_a_w``, ``physical_accel`` (mean ``|y''|``) [m/s^2],
        ``physical_power`` (load) and

        ``physical_dissipated`` [W]; ``road_bound`` and ``propulsion_power`` [W]. Every model mean ``x`` has a
        companion ``x_se``, its batch-means standard error in the same unit (NaN where the run has none; attrs
        ``standard_error*`` say what it means on this road: conservative).
    """
    from magspring.studies.forensics import PAPER_TABLE3

    sp = np.asarray(speeds, dtype=float)
    rd = _road(length)
    qc = quarter_car()
    pts, durs = [], []
    for v_kmh in sp:
        exc = rd.profile.at_speed(v_kmh / 3.6, unit="m/s")
        pts.append(((paper_model(), exc), (qc, exc)))
        durs.append(exc.duration)
    out = {k: np.full(sp.size, np.nan) for k in ("pa", "pp", "qa", "qacc", "qp", "qd", "pl", "ql")}
    se = {k: np.full(sp.size, np.nan) for k in ("pa", "pp", "qa", "qacc", "qp", "qd")}
    status = {"paper": [], "physical": []}
    # the road is driven once at every speed: durations differ, so each run is its own batch, all of them on one
    # pool of threads (dearest first); the paper model's a_w is not read, so its runs skip the weighting filter
    jobs = [job for (pm, qq), dur in zip(pts, durs, strict=True)
            for job in (([pm], dur, {"settle": min(2.0, 0.1 * dur), "summary": "unweighted"}),
                        ([qq], dur, {"settle": min(2.0, 0.1 * dur)}))]
    results = run_batches(jobs, workers=workers)
    for i in range(sp.size):
        (r_p,), (r_q,) = results[2 * i], results[2 * i + 1]
        out["pa"][i] = _num(r_p.summary.get("mean_abs_relative_acceleration_m_s2"))
        out["pp"][i] = _paper_power(r_p.summary)
        out["qa"][i] = _num(r_q.summary.get("a_w_m_s2"))
        out["qacc"][i] = _num(r_q.summary.get("mean_abs_relative_acceleration_m_s2"))
        out["qp"][i] = _num(r_q.summary.get("mean_load_power_W"))
        out["qd"][i] = _num(r_q.summary.get("mean_dissipated_power_W"))
        out["pl"][i] = _num(r_p.summary.get("ledger_residual_rel"))
        out["ql"][i] = _num(r_q.summary.get("ledger_residual_rel"))
        se["pa"][i] = _se(r_p.summary, "mean_abs_relative_acceleration_m_s2")
        se["pp"][i] = _se(r_p.summary, "mean_abs_eq11_power_W", CHAIN)
        se["qa"][i] = _se(r_q.summary, "a_w_m_s2")
        se["qacc"][i] = _se(r_q.summary, "mean_abs_relative_acceleration_m_s2")
        se["qp"][i] = _se(r_q.summary, "mean_load_power_W")
        se["qd"][i] = _se(r_q.summary, "mean_dissipated_power_W")
        status["paper"].append(r_p.status)
        status["physical"].append(r_q.status)
    paper_a = np.array([PAPER_TABLE3[int(v)][0] if int(v) in PAPER_TABLE3 else np.nan for v in sp])
    paper_p = np.array([PAPER_TABLE3[int(v)][1] * 1e3 if int(v) in PAPER_TABLE3 else np.nan for v in sp])
    bound = np.array([road_bound(gd0=rd.gd_mean, speed=v / 3.6, tyre_stiffness=qc.tyre_stiffness) for v in sp])
    # the IRI-conditioned road is not one ISO 8608 level: its realised spectrum gives the bound too
    realised = np.array([realised_road_bound(rd.profile.distance, rd.profile.elevation, speed=v / 3.6,
                                             tyre_stiffness=qc.tyre_stiffness) for v in sp])
    prop = np.array([propulsion_power(v / 3.6) for v in sp])
    dims = ("speed",)
    return xr.Dataset(
        {"paper_accel": _var(paper_a, dims, "m/s^2", "Table 3 as printed: average response acceleration"),
         "paper_power": _var(paper_p, dims, "W", "Table 3 as printed: average recoverable power (kW x 1e3)"),
         "paper_model_accel": _var(out["pa"], dims, "m/s^2", "paper model: mean |y''|"),
         "paper_model_power": _var(out["pp"], dims, "W", "paper model: 0.1125 x mean |Eq. 11|"),
         "physical_a_w": _var(out["qa"], dims, "m/s^2", "quarter car: ISO 2631-1 a_w of the body"),
         "physical_accel": _var(out["qacc"], dims, "m/s^2", "quarter car: mean |y''| of the suspension"),
         "physical_power": _var(out["qp"], dims, "W", "quarter car: mean load power"),
         "physical_dissipated": _var(out["qd"], dims, "W", "quarter car: mean total dissipation"),
         "paper_model_accel_se": _se_var(se["pa"], dims, "m/s^2", "paper model: mean |y''|", _SE_MISSING),
         "paper_model_power_se": _se_var(se["pp"], dims, "W", "paper model: 0.1125 x mean |Eq. 11|", _SE_MISSING),
         "physical_a_w_se": _se_var(se["qa"], dims, "m/s^2", "quarter car: ISO 2631-1 a_w of the body", _SE_MISSING),
         "physical_accel_se": _se_var(se["qacc"], dims, "m/s^2", "quarter car: mean |y''| of the suspension",
                                      _SE_MISSING),
         "physical_power_se": _se_var(se["qp"], dims, "W", "quarter car: mean load power", _SE_MISSING),
         "physical_dissipated_se": _se_var(se["qd"], dims, "W", "quarter car: mean total dissipation", _SE_MISSING),
         "paper_model_ledger_residual": _var(out["pl"], dims, "-", "paper model: relative energy-ledger residual"),
         "physical_ledger_residual": _var(out["ql"], dims, "-", "quarter car: relative energy-ledger residual"),
         "road_bound": _var(bound, dims, "W", "road bound pi^2 k_t Gd n0^2 V"),
         "road_bound_realised": _var(realised, dims, "W", "road bound of the realised profile spectrum "
                                     "(metrics.bound.realised_road_bound, 0.5-25 Hz); the IRI-conditioned road is "
                                     "not one ISO 8608 level, so the nominal bound is approximate"),
         "propulsion_power": _var(prop, dims, "W", "propulsion power of a 1600 kg car"),
         "paper_model_status": (dims, np.array(status["paper"], dtype=str)),
         "physical_status": (dims, np.array(status["physical"], dtype=str))},
        coords={"speed": ("speed", sp, {"units": "km/h"})},
        attrs=_attrs("table3", "Speed sweep on the road (Table 3, Fig. 12)", "Table 3 and Fig. 12, section 3.3",
                     {**_paper_choices(paper_model(), "quarter-car"), **_road_choices(rd),
                      "physical_power": "load power i^2 R_L of the medium-car coil"}, **_road_se_attrs()),
    )


_SE_MISSING_MASS = _SE_MISSING + ", or the magnets cannot carry the mass (no run)"


def fig13_mass_sweep(*, masses=(100.0, 200.0, 400.0, 800.0, 1200.0, 1600.0, 2000.0), speeds=(50.0, 100.0),
                     length: float | None = 2000.0, workers: int | None = None) -> xr.Dataset:
    """Fig. 13: average response and recoverable power vs the mass on one corner, at 50 and 100 km/h.

    Parameters
    ----------
    masses : sequence of float, optional
        Corner masses [kg] (the same magnets carry all of them; a mass they cannot carry gives NaN).
    speeds : sequence of float, optional
        Speeds [km/h].
    length : float, optional
        Road length [m] (default the first 2 km of the table).
    workers : int, optional
        Threads [-].

    Returns
    -------
    xarray.Dataset
        Over ``speed`` x ``mass``: ``paper_model_accel``, ``paper_model_power``, ``physical_a_w``,
        ``physical_power``, each with its batch-means standard error ``<name>_se``; ``road_bound``.
    """
    rd = _road(length)
    ms_ = np.asarray(masses, dtype=float)
    sp = np.asarray(speeds, dtype=float)
    shape = (sp.size, ms_.size)
    pa, pp, qa, qp, bd = (np.full(shape, np.nan) for _ in range(5))
    pa_se, pp_se, qa_se, qp_se = (np.full(shape, np.nan) for _ in range(4))
    jobs, wheres = [], []
    for i, v in enumerate(sp):
        exc = rd.profile.at_speed(v / 3.6, unit="m/s")
        dur = exc.duration
        pts, where = [], []
        for j, m in enumerate(ms_):
            try:
                pm = paper_model(mass=float(m))
                pm.equilibrium_gap  # noqa: B018 - raises PhysicsError when the magnets cannot carry m
                pts.append((pm, exc))
                where.append(("p", j))
            except (InputError, ValueError):
                pass
            try:
                q = quarter_car(sprung_mass=float(m))
                q.equilibrium_gap  # noqa: B018 - raises PhysicsError when the magnets cannot carry m
                pts.append((q, exc))
                where.append(("q", j))
            except (InputError, ValueError):
                pass
            bd[i, j] = road_bound(gd0=rd.gd_mean, speed=v / 3.6, tyre_stiffness=quarter_car().tyre_stiffness)
        # the paper model's a_w is not read: its runs skip the weighting filter (their own batch)
        for kind, opts in (("p", {"summary": "unweighted"}), ("q", {})):
            sel = [k for k, w in enumerate(where) if w[0] == kind]
            jobs.append(([pts[k] for k in sel], dur, {"settle": min(2.0, 0.1 * dur), **opts}))
            wheres.append((i, [where[k] for k in sel]))
    for (i, where), res in zip(wheres, run_batches(jobs, workers=workers), strict=True):
        for (kind, j), r in zip(where, res, strict=True):
            if kind == "p":
                pa[i, j] = _num(r.summary.get("mean_abs_relative_acceleration_m_s2"))
                pp[i, j] = _paper_power(r.summary)
                pa_se[i, j] = _se(r.summary, "mean_abs_relative_acceleration_m_s2")
                pp_se[i, j] = _se(r.summary, "mean_abs_eq11_power_W", CHAIN)
            else:
                qa[i, j] = _num(r.summary.get("a_w_m_s2"))
                qp[i, j] = _num(r.summary.get("mean_load_power_W"))
                qa_se[i, j] = _se(r.summary, "a_w_m_s2")
                qp_se[i, j] = _se(r.summary, "mean_load_power_W")
    dims = ("speed", "mass")
    return xr.Dataset(
        {"paper_model_accel": _var(pa, dims, "m/s^2", "paper model: mean |y''|"),
         "paper_model_power": _var(pp, dims, "W", "paper model: 0.1125 mean |Eq. 11|"),
         "physical_a_w": _var(qa, dims, "m/s^2", "quarter car: a_w"),
         "physical_power": _var(qp, dims, "W", "quarter car: load power"),
         "paper_model_accel_se": _se_var(pa_se, dims, "m/s^2", "paper model: mean |y''|", _SE_MISSING_MASS),
         "paper_model_power_se": _se_var(pp_se, dims, "W", "paper model: 0.1125 mean |Eq. 11|", _SE_MISSING_MASS),
         "physical_a_w_se": _se_var(qa_se, dims, "m/s^2", "quarter car: a_w", _SE_MISSING_MASS),
         "physical_power_se": _se_var(qp_se, dims, "W", "quarter car: load power", _SE_MISSING_MASS),
         "road_bound": _var(bd, dims, "W", "road bound")},
        coords={"speed": ("speed", sp, {"units": "km/h"}), "mass": ("mass", ms_, {"units": "kg"})},
        attrs=_attrs("fig13", "Mass on one corner", "Fig. 13, section 3.3",
                     {**_paper_choices(paper_model(), "quarter-car"), **_road_choices(rd),
                      "mass_sweep": "same magnets (paper-n52) for every mass; sprung mass of the quarter car"},
                     **_road_se_attrs()),
    )
