"""Does the concept pay for itself? One corner of a compact EV, three suspensions, two drive cycles (issue 18).

For the front-left corner of the ``compact-ev`` (:func:`magspring.vehicle.vehicles.get_vehicle`) on the US EPA UDDS
and HWFET cycles over an ISO 8608 road, the study compares what each suspension harvests with what its own added
mass costs to carry on the same cycle, in Wh/km (battery side):

1. ``paper-corner``: the paper's stack as built, scaled to the corner's load
   (:func:`magspring.vehicle.corners.corner_design`, the corner :func:`magspring.studies.trip.trip` runs), driven
   over the cycle on the road under the cycle's varying speed;
2. ``best-design``: the design search's best design for the same corner
   (:func:`magspring.studies.design.optimise_design`, on a reduced budget stated in ``choices``: the search of the
   CLI's defaults takes minutes), searched with the housing on the wheel and on the body (only the moving magnet on
   the wheel), on the vehicle's wheel and tyre; each candidate runs with its own device's unsprung parts on the
   wheel (its masses from :func:`magspring.studies.design.net.design_budget`); the feasible design with the more
   net energy per km is driven over the same cycle and road as (1). When neither side has a feasible design its
   row is NaN and ``design_message`` says why;
3. ``regen-damper``: a conventional electromagnetic regenerative shock absorber credited with the *same* harvest as
   (1), whose added mass is :data:`REGEN_DAMPER_ADDED_MASS` (a stated assumption, :data:`REGEN_DAMPER_SOURCE`).

Harvest: the corner's recoverable power (load power x MPPT x system efficiency) integrated over the cycle, per km
of its distance, with the distance batch-means standard error of :func:`magspring.studies.trip.per_metre_se`. Cost:
:func:`magspring.vehicle.roadload.added_mass_energy` of the added mass on the whole vehicle and cycle (rolling
resistance and inertia, less what regeneration returns). Net = harvest - cost; share = net / the vehicle's
propulsion energy; break-even mass = :func:`magspring.vehicle.roadload.break_even_mass` of the harvest; payback from
the magnets' and copper's material cost (:func:`magspring.vehicle.cost.payback_range`; the damper has no cost
figure: its payback is inf when its net is not positive, else not computed).

The road is the front wheel's track of :func:`~magspring.studies.trip.trip` (the left track, seed ``seed``, a
wheelbase ahead, drawn for each cycle as ``trip`` draws it), so corner (1) reproduces ``trip``'s front-left corner
on the same cycle (``tests/test_pays.py`` checks it). Leaves out what ``trip``
leaves out (:data:`magspring.studies.trip.LEAVES_OUT`), and the mass of the conventional spring and damper the
devices would replace (none is subtracted).
"""

from __future__ import annotations

import json
import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace

import numpy as np
import xarray as xr

from magspring._validate import check_nonnegative, check_positive
from magspring.errors import InputError

__all__ = ["PAYS_QUICK", "PAYS_SUSPENSIONS", "REGEN_DAMPER_ADDED_MASS", "REGEN_DAMPER_SOURCE", "design_eval_harvest",
           "pays_study"]

PAYS_SUSPENSIONS = ("paper-corner", "best-design", "regen-damper")
"""The three suspensions of the study, in table order [-]."""

REGEN_DAMPER_ADDED_MASS = 5.0
"""Mass a conventional electromagnetic regenerative shock absorber adds to one corner [kg] (an assumption: see
:data:`REGEN_DAMPER_SOURCE`)."""

REGEN_DAMPER_SOURCE = (
    "chosen 5 kg per corner: a regenerative shock absorber replaces the corner's damper and adds its generator, "
    "transmission (rack or ball screw with a motion rectifier) and converter; the linear electromagnetic harvester "
    "of Zuo, Scully, Shestani & Zhou (Smart Mater. Struct. 19, 045003, 2010) and rotary designs such as Levant "
    "Power's GenShock are of the order of a few kg of extra hardware. The figure is an assumption, not checked "
    "against a datasheet; the break-even mass in the table says how much it may weigh before it costs more than it "
    "harvests."
)
"""Where :data:`REGEN_DAMPER_ADDED_MASS` comes from [-]."""

