"""Design a magnetic-spring suspension: size the magnets, optimise the harvester on roads, show the trade-off.

The question is "which design should I build" for a corner mass, a magnet grade, a road and a speed range. Three
tools answer it, each a plain function:

* :func:`feasibility` - the family of three-magnet geometries (radius R, thickness h, travel L; the two fixed
  magnets equal to the moving one) that carry the corner with a load margin, with room to move either way, in a
  natural-frequency band and within a size and magnet-mass budget. It uses the exact (surface-charge) force law,
  vectorised over a grid (:func:`spring_statics`), and when nothing is feasible it names the binding constraint and
  computes the nearest miss ("needs L >= 0.84 m", "f_n >= 1.70 Hz at the budget").
* :func:`optimise_design` - maximises the speed-weighted mean harvested (load) power on one seeded road record
  under ride comfort (ISO 2631-1 a_w), travel (no bump-stop contact, with margin), road holding (dynamic tyre load
  RMS over static) and the magnet budget. Variables: R, h, L, the coil constant K_t, the load resistance R_L and
  the mechanical damping c_m. The optimiser is :func:`scipy.optimize.differential_evolution` (seeded, constraints
  by :class:`scipy.optimize.NonlinearConstraint`, whole generations through :func:`magspring.solve.batch.run_batch`).
* the trade-off (:attr:`DesignResult.pareto`, :func:`plot_tradeoff`) - the power vs a_w front of every design
  evaluated, with conventional baselines and the physical road bound of Zuo & Zhang (2013)
  (:func:`magspring.metrics.bound.road_bound`) on the same plot.

Modelling choices (also in every result's metadata)
----------------------------------------------------
* The corner mass is the sprung mass *including the moving magnet* (as :class:`~magspring.QuarterCar`).
* Natural frequency: the tangent one of the spring alone, ``sqrt(k(y0)/m) / 2 pi`` (the tyre in series lowers the
  ride frequency slightly; :attr:`DesignResult.statics` gives both).
* Load margin: the spring's largest load (at bottom contact) is at least ``load_margin`` times the weight.
* Speeds and weights: the weights are shares of driving time. The objective is the time-average load power
  ``sum_i w_i P_i``; comfort is the energy-equivalent a_w of the whole exposure, ``sqrt(sum_i w_i a_w,i^2)``
  (ISO 2631-1, periods of different magnitude combined by their r.m.s.), or the worst speed (``aw_measure``).
* Coil: by default the coil keeps the motor constant ``K_t^2 / R_c`` of the reference coil (75 N/A, 2 ohm:
  2812.5 N s/m), so more turns (larger K_t) also mean more resistance, ``R_c = K_t^2 / motor_constant``; with
  ``motor_constant=None`` the coil resistance is fixed at ``r_coil`` and K_t is limited only by its bounds.
* Geometry is optimised to whole millimetres (manufacturable sizes; it also lets the spring tables be reused).
"""

from __future__ import annotations

import inspect
import math
import os
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from magspring._validate import check_choice, check_nonnegative, check_positive
from magspring.constants import MU_0, NDFEB_DENSITY, G, remanence_of
from magspring.errors import InputError, PhysicsError, PhysicsWarning

__all__ = [
    "CONSTRAINTS",
    "DesignBounds",
    "DesignResult",
    "FeasibilityReport",
    "feasibility",
    "optimise_design",
    "pareto_front",
    "plot_tradeoff",
    "spring_statics",
]

REFERENCE_MOTOR_CONSTANT: float = 75.0**2 / 2.0
"""Motor constant ``K_t^2 / R_c`` of the medium-car coil (75 N/A, 2 ohm) [N s/m], the default coil technology."""

CONSTRAINTS: dict[str, str] = {
    "load_margin": "largest static load of the spring / corner weight >= load_margin [-]",
    "magnet_mass": "NdFeB mass of the three magnets <= max_magnet_mass [kg]",
    "frequency_min": "spring natural frequency >= frequency band minimum [Hz]",
    "frequency_max": "spring natural frequency <= frequency band maximum [Hz]",
    "comfort": "ISO 2631-1 a_w of the body <= max_aw [m/s^2]",
    "travel": "smallest distance of the moving magnet to a magnet face >= bump-stop clearance + travel_margin [m] "
              "(the stops are never touched)",
    "road_holding": "RMS dynamic tyre load / static tyre load <= max_tyre_ratio at every speed [-]",
}
"""Optimisation constraints, by name, with their definitions."""


# ======================================================================================================================
# vectorised statics of the three-magnet spring (equal magnets, exact force law)
# ======================================================================================================================
def _g1(z: np.ndarray, derivative: bool) -> np.ndarray:
    """``G_1(z)`` (or ``dG_1/dz``) of two unit disks (:func:`magspring.physics.magnets.pair_charge_integral`)."""
    from magspring.physics.magnets import pair_charge_integral, pair_charge_integral_derivative

    fn = pair_charge_integral_derivative if derivative else pair_charge_integral
    return fn(z, 1.0)


def _pair(g: np.ndarray, a: np.ndarray, h: np.ndarray, br: float, derivative: bool = False) -> np.ndarray:
    """Exact pair force [N] (or dF/dg [N/m]) of two equal coaxial magnets at gap g: the scaling
    ``G_a(z) = a^2 G_1(z/a)`` of :mod:`magspring.physics.magnets` makes one universal function serve every radius."""
    z = np.stack([g, g + h, g + 2.0 * h]) / a
    v = _g1(z.ravel(), derivative).reshape(z.shape)
    comb = v[0] - 2.0 * v[1] + v[2]
    return (br * br / MU_0) * (a if derivative else a * a) * comb


def spring_statics(mass: float, radius, thickness, travel, *, remanence: float = 1.45,
                   g: float = G) -> dict[str, np.ndarray]:
    """Statics of three-magnet springs (fixed magnets equal to the moving one, exact force law), vectorised.

    The same numbers as :class:`magspring.physics.spring.MagneticSpring` (``max_load``, ``equilibrium``,
    ``stiffness``, ``natural_frequency``; tested to 1e-9), for a whole grid of geometries at once: safeguarded
    Newton on ``F_pair(y) - F_pair(L - y) = m g`` with the exact pair force.

    Parameters
    ----------
    mass : float
        Supported (sprung) mass, moving magnet included [kg].
    radius, thickness, travel : array_like
        Magnet radius R [m], magnet thickness h [m] and travel L [m] (broadcast together).
    remanence : float, optional
        Remanence B_r of the three magnets [T].
    g : float, optional
        Gravitational acceleration [m/s^2].

    Returns
    -------
    dict of numpy.ndarray
        ``max_load_N`` (the net force at bottom contact), ``static_gap_m`` (y0; NaN where the spring cannot carry
        the mass), ``stiffness_N_per_m`` (tangent, at y0), ``natural_frequency_Hz``, ``magnet_volume_m3`` and
        ``magnet_mass_kg`` (three magnets, 7500 kg/m^3), ``moving_magnet_mass_kg``; all of the broadcast shape.
    """
    m = check_positive("mass", mass, "[kg]")
    br = check_positive("remanence", remanence, "[T]")
    gv = check_positive("g", g, "[m/s^2]")
    arrs = []
    for name, v in (("radius", radius), ("thickness", thickness), ("travel", travel)):
        a = np.asarray(v, dtype=float)
        if not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise InputError(f"{name} must be finite and > 0 [m] everywhere")
        arrs.append(a)
    R, h, L = np.broadcast_arrays(*arrs)
    shape = R.shape
    R, h, L = R.ravel().copy(), h.ravel().copy(), L.ravel().copy()
    w = m * gv
    fmax = _pair(np.zeros_like(R), R, h, br) - _pair(L, R, h, br)
    y0 = np.full(R.size, np.nan)
    k = np.full(R.size, np.nan)
    idx = np.flatnonzero(fmax > w)
    if idx.size:
        a, hh, LL = R[idx], h[idx], L[idx]
        lo, hi = np.zeros(idx.size), LL.copy()
        yy = 0.5 * LL
        act = np.arange(idx.size)
        for _ in range(200):
            ya, aa, ha, La = yy[act], a[act], hh[act], LL[act]
            r = _pair(ya, aa, ha, br) - _pair(La - ya, aa, ha, br) - w
            dr = _pair(ya, aa, ha, br, True) + _pair(La - ya, aa, ha, br, True)
            pos = r > 0.0  # the net force falls with y (equal radii): the root is above ya
            lo[act] = np.where(pos, ya, lo[act])
            hi[act] = np.where(pos, hi[act], ya)
            with np.errstate(divide="ignore", invalid="ignore"):
                yn = ya - r / dr
            bad = ~np.isfinite(yn) | (yn <= lo[act]) | (yn >= hi[act])
            yn = np.where(bad, 0.5 * (lo[act] + hi[act]), yn)
            done = (np.abs(yn - ya) <= 1e-13 * La) | (r == 0.0)
            yy[act] = yn
            act = act[~done]
            if act.size == 0:
                break
        y0[idx] = yy
        k[idx] = -(_pair(yy, a, hh, br, True) + _pair(LL - yy, a, hh, br, True))
    vol = 3.0 * np.pi * R * R * h
    out = {
        "max_load_N": fmax,
        "static_gap_m": y0,
        "stiffness_N_per_m": k,
        "natural_frequency_Hz": np.sqrt(k / m) / (2.0 * np.pi),
        "magnet_volume_m3": vol,
        "magnet_mass_kg": vol * NDFEB_DENSITY,
        "moving_magnet_mass_kg": vol / 3.0 * NDFEB_DENSITY,
    }
    return {key: v.reshape(shape) for key, v in out.items()}


# ======================================================================================================================
# feasibility
# ======================================================================================================================
def _resolve_remanence(grade: str | None, remanence: float | None) -> tuple[float, str | None]:
    if remanence is not None:
        if grade is not None and not math.isclose(remanence_of(grade), float(remanence)):
            raise InputError(f"give either grade ({grade!r}, B_r = {remanence_of(grade)} T) or remanence "
                             f"({remanence!r} T), not both")
        return check_positive("remanence", remanence, "[T]"), grade
    gname = "N52" if grade is None else str(grade).strip().upper()
    return remanence_of(gname), gname


def _band(frequency) -> tuple[float, float]:
    """(f_min, f_max) [Hz] from a float (upper limit) or a pair."""
    if frequency is None:
        return 0.0, math.inf
    if isinstance(frequency, (int, float, np.floating, np.integer)) and not isinstance(frequency, bool):
        return 0.0, check_positive("frequency", frequency, "[Hz]")
    try:
        lo, hi = (float(v) for v in frequency)
    except (TypeError, ValueError):
        raise InputError(f"frequency must be an upper limit [Hz] or a band (f_min, f_max) [Hz], got {frequency!r}") \
            from None
    check_nonnegative("frequency band minimum", lo, "[Hz]")
    check_positive("frequency band maximum", hi, "[Hz]")
    if not lo < hi:
        raise InputError(f"frequency band must be increasing (f_min < f_max) [Hz], got {frequency!r}")
    return lo, hi


