"""The spectral pre-screen of the design search: thousands of geometries in seconds, the best few in the time domain.

:func:`magspring.studies.design.optimise_design` with ``prescreen="spectral"`` replaces the differential evolution by

1. the same search over the same variables and bounds (geometry in whole millimetres, log10 of the coil, load and
   damping, the grade's index; seeded) - by default the default search's differential evolution with
   :data:`SCREEN_POPSIZE` times its population, or with ``screen_size`` a Latin-hypercube sample of that many
   candidates - with a spectral evaluator in place of the runs:
2. the statics and static constraints of each candidate (the evaluator's own, :mod:`~magspring.studies.design.
   evaluate`);
3. for the candidates that pass them, the Gaussian equivalent linearisation at every speed of the search on the
   road's ISO 8608 level (:func:`magspring.studies.spectral_fast.screen_quarter_cars`, vectorised over candidates
   and speeds; w = 2, unbounded band), scored with the same objective (speed-weighted load power) and the same
   normalised constraints (comfort a_w, travel from the expected largest excursion over the averaging window, road
   holding, and with a winding its current density and temperature from the spectral electrical power);
4. a ranking of every candidate evaluated as the optimiser ranks (feasible before infeasible, then by power;
   infeasible by total violation);
5. the best ``confirm`` candidates simulated in the time domain exactly as the default search simulates them;
6. the screen calibrated on them (:func:`_calibration`: its comfort and road-holding values scaled by the mean
   ratio of the time-domain constraint value, the search's upper confidence bound ``estimate + z SE``, to the
   spectral one), every screened candidate re-scored with the calibrated constraints, the differential evolution
   continued from its last population on them for half its generations (a Latin hypercube is only re-ranked) and
   the best ``confirm`` not yet confirmed simulated in turn (skipped when the screen is already on the safe side of
   every confirmed design). The design returned is the best *confirmed* one.

Why calibrate: the time-domain search judges comfort and road holding on upper confidence bounds (one record's
statistical error, :func:`~magspring.studies.design.evaluate.confidence_bound`); the screen has no record and runs
~1-2 % low on a_w, so uncalibrated its best designs sit on a boundary the confirmation then rejects.

The result's :attr:`~magspring.studies.design.results.DesignResult.prescreen` has every screened candidate with its
spectral figures (``spectral_*`` columns), its rank, and for the confirmed ones the time-domain figures beside them
(``time_*`` columns). The spectral screen is a model: it leaves out tyre lift-off, end-stop impacts, the coil's
inductance, friction and the K_t(y) table of a winding (it uses K_t(y0)), and without a declared winding it takes the
coil's copper mass (part of the unsprung mass) from the estimate ``COPPER_PER_MOVING_MAGNET`` x the moving magnet
instead of sizing a winding for each candidate; the confirmation is what the constraints are judged on.
"""

from __future__ import annotations

import math
import time
from copy import copy
from types import MethodType, SimpleNamespace
from typing import Any

import numpy as np
import pandas as pd

from magspring.errors import InputError

__all__ = ["PRESCREENS", "check_prescreen", "spectral_prescreen"]

PRESCREENS: tuple[str | None, ...] = (None, "spectral")
"""Pre-screens of :func:`~magspring.studies.design.optimise_design`: none (differential evolution) or spectral."""


SCREEN_POPSIZE: int = 2
"""The spectral search's population over the default search's (``popsize``) [-]: a screened design costs ~1/30 of a
simulated one, so the screen affords twice the population (with the same one it stopped ~12 % short of the default
search's best on the default problem)."""


