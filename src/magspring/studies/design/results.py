"""What a design search returns: the best design, its constraint table with margins, the trade-off and files.

:class:`DesignResult` (the best design of :func:`magspring.studies.design.optimise_design`, its metrics, margins,
evaluations, runs, baselines and provenance, as a dict or an xarray dataset), :func:`pareto_front` (the power vs
a_w front) and the constraint tables and messages of a search. Drawing and writing the files are in
:mod:`magspring.report.design_plots`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from magspring._moved import moved_function
from magspring.errors import InputError, PhysicsError
from magspring.studies.design.evaluate import _excitations, _num, _synth_road

if TYPE_CHECKING:
    from magspring.studies.design.evaluate import _Eval, _Evaluator

__all__ = ["CONSTRAINTS", "DesignResult", "pareto_front"]

CONSTRAINTS: dict[str, str] = {
    "load_margin": "largest static load of the spring / corner weight >= load_margin, at max_temperature [-]",
    "demag_margin": "demagnetisation margin 1 - H_rev / H_cj(T_max) >= 0 in all three magnets at max_temperature, "
                    "at the static gap and where the bump stops engage [-]",
    "magnet_mass": "NdFeB mass of the three magnets (with coil='winding': plus the winding's copper) <= "
                   "max_magnet_mass [kg]",
    "frequency_min": "spring natural frequency >= frequency band minimum [Hz]",
    "frequency_max": "spring natural frequency <= frequency band maximum [Hz]",
    "comfort": "ISO 2631-1 a_w of the body <= max_aw [m/s^2]",
    "travel": "smallest distance of the moving magnet to a magnet face >= bump-stop clearance + travel_margin [m] "
              "(the stops are never touched)",
    "road_holding": "RMS dynamic tyre load / static tyre load <= max_tyre_ratio at every speed [-]",
    "coil_current_density": "coil='winding': RMS current density in the copper (from the mean electrical power) <= "
                            "the winding's continuous limit at every speed [A/m^2]",
    "coil_temperature": "coil='winding': steady winding temperature (max_temperature ambient + the rise of its mean "
                        "copper loss at natural convection) <= its insulation limit at every speed [C]",
}
"""Optimisation constraints, by name, with their definitions."""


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
        ``satisfied``, ``definition``; comfort and road holding add ``standard_error`` (of the value, from the runs'
        batch means), ``confidence`` and ``upper_confidence_bound`` (``value + z standard_error``), on which they are
        judged (``margin`` is then the limit less the bound).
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
        The constraint limits used [SI units in the keys], with the grade(s), ``temperature_C`` and
        ``max_temperature_C`` [C].
    demag : dict
        Demagnetisation of the design at ``max_temperature`` [-] (SI units in the keys): ``grade``, ``hcj_A_per_m``,
        ``gaps_m`` checked (hot static gap, bottom and top stop engagement), ``axis_margin`` (the search's screen),
        ``margin`` (full-face :func:`~magspring.physics.demag.demagnetisation`), where it is worst
        (``worst_magnet``, ``worst_gap``, ``worst_y_m``, ``worst_r_m``, ``worst_z_m``, ``where``),
        ``face_worse_than_axis`` and the designs ``rejected`` by the full-face check.
    coil : dict
        The coil [SI units in the keys]: ``model`` ("constant": ``k_t_N_per_A``, ``r_coil_ohm``; "winding": the
        chosen winding's turns, wire diameter, radii, length, resistance, copper mass, inductance, ``K_t`` at the
        static gap and over it +- 40 mm, worst current density and coil temperature with their limits; see
        :mod:`magspring.studies.design.coil`).
    energy : dict
        The design on a vehicle [-] (SI and Wh/km in the keys) (:meth:`DesignEnergy.as_dict
        <magspring.studies.design.net.DesignEnergy.as_dict>`; empty with ``vehicle=None``): ``vehicle``,
        ``harvest_wh_per_km``, ``mass_cost_wh_per_km``, ``net_wh_per_km``, ``added_mass_kg``, ``unsprung_added_kg``,
        ``sprung_added_kg``, ``wheel_hop_Hz``, ``costs_more_than_it_harvests``, ``flag``, ``copper_source``,
        ``budget`` (every component: name, mass, side, source), ``per_speed`` and ``leaves_out``.
    prescreen : pandas.DataFrame or None
        ``prescreen="spectral"`` (:mod:`magspring.studies.design.prescreen`) [-]: every screened candidate (SI units
        in the column names), its ``rank``, the spectral figures (``spectral_mean_load_power_W``, ``spectral_a_w_m_s2``,
        ``spectral_tyre_load_ratio_rms_worst``, ``spectral_gap_margin_min_m``, ``spectral_feasible``,
        ``spectral_valid``; the feasibility and ``rank`` after the screen's calibration) and for the ``confirmed``
        ones their ``confirmation_round`` (1 or 2) and the time-domain figures (``time_*``, with the upper confidence
        bounds the constraints are judged on); None otherwise.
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
    demag: dict[str, Any] = field(default_factory=dict)
    coil: dict[str, Any] = field(default_factory=dict)
    energy: dict[str, Any] = field(default_factory=dict)
    prescreen: pd.DataFrame | None = None
    _excitations: tuple = field(default=(), init=False, repr=False, compare=False)

    def _energy(self, key: str) -> float:
        return float(self.energy.get(key, math.nan))

    @property
    def mean_load_power_W_se(self) -> float:
        """Standard error [W] of :attr:`mean_load_power_W` on the search's record (batch means of each speed's run,
        ``sqrt(sum w_i^2 SE_i^2)``): the resolution with which the search told designs apart; NaN without it."""
        df = self.per_speed
        if df is None or "mean_load_power_W_se" not in getattr(df, "columns", ()):
            return math.nan
        w = df["weight"].to_numpy(float)
        return float(np.sqrt(np.sum(w**2 * df["mean_load_power_W_se"].to_numpy(float) ** 2)))

    @property
    def net_wh_per_km(self) -> float:
        """Harvest less what the design's mass costs on :attr:`energy`'s vehicle [Wh/km] (NaN without one)."""
        return self._energy("net_wh_per_km")

    @property
    def harvest_wh_per_km(self) -> float:
        """Harvested energy per km of the speeds' driving mix, battery or fuel side [Wh/km]."""
        return self._energy("harvest_wh_per_km")

    @property
    def mass_cost_wh_per_km(self) -> float:
        """Propulsion energy the design's added mass costs [Wh/km]."""
        return self._energy("mass_cost_wh_per_km")

    @property
    def added_mass_kg(self) -> float:
        """Mass of the whole device [kg]."""
        return self._energy("added_mass_kg")

    @property
    def unsprung_added_kg(self) -> float:
        """The device's unsprung mass [kg]."""
        return self._energy("unsprung_added_kg")

    @property
    def wheel_hop_Hz(self) -> float:
        """Wheel-hop frequency with the device's unsprung parts on the wheel [Hz]."""
        return self._energy("wheel_hop_Hz")

    @property
    def costs_more_than_it_harvests(self) -> bool:
        """True when the design's mass costs more energy per km than it harvests [-]."""
        return bool(self.energy.get("costs_more_than_it_harvests", False))

    def net_ranking(self, n: int | None = None) -> pd.DataFrame:
        """The feasible designs evaluated, by net energy per km, best first
        (:func:`~magspring.studies.design.net.net_ranking`).

        Parameters
        ----------
        n : int, optional
            Rows to keep [-] (default all).
        """
        from magspring.studies.design.net import net_ranking

        return net_ranking(self.evaluations, n)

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
            "mean_load_power_W_se": self.mean_load_power_W_se,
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
            "demagnetisation": dict(self.demag),
            "coil": dict(self.coil),
            "energy": dict(self.energy),
            **({} if self.prescreen is None else {"prescreen_confirmed": self.prescreen[
                self.prescreen["confirmed"]].to_dict(orient="records")}),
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
            from :class:`~magspring.physics.spring.MagneticSpring` itself (load margin at ``max_temperature``), and
            ``demagnetisation`` (the full-face check at ``max_temperature`` at the gaps of :attr:`demag`, a dict).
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
        from dataclasses import replace

        spring = self.car.suspension_spring
        mass = float(self.car.sprung_mass)
        hot = replace(spring, temperature=float(lim.get("max_temperature_C", spring.temperature)))
        cons["load_margin"] = _cons(hot.max_load / (mass * float(self.car.g)), lim["load_margin"], "-",
                                    upper=False, definition=CONSTRAINTS["load_margin"])
        demag = None
        if self.demag.get("gaps_m"):
            from magspring.physics.demag import demagnetisation

            demag = demagnetisation(hot, self.demag["gaps_m"])
            if lim.get("demag_constraint"):
                cons["demag_margin"] = _cons(demag.worst_margin, 0.0, "-", upper=False,
                                             definition=CONSTRAINTS["demag_margin"])
        if lim.get("max_magnet_mass_kg") is not None:
            cons["magnet_mass"] = _cons(spring.magnet_mass + self.coil.get("copper_mass_kg", 0.0),
                                        lim["max_magnet_mass_kg"], "kg", upper=True,
                                        definition=CONSTRAINTS["magnet_mass"])
        lo, hi = lim["frequency_band_Hz"]
        fn = spring.natural_frequency(mass, g=float(self.car.g))
        if lo > 0:
            cons["frequency_min"] = _cons(fn, lo, "Hz", upper=False, definition=CONSTRAINTS["frequency_min"])
        if hi is not None:
            cons["frequency_max"] = _cons(fn, hi, "Hz", upper=True, definition=CONSTRAINTS["frequency_max"])
        return {"per_speed": df, "mean_load_power_W": float(np.dot(w, df["mean_load_power_W"])),
                "mean_electrical_power_W": float(np.dot(w, df["mean_electrical_power_W"])), "a_w_m_s2": aw_m,
                "road_bound_W": self.road_bound_W if road is None else None, "constraints": cons,
                "demagnetisation": None if demag is None else demag.as_dict()}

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
                 "optimiser_json": _json(self.optimiser), "limits_json": _json(self.limits),
                 "demag_json": _json(self.demag), "energy_json": _json(self.energy)}
        from magspring import __version__

        attrs["magspring_version"] = __version__
        return xr.Dataset(data, attrs=attrs)

    def plot(self, ax=None):
        """Power vs a_w trade-off. Deprecated: call :func:`magspring.report.design_plots.plot_tradeoff`.

        .. deprecated:: 0.3
            Drawing moved up to :mod:`magspring.report.design_plots`; this method warns and delegates to
            :func:`~magspring.report.design_plots.plot_tradeoff` (it is removed in magspring 0.4).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on [-] (default: a new figure).

        Returns
        -------
        matplotlib.figure.Figure
        """
        return moved_function("magspring.studies.design.DesignResult.plot", "magspring.report.design_plots",
                              "plot_tradeoff")(self, ax=ax)

    def write(self, out_dir: str | os.PathLike) -> dict[str, str]:
        """Write the design's files and ``tradeoff.png``. Deprecated: call ``report.design_plots.write_design``.

        .. deprecated:: 0.3
            Writing the files moved up to :mod:`magspring.report.design_plots` with the drawing of
            ``tradeoff.png``; this method warns and delegates to :func:`~magspring.report.design_plots.write_design`
            (it is removed in magspring 0.4).

        Parameters
        ----------
        out_dir : str or os.PathLike
            Existing or new folder [-] (created if its parent exists).

        Returns
        -------
        dict
            Paths written, by kind.
        """
        return moved_function("magspring.studies.design.DesignResult.write", "magspring.report.design_plots",
                              "write_design")(self, out_dir)


