"""The coil of a design search when it is a declared winding (``optimise_design(..., coil="winding")``).

Each candidate's coil is a :class:`~magspring.physics.winding.Winding` around its moving magnet: inner radius =
magnet radius + a stated clearance (guide tube and running clearance; default 5 mm), two counter-wound sections
joined at the moving magnet's centre at the static gap (``y0 + h/2``, the standard arrangement for a moving magnet),
fill factor 0.6. Its radial build [m] and axial length (a multiple of the magnet thickness [-]) are design
variables. The wire diameter is derived, not searched: for a fixed winding cross-section the number of turns N
scales ``K_t`` as N and ``R_coil`` as N^2, so ``K_t^2 / R_coil`` (the motor constant), the copper mass and the
current density at a given copper loss (``J = sqrt(P_c f A / (rho l_turn)) / (f A)`` per ampere-turn) depend on the
cross-section alone; the dynamics depend on ``K_t^2 / (R_c + R_L)`` and the load share ``R_L / (R_c + R_L)``, i.e. on
the motor constant and the ratio ``R_L / R_c``. The wire size is therefore a flat direction once ``R_L`` is free:
it is set so that the winding's resistance at the operating temperature is the target ``r_coil`` (the nearest
whole number of turns per section), and ``R_L`` stays a variable.

From the winding: ``K_t(y0)`` (:meth:`Winding.coupling`, the field integral, ~1 ms per candidate) and, by default
(``coupling="table"``), ``K_t(y)`` on a 65-node gap table that the runs use
(:class:`~magspring.physics.device.DeviceTables`; ~60 ms per simulated candidate). ``coupling="static"`` runs the
constant ``K_t(y0)`` instead: measured on the quick search's winding (1.65 magnet thicknesses long, K_t down to 18 %
at +-40 mm) that overstates the harvested power ~3x, and the search then favours short windings; it is kept to show
that. No inductance in the runs (as the medium-car preset). ``R_coil``, the copper mass (added to the magnet mass
under ``max_magnet_mass``) and, from
each run's mean electrical power ``P_e`` [W], the RMS current ``I = sqrt(P_e / (R_c + R_L))``, the coil loss
``P_e R_c / (R_c + R_L)``, the current density ``I / A_wire`` against the winding's continuous limit
(:data:`~magspring.physics.winding.CURRENT_DENSITY_LIMIT`) and the steady coil temperature (ambient = the maximum
magnet temperature, plus :meth:`Winding.temperature_rise` at natural convection) against its insulation limit
(class F, 155 C), at the worst speed (a car may cruise at any of them for hours).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from magspring._validate import check_positive
from magspring.errors import InputError
from magspring.physics.winding import (
    COPPER_RESISTIVITY,
    COPPER_TEMPERATURE_COEFFICIENT,
    INSULATION_CLASS_F,
    NATURAL_CONVECTION,
    Winding,
)

COIL_MODELS: tuple[str, ...] = ("constant", "winding")
"""Coil technologies of the design search [-]: ``constant`` (K_t searched, R_coil from the motor constant) and
``winding`` (a declared winding sized by the search)."""

DEFAULT_COIL_CLEARANCE: float = 0.005
"""Radial clearance between the moving magnet and the winding's bore (guide tube and running clearance) [m]."""

STROKE_SPAN: float = 0.04
"""Half-width of the stroke over which the chosen winding's K_t(y) is reported [m]."""

TABLE_NODES: int = 65
"""Nodes of the K_t(y) table over [0, L] the runs use [-] (~6 mm apart for L = 0.4 m)."""

FILL_FACTOR: float = 0.6
"""Copper fill of the searched windings [-] (layer-wound round wire)."""


def check_coil(coil: str) -> str:
    """The coil model name, or a clear :class:`InputError` [-]."""
    name = str(coil).strip().lower() if isinstance(coil, str) else coil
    if name not in COIL_MODELS:
        raise InputError(f"coil must be one of {', '.join(repr(c) for c in COIL_MODELS)}, got {coil!r}; 'constant' "
                         f"searches K_t with R_coil from the motor constant, 'winding' sizes a declared winding")
    return name