CORNER = "front-left"
"""The corner studied [-] (the heavier axle of the compact EV, 58 % front)."""

# Reduced search budgets (per side of the housing). Measured on the compact EV's front-left corner, class C: with
# every design carrying its own unsprung parts, a one-generation search of popsize 2 or a 3 x 2 search of 6 s runs
# found no feasible design on either side for seed 1; 3 x 2 at 4 s and 4 x 3 at 6 s found one on both sides for
# seeds 1, 2 and 3 (about 3 s and 7 s for both sides).
_DESIGN_SEARCH_FULL = {"popsize": 4, "maxiter": 3, "duration": 6.0, "settle": 1.0, "seed": 1}
_DESIGN_SEARCH_QUICK = {"popsize": 3, "maxiter": 2, "duration": 4.0, "settle": 1.0, "seed": 1}

PAYS_QUICK = {"cycle_seconds": 120.0, "design_search": _DESIGN_SEARCH_QUICK}
"""Keywords of :func:`pays_study` for ``magspring reproduce --quick``: the first 120 s of each cycle and a
two-generation design search on each side of the housing [-]."""


def design_eval_harvest(design) -> float:
    """The harvest the design search itself rates, per km of its driving mix [Wh/km].

    ``sum_i w_i P_rec(V_i) / sum_i w_i V_i``: the search's weights ``w_i`` are shares of driving time, so the mix's
    recoverable energy over its distance (the figure of :mod:`magspring.studies.design.net`, whose
    ``harvest_wh_per_km`` it equals when the design carries its energy figures). ``P_rec = P_load x MPPT x
    system efficiency`` [W] of each constant-speed run at speed ``V_i`` [m/s].

    Parameters
    ----------
    design : DesignResult
        A result of :func:`magspring.studies.design.optimise_design` [-].

    Returns
    -------
    float
        Recoverable energy per km [Wh/km].
    """
    per = design.per_speed
    eff = design.car.efficiency
    w = np.asarray(per["weight"], float)
    v = np.asarray(per["speed_m_per_s"], float)
    p = np.asarray(per["mean_load_power_W"], float) * float(eff.mppt) * float(eff.system)
    return float(np.sum(w * p) / np.sum(w * v) * 1000.0 / 3600.0)


def _corner_run(car, cycle, track, seed: int):
    """Simulate one corner's quarter car over the cycle on its track; (summary, time [s], load power [W], flags)."""
    from magspring.studies.trip import run_corner

    r = run_corner(car, cycle, track)
    if r.status != "ok":
        raise InputError(f"corner run on {cycle.name!r} (seed {seed}) ended early ({r.status}) at "
                         f"{r.time[-1]:.1f} s of {cycle.duration:.0f} s: {r.message}; a rougher road than this "
                         f"design takes")
    return r.summary, np.asarray(r.time), np.asarray(r["load_power"]), tuple(r.flags)


def _best_design(body: float, wheel_mass: float, tyre_stiffness: float, road: str, search: dict):
    """The design search's best design for the corner, the housing on either side (module docstring).

    For each side of the housing the search runs on the vehicle's wheel and tyre (the ``medium-car`` template,
    its wheel replaced) at the load the spring would carry with that arrangement: the body's share plus the sprung
    parts of the paper's stack scaled to it (:func:`magspring.vehicle.corners.corner_design`, a stated estimate:
    a design's own sprung parts differ). Every run carries the design's unsprung parts on the wheel. The feasible
    design with the more net energy per km (as the search rates it) is kept.

    Returns
    -------
    (DesignResult or None, dict)
        The kept design (None when neither side has a feasible design) and, per side, the search's message [-].
    """
    from magspring.presets import get_preset
    from magspring.studies.design import optimise_design
    from magspring.vehicle.corners import corner_design

    ref = get_preset("medium-car")
    base = replace(ref, unsprung_mass=float(wheel_mass) + float(ref.masses.unsprung),
                   tyre_stiffness=float(tyre_stiffness))
    found, messages = [], {}
    for housing in ("wheel", "body"):
        load = corner_design(body, wheel_mass, tyre_stiffness, housing=housing).sprung_load
        d = optimise_design(load, road, baselines=False, allow_infeasible=True, base=base, housing=housing, **search)
        messages[housing] = f"{load:.1f} kg on the spring: {d.message}"
        if d.feasible and d.car is not None:
            found.append(d)
    best = max(found, key=lambda d: float(d.energy["net_wh_per_km"])) if found else None
    return best, messages