def _json(obj: Any) -> str:
    import json

    from magspring.io.results import to_jsonable

    return json.dumps(to_jsonable(obj), allow_nan=False)


def _cons(value: float, limit: float, unit: str, *, upper: bool, definition: str = "", se: float | None = None,
          bound: float | None = None, confidence: float | None = None) -> dict[str, Any]:
    """One constraint's entry; with ``bound`` (an upper confidence bound of the expected value, ``value + z se``)
    it is judged on the bound, as the search judges it, and ``margin`` is measured from the bound."""
    judged = value if bound is None else bound
    margin = (limit - judged) if upper else (judged - limit)
    ok = bool(np.isfinite(judged) and margin >= 0.0)
    out = {"value": float(value), "limit": float(limit), "margin": float(margin), "unit": unit,
           "satisfied": ok, "kind": "upper limit" if upper else "lower limit", "definition": definition}
    if bound is not None:
        out.update({"standard_error": float(se if se is not None else 0.0), "confidence": confidence,
                    "upper_confidence_bound": float(bound)})
    return out


def _constraint_table(e: _Eval, ev: _Evaluator, lim: dict) -> dict[str, dict[str, Any]]:
    need = lim["clearance"] + lim["travel_margin"]
    out = {
        "comfort": _cons(e.aw, lim["max_aw"], "m/s^2", upper=True, definition=CONSTRAINTS["comfort"]
                         + f" ({lim['aw_measure']} over the speeds)", se=e.aw_se, bound=e.aw_bound,
                         confidence=lim.get("confidence")),
        "travel": _cons(e.gap_margin, need, "m", upper=False, definition=CONSTRAINTS["travel"]),
        "road_holding": _cons(e.tyre_worst, lim["max_tyre_ratio"], "-", upper=True,
                              definition=CONSTRAINTS["road_holding"], se=e.tyre_se, bound=e.tyre_bound,
                              confidence=lim.get("confidence")),
        "load_margin": _cons(e.statics["load_margin"], lim["load_margin"], "-", upper=False,
                             definition=CONSTRAINTS["load_margin"]),
    }
    if "demag_margin" in ev.names:
        out["demag_margin"] = _cons(e.statics["demag_margin"], 0.0, "-", upper=False,
                                    definition=CONSTRAINTS["demag_margin"])
    if lim["max_magnet_mass"] is not None:
        out["magnet_mass"] = _cons(e.statics["magnet_mass_kg"] + e.statics.get("copper_mass_kg", 0.0),
                                   lim["max_magnet_mass"], "kg", upper=True, definition=CONSTRAINTS["magnet_mass"])
    if e.winding is not None:
        out["coil_current_density"] = _cons(e.copper.get("current_density", math.inf),
                                            e.winding.current_density_limit, "A/m^2", upper=True,
                                            definition=CONSTRAINTS["coil_current_density"])
        out["coil_temperature"] = _cons(e.copper.get("temperature", math.inf), e.winding.max_temperature, "C",
                                        upper=True, definition=CONSTRAINTS["coil_temperature"])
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
             "demag_margin": ("the demagnetisation margin", ""),
             "magnet_mass": ("the magnet mass", "kg"), "coil_current_density": ("the coil current density", "A/m^2"),
             "coil_temperature": ("the coil temperature", "C"), "frequency_min": ("f_n", "Hz"),
             "frequency_max": ("f_n", "Hz")}


