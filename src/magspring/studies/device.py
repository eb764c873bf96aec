"""The device as it would be built (issue 17): the paper-n52 magnets, the medium-car coil and guide, and their margins.

:func:`device_study` evaluates the physical model's parts for the magnets the paper and the ``medium-car`` quarter
car use (``paper-n52``: R = h = 0.12 m, L = 0.5 m) at the paper's 400 kg:

* the demagnetisation check (:func:`magspring.physics.demag.demagnetisation`: reverse field along -M over each
  magnet's whole cross-section from the charge model, margin ``1 - H_rev / H_cj(T)``) at the static gap, at the
  bump-stop engagement (the medium-car's ``BumpStop.clearance`` from each face) and at contact, for N52 (the
  paper's grade, B_r 1.45 T nominal) and for one high-H_cj grade (default N38UH, B_r its datasheet minimum, so its
  static gap is lower), at 20 C and at a hot temperature (default 80 C), the static gap taken at that temperature;
* the ride height over -30..80 C (:func:`magspring.physics.demag.ride_height`);
* the stray field on the axis and radially (:func:`magspring.physics.demag.stray_field`) beside the 0.5 mT
  guidance for implanted cardiac devices;
* the lateral and tilt stiffness at the static gap (:func:`magspring.physics.guide.lateral_stiffness`,
  :func:`~magspring.physics.guide.tilt_stiffness`) and the default guide's side load and kinetic friction
  (:data:`magspring.physics.guide.DEFAULT_GUIDE`);
* the medium-car winding (:data:`magspring.presets.MEDIUM_CAR_WINDING`): turns, resistance, inductance, copper mass
  and ``K_t(y)`` about the static gap; for the high-H_cj grade the same coil re-centred on its static gap;
* one short ``medium-car`` road run (ISO 8608 class C by default, :func:`magspring.simulate`) whose summary gives
  the worst demagnetisation margin reached, the coil current density and temperature rise and the friction loss
  beside the load power (:mod:`magspring.solve.device_summary`).

Every number is computed here; the choices are in the dataset's ``choices`` attr (JSON).
"""

from __future__ import annotations

import json
from dataclasses import replace
from typing import Any

import numpy as np
import xarray as xr

from magspring.errors import InputError
from magspring.physics.demag import MAGNET_NAMES, PACEMAKER_LIMIT, demagnetisation, ride_height, stray_field
from magspring.physics.eddy import ConductiveTube
from magspring.physics.guide import DEFAULT_GUIDE, lateral_stiffness, tilt_stiffness
from magspring.physics.materials import get_grade
from magspring.studies.paper_common import _attrs, _var

__all__ = ["POINTS", "device_study"]

POINTS: tuple[str, ...] = ("static", "stop_bottom", "stop_top", "contact_bottom", "contact_top")
"""Where the demagnetisation check is made: the static gap, the bump-stop engagement at each end, contact."""

_ROAD_KEYS: dict[str, tuple[str, str, str]] = {
    # dataset variable: (summary key, units, long name)
    "road_demag_margin_min": ("demag_margin_min", "1", "worst demagnetisation margin reached on the road"),
    "road_demag_reverse_field": ("demag_reverse_field_A_per_m", "A/m", "reverse field at the worst gap reached"),
    "road_demag_worst_gap": ("demag_worst_gap_m", "m", "gap of the worst demagnetisation margin reached"),
    "road_min_gap": ("min_gap_m", "m", "smallest gap reached"),
    "road_max_gap": ("max_gap_m", "m", "largest gap reached"),
    "road_coil_current_rms": ("coil_current_rms_A", "A", "coil RMS current"),
    "road_coil_current_density": ("coil_current_density_A_per_mm2", "A/mm^2", "coil RMS current density"),
    "road_coil_loss": ("coil_loss_W", "W", "copper loss I_rms^2 R_coil"),
    "road_coil_temperature_rise": ("coil_temperature_rise_K", "K", "steady coil temperature rise"),
    "road_friction_power": ("mean_friction_power_W", "W", "mean guide friction dissipation"),
    "road_eddy_power": ("mean_eddy_power_W", "W", "mean eddy-current dissipation"),
    "road_load_power": ("mean_load_power_W", "W", "mean power into the load resistor i^2 R_L"),
    "road_a_w": ("a_w_m_s2", "m/s^2", "ISO 2631-1 a_w of the body"),
}


