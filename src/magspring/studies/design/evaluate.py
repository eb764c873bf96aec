"""Evaluate candidate designs on one road record: the record at each speed, statics, springs, batches of runs.

The evaluator behind :func:`magspring.studies.design.optimise_design`: each population of designs gets its statics
at once (:func:`magspring.physics.statics.spring_statics`), only the designs that pass the static constraints are
simulated, all of them (every speed) in one :func:`magspring.solve.batch.run_batch` call, and every design is cached
by its key (geometry in whole millimetres, log10 of the coil, load and damping, the grade's index) and archived.

Temperatures: the statics and the runs use each candidate's grade at the operating temperature (the ride height is
set there); the load margin and the demagnetisation screen (:func:`magspring.physics.demag_screen.
axis_reverse_field`, at the hot static gap and the bump-stop engagement gaps) use it at the maximum temperature.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from magspring.errors import InputError, PhysicsError
from magspring.physics.demag_screen import axis_reverse_field
from magspring.physics.materials import get_grade, temperature_factor
from magspring.physics.statics import spring_statics


@dataclass(frozen=True)
class _GradeChoice:
    """One magnet grade of a search (internal): name, B_r at 20 C [T] and whether it is the grade's minimum."""

    name: str
    br20: float
    source: str  # "minimum" (the grade's datasheet minimum) or "nominal" / "given" (legacy remanence)

    def remanence(self, temperature: float) -> float:
        return self.br20 * temperature_factor(get_grade(self.name).alpha_br, temperature)

    def coercivity(self, temperature: float) -> float:
        return get_grade(self.name).coercivity(temperature)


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
    grade: str = ""
    simulated: bool = False
    per_speed: list[dict[str, Any]] = field(default_factory=list)
    power: float = 0.0
    electrical: float = 0.0
    aw: float = math.inf
    aw_exposure: float = math.inf
    aw_worst: float = math.inf
    tyre_worst: float = math.inf
    gap_margin: float = -math.inf
    power_se: float = 0.0  # standard error of the weighted load power on the record [W] (0: none, e.g. spectral)
    aw_se: float = 0.0  # standard error of ``aw`` [m/s^2]
    tyre_se: float = 0.0  # standard error of the binding speed's tyre-load ratio [-]
    aw_bound: float = math.inf  # the comfort constraint's value: (aw x calibration) + z x aw_se [m/s^2]
    tyre_bound: float = math.inf  # the road-holding constraint's value, likewise, worst over the speeds [-]
    g: np.ndarray = field(default_factory=lambda: np.zeros(0))
    note: str = ""
    winding: Any = None  # the candidate's Winding (coil="winding"), else None
    budget: Any = None  # (MassBudget, copper source) of the candidate once it is built as a car
    quarter_car: Any = None  # the candidate as a QuarterCar, once built (:meth:`_Evaluator.car`)
    copper: dict[str, float] = field(default_factory=dict)  # worst current density [A/m^2], coil temperature [C]

    @property
    def feasible(self) -> bool:
        return bool(self.simulated and np.all(self.g <= 0.0))

    def row(self) -> dict[str, Any]:
        out = {"grade": self.grade, "radius_m": self.radius, "thickness_m": self.thickness, "travel_m": self.travel,
               "k_t_N_per_A": self.k_t, "r_coil_ohm": self.r_coil, "r_load_ohm": self.r_load,
               "c_mech_N_s_per_m": self.c_mech, "c_elec_N_s_per_m": self.k_t**2 / (self.r_coil + self.r_load),
               **self.statics, "simulated": self.simulated, "mean_load_power_W": self.power if self.simulated
               else np.nan, "mean_electrical_power_W": self.electrical if self.simulated else np.nan,
               "a_w_m_s2": self.aw if self.simulated else np.nan,
               "a_w_exposure_m_s2": self.aw_exposure if self.simulated else np.nan,
               "a_w_worst_m_s2": self.aw_worst if self.simulated else np.nan,
               "tyre_load_ratio_rms_worst": self.tyre_worst if self.simulated else np.nan,
               "gap_margin_min_m": self.gap_margin if self.simulated else np.nan,
               "mean_load_power_W_se": self.power_se if self.simulated else np.nan,
               "a_w_m_s2_se": self.aw_se if self.simulated else np.nan,
               "tyre_load_ratio_rms_worst_se": self.tyre_se if self.simulated else np.nan,
               "feasible": self.feasible}
        w = self.winding
        if w is not None:
            out.update({"coil_radial_build_m": float(w.outer_radius - w.inner_radius), "coil_length_m": w.length,
                        "coil_turns": w.turns, "wire_diameter_m": w.wire_diameter,
                        "copper_mass_kg": w.copper_mass,
                        "coil_current_density_worst_A_per_m2": self.copper.get("current_density", np.nan),
                        "coil_temperature_worst_C": self.copper.get("temperature", np.nan)})
        return out