def _checks(st: dict[str, np.ndarray], L: np.ndarray, *, weight: float, load_margin: float, min_stroke: float,
            band: tuple[float, float], max_magnet_mass: float) -> dict[str, np.ndarray]:
    y0 = st["static_gap_m"]
    fn = st["natural_frequency_Hz"]
    with np.errstate(invalid="ignore"):
        out = {
            "load margin": st["max_load_N"] >= load_margin * weight,
            "stroke": (y0 >= min_stroke) & (L - y0 >= min_stroke),
            "frequency (max)": fn <= band[1],
            "frequency (min)": fn >= band[0],
            "magnet mass": st["magnet_mass_kg"] <= max_magnet_mass,
        }
    carried = np.isfinite(y0)
    return {k: v & carried if k != "load margin" else v for k, v in out.items()}


def _all(checks: dict[str, np.ndarray], skip: str | None = None) -> np.ndarray:
    out = None
    for k, v in checks.items():
        if k == skip:
            continue
        out = v.copy() if out is None else out & v
    return out


@dataclass(frozen=True)
class FeasibilityReport:
    """Which magnet geometries carry a corner in a frequency band within a budget (:func:`feasibility`).

    Attributes
    ----------
    mass : float
        Corner (sprung) mass, moving magnet included [kg].
    remanence : float
        Remanence of the magnets [T].
    grade : str or None
        Magnet grade [-].
    frequency_band : (float, float)
        Natural-frequency band [Hz].
    load_margin : float
        Required ratio of the largest load to the weight [-].
    min_stroke : float
        Required distance from the static gap to each magnet face [m].
    budget : dict
        Size and mass limits [-] (SI units in the keys): ``max_radius_m``, ``max_thickness_m``, ``max_travel_m``,
        ``max_magnet_mass_kg`` (None = no limit).
    grid : xarray.Dataset
        Every geometry of the search grid [-] (dims radius, thickness, travel; units in each variable's
        attributes) with its statics and each check.
    family : pandas.DataFrame
        The feasible geometries, lightest first: R, h, L [m], static gap [m], strokes [m], natural frequency [Hz],
        stiffness [N/m], largest load [N] and its margin [-], magnet mass [kg] and NdFeB volume [m^3] (the cost
        proxy), stack height [m].
    binding : tuple of str
        [-] When nothing is feasible: the constraints each of which, relaxed alone, makes a design feasible.
    nearest : dict
        The nearest misses, computed [SI units in the keys]: lowest/highest natural frequency reachable, largest
        load carried, the radius, thickness or travel needed, the magnet mass needed.
    message : str
        [-] A sentence for the user (the lightest design, or why nothing is feasible and what it would take).
    """

    mass: float
    remanence: float
    grade: str | None
    frequency_band: tuple[float, float]
    load_margin: float
    min_stroke: float
    budget: dict[str, Any]
    grid: Any
    family: pd.DataFrame
    binding: tuple[str, ...]
    nearest: dict[str, Any]
    message: str

    @property
    def feasible(self) -> bool:
        """True if at least one geometry meets every constraint [-]."""
        return len(self.family) > 0

    @property
    def lightest(self) -> dict[str, float] | None:
        """The feasible geometry with the least magnet mass (a row of :attr:`family`), or None."""
        return None if self.family.empty else {k: float(v) for k, v in self.family.iloc[0].items()}

    def require_feasible(self) -> FeasibilityReport:
        """Return self, or raise :class:`~magspring.errors.PhysicsError` with :attr:`message` if nothing is feasible."""
        if not self.feasible:
            raise PhysicsError(self.message)
        return self

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no grid): the request, feasibility, the lightest design, binding, nearest, message."""
        return {
            "mass_kg": self.mass, "remanence_T": self.remanence, "grade": self.grade,
            "frequency_band_Hz": list(self.frequency_band), "load_margin": self.load_margin,
            "min_stroke_m": self.min_stroke, "budget": dict(self.budget), "feasible": self.feasible,
            "feasible_count": len(self.family), "lightest": self.lightest, "binding": list(self.binding),
            "nearest": dict(self.nearest), "message": self.message,
        }


def _fmt_band(band: tuple[float, float]) -> str:
    lo, hi = band
    if lo <= 0 and math.isinf(hi):
        return "any natural frequency"
    if lo <= 0:
        return f"f_n <= {hi:g} Hz"
    if math.isinf(hi):
        return f"f_n >= {lo:g} Hz"
    return f"{lo:g} <= f_n <= {hi:g} Hz"


def feasibility(
    mass: float,
    *,
    frequency: float | tuple[float, float] | None = (1.0, 2.0),
    grade: str | None = None,
    remanence: float | None = None,
    load_margin: float = 1.5,
    min_stroke: float = 0.05,
    max_radius: float = 0.15,
    max_thickness: float = 0.15,
    max_travel: float = 0.6,
    max_magnet_mass: float | None = None,
    min_radius: float = 0.02,
    min_thickness: float = 0.01,
    min_travel: float = 0.05,
    points: int = 24,
    search_factor: float = 4.0,
    g: float = G,
) -> FeasibilityReport:
    """The magnet geometries that carry ``mass`` in a natural-frequency band within a size and mass budget.

    A grid of ``points^3`` geometries (R, h, L) is solved at once with the exact force law
    (:func:`spring_statics`). A geometry is feasible if the spring carries the corner with ``load_margin``, the
    static gap leaves ``min_stroke`` to both magnet faces, the natural frequency is in the band and the magnets
    weigh at most ``max_magnet_mass``. When none is, each constraint is relaxed alone to find the binding ones:
    the physical checks on the same grid, the size limits on a grid extended to ``search_factor`` times the limit
    (then refined by bisection to 0.1 mm), and the report says what it would take.

    Parameters
    ----------
    mass : float
        Corner (sprung) mass carried by the spring, moving magnet included [kg].
    frequency : float or (float, float) or None, optional
        Natural-frequency band [Hz]: a pair (f_min, f_max), a float (upper limit only), or None (any).
        Default (1, 2) Hz, car-like.
    grade : str, optional
        Magnet grade, e.g. "N52" (default N52, B_r = 1.45 T) [-].
    remanence : float, optional
        Remanence B_r [T] (instead of ``grade``).
    load_margin : float, optional
        Required ratio of the spring's largest load (at bottom contact) to the corner weight [-] (default 1.5).
    min_stroke : float, optional
        Required distance from the static gap to each magnet face [m] (default 0.05 m).
    max_radius, max_thickness, max_travel : float, optional
        Size budget: radius [m], thickness [m] and travel [m] (defaults 0.15 m, 0.15 m, 0.6 m).
    max_magnet_mass : float, optional
        Budget of NdFeB mass for the three magnets [kg] (default: no limit).
    min_radius, min_thickness, min_travel : float, optional
        Lower ends of the search grid [m].
    points : int, optional
        Grid points per dimension [-] (default 24: 13,824 geometries, ~0.1 s).
    search_factor : float, optional
        How far beyond a size limit to look for the size needed [-] (default 4).
    g : float, optional
        Gravitational acceleration [m/s^2].

    Returns
    -------
    FeasibilityReport

    Examples
    --------
    >>> rep = feasibility(400.0, frequency=2.0, points=12)
    >>> rep.feasible
    True
    """
    import xarray as xr

    m = check_positive("mass", mass, "[kg]")
    br, gname = _resolve_remanence(grade, remanence)
    band = _band(frequency)
    lm = check_positive("load_margin", load_margin, "[-]")
    if lm < 1.0:
        raise InputError(f"load_margin must be >= 1 [-] (a spring must at least carry its load), got {lm!r}")
    stroke = check_nonnegative("min_stroke", min_stroke, "[m]")
    lims = {}
    for name, lo, hi in (("radius", min_radius, max_radius), ("thickness", min_thickness, max_thickness),
                         ("travel", min_travel, max_travel)):
        a = check_positive(f"min_{name}", lo, "[m]")
        b = check_positive(f"max_{name}", hi, "[m]")
        if not a < b:
            raise InputError(f"min_{name} ({a} m) must be below max_{name} ({b} m)")
        lims[name] = (a, b)
    mmax = math.inf if max_magnet_mass is None else check_positive("max_magnet_mass", max_magnet_mass, "[kg]")
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 3:
        raise InputError(f"points must be an integer >= 3, got {points!r}")
    sf = check_positive("search_factor", search_factor, "[-]")
    if sf <= 1.0:
        raise InputError(f"search_factor must be > 1, got {sf!r}")
    gv = check_positive("g", g, "[m/s^2]")
    w = m * gv
    axes = {k: np.linspace(a, b, int(points)) for k, (a, b) in lims.items()}
    kw = dict(weight=w, load_margin=lm, min_stroke=stroke, band=band, max_magnet_mass=mmax)

    def evaluate(ax: dict[str, np.ndarray]):
        RR, HH, LL = np.meshgrid(ax["radius"], ax["thickness"], ax["travel"], indexing="ij")
        st = spring_statics(m, RR, HH, LL, remanence=br, g=gv)
        return RR, HH, LL, st, _checks(st, LL, **kw)

    RR, HH, LL, st, checks = evaluate(axes)
    ok = _all(checks)
    budget = {"max_radius_m": lims["radius"][1], "max_thickness_m": lims["thickness"][1],
              "max_travel_m": lims["travel"][1], "max_magnet_mass_kg": None if math.isinf(mmax) else mmax}
    coords = {"radius": ("radius", axes["radius"], {"units": "m"}),
              "thickness": ("thickness", axes["thickness"], {"units": "m"}),
              "travel": ("travel", axes["travel"], {"units": "m"})}
    dims = ("radius", "thickness", "travel")
    units = {"max_load_N": "N", "static_gap_m": "m", "stiffness_N_per_m": "N/m", "natural_frequency_Hz": "Hz",
             "magnet_volume_m3": "m^3", "magnet_mass_kg": "kg", "moving_magnet_mass_kg": "kg"}
    data = {k: (dims, v, {"units": units[k]}) for k, v in st.items()}
    for name, v in checks.items():
        data["ok_" + name.replace(" ", "_").replace("(", "").replace(")", "")] = (dims, v.astype(np.int8), {})
    data["feasible"] = (dims, ok.astype(np.int8), {"long_name": "meets every constraint"})
    grid = xr.Dataset(data, coords=coords, attrs={
        "mass_kg": m, "remanence_T": br, "grade": gname or "", "load_margin": lm, "min_stroke_m": stroke,
        "frequency_band_Hz": [band[0], band[1] if math.isfinite(band[1]) else -1.0],
        "force_law": "exact (surface-charge), fixed magnets equal to the moving one",
        "natural_frequency": "tangent, sqrt(k(y0)/m)/(2 pi), spring alone",
    })
    family = _family(RR, HH, LL, st, ok, w)
    req = (f"{m:g} kg at {_fmt_band(band)} with load margin {lm:g} and {stroke * 1e3:g} mm stroke each way "
           f"({gname + ', ' if gname else ''}B_r = {br:g} T)")
    bud = (f"R <= {lims['radius'][1]:g} m, h <= {lims['thickness'][1]:g} m, L <= {lims['travel'][1]:g} m"
           + (f", magnets <= {mmax:g} kg" if math.isfinite(mmax) else ""))
    if not family.empty:
        b = family.iloc[0]
        msg = (f"{len(family)} of {ok.size} geometries carry {req} within the budget ({bud}); the lightest: "
               f"R = {b.radius_m:.3f} m, h = {b.thickness_m:.3f} m, L = {b.travel_m:.3f} m, y0 = "
               f"{b.static_gap_m:.3f} m, f_n = {b.natural_frequency_Hz:.2f} Hz, {b.magnet_mass_kg:.1f} kg of NdFeB "
               f"({b.magnet_volume_m3 * 1e3:.2f} L)")
        return FeasibilityReport(m, br, gname, band, lm, stroke, budget, grid, family, (), {}, msg)

    # ---- nothing feasible: relax each constraint alone --------------------------------------------------------
    nearest: dict[str, Any] = {}
    binding: list[str] = []
    notes: list[str] = []
    not_enough: list[str] = []

    def geom(mask: np.ndarray, score: np.ndarray, best: str) -> dict[str, float]:
        s = np.where(mask, score, np.inf if best == "min" else -np.inf)
        i = np.unravel_index(np.argmin(s) if best == "min" else np.argmax(s), s.shape)
        return {"radius_m": float(RR[i]), "thickness_m": float(HH[i]), "travel_m": float(LL[i]), "value": float(s[i])}

    carry = checks["load margin"]
    if not carry.any():
        best = geom(np.ones_like(carry), st["max_load_N"], "max")
        nearest["max_load_kg"] = best["value"] / gv / lm
        nearest["max_load_geometry"] = best
        notes.append(f"the strongest spring in the budget carries {best['value'] / gv:.0f} kg at contact, "
                     f"{best['value'] / gv / lm:.0f} kg with margin {lm:g} (R = {best['radius_m']:.3f}, "
                     f"h = {best['thickness_m']:.3f}, L = {best['travel_m']:.3f} m)")
    for name in checks:
        mask = _all(checks, skip=name)
        if name == "frequency (max)" and (mask & np.isfinite(st["natural_frequency_Hz"])).any():
            best = geom(mask, st["natural_frequency_Hz"], "min")
            nearest["min_natural_frequency_Hz"] = best["value"]
            nearest["min_natural_frequency_geometry"] = best
            notes.append(f"f_n >= {best['value']:.2f} Hz at the budget (lowest at R = "
                         f"{best['radius_m']:.3f}, h = {best['thickness_m']:.3f}, L = {best['travel_m']:.3f} m)")
        if name == "frequency (min)" and (mask & np.isfinite(st["natural_frequency_Hz"])).any():
            best = geom(mask, st["natural_frequency_Hz"], "max")
            nearest["max_natural_frequency_Hz"] = best["value"]
            nearest["max_natural_frequency_geometry"] = best
            if best["value"] < band[0]:
                notes.append(f"f_n <= {best['value']:.2f} Hz at the budget")
        if name == "magnet mass" and math.isfinite(mmax) and mask.any():
            best = geom(mask, st["magnet_mass_kg"], "min")
            nearest["needs_magnet_mass_kg"] = best["value"]
            notes.append(f"needs a magnet budget >= {best['value']:.1f} kg")
        if mask.any():
            binding.append(_CHECK_LABEL[name].format(band=band, lm=lm, stroke=stroke, mmax=mmax))

    for dim, unit_name in (("radius", "R"), ("thickness", "h"), ("travel", "L")):
        lo, hi = lims[dim]
        ext = dict(axes)
        ext[dim] = np.linspace(hi, hi * sf, int(points))[1:]
        _, _, _, _, c2 = evaluate(ext)
        ok2 = _all(c2)
        key = f"needs_{dim}_m"
        if ok2.any():
            first = int(np.argmax(ok2.any(axis=tuple(j for j in range(3) if j != dims.index(dim)))))
            a = hi if first == 0 else float(ext[dim][first - 1])
            b = float(ext[dim][first])
            while b - a > 1e-4:
                mid = 0.5 * (a + b)
                ax1 = dict(axes)
                ax1[dim] = np.array([mid])
                if _all(evaluate(ax1)[4]).any():
                    b = mid
                else:
                    a = mid
            nearest[key] = b
            binding.append(f"{dim} budget ({unit_name} <= {hi:g} m)")
            notes.append(f"needs {unit_name} >= {b:.3f} m with the other limits as given")
        else:
            nearest[key] = None
            nearest[f"{dim}_search_limit_m"] = hi * sf
            not_enough.append(f"no {unit_name} up to {hi * sf:.3g} m")
    msg = f"no magnet geometry carries {req} within the budget ({bud}): "
    if binding:
        msg += "binding: " + ", ".join(binding) + ". "
    else:
        msg += "no single constraint relaxed alone makes a design feasible (two or more bind together). "
    msg += "; ".join(notes)
    if not_enough:
        msg += ("; " if notes else "") + ", ".join(not_enough) + " is enough alone"
    return FeasibilityReport(m, br, gname, band, lm, stroke, budget, grid, family, tuple(binding), nearest, msg)


_CHECK_LABEL = {
    "load margin": "load margin (largest load >= {lm:g} x weight)",
    "stroke": "stroke (static gap >= {stroke:g} m from both faces)",
    "frequency (max)": "natural frequency <= {band[1]:g} Hz",
    "frequency (min)": "natural frequency >= {band[0]:g} Hz",
    "magnet mass": "magnet-mass budget ({mmax:g} kg)",
}


def _family(RR, HH, LL, st, ok, weight) -> pd.DataFrame:
    sel = ok.ravel()
    cols = {
        "radius_m": RR.ravel()[sel],
        "thickness_m": HH.ravel()[sel],
        "travel_m": LL.ravel()[sel],
        "static_gap_m": st["static_gap_m"].ravel()[sel],
        "stroke_up_m": (LL - st["static_gap_m"]).ravel()[sel],
        "natural_frequency_Hz": st["natural_frequency_Hz"].ravel()[sel],
        "stiffness_N_per_m": st["stiffness_N_per_m"].ravel()[sel],
        "max_load_N": st["max_load_N"].ravel()[sel],
        "load_margin": st["max_load_N"].ravel()[sel] / weight,
        "magnet_mass_kg": st["magnet_mass_kg"].ravel()[sel],
        "magnet_volume_m3": st["magnet_volume_m3"].ravel()[sel],
        "stack_height_m": (LL + 3.0 * HH).ravel()[sel],
    }
    df = pd.DataFrame(cols)
    return df.sort_values(["magnet_mass_kg", "natural_frequency_Hz"], kind="stable").reset_index(drop=True)


# ======================================================================================================================
# optimisation
# ======================================================================================================================
@dataclass(frozen=True, kw_only=True)
class DesignBounds:
    """Bounds of the design variables.

    Parameters
    ----------
    radius : (float, float), optional
        Magnet radius R [m] (default 0.05-0.15 m).
    thickness : (float, float), optional
        Magnet thickness h [m] (default 0.02-0.15 m).
    travel : (float, float), optional
        Travel L between the fixed magnets [m] (default 0.15-0.6 m).
    k_t : (float, float), optional
        Coil transduction constant K_t [N/A] (default 20-200 N/A; searched on a log scale).
    r_load : (float, float), optional
        Load resistance R_L [ohm] (default 0.2-50 ohm; log scale).
    c_mech : (float, float), optional
        Mechanical damping c_m [N s/m] (default 20-1000 N s/m; log scale). Its lower end stands for the seal
        friction that no design avoids.
    """

    radius: tuple[float, float] = (0.05, 0.15)
    thickness: tuple[float, float] = (0.02, 0.15)
    travel: tuple[float, float] = (0.15, 0.6)
    k_t: tuple[float, float] = (20.0, 200.0)
    r_load: tuple[float, float] = (0.2, 50.0)
    c_mech: tuple[float, float] = (20.0, 1000.0)

    def __post_init__(self) -> None:
        for name, unit in _VAR_UNITS.items():
            pair = getattr(self, name)
            try:
                lo, hi = (float(v) for v in pair)
            except (TypeError, ValueError):
                raise InputError(f"bounds.{name} must be a pair (low, high) {unit}, got {pair!r}") from None
            check_positive(f"bounds.{name} low", lo, unit)
            check_positive(f"bounds.{name} high", hi, unit)
            if not lo < hi:
                raise InputError(f"bounds.{name} must be increasing {unit}, got {pair!r}")
            if name in ("radius", "thickness", "travel") and round(hi * 1e3) <= round(lo * 1e3):
                raise InputError(f"bounds.{name} must span at least 1 mm (geometry is searched in whole mm), "
                                 f"got {pair!r}")

    def as_dict(self) -> dict[str, list[float]]:
        """The bounds by variable name [SI units]."""
        return {k: [float(v) for v in getattr(self, k)] for k in _VAR_UNITS}


_VAR_UNITS = {"radius": "[m]", "thickness": "[m]", "travel": "[m]", "k_t": "[N/A]", "r_load": "[ohm]",
              "c_mech": "[N s/m]"}


@dataclass
class _Eval:
    """One evaluated design (internal)."""

    key: tuple
    radius: float
    thickness: float
    travel: float
    k_t: float
    r_load: float
    c_mech: float
    r_coil: float
    statics: dict[str, float]
    simulated: bool = False
    per_speed: list[dict[str, Any]] = field(default_factory=list)
    power: float = 0.0
    electrical: float = 0.0
    aw: float = math.inf
    aw_exposure: float = math.inf
    aw_worst: float = math.inf
    tyre_worst: float = math.inf
    gap_margin: float = -math.inf
    g: np.ndarray = field(default_factory=lambda: np.zeros(0))
    note: str = ""

    @property
    def feasible(self) -> bool:
        return bool(self.simulated and np.all(self.g <= 0.0))

    def row(self) -> dict[str, Any]:
        out = {"radius_m": self.radius, "thickness_m": self.thickness, "travel_m": self.travel,
               "k_t_N_per_A": self.k_t, "r_coil_ohm": self.r_coil, "r_load_ohm": self.r_load,
               "c_mech_N_s_per_m": self.c_mech, "c_elec_N_s_per_m": self.k_t**2 / (self.r_coil + self.r_load),
               **self.statics, "simulated": self.simulated, "mean_load_power_W": self.power if self.simulated
               else np.nan, "mean_electrical_power_W": self.electrical if self.simulated else np.nan,
               "a_w_m_s2": self.aw if self.simulated else np.nan,
               "a_w_exposure_m_s2": self.aw_exposure if self.simulated else np.nan,
               "a_w_worst_m_s2": self.aw_worst if self.simulated else np.nan,
               "tyre_load_ratio_rms_worst": self.tyre_worst if self.simulated else np.nan,
               "gap_margin_min_m": self.gap_margin if self.simulated else np.nan, "feasible": self.feasible}
        return out


class _Evaluator:
    """Evaluates populations of designs: vectorised statics, cached springs, one batch of runs per population."""

    def __init__(self, *, mass, base, remanence, coil_model, motor_constant, r_coil, excitations, speeds, weights,
                 duration, settle, limits, workers):
        self.mass = mass
        self.base = base
        self.br = remanence
        self.motor_constant = motor_constant
        self.r_coil = r_coil
        self.coil_model = coil_model
        self.exc = excitations
        self.speeds = speeds
        self.weights = weights
        self.duration = duration
        self.settle = settle
        self.lim = limits
        self.workers = workers
        self.springs: dict[tuple, Any] = {}
        self.cache: dict[tuple, _Eval] = {}
        self.archive: list[_Eval] = []
        self.runs = 0
        self.names = self._names()

    def _names(self) -> list[str]:
        names = ["load_margin"]
        if self.lim["max_magnet_mass"] is not None:
            names.append("magnet_mass")
        if self.lim["band"][0] > 0:
            names.append("frequency_min")
        if math.isfinite(self.lim["band"][1]):
            names.append("frequency_max")
        return [*names, "comfort", "travel", "road_holding"]

    @staticmethod
    def key_of(x: np.ndarray) -> tuple:
        return (int(round(x[0])), int(round(x[1])), int(round(x[2])), round(float(x[3]), 9), round(float(x[4]), 9),
                round(float(x[5]), 9))

    def coil_resistance(self, k_t: float) -> float:
        return k_t**2 / self.motor_constant if self.motor_constant is not None else self.r_coil

    def spring(self, key: tuple):
        from magspring.physics.spring import MagneticSpring

        gk = key[:3]
        sp = self.springs.get(gk)
        if sp is None:
            sp = MagneticSpring(radius=gk[0] * 1e-3, thickness=gk[1] * 1e-3, travel=gk[2] * 1e-3, remanence=self.br)
            self.springs[gk] = sp
        return sp

    def car(self, e: _Eval):
        from magspring.physics.transducer import Coil

        coil = Coil(k_t=e.k_t, r_coil=e.r_coil, r_load=e.r_load, inductance=0.0)
        return replace(self.base, suspension_spring=self.spring(e.key), sprung_mass=self.mass, c_mech=e.c_mech,
                       coil=coil, c_elec=None)

    def evaluate(self, X: np.ndarray) -> list[_Eval]:
        X = np.atleast_2d(np.asarray(X, dtype=float))
        keys = [self.key_of(x) for x in X]
        new = [k for k in dict.fromkeys(keys) if k not in self.cache]
        if new:
            self._evaluate_new(new)
        return [self.cache[k] for k in keys]

    def _evaluate_new(self, keys: list[tuple]) -> None:
        from magspring.solve.batch import run_batch

        R = np.array([k[0] for k in keys]) * 1e-3
        h = np.array([k[1] for k in keys]) * 1e-3
        L = np.array([k[2] for k in keys]) * 1e-3
        st = spring_statics(self.mass, R, h, L, remanence=self.br, g=float(self.base.g))
        weight = self.mass * float(self.base.g)
        todo: list[_Eval] = []
        lim = self.lim
        for i, k in enumerate(keys):
            kt, rl, cm = 10.0 ** k[3], 10.0 ** k[4], 10.0 ** k[5]
            stat = {"static_gap_m": float(st["static_gap_m"][i]),
                    "natural_frequency_Hz": float(st["natural_frequency_Hz"][i]),
                    "max_load_N": float(st["max_load_N"][i]), "load_margin": float(st["max_load_N"][i] / weight),
                    "magnet_mass_kg": float(st["magnet_mass_kg"][i]),
                    "magnet_volume_m3": float(st["magnet_volume_m3"][i])}
            e = _Eval(k, float(R[i]), float(h[i]), float(L[i]), kt, rl, cm, self.coil_resistance(kt), stat)
            g = {"load_margin": lim["load_margin"] / max(stat["load_margin"], 1e-12) - 1.0}
            if lim["max_magnet_mass"] is not None:
                g["magnet_mass"] = stat["magnet_mass_kg"] / lim["max_magnet_mass"] - 1.0
            fn = stat["natural_frequency_Hz"]
            if lim["band"][0] > 0:
                g["frequency_min"] = (lim["band"][0] - fn) / lim["band"][0] if math.isfinite(fn) else 1.0
            if math.isfinite(lim["band"][1]):
                g["frequency_max"] = (fn - lim["band"][1]) / lim["band"][1] if math.isfinite(fn) else 1.0
            e.g = np.array([g.get(n, 1.0) for n in self.names])  # simulation constraints: 1.0 until simulated
            if all(v <= 0.0 for v in g.values()):
                todo.append(e)
            else:
                e.note = "not simulated: fails the static constraints"
            self.cache[k] = e
            self.archive.append(e)
        if not todo:
            return
        points, owners = [], []
        for e in todo:
            try:
                car = self.car(e)
            except (InputError, PhysicsError) as exc:
                e.note = f"not simulated: {exc}"
                continue
            for ex in self.exc:
                points.append((car, ex))
            owners.append(e)
        if not points:
            return
        res = run_batch(points, self.duration, settle=self.settle, workers=self.workers)
        self.runs += len(points)
        ns = len(self.exc)
        for j, e in enumerate(owners):
            self._score(e, res[j * ns:(j + 1) * ns])

    def _score(self, e: _Eval, results) -> None:
        lim = self.lim
        w = self.weights
        rows = []
        for v, r in zip(self.speeds, results, strict=True):
            s = r.summary
            rows.append({
                "speed_m_per_s": float(v), "status": r.status,
                "mean_load_power_W": _num(s.get("mean_load_power_W")),
                "mean_electrical_power_W": _num(s.get("mean_electrical_power_W")),
                "mean_dissipated_power_W": _num(s.get("mean_dissipated_power_W")),
                "mean_input_power_W": _num(s.get("mean_input_power_W")),
                "a_w_m_s2": _num(s.get("a_w_m_s2")),
                "tyre_load_ratio_rms": _num(s.get("tyre_load_ratio_rms")),
                "rms_dynamic_tyre_force_N": _num(s.get("rms_dynamic_tyre_force_N")),
                "max_travel_m": _num(s.get("max_travel_m")), "gap_margin_m": _num(s.get("gap_margin_m")),
                "tyre_liftoff_samples": int(s.get("tyre_liftoff_samples") or 0),
                "bump_stop_first_s": s.get("bump_stop_first_s"), "contact_time_s": s.get("contact_time_s"),
            })
        e.per_speed = rows
        e.simulated = True
        ok = all(r["status"] == "ok" for r in rows)
        p = np.array([r["mean_load_power_W"] for r in rows])
        pe = np.array([r["mean_electrical_power_W"] for r in rows])
        aw = np.array([r["a_w_m_s2"] for r in rows])
        e.power = float(np.dot(w, np.nan_to_num(p, nan=0.0)))
        e.electrical = float(np.dot(w, np.nan_to_num(pe, nan=0.0)))
        e.aw_exposure = float(np.sqrt(np.dot(w, aw**2))) if np.all(np.isfinite(aw)) else math.inf
        e.aw_worst = float(np.max(aw)) if np.all(np.isfinite(aw)) else math.inf
        e.aw = e.aw_exposure if lim["aw_measure"] == "exposure" else e.aw_worst
        tr = np.array([r["tyre_load_ratio_rms"] for r in rows])
        e.tyre_worst = float(np.max(tr)) if np.all(np.isfinite(tr)) else math.inf
        gm = np.array([r["gap_margin_m"] for r in rows])
        e.gap_margin = float(np.min(gm)) if np.all(np.isfinite(gm)) else -math.inf
        need = lim["clearance"] + lim["travel_margin"]
        g = dict(zip(self.names, e.g, strict=True))
        g["comfort"] = e.aw / lim["max_aw"] - 1.0 if math.isfinite(e.aw) else 10.0
        g["travel"] = (need - e.gap_margin) / need if math.isfinite(e.gap_margin) else 10.0
        if not ok:
            g["travel"] = max(g["travel"], 1.0)
        g["road_holding"] = e.tyre_worst / lim["max_tyre_ratio"] - 1.0 if math.isfinite(e.tyre_worst) else 10.0
        e.g = np.array([g[n] for n in self.names])
        if not ok:
            e.note = "; ".join(sorted({r["status"] for r in rows if r["status"] != "ok"}))


def _num(v) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return math.nan
    return f if math.isfinite(f) else math.nan


@dataclass(frozen=True)
class DesignResult:
    """The best design found by :func:`optimise_design`, its metrics, margins, trade-off and provenance.

    Attributes
    ----------
    feasible : bool
        True if the optimiser found a design meeting every constraint [-].
    message : str
        One sentence [-]: the best design, or why nothing is feasible (naming the binding constraint and its
        number).
    params : dict
        Design variables [SI units in the keys]: ``radius_m``, ``thickness_m``, ``travel_m``, ``k_t_N_per_A``,
        ``r_coil_ohm``, ``r_load_ohm``, ``c_mech_N_s_per_m``, ``c_elec_N_s_per_m``.
    statics : dict
        Static gap [m], spring and ride natural frequency [Hz], damping ratio [-], largest load [N], load margin [-],
        magnet mass [kg] and NdFeB volume [m^3].
    per_speed : pandas.DataFrame
        One row per speed: weight, powers (load, electrical, dissipated, input) [W], the road bound [W], a_w
        [m/s^2], tyre-load ratio [-], travel and gap margin [m], lift-off samples, status.
    mean_load_power_W, mean_electrical_power_W, road_bound_W, a_w_m_s2 : float
        Speed-weighted harvested (load) and electrical power [W], the weighted road bound [W] and the comfort
        measure a_w [m/s^2] (``aw_measure``).
    constraints : dict
        Each constraint [-] (units in its ``unit``): ``value``, ``limit``, ``margin`` (positive = satisfied), ``unit``,
        ``satisfied``, ``definition``.
    evaluations : pandas.DataFrame
        Every design the optimiser evaluated [SI units in the column names]: parameters, statics, weighted
        metrics, feasibility, each normalised constraint ``g_<name>`` (met when <= 0).
    runs : pandas.DataFrame
        Every simulation: ``evaluation`` (row of :attr:`evaluations`), speed [m/s], powers [W], the road bound at
        that speed [W], a_w [m/s^2], tyre-load ratio [-], gap margin [m], status.
    pareto : pandas.DataFrame
        Non-dominated designs [SI units in the column names] (highest power for their a_w) among those meeting
        every constraint except comfort.
    baselines : pandas.DataFrame
        Conventional suspensions [-] (SI units in the column names) tuned to the best design (same stiffness and
        damping) on the same roads.
    car : QuarterCar or None
        The best design as a quarter car [-].
    road : dict
        Road and run settings [SI units in the keys] (name, Gd(n0) and its source, seed, duration, settle,
        speeds, weights).
    optimiser : dict
        Optimiser settings and statistics [-] (method, seed, popsize, maxiter, generations, evaluations, runs, time).
    limits : dict
        The constraint limits used [SI units in the keys].
    """

    feasible: bool
    message: str
    params: dict[str, float]
    statics: dict[str, float]
    per_speed: pd.DataFrame
    mean_load_power_W: float
    mean_electrical_power_W: float
    road_bound_W: float
    a_w_m_s2: float
    constraints: dict[str, dict[str, Any]]
    evaluations: pd.DataFrame
    runs: pd.DataFrame
    pareto: pd.DataFrame
    baselines: pd.DataFrame
    car: Any
    road: dict[str, Any]
    optimiser: dict[str, Any]
    limits: dict[str, Any]
    _excitations: tuple = field(default=(), init=False, repr=False, compare=False)

    def require_feasible(self) -> DesignResult:
        """Return self, or raise :class:`~magspring.errors.PhysicsError` with :attr:`message`."""
        if not self.feasible:
            raise PhysicsError(self.message)
        return self

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: parameters, statics, weighted metrics, road bound, constraints with margins, per
        speed rows, baselines, the Pareto front, road and optimiser settings (SI units in the keys)."""
        return {
            "feasible": self.feasible,
            "message": self.message,
            "params": dict(self.params),
            "statics": dict(self.statics),
            "mean_load_power_W": self.mean_load_power_W,
            "mean_electrical_power_W": self.mean_electrical_power_W,
            "road_bound_W": self.road_bound_W,
            "harvested_share_of_bound": (self.mean_load_power_W / self.road_bound_W
                                         if self.road_bound_W > 0 else None),
            "a_w_m_s2": self.a_w_m_s2,
            "aw_measure": self.limits.get("aw_measure"),
            "constraints": {k: dict(v) for k, v in self.constraints.items()},
            "per_speed": self.per_speed.to_dict(orient="records"),
            "baselines": self.baselines.reset_index().to_dict(orient="records"),
            "pareto": self.pareto.to_dict(orient="records"),
            "road": dict(self.road),
            "optimiser": dict(self.optimiser),
            "limits": dict(self.limits),
        }

    def verify(self, *, road=None, seed: int | None = None) -> dict[str, Any]:
        """Re-simulate the best design independently, one :func:`magspring.simulate` run per speed.

        Parameters
        ----------
        road : RoadProfile, optional
            Another road to check on [-] (default: the optimisation's road record).
        seed : int, optional
            Synthesise a new ISO 8608 road of the same level with this seed instead [-].

        Returns
        -------
        dict
            ``per_speed`` (DataFrame), ``mean_load_power_W`` [W], ``a_w_m_s2`` [m/s^2], ``road_bound_W`` [W] and
            ``constraints`` (value, limit, margin, satisfied) recomputed from these runs and, for the statics,
            from :class:`~magspring.physics.spring.MagneticSpring` itself.
        """
        from magspring.solve.api import simulate

        if self.car is None:
            raise InputError("no design to verify (the optimisation found none that could be simulated)")
        if road is not None or seed is not None:
            prof = road if road is not None else _synth_road(self.road["gd0_m3"], self.road["length_m"], seed)
            excs = _excitations(prof, self.road["speeds_m_per_s"], self.road["duration_s"])
        else:
            excs = list(self._excitations)
        rows = []
        for v, ex in zip(self.road["speeds_m_per_s"], excs, strict=True):
            r = simulate(self.car, ex, self.road["duration_s"], settle=self.road["settle_s"], store=False)
            s = r.summary
            rows.append({"speed_m_per_s": v, "status": r.status, "mean_load_power_W": _num(s.get("mean_load_power_W")),
                         "mean_electrical_power_W": _num(s.get("mean_electrical_power_W")),
                         "a_w_m_s2": _num(s.get("a_w_m_s2")), "tyre_load_ratio_rms": _num(s.get("tyre_load_ratio_rms")),
                         "gap_margin_m": _num(s.get("gap_margin_m")),
                         "tyre_liftoff_samples": s.get("tyre_liftoff_samples", 0),
                         "bump_stop_first_s": s.get("bump_stop_first_s")})
        df = pd.DataFrame(rows)
        w = np.asarray(self.road["weights"])
        aw = df["a_w_m_s2"].to_numpy()
        aw_e = float(np.sqrt(np.dot(w, aw**2)))
        aw_m = aw_e if self.limits["aw_measure"] == "exposure" else float(aw.max())
        lim = self.limits
        need = lim["bump_stop_clearance_m"] + lim["travel_margin_m"]
        cons = {
            "comfort": _cons(aw_m, lim["max_aw_m_s2"], "m/s^2", upper=True, definition=CONSTRAINTS["comfort"]),
            "travel": _cons(float(df["gap_margin_m"].min()), need, "m", upper=False,
                            definition=CONSTRAINTS["travel"]),
            "road_holding": _cons(float(df["tyre_load_ratio_rms"].max()), lim["max_tyre_ratio"], "-", upper=True,
                                  definition=CONSTRAINTS["road_holding"]),
        }
        if not all(df["status"] == "ok"):
            cons["travel"]["satisfied"] = False
        # statics from the spring model itself (not the vectorised solver used in the search)
        spring = self.car.suspension_spring
        mass = float(self.car.sprung_mass)
        cons["load_margin"] = _cons(spring.max_load / (mass * float(self.car.g)), lim["load_margin"], "-",
                                    upper=False, definition=CONSTRAINTS["load_margin"])
        if lim.get("max_magnet_mass_kg") is not None:
            cons["magnet_mass"] = _cons(spring.magnet_mass, lim["max_magnet_mass_kg"], "kg", upper=True,
                                        definition=CONSTRAINTS["magnet_mass"])
        lo, hi = lim["frequency_band_Hz"]
        fn = spring.natural_frequency(mass, g=float(self.car.g))
        if lo > 0:
            cons["frequency_min"] = _cons(fn, lo, "Hz", upper=False, definition=CONSTRAINTS["frequency_min"])
        if hi is not None:
            cons["frequency_max"] = _cons(fn, hi, "Hz", upper=True, definition=CONSTRAINTS["frequency_max"])
        return {"per_speed": df, "mean_load_power_W": float(np.dot(w, df["mean_load_power_W"])),
                "mean_electrical_power_W": float(np.dot(w, df["mean_electrical_power_W"])), "a_w_m_s2": aw_m,
                "road_bound_W": self.road_bound_W if road is None else None, "constraints": cons}

    def to_dataset(self):
        """The trade-off as an :class:`xarray.Dataset`: dims ``evaluation``, ``run``, ``pareto``, ``speed``,
        ``baseline`` (one variable per column, named ``<dim>_<column>``), the summary in the attributes."""
        import xarray as xr

        def block(df: pd.DataFrame, dim: str) -> dict[str, tuple]:
            out = {}
            for c in df.columns:
                col = df[c]
                if col.dtype == bool:
                    col = col.astype(np.int8)
                if col.dtype.kind in "fiub":
                    out[f"{dim}_{c}"] = ((dim,), col.to_numpy())
                else:
                    out[f"{dim}_{c}"] = ((dim,), col.astype(str).to_numpy())
            return out

        data = {}
        data.update(block(self.evaluations, "evaluation"))
        if not self.runs.empty:
            data.update(block(self.runs, "run"))
        data.update(block(self.pareto, "pareto"))
        data.update(block(self.per_speed, "speed"))
        data.update(block(self.baselines.reset_index(), "baseline"))
        attrs = {"title": "magspring design: harvested power vs ride comfort", "feasible": int(self.feasible),
                 "message": self.message, "mean_load_power_W": self.mean_load_power_W,
                 "mean_electrical_power_W": self.mean_electrical_power_W, "road_bound_W": self.road_bound_W,
                 "a_w_m_s2": self.a_w_m_s2, "params_json": _json(self.params), "statics_json": _json(self.statics),
                 "constraints_json": _json(self.constraints), "road_json": _json(self.road),
                 "optimiser_json": _json(self.optimiser), "limits_json": _json(self.limits)}
        from magspring import __version__

        attrs["magspring_version"] = __version__
        return xr.Dataset(data, attrs=attrs)

    def plot(self, ax=None):
        """Power vs a_w trade-off (see :func:`plot_tradeoff`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on [-] (default: a new figure).

        Returns
        -------
        matplotlib.figure.Figure
        """
        return plot_tradeoff(self, ax=ax)

    def write(self, out_dir: str | os.PathLike) -> dict[str, str]:
        """Write the design atomically to ``out_dir``: ``design.json``, ``pareto.csv``, ``evaluations.csv``,
        ``runs.csv``, ``per_speed.csv``, ``baselines.csv``, ``design.nc`` (everything, NetCDF) and ``tradeoff.png``.

        Parameters
        ----------
        out_dir : str or os.PathLike
            Existing or new folder [-] (created if its parent exists).

        Returns
        -------
        dict
            Paths written, by kind.
        """
        import json

        import matplotlib

        from magspring.io.results import atomic_savefig, atomic_write, atomic_write_text, to_jsonable, write_dataset

        d = Path(out_dir)
        if d.exists() and not d.is_dir():
            raise InputError(f"--out {str(d)!r} exists and is not a folder; give a folder for the design files")
        if not d.parent.is_dir():
            raise InputError(f"folder {str(d.parent)!r} for the design output does not exist; create it first")
        d.mkdir(exist_ok=True)
        out = {}
        out["json"] = str(atomic_write_text(d / "design.json", json.dumps(to_jsonable(self.to_dict()), indent=2,
                                                                           allow_nan=False)))
        for name, df in (("pareto", self.pareto), ("evaluations", self.evaluations), ("runs", self.runs),
                         ("per_speed", self.per_speed), ("baselines", self.baselines.reset_index())):
            out[name] = str(atomic_write(d / f"{name}.csv", lambda tmp, df=df: df.to_csv(tmp, index=False)))
        out["netcdf"] = str(write_dataset(self.to_dataset(), d / "design.nc"))
        if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig = self.plot()
        try:
            out["plot"] = str(atomic_savefig(fig, d / "tradeoff.png"))
        finally:
            plt.close(fig)
        return out


