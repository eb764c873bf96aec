"""The spectral fast path of the studies: ``compare(method="spectral")``, the design pre-screen, the vectorised
equivalent linearisation (:mod:`magspring.studies.spectral_fast`) and ``--spectral`` through the real CLI."""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

import magspring as ms
from magspring.cli import main
from magspring.errors import InputError, PhysicsWarning
from magspring.metrics.bound import road_bound
from magspring.spectral import linearise, road_response
from magspring.spectral.equivalent import equivalent_linearisation
from magspring.studies.compare import baseline_suspensions, compare
from magspring.studies.spectral_fast import screen_quarter_cars

V100 = 100 / 3.6
CAR = ms.QuarterCar.from_preset("medium-car")


@pytest.fixture(scope="module")
def road_c():
    return ms.roads.iso8608_profile("C", length=V100 * 125.0, dx=0.05, seed=3)


@pytest.fixture(scope="module")
def spectral_c(road_c):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PhysicsWarning)
        return compare(CAR, road_c, speed=V100, method="spectral")


def test_spectral_compare_has_the_time_domain_columns_and_says_what_it_is(spectral_c, road_c):
    td_cols = set(compare(CAR, road_c, speed=V100, duration=4.0, baselines=("linear",)).columns)
    assert td_cols <= set(spectral_c.columns)
    assert {"valid", "exceedance_probability", "linearisation", "mean_gap_m", "rms_travel_m"} <= set(spectral_c)
    assert spectral_c.attrs["method"] == "spectral"
    assert list(spectral_c.index) == ["magnetic", "linear", "air", "duffing"]
    # only the time domain counts events or finds a maximum; the spectral values have no sampling error
    for col in ("max_travel_m", "tyre_liftoff_events", "bump_stop_events", "mean_load_power_W_se", "a_w_m_s2_se"):
        assert spectral_c[col].isna().all(), col
    assert "model error" in spectral_c.attrs["standard_error"]