@dataclass(frozen=True)
class WindingTechnology:
    """How the search turns a candidate into a winding and checks its copper (internal to the design package).

    Attributes
    ----------
    clearance : float
        Magnet radius to winding bore [m].
    r_coil : float
        Target resistance of the winding at ``temperature`` [ohm] (sets the wire diameter).
    temperature : float
        Winding temperature for its resistance [C] (the operating temperature).
    ambient : float
        Ambient of the thermal check [C] (the maximum temperature).
    convection : float
        Surface heat-transfer coefficient [W/(m^2 K)].
    """

    clearance: float
    r_coil: float
    temperature: float
    ambient: float
    convection: float = NATURAL_CONVECTION
    coupling: str = "table"

    def __post_init__(self) -> None:
        if self.coupling not in ("table", "static"):
            raise InputError(f"coil_coupling must be 'table' (K_t(y) in the runs) or 'static' (K_t(y0)), got "
                             f"{self.coupling!r}")
        check_positive("coil_clearance", self.clearance, "[m]")
        check_positive("r_coil", self.r_coil, "[ohm]")
        if self.ambient >= INSULATION_CLASS_F:
            raise InputError(f"max_temperature {self.ambient:g} C leaves the winding no temperature rise below its "
                             f"insulation limit {INSULATION_CLASS_F:g} C (class F); lower it")

    def winding(self, radius: float, thickness: float, y0: float, build: float, length: float) -> Winding:
        """The two-section winding of a candidate, its wire sized for :attr:`r_coil` [-].

        Parameters
        ----------
        radius, thickness : float
            Moving magnet radius and thickness [m].
        y0 : float
            Static gap [m] (the joint goes to ``y0 + thickness / 2``).
        build, length : float
            Radial build and axial length of the whole winding [m].
        """
        ri = float(radius) + self.clearance
        ro = ri + float(build)
        a_sec = float(build) * float(length) / 2.0
        rho = COPPER_RESISTIVITY * (1.0 + COPPER_TEMPERATURE_COEFFICIENT * (self.temperature - 20.0))
        l_turn = math.pi * (ri + ro)
        # R = rho l_turn (2 N_s) / A_w with A_w = f A_sec / N_s  ->  N_s = sqrt(R f A_sec / (2 rho l_turn))
        n_s = max(1, round(math.sqrt(self.r_coil * FILL_FACTOR * a_sec / (2.0 * rho * l_turn))))
        a_w = FILL_FACTOR * a_sec / n_s * (1.0 - 1e-9)
        return Winding(inner_radius=ri, outer_radius=ro, length=float(length), centre=float(y0) + 0.5 * thickness,
                       sections=2, wire_diameter=math.sqrt(4.0 * a_w / math.pi), fill_factor=FILL_FACTOR,
                       temperature=self.temperature)

    def device(self, w: Winding, spring):
        """The :class:`~magspring.physics.device.DeviceTables` of ``K_t(y)`` for the runs, or None (static) [-]."""
        if self.coupling != "table":
            return None
        from magspring.physics.device import DeviceTables

        gap = np.linspace(0.0, float(spring.travel), TABLE_NODES)
        return DeviceTables(gap=gap, k_t=w.coupling(spring, gap), winding=w)

    def copper(self, w: Winding, r_load: float, rows: list[dict[str, Any]]) -> dict[str, float]:
        """Add the copper figures of each run to ``rows`` (in place) and return the worst over the speeds.

        Per run: ``coil_current_A_rms`` [A], ``coil_current_density_A_per_m2`` [A/m^2], ``coil_loss_W`` [W],
        ``coil_temperature_C`` [C] from ``mean_electrical_power_W`` (module docstring).
        """
        r_c = w.resistance
        for r in rows:
            pe = r.get("mean_electrical_power_W")
            pe = float(pe) if pe is not None and math.isfinite(pe) else math.nan
            i = math.sqrt(max(pe, 0.0) / (r_c + r_load)) if math.isfinite(pe) else math.nan
            loss = pe * r_c / (r_c + r_load)
            r["coil_current_A_rms"] = i
            r["coil_current_density_A_per_m2"] = i / w.wire_area
            r["coil_loss_W"] = loss
            r["coil_temperature_C"] = (self.ambient + float(w.temperature_rise(loss, self.convection))
                                       if math.isfinite(loss) else math.nan)
        j = np.array([r["coil_current_density_A_per_m2"] for r in rows])
        t = np.array([r["coil_temperature_C"] for r in rows])
        ok = np.all(np.isfinite(j)) and np.all(np.isfinite(t))
        return {"current_density": float(j.max()) if ok else math.inf,
                "temperature": float(t.max()) if ok else math.inf}

    def constraints(self, w: Winding, worst: dict[str, float]) -> dict[str, float]:
        """Normalised constraints (<= 0 met) of the copper: current density and coil temperature [-]."""
        allowed = w.max_temperature - self.ambient
        g = {"coil_current_density": worst["current_density"] / w.current_density_limit - 1.0,
             "coil_temperature": (worst["temperature"] - self.ambient) / allowed - 1.0}
        return {k: v if math.isfinite(v) else 10.0 for k, v in g.items()}

    def describe(self, w: Winding, spring, y0: float, r_load: float, worst: dict[str, float],
                 excursion: float = math.nan) -> dict[str, Any]:
        """The chosen winding's figures [SI units in the keys], with ``K_t(y)`` over ``y0 +- 40 mm`` and at the
        largest excursion from the static gap the runs reached (``excursion`` [m]); the runs held ``K_t(y0)``."""
        off = np.linspace(-STROKE_SPAN, STROKE_SPAN, 9)
        ys = y0 + off
        keep = (ys >= 0.0) & (ys <= float(spring.travel))
        kt = w.coupling(spring, ys[keep])
        k0 = float(w.coupling(spring, y0))
        ex = float(excursion)
        k_ex = (float(np.min(w.coupling(spring, np.clip([y0 - ex, y0 + ex], 0.0, float(spring.travel))))) / k0
                if math.isfinite(ex) else math.nan)
        return {
            "model": "winding", "sections": w.sections, "turns": w.turns, "turns_per_section": w.turns_per_section,
            "wire_diameter_m": float(w.wire_diameter), "inner_radius_m": float(w.inner_radius),
            "outer_radius_m": float(w.outer_radius), "radial_build_m": float(w.outer_radius - w.inner_radius),
            "length_m": float(w.length), "centre_m": float(w.centre), "clearance_m": self.clearance,
            "fill_factor": float(w.fill_factor), "temperature_C": float(w.temperature),
            "resistance_ohm": float(w.resistance), "resistance_target_ohm": self.r_coil, "r_load_ohm": float(r_load),
            "copper_mass_kg": float(w.copper_mass), "inductance_H": float(w.inductance),
            "inductance_in_runs": False, "static_gap_m": float(y0), "k_t_static_N_per_A": k0,
            "stroke_offsets_m": off[keep].tolist(), "k_t_stroke_N_per_A": kt.tolist(),
            "k_t_stroke_min_ratio": float(kt.min() / k0) if kt.size else math.nan,
            "largest_excursion_m": ex, "k_t_at_largest_excursion_ratio": k_ex,
            "current_density_worst_A_per_m2": worst["current_density"],
            "current_density_limit_A_per_m2": float(w.current_density_limit),
            "coil_temperature_worst_C": worst["temperature"], "ambient_C": self.ambient,
            "temperature_limit_C": float(w.max_temperature), "convection_W_per_m2K": self.convection,
            "runs_use": ("K_t(y) on a 65-node gap table (DeviceTables), no inductance" if self.coupling == "table"
                         else "constant K_t = K_t(y0), no inductance (the position dependence is reported only)"),
        }