def check_prescreen(prescreen, confirm, screen_size) -> tuple[str | None, int, int | None]:
    """Validated ``(prescreen, confirm, screen_size)`` of :func:`~magspring.studies.design.optimise_design`.

    Parameters
    ----------
    prescreen : {None, "spectral"}
        [-].
    confirm : int
        Designs confirmed in the time domain [-], >= 1.
    screen_size : int or None
        Latin-hypercube candidates screened [-], >= ``confirm`` (None: the differential evolution).

    Returns
    -------
    (str or None, int, int or None)
    """
    if prescreen not in PRESCREENS:
        raise InputError(f"prescreen must be None (differential evolution, the default) or 'spectral' (screen a Latin "
                         f"hypercube of candidates spectrally, confirm the best in the time domain), got "
                         f"{prescreen!r}")
    if isinstance(confirm, bool) or not isinstance(confirm, (int, np.integer)) or confirm < 1:
        raise InputError(f"confirm must be an integer >= 1 (designs confirmed in the time domain), got {confirm!r}")
    if screen_size is None:
        return prescreen, int(confirm), None
    n = screen_size
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < int(confirm):
        raise InputError(f"screen_size must be None (the differential evolution) or an integer >= confirm "
                         f"({confirm}), got {screen_size!r}")
    return prescreen, int(confirm), int(n)


def _sample(lo: np.ndarray, hi: np.ndarray, integrality, n: int, seed: int) -> np.ndarray:
    from scipy.stats import qmc

    u = qmc.LatinHypercube(d=lo.size, seed=seed).random(n)
    x = lo + u * (hi - lo)
    for j, is_int in enumerate(integrality):
        if is_int:  # whole values, each as likely (the end values too)
            x[:, j] = np.clip(np.floor(lo[j] + u[:, j] * (hi[j] - lo[j] + 1.0)), lo[j], hi[j])
    return x


def _spectral_score(ev, todo: list, level: float) -> None:
    """Score the designs ``todo`` of the screening evaluator ``ev`` by the vectorised equivalent linearisation."""
    from magspring.studies.spectral_fast import screen_quarter_cars

    if not todo:
        return
    cars = [ev.car(e) for e in todo]
    base = ev.base
    stop = base.bump_stop
    col = np.array
    sp = np.asarray(ev.speeds, dtype=float)[None, :]
    res = screen_quarter_cars(
        radius=col([e.radius for e in todo])[:, None], thickness=col([e.thickness for e in todo])[:, None],
        travel=col([e.travel for e in todo])[:, None],
        remanence=col([ev.grades[e.key[6]].remanence(ev.temperature) for e in todo])[:, None],
        sprung_mass=col([float(c.sprung_mass) for c in cars])[:, None],
        unsprung_mass=col([float(c.unsprung_mass) for c in cars])[:, None],
        tyre_stiffness=col([float(c.tyre_stiffness) for c in cars])[:, None],
        damping=col([float(c.c_mech) for c in cars])[:, None], k_t=col([e.k_t for e in todo])[:, None],
        resistance=col([e.r_coil + e.r_load for e in todo])[:, None], r_load=col([e.r_load for e in todo])[:, None],
        static_gap=col([e.statics["static_gap_m"] for e in todo])[:, None], gd0=level, speed=sp,
        duration=float(ev.duration - ev.settle), stop_clearance=float(stop.clearance) if stop is not None else 0.0,
        stop_stiffness=float(stop.stiffness) if stop is not None else 0.0, g=float(base.g))
    keys = ("mean_load_power_W", "mean_electrical_power_W", "a_w_m_s2", "tyre_load_ratio_rms",
            "rms_dynamic_tyre_force_N", "gap_margin_m", "mean_gap_m", "gap_std_m", "exceedance_probability")
    vals = {k: res[k].tolist() for k in keys}
    okv, conv = res["ok"].tolist(), res["converged"].tolist()
    speeds = [float(v) for v in ev.speeds]
    rows_list = [[{"speed_m_per_s": v, "status": "ok" if okv[i][j] else "spectral: no stable fixed point",
                   **{k: vals[k][i][j] for k in keys}, "converged": bool(conv[i][j])} for j, v in enumerate(speeds)]
                 for i in range(len(todo))]
    oks = [all(r) for r in okv]
    ev.score_many(todo, rows_list, oks)  # the search's own objective and constraints
    for e, ok in zip(todo, oks, strict=True):
        e.note = "spectral (equivalent linearisation)" + ("" if ok else ": no stable fixed point at some speed")


