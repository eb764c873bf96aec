"""Which three-magnet geometries carry a corner in a frequency band within a budget, and what binds when none do.

:func:`feasibility` solves a grid of geometries (radius R, thickness h, travel L; the two fixed magnets equal to the
moving one) at once with the exact force law (:func:`magspring.physics.statics.spring_statics`), checks each against
the load margin, the stroke either way, the natural-frequency band and the magnet-mass budget, and when nothing is
feasible names the binding constraint and computes the nearest miss ("needs L >= 0.84 m", "f_n >= 1.70 Hz at the
budget").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from magspring._validate import check_nonnegative, check_positive
from magspring.constants import G, remanence_of
from magspring.errors import InputError, PhysicsError
from magspring.physics.statics import spring_statics

__all__ = ["FeasibilityReport", "feasibility"]


def _grade_remanence(grade: str) -> float:
    """Nominal B_r [T] of :data:`magspring.constants.GRADES`, else the datasheet minimum of
    :data:`magspring.physics.materials.GRADES` (the high-coercivity grades SH, UH, EH)."""
    from magspring.constants import GRADES as NOMINAL
    from magspring.physics.materials import get_grade

    key = str(grade).strip().upper()
    return remanence_of(key) if key in NOMINAL else get_grade(key).br


def _resolve_remanence(grade: str | None, remanence: float | None) -> tuple[float, str | None]:
    if remanence is not None:
        if grade is not None and not math.isclose(_grade_remanence(grade), float(remanence)):
            raise InputError(f"give either grade ({grade!r}, B_r = {_grade_remanence(grade)} T) or remanence "
                             f"({remanence!r} T), not both")
        return check_positive("remanence", remanence, "[T]"), grade
    gname = "N52" if grade is None else str(grade).strip().upper()
    return _grade_remanence(gname), gname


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