class _Evaluator:
    """Evaluates populations of designs: vectorised statics, cached springs, one batch of runs per population."""

    def __init__(self, *, mass, base, grades, temperature, max_temperature, coil_model, motor_constant, r_coil,
                 excitations, speeds, weights, duration, settle, limits, workers, winding=None, housing="wheel"):
        self.mass = mass
        self.housing = housing
        self.base = base
        self.grades: list[_GradeChoice] = list(grades)
        self.temperature = float(temperature)
        self.max_temperature = float(max_temperature)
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
        self.winding = winding  # WindingTechnology (coil="winding") or None
        # columns of a candidate vector: 6 variables, then the grade's index (several grades), then the coil length
        self.grade_col = 6 if len(self.grades) > 1 else None
        self.length_col = (7 if len(self.grades) > 1 else 6) if winding is not None else None
        self.names = self._names()

    def _names(self) -> list[str]:
        names = ["load_margin"]
        if self.lim.get("demag", True):
            names.append("demag_margin")
        if self.lim["max_magnet_mass"] is not None:
            names.append("magnet_mass")
        if self.lim["band"][0] > 0:
            names.append("frequency_min")
        if math.isfinite(self.lim["band"][1]):
            names.append("frequency_max")
        if self.winding is not None:
            names += ["coil_current_density", "coil_temperature"]
        return [*names, "comfort", "travel", "road_holding"]

    def key_of(self, x: np.ndarray) -> tuple:
        """The cache key of a candidate: geometry [mm], log10 of the coil variable (K_t [N/A], or the winding's
        radial build [m]), of R_L and c_m, the grade's index and (coil="winding") the coil length / thickness."""
        gi = int(round(x[self.grade_col])) if self.grade_col is not None else 0
        key = (int(round(x[0])), int(round(x[1])), int(round(x[2])), round(float(x[3]), 9), round(float(x[4]), 9),
               round(float(x[5]), 9), gi)
        return key if self.length_col is None else (*key, round(float(x[self.length_col]), 9))

    def stop_gaps(self, travel: float) -> tuple[float, float]:
        """Gaps [m] where the bump stops engage (the nearest approach the stops allow): clearance and L - clearance;
        with no bump stop, the nearest approach the travel constraint allows (travel_margin)."""
        c = self.lim["clearance"] if self.lim["clearance"] > 0 else self.lim["travel_margin"]
        return c, travel - c

    def coil_resistance(self, k_t: float) -> float:
        return k_t**2 / self.motor_constant if self.motor_constant is not None else self.r_coil

    def spring(self, key: tuple):
        from magspring.physics.spring import MagneticSpring

        gk = (*key[:3], key[6])
        sp = self.springs.get(gk)
        if sp is None:
            gr = self.grades[key[6]]
            sp = MagneticSpring(radius=gk[0] * 1e-3, thickness=gk[1] * 1e-3, travel=gk[2] * 1e-3, remanence=gr.br20,
                                grade=gr.name, temperature=self.temperature)
            self.springs[gk] = sp
        return sp

    def budget(self, e: _Eval):
        """The candidate's (MassBudget, copper source), computed once (:func:`magspring.studies.design.net.
        design_budget`: its magnets, its winding or one sized for its K_t and R_coil, the guide, the housing on the
        search's side and the converter)."""
        from magspring.studies.design.net import design_budget

        if e.budget is None:
            e.budget = design_budget(self.spring(e.key), static_gap=e.statics["static_gap_m"], winding=e.winding,
                                     k_t=e.k_t, r_coil=e.r_coil, housing=self.housing)
        return e.budget

    def car(self, e: _Eval):
        """The candidate as a quarter car: its coil (K_t, or its winding's K_t(y0) and K_t(y) table), no inductance,
        and its device's unsprung parts on the base car's wheel (:attr:`QuarterCar.wheel_mass`)."""
        from magspring.physics.transducer import Coil

        if e.quarter_car is not None:
            return e.quarter_car
        coil = Coil(k_t=e.k_t, r_coil=e.r_coil, r_load=e.r_load, inductance=0.0)
        sp = self.spring(e.key)
        budget, _src = self.budget(e)
        # the constant-K_t technology has no device tables (not the template's: its K_t(y) is another coil's)
        kw = {"device": None} if e.winding is None else {"device": self.winding.device(e.winding, sp)}
        e.quarter_car = replace(self.base, suspension_spring=sp, sprung_mass=self.mass, c_mech=e.c_mech,
                                coil=coil, c_elec=None, masses=budget,
                                unsprung_mass=float(self.base.wheel_mass) + float(budget.unsprung), **kw)
        return e.quarter_car

    def evaluate(self, X: np.ndarray) -> list[_Eval]:
        X = np.atleast_2d(np.asarray(X, dtype=float))
        keys = [self.key_of(x) for x in X]
        new = [k for k in dict.fromkeys(keys) if k not in self.cache]
        if new:
            self._evaluate_new(new)
        return [self.cache[k] for k in keys]

    def _evaluate_new(self, keys: list[tuple]) -> None:
        todo = self.prepare(keys)
        if todo:
            self.simulate(todo)

    def prepare(self, keys: list[tuple]) -> list[_Eval]:
        """Statics and static constraints of new designs (cached and archived); the ones that pass them, with
        their K_t where a winding sets it (those that cannot be built get a note and are left out)."""
        R = np.array([k[0] for k in keys]) * 1e-3
        h = np.array([k[1] for k in keys]) * 1e-3
        L = np.array([k[2] for k in keys]) * 1e-3
        st, hot, margin = self.statics(keys, R, h, L)
        weight = self.mass * float(self.base.g)
        todo: list[_Eval] = []
        lim = self.lim
        for i, k in enumerate(keys):
            kt, rl, cm = 10.0 ** k[3], 10.0 ** k[4], 10.0 ** k[5]
            stat = {"static_gap_m": float(st["static_gap_m"][i]),
                    "natural_frequency_Hz": float(st["natural_frequency_Hz"][i]),
                    "max_load_N": float(st["max_load_N"][i]), "load_margin": float(hot["max_load_N"][i] / weight),
                    "magnet_mass_kg": float(st["magnet_mass_kg"][i]),
                    "magnet_volume_m3": float(st["magnet_volume_m3"][i])}
            if self.max_temperature != self.temperature:
                stat["static_gap_hot_m"] = float(hot["static_gap_m"][i])
                stat["max_load_hot_N"] = float(hot["max_load_N"][i])
            stat["demag_margin"] = float(margin[i])
            if self.winding is None:
                e = _Eval(k, float(R[i]), float(h[i]), float(L[i]), kt, rl, cm, self.coil_resistance(kt), stat,
                          grade=self.grades[k[6]].name)
            else:  # k[3] = log10 radial build [m], k[7] = length / thickness; K_t(y0) once it is simulated
                y0 = stat["static_gap_m"]
                w = self.winding.winding(R[i], h[i], y0 if math.isfinite(y0) else 0.5 * L[i], kt, k[7] * h[i])
                stat["copper_mass_kg"] = w.copper_mass
                e = _Eval(k, float(R[i]), float(h[i]), float(L[i]), math.nan, rl, cm, w.resistance, stat,
                          grade=self.grades[k[6]].name, winding=w)
            g = {"load_margin": lim["load_margin"] / max(stat["load_margin"], 1e-12) - 1.0}
            if "demag_margin" in self.names:
                g["demag_margin"] = -stat["demag_margin"] if math.isfinite(stat["demag_margin"]) else 1.0
            if lim["max_magnet_mass"] is not None:  # with a winding: magnets + copper
                g["magnet_mass"] = ((stat["magnet_mass_kg"] + stat.get("copper_mass_kg", 0.0))
                                    / lim["max_magnet_mass"] - 1.0)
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
        built = []
        for e in todo:
            try:
                if e.winding is not None:
                    e.k_t = float(e.winding.coupling(self.spring(e.key), e.statics["static_gap_m"]))
                    if not e.k_t > 0.0:
                        raise InputError(f"the winding's K_t(y0) is {e.k_t:.4g} N/A")
                self.car(e)
            except (InputError, PhysicsError) as exc:
                e.note = f"not simulated: {exc}"
                continue
            built.append(e)
        return built

    def simulate(self, todo: list[_Eval]) -> None:
        """Run designs that passed :meth:`prepare` at every speed, one batch, and score them."""
        from magspring.solve.batch import run_batch

        points, owners = [], []
        for e in todo:
            car = self.car(e)
            for ex in self.exc:
                points.append((car, ex))
            owners.append(e)
        if not points:
            return
        res = run_batch(points, self.duration, settle=self.settle, workers=self.workers)
        self.runs += len(points)
        ns = len(self.exc)
        rows_list = [self._rows(res[j * ns:(j + 1) * ns]) for j in range(len(owners))]
        self.score_many(owners, rows_list, [all(r["status"] == "ok" for r in rows) for rows in rows_list])

    def statics(self, keys, R, h, L):
        """Statics at the operating and the maximum temperature, and the axis demagnetisation margin at the latter
        (at the hot static gap and the bump-stop engagement gaps), for each key's grade."""
        gi = np.array([k[6] for k in keys])
        gv = float(self.base.g)
        # every grade in one vectorised call, at the operating and (if it differs) the maximum temperature
        br_op = np.array([self.grades[int(j)].remanence(self.temperature) for j in gi])
        st = spring_statics(self.mass, R, h, L, remanence=br_op, g=gv)
        if self.max_temperature == self.temperature:
            hot, br_hot = st, br_op
        else:
            br_hot = np.array([self.grades[int(j)].remanence(self.max_temperature) for j in gi])
            hot = spring_statics(self.mass, R, h, L, remanence=br_hot, g=gv)
        margin = np.full(R.size, np.nan)
        for j in np.unique(gi):
            sel = gi == j
            gr = self.grades[int(j)]
            lo, hi = self.stop_gaps(L[sel])
            gaps = np.column_stack((hot["static_gap_m"][sel], np.full(L[sel].shape, lo), hi))
            h_rev = axis_reverse_field(R[sel], h[sel], L[sel], gaps, remanence=gr.remanence(self.max_temperature))
            margin[sel] = 1.0 - np.nanmax(h_rev, axis=(1, 2)) / gr.coercivity(self.max_temperature)
        return st, hot, margin

    def _rows(self, results) -> list[dict[str, Any]]:
        """One design's per-speed rows from its runs' summaries."""
        rows = []
        for v, r in zip(self.speeds, results, strict=True):
            s = r.summary
            rows.append({
                "speed_m_per_s": float(v), "status": r.status,
                "mean_load_power_W": _num(s.get("mean_load_power_W")),
                "mean_load_power_W_se": _se(s.get("mean_load_power_W_se")),
                "mean_electrical_power_W": _num(s.get("mean_electrical_power_W")),
                "mean_dissipated_power_W": _num(s.get("mean_dissipated_power_W")),
                "mean_input_power_W": _num(s.get("mean_input_power_W")),
                "a_w_m_s2": _num(s.get("a_w_m_s2")), "a_w_m_s2_se": _se(s.get("a_w_m_s2_se")),
                "tyre_load_ratio_rms": _num(s.get("tyre_load_ratio_rms")),
                "tyre_load_ratio_rms_se": _se(s.get("tyre_load_ratio_rms_se")),
                "rms_dynamic_tyre_force_N": _num(s.get("rms_dynamic_tyre_force_N")),
                "max_travel_m": _num(s.get("max_travel_m")), "gap_margin_m": _num(s.get("gap_margin_m")),
                "tyre_liftoff_samples": int(s.get("tyre_liftoff_samples") or 0),
                "bump_stop_first_s": s.get("bump_stop_first_s"), "contact_time_s": s.get("contact_time_s"),
            })
        return rows

    def score_rows(self, e: _Eval, rows: list[dict[str, Any]], ok: bool) -> None:
        """Weighted objective and normalised constraints of design ``e`` from its per-speed rows (time-domain runs
        or the spectral screen's figures; ``ok``: every speed completed): :meth:`score_many` for one design."""
        self.score_many([e], [rows], [ok])

    def score_many(self, evals: list[_Eval], rows_list: list[list[dict[str, Any]]], oks: list[bool]) -> None:
        """Weighted objective and normalised constraints of designs ``evals`` from their per-speed rows, all at once
        (one array row per design; a screen scores thousands).

        Comfort and road holding are judged on one-sided upper confidence bounds of their expected values,
        ``value x calibration + z x SE`` (:func:`confidence_bound`; ``z`` from the search's ``confidence``, the SE
        from the runs' batch means, ``*_se`` in the rows; 0 where a row has none, as the spectral screen's, whose
        ``calibration`` factors :func:`~magspring.studies.design.prescreen.spectral_prescreen` sets). The exposure
        a_w ``sqrt(sum w_i a_i^2)`` gets its SE by the delta method; the worst speed is the one with the largest
        bound.
        """
        if not evals:
            return
        lim = self.lim
        w = np.asarray(self.weights, dtype=float)[None, :]
        z = float(lim.get("z", 0.0))
        cal = lim.get("calibration") or {}

        def col(key: str, se: bool = False) -> np.ndarray:
            a = np.array([[math.nan if (v := r.get(key)) is None else v for r in rows] for rows in rows_list], float)
            return np.where(np.isfinite(a) & (a >= 0.0), a, 0.0) if se else a

        P, PE, AW, TR, GM = (col(k) for k in ("mean_load_power_W", "mean_electrical_power_W", "a_w_m_s2",
                                                "tyre_load_ratio_rms", "gap_margin_m"))
        idx = np.arange(len(evals))
        with np.errstate(invalid="ignore", divide="ignore"):
            power = np.sum(w * np.where(np.isfinite(P), P, 0.0), axis=1)
            power_se = np.sqrt(np.sum((w * col("mean_load_power_W_se", True)) ** 2, axis=1))
            electrical = np.sum(w * np.where(np.isfinite(PE), PE, 0.0), axis=1)
            aw_ok = np.all(np.isfinite(AW), axis=1)
            aw_exp = np.where(aw_ok, np.sqrt(np.sum(w * AW * AW, axis=1)), math.inf)
            aw_worst = np.where(aw_ok, np.max(AW, axis=1), math.inf)
            aw_se_s = col("a_w_m_s2_se", True)
            if lim["aw_measure"] == "exposure":
                aw = aw_exp
                ok_aw = aw_ok & (aw > 0.0)
                aw_se = np.where(ok_aw, np.sqrt(np.sum((w * AW / aw[:, None] * aw_se_s) ** 2, axis=1)), 0.0)
                aw_bound = np.where(aw_ok, confidence_bound(aw * cal.get("comfort", 1.0), aw_se, z), math.inf)
            else:
                aw = aw_worst
                b = confidence_bound(AW * cal.get("comfort", 1.0), aw_se_s, z)
                j = np.argmax(np.where(np.isfinite(b), b, -math.inf), axis=1)
                aw_se = np.where(aw_ok, aw_se_s[idx, j], 0.0)
                aw_bound = np.where(aw_ok, b[idx, j], math.inf)
            tr_ok = np.all(np.isfinite(TR), axis=1)
            tyre_worst = np.where(tr_ok, np.max(TR, axis=1), math.inf)
            tr_se_s = col("tyre_load_ratio_rms_se", True)
            b = confidence_bound(TR * cal.get("road_holding", 1.0), tr_se_s, z)
            j = np.argmax(np.where(np.isfinite(b), b, -math.inf), axis=1)
            tyre_se = np.where(tr_ok, tr_se_s[idx, j], 0.0)
            tyre_bound = np.where(tr_ok, b[idx, j], math.inf)
            gap = np.where(np.all(np.isfinite(GM), axis=1), np.min(GM, axis=1), -math.inf)
            need = lim["clearance"] + lim["travel_margin"]
            g_comfort = np.where(np.isfinite(aw_bound), aw_bound / lim["max_aw"] - 1.0, 10.0)
            g_travel = np.where(np.isfinite(gap), (need - gap) / need, 10.0)
            g_travel = np.where(np.asarray(oks, bool), g_travel, np.maximum(g_travel, 1.0))
            g_road = np.where(np.isfinite(tyre_bound), tyre_bound / lim["max_tyre_ratio"] - 1.0, 10.0)
        names = self.names
        for i, (e, rows, ok) in enumerate(zip(evals, rows_list, oks, strict=True)):
            e.per_speed = rows
            e.simulated = True
            e.power, e.power_se, e.electrical = float(power[i]), float(power_se[i]), float(electrical[i])
            e.aw_exposure, e.aw_worst, e.aw = float(aw_exp[i]), float(aw_worst[i]), float(aw[i])
            e.aw_se, e.aw_bound = float(aw_se[i]), float(aw_bound[i])
            e.tyre_worst, e.tyre_se, e.tyre_bound = float(tyre_worst[i]), float(tyre_se[i]), float(tyre_bound[i])
            e.gap_margin = float(gap[i])
            g = dict(zip(names, e.g, strict=True))
            g["comfort"], g["travel"], g["road_holding"] = float(g_comfort[i]), float(g_travel[i]), float(g_road[i])
            if e.winding is not None:
                e.copper = self.winding.copper(e.winding, e.r_load, rows)
                g.update(self.winding.constraints(e.winding, e.copper))
            e.g = np.array([g[n] for n in names])
            if not ok:
                e.note = "; ".join(sorted({r["status"] for r in rows if r["status"] != "ok"}))