def _rank_key(e) -> tuple:
    """The optimiser's order (Lampinen): feasible by power, then infeasible by total violation; unscored last."""
    if not e.simulated:
        return (2, float(np.maximum(e.g, 0.0).sum()), 0.0)
    viol = float(np.maximum(e.g, 0.0).sum())
    return (0, -e.power, 0.0) if viol == 0.0 else (1, viol, -e.power)


def _screen_budget(ev, e):
    """The candidate's mass budget for the screen: as the search's (:func:`magspring.studies.design.net.
    design_budget`) but, without a declared winding, the copper by the estimate
    ``COPPER_PER_MOVING_MAGNET x the moving magnet`` instead of sizing a winding (13 ms a design)."""
    if e.winding is not None:
        return type(ev).budget(ev, e)
    if e.budget is None:
        from magspring.physics.guide import DEFAULT_GUIDE
        from magspring.physics.masses import mass_budget
        from magspring.studies.design.net import COPPER_PER_MOVING_MAGNET
        from magspring.vehicle.corners import ELECTRONICS_POWER

        sp = ev.spring(e.key)
        cu = COPPER_PER_MOVING_MAGNET * float(sp.moving_magnet_mass)
        e.budget = (mass_budget(sp, copper_mass=cu, guide=DEFAULT_GUIDE, housing=ev.housing,
                                electronics_power=ELECTRONICS_POWER), "screen estimate of the copper")
    return e.budget


def _calibration(scr, ev, confirmed: list) -> dict[str, float]:
    """The screen's calibration from the designs confirmed so far: for comfort and road holding, the mean ratio of
    the time-domain constraint value (the upper confidence bound ``estimate + z SE`` on the record) to the spectral
    one over the confirmed designs that completed [-] (1 where none did). The spectral model runs ~1-2 % low on a_w
    (no tyre lift-off, no end stops, no friction, K_t(y0)) and has no record to be unlucky on; scaled by the mean
    ratio, its constraint values are the time domain's best guess for a design not yet simulated (the ratios of
    designs near each other differ little: they share the record), and the confirmation judges."""
    out = {}
    for name, spec, time_ in (("comfort", "aw", "aw_bound"), ("road_holding", "tyre_worst", "tyre_bound")):
        r = [getattr(ev.cache[e.key], time_) / getattr(e, spec) for e in confirmed
             if ev.cache[e.key].simulated and getattr(e, spec) > 0.0
             and math.isfinite(getattr(ev.cache[e.key], time_)) and math.isfinite(getattr(e, spec))
             and all(p["status"] == "ok" for p in ev.cache[e.key].per_speed)]
        out[name] = float(np.mean(r)) if r else 1.0
    return out


def _screen_car(ev, e):
    """What the screen reads of the candidate as a quarter car (:meth:`_Evaluator.car` builds the whole
    :class:`~magspring.dynamics.quarter_car.QuarterCar` for the runs): sprung and unsprung mass [kg], tyre
    stiffness [N/m] and mechanical damping [N s/m]."""
    if e.quarter_car is None:
        budget, _src = ev.budget(e)
        e.quarter_car = SimpleNamespace(sprung_mass=float(ev.mass), c_mech=float(e.c_mech),
                                        unsprung_mass=float(ev.base.wheel_mass) + float(budget.unsprung),
                                        tyre_stiffness=float(ev.base.tyre_stiffness))
    return e.quarter_car


def _x_of(key: tuple, ev) -> np.ndarray:
    x = [float(key[0]), float(key[1]), float(key[2]), float(key[3]), float(key[4]), float(key[5])]
    if ev.grade_col is not None:
        x.append(float(key[6]))
    if ev.length_col is not None:
        x.append(float(key[7]))
    return np.array(x)


