"""Search for the design that harvests most on a road over a speed range: bounds, differential evolution.

:func:`optimise_design` maximises the speed-weighted mean harvested (load) power on one seeded road record under ride
comfort (ISO 2631-1 a_w), travel (no bump-stop contact, with margin), road holding (dynamic tyre load RMS over static),
the magnet budget and demagnetisation (every magnet's reverse field below its grade's H_cj at the maximum temperature).
Variables: R, h, L, the coil constant K_t, the load resistance R_L and the mechanical damping c_m
(:class:`DesignBounds`), and the magnet grade when several are offered (by default every grade of
:data:`magspring.physics.materials.GRADES` that can matter: :func:`magspring.studies.design.grades.search_grades`); with
``coil="winding"`` the coil is a declared winding whose radial build and length are searched instead of K_t
(:mod:`magspring.studies.design.coil`). The optimiser is :func:`scipy.optimize.differential_evolution` (seeded,
constraints by :class:`scipy.optimize.NonlinearConstraint`, whole generations through the evaluator of
:mod:`magspring.studies.design.evaluate`).
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from magspring._validate import check_choice, check_nonnegative, check_positive, check_real
from magspring.errors import InputError, PhysicsError, PhysicsWarning
from magspring.physics.masses import HOUSING_SIDES
from magspring.physics.materials import get_grade, temperature_factor
from magspring.studies.design.baselines import baselines as run_baselines
from magspring.studies.design.coil import DEFAULT_COIL_CLEARANCE, WindingTechnology, check_coil, winding_text
from magspring.studies.design.demag_check import _confirm_demag, _demag_info, _full_demag
from magspring.studies.design.evaluate import (
    _PPW,
    _Evaluator,
    _excitations,
    _road_profile,
    confidence_z,
    differential_evolution_search,
)
from magspring.studies.design.feasibility import _band, feasibility
from magspring.studies.design.grades import _grade_choices
from magspring.studies.design.net import (
    DEFAULT_VEHICLE,
    add_energy_columns,
    check_energy_options,
    evaluations_energy,
)
from magspring.studies.design.prescreen import check_prescreen, spectral_prescreen
from magspring.studies.design.results import (
    CONSTRAINTS,
    DesignResult,
    _cons,
    _constraint_table,
    _infeasible_message,
    pareto_front,
)

__all__ = ["DesignBounds", "optimise_design"]

REFERENCE_MOTOR_CONSTANT: float = 75.0**2 / 2.0
"""Motor constant ``K_t^2 / R_c`` of the medium-car coil (75 N/A, 2 ohm) [N s/m], the default coil technology."""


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
    coil_build : (float, float), optional
        Radial build of the winding [m] (``coil="winding"``; default 2-30 mm; log scale).
    coil_length : (float, float), optional
        Axial length of the winding over the magnet thickness [-] (``coil="winding"``; default 0.5-3).
    """

    radius: tuple[float, float] = (0.05, 0.15)
    thickness: tuple[float, float] = (0.02, 0.15)
    travel: tuple[float, float] = (0.15, 0.6)
    k_t: tuple[float, float] = (20.0, 200.0)
    r_load: tuple[float, float] = (0.2, 50.0)
    c_mech: tuple[float, float] = (20.0, 1000.0)
    coil_build: tuple[float, float] = (0.002, 0.03)
    coil_length: tuple[float, float] = (0.5, 3.0)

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
              "c_mech": "[N s/m]", "coil_build": "[m]", "coil_length": "[-]"}