def differential_evolution_search(ev: _Evaluator, lo: np.ndarray, hi: np.ndarray, integrality, *, popsize: int,
                                  maxiter: int, tol: float, seed: int, init: np.ndarray | None = None):
    """The search of :func:`~magspring.studies.design.optimise_design`: :func:`scipy.optimize.differential_evolution`
    over the candidate vectors of ``ev`` (seeded, ``vectorized=True``, ``updating="deferred"``: one
    :meth:`_Evaluator.evaluate` per generation; constraints by :class:`scipy.optimize.NonlinearConstraint`).

    Parameters
    ----------
    ev : _Evaluator
        Scores the populations (time-domain runs, or the spectral screen's) [-].
    lo, hi : ndarray
        Bounds of the variables [-].
    integrality : sequence of bool
        Whole variables [-].
    popsize, maxiter : int
        Population multiplier and generations [-].
    tol : float
        Relative convergence tolerance [-].
    seed : int
        Seed [-].
    init : ndarray, optional
        Initial population (S, N) [-] (default: a Latin hypercube of ``popsize`` x N).

    Returns
    -------
    scipy.optimize.OptimizeResult
    """
    import inspect

    from scipy.optimize import NonlinearConstraint, differential_evolution

    def cols(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return x[:, None] if x.ndim == 1 else x  # (N, S)

    def objective(x: np.ndarray) -> np.ndarray:
        return np.array([-r.power for r in ev.evaluate(cols(x).T)])

    def constraint(x: np.ndarray) -> np.ndarray:
        return np.array([r.g for r in ev.evaluate(cols(x).T)]).T  # (M, S)

    seed_kw = {"rng": seed} if "rng" in inspect.signature(differential_evolution).parameters else {"seed": seed}
    return differential_evolution(
        objective, list(zip(lo, hi, strict=True)), constraints=(NonlinearConstraint(constraint, -np.inf, 0.0),),
        vectorized=True, updating="deferred", popsize=int(popsize), maxiter=int(maxiter), tol=float(tol),
        polish=False, init="latinhypercube" if init is None else init, integrality=integrality, **seed_kw)


def confidence_z(confidence: float) -> float:
    """The standard normal quantile [-] of a one-sided ``confidence`` [-] in [0.5, 0.9999] (0.95: 1.645)."""
    from statistics import NormalDist

    c = confidence
    if isinstance(c, bool) or not isinstance(c, (int, float, np.floating)) or not (0.5 <= float(c) <= 0.9999):
        raise InputError(f"confidence must be a number in [0.5, 0.9999] (the one-sided confidence with which comfort "
                         f"and road holding must hold for the road, not only for its record; 0.5 judges the record's "
                         f"estimates themselves), got {confidence!r}")
    return float(NormalDist().inv_cdf(float(c)))


def confidence_bound(value, se, z: float):
    """One-sided upper confidence bound ``value + z x se`` of an expected value estimated from one record.

    With ``z`` the standard normal quantile of the confidence (1.645 at 95 %), the expected value is below the bound
    with that confidence when the estimate is unbiased and near-normal (a mean over many independent batches).

    Parameters
    ----------
    value : float or ndarray
        The estimate (a mean, an RMS) [any unit].
    se : float or ndarray
        Its standard error [same unit] (batch means, :mod:`magspring.solve.uncertainty`).
    z : float
        Standard normal quantile [-], >= 0 (0: the estimate itself).

    Returns
    -------
    float or ndarray
        The bound [same unit].
    """
    return value + z * se


def _se(v) -> float:
    """A standard error from a summary [its unit]; 0 where the summary has none (a deterministic input)."""
    f = _num(v)
    return f if math.isfinite(f) and f >= 0.0 else 0.0


def _num(v) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return math.nan
    return f if math.isfinite(f) else math.nan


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
