"""The design search judges comfort and road holding on upper confidence bounds of their expected values.

One seeded record per speed gives each candidate's a_w and tyre-load ratio with a statistical error (batch means,
:mod:`magspring.solve.uncertainty`); the search requires ``estimate + z SE <= limit`` (z the one-sided normal
quantile of ``confidence``), and the spectral pre-screen is calibrated on its confirmed designs.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.physics.statics import spring_statics
from magspring.studies.design import optimise_design
from magspring.studies.design.evaluate import _Eval, _Evaluator, confidence_bound, confidence_z

KMH = 1 / 3.6


def _phi(z: float) -> float:
    return 0.5 * (1.0 + math.erf(z / math.sqrt(2.0)))


@pytest.mark.parametrize("c", [0.5, 0.8, 0.95, 0.99, 0.9999])
def test_confidence_z_is_the_normal_quantile(c):
    z = confidence_z(c)
    assert _phi(z) == pytest.approx(c, abs=1e-12)
    assert (z == 0.0) == (c == 0.5)


@pytest.mark.parametrize("bad", [0.49, 1.0, 0.99999, -1, True, "0.95", float("nan")])
def test_confidence_out_of_range_is_refused_with_the_fix(bad):
    with pytest.raises(InputError, match=r"confidence must be a number in \[0.5, 0.9999\]"):
        confidence_z(bad)
    with pytest.raises(InputError, match="confidence must be"):
        optimise_design(400.0, "C", speeds=(80 * KMH,), duration=5.0, confidence=bad)


def _scorer(measure: str, z: float, cal: dict | None = None, weights=(0.25, 0.75)):
    lim = {"aw_measure": measure, "max_aw": 1.6, "max_tyre_ratio": 1 / 3, "clearance": 0.01, "travel_margin": 0.01,
           "z": z, "calibration": cal}
    names = ["load_margin", "comfort", "travel", "road_holding"]
    ev = SimpleNamespace(lim=lim, weights=np.array(weights), names=names, winding=None)
    ev.score_many = lambda *a: _Evaluator.score_many(ev, *a)
    return ev, names


def _rows(aw, aw_se, tr, tr_se, p=(10.0, 30.0), p_se=(0.5, 1.5)):
    return [{"mean_load_power_W": p[i], "mean_load_power_W_se": p_se[i], "mean_electrical_power_W": 2 * p[i],
             "a_w_m_s2": aw[i], "a_w_m_s2_se": aw_se[i], "tyre_load_ratio_rms": tr[i],
             "tyre_load_ratio_rms_se": tr_se[i], "gap_margin_m": 0.05, "status": "ok"} for i in range(2)]


def _eval(n: int) -> _Eval:
    e = _Eval((1,), 0.1, 0.1, 0.5, 50.0, 2.0, 100.0, 1.0, {"load_margin": 2.0})
    e.g = np.full(n, -0.5)
    return e


@pytest.mark.parametrize("z", [0.0, 1.6448536269514722, 3.0])
def test_score_rows_judges_exposure_comfort_and_road_holding_on_the_bound(z):
    ev, names = _scorer("exposure", z)
    e = _eval(len(names))
    aw, aw_se, tr, tr_se = (1.2, 1.5), (0.03, 0.05), (0.30, 0.28), (0.006, 0.012)
    _Evaluator.score_rows(ev, e, _rows(aw, aw_se, tr, tr_se), True)
    w = np.array([0.25, 0.75])
    a = np.array(aw)
    exposure = math.sqrt(float(np.sum(w * a**2)))
    # the delta method, d/da_i sqrt(sum w a^2) = w_i a_i / exposure
    se = math.sqrt(float(np.sum((w * a / exposure) ** 2 * np.array(aw_se) ** 2)))
    g = dict(zip(names, e.g, strict=True))
    assert e.aw == pytest.approx(exposure, rel=1e-15) and e.aw_se == pytest.approx(se, rel=1e-14)
    assert g["comfort"] == pytest.approx((exposure + z * se) / 1.6 - 1.0, rel=1e-13, abs=1e-15)
    worst = max(t + z * s for t, s in zip(tr, tr_se, strict=True))
    assert g["road_holding"] == pytest.approx(worst * 3.0 - 1.0, rel=1e-13, abs=1e-15)
    assert e.power_se == pytest.approx(math.sqrt(0.25**2 * 0.5**2 + 0.75**2 * 1.5**2), rel=1e-15)
    assert g["load_margin"] == -0.5  # the static constraints are kept


def test_score_rows_worst_measure_takes_the_largest_bound_not_the_largest_estimate():
    ev, names = _scorer("worst", 2.0)
    e = _eval(len(names))
    # speed 0 has the larger estimate, speed 1 the larger bound: 1.40 + 2 x 0.01 < 1.38 + 2 x 0.05
    _Evaluator.score_rows(ev, e, _rows((1.40, 1.38), (0.01, 0.05), (0.2, 0.2), (0.0, 0.0)), True)
    assert e.aw == 1.40 and e.aw_bound == pytest.approx(1.48, rel=1e-15) and e.aw_se == 0.05
    assert dict(zip(names, e.g, strict=True))["comfort"] == pytest.approx(1.48 / 1.6 - 1.0, rel=1e-14)


def test_calibration_scales_the_estimate_not_its_error():
    ev, names = _scorer("exposure", 1.0, cal={"comfort": 1.05, "road_holding": 1.02})
    e = _eval(len(names))
    _Evaluator.score_rows(ev, e, _rows((1.3, 1.3), (0.0, 0.0), (0.3, 0.2), (0.01, 0.0)), True)
    assert e.aw_bound == pytest.approx(1.05 * 1.3, rel=1e-14)
    assert e.tyre_bound == pytest.approx(1.02 * 0.3 + 0.01, rel=1e-14)
    assert confidence_bound(np.array([1.0, 2.0]), np.array([0.1, 0.2]), 2.0).tolist() == pytest.approx([1.2, 2.4])


def test_statics_of_several_grades_in_one_call_equal_one_call_per_grade():
    R = np.array([0.10, 0.12, 0.14, 0.15, 0.08])
    h = np.array([0.10, 0.08, 0.12, 0.14, 0.06])
    L = np.array([0.50, 0.45, 0.58, 0.60, 0.40])
    br = np.array([1.45, 1.30, 1.22, 1.45, 1.18])
    both = spring_statics(400.0, R, h, L, remanence=br)
    for i in range(R.size):
        one = spring_statics(400.0, R[i], h[i], L[i], remanence=float(br[i]))
        for k, v in one.items():
            np.testing.assert_allclose(both[k][i], v, rtol=1e-14, equal_nan=True, err_msg=k)
    with pytest.raises(InputError, match="remanence must be finite and > 0"):
        spring_statics(400.0, R, h, L, remanence=np.array([1.4, -1.0, 1.4, 1.4, 1.4]))


@pytest.fixture(scope="module")
def searched():
    return optimise_design(400.0, "C", speeds=(60 * KMH, 100 * KMH), duration=12.0, settle=1.0, popsize=3,
                           maxiter=2, seed=4, baselines=False, vehicle=None, allow_infeasible=True)


def test_every_simulated_design_is_judged_on_its_bound(searched):
    z = confidence_z(0.95)
    assert searched.limits["confidence"] == 0.95 and searched.limits["confidence_z"] == pytest.approx(z)
    ev = searched.evaluations[searched.evaluations["simulated"]]
    assert len(ev) > 5
    assert (ev["a_w_m_s2_se"] > 0).all() and np.isfinite(ev["a_w_m_s2_se"]).all()  # a road has a sampling error
    np.testing.assert_allclose(ev["g_comfort"], (ev["a_w_m_s2"] + z * ev["a_w_m_s2_se"]) / 1.6 - 1.0, rtol=1e-12)
    # the worst speed's bound: recomputed from the runs table, speed by speed
    runs = searched.runs
    for i, row in ev.iterrows():
        r = runs[runs["evaluation"] == i]
        worst = float((r["tyre_load_ratio_rms"] + z * r["tyre_load_ratio_rms_se"]).max())
        assert row["g_road_holding"] == pytest.approx(worst * 3.0 - 1.0, rel=1e-12, abs=1e-14)


def test_the_result_reports_the_bound_it_was_judged_on(searched):
    z = confidence_z(0.95)
    for name in ("comfort", "road_holding"):
        c = searched.constraints[name]
        assert c["confidence"] == 0.95 and c["standard_error"] > 0
        assert c["upper_confidence_bound"] == pytest.approx(c["value"] + z * c["standard_error"], rel=1e-12)
        assert c["satisfied"] == (c["upper_confidence_bound"] <= c["limit"])
        assert c["margin"] == pytest.approx(c["limit"] - c["upper_confidence_bound"], rel=1e-12)
    se = searched.mean_load_power_W_se
    w = searched.per_speed["weight"].to_numpy()
    assert se == pytest.approx(math.sqrt(float(np.sum(w**2 * searched.per_speed["mean_load_power_W_se"] ** 2))))
    assert 0 < se < searched.mean_load_power_W
    assert searched.to_dict()["mean_load_power_W_se"] == se


def test_confidence_one_half_judges_the_estimates_themselves():
    kw = dict(speeds=(80 * KMH,), duration=8.0, settle=1.0, popsize=3, maxiter=1, seed=2, baselines=False,
              vehicle=None, allow_infeasible=True)
    half = optimise_design(400.0, "C", confidence=0.5, **kw)
    strict = optimise_design(400.0, "C", confidence=0.99, **kw)
    ev = half.evaluations[half.evaluations["simulated"]]
    # g = ratio / limit - 1: the subtraction's rounding is a few ulp of 1 (absolute), which is large relative to a
    # g near 0 (a design at its limit): hence atol, as in the constraint tests above
    np.testing.assert_allclose(ev["g_comfort"], ev["a_w_m_s2"] / 1.6 - 1.0, rtol=1e-13, atol=4 * np.finfo(float).eps)
    np.testing.assert_allclose(ev["g_road_holding"], ev["tyre_load_ratio_rms_worst"] * 3.0 - 1.0, rtol=1e-13,
                               atol=4 * np.finfo(float).eps)
    # the same candidates (same seed, same record); a stricter confidence never admits more of them
    assert strict.evaluations["feasible"].sum() <= half.evaluations["feasible"].sum()


def test_the_prescreen_is_calibrated_on_the_designs_it_confirmed_first():
    res = optimise_design(400.0, "C", speeds=(60 * KMH, 100 * KMH), duration=12.0, settle=1.0, seed=5,
                          baselines=False, vehicle=None, allow_infeasible=True, prescreen="spectral",
                          screen_size=200, confirm=3)
    st = res.optimiser["prescreen"]
    tab = res.prescreen
    first = tab[(tab["confirmation_round"] == 1) & np.isfinite(tab["time_a_w_upper_bound_m_s2"])]
    assert len(first) == 3
    cal = st["calibration"]
    assert cal["comfort"] == pytest.approx(float(np.mean(first["time_a_w_upper_bound_m_s2"]
                                                         / first["spectral_a_w_m_s2"])), rel=1e-12)
    assert cal["road_holding"] == pytest.approx(float(np.mean(first["time_tyre_load_ratio_upper_bound"]
                                                              / first["spectral_tyre_load_ratio_rms_worst"])),
                                                rel=1e-12)
    # the spectral model has no record to be unlucky on and runs low on a_w: the time domain's bound is above it
    assert cal["comfort"] > 1.0
    if st["confirmation_rounds"] == 2:
        assert (tab["confirmation_round"] == 2).sum() == 3
        # after calibration a spectrally feasible design's calibrated a_w is within the limit
        feas = tab[tab["spectral_feasible"]]
        assert (feas["spectral_a_w_m_s2"] * cal["comfort"] <= 1.6 + 1e-12).all()


@pytest.mark.parametrize("measure", ["exposure", "worst"])
def test_scoring_many_designs_at_once_equals_scoring_each(measure):
    ev, names = _scorer(measure, 1.6448536269514722, cal={"comfort": 1.03})
    rng = np.random.default_rng(3)
    rows_list, oks = [], []
    for i in range(12):
        aw = rng.uniform(1.0, 1.8, 2)
        tr = rng.uniform(0.2, 0.4, 2)
        rows = _rows(tuple(aw), tuple(rng.uniform(0, 0.05, 2)), tuple(tr), tuple(rng.uniform(0, 0.01, 2)))
        if i == 3:  # a speed that did not complete
            rows[1].update(a_w_m_s2=math.nan, status="contact")
        if i == 5:  # a run without standard errors (a deterministic input or the spectral screen)
            for r in rows:
                r.pop("a_w_m_s2_se")
        rows_list.append(rows)
        oks.append(all(r["status"] == "ok" for r in rows))
    many = [_eval(len(names)) for _ in rows_list]
    _Evaluator.score_many(ev, many, rows_list, oks)
    for e_many, rows, ok in zip(many, rows_list, oks, strict=True):
        one = _eval(len(names))
        _Evaluator.score_many(ev, [one], [rows], [ok])
        for f in ("power", "power_se", "aw", "aw_se", "aw_bound", "tyre_worst", "tyre_se", "tyre_bound",
                  "gap_margin"):
            assert getattr(one, f) == getattr(e_many, f), f
        assert one.g.tolist() == e_many.g.tolist()
    assert many[3].aw == math.inf and many[3].g[names.index("comfort")] == 10.0
    assert many[3].g[names.index("travel")] >= 1.0 and many[3].note == "contact"
