"""Tests of the Table 3 forensics study (magspring.studies.forensics): quick (short runs, few speeds)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.studies import forensics as F

# Table 3 of the paper, typed here again from the printed page: speed [km/h]: (accel [m/s^2], power [kW])
PRINTED = {
    10: (7.77e-6, 0.08), 20: (1.37e-4, 0.67), 30: (6.93e-4, 2.26), 40: (0.0022, 5.36), 50: (0.0052, 10.48),
    60: (0.0109, 18.13), 70: (0.0201, 28.74), 80: (0.0349, 43.08), 90: (0.0561, 61.15), 100: (0.0853, 83.64),
    110: (0.1245, 111.20), 120: (0.1792, 144.29), 130: (0.2467, 183.32),
}


def test_paper_table3_exactly_as_printed():
    assert F.PAPER_TABLE3 == PRINTED
    assert list(F.PAPER_TABLE3) == list(range(10, 140, 10))
    assert F.PAPER_SPEEDS_KMH == tuple(range(10, 140, 10))


def test_paper_exponents():
    e = F.paper_exponents()
    # log-log least squares over the 13 printed rows: 4.0243 and 3.0106 (not exactly 4 and 3)
    assert e["accel"] == pytest.approx(4.0243, abs=5e-4)
    assert e["power"] == pytest.approx(3.0106, abs=5e-4)


def test_fit_exponent_exact_power_law_and_invalid_points():
    v = np.array([10.0, 20.0, 40.0, 80.0])
    assert F.fit_exponent(v, 3.0 * v**2.5) == pytest.approx(2.5, abs=1e-12)
    assert F.fit_exponent(v, [1.0, np.nan, -1.0, 2.0]) != F.fit_exponent(v, [1.0, np.nan, -1.0, 2.0])  # NaN: < 3
    with pytest.raises(InputError):
        F.fit_exponent(v, [1.0, 2.0])


def test_registry_complete_and_documented():
    combos = set(itertools.product(F.ROAD_READINGS, F.POWER_READINGS, F.EFFICIENCY_READINGS, F.ACCEL_READINGS))
    assert len(F.INTERPRETATIONS) == len(combos)
    assert {(i.road, i.power, i.efficiency, i.accel) for i in F.INTERPRETATIONS.values()} == combos
    for reg in (F.ROAD_READINGS, F.POWER_READINGS, F.EFFICIENCY_READINGS, F.ACCEL_READINGS):
        for key, r in reg.items():
            assert r.name == key and r.text.strip() and r.pipeline.strip()
    for name, it in F.INTERPRETATIONS.items():
        assert it.name == name == f"{it.road}/{it.power}/{it.efficiency}/{it.accel}"
        assert it.text.strip()
        assert len(it.describe().splitlines()) == 4


def test_feature_density_from_paper_statement():
    # 10 Hz at 130 km/h (sec. 3.1 "0.1 Hz-10 Hz", Fig. 9 up to 130 km/h)
    assert 130 / 3.6 * F.FEATURE_DENSITY == pytest.approx(10.0)


SUBSET = [
    "iri-slope/eq11-base-abs/chain/mean-abs",
    "iri-slope/eq11-abs/raw/rms",
    "iri-elevation/electrical/chain/mean-abs",
    "feature-sine/eq13-gap/raw/rms",
]


@pytest.fixture(scope="module")
def small():
    return F.table3_forensics(speeds=(20, 60, 120), interpretations=SUBSET, duration=20.0, seed=3)


def test_dataset_shapes_and_attrs(small):
    ds = small
    assert ds.sizes == {"interpretation": len(SUBSET), "speed": 3}
    assert list(ds["interpretation"].values) == SUBSET
    np.testing.assert_array_equal(ds["speed"].values, [20.0, 60.0, 120.0])
    for v in ("accel", "power", "ratio_accel", "ratio_power", "status", "peak_base_acceleration", "peak_accel"):
        assert ds[v].dims == ("interpretation", "speed")
    for v in ("accel_exponent", "power_exponent", "road", "power_reading", "efficiency", "accel_reading"):
        assert ds[v].dims == ("interpretation",)
    np.testing.assert_array_equal(ds["paper_accel"].values, [PRINTED[s][0] for s in (20, 60, 120)])
    np.testing.assert_allclose(ds["paper_power"].values, [PRINTED[s][1] * 1e3 for s in (20, 60, 120)])
    np.testing.assert_allclose(ds["ratio_power"].values, ds["power"].values / ds["paper_power"].values)
    assert ds.attrs["paper_accel_exponent"] == pytest.approx(4.0243, abs=5e-4)
    assert ds.attrs["paper_power_exponent"] == pytest.approx(3.0106, abs=5e-4)
    import json

    ex = json.loads(ds.attrs["exponents_json"])
    assert set(ex) == set(SUBSET)
    assert ds.attrs["seed"] == 3 and ds.attrs["duration_s"] == 20.0
    assert (ds["status"].values == "ok").all()
    # the chain is the paper's 0.5 x 0.9 x 0.25
    assert ds.attrs["efficiency_chain"] == pytest.approx(0.1125)


def test_best_match_deterministic(small):
    again = F.table3_forensics(speeds=(20, 60, 120), interpretations=SUBSET, duration=20.0, seed=3)
    a, b = F.best_match(small), F.best_match(again)
    assert a.name == b.name and a.score == b.score and a.ranking == b.ranking
    keys = [(bad, score, name) for name, bad, score in a.ranking]
    assert keys == sorted(keys)
    assert a.per_row.sizes == {"speed": 3}
    np.testing.assert_allclose(a.per_row["log10_error_power"].values,
                               np.log10(small["ratio_power"].sel(interpretation=a.name).values))
    for q in ("accel", "power"):
        for m in ("rms_log10", "exponent"):
            assert F.best_match(small, quantity=q, metric=m).name in SUBSET
    with pytest.raises(InputError):
        F.best_match(small, metric="median")


def test_base_term_is_exactly_cubic_in_speed():
    # Eq. 11's base term m |a int(a) dt| on the IRI-as-slope reading: a ~ V^2, v ~ V on the same road (whole table)
    ds = F.table3_forensics(speeds=(40, 80, 120), interpretations=["iri-slope/eq11-base-abs/raw/mean-abs"])
    assert float(ds["power_exponent"][0]) == pytest.approx(3.0, abs=1e-9)


def test_input_errors():
    with pytest.raises(InputError):
        F.table3_forensics(speeds=(15,), interpretations=SUBSET[:1], duration=5.0)
    with pytest.raises(InputError):
        F.table3_forensics(speeds=(20,), interpretations=["no/such/reading/here"], duration=5.0)
    with pytest.raises(InputError):
        F.table3_forensics(speeds=(20,), interpretations=SUBSET[:1], duration=-1.0)


def test_white_noise_electrical_matches_closed_form():
    out = F.white_noise_check(duration=20.0, seed=5)
    assert out["status"] == "ok"
    assert out["paper_mean_W"] == 3700.0 and out["paper_peak_W"] == 15000.0
    # linear 1-DOF under white base acceleration dissipates m G0 / 4 (20 s: ~100 correlation times, +-35 %)
    assert 0.65 < out["electrical_W"] / out["electrical_closed_form_W"] < 1.35
    # Eq. 11 (reactive base term) is orders of magnitude above the dissipated power
    assert out["eq11-abs_W"] > 100 * out["electrical_W"]


# ---------------------------------------------------------------------------------------------------------------
# the widened search (issue 16): stiffness, damping rule, feature spacing; the score
# ---------------------------------------------------------------------------------------------------------------


def test_score_against_a_hand_computed_case():
    # log10 ratios 1, 0, -1 -> RMS sqrt(2/3); mean 0
    assert F.rms_log10_score([10.0, 2.0, 0.3], [1.0, 2.0, 3.0]) == pytest.approx(np.sqrt(2.0 / 3.0), rel=1e-12)
    assert F.log10_offset([10.0, 2.0, 0.3], [1.0, 2.0, 3.0]) == pytest.approx(0.0, abs=1e-12)
    # a constant factor 100 is 2 decades, whatever the speed dependence of the printed values
    assert F.rms_log10_score([200.0, 5e3], [2.0, 50.0]) == pytest.approx(2.0, rel=1e-12)
    # invalid rows (NaN, negative) are skipped, not counted as errors: only the row with ratio 1000 is left
    assert F.rms_log10_score([1e3, np.nan, -5.0], [1.0, 1.0, 1.0]) == pytest.approx(3.0, rel=1e-12)
    assert np.isnan(F.rms_log10_score([np.nan], [1.0]))
    # both columns together: the RMS over the concatenated rows (errors 1, 1, 2, 0 -> sqrt(6/4))
    both = F.rms_log10_score([10.0, 10.0, 100.0, 1.0], [1.0, 1.0, 1.0, 1.0])
    assert both == pytest.approx(np.sqrt(1.5), rel=1e-12)
    with pytest.raises(InputError):
        F.rms_log10_score([1.0, 2.0], [1.0])


def test_stiffened_model_hits_the_target_and_keeps_the_shape():
    from magspring.dynamics.paper_1dof import PaperModel
    from magspring.studies.forensics_roads import tangent_natural_frequency

    base = PaperModel.from_preset("paper-n52", radicand_rule="abs")
    f0 = tangent_natural_frequency(base)
    assert f0 == pytest.approx(2.877, abs=1e-3)
    for f in (0.5, 2.0, 20.0):
        m = F.stiffened_model(base, f)
        # the natural frequency is computed from the built model's own tangent stiffness, not set
        k = float(m.effective_spring.stiffness(m.equilibrium_gap))
        assert np.sqrt(k / m.mass) / (2 * np.pi) == pytest.approx(f, rel=1e-9)
        lam = (f0 / f) ** 2
        assert m.spring.travel == pytest.approx(lam * base.spring.travel, rel=1e-12)
        # same fraction of the travel at rest, same weight carried, same mass and damping
        assert m.equilibrium_gap / m.spring.travel == pytest.approx(base.equilibrium_gap / base.spring.travel,
                                                                    rel=1e-9)
        assert m.mass == base.mass and m.damping == base.damping and m.damping_law == "eq9"
    with pytest.raises(InputError):
        F.stiffened_model(base, 0.0)
    with pytest.raises(InputError):
        F.stiffened_model(base, "5 Hz")


def test_damping_rule_constant_ratio_keeps_the_share():
    from magspring.dynamics.paper_1dof import PaperModel

    base = PaperModel.from_preset("paper-n52", radicand_rule="abs")
    assert F.with_damping_rule(base, "eq9").damping_law == "eq9"
    m = F.with_damping_rule(base, 0.7)
    assert m.damping_law == "tangent"
    assert m.damping.total == pytest.approx(0.7)
    assert m.damping.zeta_e / m.damping.total == pytest.approx(base.damping.zeta_e / base.damping.total)
    for bad in (0.0, -0.3, "eq10", True):
        with pytest.raises(InputError):
            F.with_damping_rule(base, bad)


GRID_SUBSET = [
    "feature-sine/eq11-abs/chain/mean-abs",
    "feature-sine/eq13-gap/raw/rms",
    "iri-slope/electrical/chain/mean-abs",
    "iri-elevation/eq11-abs/chain/rms",
]
GRID = {"natural_frequencies": (None, 1.0, 10.0), "damping_rules": ("eq9", 0.3), "feature_spacings": (None, 1.0)}


@pytest.fixture(scope="module")
def narrow():
    return F.table3_forensics(speeds=(20, 60, 120), interpretations=GRID_SUBSET, duration=20.0, seed=3)


@pytest.fixture(scope="module")
def widened():
    return F.table3_forensics(speeds=(20, 60, 120), interpretations=GRID_SUBSET, duration=20.0, seed=3, **GRID)


def test_widened_search_includes_todays_and_does_no_worse(narrow, widened):
    old, new = list(narrow["interpretation"].values), list(widened["interpretation"].values)
    # 2 feature readings x 3 x 2 x 2 + 2 other readings x 3 x 2 (the spacing axis applies to features only)
    assert len(new) == 2 * 3 * 2 * 2 + 2 * 3 * 2 > len(old) == len(GRID_SUBSET)
    assert set(old) <= set(new)
    assert len(set(new)) == len(new)
    for q in ("both", "accel", "power"):
        b_new, b_old = F.best_match(widened, quantity=q), F.best_match(narrow, quantity=q)
        same_old = min(s for n, bad, s in F.best_match(widened, quantity=q).ranking if n in old and bad == 0)
        assert b_new.n_invalid == 0 and b_new.score <= same_old
        assert b_new.score <= b_old.score
    # the default grid point is today's setting: the old readings keep their name and their grid values
    sel = widened.sel(interpretation=old)
    assert (sel["n_changed"].values == 0).all()
    np.testing.assert_allclose(sel["natural_frequency_Hz"].values, 2.877, atol=1e-3)
    assert set(sel["damping_rule"].values) == {"Eq. 9"}


def test_ranking_is_by_the_stated_score(widened):
    ds = widened
    for q, cols in (("both", ("accel", "power")), ("accel", ("accel",)), ("power", ("power",))):
        b = F.best_match(ds, quantity=q)
        assert len(b.ranking) == ds.sizes["interpretation"]
        for name, bad, score in b.ranking:
            model = np.concatenate([ds[c].sel(interpretation=name).values for c in cols])
            printed = np.concatenate([ds[f"paper_{c}"].values for c in cols])
            assert score == pytest.approx(F.rms_log10_score(model, printed), rel=1e-12, abs=1e-15) or (
                bad == model.size and not np.isfinite(score))
            assert score == pytest.approx(float(ds[f"score_{q}"].sel(interpretation=name)), rel=1e-12) or bad
        keys = [(bad, score) for _, bad, score in b.ranking]
        assert keys == sorted(keys)
        assert b.name == b.ranking[0][0]
    # exponents as numpy's fit, row by row
    for name in list(ds["interpretation"].values)[:6]:
        assert float(ds["power_exponent"].sel(interpretation=name)) == pytest.approx(
            F.fit_exponent(ds["speed"].values, ds["power"].sel(interpretation=name).values), rel=1e-9, abs=1e-12)


def test_fitted_parameters_counted_per_axis(widened):
    ds = widened
    feat = ds["road"].values == "feature-sine"
    # three axes searched; the spacing axis applies only to the feature readings
    assert set(ds["n_fitted"].values[feat]) == {3}
    assert set(ds["n_fitted"].values[~feat]) == {2}
    assert np.isnan(ds["feature_spacing_m"].values[~feat]).all()
    assert set(np.round(ds["feature_spacing_m"].values[feat], 3)) == {1.0, 3.611}
    assert set(np.round(ds["natural_frequency_Hz"].values, 3)) == {1.0, 2.877, 10.0}
    assert set(ds["damping_rule"].values) == {"Eq. 9", "zeta 0.3 constant"}
    b = F.best_match(ds)
    assert b.n_fitted == int(ds["n_fitted"].sel(interpretation=b.name))
    assert b.parameters["reading"] in GRID_SUBSET
    # one value per axis: nothing fitted
    assert F.best_match(F.table3_forensics(speeds=(20, 60, 120), interpretations=GRID_SUBSET[:1],
                                           duration=5.0)).n_fitted == 0
    with pytest.raises(InputError):
        F.table3_forensics(speeds=(20,), interpretations=GRID_SUBSET[:1], duration=5.0, natural_frequencies=())
    with pytest.raises(InputError):
        F.table3_forensics(speeds=(20,), interpretations=GRID_SUBSET[:1], duration=5.0, feature_spacings=(-1.0,))


def test_report_blocks_list_the_best_readings_with_their_parameters(widened):
    from magspring.report.blocks import _P, _Table
    from magspring.report.tables import _forensics_blocks

    blocks = _forensics_blocks(widened)
    tables = {b.caption: b for b in blocks if isinstance(b, _Table)}
    best = tables["The best reading per column and for both, with its fitted parameters"]
    h = best.header
    assert [r[0] for r in best.rows] == ["both columns", "acceleration", "power"]
    for row, q in zip(best.rows, ("both", "accel", "power"), strict=True):
        b = F.best_match(widened, quantity=q)
        cell = dict(zip(h, row, strict=True))
        assert cell["Interpretation (road/power/efficiency/average)"] == b.parameters["reading"]
        assert cell["Damping rule"] == b.parameters["damping_rule"]
        assert float(cell["Natural frequency [Hz]"]) == pytest.approx(b.parameters["natural_frequency_Hz"], rel=1e-2)
        assert cell["Parameters fitted"] == str(b.n_fitted)
        assert float(cell[f"Score, {'both' if q == 'both' else 'accel.' if q == 'accel' else 'power'} [decades]"]) \
            == pytest.approx(b.score, rel=1e-2)
    top = tables["The ten best combinations (both columns)"]
    assert len(top.rows) == 10
    text = " ".join(b.text for b in blocks if isinstance(b, _P))
    assert f"{widened.sizes['interpretation']} combinations" in text and "fitted parameter" in text


def test_quick_study_runs_with_its_grid():
    from magspring.studies.paper import STUDIES

    spec = STUDIES["forensics"]
    assert len(spec.quick["natural_frequencies"]) > 1 and len(spec.full["natural_frequencies"]) > 1
    ds = spec.run(quick=True)
    assert ds.sizes["interpretation"] > len(F.INTERPRETATIONS)
    assert ds.attrs["n_runs"] > ds.attrs["n_runs_not_ok"]
    import json

    best = json.loads(ds.attrs["best_overall"])
    assert best["name"] == F.best_match(ds).name and best["n_fitted"] == 3 and len(best["ranking"]) == 20
