"""Design studies (issue 8): vectorised statics, feasibility with binding constraints, the optimiser, the trade-off
and ``magspring design``."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pandas as pd
import pytest

from magspring.cli import main
from magspring.constants import MU_0, G
from magspring.errors import InputError, PhysicsError
from magspring.physics.magnets import charge_model_force
from magspring.physics.spring import MagneticSpring
from magspring.report.design_plots import plot_tradeoff
from magspring.studies.design import (
    DesignBounds,
    feasibility,
    optimise_design,
    pareto_front,
    spring_statics,
)

KMH = 1 / 3.6
TINY = dict(speeds=(50 * KMH, 100 * KMH), duration=5.0, settle=1.0, popsize=3, maxiter=2, seed=3,
            confidence=0.5)
# 5 s records: the search judges the record's estimates themselves (confidence=0.5); the confidence bound is
# tested in tests/test_design_confidence.py


@pytest.fixture(scope="module")
def tiny():
    """A tiny optimisation on an ISO class C road (54 designs, ~100 runs of 5 s)."""
    return optimise_design(400.0, "C", **TINY)


# ---------------------------------------------------------------------------------------------------------------------
# statics
# ---------------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("geom", [(0.12, 0.12, 0.5), (0.1, 0.1, 0.5), (0.15, 0.1, 0.5), (0.05, 0.02, 0.6),
                                  (0.15, 0.15, 0.15), (0.07, 0.03, 0.12)])
def test_statics_match_the_spring_model(geom):
    R, h, L = geom
    s = MagneticSpring(radius=R, thickness=h, travel=L)
    st = spring_statics(400.0, R, h, L)
    assert st["max_load_N"] == pytest.approx(s.max_load, rel=1e-11)
    assert st["magnet_mass_kg"] == pytest.approx(s.magnet_mass, rel=1e-12)
    if s.max_load <= 400.0 * G:
        assert np.isnan(st["static_gap_m"]) and np.isnan(st["natural_frequency_Hz"])
        return
    y0 = s.equilibrium(400.0)
    assert st["static_gap_m"] == pytest.approx(y0, rel=1e-9, abs=1e-12)
    assert st["stiffness_N_per_m"] == pytest.approx(float(s.stiffness(y0)), rel=1e-8)
    assert st["natural_frequency_Hz"] == pytest.approx(s.natural_frequency(400.0), rel=1e-8)


def test_statics_reproduce_the_measured_numbers():
    st = spring_statics(400.0, [0.12, 0.10, 0.15], [0.12, 0.10, 0.10], 0.5)
    assert st["static_gap_m"][0] == pytest.approx(0.106, abs=5e-4)
    np.testing.assert_allclose(st["natural_frequency_Hz"], [1.86, 2.03, 1.80], atol=6e-3)
    assert st["magnet_mass_kg"][0] == pytest.approx(122.0, abs=0.5)


def test_every_static_gap_is_a_root_of_the_force_balance():
    # the statics' Newton kept the midpoint of its bracket when a residual came out exactly 0.0 (an exact root): on
    # this grid 339 of 62,905 load-carrying springs had gaps off by up to 1.3e-7 relative (force residuals up to
    # 2e-8 of the weight). Every returned gap must balance the weight to the solver's tolerance.
    R, h, L = np.meshgrid(np.linspace(0.05, 0.2, 40), np.linspace(0.02, 0.2, 40), np.linspace(0.1, 0.8, 40),
                          indexing="ij")
    st = spring_statics(400.0, R, h, L)
    ok = np.isfinite(st["static_gap_m"])
    assert ok.sum() > 60_000
    y, r, hh, ll = st["static_gap_m"][ok], R[ok], h[ok], L[ok]
    pref = 1.45**2 / MU_0  # B_r^2 / mu0, the default N52-like remanence
    net = charge_model_force(y, r, hh, pref) - charge_model_force(ll - y, r, hh, pref)
    worst = float(np.max(np.abs(net - 400.0 * G)) / (400.0 * G))
    assert worst < 1e-10


def test_statics_validate_and_broadcast():
    with pytest.raises(InputError, match="radius"):
        spring_statics(400.0, [0.1, -0.1], 0.1, 0.5)
    with pytest.raises(InputError, match="mass"):
        spring_statics(0.0, 0.1, 0.1, 0.5)
    st = spring_statics(300.0, np.linspace(0.08, 0.15, 4)[:, None], 0.1, np.array([0.3, 0.5, 0.6]))
    assert st["static_gap_m"].shape == (4, 3)


# ---------------------------------------------------------------------------------------------------------------------
# feasibility
# ---------------------------------------------------------------------------------------------------------------------
def test_400kg_at_2hz_is_feasible_within_015m():
    rep = feasibility(400.0, frequency=2.0, max_radius=0.15, points=16)
    assert rep.feasible and rep.require_feasible() is rep
    fam = rep.family
    assert (fam.radius_m <= 0.15 + 1e-12).all() and (fam.natural_frequency_Hz <= 2.0).all()
    assert (fam.load_margin >= 1.5).all() and (fam.static_gap_m >= 0.05).all()
    assert (fam.travel_m - fam.static_gap_m >= 0.05 - 1e-12).all()
    assert fam.magnet_mass_kg.is_monotonic_increasing
    b = rep.lightest
    s = MagneticSpring(radius=b["radius_m"], thickness=b["thickness_m"], travel=b["travel_m"])
    assert s.natural_frequency(400.0) == pytest.approx(b["natural_frequency_Hz"], rel=1e-8)
    assert b["magnet_volume_m3"] == pytest.approx(s.magnet_volume, rel=1e-12)
    assert "lightest" in rep.message and int(rep.grid["feasible"].sum()) == len(fam)


def test_400kg_at_15hz_names_the_binding_constraint_and_the_numbers():
    rep = feasibility(400.0, frequency=1.5, max_radius=0.15, points=16)
    assert not rep.feasible and rep.family.empty
    assert any("natural frequency <= 1.5 Hz" in b for b in rep.binding)
    assert any("travel budget" in b for b in rep.binding)
    f_min = rep.nearest["min_natural_frequency_Hz"]
    assert 1.6 < f_min < 1.8
    assert f"f_n >= {f_min:.2f} Hz" in rep.message
    g = rep.nearest["min_natural_frequency_geometry"]  # the number is computed, at a geometry that exists
    s = MagneticSpring(radius=g["radius_m"], thickness=g["thickness_m"], travel=g["travel_m"])
    assert s.natural_frequency(400.0) == pytest.approx(f_min, rel=1e-8)
    need = rep.nearest["needs_travel_m"]
    assert need > 0.6 and f"needs L >= {need:.3f} m" in rep.message
    assert rep.nearest["needs_radius_m"] is None and "no R up to" in rep.message
    assert feasibility(400.0, frequency=1.5, max_travel=need * 1.02, points=16).feasible
    with pytest.raises(PhysicsError, match=r"natural frequency <= 1\.5 Hz"):
        rep.require_feasible()


def test_needs_radius_and_magnet_budget_are_computed():
    rep = feasibility(2000.0, frequency=2.0, max_radius=0.06, points=12)
    assert not rep.feasible and any("radius budget" in b for b in rep.binding)
    need = rep.nearest["needs_radius_m"]
    assert 0.06 < need < 0.24 and f"needs R >= {need:.3f} m" in rep.message
    assert feasibility(2000.0, frequency=2.0, max_radius=need * 1.02, points=12).feasible
    assert "kg at contact" in rep.message  # what the budget can carry
    free = feasibility(400.0, frequency=2.0, points=12)
    capped = feasibility(400.0, frequency=2.0, max_magnet_mass=30.0, points=12)
    assert not capped.feasible and any("magnet-mass budget" in b for b in capped.binding)
    assert capped.nearest["needs_magnet_mass_kg"] == pytest.approx(free.family.magnet_mass_kg.min())


def test_a_heavier_corner_never_needs_smaller_magnets():
    lightest, radius = [], []
    for m in (200.0, 300.0, 400.0, 500.0, 600.0):
        fam = feasibility(m, frequency=2.0, points=12).family
        lightest.append(fam.magnet_mass_kg.min())
        radius.append(fam.radius_m.min())
    assert np.all(np.diff(lightest) >= 0) and lightest[-1] > lightest[0]
    assert np.all(np.diff(radius) >= 0)
    # continuous form: equal radius and thickness, L = 0.5 m: the smallest radius that reaches f_n <= 1.9 Hz grows
    # with the mass (f_n is not monotone in R at a fixed travel: big magnets lift the moving one to the top magnet)

    def radius_for(mass: float, f: float = 1.9) -> float:
        grid = np.linspace(0.05, 0.3, 251)
        fn = spring_statics(mass, grid, grid, 0.5)["natural_frequency_Hz"]
        i = int(np.argmax(fn <= f))
        assert i > 0 and fn[i] <= f
        a, b = grid[i - 1], grid[i]
        for _ in range(50):
            mid = 0.5 * (a + b)
            fm = float(spring_statics(mass, mid, mid, 0.5)["natural_frequency_Hz"])
            a, b = (mid, b) if (np.isnan(fm) or fm > f) else (a, mid)
        return b

    rs = [radius_for(m) for m in (300.0, 400.0, 500.0)]
    assert rs[0] < rs[1] < rs[2]


def test_stronger_magnets_and_more_room_never_hurt():
    weak = feasibility(400.0, frequency=2.0, grade="N42", points=12).family.magnet_mass_kg.min()
    strong = feasibility(400.0, frequency=2.0, grade="N52", points=12).family.magnet_mass_kg.min()
    assert strong <= weak
    short = feasibility(400.0, frequency=1.5, max_travel=0.4, points=12).nearest["min_natural_frequency_Hz"]
    long_ = feasibility(400.0, frequency=1.5, max_travel=0.6, points=12).nearest["min_natural_frequency_Hz"]
    assert long_ <= short


@pytest.mark.parametrize("kw, match", [
    (dict(frequency=(2.0, 1.0)), "increasing"),
    (dict(frequency="x"), "frequency"),
    (dict(load_margin=0.8), "load_margin"),
    (dict(max_radius=0.01), "min_radius"),
    (dict(points=2), "points"),
    (dict(grade="N99"), "unknown magnet grade"),
    (dict(grade="N42", remanence=1.45), "not both"),
    (dict(search_factor=1.0), "search_factor"),
])
def test_feasibility_rejects_bad_input(kw, match):
    with pytest.raises(InputError, match=match):
        feasibility(400.0, **kw)


# ---------------------------------------------------------------------------------------------------------------------
# optimisation
# ---------------------------------------------------------------------------------------------------------------------
def test_optimised_design_meets_every_constraint_when_resimulated(tiny):
    assert tiny.feasible
    assert all(c["satisfied"] for c in tiny.constraints.values()), tiny.constraints
    ver = tiny.verify()  # magspring.simulate per speed, statics from MagneticSpring
    assert set(tiny.constraints) <= set(ver["constraints"])
    for name, c in ver["constraints"].items():
        assert c["satisfied"] and c["margin"] >= 0.0, (name, c)
    assert ver["mean_load_power_W"] == pytest.approx(tiny.mean_load_power_W, rel=1e-9)
    assert ver["a_w_m_s2"] == pytest.approx(tiny.a_w_m_s2, rel=1e-9)
    p = tiny.params
    assert p["radius_m"] <= 0.15 and round(p["radius_m"] * 1e3, 9) == round(p["radius_m"] * 1e3)  # whole mm
    assert p["r_coil_ohm"] == pytest.approx(p["k_t_N_per_A"] ** 2 / 2812.5)  # motor constant held
    assert tiny.statics["load_margin"] >= 1.5


def test_harvested_power_of_every_design_stays_below_the_road_bound(tiny):
    from magspring.metrics.bound import road_bound

    bounds = [road_bound(gd0=256e-6, speed=v, tyre_stiffness=200e3) for v in TINY["speeds"]]
    assert tiny.road["road_bound_per_speed_W"] == pytest.approx(bounds)
    sims = [e for e in tiny._excitations]
    assert len(sims) == 2
    ev = tiny.evaluations[tiny.evaluations.simulated]
    assert len(ev) > 20
    assert (ev.mean_load_power_W < tiny.road_bound_W).all()
    assert (ev.mean_load_power_W <= ev.mean_electrical_power_W + 1e-12).all()
    assert (tiny.per_speed.mean_load_power_W < tiny.per_speed.road_bound_W).all()
    assert 0 < tiny.mean_load_power_W < tiny.road_bound_W
    assert (tiny.baselines.mean_load_power_W < tiny.road_bound_W).all()


def test_every_run_stays_below_the_bound_and_the_ledger(tiny):
    runs = tiny.runs
    assert len(runs) == 2 * int(tiny.evaluations.simulated.sum())
    assert (runs.mean_load_power_W < runs.road_bound_W).all()
    # harvested <= electrical <= total dissipation (the energy ledger) in every run
    assert (runs.mean_load_power_W <= runs.mean_electrical_power_W + 1e-9).all()
    assert (runs.mean_electrical_power_W <= runs.mean_dissipated_power_W + 1e-9).all()


def test_every_design_is_below_the_bound_on_a_smoother_road_and_other_speeds():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no run above the bound: no PhysicsWarning
        res = optimise_design(400.0, "B", speeds=(40 * KMH, 120 * KMH), duration=30.0, popsize=2, maxiter=1,
                              seed=5, baselines=False, allow_infeasible=True)
    assert res.road["gd0_m3"] == pytest.approx(64e-6)
    runs = res.runs
    assert len(runs) > 20 and (runs.mean_load_power_W < runs.road_bound_W).all()
    assert (runs.mean_load_power_W / runs.road_bound_W).max() < 0.9


def test_a_record_too_short_for_the_bound_is_flagged():
    from magspring.errors import PhysicsWarning

    # the search without the demagnetisation constraint (nominal N52), whose 4 s records exceed the bound; the
    # warning does not depend on the constraint
    with pytest.warns(PhysicsWarning, match="too short"):
        optimise_design(400.0, "B", speeds=(40 * KMH, 120 * KMH), duration=4.0, settle=0.5, popsize=2, maxiter=1,
                        seed=5, baselines=False, allow_infeasible=True, demag=False)


def test_pareto_front_and_plot(tiny):
    import matplotlib.pyplot as plt

    pf = tiny.pareto
    assert not pf.empty and pf.a_w_m_s2.is_monotonic_increasing and pf.mean_load_power_W.is_monotonic_increasing
    ok = tiny.evaluations[tiny.evaluations.feasible_but_comfort]
    for _, r in ok.iterrows():  # nothing beats the front on both objectives
        # r dominates no point of the front (lower a_w and more power than it)
        assert not ((pf.a_w_m_s2 > r.a_w_m_s2) & (pf.mean_load_power_W < r.mean_load_power_W)).any()
        dominated_by = (ok.a_w_m_s2 <= r.a_w_m_s2) & (ok.mean_load_power_W > r.mean_load_power_W)
        on_front = ((pf.radius_m == r.radius_m) & (pf.k_t_N_per_A == r.k_t_N_per_A)).any()
        assert not (on_front and dominated_by.any())
    assert set(tiny.baselines.index) >= {"linear spring, same coil", "passive linear (no harvesting)"}
    assert tiny.baselines.loc["passive linear (no harvesting)", "mean_load_power_W"] == 0.0
    fig = plot_tradeoff(tiny)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("road bound" in t for t in labels) and any("baseline" in t for t in labels)
    plt.close(fig)
    df = pd.DataFrame({"mean_load_power_W": [1.0, 2.0, 1.5, 3.0, 0.5], "a_w_m_s2": [1.0, 1.2, 1.1, 2.0, 0.9]})
    assert pareto_front(df).mean_load_power_W.tolist() == [0.5, 1.0, 1.5, 2.0, 3.0]
    df2 = pd.DataFrame({"mean_load_power_W": [1.0, 0.5, 2.0], "a_w_m_s2": [1.0, 1.5, 0.8]})
    assert pareto_front(df2).mean_load_power_W.tolist() == [2.0]


def test_same_seed_same_design(tiny):
    again = optimise_design(400.0, "C", **TINY, baselines=False)
    assert again.params == tiny.params and again.mean_load_power_W == tiny.mean_load_power_W


def test_infeasible_comfort_names_the_binding_constraint():
    with pytest.raises(PhysicsError, match=r"binding: a_w <= 0\.315 m/s\^2.*a_w = \d\.\d{3} m/s\^2") as exc:
        optimise_design(400.0, "C", max_aw=0.315, baselines=False, **TINY)
    assert "meets every constraint" in str(exc.value)
    res = optimise_design(400.0, "C", max_aw=0.315, baselines=False, allow_infeasible=True, **TINY)
    assert not res.feasible and "a_w <= 0.315" in res.message


def test_infeasible_statics_fail_before_any_simulation():
    with pytest.raises(PhysicsError, match=r"radius budget.*needs R >= 0\.\d+ m"):
        optimise_design(3000.0, "C", bounds=DesignBounds(radius=(0.03, 0.06)), **TINY)


@pytest.mark.parametrize("kw, match", [
    (dict(speeds=()), "speeds"),
    (dict(speeds=(10.0, -1.0)), "speeds"),
    (dict(weights=(1.0,)), "one value per speed"),
    (dict(weights=(1.0, -1.0)), "weights"),
    (dict(road="Z"), "neither an ISO 8608 class"),
    (dict(aw_measure="mean"), "aw_measure"),
    (dict(popsize=1), "popsize"),
    (dict(settle=10.0), "settle"),
    (dict(bounds=DesignBounds(travel=(0.03, 0.5))), "bump-stop clearance"),
    (dict(load_margin=0.5), "load_margin"),
])
def test_optimise_rejects_bad_input(kw, match):
    args = dict(speeds=(20.0, 30.0), duration=3.0)
    args.update(kw)
    with pytest.raises(InputError, match=match):
        optimise_design(400.0, **args)


def test_design_bounds_validate():
    with pytest.raises(InputError, match="increasing"):
        DesignBounds(k_t=(100.0, 10.0))
    with pytest.raises(InputError, match="1 mm"):
        DesignBounds(radius=(0.1, 0.1004))
    assert DesignBounds().as_dict()["travel"] == [0.15, 0.6]


# ---------------------------------------------------------------------------------------------------------------------
# CLI
# ---------------------------------------------------------------------------------------------------------------------
def test_parse_speeds():
    from magspring.cli.design import parse_speeds

    v, w = parse_speeds("30km/h:130km/h")
    assert np.round(v * 3.6, 9).tolist() == [30, 80, 130] and np.allclose(w, 1 / 3)
    v, w = parse_speeds("30km/h:60km/h,100km/h:130km/h", "0.6,0.4")
    assert np.round(v * 3.6, 9).tolist() == [30, 60, 100, 130] and np.allclose(w, [0.3, 0.3, 0.2, 0.2])
    v, _ = parse_speeds("30km/h:130km/h:25km/h")
    assert np.round(v * 3.6, 9).tolist() == [30, 55, 80, 105, 130]
    v, _ = parse_speeds("50km/h,100km/h")
    assert np.round(v * 3.6, 9).tolist() == [50, 100]
    v, _ = parse_speeds("10:30")  # bare numbers are m/s, as everywhere; the 50 km/h spacing rule holds in any unit
    assert np.round(v, 9).tolist() == [10, 20, 30]
    v, _ = parse_speeds("10m/s:30m/s")
    assert np.round(v, 9).tolist() == [10, 20, 30]
    # the old km/h reading of bare numbers is refused with the fix, not silently taken as m/s
    with pytest.raises(InputError, match=r"did you mean 130km/h"):
        parse_speeds("30:130")
    for bad, match in (("", "speed list"), ("30:10", "increasing"), ("a:b", "number"), ("8:16", None),
                       ("0,50", "> 0"), ("1:2:3:4", "too many")):
        if match is None:
            with pytest.raises(InputError, match="one value per"):
                parse_speeds(bad, "1,2")
        else:
            with pytest.raises(InputError, match=match):
                parse_speeds(bad)


def _err(capsys) -> str:
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("magspring: error: ")
    return lines[0]


def test_cli_feasibility(capsys):
    assert main(["design", "--mass", "400", "--feasibility", "--frequency", "1.5", "--max-radius", "150mm"]) == 3
    line = _err(capsys)
    assert "natural frequency <= 1.5 Hz" in line and "f_n >= 1.70 Hz" in line and "needs L >=" in line
    assert main(["design", "--mass", "400kg", "--feasibility", "--frequency", "1:2", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["feasible"] and rep["lightest"]["natural_frequency_Hz"] <= 2.0
    assert rep["frequency_band_Hz"] == [1.0, 2.0]


def test_cli_design_json_and_files(capsys, tmp_path):
    import xarray as xr

    out = tmp_path / "d"
    args = ["design", "--mass", "400", "--road", "C", "--speeds", "50km/h,100km/h", "--duration", "5s",
            "--confidence", "0.5",
            "--maxiter", "2", "--popsize", "3", "--seed", "3", "--out", str(out), "--json"]
    assert main(args) == 0
    rep = json.loads(capsys.readouterr().out)
    for k in ("params", "mean_electrical_power_W", "mean_load_power_W", "road_bound_W", "a_w_m_s2", "constraints"):
        assert k in rep, k
    assert {"radius_m", "thickness_m", "travel_m", "k_t_N_per_A", "r_load_ohm", "c_mech_N_s_per_m"} <= set(
        rep["params"])
    for c in rep["constraints"].values():
        assert {"value", "limit", "margin", "satisfied"} <= set(c) and c["satisfied"]
    assert rep["mean_load_power_W"] < rep["road_bound_W"]
    for f in ("design.json", "design.nc", "pareto.csv", "evaluations.csv", "per_speed.csv", "tradeoff.png"):
        assert (out / f).is_file(), f
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary files left
    ds = xr.open_dataset(out / "design.nc")
    try:
        assert ds.attrs["road_bound_W"] == pytest.approx(rep["road_bound_W"])
        assert "pareto_mean_load_power_W" in ds and "evaluation_a_w_m_s2" in ds
    finally:
        ds.close()
    assert len(pd.read_csv(out / "pareto.csv")) == len(rep["pareto"])
    # the CLI runs the API's search: the same design to the last digit (the CLI settles 2 s, the default)
    api = optimise_design(400.0, "C", **{**TINY, "settle": 2.0}, baselines=False)
    assert rep["params"] == api.params  # power to 1e-12: the CLI rounds its speeds to 1e-12 m/s
    assert rep["mean_load_power_W"] == pytest.approx(api.mean_load_power_W, rel=1e-12)
    assert rep["limits"]["demag_constraint"] is True and rep["limits"]["grades_offered"] == api.limits["grades_offered"]
    assert "demag_margin" in rep["constraints"]


def test_cli_design_infeasible_and_bad_input(capsys, tmp_path):
    args = ["design", "--mass", "400", "--speeds", "50km/h,100km/h", "--duration", "5s", "--maxiter", "2",
            "--popsize", "3", "--seed", "3", "--max-aw", "0.315"]
    assert main(args) == 3
    assert "binding: a_w <= 0.315" in _err(capsys)
    assert main(["design", "--mass", "400", "--speeds", "100km/h:50km/h"]) == 2
    assert "increasing" in _err(capsys)
    assert main(["design", "--mass", "400", "--road", "nonexistent.csv", "--speeds", "50"]) == 2
    assert "neither an ISO 8608 class" in _err(capsys)
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["design", "--mass", "400", "--out", str(f)]) == 2
    assert "not a folder" in _err(capsys)
    assert main(["design", "--mass", "-1", "--feasibility"]) == 2
    assert "mass" in _err(capsys)
    # options are checked in every mode
    assert main(["design", "--mass", "400", "--feasibility", "--max-aw", "-1"]) == 2
    assert "--max-aw must be > 0" in _err(capsys)
    assert main(["design", "--mass", "400", "--feasibility", "--speeds", "0:130km/h"]) == 2
    _err(capsys)
    # --json on an infeasible request: one JSON object that says so on stdout, the one-line error, exit 3
    assert main([*args, "--json"]) == 3
    cap = capsys.readouterr()
    rep = json.loads(cap.out)
    assert rep["feasible"] is False and "binding: a_w <= 0.315" in rep["message"]
    assert cap.err.strip().startswith("magspring: error: ") and len(cap.err.strip().splitlines()) == 1
    assert main(["design", "--mass", "400", "--feasibility", "--frequency", "1.5", "--max-radius", "150mm",
                 "--json"]) == 3
    assert json.loads(capsys.readouterr().out)["feasible"] is False


def test_isclose_constants():
    assert math.isclose(2812.5, 75.0**2 / 2.0)


def test_cli_design_says_which_grades_and_that_the_constraint_is_on(capsys, monkeypatch, tiny):
    import magspring.studies.design as d
    from magspring.cli.design import _print_design

    seen: list[dict] = []

    class _Stop(RuntimeError):
        pass

    def stop(*a, **k):
        seen.append(k)
        raise _Stop("stopped before the search")

    monkeypatch.setattr(d, "optimise_design", stop)
    for extra, line in (([], "grades searched: N52, N45SH, N42SH, N38UH, N35EH (the grade table's, less N35, N42"),
                        (["--no-demag"], "grade: N52 at its nominal B_r = 1.45 T"),
                        (["--grade", "N52"], "grade: N52; demagnetisation constraint on (margin >= 0 at 20 C"),
                        (["--max-temperature", "100C"], "constraint on (margin >= 0 at 100 C")):
        with pytest.raises(_Stop):
            main(["design", "--mass", "400", "--speeds", "50km/h", *extra])
        out = " ".join(capsys.readouterr().out.split())
        assert line in out, out
        assert ("demagnetisation constraint off" in out) == ("--no-demag" in extra)
        assert seen[-1]["demag"] is ("--no-demag" not in extra)
    # the result's table names the grades searched and the constraint
    _print_design(tiny, {}, 1.0)
    out = " ".join(capsys.readouterr().out.split())
    assert re.search(r"grades searched \W N52, N45SH, N42SH, N38UH, N35EH \(default: the grade table's", out), out
    assert re.search(r"demagnetisation constraint \W on \W", out) and "[not imposed]" not in out