def spectral_prescreen(ev, lo: np.ndarray, hi: np.ndarray, integrality, *, size: int | None, confirm: int, seed: int,
                       level: float, popsize: int = 5, maxiter: int = 15,
                       tol: float = 0.01) -> tuple[Any, pd.DataFrame, dict[str, Any]]:
    """Search spectrally (the differential evolution, or ``size`` Latin-hypercube candidates), confirm the best
    ``confirm`` with ``ev`` (module docstring).

    Parameters
    ----------
    ev : _Evaluator
        The search's (time-domain) evaluator; only the confirmed designs enter its archive [-].
    lo, hi : ndarray
        Bounds of the optimiser's variables [-] (whole mm, log10 values, grade index).
    integrality : sequence of bool
        Which variables are whole [-].
    size : int or None
        Latin-hypercube candidates [-]; None: the differential evolution of the default search (``popsize``,
        ``maxiter``, ``tol``, ``seed``) on the spectral evaluator.
    confirm : int
        Designs confirmed in the time domain in each of the (at most two) rounds [-].
    seed : int
        Seed of the sample [-].
    level : float
        ISO 8608 level Gd(n0) of the road [m^3].
    popsize, maxiter : int, optional
        The default search's differential-evolution settings (``size=None``; the screen runs
        :data:`SCREEN_POPSIZE` x ``popsize``) [-].
    tol : float, optional
        Its relative convergence tolerance [-].

    Returns
    -------
    (SimpleNamespace, pandas.DataFrame, dict)
        An optimiser-like record (``nit``, ``message``), the screen table and its statistics.
    """
    t0 = time.perf_counter()
    scr = copy(ev)
    scr.cache, scr.archive, scr.runs = {}, [], 0
    scr.lim = dict(ev.lim)  # the screen's own limits: its calibration is not the time-domain evaluator's
    scr.budget = MethodType(_screen_budget, scr)  # the screen's mass budget: the copper by its estimate
    scr.car = MethodType(_screen_car, scr)  # only the masses, the tyre and the damping: no QuarterCar to build
    scr._evaluate_new = MethodType(lambda self, keys: _spectral_score(self, self.prepare(keys), level), scr)
    last = {}

    def search(init=None, generations=maxiter) -> int:
        if size is None:
            from magspring.studies.design.evaluate import differential_evolution_search

            res = differential_evolution_search(scr, lo, hi, integrality, seed=seed, popsize=SCREEN_POPSIZE * popsize,
                                                maxiter=generations, tol=tol, init=init)
            last["population"] = getattr(res, "population", None)
            return int(getattr(res, "nit", 0))
        X = _sample(np.asarray(lo, float), np.asarray(hi, float), integrality, int(size), int(seed))
        scr.evaluate(np.array([_x_of(k, scr) for k in dict.fromkeys(scr.key_of(x) for x in X)]))
        return 0

    gens = search()
    t_screen = time.perf_counter() - t0
    t_confirm = 0.0
    best: list = []
    calibration: dict[str, float] = {}
    rounds = 0
    round_of: dict[tuple, int] = {}
    for rounds in (1, 2):  # confirm the best; calibrate the screen on them; search again; confirm the new best
        ranked = sorted(scr.archive, key=_rank_key)
        done = {e.key for e in best}
        new = [e for e in ranked if e.simulated and e.key not in done][:confirm]
        t1 = time.perf_counter()
        if new:
            ev.evaluate(np.array([_x_of(e.key, ev) for e in new]))
        t_confirm += time.perf_counter() - t1
        best += new
        round_of.update({e.key: rounds for e in new})
        if rounds == 2 or not best:
            break
        calibration = _calibration(scr, ev, best)
        if all(f <= 1.0 for f in calibration.values()):
            break  # the screen is already on the safe side of every confirmed design: nothing to re-rank
        t1 = time.perf_counter()
        scr.lim["calibration"] = calibration
        again = [e for e in scr.archive if e.simulated]  # re-scored with the calibrated constraints (rows kept)
        notes = [e.note for e in again]
        scr.score_many(again, [e.per_speed for e in again], [all(r["status"] == "ok" for r in e.per_speed)
                                                             for e in again])
        for e, note in zip(again, notes, strict=True):
            e.note = note
        if size is None:  # the evolution goes on from its last population on the calibrated constraints
            gens += search(init=last.get("population"), generations=max(1, maxiter // 2))
        t_screen += time.perf_counter() - t1
    keys = [e.key for e in scr.archive]
    todo = [e for e in scr.archive if e.simulated]
    ranked = sorted(scr.archive, key=_rank_key)
    rows = []
    rank = {id(e): i + 1 for i, e in enumerate(ranked)}
    chosen = {id(e) for e in best}
    for e in scr.archive:
        r = e.row()
        row = {k: r[k] for k in ("grade", "radius_m", "thickness_m", "travel_m", "k_t_N_per_A", "r_coil_ohm",
                                 "r_load_ohm", "c_mech_N_s_per_m", "c_elec_N_s_per_m", "static_gap_m",
                                 "natural_frequency_Hz", "magnet_mass_kg") if k in r}
        if "coil_radial_build_m" in r:
            row.update(coil_radial_build_m=r["coil_radial_build_m"], coil_length_m=r["coil_length_m"])
        row.update({"rank": rank[id(e)], "screened": e.simulated, "note": e.note,
                    "spectral_mean_load_power_W": r["mean_load_power_W"], "spectral_a_w_m_s2": r["a_w_m_s2"],
                    "spectral_tyre_load_ratio_rms_worst": r["tyre_load_ratio_rms_worst"],
                    "spectral_gap_margin_min_m": r["gap_margin_min_m"], "spectral_feasible": e.feasible,
                    "spectral_exceedance_probability": max((p["exceedance_probability"] for p in e.per_speed),
                                                           default=math.nan),
                    "spectral_valid": bool(e.per_speed) and all(p["converged"] and p["exceedance_probability"]
                                                                <= 1e-3 for p in e.per_speed)})
        t = ev.cache.get(e.key) if id(e) in chosen else None
        row["confirmed"] = t is not None
        row["confirmation_round"] = round_of.get(e.key, 0) if t is not None else 0
        row.update({"time_mean_load_power_W": t.power if t is not None and t.simulated else math.nan,
                    "time_a_w_m_s2": t.aw if t is not None and t.simulated else math.nan,
                    "time_tyre_load_ratio_rms_worst": t.tyre_worst if t is not None and t.simulated else math.nan,
                    "time_gap_margin_min_m": t.gap_margin if t is not None and t.simulated else math.nan,
                    "time_a_w_upper_bound_m_s2": t.aw_bound if t is not None and t.simulated else math.nan,
                    "time_tyre_load_ratio_upper_bound": t.tyre_bound if t is not None and t.simulated else math.nan,
                    "time_feasible": bool(t.feasible) if t is not None else False})
        rows.append(row)
    table = pd.DataFrame(rows).sort_values("rank").reset_index(drop=True)
    stats = {"search": ("differential evolution (the default search's settings, twice its population)" if size is None
                        else "scipy.stats.qmc.LatinHypercube"), "screen_size": None if size is None else int(size),
             "generations": gens, "unique_candidates": len(keys), "screened": len(todo),
             "spectral_feasible": int(sum(e.feasible for e in scr.archive)), "confirmed": len(best),
             "confirmed_feasible": int(sum(ev.cache[e.key].feasible for e in best)), "seed": int(seed),
             "confirmation_rounds": rounds, "calibration": dict(calibration),
             "spectral_s": t_screen, "time_domain_s": t_confirm,
             "model": "Gaussian equivalent linearisation, ISO 8608 w = 2 over an unbounded band, Lyapunov covariance, "
                      "W_k as a filter, travel from the Davenport peak factor (magspring.studies.spectral_fast)"}
    sol = SimpleNamespace(nit=gens, message=f"spectral pre-screen of {len(keys)} candidates ({len(todo)} pass the "
                                            f"statics); the best {len(best)} confirmed in the time domain")
    return sol, table, stats