def pays_study(*, vehicle: str = "compact-ev", cycles: tuple[str, ...] = ("udds", "hwfet"), road: str = "C",
               seed: int = 0, cycle_seconds: float | None = None, design_search: dict | None = None,
               damper_added_mass: float = REGEN_DAMPER_ADDED_MASS, dx: float = 0.05) -> xr.Dataset:
    """Harvest against the energy its mass costs, for three suspensions on one corner (module docstring).

    Parameters
    ----------
    vehicle : str, optional
        Vehicle preset (:data:`magspring.vehicle.vehicles.VEHICLES`) [-].
    cycles : tuple of str, optional
        Drive cycles (:data:`magspring.vehicle.cycles.CYCLES`) [-].
    road : str, optional
        ISO 8608 class letter of both the cycle runs and the design search [-].
    seed : int, optional
        Seed of the road track (the design search has its own, in ``design_search``) [-].
    cycle_seconds : float, optional
        Drive only the first ``cycle_seconds`` of each cycle (quick runs) [s]; None: the whole cycle.
    design_search : dict, optional
        Keywords of :func:`~magspring.studies.design.optimise_design` (popsize, maxiter, duration [s], settle [s],
        seed); default a reduced budget (``_DESIGN_SEARCH_FULL``) [-].
    damper_added_mass : float, optional
        Mass the regenerative damper adds to the corner [kg].
    dx : float, optional
        Spacing of the synthetic road [m].

    Returns
    -------
    xarray.Dataset
        Dims ``suspension`` (:data:`PAYS_SUSPENSIONS`) x ``cycle``: ``harvest_wh_per_km`` (+ ``_se``),
        ``added_mass`` [kg], ``mass_cost_wh_per_km``, ``net_wh_per_km`` [Wh/km], ``net_share`` [-],
        ``break_even_mass`` [kg], ``payback_min_km``, ``payback_max_km`` [km]; per cycle ``propulsion_wh_per_km``,
        ``distance`` [m], ``duration`` [s]; per suspension ``material_cost_low/high`` [USD],
        ``unsprung_added`` [kg]; attrs with the provenance and ``choices`` (JSON).
    """
    from magspring.studies.paper_common import _version
    from magspring.studies.trip import DEFAULT_WHEELBASE, LEAVES_OUT, corner_harvest, corner_tracks
    from magspring.vehicle.corners import corner_design
    from magspring.vehicle.cost import component_cost, energy_price_for, payback_range
    from magspring.vehicle.cycles import load_cycle
    from magspring.vehicle.roadload import added_mass_energy, break_even_mass, propulsion_energy
    from magspring.vehicle.vehicles import get_vehicle

    veh = get_vehicle(vehicle)
    if not cycles:
        raise InputError("cycles is empty; give at least one drive-cycle name, e.g. ('udds', 'hwfet')")
    cycs = [load_cycle(c) for c in cycles]
    if cycle_seconds is not None:
        s = check_positive("cycle_seconds", cycle_seconds, "[s]")
        cycs = [c.segment(0.0, min(s, float(c.duration))) if s < c.duration else c for c in cycs]
    m_damper = check_nonnegative("damper_added_mass", damper_added_mass, "[kg]")
    search = dict(_DESIGN_SEARCH_FULL if design_search is None else design_search)

    body = float(veh.corner_loads()[CORNER])
    wheel, k_tyre = float(veh.unsprung_mass_front), float(veh.tyre_stiffness_front)
    corner = corner_design(body, wheel, k_tyre, housing="wheel")
    design, searched = _best_design(body, wheel, k_tyre, road, search)
    if design is None:
        d_car = d_budget = None
        d_copper = math.nan
        design_message = ("no feasible design on either side of the housing: "
                          + "; ".join(f"housing on the {h}: {m}" for h, m in searched.items()))
    else:
        d_car, d_budget = design.car, design.car.masses
        d_copper = float(sum(c.mass for c in d_budget.components if c.name == "coil"))
        design_message = f"housing on the {design.energy['housing']}: {design.message}"

    # each cycle's front-left track, drawn as trip() draws it
    wheelbase = float(getattr(veh, "wheelbase", None) or DEFAULT_WHEELBASE)
    tracks = [corner_tracks(road, float(c.distance), seed=int(seed), wheelbase=wheelbase, dx=float(dx))[0][CORNER]
              for c in cycs]

    cars = (corner.car, d_car) if d_car is not None else (corner.car,)
    jobs = [(car, j) for car in cars for j in range(len(cycs))]
    with ThreadPoolExecutor(max_workers=min(len(jobs), 2)) as pool:
        runs = list(pool.map(lambda job: _corner_run(job[0], cycs[job[1]], tracks[job[1]], int(seed)), jobs))

    n_c = len(cycs)
    shape = (len(PAYS_SUSPENSIONS), n_c)
    harvest, harvest_se = np.zeros(shape), np.zeros(shape)
    added, cost, be = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    pay_min, pay_max = np.full(shape, np.nan), np.full(shape, np.nan)
    prop = np.array([float(propulsion_energy(veh, c).wh_per_km) for c in cycs])
    nan = math.nan
    masses = (corner.device_mass, nan if d_budget is None else float(d_budget.total), m_damper)
    copper = (sum(float(c.mass) for c in corner.budget.components if c.name == "coil"), d_copper, 0.0)
    magnets = (float(corner.car.suspension_spring.magnet_mass),
               nan if d_car is None else float(d_car.suspension_spring.magnet_mass), 0.0)
    simulated = (0, 1) if d_car is not None else (0,)  # the suspensions with their own cycle runs
    material = {i: component_cost(magnets[i], copper[i]) for i in simulated}
    price = energy_price_for(veh)
    flags = []
    for j, c in enumerate(cycs):
        harvest[1, j] = harvest_se[1, j] = nan  # no feasible design: the best design's row stays NaN
        for i in simulated:
            summary, t, p, fl = runs[i * n_c + j]
            harvest[i, j], harvest_se[i, j] = corner_harvest(summary, t, p, c)
            flags += [f"{PAYS_SUSPENSIONS[i]} on {c.name}: {f}" for f in fl]
        harvest[2, j], harvest_se[2, j] = harvest[0, j], harvest_se[0, j]  # the damper: the same harvest as (1)
        for i in range(3):
            added[i, j] = masses[i]
            ok = math.isfinite(masses[i])
            cost[i, j] = float(added_mass_energy(veh, c, masses[i])) if ok else nan
            be[i, j] = float(break_even_mass(veh, c, harvest[i, j])) if ok else nan
    net = harvest - cost
    for j in range(n_c):
        for i in simulated:
            pay_min[i, j], pay_max[i, j] = payback_range(material[i], float(net[i, j]), price)
        if net[2, j] <= 0.0:
            pay_min[2, j] = pay_max[2, j] = math.inf

    dims = ("suspension", "cycle")
    wh = "Wh/km"
    ds = xr.Dataset(
        {
            "harvest_wh_per_km": (dims, harvest, {"units": wh, "long_name": "recoverable energy per km"}),
            "harvest_se_wh_per_km": (dims, harvest_se, {"units": wh, "long_name": "standard error of the harvest"}),
            "added_mass": (dims, added, {"units": "kg", "long_name": "mass the suspension adds to the corner"}),
            "mass_cost_wh_per_km": (dims, cost, {"units": wh, "long_name": "energy the added mass costs"}),
            "net_wh_per_km": (dims, net, {"units": wh, "long_name": "harvest less the mass cost"}),
            "net_share": (dims, net / prop[None, :], {"units": "1", "long_name": "net over propulsion energy"}),
            "break_even_mass": (dims, be, {"units": "kg", "long_name": "added mass the harvest pays for"}),
            "payback_min_km": (dims, pay_min, {"units": "km", "long_name": "shortest payback distance"}),
            "payback_max_km": (dims, pay_max, {"units": "km", "long_name": "longest payback distance"}),
            "propulsion_wh_per_km": (("cycle",), prop, {"units": wh, "long_name": "vehicle propulsion energy"}),
            "distance": (("cycle",), [float(c.distance) for c in cycs], {"units": "m", "long_name": "distance"}),
            "duration": (("cycle",), [float(c.duration) for c in cycs], {"units": "s", "long_name": "duration"}),
            "material_cost_low": (("suspension",), [material[i].low if i in material else nan for i in range(3)],
                                  {"units": "USD", "long_name": "magnet and copper cost, low"}),
            "material_cost_high": (("suspension",), [material[i].high if i in material else nan for i in range(3)],
                                   {"units": "USD", "long_name": "magnet and copper cost, high"}),
            "unsprung_added": (("suspension",), [float(corner.budget.unsprung),
                                                 nan if d_budget is None else float(d_budget.unsprung), nan],
                               {"units": "kg", "long_name": "device mass on the wheel"}),
            "magnet_mass": (("suspension",), [magnets[0], magnets[1], 0.0], {"units": "kg", "long_name": "NdFeB"}),
            "design_eval_harvest_wh_per_km": ((), nan if design is None else design_eval_harvest(design),
                                              {"units": wh, "long_name": "best design's harvest as the search rates "
                                                                         "it (constant speeds, time-weighted)"}),
        },
        coords={"suspension": list(PAYS_SUSPENSIONS), "cycle": [c.name for c in cycs]},
    )
    choices = {
        "vehicle": f"{veh.name}, corner {CORNER}: body load {body:.1f} kg, wheel {wheel:g} kg, tyre {k_tyre:g} N/m",
        "road": f"ISO 8608 class {road.strip().upper()}, seed {int(seed)} (the front-left track of trip())",
        "cycles": [f"{c.name}: {float(c.duration):.0f} s, {float(c.distance) / 1000:.2f} km" for c in cycs],
        "paper_corner": "vehicle.corners.corner_design for the corner (the paper's stack scaled to its load), "
                        "housing on the wheel",
        "best_design": {"search": f"optimise_design(load, road {road}, {search}, housing on the wheel and on the "
                                  f"body) - a reduced budget (the CLI default search takes minutes); the feasible "
                                  f"design with the more net Wh/km is kept",
                        "kept": design_message, "searched": searched},
        "best_design_masses": "the search's design_budget (guide=DEFAULT_GUIDE, electronics 1 kW rating, coil "
                              "copper from design_winding_for at the design's K_t and R_coil, housing on the search's "
                              "side); its unsprung parts on the wheel in the search's runs and the cycle runs; the "
                              "spring carries the body share + the sprung parts of the paper's stack scaled to it "
                              "(an estimate of the design's own), and all its parts count as added mass",
        "regen_damper": {"added_mass_kg": m_damper, "harvest": "the paper corner's", "source": REGEN_DAMPER_SOURCE},
        "harvest": "recoverable power (load x MPPT x system efficiency) over the cycle, per km; SE from 250 m "
                   "distance batch means",
        "cost": "added_mass_energy on the whole vehicle and cycle (battery side); nothing replaced is subtracted",
        "leaves_out": list(LEAVES_OUT),
    }
    ds.attrs.update({
        "study": "pays", "title": "Does the concept pay for itself?", "paper_ref": "issue 18, net energy",
        "vehicle": veh.name, "corner": CORNER, "road_class": road.strip().upper(), "seed": int(seed),
        "design_message": design_message, "regen_damper_source": REGEN_DAMPER_SOURCE,
        "flags": json.dumps(flags), "choices": json.dumps(choices), "magspring_version": _version(),
    })
    return ds