def test_spectral_compare_equals_the_spectral_functions_called_directly(spectral_c, road_c):
    band = tuple(road_c.meta["band_cycle_per_m"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PhysicsWarning)
        eq = equivalent_linearisation(CAR, gd0=road_c.meta["gd0_m3"], speed=V100, band=band).summary()
    row = spectral_c.loc["magnetic"]
    for key in ("mean_load_power_W", "mean_electrical_power_W", "mean_total_dissipation_W", "a_w_m_s2",
                "rms_dynamic_tyre_force_N", "rms_travel_m", "mean_gap_m", "exceedance_probability"):
        assert row[key] == pytest.approx(eq[key], rel=1e-12), key
    assert bool(row["valid"]) == eq["valid"]
    # a linear coil spring with no friction or eddy tables: its equivalent linearisation is the tangent model (an
    # independent path: no fixed point)
    car = _design_form()
    df = compare(car, road_c, speed=V100, method="spectral", baselines=("linear",))
    lin = baseline_suspensions(car, names=("linear",))["linear"]
    direct = road_response(linearise(lin), gd0=road_c.meta["gd0_m3"], speed=V100, band=band).summary()
    for key in ("mean_load_power_W", "a_w_m_s2", "rms_dynamic_tyre_force_N"):
        assert df.loc["linear", key] == pytest.approx(direct[key], rel=1e-6), key
    assert spectral_c.loc["magnetic", "road_bound_W"] == pytest.approx(
        road_bound(gd0=road_c.meta["gd0_m3"], speed=V100, tyre_stiffness=CAR.tyre_stiffness), rel=1e-12)


def test_spectral_compare_agrees_with_the_time_domain_on_class_c(spectral_c, road_c):
    # 120 s averaged: batch-means SE ~2-3 % of power and a_w. Allowed: 3 standard errors (sampling) plus 5 % (the
    # Gaussian closure and the linear tyre: the accuracy target for the magnetic car on class B-C)
    td = compare(CAR, road_c, speed=V100, duration=122.0, settle=2.0, baselines=("linear", "duffing"))
    for name in td.index:
        s = spectral_c.loc[name]
        assert s["linearisation"] == "equivalent" and bool(s["valid"])
        for key in ("mean_load_power_W", "a_w_m_s2", "rms_dynamic_tyre_force_N"):
            t, se = float(td.loc[name, key]), float(td.loc[name, f"{key}_se"])
            assert math.isfinite(se) and se > 0
            assert abs(float(s[key]) - t) <= 3.0 * se + 0.05 * abs(t), (name, key, s[key], t, se)


def test_bad_method_is_refused():
    prof = ms.roads.iso8608_profile("C", length=200.0, dx=0.05, seed=1)
    for bad in ("spectra", "Time", None, 1):
        with pytest.raises(InputError, match="method must be one of 'time', 'spectral'"):
            compare(CAR, prof, speed=10.0, method=bad)


def _design_form():
    return replace(CAR, device=None, coil=replace(CAR.coil, inductance=0.0))


def _screen(car, gd0, speed, duration=10.0):
    sp, coil = car.suspension_spring, car.coil
    return screen_quarter_cars(
        radius=sp.radius, thickness=sp.thickness, travel=sp.travel, remanence=sp.remanence,
        sprung_mass=car.sprung_mass, unsprung_mass=car.unsprung_mass, tyre_stiffness=car.tyre_stiffness,
        damping=car.c_mech, k_t=coil.k_t, resistance=coil.r_coil + coil.r_load, r_load=coil.r_load,
        static_gap=car.equilibrium_gap, gd0=gd0, speed=speed, duration=duration,
        stop_clearance=car.bump_stop.clearance, stop_stiffness=car.bump_stop.stiffness, g=car.g)


def test_vectorised_equivalent_linearisation_matches_the_library_one():
    # two independent implementations: Lyapunov + W_k filter states here, frequency quadrature in spectral/
    car = _design_form()
    speeds = np.array([30.0, 100.0]) / 3.6
    gd0 = np.array([64e-6, 256e-6])[:, None]
    fast = _screen(car, gd0, speeds[None, :])
    for i in range(2):
        for j, v in enumerate(speeds):
            ref = equivalent_linearisation(car, gd0=float(gd0[i, 0]), speed=float(v)).summary()
            for key in ("mean_gap_m", "gap_std_m", "equivalent_stiffness_N_per_m", "mean_load_power_W",
                        "mean_electrical_power_W", "a_w_m_s2", "rms_dynamic_tyre_force_N"):
                assert fast[key][i, j] == pytest.approx(ref[key], rel=1e-5), key
            # the total dissipation of a linear(ised) quarter car on a w = 2 road is the road bound, exactly
            bound = road_bound(gd0=float(gd0[i, 0]), speed=float(v), tyre_stiffness=car.tyre_stiffness)
            assert fast["mean_total_dissipation_W"][i, j] == pytest.approx(bound, rel=1e-9)
    assert fast["converged"].all() and fast["ok"].all()


def test_design_prescreen_confirms_n_designs_and_reports_both_figures():
    from magspring.studies.design import optimise_design

    kw = {"speeds": (80 / 3.6,), "duration": 6.0, "baselines": False, "vehicle": None, "seed": 2, "confidence": 0.5}
    res = optimise_design(400.0, "C", prescreen="spectral", screen_size=150, confirm=3, **kw)
    tab = res.prescreen
    conf = tab[tab["confirmed"]]
    st = res.optimiser["prescreen"]
    rounds = st["confirmation_rounds"]
    assert rounds in (1, 2) and len(conf) == 3 * rounds
    assert res.optimiser["runs"] == 3 * rounds and len(res.evaluations) == 3 * rounds  # only the confirmed run
    # the last round confirmed the best of the final (calibrated) ranking among those not confirmed before it
    last = tab[tab["confirmation_round"] == rounds]
    rest = tab[tab["screened"] & (tab["confirmation_round"] != 1)] if rounds == 2 else tab[tab["screened"]]
    assert sorted(last["rank"]) == sorted(rest.sort_values("rank")["rank"].iloc[:3])
    for col in ("spectral_mean_load_power_W", "time_mean_load_power_W", "spectral_a_w_m_s2", "time_a_w_m_s2"):
        assert np.isfinite(conf[col]).all(), col
    assert tab.loc[~tab["confirmed"], "time_mean_load_power_W"].isna().all()
    # the screen ranks as the optimiser does: spectrally feasible designs first, by decreasing power
    feas = tab[tab["spectral_feasible"]]
    assert (np.diff(feas["spectral_mean_load_power_W"].to_numpy()) <= 0).all()
    assert feas["rank"].max() == len(feas)
    # the returned design is a confirmed one, with its time-domain figures
    if res.feasible:
        best = conf[np.isclose(conf["radius_m"], res.params["radius_m"])
                    & np.isclose(conf["travel_m"], res.params["travel_m"])]
        assert len(best) >= 1
        assert res.mean_load_power_W == pytest.approx(float(best["time_mean_load_power_W"].iloc[0]), rel=1e-12)
    assert "spectral pre-screen" in res.optimiser["method"]
    with pytest.raises(InputError, match="prescreen must be None"):
        optimise_design(400.0, "C", prescreen="fast", **kw)
    with pytest.raises(InputError, match="confirm must be an integer >= 1"):
        optimise_design(400.0, "C", prescreen="spectral", confirm=0, **kw)


def test_cli_compare_spectral_through_the_entry_point(capsys):
    assert main(["compare", "--iso", "C", "--speed", "100km/h", "--spectral", "--baselines", "linear",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "spectral" and set(out["suspensions"]) == {"magnetic", "linear"}
    mag = out["suspensions"]["magnetic"]
    assert mag["linearisation"] == "equivalent" and mag["valid"] is True
    assert 0 < mag["mean_total_dissipation_W"] <= out["road_bound_W"] * (1 + 1e-9)
    assert main(["compare", "--iso", "C", "--speed", "100km/h", "--spectral", "--model", "half-car"]) != 0
    assert "--spectral takes the quarter car" in capsys.readouterr().err


def test_cli_design_spectral_prints_both_figures(capsys):
    assert main(["design", "--mass", "400", "--speeds", "80km/h", "--duration", "6s", "--max-aw", "3",
                 "--spectral", "--screen-size", "120", "--confirm", "2", "--confidence", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "spectral pre-screen" in out and "load W spectral" in out and "load W time" in out
    assert main(["design", "--mass", "400", "--speeds", "80km/h", "--duration", "6s", "--max-aw", "3",
                 "--spectral", "--screen-size", "120", "--confirm", "2", "--confidence", "0.5", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    n = 2 * rep["optimiser"]["prescreen"]["confirmation_rounds"]
    assert len(rep["prescreen_confirmed"]) == n
    assert rep["optimiser"]["prescreen"]["confirmed"] == n and rep["optimiser"]["runs"] == n
    for row in rep["prescreen_confirmed"]:
        assert row["spectral_mean_load_power_W"] > 0 and row["time_mean_load_power_W"] > 0


def _qc_spec(**kw):
    from magspring.studies.sweep import Parameter, SweepSpec

    return SweepSpec(name="qc-spectral", system={"kind": "quarter-car", "preset": "medium-car"},
                     excitation={"kind": "road", "seed": 1, "length": "300m", "dx": "5cm"},
                     run={"method": "rk4", "output_rate": "100Hz"},
                     parameters=[Parameter(path="road.speed", values=["30km/h", "100km/h"]),
                                 Parameter(path="road.iso", name="road_class", values=["B", "C"])],
                     metrics=["mean_load_power_W", "a_w_m_s2", "rms_dynamic_tyre_force_N", "tyre_load_ratio_rms",
                              "road_bound_W", "max_travel_m"], **kw)


def test_sweep_spectral_gives_the_equivalent_linearisation_without_runs():
    from magspring.excitation.roads import ISO8608_CLASSES
    from magspring.studies.sweep import run_sweep

    time_spec = _qc_spec()
    spec = _qc_spec(method="spectral")
    assert "method" not in time_spec.to_dict()["study"]  # a time-domain study keeps its hash
    assert spec.hash != time_spec.hash and spec.to_dict()["study"]["method"] == "spectral"
    ds = run_sweep(spec, progress=False, workers=1)
    assert (ds["status"].values == "ok").all()
    assert np.isnan(ds["max_travel_m"].values).all()  # only the time domain finds a maximum
    for v_kmh, v in (("30km/h", 30 / 3.6), ("100km/h", V100)):
        for cls in ("B", "C"):
            pt = ds.sel(road_class=cls).sel(speed=v, method="nearest")
            assert float(pt["speed"]) == pytest.approx(v, rel=1e-12)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", PhysicsWarning)
                ref = equivalent_linearisation(CAR, gd0=ISO8608_CLASSES[cls].gd0_mean, speed=v).summary()
            for key in ("mean_load_power_W", "a_w_m_s2", "rms_dynamic_tyre_force_N"):
                assert float(pt[key]) == pytest.approx(ref[key], rel=1e-9), (v_kmh, cls, key)
            assert float(pt["road_bound_W"]) == pytest.approx(ref["bound_W"], rel=1e-9)
    with pytest.raises(InputError, match="method must be one of 'time', 'spectral'"):
        _qc_spec(method="fast")


def test_cli_sweep_spectral_through_the_entry_point(tmp_path, capsys):
    f = tmp_path / "qc.toml"
    f.write_text(_qc_spec().to_toml())
    assert main(["sweep", str(f), "--out", str(tmp_path / "out"), "--spectral", "--json", "--workers", "1"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["n_points"] == 4 and rep["n_failed"] == 0
