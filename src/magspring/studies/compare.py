"""Side-by-side comparisons on a road: the magnetic suspension against conventional ones, the optimum load.

Every comparison runs its suspensions on the *same* road record and speed through the batch engine and reports,
beside each, the physical road bound (:func:`magspring.metrics.bound.road_bound`) and the share of it harvested.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd
from scipy import optimize

from magspring._validate import check_positive
from magspring.dynamics.quarter_car import QuarterCar
from magspring.errors import InputError
from magspring.excitation.signals import SampledSignal
from magspring.metrics.bound import road_bound
from magspring.physics.spring import MagneticSpring
from magspring.physics.springs import PolynomialSpring
from magspring.solve.batch import run_batch

__all__ = ["BASELINES", "BOUND_SIGMAS", "METHODS", "baseline_suspensions", "bound_verdict", "check_method", "compare",
           "compare_spectral", "optimum_load_resistance", "road_level"]

METHODS: tuple[str, ...] = ("time", "spectral")
"""How a road study is computed: time-domain runs, or the spectral fast path (equivalent linearisation)."""


def check_method(method) -> str:
    """``method`` if it is one of :data:`METHODS`, else an :class:`~magspring.errors.InputError` saying which are.

    Parameters
    ----------
    method : str
        ``"time"`` or ``"spectral"`` [-].

    Returns
    -------
    str
    """
    if not isinstance(method, str) or method not in METHODS:
        raise InputError(f"method must be one of {', '.join(repr(m) for m in METHODS)} ('time': time-domain runs, "
                         f"'spectral': the equivalent linearisation, no runs), got {method!r}")
    return method

BOUND_SIGMAS: float = 2.0
"""A dissipation above the road bound by less than this many standard errors is consistent with it [-]."""

_SE_COLUMNS = ("mean_load_power_W", "mean_electrical_power_W", "mean_dissipated_power_W", "mean_total_dissipation_W",
               "a_w_m_s2", "rms_dynamic_tyre_force_N", "tyre_load_ratio_rms")


def bound_verdict(dissipated: float | None, se: float | None, bound: float, *, sigmas: float = BOUND_SIGMAS) -> str:
    """Whether a mean dissipation [W] is below the road bound [W] within its statistical error.

    Parameters
    ----------
    dissipated : float or None
        Mean total dissipation [W].
    se : float or None
        Its batch-means standard error [W] (None: a deterministic run, judged as it stands).
    bound : float
        Road bound [W].
    sigmas : float, optional
        Allowance in standard errors [-] (two: a one-sided test at about 2 %).

    Returns
    -------
    str
        "below the bound", "consistent with the bound (within k SE)", "above the bound" or "-" (no value).

    Examples
    --------
    >>> bound_verdict(186.2, 2.5, 182.5)
    'consistent with the bound (within 2 SE)'
    """
    if dissipated is None or not math.isfinite(float(dissipated)):
        return "-"
    if dissipated <= bound:
        return "below the bound"
    if se is not None and math.isfinite(float(se)) and dissipated - bound < sigmas * float(se):
        return f"consistent with the bound (within {sigmas:g} SE)"
    return "above the bound"


def _bound_notes(road) -> list[str]:
    """What the bound and the standard errors mean on this road (IRI-conditioned: approximate; deterministic
    amplitudes: conservative errors)."""
    meta = getattr(road, "meta", {}) or {}
    notes = []
    if "segment_iri_m_per_km" in meta or "iri_gd_constant" in meta:
        notes.append("IRI-conditioned road: its level varies by segment, so the bound from one Gd(n0) is "
                     "approximate; see road_bound_realised_W (the bound of the realised spectrum)")
    if meta.get("method") == "random_phase":
        notes.append("road synthesised with fixed amplitudes and random phases (ISO 8608 deterministic-amplitude "
                     "synthesis): its time averages vary far less between seeds than a Gaussian road's, so the "
                     "batch-means standard errors are conservative")
    return notes

BASELINES: tuple[str, ...] = ("linear", "air", "duffing")
"""Conventional suspensions for comparison: linear coil spring, second-order air spring, Duffing spring."""


def baseline_suspensions(car: QuarterCar, *, pressure: float = 6e5, names=BASELINES) -> dict[str, QuarterCar]:
    """Conventional versions of ``car`` tuned to the same static load and natural frequency.

    Each baseline keeps the car's masses (the device's unsprung parts on the wheel included: the comparison
    isolates the spring), tyre, travel, static gap, end stops and transducer (coil or c_e and c_m), and
    replaces the magnetic spring by a polynomial spring with the same tangent stiffness at the static
    point (hence the same small-amplitude natural frequency):

    * ``linear``: ``k1`` only (coil spring);
    * ``air``: polytropic air spring at ``pressure`` (gauge) carrying the load, ``k2`` from its Taylor series
      (:func:`magspring.physics.springs.air_spring_coefficients`);
    * ``duffing``: ``k1 x + k3 x^3`` with ``k3`` chosen so that the Duffing force equals the magnetic spring's
      restoring force at half the static gap (a stated choice: the compression where the magnetic spring's
      hardening is already strong but the spring is still far from contact).

    Parameters
    ----------
    car : QuarterCar
        The magnetic-spring quarter car [-].
    pressure : float, optional
        Air-spring gauge pressure at static load [Pa].
    names : sequence of str, optional
        Which baselines (:data:`BASELINES`) [-].

    Returns
    -------
    dict of str to QuarterCar
    """
    if not isinstance(car, QuarterCar):
        raise InputError(f"car must be a QuarterCar, got {type(car).__name__}")
    unknown = [n for n in names if n not in BASELINES]
    if unknown:
        raise InputError(f"unknown baseline(s) {unknown}; valid: {', '.join(BASELINES)}")
    ms_, g = float(car.sprung_mass), float(car.g)
    k1 = car.suspension_stiffness
    f_n = math.sqrt(k1 / ms_) / (2 * math.pi)
    out: dict[str, QuarterCar] = {}
    for name in names:
        if name == "linear":
            spring = PolynomialSpring(k1=k1, name="linear coil spring")
        elif name == "air":
            air = PolynomialSpring.air(ms_, f_n, pressure=pressure, g=g)
            spring = PolynomialSpring(k1=k1, k2=air.k2, name="air spring (2nd order)")
        else:
            sp = car.suspension_spring
            y0 = car.equilibrium_gap
            x = 0.5 * y0
            if isinstance(sp, MagneticSpring):
                restoring = float(sp.force(y0 - x)) - float(sp.force(y0))
            else:
                restoring = float(sp.force(x))
            k3 = max((restoring - k1 * x) / x**3, 0.0)
            spring = PolynomialSpring(k1=k1, k3=k3, name="Duffing spring (3rd order)")
        out[name] = replace(
            car,
            suspension_spring=spring,
            travel=car.suspension_travel,
            static_gap=car.equilibrium_gap,
        )
    return out


def road_level(road, gd0: float | None = None) -> tuple[float, str]:
    """ISO 8608 level Gd(n0) [m^3] of a road and where it comes from.

    Parameters
    ----------
    road : RoadProfile or SampledSignal
        A profile (its synthesis level if it has one, else fitted) or a road at speed (``meta["gd0_m3"]``) [-].
    gd0 : float, optional
        Explicit level [m^3] (wins).

    Returns
    -------
    (float, str)
        Level [m^3] and its provenance.
    """
    if gd0 is not None:
        return check_positive("gd0", gd0, "[m^3]"), "given"
    meta = getattr(road, "meta", {}) or {}
    for key in ("gd0_m3", "signal_gd0_m3", "road_gd0_m3"):
        if key in meta and meta[key] is not None:
            return float(meta[key]), "synthesis level of the profile"
    from magspring.excitation.roads import RoadProfile, estimate_iso8608

    if isinstance(road, RoadProfile):
        est = estimate_iso8608(road)
        return float(est.gd0), f"fitted to the profile (ISO 8608 class {est.road_class}, w fit {est.waviness_fit:.2f})"
    raise InputError(
        "cannot tell the road's ISO 8608 level: pass the RoadProfile (it is fitted) or gd0=... [m^3]"
    )


def _speed_unit(speed, unit: str | None) -> str:
    """``unit`` or, when not given, m/s (a bare number is SI); a bare speed above 70 m/s is refused."""
    from magspring.units import MAX_BARE_SPEED

    if unit is not None:
        return unit
    if speed is not None and not isinstance(speed, bool) and isinstance(speed, (int, float)) \
            and abs(float(speed)) > MAX_BARE_SPEED:
        raise InputError(f"speed={speed!r} with no unit is {float(speed):g} m/s = {float(speed) * 3.6:g} km/h; did "
                         f"you mean speed={speed!r}, unit='km/h'? Speeds are m/s unless unit= says otherwise")
    return "m/s"


def _at_speed(road, speed, unit, duration):
    from magspring.excitation.roads import RoadProfile

    unit = _speed_unit(speed, unit)

    if isinstance(road, RoadProfile):
        if speed is None:
            raise InputError("give speed=... (and unit='km/h' or 'm/s') to drive a RoadProfile")
        exc = road.at_speed(speed, unit=unit)
        v = float(exc.meta.get("speed_m_per_s", speed))
    elif isinstance(road, SampledSignal):
        exc = road
        v = float(road.meta.get("speed_m_per_s", 0.0)) or None
        if v is None:
            if speed is None:
                raise InputError("this road record does not say its speed; pass speed=...")
            from magspring.units import UNITS

            factor = UNITS["speed"].get(str(unit).lower())
            if factor is None:
                raise InputError(f"unknown speed unit {unit!r}; valid: {', '.join(UNITS['speed'])}")
            v = float(speed) * factor
    else:
        raise InputError(f"road must be a RoadProfile or a road at speed (SampledSignal), got {type(road).__name__}")
    dur = exc.duration if duration is None else check_positive("duration", duration, "[s]")
    if dur > exc.duration * (1 + 1e-9):
        raise InputError(
            f"the road covers {exc.duration:.6g} s at {v * 3.6:.4g} km/h ({v * exc.duration:.6g} m), shorter than "
            f"the requested duration {dur:g} s; use a road of at least {math.ceil(v * dur) + 1:d} m or a shorter "
            f"duration"
        )
    return exc, v, dur


def compare(car: QuarterCar, road, *, speed: float | None = None, unit: str | None = None,
            duration: float | None = None, settle: float = 2.0, baselines=BASELINES, gd0: float | None = None,
            workers: int | None = None, method: str = "time") -> pd.DataFrame:
    """Run the magnetic car and conventional baselines over the same road at the same speed; one row each.

    Parameters
    ----------
    car : QuarterCar
        The magnetic-spring quarter car [-].
    road : RoadProfile or SampledSignal
        Road profile (driven at ``speed``) or a road already at speed [-].
    speed : float, optional
        Speed (m/s unless ``unit`` says otherwise) [m/s or unit].
    unit : {"m/s", "km/h", "mph"}, optional
        Unit of ``speed`` [-]; default m/s, as everywhere (a bare speed above 70 m/s is refused: "did you mean
        unit='km/h'?").
    duration : float, optional
        Simulated time [s] (default: the whole road).
    settle : float, optional
        Start of the averaging window [s].
    baselines : sequence of str, optional
        Conventional suspensions (:data:`BASELINES`) [-].
    gd0 : float, optional
        ISO 8608 level [m^3] for the road bound (default: from the profile, fitted if measured).
    workers : int, optional
        Threads [-].
    method : {"time", "spectral"}, optional
        How [-]: ``"time"`` (default): time-domain runs through the batch engine. ``"spectral"``: no runs
        (``duration``, ``settle`` and ``workers`` do not apply); each suspension (the baselines' polynomial springs
        included) by its Gaussian equivalent linearisation
        (:func:`magspring.spectral.equivalent.equivalent_linearisation`) on the road's ISO 8608 level (the level of
        the bound, :func:`road_level`), its waviness and the band the time-domain road would have (a synthetic
        profile's ``meta["band_cycle_per_m"]``; else unbounded); a measured profile (no synthesis level) is then
        driven through its own PSD with the linear model found on its fitted level
        (:func:`magspring.spectral.profile_response`). Same columns where a spectral value exists; counts, events,
        the maximum travel and the device-as-built figures are NaN; the ``_se`` columns are NaN (the spectral
        values carry model error, not sampling error); extra columns ``valid``, ``exceedance_probability``,
        ``mean_gap_m``, ``rms_travel_m``, ``linearisation``; ``attrs["method"]`` and ``attrs["spectral_notes"]``
        (:func:`compare_spectral`).

    Returns
    -------
    pandas.DataFrame
        Rows: suspensions; columns: harvested (load), electrical and total dissipated power [W], the road bound [W]
        and the harvested share of it, ISO a_w [m/s^2] and band, the paper's band, max travel [m], tyre-load RMS
        [N] and ratio to static, lift-off samples, end-stop and contact events, ledger residual. Beside each
        mean, ``<column>_se``: its batch-means standard error (:mod:`magspring.solve.uncertainty`; NaN where
        none applies), and ``bound_verdict`` (:func:`bound_verdict`: the dissipation against the bound within
        :data:`BOUND_SIGMAS` standard errors). ``attrs["bound_notes"]`` says when the bound is approximate or the
        errors conservative; ``attrs["road_bound_realised_W"]`` is the bound of the realised road spectrum
        (:func:`magspring.metrics.bound.realised_road_bound`) when the road is a profile.
    """
    if not isinstance(car, QuarterCar):
        raise InputError(f"car must be a QuarterCar, got {type(car).__name__}")
    check_method(method)
    if method == "spectral":
        return compare_spectral(car, road, speed=speed, unit=unit, baselines=baselines, gd0=gd0)
    exc, v, dur = _at_speed(road, speed, unit, duration)
    level, level_src = road_level(road, gd0)
    bound = road_bound(gd0=level, speed=v, tyre_stiffness=car.tyre_stiffness)
    cars = {"magnetic": car, **baseline_suspensions(car, names=baselines)}
    res = run_batch([(c, exc) for c in cars.values()], dur, settle=min(settle, 0.5 * dur), workers=workers)
    rows = []
    for name, c, r in zip(cars, cars.values(), res, strict=True):
        s = r.summary
        load = s.get("mean_load_power_W")
        ses = {f"{k}_se": s.get(f"{k}_se", math.nan) for k in _SE_COLUMNS}
        rows.append({
            "suspension": name,
            "spring": c.describe()["suspension"],
            "status": r.status,
            "mean_load_power_W": load,
            "mean_electrical_power_W": s.get("mean_electrical_power_W"),
            "mean_dissipated_power_W": s.get("mean_dissipated_power_W"),
            "mean_total_dissipation_W": s.get("mean_total_dissipation_W"),
            "road_bound_W": bound,
            "harvested_share_of_bound": (load / bound) if load is not None else None,
            "a_w_m_s2": s.get("a_w_m_s2"),
            "iso_comfort_band": s.get("iso_comfort_band"),
            "paper_comfort_band": s.get("paper_comfort_band"),
            "max_travel_m": s.get("max_travel_m"),
            "rms_dynamic_tyre_force_N": s.get("rms_dynamic_tyre_force_N"),
            "tyre_load_ratio_rms": s.get("tyre_load_ratio_rms"),
            "tyre_liftoff_samples": s.get("tyre_liftoff_samples"),
            "tyre_liftoff_events": s.get("tyre_liftoff_events"),
            "bump_stop_events": s.get("bump_stop_events"),
            "bump_stop_first_s": s.get("bump_stop_first_s"),
            "contact_time_s": s.get("contact_time_s"),
            "ledger_residual_rel": s.get("ledger_residual_rel"),
            # the device as built (issue 17; None where a system has no magnets, coil or device tables)
            "demag_margin_min": s.get("demag_margin_min"),
            "mean_friction_power_W": s.get("mean_friction_power_W"),
            "mean_eddy_power_W": s.get("mean_eddy_power_W"),
            "coil_current_density_A_per_mm2": s.get("coil_current_density_A_per_mm2"),
            "coil_temperature_rise_K": s.get("coil_temperature_rise_K"),
            **ses,
            "harvested_share_of_bound_se": ses["mean_load_power_W_se"] / bound,
            "bound_verdict": bound_verdict(s.get("mean_total_dissipation_W"), s.get("mean_total_dissipation_W_se"),
                                           bound),
        })
    df = pd.DataFrame(rows).set_index("suspension")
    df.attrs.update({"speed_m_per_s": v, "duration_s": dur, "settle_s": min(settle, 0.5 * dur), "gd0_m3": level,
                     "gd0_source": level_src,
                     "road": exc.name, "tyre_stiffness_N_per_m": car.tyre_stiffness,
                     "road_bound_W": bound,
                     "bound": "pi^2 k_t Gd(n0) n0^2 V (Zuo & Zhang 2013; ISO 8608 one-sided convention)",
                     "bound_sigmas": BOUND_SIGMAS, "bound_notes": _bound_notes(road),
                     "standard_error": "batch means, 20 contiguous batches of the averaging window "
                                       "(magspring.solve.uncertainty)", "method": "time"})
    realised = _realised_bound(road, v, car)
    if realised is not None:
        df.attrs["road_bound_realised_W"] = realised
    return df


def _realised_bound(road, v: float, car: QuarterCar) -> float | None:
    from magspring.excitation.roads import RoadProfile
    from magspring.metrics.bound import realised_road_bound

    if not isinstance(road, RoadProfile):
        return None
    return realised_road_bound(road.distance, road.elevation, speed=v, tyre_stiffness=car.tyre_stiffness)


def optimum_load_resistance(car: QuarterCar, road, *, speed: float | None = None, unit: str | None = None,
                            duration: float | None = None, settle: float = 2.0,
                            bounds: tuple[float, float] = (0.05, 200.0), points: int = 17,
                            workers: int | None = None) -> dict[str, Any]:
    """Load resistance that maximises the mean load power on a road at a speed.

    A log-spaced scan of ``points`` resistances (one batch) brackets the maximum; a bounded scalar search in
    ``log R`` refines it. For a linear harvester at resonance the answer is ``R_c + K_t^2 / c_m`` (Stephen 2006);
    on a broadband road it differs, which is why it is computed.

    Parameters
    ----------
    car : QuarterCar
        Quarter car with a coil model [-].
    road : RoadProfile or SampledSignal
        Road (profile and speed, or a road at speed) [-].
    speed : float, optional
        Speed (m/s unless ``unit`` says otherwise) [m/s or unit].
    unit : {"m/s", "km/h", "mph"}, optional
        Unit of ``speed`` [-]; default m/s, as everywhere (a bare speed above 70 m/s is refused: "did you mean
        unit='km/h'?").
    duration : float, optional
        Simulated time [s] (default: the whole road).
    settle : float, optional
        Start of the averaging window [s].
    bounds : (float, float), optional
        Search range [ohm].
    points : int, optional
        Scan points [-].
    workers : int, optional
        Threads [-].

    Returns
    -------
    dict
        ``r_load_ohm`` (optimum), ``mean_load_power_W`` there, ``scan`` (DataFrame of the scan) and the resonant
        reference ``stephen_r_load_ohm``.
    """
    if not isinstance(car, QuarterCar) or car.coil is None:
        raise InputError("optimum_load_resistance needs a QuarterCar with a coil model (coil=Coil(...))")
    lo, hi = (check_positive("bounds[0]", bounds[0], "[ohm]"), check_positive("bounds[1]", bounds[1], "[ohm]"))
    if not lo < hi:
        raise InputError(f"bounds must be increasing, got {bounds!r}")
    if not isinstance(points, int) or points < 3:
        raise InputError(f"points must be an integer >= 3, got {points!r}")
    exc, _v, dur = _at_speed(road, speed, unit, duration)
    st = min(settle, 0.5 * dur)
    rs = np.geomspace(lo, hi, points)

    def power(results):
        return [r.summary.get("mean_load_power_W") or 0.0 for r in results]

    scan = power(run_batch([(car.with_load_resistance(r), exc) for r in rs], dur, settle=st, workers=workers))
    i = int(np.argmax(scan))
    a, b = math.log(rs[max(i - 1, 0)]), math.log(rs[min(i + 1, len(rs) - 1)])
    sol = optimize.minimize_scalar(
        lambda lr: -power(run_batch([(car.with_load_resistance(math.exp(lr)), exc)], dur, settle=st))[0],
        bounds=(a, b), method="bounded", options={"xatol": 1e-3},
    )
    best_r, best_p = (math.exp(sol.x), -sol.fun) if -sol.fun >= scan[i] else (float(rs[i]), scan[i])
    coil = car.coil
    return {
        "r_load_ohm": float(best_r),
        "mean_load_power_W": float(best_p),
        "scan": pd.DataFrame({"r_load_ohm": rs, "mean_load_power_W": scan}),
        "stephen_r_load_ohm": coil.r_coil + coil.k_t**2 / car.c_mech if car.c_mech > 0 else math.inf,
    }


_SPECTRAL_NAN = ("max_travel_m", "tyre_liftoff_samples", "tyre_liftoff_events", "bump_stop_events",
                 "bump_stop_first_s", "contact_time_s", "ledger_residual_rel", "demag_margin_min",
                 "mean_friction_power_W", "mean_eddy_power_W", "coil_current_density_A_per_mm2",
                 "coil_temperature_rise_K", "paper_comfort_band")


def _spectral_road(road, speed, unit):
    """(speed [m/s], profile or None, waviness, band [cycle/m] or None, synthetic?) of a road for the spectral path."""
    from magspring.excitation.roads import RoadProfile

    if isinstance(road, RoadProfile):
        if speed is None:
            raise InputError("give speed=... (and unit='km/h' or 'm/s') to drive a RoadProfile")
        exc, v, _dur = _at_speed(road, speed, unit, None)
        meta, prof = road.meta or {}, road
    else:
        exc, v, _dur = _at_speed(road, speed, unit, None)
        meta, prof = exc.meta or {}, None
    synthetic = any(meta.get(k) is not None for k in ("gd0_m3", "signal_gd0_m3", "road_gd0_m3"))
    band = meta.get("band_cycle_per_m")
    band = tuple(float(x) for x in band) if (synthetic and band is not None) else None
    return v, exc, prof, float(meta.get("waviness", 2.0)), band, synthetic


def compare_spectral(car: QuarterCar, road, *, speed: float | None = None, unit: str | None = None,
                     baselines=BASELINES, gd0: float | None = None) -> pd.DataFrame:
    """:func:`compare` by the spectral fast path: every suspension by its equivalent linearisation, no runs.

    Each suspension (the magnetic car and :func:`baseline_suspensions`) is replaced by its Gaussian equivalent
    linear model (Roberts & Spanos 1990, ch. 4-5; :func:`magspring.spectral.equivalent.equivalent_linearisation`)
    on the ISO 8608 level of :func:`road_level` (the level of the road bound), the profile's waviness and, for a
    synthetic profile, its synthesis band ``meta["band_cycle_per_m"]`` (the band the time-domain road has); a road
    with no synthesis level (a measured profile) is linearised on its fitted level and then driven through its own
    Welch PSD (:func:`magspring.spectral.profile_response`). A system whose equivalent linearisation fails (no mean
    gap balances the load) falls back to the tangent linear model (``linearisation`` says which, ``valid`` is
    False).

    Parameters
    ----------
    car : QuarterCar
        The magnetic-spring quarter car [-].
    road : RoadProfile or SampledSignal
        Road profile (driven at ``speed``) or a road already at speed [-].
    speed : float, optional
        Speed (m/s unless ``unit`` says otherwise) [m/s or unit].
    unit : {"m/s", "km/h", "mph"}, optional
        Unit of ``speed`` [-].
    baselines : sequence of str, optional
        Conventional suspensions (:data:`BASELINES`) [-].
    gd0 : float, optional
        ISO 8608 level [m^3] (default: from the profile, fitted if measured).

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`compare` (NaN where only the time domain gives a value; ``_se`` columns NaN), with
        ``valid``, ``exceedance_probability``, ``mean_gap_m``, ``rms_travel_m`` and ``linearisation``;
        ``attrs["method"] == "spectral"``.
    """
    import warnings

    from magspring.errors import PhysicsWarning
    from magspring.metrics.comfort import comfort_band
    from magspring.spectral import linearise, profile_response, road_response
    from magspring.spectral.equivalent import equivalent_linearisation

    if not isinstance(car, QuarterCar):
        raise InputError(f"car must be a QuarterCar, got {type(car).__name__}")
    v, exc, prof, wav, band, synthetic = _spectral_road(road, speed, unit)
    level, level_src = road_level(road, gd0)
    bound = road_bound(gd0=level, speed=v, tyre_stiffness=car.tyre_stiffness)
    measured = prof is not None and not synthetic and gd0 is None
    cars = {"magnetic": car, **baseline_suspensions(car, names=baselines)}
    rows, notes = [], []
    for name, c in cars.items():
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", PhysicsWarning)
            try:
                eq = equivalent_linearisation(c, gd0=level, speed=v, waviness=wav, band=band)
                model, s, how = eq.model, eq.summary(), "equivalent"
            except InputError as err:
                model, eq = linearise(c), None
                s = road_response(model, gd0=level, speed=v, waviness=wav, band=band).summary()
                s.update(valid=False, exceedance_probability=math.nan, mean_gap_m=float(c.equilibrium_gap))
                how = "tangent"
                notes.append(f"{name}: the equivalent linearisation failed ({err}); the tangent linear model at the "
                             f"static point is used and the row is marked not valid")
        notes += [f"{name}: {w.message}" for w in caught if issubclass(w.category, PhysicsWarning)]
        if measured:
            r = profile_response(model, prof, speed=v)
            keep = {k: s[k] for k in ("valid", "exceedance_probability", "mean_gap_m") if k in s}
            s = {**r.summary(), **keep}
        load = s.get("mean_load_power_W", math.nan)
        aw = s.get("a_w_m_s2", math.nan)
        ft = s.get("rms_dynamic_tyre_force_N", math.nan)
        static = float(c.static_tyre_load)
        row = {"suspension": name, "spring": c.describe()["suspension"], "status": "spectral",
               "mean_load_power_W": load, "mean_electrical_power_W": s.get("mean_electrical_power_W", math.nan),
               "mean_dissipated_power_W": s.get("mean_total_dissipation_W", math.nan),
               "mean_total_dissipation_W": s.get("mean_total_dissipation_W", math.nan), "road_bound_W": bound,
               "harvested_share_of_bound": load / bound if load is not None else math.nan, "a_w_m_s2": aw,
               "iso_comfort_band": comfort_band(aw).primary if aw is not None and math.isfinite(aw) else None,
               "rms_dynamic_tyre_force_N": ft, "tyre_load_ratio_rms": ft / static if static > 0 else math.nan,
               **dict.fromkeys(_SPECTRAL_NAN, math.nan), **{f"{k}_se": math.nan for k in _SE_COLUMNS},
               "harvested_share_of_bound_se": math.nan,
               "bound_verdict": bound_verdict(s.get("mean_total_dissipation_W"), None, bound * (1 + 1e-9)),
               "valid": bool(s.get("valid", False)), "exceedance_probability": s.get("exceedance_probability"),
               "mean_gap_m": s.get("mean_gap_m"), "rms_travel_m": s.get("rms_travel_m", math.nan),
               "linearisation": how if not measured else f"{how} (fitted level), driven through the profile's PSD"}
        row["paper_comfort_band"] = None
        rows.append(row)
    df = pd.DataFrame(rows).set_index("suspension")
    df.attrs.update({"method": "spectral", "speed_m_per_s": v, "gd0_m3": level, "gd0_source": level_src,
                     "waviness": wav, "band_cycle_per_m": band, "road": exc.name,
                     "tyre_stiffness_N_per_m": car.tyre_stiffness, "road_bound_W": bound,
                     "bound": "pi^2 k_t Gd(n0) n0^2 V (Zuo & Zhang 2013; ISO 8608 one-sided convention)",
                     "bound_sigmas": BOUND_SIGMAS, "bound_notes": _bound_notes(road),
                     "linearisation": ("equivalent (Gaussian statistical) linearisation on the fitted level, the "
                                       "linear model driven through the profile's Welch PSD" if measured else
                                       "equivalent (Gaussian statistical) linearisation on the ISO 8608 spectrum"),
                     "standard_error": "none: the spectral values carry model error (the Gaussian closure, the "
                                       "linear tyre in permanent contact), not sampling error",
                     "spectral_notes": notes + ([] if band is not None or measured else
                                                ["no synthesis band known: the ISO 8608 spectrum over an unbounded "
                                                 "band (the time-domain road's band may be narrower)"])})
    return df