def _limit_text(name: str, lim: dict) -> str:
    return {
        "comfort": f"a_w <= {lim['max_aw']:g} m/s^2 ({lim['aw_measure']})",
        "travel": f"{lim['travel_margin']:g} m clear of the bump stops (clearance {lim['clearance']:g} m)",
        "road_holding": f"RMS dynamic tyre load <= {lim['max_tyre_ratio']:.3g} x static",
        "load_margin": f"load margin >= {lim['load_margin']:g} at {lim.get('max_temperature', 20.0):g} C",
        "demag_margin": (f"demagnetisation margin >= 0 at {lim.get('max_temperature', 20.0):g} C (reverse field "
                         f"below the grade's H_cj at the static gap and the bump stops)"),
        "magnet_mass": f"magnet mass <= {lim['max_magnet_mass']} kg",
        "coil_current_density": "coil current density <= the winding's continuous limit at every speed",
        "coil_temperature": "coil temperature <= its insulation limit at every speed",
        "frequency_min": f"f_n >= {lim['band'][0]:g} Hz",
        "frequency_max": f"f_n <= {lim['band'][1]:g} Hz",
    }[name]


def _best_value(name: str, e: _Eval, lim: dict) -> str:
    conf = lim.get("confidence")
    if name == "comfort":
        return f"a_w = {e.aw:.3f} m/s^2" + (f" (upper {conf:.0%} bound {e.aw_bound:.3f})" if conf and conf > 0.5
                                            and math.isfinite(e.aw_bound) else "")
    if name == "travel":
        need = (lim["clearance"] + lim["travel_margin"]) * 1e3
        return f"{e.gap_margin * 1e3:.1f} mm to a magnet face (needs {need:g})"
    if name == "road_holding":
        return f"tyre-load ratio {e.tyre_worst:.3f}" + (f" (upper {conf:.0%} bound {e.tyre_bound:.3f})"
                                                        if conf and conf > 0.5 and math.isfinite(e.tyre_bound) else "")
    if name == "load_margin":
        return f"load margin {e.statics['load_margin']:.2f}"
    if name == "magnet_mass":
        cu = e.statics.get("copper_mass_kg")
        return f"{e.statics['magnet_mass_kg']:.1f} kg of magnets" + (f" + {cu:.1f} kg of copper" if cu else "")
    if name == "coil_current_density":
        return f"{e.copper.get('current_density', math.inf) / 1e6:.3g} A/mm^2"
    if name == "coil_temperature":
        return f"coil at {e.copper.get('temperature', math.inf):.4g} C"
    if name == "demag_margin":
        return f"demagnetisation margin {e.statics['demag_margin']:.3f} ({e.grade})"
    return f"f_n = {e.statics['natural_frequency_Hz']:.2f} Hz"


_RUN_CONSTRAINTS = ("comfort", "travel", "road_holding", "coil_current_density", "coil_temperature")
"""Constraints known only after the runs."""


def _infeasible_message(ev: _Evaluator, lim: dict) -> str:
    """Name the binding constraint(s): those that, ignored alone, leave some evaluated design feasible."""
    names = ev.names
    sims = [e for e in ev.archive if e.simulated]
    head = (f"no design among the {len(ev.archive)} evaluated ({len(sims)} simulated) meets every constraint")
    if not sims:
        static = [j for j, n in enumerate(names) if n not in _RUN_CONSTRAINTS]
        binding = []
        for j in static:
            others = [e for e in ev.archive if all(e.g[i] <= 0.0 for i in static if i != j)]
            if others:
                best = min(others, key=lambda e: e.g[j])
                binding.append(f"{_limit_text(names[j], lim)}: the best design meeting the other static constraints "
                               f"has {_best_value(names[j], best, lim)} (R = {best.radius:.3f} m, h = "
                               f"{best.thickness:.3f} m, L = {best.travel:.3f} m)")
        return (head + ": none passed the static constraints (load margin, demagnetisation, budget, frequency band)"
                + ("; binding: " + "; ".join(binding) if binding else ""))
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