def _json(obj: Any) -> str:
    import json

    from magspring.io.results import to_jsonable

    return json.dumps(to_jsonable(obj), allow_nan=False)


def _cons(value: float, limit: float, unit: str, *, upper: bool, definition: str = "") -> dict[str, Any]:
    margin = (limit - value) if upper else (value - limit)
    ok = bool(np.isfinite(value) and margin >= 0.0)
    return {"value": float(value), "limit": float(limit), "margin": float(margin), "unit": unit,
            "satisfied": ok, "kind": "upper limit" if upper else "lower limit", "definition": definition}


def _synth_road(gd0: float, length: float, seed: int):
    from magspring.excitation.roads import iso8608_profile

    return iso8608_profile(gd0=gd0, length=length, dx=0.05, seed=seed)


_ROAD_DX = 0.05
_PPW = 4


def _excitations(profile, speeds: Sequence[float], duration: float) -> list:
    out = []
    for v in speeds:
        dt = 0.25 / _PPW / v  # sample interval of RoadProfile.at_speed with the defaults below
        need = v * (duration + 2.0 * dt)
        if need > profile.length * (1 + 1e-9):
            raise InputError(
                f"road {profile.name!r} is {profile.length:g} m long, but {duration:g} s at {v * 3.6:.4g} km/h needs "
                f"{need:.6g} m; shorten the simulated time per speed (duration, --duration) or use a longer profile"
            )
        out.append(profile.at_speed(v, unit="m/s", duration=duration + 2.0 * dt, points_per_wavelength=_PPW))
    return out