def winding_text(c: dict[str, Any]) -> str:
    """One line for a message: ``"444 turns of 1.97 mm wire, 2.02 ohm, 9.8 kg Cu, K_t(y0) 75.3 N/A ..."``."""
    kt = c["k_t_stroke_N_per_A"]
    span = f" ({min(kt):.1f}-{max(kt):.1f} N/A over +-{STROKE_SPAN * 1e3:.0f} mm)" if kt else ""
    r = c.get("k_t_at_largest_excursion_ratio", math.nan)
    if math.isfinite(r) and r < 0.8 and c["runs_use"].startswith("constant"):  # the runs held K_t(y0): say so
        span += (f" [K_t falls to {r:.0%} of K_t(y0) at the largest excursion reached, "
                 f"+-{c['largest_excursion_m'] * 1e3:.0f} mm; the runs held K_t(y0): power optimistic for this coil]")
    return (f"winding {c['turns']} turns of {c['wire_diameter_m'] * 1e3:.3g} mm wire ({c['radial_build_m'] * 1e3:.1f}"
            f" x {c['length_m'] * 1e3:.0f} mm), {c['resistance_ohm']:.3g} ohm, {c['copper_mass_kg']:.1f} kg Cu, "
            f"K_t(y0) {c['k_t_static_N_per_A']:.1f} N/A{span}")
