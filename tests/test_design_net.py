"""The design search ranks by net Wh/km (issue 18, part D): every design's mass budget, what carrying it costs on a
vehicle, its net energy per km, the flag of a design whose mass costs more than it harvests, and ``magspring
design``'s tables."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from magspring.cli import main
from magspring.constants import NDFEB_DENSITY, G
from magspring.errors import InputError
from magspring.physics.spring import MagneticSpring
from magspring.studies.design import optimise_design
from magspring.studies.design.net import (
    COPPER_PER_MOVING_MAGNET,
    DesignEnergy,
    design_budget,
    design_energy,
    net_ranking,
    speed_cost_coefficients,
)
from magspring.vehicle import (
    break_even_mass,
    constant_speed_cycle,
    get_vehicle,
    harvest_to_source,
    mass_energy_coefficient,
)

KMH = 1 / 3.6
TINY = dict(speeds=(50 * KMH, 100 * KMH), duration=5.0, settle=1.0, popsize=3, maxiter=2, seed=3,
            baselines=False, confidence=0.5)
# 5 s records: the search judges the record's estimates themselves (confidence=0.5); the confidence bound is
# tested in tests/test_design_confidence.py
WH_PER_KM = 1000.0 / 3600.0  # J/m -> Wh/km


@pytest.fixture(scope="module")
def tiny():
    """The tiny search of tests/test_design.py on a class C road, ranked by harvest (the default)."""
    return optimise_design(400.0, "C", **TINY)


@pytest.fixture(scope="module")
def paper_spring():
    return MagneticSpring(radius=0.12, thickness=0.12, travel=0.5)


# ---------------------------------------------------------------------------------------------------------------------
# one design by hand
# ---------------------------------------------------------------------------------------------------------------------
def test_cost_per_kg_at_constant_speed_is_rolling_resistance():
    veh = get_vehicle("compact-ev")
    coef = speed_cost_coefficients(veh, [30 * KMH, 80 * KMH, 130 * KMH])
    # constant speed on the flat: no acceleration, no braking: g c_rr / eta_dt [J/m/kg]
    np.testing.assert_allclose(coef, G * veh.c_rr / veh.drivetrain_efficiency * WH_PER_KM, rtol=1e-9)


def test_net_equals_harvest_minus_coefficient_times_mass_by_hand(paper_spring):
    veh = get_vehicle("compact-ev")
    y0 = paper_spring.equilibrium(400.0)
    v = np.array([30 * KMH, 80 * KMH, 130 * KMH])
    w = np.array([0.5, 0.3, 0.2])
    p = np.array([3.0, 9.0, 14.0])  # recoverable power [W]
    en = design_energy(paper_spring, static_gap=y0, speeds=v, weights=w, recoverable_power=p, vehicle=veh,
                       k_t=75.0, r_coil=2.0)
    # harvest per km of the time-share mix: its energy over its distance
    harvest = float(np.dot(w, p) / np.dot(w, v)) * WH_PER_KM
    assert en.harvest_wh_per_km == pytest.approx(harvest, rel=1e-12)
    # the three magnets from geometry (NdFeB 7500 kg/m^3), every component on the list, the total their sum
    magnet = NDFEB_DENSITY * math.pi * 0.12**2 * 0.12
    names = [c.name for c in en.budget.components]
    assert names == ["moving magnet", "bottom fixed magnet", "top fixed magnet", "coil", "guide bushes", "housing",
                     "power electronics"]
    assert en.budget["top fixed magnet"].mass == pytest.approx(magnet, rel=1e-12)
    assert en.added_mass_kg == pytest.approx(sum(c.mass for c in en.budget.components), rel=1e-12)
    assert en.added_mass_kg > 3 * magnet + 10.0  # coil, guide, housing and electronics weigh something
    # housing on the wheel: everything but the moving magnet and the electronics is unsprung
    assert en.unsprung_added_kg == pytest.approx(en.added_mass_kg - magnet - en.budget["power electronics"].mass)
    cost = mass_energy_coefficient(veh, constant_speed_cycle(80 * KMH, distance=10e3)) * en.added_mass_kg
    assert en.mass_cost_wh_per_km == pytest.approx(cost, rel=1e-9)
    assert en.net_wh_per_km == pytest.approx(harvest - cost, rel=1e-9)
    # the per-speed rows average to the totals with the distance shares
    d = np.array([r["distance_share"] for r in en.per_speed])
    np.testing.assert_allclose(d, w * v / np.dot(w, v), rtol=1e-12)
    assert np.dot(d, [r["net_wh_per_km"] for r in en.per_speed]) == pytest.approx(en.net_wh_per_km, rel=1e-9)
    # wheel hop: the 40 kg wheel plus the device's unsprung parts, the 200 kN/m tyre and the spring at y0
    k = float(paper_spring.stiffness(y0))
    assert en.wheel_hop_Hz == pytest.approx(math.sqrt((k + 200e3) / (40.0 + en.unsprung_added_kg)) / (2 * math.pi))
    assert 6.0 < en.wheel_hop_Hz < 8.0  # ~100 kg on the wheel drops wheel hop from ~12 Hz to ~7 Hz (issue 18)
    # break-even: the mass whose cost equals the harvest; at one constant speed the closed form of roadload
    one = design_energy(paper_spring, static_gap=y0, speeds=[80 * KMH], weights=[1.0], recoverable_power=[9.0],
                        vehicle=veh, k_t=75.0, r_coil=2.0)
    assert one.break_even_mass_kg == pytest.approx(
        break_even_mass(veh, constant_speed_cycle(80 * KMH, distance=10e3), one.harvest_wh_per_km), rel=1e-6)
    assert en.break_even_mass_kg * en.mass_cost_wh_per_km / en.added_mass_kg == pytest.approx(harvest, rel=1e-12)
    # 143 kg cost ~4 Wh/km; 26 W harvested at 130 km/h is ~0.1 Wh/km: flagged
    assert en.costs_more_than_it_harvests and en.flag.startswith("its mass costs more energy than it harvests")


def test_a_light_design_that_harvests_enough_is_not_flagged(paper_spring):
    veh = get_vehicle("compact-ev")
    y0 = paper_spring.equilibrium(400.0)
    en = design_energy(paper_spring, static_gap=y0, speeds=[20.0], weights=[1.0], recoverable_power=[3000.0],
                       vehicle=veh, k_t=75.0, r_coil=2.0)
    assert en.net_wh_per_km == pytest.approx(3000.0 / 20.0 * WH_PER_KM - en.mass_cost_wh_per_km, rel=1e-12)
    assert en.net_wh_per_km > 0 and not en.costs_more_than_it_harvests and en.flag == ""
    assert en.as_dict()["costs_more_than_it_harvests"] is False


def test_a_conventional_car_counts_the_fuel_the_harvest_saves(paper_spring):
    veh = get_vehicle("mid-size-car")
    y0 = paper_spring.equilibrium(400.0)
    en = design_energy(paper_spring, static_gap=y0, speeds=[25.0], weights=[1.0], recoverable_power=[10.0],
                       vehicle=veh, k_t=75.0, r_coil=2.0)
    factor = harvest_to_source(veh, 1.0)
    assert factor > 1.0
    assert en.harvest_wh_per_km == pytest.approx(10.0 / 25.0 * WH_PER_KM * factor, rel=1e-12)
    assert en.vehicle == veh.name


def test_copper_from_the_winding_or_a_stated_estimate(paper_spring):
    from magspring.physics.winding import design_winding_for
    from magspring.presets import MEDIUM_CAR_WINDING

    y0 = paper_spring.equilibrium(400.0)
    budget, src = design_budget(paper_spring, static_gap=y0, k_t=75.0, r_coil=2.0)
    assert budget["coil"].mass == pytest.approx(design_winding_for(paper_spring, y0, 75.0, r_coil_target=2.0,
                                                                   length=0.36).copper_mass, rel=1e-12)
    # 3 h long: for the paper's stack at 75 N/A and 2 ohm it is the medium-car winding
    assert budget["coil"].mass == pytest.approx(MEDIUM_CAR_WINDING.copper_mass, rel=1e-6)
    assert src.startswith("design_winding_for") and "444 turns" in src
    budget, src = design_budget(paper_spring, static_gap=y0, winding=MEDIUM_CAR_WINDING)
    assert budget["coil"].mass == pytest.approx(MEDIUM_CAR_WINDING.copper_mass) and src == "the design's winding"
    # no winding 3 h long reaches K_t^2 / R = 45 kN s/m on a small stack: the estimate, said so
    small = MagneticSpring(radius=0.1, thickness=0.08, travel=0.4)
    budget, src = design_budget(small, static_gap=small.equilibrium(400.0), k_t=300.0, r_coil=2.0)
    assert src.startswith("estimate") and "no winding" in src
    assert budget["coil"].mass == pytest.approx(COPPER_PER_MOVING_MAGNET * small.moving_magnet_mass, rel=1e-12)
    # the estimate is the medium-car device's ratio
    assert COPPER_PER_MOVING_MAGNET == pytest.approx(
        MEDIUM_CAR_WINDING.copper_mass / MagneticSpring(radius=0.12, thickness=0.12, travel=0.5).moving_magnet_mass,
        rel=1e-3)
    with pytest.raises(InputError, match="k_t > 0"):
        design_budget(paper_spring, static_gap=y0)


def test_design_energy_rejects_bad_input(paper_spring):
    kw = dict(static_gap=0.1, k_t=75.0, r_coil=2.0)
    with pytest.raises(InputError, match="one value per speed"):
        design_energy(paper_spring, speeds=[10.0, 20.0], weights=[1.0], recoverable_power=[1.0, 2.0], **kw)
    with pytest.raises(InputError, match="speeds must be finite and > 0"):
        design_energy(paper_spring, speeds=[0.0], weights=[1.0], recoverable_power=[1.0], **kw)
    with pytest.raises(InputError, match="weights must be"):
        design_energy(paper_spring, speeds=[10.0], weights=[-1.0], recoverable_power=[1.0], **kw)
    with pytest.raises(InputError, match="compact-ev"):  # an unknown vehicle lists the valid names
        design_energy(paper_spring, speeds=[10.0], weights=[1.0], recoverable_power=[1.0], vehicle="leaf", **kw)


# ---------------------------------------------------------------------------------------------------------------------
# the search
# ---------------------------------------------------------------------------------------------------------------------
def test_the_searched_design_carries_its_net_energy_by_hand(tiny):
    veh = get_vehicle("compact-ev")
    e = tiny.energy
    assert e["vehicle"] == "compact-ev"
    # harvest: recoverable = load power x MPPT x system efficiency of the base car, per km of the speeds' mix
    eff = tiny.car.efficiency
    p = tiny.per_speed["mean_load_power_W"].to_numpy() * eff.mppt * eff.system
    v = tiny.per_speed["speed_m_per_s"].to_numpy()
    w = tiny.per_speed["weight"].to_numpy()
    harvest = float(np.dot(w, p) / np.dot(w, v)) * WH_PER_KM
    assert tiny.harvest_wh_per_km == pytest.approx(harvest, rel=1e-12)
    coef = [mass_energy_coefficient(veh, constant_speed_cycle(x, distance=10e3)) for x in v]
    cost = float(np.dot(w * v / np.dot(w, v), coef)) * tiny.added_mass_kg
    assert tiny.mass_cost_wh_per_km == pytest.approx(cost, rel=1e-9)
    assert tiny.net_wh_per_km == pytest.approx(harvest - cost, rel=1e-9)
    # its mass: the three magnets the search reports, plus copper, guide, housing and electronics
    assert tiny.added_mass_kg > tiny.statics["magnet_mass_kg"] + 10.0
    assert tiny.unsprung_added_kg > 2.0 / 3.0 * tiny.statics["magnet_mass_kg"]
    k, kt = tiny.statics["stiffness_N_per_m"], tiny.car.tyre_stiffness
    # the runs carried the device's unsprung parts on the base car's 40 kg wheel
    assert tiny.car.wheel_mass == pytest.approx(40.0, rel=1e-12)
    assert tiny.car.unsprung_mass == pytest.approx(40.0 + tiny.unsprung_added_kg, rel=1e-12)
    assert tiny.wheel_hop_Hz == pytest.approx(
        math.sqrt((k + kt) / (40.0 + tiny.unsprung_added_kg)) / (2 * math.pi), rel=1e-9)
    # the statics' wheel hop is the run car's (the same 40 kg wheel with the device's unsprung parts, the same tangent
    # stiffness): equal to round-off (a strict "<" here held only by a rounding accident, and failed with numpy 2.4.6)
    assert tiny.wheel_hop_Hz == pytest.approx(tiny.statics["wheel_hop_frequency_Hz"], rel=1e-12)
    # the same figures in the evaluations table, the JSON summary and the dataset's attributes
    row = tiny.evaluations[tiny.evaluations["harvest_rank"] == 1].iloc[0]
    assert row["net_wh_per_km"] == pytest.approx(tiny.net_wh_per_km, rel=1e-12)
    assert tiny.to_dict()["energy"]["net_wh_per_km"] == tiny.net_wh_per_km
    assert json.loads(tiny.to_dataset().attrs["energy_json"])["added_mass_kg"] == pytest.approx(tiny.added_mass_kg)


def test_the_default_heavy_design_is_flagged(tiny):
    assert tiny.feasible and tiny.added_mass_kg > 100.0
    assert tiny.net_wh_per_km < 0 and tiny.costs_more_than_it_harvests
    assert "its mass costs more energy than it harvests" in tiny.message
    assert tiny.energy["flag"] in tiny.message


def test_every_simulated_design_has_a_net_and_the_ranking_orders_it(tiny):
    ev = tiny.evaluations
    sim = ev[ev["simulated"].astype(bool)]
    assert sim["net_wh_per_km"].notna().all()
    assert ev[~ev["simulated"].astype(bool)]["net_wh_per_km"].isna().all()
    np.testing.assert_allclose(sim["net_wh_per_km"], sim["harvest_wh_per_km"] - sim["mass_cost_wh_per_km"],
                               rtol=1e-12)
    rk = tiny.net_ranking()
    assert len(rk) >= 2 and rk["feasible"].all()
    assert np.all(np.diff(rk["net_wh_per_km"].to_numpy()) <= 0)
    assert rk["net_rank"].tolist() == list(range(1, len(rk) + 1))
    assert rk["net_wh_per_km"].iloc[0] == pytest.approx(ev.loc[ev["feasible"], "net_wh_per_km"].max())
    # harvest and net order the designs differently (mass dominates the net)
    assert rk["harvest_rank"].iloc[0] != 1
    assert len(tiny.net_ranking(2)) == 2


def test_rank_net_returns_the_feasible_design_with_the_most_net(tiny):
    by_net = optimise_design(400.0, "C", **TINY, rank="net")
    assert by_net.optimiser["evaluations"] == tiny.optimiser["evaluations"]  # the same search
    assert by_net.net_wh_per_km == pytest.approx(tiny.net_ranking()["net_wh_per_km"].iloc[0], rel=1e-12)
    assert by_net.net_wh_per_km > tiny.net_wh_per_km
    assert by_net.mean_load_power_W < tiny.mean_load_power_W


def test_without_a_vehicle_there_are_no_energy_figures():
    res = optimise_design(400.0, "C", **TINY, vehicle=None)
    assert res.energy == {} and math.isnan(res.net_wh_per_km) and not res.costs_more_than_it_harvests
    assert "net_wh_per_km" not in res.evaluations.columns
    assert "costs more energy" not in res.message
    with pytest.raises(InputError, match="no net_wh_per_km column"):
        net_ranking(res.evaluations)


@pytest.mark.parametrize("kw, match", [({"vehicle": "leaf"}, "compact-ev"), ({"rank": "cost"}, "harvest"),
                                       ({"rank": "net", "vehicle": None}, "needs a vehicle")])
def test_bad_vehicle_or_rank_fails_before_the_search(kw, match, monkeypatch):
    import magspring.studies.design.search as search

    def no_search(*a, **k):
        raise AssertionError("the search started")

    monkeypatch.setattr(search, "_Evaluator", no_search)
    with pytest.raises(InputError, match=match):
        optimise_design(400.0, "C", **{**TINY, **kw})


def test_a_winding_design_counts_its_own_copper():
    res = optimise_design(400.0, "C", coil="winding", **TINY)
    coil = [c for c in res.energy["budget"] if c["name"] == "coil"]
    assert len(coil) == 1 and coil[0]["side"] == "unsprung"
    assert coil[0]["mass_kg"] == pytest.approx(res.coil["copper_mass_kg"], rel=1e-12)
    assert res.energy["copper_source"] == "the design's winding"


def test_design_energy_is_a_frozen_record(paper_spring):
    en = design_energy(paper_spring, static_gap=paper_spring.equilibrium(400.0), speeds=[20.0], weights=[1.0],
                       recoverable_power=[5.0], k_t=75.0, r_coil=2.0)
    assert isinstance(en, DesignEnergy)
    with pytest.raises(AttributeError):
        en.added_mass_kg = 0.0


# ---------------------------------------------------------------------------------------------------------------------
# magspring design
# ---------------------------------------------------------------------------------------------------------------------
CLI = ["design", "--mass", "400", "--road", "C", "--speeds", "50km/h,100km/h", "--duration", "5s", "--maxiter", "2",
       "--confidence", "0.5",
       "--popsize", "3", "--seed", "3"]


def test_cli_lists_every_mass_and_ranks_by_net(capsys):
    assert main(CLI) == 0
    out = capsys.readouterr().out
    flat = " ".join(out.split())
    for name in ("moving magnet", "bottom fixed magnet", "top fixed magnet", "coil", "guide bushes", "housing",
                 "power electronics"):
        assert f"│ {name} " in out, name
    assert "masses the design adds" in flat and "energy per km on the compact-ev" in flat
    assert "feasible designs ranked by net Wh/km" in flat and "harvest rank" in flat
    assert "its mass costs more energy than it harvests" in flat


def test_cli_json_vehicle_and_rank(capsys):
    assert main([*CLI, "--json", "--vehicle", "mid-size-car", "--rank", "net"]) == 0
    rep = json.loads(capsys.readouterr().out)
    e = rep["energy"]
    assert e["vehicle"] == get_vehicle("mid-size-car").name
    assert {c["name"] for c in e["budget"]} >= {"moving magnet", "coil", "housing", "power electronics"}
    assert e["net_wh_per_km"] == pytest.approx(e["harvest_wh_per_km"] - e["mass_cost_wh_per_km"], rel=1e-12)
    assert rep["net_ranking"][0]["net_wh_per_km"] == pytest.approx(e["net_wh_per_km"], rel=1e-12)  # --rank net
    assert len(rep["net_ranking"]) <= 5


def test_cli_unknown_vehicle_lists_the_valid_names(capsys):
    assert main([*CLI, "--vehicle", "tesla"]) == 2
    err = capsys.readouterr().err
    assert "compact-ev" in err and "mid-size-car" in err


def test_the_pays_study_rates_a_design_as_the_search_does(tiny):
    """studies.pays.design_eval_harvest (the search's own rating, beside the cycle's) equals the design's
    harvest_wh_per_km: one definition of the driving mix's energy over its distance."""
    from magspring.studies.pays import design_eval_harvest

    assert design_eval_harvest(tiny) == pytest.approx(tiny.harvest_wh_per_km, rel=1e-12)