def optimise_design(
    mass: float,
    road="C",
    speeds: Sequence[float] = (30 / 3.6, 80 / 3.6, 130 / 3.6),
    weights: Sequence[float] | None = None,
    *,
    grade: str | Sequence[str] | None = None,
    remanence: float | None = None,
    temperature: float | None = None,
    max_temperature: float | None = None,
    demag: bool = True,
    max_aw: float = 1.6,
    aw_measure: str = "exposure",
    max_tyre_ratio: float = 1.0 / 3.0,
    travel_margin: float = 0.01,
    load_margin: float = 1.5,
    confidence: float = 0.95,
    max_magnet_mass: float | None = None,
    frequency: float | tuple[float, float] | None = None,
    bounds: DesignBounds | None = None,
    base=None,
    motor_constant: float | None = REFERENCE_MOTOR_CONSTANT,
    r_coil: float = 2.0,
    coil: str = "constant",
    coil_clearance: float = DEFAULT_COIL_CLEARANCE,
    coil_coupling: str = "table",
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
    vehicle: Any = DEFAULT_VEHICLE,
    rank: str = "harvest",
    housing: str = "wheel",
    prescreen: str | None = None,
    confirm: int = 5,
    screen_size: int | None = None,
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
    * comfort and road holding hold for the road class, not only for the record: each is judged on the one-sided
      ``confidence`` upper bound of its expected value, ``estimate + z SE`` (the SE from the run's batch means,
      :func:`~magspring.studies.design.evaluate.confidence_bound`). On one seeded record, a search judged on the
      estimates themselves picks designs whose record happens to be kind: with 18 s per speed the default
      problem's winner then broke the road-holding limit on 8 of 10 fresh roads;
    * statics and budget: largest load >= ``load_margin`` x weight at ``max_temperature``, magnet mass <=
      ``max_magnet_mass``, and the natural frequency in ``frequency`` if given;
    * demagnetisation (``demag_margin``): margin ``1 - H_rev / H_cj(T_max) >= 0`` in all three magnets at
      ``max_temperature``, at the static gap there and at the gaps where the bump stops engage (``y = c`` and
      ``L - c``, c the bump-stop clearance: the nearest approach the stops allow; the travel constraint keeps the
      design road another ``travel_margin`` away). Each generation is screened on the axis, at the face centres,
      where the reverse field of these stacks peaks (:func:`magspring.physics.demag_screen.axis_reverse_field`,
      the closed-form field of :mod:`magspring.physics.cylinder_field`); the chosen design is confirmed with the
      full-face :func:`magspring.physics.demag.demagnetisation`, and if that finds a point worse than the axis
      and a negative margin, the next-best feasible design is taken (``DesignResult.demag`` lists the rejected
      ones).

    Temperature: the ride height is set (levelled) at the operating ``temperature``, so the statics and every
    simulated run use each grade's B_r at ``temperature`` (stiffness, static gap, power, comfort, travel, road
    holding); heat only weakens the magnets (B_r falls ~0.12 %/K) and H_cj falls faster (~0.6-0.76 %/K), so the
    checks that heat makes worse are made at ``max_temperature``: the spring must still carry the corner with
    ``load_margin`` there and no magnet may demagnetise there. Running the whole search hot instead would rate
    comfort on the softer hot spring (optimistic) and the power at a ride height the car is not levelled to. Not
    re-run hot: the travel on the road with the body sunk to the hot static gap (it is reported,
    ``statics['static_gap_hot_m']``).

    Grades: by default (no ``grade``, no ``remanence``) the search chooses among the grade table's grades at their
    datasheet minimum B_r, less those another grade matches in B_r and beats in H_cj
    (:func:`~magspring.studies.design.grades.search_grades`: N52, N45SH, N42SH, N38UH, N35EH; N42 and N35 left out,
    ``limits['grades_left_out']`` says why). One grade is searched with six variables. Several grades add the grade as a
    seventh, integer variable (scipy's ``integrality``) whose values index the grades sorted by rising H_cj (so that
    neighbouring values are similar materials: B_r falls roughly as H_cj rises); one search shares its generations, its
    batch runs and its budget among the grades, where one search per grade would cost the budget times the number of
    grades and let no grade borrow another's progress in R, h, L and the coil.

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
    grade : str or sequence of str, optional
        Magnet grade(s) [-] (:data:`magspring.physics.materials.GRADES`): each grade's datasheet *minimum* B_r and
        H_cj, with its temperature coefficients; one name means that grade alone. Default None: with ``demag`` the
        grade table's grades that can matter (see Grades above; ``limits['grades_offered']``); with
        ``demag=False`` N52 at the nominal B_r = 1.45 T of :func:`magspring.constants.remanence_of` (the search
        before issue 17).
    remanence : float, optional
        Remanence B_r at 20 C [T] (instead of ``grade``; coefficients and H_cj of ``grade`` or N52).
    temperature : float, optional
        Operating magnet temperature [C] at which the ride height is set and the runs are made (default 20 C).
    max_temperature : float, optional
        Highest magnet temperature [C] the design must survive (load margin and demagnetisation; default
        ``temperature``); must be >= ``temperature``.
    demag : bool, optional
        Impose the demagnetisation constraint [-] (default True: only geometries and grades that survive at
        ``max_temperature`` are kept; with one grade that cannot, the result is infeasible and the message names
        demagnetisation). False: the unconstrained search; with no ``grade`` it is the search before issue 17 to
        the last digit (nominal N52, 1.45 T), whose designs on the medium car demagnetise at the bump stops
        already at 20 C: the chosen design's full-face margin is still reported, in the message, which then says
        that irreversible loss is expected, and in :attr:`DesignResult.demag`.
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
    confidence : float, optional
        One-sided confidence [-] (default 0.95, z = 1.645) with which the comfort and road-holding limits must hold
        for the expected values, given one record's statistical error; 0.5 judges the record's estimates themselves
        (z = 0, as the search judged them up to 0.2.0). Must lie in [0.5, 0.9999].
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
        Coil resistance [ohm] when ``motor_constant`` is None; with ``coil="winding"`` the winding's resistance at
        ``temperature`` that sets its wire diameter (default 2 ohm).
    coil : {"constant", "winding"}, optional
        Coil technology [-]. "constant" (default, today's search): K_t is a variable and ``R_c = K_t^2 /
        motor_constant``. "winding": a two-section :class:`~magspring.physics.winding.Winding` around the moving
        magnet (bore = radius + ``coil_clearance``, joint at the magnet's centre at the static gap, fill 0.6) whose
        radial build and length (``bounds.coil_build``, ``bounds.coil_length``) replace K_t as variables; its wire
        is sized for ``r_coil`` (a flat direction once R_L is free: :mod:`magspring.studies.design.coil`); K_t =
        K_t(y0) from the field, R_c from the winding; ``max_magnet_mass`` then bounds magnets + copper, and two
        constraints are added: the coil's RMS current density (from the runs' mean electrical power) and its steady
        temperature (ambient ``max_temperature``) against the winding's limits (5 A/mm^2, 155 C), at every speed.
    coil_clearance : float, optional
        Radial gap between the moving magnet and the winding's bore [m] (default 5 mm; ``coil="winding"``).
    coil_coupling : {"table", "static"}, optional
        ``coil="winding"``: the runs use ``K_t(y)`` on a gap table (default) or the constant ``K_t(y0)`` [-]
        ("static" overstates the power of short windings ~3x; :mod:`magspring.studies.design.coil`).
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
    vehicle : str, Vehicle or None, optional
        Vehicle that carries each simulated design [-] (default "compact-ev"): its mass budget, added mass, wheel hop
        and net energy per km (:mod:`magspring.studies.design.net`; columns of :attr:`DesignResult.evaluations`,
        :attr:`DesignResult.energy`); None: no energy figures.
    rank : {"harvest", "net"}, optional
        Which feasible design is returned [-]: the most harvested power (default; the optimiser's objective) or the
        most net energy per km on ``vehicle`` (a post-processing of the evaluated designs: the search is the same).
    housing : {"wheel", "body"}, optional
        Where each design's housing (both fixed magnets, coil, guide) is mounted [-] (default ``"wheel"``, the
        paper's arrangement: the moving magnet carries the body). Its parts on the wheel's side join
        ``base``'s wheel (:attr:`~magspring.dynamics.quarter_car.QuarterCar.wheel_mass`) in every run
        (:func:`magspring.physics.masses.mass_budget`); ``"body"`` puts only the moving magnet on the wheel.

    prescreen : {None, "spectral"}, optional
        Pre-screen [-]. None (default): the differential evolution above, every candidate simulated. "spectral":
        the same search (or a Latin hypercube of ``screen_size`` candidates) scores every candidate by its Gaussian
        equivalent linearisation at every speed instead of runs (same objective and constraints, vectorised), ranks
        them as the optimiser ranks and simulates the best ``confirm``; the design returned is the best *confirmed*
        one (:mod:`magspring.studies.design.prescreen`; both figures in :attr:`DesignResult.prescreen`).
    confirm : int, optional
        Designs confirmed in the time domain after a spectral pre-screen [-] (default 5).
    screen_size : int, optional
        ``prescreen="spectral"``: screen this many Latin-hypercube candidates instead of the differential evolution
        [-].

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
    from magspring.dynamics.quarter_car import QuarterCar
    from magspring.metrics.bound import road_bound
    from magspring.studies.compare import road_level

    t0 = time.perf_counter()
    m = check_positive("mass", mass, "[kg]")
    coil_name = check_coil(coil)
    if not isinstance(demag, (bool, np.bool_)):
        raise InputError(f"demag must be True (impose the demagnetisation constraint, the default) or False, got "
                         f"{demag!r}")
    demag = bool(demag)
    t_op = 20.0 if temperature is None else check_real("temperature", temperature, "[C]")
    t_max = t_op if max_temperature is None else check_real("max_temperature", max_temperature, "[C]")
    if t_max < t_op:
        raise InputError(f"max_temperature ({t_max:g} C) must be >= the operating temperature ({t_op:g} C)")
    grades, grades_source, grades_left_out = _grade_choices(grade, remanence, demag=demag, temperature=t_op,
                                                            max_temperature=t_max)
    for gr in grades:
        for t in (t_op, t_max):
            temperature_factor(get_grade(gr.name).beta_hcj, t)  # a temperature the datasheets cover
    br = max(gr.remanence(t_max) for gr in grades)  # the strongest grade, hot: can anything carry the corner?
    gname = ", ".join(gr.name for gr in grades)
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
    vehicle = check_energy_options(vehicle, rank)  # before the search: a typo must not cost a search
    prescreen, confirm, screen_size = check_prescreen(prescreen, confirm, screen_size)
    check_choice("housing", housing, HOUSING_SIDES)
    tyre_lim = check_positive("max_tyre_ratio", max_tyre_ratio, "[-]")
    z = confidence_z(confidence)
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
              "clearance": clearance, "load_margin": lm, "max_magnet_mass": mmax, "band": band,
              "demag": bool(demag), "max_temperature": t_max, "temperature": t_op, "z": z,
              "confidence": float(confidence)}
    tech = None if coil_name == "constant" else WindingTechnology(
        clearance=check_positive("coil_clearance", coil_clearance, "[m]"), r_coil=rc, temperature=t_op, ambient=t_max,
        coupling=coil_coupling)
    ev = _Evaluator(mass=m, base=base, grades=grades, temperature=t_op, max_temperature=t_max,
                    coil_model="winding" if tech else "motor-constant" if mc else "fixed-resistance",
                    motor_constant=mc, r_coil=rc, excitations=excs, speeds=sp, weights=wts, duration=dur,
                    settle=st_, limits=limits, workers=workers, winding=tech, housing=housing)

    c3 = bnd.k_t if tech is None else bnd.coil_build  # the coil variable: K_t [N/A] or the radial build [m]
    lo = np.array([round(bnd.radius[0] * 1e3), round(bnd.thickness[0] * 1e3), round(bnd.travel[0] * 1e3),
                   math.log10(c3[0]), math.log10(bnd.r_load[0]), math.log10(bnd.c_mech[0])], dtype=float)
    hi = np.array([round(bnd.radius[1] * 1e3), round(bnd.thickness[1] * 1e3), round(bnd.travel[1] * 1e3),
                   math.log10(c3[1]), math.log10(bnd.r_load[1]), math.log10(bnd.c_mech[1])], dtype=float)
    integrality = [True, True, True, False, False, False]
    if len(grades) > 1:  # the grade's index (grades sorted by rising H_cj) as a seventh, integer variable
        lo, hi = np.append(lo, 0.0), np.append(hi, float(len(grades) - 1))
        integrality.append(True)
    if tech is not None:  # the winding's length over the magnet thickness, last
        lo, hi = np.append(lo, bnd.coil_length[0]), np.append(hi, bnd.coil_length[1])
        integrality.append(False)

    screen, screen_stats = None, {}
    if prescreen is None:
        sol = differential_evolution_search(ev, lo, hi, integrality, popsize=int(popsize), maxiter=int(maxiter),
                                            tol=float(tol), seed=int(seed))
    else:
        sol, screen, screen_stats = spectral_prescreen(ev, lo, hi, integrality, size=screen_size, confirm=confirm,
                                                       seed=int(seed), level=level, popsize=int(popsize),
                                                       maxiter=int(maxiter), tol=float(tol))

    # ---- the best design ---------------------------------------------------------------------------------------
    evals = ev.archive
    feasible = [e for e in evals if e.feasible]
    energy = {} if vehicle is None else evaluations_energy(ev, evals, vehicle, sp, wts)
    order = None if rank == "harvest" else (lambda e: (energy[e.key].net_wh_per_km, e.power))
    road_info = {"road": road_desc, "name": profile.name, "gd0_m3": level, "gd0_source": level_src,
                 "seed": int(seed), "length_m": float(profile.length), "duration_s": dur, "settle_s": st_,
                 "speeds_m_per_s": [float(v) for v in sp], "speeds_km_h": [float(v * 3.6) for v in sp],
                 "weights": [float(v) for v in wts], "tyre_stiffness_N_per_m": float(base.tyre_stiffness),
                 "road_bound_per_speed_W": [float(b) for b in bounds_w],
                 "sampling": f"RoadProfile.at_speed(points_per_wavelength={_PPW}), shortest wavelength 0.25 m"}
    demag_info: dict[str, Any] = {}
    if feasible:
        best, demag_info = _confirm_demag(ev, feasible, order)
        msg_fail = ""
        if best is None:  # every feasible design of the screen fails the full-face check
            msg_fail = (f"no design meets every constraint: the {demag_info['checked']} best designs that pass the "
                        f"axis screen all demagnetise somewhere on the face at {t_max:g} C (full-face check, "
                        f"binding: demagnetisation; best margin "
                        f"{max(r['margin'] for r in demag_info['rejected']):.3f}); choose a grade with a higher "
                        f"H_cj or a lower max_temperature")
            best = max(feasible, key=lambda e: (e.power, -e.aw))
            demag_info = {**_demag_info(ev, best, _full_demag(ev, best), demag_info["rejected"],
                                        demag_info["checked"])}
            feasible = []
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
           "motor_constant_N_s_per_m": mc,
           "variables": {**_VARIABLES, **({"grade": "integer index into " + gname} if len(grades) > 1 else {}),
                         **({"k_t_N_per_A": "derived: K_t(y0) of the winding", "coil_radial_build_m": "log10",
                             "coil_length_m": "linear, over the magnet thickness"} if tech else {})},
           "bounds": bnd.as_dict(), "grades": [{"name": g_.name, "br20_T": g_.br20, "br_source": g_.source}
                                              for g_ in grades],
           "constraint_handling": "scipy NonlinearConstraint (Lampinen: feasible beats infeasible, then violation)"}
    if prescreen is not None:
        opt.update({"method": "spectral pre-screen (Latin hypercube, equivalent linearisation) + time-domain "
                              "confirmation", "strategy": None, "popsize": None, "population": None, "maxiter": None,
                    "tol": None, "prescreen": screen_stats, "constraint_handling": "ranked as the optimiser ranks "
                    "(feasible by power, then infeasible by total violation); judged on the time-domain runs"})
    lim_out = {"max_aw_m_s2": aw_lim, "aw_measure": aw_measure, "max_tyre_ratio": tyre_lim,
               "travel_margin_m": tm, "bump_stop_clearance_m": clearance, "load_margin": lm,
               "max_magnet_mass_kg": mmax, "frequency_band_Hz": [band[0], band[1] if math.isfinite(band[1]) else None],
               "mass_kg": m, "remanence_T": (ev.grades[best.key[6]].remanence(t_op) if best is not None
                                             else grades[0].remanence(t_op)),
               "grade": best.grade if best is not None else gname, "grades_offered": [g_.name for g_ in grades],
               "grades_source": grades_source, "grades_left_out": grades_left_out,
               "temperature_C": t_op, "max_temperature_C": t_max, "demag_constraint": bool(demag),
               "confidence": float(confidence), "confidence_z": z}
    evals_df = pd.DataFrame([e.row() for e in evals])
    if not evals_df.empty:
        ci = ev.names.index("comfort")
        evals_df["feasible_but_comfort"] = [bool(e.simulated and np.all(np.delete(e.g, ci) <= 0.0)) for e in evals]
        for j, name in enumerate(ev.names):
            evals_df[f"g_{name}"] = [float(e.g[j]) for e in evals]
        if energy:
            add_energy_columns(evals_df, evals, energy)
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
                              None, road_info, opt, lim_out, demag_info, {"model": coil_name}, {}, screen)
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
                       "c_mech_N_s_per_m", "c_elec_N_s_per_m", "coil_radial_build_m", "coil_length_m")}
    coil_info = ({"model": coil_name, "k_t_N_per_A": best.k_t, "r_coil_ohm": best.r_coil, "source": ev.coil_model}
                 if tech is None else tech.describe(best.winding, ev.spring(best.key), best.statics["static_gap_m"],
                                                    best.r_load, best.copper,
                                                    max((r["max_travel_m"] for r in best.per_speed), default=math.nan)))
    cons = _constraint_table(best, ev, limits)
    if not demag_info:
        demag_info = _demag_info(ev, best, _full_demag(ev, best), [], 1)
    if "demag_margin" in cons:
        cons["demag_margin"] = _cons(demag_info["margin"], 0.0, "-", upper=False,
                                     definition=CONSTRAINTS["demag_margin"] + " (full-face check of this design; the "
                                     f"search screened the axis: {demag_info['axis_margin']:.4f})")
    bl = run_baselines(car, excs, sp, wts, dur, st_, workers) if baselines else pd.DataFrame()
    wb = float(np.dot(wts, bounds_w))
    if feasible:
        msg = (f"best of {len(evals)} designs ({sum(e.simulated for e in evals)} simulated): R = {best.radius:.3f} m, "
               f"h = {best.thickness:.3f} m, L = {best.travel:.3f} m, "
               + (f"K_t = {best.k_t:.1f} N/A" if tech is None else winding_text(coil_info)) + ", R_L = "
               f"{best.r_load:.2f} ohm, c_m = {best.c_mech:.0f} N s/m: {best.power:.1f} W harvested "
               f"({best.power / wb:.0%} of the {wb:.1f} W road bound), a_w = {best.aw:.3f} m/s^2, "
               f"{best.statics['magnet_mass_kg']:.0f} kg of {best.grade}, demagnetisation margin "
               f"{demag_info['margin']:.3f} at {t_max:g} C ({demag_info['where']})"
               + ("" if demag or demag_info["margin"] >= 0.0 else
                  "; the demagnetisation constraint was not imposed and the margin is negative: irreversible loss "
                  "expected (demag=True, the default, imposes it)"))
        if best.key in energy and energy[best.key].flag:
            msg += f"; {energy[best.key].flag}"
    else:
        msg = msg_fail
    result = DesignResult(bool(feasible), msg, params, statics, per, best.power, best.electrical, wb, best.aw, cons,
                          evals_df, runs, pareto, bl, car, road_info, opt, lim_out, demag_info, coil_info,
                          energy[best.key].as_dict() if best.key in energy else {}, screen)
    object.__setattr__(result, "_excitations", tuple(excs))
    if not feasible and not allow_infeasible:
        raise PhysicsError(msg_fail)
    return result


_VARIABLES = {"radius_m": "whole mm", "thickness_m": "whole mm", "travel_m": "whole mm",
              "k_t_N_per_A": "log10", "r_load_ohm": "log10", "c_mech_N_s_per_m": "log10"}