def _road_profile(road, *, length: float, seed: int):
    """(profile, description) from an ISO class letter, a RoadProfile or a profile file."""
    from magspring.excitation.roads import ISO8608_CLASSES, RoadProfile, iso8608_profile
    from magspring.io.roads import read_profile

    if isinstance(road, RoadProfile):
        return road, "given profile"
    if isinstance(road, (str, os.PathLike)):
        s = str(road).strip()
        if s.upper() in ISO8608_CLASSES:
            return iso8608_profile(s.upper(), length=length, dx=_ROAD_DX, seed=seed), f"ISO 8608 class {s.upper()}"
        from magspring.io.roads import bundled_roads, resolve_road, road_file_kind

        p = Path(s).expanduser()
        try:
            p = resolve_road(p if p.exists() else s)  # a path, or a bundled road's name ('sorel')
        except InputError:
            raise InputError(f"road {road!r} is neither an ISO 8608 class ({', '.join(ISO8608_CLASSES)}), an existing "
                             f"profile file nor a bundled road ({', '.join(bundled_roads())})") from None
        if p.is_file():
            if road_file_kind(p) == "iri_table":
                raise InputError(f"road {road!r} is an IRI table (roughness per segment), not an elevation profile; "
                                 f"give a profile, an ISO 8608 class or the bundled profile 'sorel'")
            return read_profile(p), f"profile file {p.name}"
        raise InputError(f"road {road!r} is not a file; give an ISO 8608 class, a profile file or a bundled road")
    raise InputError(f"road must be an ISO 8608 class letter, a profile file or a RoadProfile, got "
                     f"{type(road).__name__}")