def _grade_spring(base, grade: str):
    """The base spring with ``grade``'s magnets: N52 keeps the paper's nominal B_r, any other its datasheet minimum."""
    if grade == base.grade:
        return base
    return replace(base, grade=grade, remanence=get_grade(grade).br, fixed_remanence=None)


def _pick(k: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``a[..., k]`` along the last (magnet) axis."""
    return np.take_along_axis(a, k[..., None], axis=-1)[..., 0]


def _demag_block(spring, mass: float, temperatures, clearance: float) -> dict[str, np.ndarray]:
    nt, npt = len(temperatures), len(POINTS)
    out = {k: np.full((nt, npt, 3), np.nan) for k in ("h_rev", "margin", "r_peak", "z_peak")}
    out["gap"] = np.full((nt, npt), np.nan)
    out["hcj"] = np.full(nt, np.nan)
    travel = float(spring.travel)
    for j, t in enumerate(temperatures):
        hot = replace(spring, temperature=float(t))
        gaps = np.array([hot.equilibrium(mass), clearance, travel - clearance, 0.0, travel])
        rep = demagnetisation(hot, gaps)
        out["gap"][j] = rep.y
        out["hcj"][j] = rep.hcj
        for k in ("h_rev", "margin", "r_peak", "z_peak"):
            out[k][j] = getattr(rep, k)
    return out


def device_study(*, mass: float = 400.0, survivor: str = "N38UH", temperatures=(20.0, 80.0),
                 ride_temperatures=tuple(range(-30, 81, 10)), stray_distances=(0.5, 1.0), kt_span: float = 0.06,
                 kt_points: int = 13, road_class: str = "C", speed: float = 50.0, duration: float = 8.0,
                 settle: float = 1.0, seed: int = 1) -> xr.Dataset:
    """The device as built: demagnetisation, ride height, stray field, guide, coil and a short road run.

    Parameters
    ----------
    mass : float, optional
        Supported (sprung) mass [kg] (default the paper's 400 kg on one corner).
    survivor : str, optional
        The high-H_cj grade compared with N52 [-] (default ``"N38UH"``; B_r its datasheet minimum).
    temperatures : sequence of float, optional
        Magnet temperatures of the demagnetisation check [C] (default 20 and 80 C).
    ride_temperatures : sequence of float, optional
        Magnet temperatures of the ride-height table [C] (default -30..80 C every 10 C).
    stray_distances : sequence of float, optional
        Distances of the stray field from the stack's surface [m] (default 0.5 and 1 m).
    kt_span : float, optional
        Half-range of ``K_t(y)`` about the static gap [m] (default 0.06).
    kt_points : int, optional
        Points of the ``K_t(y)`` table, >= 2 [-].
    road_class : str, optional
        ISO 8608 class of the road run [-] (default ``"C"``).
    speed : float, optional
        Speed of the road run [km/h].
    duration : float, optional
        Duration of the road run [s] (its first ``settle`` seconds are not averaged).
    settle : float, optional
        Settling time left out of the averages [s].
    seed : int, optional
        Seed of the random-phase road [-].

    Returns
    -------
    xarray.Dataset
        Over ``grade`` (N52, ``survivor``), ``temperature`` [C], ``point`` (:data:`POINTS`), ``magnet``:
        ``gap`` [m], ``h_rev`` [A/m], ``margin`` [-], ``r_peak``/``z_peak`` [m], ``worst_margin`` [-],
        ``worst_magnet``, ``hcj`` [A/m]; ``ride_height`` [m] over (grade, ride_temperature); ``stray_field`` [T]
        over (direction, distance); ``k_t`` [N/A] over ``kt_gap`` [m]; scalars for the guide, the coil, the
        survivor's re-centred coil and the road run (``road_*``). Attrs: study metadata, ``choices`` (JSON),
        ``road_status`` and ``road_flags`` (JSON).
    """
    from magspring.excitation.roads import iso8608_profile
    from magspring.presets import MEDIUM_CAR_WINDING, get_preset
    from magspring.solve.api import simulate
    from magspring.studies.paper_common import quarter_car

    if not isinstance(kt_points, int | np.integer) or kt_points < 2:
        raise InputError(f"kt_points must be an integer >= 2 [-], got {kt_points!r}")
    if duration <= settle:
        raise InputError(f"duration ({duration!r} s) must exceed settle ({settle!r} s): nothing would be averaged")
    base = get_preset("paper-n52").spring
    grades = (base.grade, str(survivor))
    if grades[0] == grades[1]:
        raise InputError(f"survivor must differ from the paper's grade {base.grade!r}; try 'N38UH' or 'N35EH'")
    springs = [_grade_spring(base, g) for g in grades]
    temps = [float(t) for t in temperatures]
    car = quarter_car()
    clearance = float(car.bump_stop.clearance)
    blocks = [_demag_block(s, float(mass), temps, clearance) for s in springs]
    demag = {k: np.stack([b[k] for b in blocks]) for k in blocks[0]}
    k_worst = np.argmin(demag["margin"], axis=-1)
    worst_magnet = np.asarray(MAGNET_NAMES)[k_worst]

    rt = [float(t) for t in ride_temperatures]
    ride = np.vstack([ride_height(s, [float(mass)], rt)[0] for s in springs])
    y0 = base.equilibrium(float(mass))
    sf = stray_field(base, y0, stray_distances)
    k_lat, k_tilt = float(lateral_stiffness(base, y0)), float(tilt_stiffness(base, y0))
    side, fric = float(DEFAULT_GUIDE.side_load(base, y0)), float(DEFAULT_GUIDE.friction_force(base, y0))

    w = MEDIUM_CAR_WINDING
    kt_gap = y0 + np.linspace(-kt_span, kt_span, int(kt_points))
    kt = w.coupling(base, kt_gap)
    kt0 = float(np.ravel(w.coupling(base, y0))[0])
    y0_s = springs[1].equilibrium(float(mass))
    w_s = replace(w, centre=y0_s + 0.5 * float(springs[1].thickness))
    kt_s = float(np.ravel(w_s.coupling(springs[1], y0_s))[0])
    # a conductive former beside the coil's electrical damping: a continuous 2 mm 6061-T6 tube 1 mm outside the
    # moving magnet over the whole stack (what a slit or non-conductive former avoids)
    tube = ConductiveTube(inner_radius=float(base.radius) + 1e-3, thickness=2e-3,
                          bottom=-float(base.thickness), top=float(base.travel) + 2.0 * float(base.thickness))
    c_eddy0 = float(np.ravel(tube.damping(base, y0))[0])
    c_e0 = kt0 ** 2 / (float(car.coil.r_coil) + float(car.coil.r_load))

    v = float(speed) / 3.6
    prof = iso8608_profile(road_class, length=v * float(duration) + 20.0, dx=0.05, seed=int(seed))
    run = simulate(car, prof.at_speed(v, unit="m/s"), float(duration), settle=float(settle))
    summ = run.summary

    dims4, dims3 = ("grade", "temperature", "point", "magnet"), ("grade", "temperature", "point")
    data: dict[str, Any] = {
        "ride_height": _var(ride, ("grade", "ride_temperature"), "m", f"static gap at {mass:g} kg"),
        "k_t": _var(kt, ("kt_gap",), "N/A", "K_t(y) of the medium-car winding"),
        "stray_field": _var(np.vstack([sf.axial, sf.radial]), ("direction", "distance"), "T",
                            "|B| of the stack at the static gap"),
        "worst_margin": _var(_pick(k_worst, demag["margin"]), dims3, "1", "smallest margin of the three magnets"),
        "worst_h_rev": _var(_pick(k_worst, demag["h_rev"]), dims3, "A/m", "reverse field in the worst magnet"),
        "gap": _var(demag["gap"], dims3, "m", "gap of the check (static gap at that temperature)"),
        "h_rev": _var(demag["h_rev"], dims4, "A/m", "largest reverse field along -M in the magnet"),
        "margin": _var(demag["margin"], dims4, "1", "demagnetisation margin 1 - H_rev / H_cj(T)"),
        "r_peak": _var(demag["r_peak"], dims4, "m", "radius of the largest reverse field"),
        "z_peak": _var(demag["z_peak"], dims4, "m", "axial position (frame) of the largest reverse field"),
        "worst_r": _var(_pick(k_worst, demag["r_peak"]), dims3, "m", "radius of the reverse field in the worst magnet"),
        "worst_magnet": (dims3, worst_magnet.astype(str), {"long_name": "magnet with the smallest margin"}),
        "hcj": _var(demag["hcj"], ("grade", "temperature"), "A/m", "intrinsic coercivity H_cj(T), datasheet min"),
        "h_rev_over_hcj": _var(_pick(k_worst, demag["h_rev"]) / demag["hcj"][..., None], dims3, "1",
                               "worst reverse field over H_cj(T)"),
        "remanence": _var([s.remanence for s in springs], ("grade",), "T", "B_r at 20 C used by the force laws"),
        "static_gap": _var(y0, (), "m", f"static gap of paper-n52 (N52, 20 C) at {mass:g} kg"),
        "c_eddy_tube": _var(c_eddy0, (), "N s/m", "eddy damping of a continuous 2 mm 6061-T6 former at the static gap"),
        "c_e_static": _var(c_e0, (), "N s/m", "the coil's electrical damping K_t(y0)^2 / (R_c + R_L)"),
        "survivor_static_gap": _var(y0_s, (), "m", f"static gap with {survivor} magnets (20 C)"),
        "lateral_stiffness": _var(k_lat, (), "N/m", "lateral stiffness at the static gap (Earnshaw: < 0)"),
        "tilt_stiffness": _var(k_tilt, (), "N m/rad", "tilt stiffness at the static gap"),
        "guide_side_load": _var(side, (), "N", "default guide's side load at the static gap"),
        "guide_friction": _var(fric, (), "N", "default guide's kinetic friction at the static gap"),
        "coil_turns": _var(w.turns, (), "1", "turns of the medium-car winding"),
        "coil_resistance": _var(w.resistance, (), "ohm", "winding resistance at 20 C"),
        "coil_inductance": _var(w.inductance, (), "H", "winding self-inductance"),
        "coil_copper_mass": _var(w.copper_mass, (), "kg", "copper mass"),
        "k_t_static": _var(kt0, (), "N/A", "K_t at the static gap"),
        "survivor_k_t_static": _var(kt_s, (), "N/A", f"K_t with {survivor} magnets, coil centred on their static gap"),
        "pacemaker_limit": _var(PACEMAKER_LIMIT, (), "T", "0.5 mT guidance for implanted cardiac devices"),
    }
    for name, (key, units, long_name) in _ROAD_KEYS.items():
        val = summ.get(key)
        data[name] = _var(np.nan if val is None else float(val), (), units, long_name)
    coords = {"grade": list(grades), "temperature": temps, "point": list(POINTS), "magnet": list(MAGNET_NAMES),
              "ride_temperature": rt, "direction": ["axial", "radial"], "distance": np.asarray(sf.distances),
              "kt_gap": kt_gap}
    choices = {
        "magnets": "paper-n52 preset (R = h = 0.12 m, L = 0.5 m), N52 at the paper's nominal B_r 1.45 T",
        "survivor": f"{survivor}: B_r its datasheet minimum {get_grade(survivor).br:g} T (so a lower static gap)",
        "static_gap_hot": "the static gap at each temperature (the body sinks as B_r falls)",
        "stops": f"the medium-car bump stops engage {clearance:g} m from each magnet face",
        "demagnetisation": "magspring.physics.demag.demagnetisation (whole face, rigid magnets, H_cj datasheet min)",
        "guide": "magspring.physics.guide.DEFAULT_GUIDE: " + DEFAULT_GUIDE.source,
        "coil": "magspring.presets.MEDIUM_CAR_WINDING (two counter-wound sections)",
        "survivor_coil": "the same winding re-centred on the survivor's static gap (centre = y0 + h/2)",
        "road": f"ISO 8608 class {road_class} random-phase profile (seed {int(seed)}, dx 0.05 m) at {speed:g} km/h, "
                f"{duration:g} s with {settle:g} s settling, medium-car quarter car at 20 C",
    }
    attrs = _attrs("device", "The device as built", "issue 17, physical model", choices,
                   mass_kg=float(mass), survivor=str(survivor), road_class=str(road_class), speed_kmh=float(speed),
                   road_duration_s=float(duration), road_status=str(run.status),
                   road_flags=json.dumps(list(run.flags)), bump_stop_clearance_m=clearance,
                   guide_clearance_m=float(DEFAULT_GUIDE.clearance), guide_span_m=float(DEFAULT_GUIDE.span),
                   guide_mu_kinetic=float(DEFAULT_GUIDE.mu_kinetic))
    # temperature last: the generic figure of a study draws each variable against its last axis
    return xr.Dataset(data, coords=coords, attrs=attrs).transpose("grade", "point", "magnet", "temperature", ...)