def _de_kwargs(seed: int) -> dict[str, Any]:
    from scipy.optimize import differential_evolution

    params = inspect.signature(differential_evolution).parameters
    return {"rng": seed} if "rng" in params else {"seed": seed}


def optimise_design(
    mass: float,
    road="C",
    speeds: Sequence[float] = (30 / 3.6, 80 / 3.6, 130 / 3.6),
    weights: Sequence[float] | None = None,
    *,
    grade: str | None = None,
    remanence: float | None = None,
    max_aw: float = 1.6,
    aw_measure: str = "exposure",
    max_tyre_ratio: float = 1.0 / 3.0,
    travel_margin: float = 0.01,
    load_margin: float = 1.5,
    max_magnet_mass: float | None = None,
    frequency: float | tuple[float, float] | None = None,
    bounds: DesignBounds | None = None,
    base=None,
    motor_constant: float | None = REFERENCE_MOTOR_CONSTANT,
    r_coil: float = 2.0,
    duration: float = 20.0,
    settle: float = 2.0,
    seed: int = 1,
    popsize: int = 5,
    maxiter: int = 15,
    tol: float = 0.01,
    workers: int | None = None,
    baselines: bool = True,
    allow_infeasible: bool = False,
    gd0: float | None = None,
) -> DesignResult:
    """Find the magnet geometry, coil, load and damping that harvest most on a road over a speed range.

    Maximises the speed-weighted mean load power ``sum_i w_i P_load(V_i)`` [W] over one seeded road record
    (the same for every candidate, each speed a batch point) with :func:`scipy.optimize.differential_evolution`
    (``vectorized=True``, ``updating="deferred"``: one :func:`~magspring.solve.batch.run_batch` call per
    generation; ``polish=False``), subject to (:data:`CONSTRAINTS`, each normalised to ``g <= 0``):

    * comfort: a_w <= ``max_aw`` (ISO 2631-1 Wk-weighted RMS of the absolute body acceleration; ``aw_measure``
      "exposure" = ``sqrt(sum w_i a_w,i^2)``, "worst" = the largest over the speeds);
    * travel: the moving magnet stays ``travel_margin`` clear of the bump stops at every speed (no stop contact,
      no magnet contact);
    * road holding: RMS dynamic tyre load <= ``max_tyre_ratio`` x static at every speed;
    * statics and budget: largest load >= ``load_margin`` x weight, magnet mass <= ``max_magnet_mass``, and the
      natural frequency in ``frequency`` if given.

    Candidates that fail the static constraints are not simulated. Infeasible candidates are ranked by their total
    normalised violation (Lampinen's rule, as scipy implements it), so the search moves towards feasibility.

    Parameters
    ----------
    mass : float
        Corner (sprung) mass, moving magnet included [kg].
    road : str, RoadProfile or path, optional
        ISO 8608 class letter (synthesised with ``seed``), a profile, or a profile file [-]. Default "C".
    speeds : sequence of float, optional
        Vehicle speeds [m/s] (default 30, 80, 130 km/h).
    weights : sequence of float, optional
        Share of driving time at each speed [-] (normalised; default equal).
    grade : str, optional
        Magnet grade (default N52) [-].
    remanence : float, optional
        Remanence B_r [T] (instead of ``grade``).
    max_aw : float, optional
        Comfort limit on a_w [m/s^2]. Default 1.6, the upper end of ISO 2631-1 Annex C's "uncomfortable" band:
        on an ISO class C road at 30-130 km/h no magnetic spring within the default bounds gets below ~1.25
        (its natural frequency stays above ~1.7 Hz), so a comfort-led limit such as 0.315 is only reachable on
        smoother roads; set it for yours.
    aw_measure : {"exposure", "worst"}, optional
        How the speeds' a_w values combine [-].
    max_tyre_ratio : float, optional
        Limit of RMS dynamic tyre load over static load [-] (default 1/3: lift-off below ~0.1 % of the time for a
        Gaussian load).
    travel_margin : float, optional
        Clearance kept from the bump stops [m] (default 0.01 m).
    load_margin : float, optional
        Required ratio of the spring's largest load to the corner weight [-] (default 1.5).
    max_magnet_mass : float, optional
        NdFeB budget for the three magnets [kg] (default none).
    frequency : float or (float, float), optional
        Natural-frequency band [Hz] (float: upper limit); default none (comfort is judged by a_w).
    bounds : DesignBounds, optional
        Variable bounds [SI units] (default :class:`DesignBounds`).
    base : QuarterCar, optional
        [-] Vehicle template: unsprung mass, tyre, bump stops, efficiency (default the "medium-car" preset).
    motor_constant : float or None, optional
        Coil motor constant ``K_t^2 / R_c`` [N s/m] held while K_t varies (default 2812.5, the medium-car coil);
        None holds the coil resistance at ``r_coil`` instead.
    r_coil : float, optional
        Coil resistance [ohm] when ``motor_constant`` is None.
    duration : float, optional
        Simulated time per speed [s] (default 20 s: with the default population the whole search is ~1,400
        runs, 15-40 s on two cores).
    settle : float, optional
        Start of the averaging window [s] (default 2 s).
    seed : int, optional
        Seed of the road synthesis and of the optimiser [-].
    popsize : int, optional
        Population size multiplier (population = popsize x 6 variables) [-].
    maxiter : int, optional
        Generations after the initial one [-].
    tol : float, optional
        scipy's relative convergence tolerance [-].
    workers : int, optional
        Threads for the batch engine [-] (default: all CPUs).
    baselines : bool, optional
        Also run conventional baselines tuned to the best design [-].
    allow_infeasible : bool, optional
        Return a result with ``feasible=False`` instead of raising [-].
    gd0 : float, optional
        ISO 8608 level Gd(n0) [m^3] for the road bound (default: the synthesis level, or fitted to the profile).

    Returns
    -------
    DesignResult

    Raises
    ------
    PhysicsError
        If no magnet geometry within the bounds can carry the corner with the load margin (checked before any
        simulation, with the size it would take), or if no evaluated design meets every constraint (the message
        names the binding constraint and the best value reached), unless ``allow_infeasible``.
    """
    from scipy.optimize import NonlinearConstraint, differential_evolution

    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.metrics.bound import road_bound
    from magspring.studies.compare import road_level

    t0 = time.perf_counter()
    m = check_positive("mass", mass, "[kg]")
    br, gname = _resolve_remanence(grade, remanence)
    sp = np.asarray(speeds, dtype=float).ravel()
    if sp.size == 0 or not np.all(np.isfinite(sp)) or np.any(sp <= 0):
        raise InputError(f"speeds must be one or more positive speeds [m/s], got {speeds!r}")
    if weights is None:
        wts = np.full(sp.size, 1.0 / sp.size)
    else:
        wts = np.asarray(weights, dtype=float).ravel()
        if wts.size != sp.size:
            raise InputError(f"weights must have one value per speed ({sp.size}), got {wts.size}")
        if not np.all(np.isfinite(wts)) or np.any(wts < 0) or wts.sum() <= 0:
            raise InputError(f"weights must be >= 0 with a positive sum [-], got {list(wts)}")
        wts = wts / wts.sum()
    aw_lim = check_positive("max_aw", max_aw, "[m/s^2]")
    check_choice("aw_measure", aw_measure, ("exposure", "worst"))
    tyre_lim = check_positive("max_tyre_ratio", max_tyre_ratio, "[-]")
    tm = check_nonnegative("travel_margin", travel_margin, "[m]")
    lm = check_positive("load_margin", load_margin, "[-]")
    if lm < 1.0:
        raise InputError(f"load_margin must be >= 1 [-], got {lm!r}")
    mmax = None if max_magnet_mass is None else check_positive("max_magnet_mass", max_magnet_mass, "[kg]")
    band = _band(frequency)
    bnd = DesignBounds() if bounds is None else bounds
    if not isinstance(bnd, DesignBounds):
        raise InputError(f"bounds must be a DesignBounds, got {type(bnd).__name__}")
    if base is None:
        base = QuarterCar.from_preset("medium-car")
    if not isinstance(base, QuarterCar):
        raise InputError(f"base must be a QuarterCar (vehicle template), got {type(base).__name__}")
    mc = None if motor_constant is None else check_positive("motor_constant", motor_constant, "[N s/m]")
    rc = check_positive("r_coil", r_coil, "[ohm]")
    dur = check_positive("duration", duration, "[s]")
    st_ = check_nonnegative("settle", settle, "[s]")
    if st_ >= dur:
        raise InputError(f"settle ({st_} s) must be shorter than the duration ({dur} s)")
    for name, v, lo in (("popsize", popsize, 2), ("maxiter", maxiter, 0)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise InputError(f"{name} must be an integer >= {lo}, got {v!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise InputError(f"seed must be an integer, got {seed!r}")
    clearance = float(base.bump_stop.clearance) if base.bump_stop is not None else 0.0
    if 2.0 * clearance >= bnd.travel[0]:
        raise InputError(f"bounds.travel low ({bnd.travel[0]} m) must exceed twice the bump-stop clearance "
                         f"({2 * clearance} m)")

    # ---- can anything in the bounds carry the corner? (statics only, ~0.1 s) ------------------------------------
    for pts in (16, 32):  # a coarse grid first; a finer one before refusing
        feas = feasibility(m, frequency=frequency, remanence=br, load_margin=lm, min_stroke=clearance + tm,
                           max_radius=bnd.radius[1], max_thickness=bnd.thickness[1], max_travel=bnd.travel[1],
                           min_radius=bnd.radius[0], min_thickness=bnd.thickness[0], min_travel=bnd.travel[0],
                           max_magnet_mass=mmax, points=pts, g=float(base.g))
        if feas.feasible:
            break
    else:
        raise PhysicsError(feas.message)

    # ---- road record, bound ----------------------------------------------------------------------------------------
    length = float(sp.max()) * (dur + 1.0) + 10.0
    profile, road_desc = _road_profile(road, length=length, seed=int(seed))
    excs = _excitations(profile, sp, dur)
    level, level_src = road_level(profile, gd0)
    bounds_w = np.array([road_bound(gd0=level, speed=float(v), tyre_stiffness=float(base.tyre_stiffness))
                         for v in sp])
    limits = {"max_aw": aw_lim, "aw_measure": aw_measure, "max_tyre_ratio": tyre_lim, "travel_margin": tm,
              "clearance": clearance, "load_margin": lm, "max_magnet_mass": mmax, "band": band}
    ev = _Evaluator(mass=m, base=base, remanence=br, coil_model="motor-constant" if mc else "fixed-resistance",
                    motor_constant=mc, r_coil=rc, excitations=excs, speeds=sp, weights=wts, duration=dur,
                    settle=st_, limits=limits, workers=workers)

    lo = np.array([round(bnd.radius[0] * 1e3), round(bnd.thickness[0] * 1e3), round(bnd.travel[0] * 1e3),
                   math.log10(bnd.k_t[0]), math.log10(bnd.r_load[0]), math.log10(bnd.c_mech[0])], dtype=float)
    hi = np.array([round(bnd.radius[1] * 1e3), round(bnd.thickness[1] * 1e3), round(bnd.travel[1] * 1e3),
                   math.log10(bnd.k_t[1]), math.log10(bnd.r_load[1]), math.log10(bnd.c_mech[1])], dtype=float)

    def _cols(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return x[:, None] if x.ndim == 1 else x  # (N, S)

    def objective(x: np.ndarray) -> np.ndarray:
        recs = ev.evaluate(_cols(x).T)
        return np.array([-r.power for r in recs])

    def constraint(x: np.ndarray) -> np.ndarray:
        recs = ev.evaluate(_cols(x).T)
        return np.array([r.g for r in recs]).T  # (M, S)

    nlc = NonlinearConstraint(constraint, -np.inf, 0.0)
    sol = differential_evolution(
        objective, list(zip(lo, hi, strict=True)), constraints=(nlc,), vectorized=True, updating="deferred",
        popsize=int(popsize), maxiter=int(maxiter), tol=float(tol), polish=False, init="latinhypercube",
        integrality=[True, True, True, False, False, False], **_de_kwargs(int(seed)),
    )

    # ---- the best design ---------------------------------------------------------------------------------------
    evals = ev.archive
    feasible = [e for e in evals if e.feasible]
    road_info = {"road": road_desc, "name": profile.name, "gd0_m3": level, "gd0_source": level_src,
                 "seed": int(seed), "length_m": float(profile.length), "duration_s": dur, "settle_s": st_,
                 "speeds_m_per_s": [float(v) for v in sp], "speeds_km_h": [float(v * 3.6) for v in sp],
                 "weights": [float(v) for v in wts], "tyre_stiffness_N_per_m": float(base.tyre_stiffness),
                 "road_bound_per_speed_W": [float(b) for b in bounds_w],
                 "sampling": f"RoadProfile.at_speed(points_per_wavelength={_PPW}), shortest wavelength 0.25 m"}
    if feasible:
        best = max(feasible, key=lambda e: (e.power, -e.aw))
        msg_fail = ""
    else:
        simulated = [e for e in evals if e.simulated]
        best = min(simulated, key=lambda e: float(np.maximum(e.g, 0).sum())) if simulated else None
        msg_fail = _infeasible_message(ev, limits)
    wall = time.perf_counter() - t0
    opt = {"method": "scipy.optimize.differential_evolution", "strategy": "best1bin", "seed": int(seed),
           "popsize": int(popsize), "population": int(popsize) * 6, "maxiter": int(maxiter), "tol": float(tol),
           "generations": int(getattr(sol, "nit", 0)), "evaluations": len(evals),
           "simulated_designs": sum(e.simulated for e in evals), "runs": ev.runs,
           "spring_tables_built": len(ev.springs), "scipy_message": str(getattr(sol, "message", "")),
           "wall_time_s": wall, "coil_model": ev.coil_model,
           "motor_constant_N_s_per_m": mc, "variables": _VARIABLES, "bounds": bnd.as_dict(),
           "constraint_handling": "scipy NonlinearConstraint (Lampinen: feasible beats infeasible, then violation)"}
    lim_out = {"max_aw_m_s2": aw_lim, "aw_measure": aw_measure, "max_tyre_ratio": tyre_lim,
               "travel_margin_m": tm, "bump_stop_clearance_m": clearance, "load_margin": lm,
               "max_magnet_mass_kg": mmax, "frequency_band_Hz": [band[0], band[1] if math.isfinite(band[1]) else None],
               "mass_kg": m, "remanence_T": br, "grade": gname}
    evals_df = pd.DataFrame([e.row() for e in evals])
    if not evals_df.empty:
        ci = ev.names.index("comfort")
        evals_df["feasible_but_comfort"] = [bool(e.simulated and np.all(np.delete(e.g, ci) <= 0.0)) for e in evals]
        for j, name in enumerate(ev.names):
            evals_df[f"g_{name}"] = [float(e.g[j]) for e in evals]
    pareto = pareto_front(evals_df) if not evals_df.empty else evals_df
    runs = pd.DataFrame([{"evaluation": i, **r, "road_bound_W": float(bounds_w[j])}
                         for i, e in enumerate(evals) for j, r in enumerate(e.per_speed)])
    # the bound holds for a linear tyre in permanent contact, on average over a long road: a run without lift-off
    # that harvests more than it says means the record is too short to stand for the road
    over = runs[(runs["mean_load_power_W"] > runs["road_bound_W"]) & (runs["tyre_liftoff_samples"] == 0)] \
        if not runs.empty else runs
    if len(over):
        warnings.warn(
            f"{len(over)} of {len(runs)} runs harvest more than the road bound at their speed (up to "
            f"{float((over['mean_load_power_W'] / over['road_bound_W']).max()):.2f} x) with the tyre in contact: "
            f"the bound is a mean over a long road and {dur:g} s of record is too short to estimate it; lengthen "
            f"duration", PhysicsWarning, stacklevel=2)
    if best is None:
        result = DesignResult(False, msg_fail, {}, {}, pd.DataFrame(), math.nan, math.nan,
                              float(np.dot(wts, bounds_w)), math.nan, {}, evals_df, runs, pareto, pd.DataFrame(),
                              None, road_info, opt, lim_out)
        object.__setattr__(result, "_excitations", tuple(excs))
        if not allow_infeasible:
            raise PhysicsError(msg_fail)
        return result
    car = ev.car(best)
    per = pd.DataFrame(best.per_speed)
    per.insert(1, "speed_km_h", per["speed_m_per_s"] * 3.6)
    per.insert(2, "weight", wts)
    per["road_bound_W"] = bounds_w
    per["harvested_share_of_bound"] = per["mean_load_power_W"] / bounds_w
    statics = dict(best.statics)
    statics.update({"stiffness_N_per_m": float(car.suspension_stiffness),
                    "ride_frequency_Hz": float(car.body_frequency),
                    "wheel_hop_frequency_Hz": float(car.wheel_hop_frequency),
                    "damping_ratio": float(car.damping_ratio),
                    "moving_magnet_mass_kg": float(car.suspension_spring.moving_magnet_mass),
                    "stack_height_m": best.travel + 3.0 * best.thickness})
    params = {k: v for k, v in best.row().items()
              if k in ("radius_m", "thickness_m", "travel_m", "k_t_N_per_A", "r_coil_ohm", "r_load_ohm",
                       "c_mech_N_s_per_m", "c_elec_N_s_per_m")}
    cons = _constraint_table(best, ev, limits)
    bl = _baselines(car, excs, sp, wts, dur, st_, workers) if baselines else pd.DataFrame()
    wb = float(np.dot(wts, bounds_w))
    if feasible:
        msg = (f"best of {len(evals)} designs ({sum(e.simulated for e in evals)} simulated): R = {best.radius:.3f} m, "
               f"h = {best.thickness:.3f} m, L = {best.travel:.3f} m, K_t = {best.k_t:.1f} N/A, R_L = "
               f"{best.r_load:.2f} ohm, c_m = {best.c_mech:.0f} N s/m: {best.power:.1f} W harvested "
               f"({best.power / wb:.0%} of the {wb:.1f} W road bound), a_w = {best.aw:.3f} m/s^2, "
               f"{best.statics['magnet_mass_kg']:.0f} kg of NdFeB")
    else:
        msg = msg_fail
    result = DesignResult(bool(feasible), msg, params, statics, per, best.power, best.electrical, wb, best.aw, cons,
                          evals_df, runs, pareto, bl, car, road_info, opt, lim_out)
    object.__setattr__(result, "_excitations", tuple(excs))
    if not feasible and not allow_infeasible:
        raise PhysicsError(msg_fail)
    return result


_VARIABLES = {"radius_m": "whole mm", "thickness_m": "whole mm", "travel_m": "whole mm",
              "k_t_N_per_A": "log10", "r_load_ohm": "log10", "c_mech_N_s_per_m": "log10"}


def _constraint_table(e: _Eval, ev: _Evaluator, lim: dict) -> dict[str, dict[str, Any]]:
    need = lim["clearance"] + lim["travel_margin"]
    out = {
        "comfort": _cons(e.aw, lim["max_aw"], "m/s^2", upper=True, definition=CONSTRAINTS["comfort"]
                         + f" ({lim['aw_measure']} over the speeds)"),
        "travel": _cons(e.gap_margin, need, "m", upper=False, definition=CONSTRAINTS["travel"]),
        "road_holding": _cons(e.tyre_worst, lim["max_tyre_ratio"], "-", upper=True,
                              definition=CONSTRAINTS["road_holding"]),
        "load_margin": _cons(e.statics["load_margin"], lim["load_margin"], "-", upper=False,
                             definition=CONSTRAINTS["load_margin"]),
    }
    if lim["max_magnet_mass"] is not None:
        out["magnet_mass"] = _cons(e.statics["magnet_mass_kg"], lim["max_magnet_mass"], "kg", upper=True,
                                   definition=CONSTRAINTS["magnet_mass"])
    fn = e.statics["natural_frequency_Hz"]
    if lim["band"][0] > 0:
        out["frequency_min"] = _cons(fn, lim["band"][0], "Hz", upper=False, definition=CONSTRAINTS["frequency_min"])
    if math.isfinite(lim["band"][1]):
        out["frequency_max"] = _cons(fn, lim["band"][1], "Hz", upper=True, definition=CONSTRAINTS["frequency_max"])
    if any(r["status"] != "ok" for r in e.per_speed):
        out["travel"]["satisfied"] = False
    return out


_UNITS_OF = {"comfort": ("a_w", "m/s^2"), "travel": ("the smallest distance to a magnet face", "m"),
             "road_holding": ("the worst RMS dynamic tyre load ratio", ""), "load_margin": ("the load margin", ""),
             "magnet_mass": ("the magnet mass", "kg"), "frequency_min": ("f_n", "Hz"), "frequency_max": ("f_n", "Hz")}


def _limit_text(name: str, lim: dict) -> str:
    return {
        "comfort": f"a_w <= {lim['max_aw']:g} m/s^2 ({lim['aw_measure']})",
        "travel": f"{lim['travel_margin']:g} m clear of the bump stops (clearance {lim['clearance']:g} m)",
        "road_holding": f"RMS dynamic tyre load <= {lim['max_tyre_ratio']:.3g} x static",
        "load_margin": f"load margin >= {lim['load_margin']:g}",
        "magnet_mass": f"magnet mass <= {lim['max_magnet_mass']} kg",
        "frequency_min": f"f_n >= {lim['band'][0]:g} Hz",
        "frequency_max": f"f_n <= {lim['band'][1]:g} Hz",
    }[name]


def _best_value(name: str, e: _Eval, lim: dict) -> str:
    if name == "comfort":
        return f"a_w = {e.aw:.3f} m/s^2"
    if name == "travel":
        need = (lim["clearance"] + lim["travel_margin"]) * 1e3
        return f"{e.gap_margin * 1e3:.1f} mm to a magnet face (needs {need:g})"
    if name == "road_holding":
        return f"tyre-load ratio {e.tyre_worst:.3f}"
    if name == "load_margin":
        return f"load margin {e.statics['load_margin']:.2f}"
    if name == "magnet_mass":
        return f"{e.statics['magnet_mass_kg']:.1f} kg of magnets"
    return f"f_n = {e.statics['natural_frequency_Hz']:.2f} Hz"


def _infeasible_message(ev: _Evaluator, lim: dict) -> str:
    """Name the binding constraint(s): those that, ignored alone, leave some evaluated design feasible."""
    names = ev.names
    sims = [e for e in ev.archive if e.simulated]
    head = (f"no design among the {len(ev.archive)} evaluated ({len(sims)} simulated) meets every constraint")
    if not sims:
        return head + ": none passed the static constraints (load margin, budget, frequency band)"
    binding = []
    for j, name in enumerate(names):
        others = [e for e in sims if np.all(np.delete(e.g, j) <= 0.0)]
        if others:
            best = min(others, key=lambda e: e.g[j])
            binding.append(f"{_limit_text(name, lim)}: the best design meeting the other constraints has "
                           f"{_best_value(name, best, lim)} (R = {best.radius:.3f} m, h = {best.thickness:.3f} m, "
                           f"L = {best.travel:.3f} m, c_e = {best.k_t**2 / (best.r_coil + best.r_load):.0f} N s/m, "
                           f"c_m = {best.c_mech:.0f} N s/m)")
    if binding:
        return head + "; binding: " + "; ".join(binding)
    least = min(sims, key=lambda e: float(np.maximum(e.g, 0).sum()))
    viol = [_limit_text(n, lim) for n, v in zip(names, least.g, strict=True) if v > 0]
    return (head + "; no single constraint relaxed alone would admit an evaluated design; the least violating "
            "design misses " + ", ".join(viol) + " (relax them or search longer: more maxiter/popsize)")


def _baselines(car, excs, speeds, weights, duration, settle, workers) -> pd.DataFrame:
    """Conventional suspensions tuned to the design on the same roads; plus a passive one (no harvesting)."""
    from magspring.physics.springs import PolynomialSpring
    from magspring.solve.batch import run_batch
    from magspring.studies.compare import baseline_suspensions

    cars = {"magnetic (design)": car}
    cars.update({f"{k} spring, same coil": v for k, v in baseline_suspensions(car).items()})
    cars["passive linear (no harvesting)"] = car.with_suspension(PolynomialSpring(k1=car.suspension_stiffness,
                                                                                  name="linear coil spring"))
    pts = [(c, ex) for c in cars.values() for ex in excs]
    res = run_batch(pts, duration, settle=settle, workers=workers)
    rows = []
    ns = len(excs)
    for i, name in enumerate(cars):
        rr = res[i * ns:(i + 1) * ns]
        p = np.array([_num(r.summary.get("mean_load_power_W")) for r in rr])
        aw = np.array([_num(r.summary.get("a_w_m_s2")) for r in rr])
        tr = np.array([_num(r.summary.get("tyre_load_ratio_rms")) for r in rr])
        gm = np.array([_num(r.summary.get("gap_margin_m")) for r in rr])
        rows.append({"suspension": name, "mean_load_power_W": float(np.dot(weights, np.nan_to_num(p))),
                     "a_w_exposure_m_s2": float(np.sqrt(np.dot(weights, aw**2))),
                     "a_w_worst_m_s2": float(np.max(aw)), "tyre_load_ratio_rms_worst": float(np.max(tr)),
                     "gap_margin_min_m": float(np.min(gm)),
                     "status": ",".join(sorted({r.status for r in rr}))})
    return pd.DataFrame(rows).set_index("suspension")


# ======================================================================================================================
# trade-off
# ======================================================================================================================
def pareto_front(evaluations: pd.DataFrame, *, power: str = "mean_load_power_W", comfort: str = "a_w_m_s2",
                 constraints: Sequence[str] | None = None) -> pd.DataFrame:
    """Non-dominated designs: no other design has both more ``power`` and less ``comfort`` (a_w).

    Parameters
    ----------
    evaluations : pandas.DataFrame
        Designs with columns ``power`` [W] and ``comfort`` [m/s^2] (e.g. :attr:`DesignResult.evaluations`).
    power, comfort : str, optional
        Column names [-].
    constraints : sequence of str, optional
        Boolean columns that must be True for a design to count [-]. Default: for a DesignResult table, the
        designs that meet every constraint except comfort (column ``feasible_but_comfort``) if present.

    Returns
    -------
    pandas.DataFrame
        The front, sorted by increasing a_w (and so increasing power).
    """
    df = evaluations
    if df.empty:
        return df.copy()
    for c in (power, comfort):
        if c not in df.columns:
            raise InputError(f"evaluations has no column {c!r}")
    mask = np.isfinite(df[power].to_numpy(dtype=float)) & np.isfinite(df[comfort].to_numpy(dtype=float))
    cols = list(constraints) if constraints is not None else (
        ["feasible_but_comfort"] if "feasible_but_comfort" in df.columns else [])
    for c in cols:
        mask &= df[c].to_numpy(dtype=bool)
    sub = df[mask].sort_values([comfort, power], ascending=[True, False], kind="stable")
    keep, best = [], -math.inf
    for i, p in zip(sub.index, sub[power].to_numpy(dtype=float), strict=True):
        if p > best:
            keep.append(i)
            best = p
    return sub.loc[keep].reset_index(drop=True)


def plot_tradeoff(result: DesignResult, ax=None):
    """Harvested power [W] against ride comfort a_w [m/s^2]: every evaluated design, the Pareto front, the best
    design, the conventional baselines, the comfort limit and the physical road bound.

    Parameters
    ----------
    result : DesignResult
        From :func:`optimise_design` [-].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on [-] (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(10.0, 5.2))
    else:
        fig = ax.figure
    measure = result.limits.get("aw_measure", "exposure")
    ev = result.evaluations
    xs: list[float] = [float(result.limits["max_aw_m_s2"])]
    if not ev.empty:
        sim = ev[ev["simulated"].astype(bool)]
        ok = sim[sim["feasible_but_comfort"].astype(bool)] if "feasible_but_comfort" in sim else sim
        bad = sim.drop(ok.index)
        ax.scatter(bad["a_w_m_s2"], bad["mean_load_power_W"], s=8, c="0.8", marker="x",
                   label="evaluated: travel or road holding violated")
        ax.scatter(ok["a_w_m_s2"], ok["mean_load_power_W"], s=12, c="0.45", label="evaluated: other constraints met")
        xs += list(ok["a_w_m_s2"].dropna())
    pf = result.pareto
    if not pf.empty:
        ax.plot(pf["a_w_m_s2"], pf["mean_load_power_W"], "-o", c="tab:blue", ms=4, label="Pareto front")
    if result.feasible:
        ax.plot([result.a_w_m_s2], [result.mean_load_power_W], "*", c="tab:red", ms=14, label="best design")
    markers = iter(["s", "D", "^", "v", "P"])
    for name, row in result.baselines.iterrows():
        if str(name).startswith("magnetic"):
            continue
        x = row["a_w_exposure_m_s2"] if measure == "exposure" else row["a_w_worst_m_s2"]
        xs.append(float(x))
        ax.plot([x], [row["mean_load_power_W"]], next(markers, "o"), ms=7, mfc="none", label=f"baseline: {name}")
    ax.axhline(result.road_bound_W, ls="--", c="k",
               label=f"road bound {result.road_bound_W:.0f} W\n(Zuo & Zhang: pi^2 k_t Gd(n0) n0^2 V)")
    ax.axvline(result.limits["max_aw_m_s2"], ls=":", c="tab:red",
               label=f"a_w limit {result.limits['max_aw_m_s2']:g} m/s^2")
    finite = [x for x in xs if np.isfinite(x)]
    ax.set_xlim(0.0, 1.25 * max(finite))
    ax.set_xlabel(f"ISO 2631-1 a_w of the body [m/s^2] ({measure} over the speeds)")
    ax.set_ylabel("mean harvested (load) power [W], time-weighted")
    r = result.road
    ax.set_title(f"{result.limits['mass_kg']:g} kg corner, {r['road']}, "
                 f"{', '.join(f'{v:.0f}' for v in r['speeds_km_h'])} km/h")
    ax.set_ylim(bottom=0.0, top=1.1 * result.road_bound_W)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    return fig

