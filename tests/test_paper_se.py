"""Batch-means standard errors in the paper studies' datasets (issue 16 part 2): which variables get a ``_se``
companion, that it is the engine's own SE, and what it means on the studies' roads (conservative)."""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest

from magspring.excitation.signals import SampledSignal
from magspring.solve.api import simulate
from magspring.solve.batch import run_batch
from magspring.studies import forensics_roads as FR
from magspring.studies import paper_lab as L
from magspring.studies import paper_road as R
from magspring.studies.paper_common import CHAIN, paper_model, quarter_car

LENGTH = 500.0  # m: 36 s of road at 50 km/h


@pytest.fixture(scope="module")
def table3():
    return R.table3_speed_sweep(speeds=(50.0,), length=LENGTH)


@pytest.fixture(scope="module")
def random_studies(table3):
    return {"table3": table3,
            "fig13": R.fig13_mass_sweep(masses=(400.0,), speeds=(50.0,), length=LENGTH),
            "fig7": L.fig7_white_noise(duration=10.0, zoom=(5.0, 5.5), bins=50)}


EXPECTED_SE = {
    "table3": ("paper_model_accel", "paper_model_power", "physical_a_w", "physical_accel", "physical_power",
               "physical_dissipated"),
    "fig13": ("paper_model_accel", "paper_model_power", "physical_a_w", "physical_power"),
    "fig7": ("mean_recoverable_power", "mean_electrical_power", "mean_dissipated_power"),
}


def test_random_studies_carry_se_companions_positive_and_finite(random_studies):
    for study, names in EXPECTED_SE.items():
        ds = random_studies[study]
        got = sorted(v for v in ds.data_vars if v.endswith("_se"))
        assert got == sorted(f"{n}_se" for n in names), study
        for n in names:
            se, val = ds[f"{n}_se"], ds[n]
            assert se.dims == val.dims and se.attrs["units"] == val.attrs["units"], (study, n)
            assert "standard error" in se.attrs["long_name"] and "batch means" in se.attrs["estimator"]
            x = se.values
            if study == "fig7" and n == "mean_recoverable_power":
                # the paper model's |Eq. 11| takes a random-walk base velocity: no SE, and the reason is given
                assert math.isnan(float(se.sel(model="paper"))) and "random walk" in se.attrs["missing"]
                x = se.sel(model="physical").values
            assert np.all(np.isfinite(x)) and np.all(x > 0), (study, n, x)
            # an SE is small against its mean on these records (a few per cent to a few tens of per cent)
            v = val.values if val.shape == se.shape else None
            if v is not None:
                ok = np.isfinite(se.values)
                assert np.all(se.values[ok] < np.abs(v[ok])), (study, n)
        assert "standard_error" in ds.attrs


def test_road_studies_say_the_se_is_conservative_and_white_noise_not(random_studies):
    assert random_studies["table3"].attrs["standard_error_conservative"] == 1
    assert random_studies["fig13"].attrs["standard_error_conservative"] == 1
    assert "random-phase" in random_studies["table3"].attrs["standard_error_road"]
    assert random_studies["fig7"].attrs["standard_error_conservative"] == 0


def test_fig10_attrs_carry_se_of_every_mean_not_of_peaks():
    ds = R.fig10_road_response(length=LENGTH)
    for k in ("paper_mean_abs_relative_acceleration_m_s2", "paper_mean_recoverable_power_W", "physical_a_w_m_s2",
              "physical_mean_load_power_W", "physical_mean_dissipated_power_W"):
        se = ds.attrs[f"{k}_se"]
        assert math.isfinite(se) and 0 < se < abs(ds.attrs[k]), k
    assert not any(k.startswith(("paper_peak", "physical_peak")) and k.endswith("_se") for k in ds.attrs)


def test_sinusoid_studies_have_no_se():
    for ds in (L.fig5_sinusoid_maps(n_frequency=2, n_amplitude=2, duration=2.0), L.fig6_time_response(duration=0.5)):
        assert not [v for v in ds.data_vars if v.endswith("_se")]
        assert not [k for k in ds.attrs if k.endswith("_se")]


def test_table3_se_is_the_batch_se_of_a_direct_simulate(table3):
    rd = R._road(LENGTH)
    exc = rd.profile.at_speed(50.0 / 3.6, unit="m/s")
    dur = exc.duration
    st = min(2.0, 0.1 * dur)
    q = simulate(quarter_car(), exc, dur, settle=st, store=False).summary
    p = simulate(paper_model(), exc, dur, settle=st, store=False).summary
    row = table3.sel(speed=50.0)
    np.testing.assert_allclose(float(row["physical_power_se"]), q["mean_load_power_W_se"], rtol=1e-9)
    np.testing.assert_allclose(float(row["physical_power"]), q["mean_load_power_W"], rtol=1e-9)
    np.testing.assert_allclose(float(row["physical_a_w_se"]), q["a_w_m_s2_se"], rtol=1e-9)
    np.testing.assert_allclose(float(row["paper_model_power_se"]), CHAIN * p["mean_abs_eq11_power_W_se"], rtol=1e-9)


def test_road_se_is_conservative_against_seed_to_seed_spread():
    # the studies' road (random phases, fixed amplitudes, per-segment IRI matched) varies less between seeds than
    # the batch-means SE of one run says; the dataset attrs claim this, here it is measured (6 seeds, 36 s each)
    vals, ses = [], []
    for seed in range(1, 7):
        exc = R._road(LENGTH, seed).profile.at_speed(50.0 / 3.6, unit="m/s")
        (r,) = run_batch([(quarter_car(), exc)], exc.duration, settle=min(2.0, 0.1 * exc.duration))
        vals.append(r.summary["mean_load_power_W"])
        ses.append(r.summary["mean_load_power_W_se"])
    assert np.std(vals, ddof=1) < np.mean(ses)


def _feature_sine():
    kw = {"table": R._road(LENGTH).table, "speed": 50.0 / 3.6, "duration": 10.0, "ctx": {}, "amplitude": "slope"}
    if "spacing" in inspect.signature(FR._sig_feature).parameters:
        kw["spacing"] = 10.0
    return FR._sig_feature(**kw)


def test_forensics_sampled_cosine_has_no_se_but_an_unflagged_copy_would():
    sig = _feature_sine()
    assert sig.meta.get("deterministic") is True
    dur = sig.duration
    res = simulate(paper_model(), sig, dur, settle=1.0, store=False)
    assert not [k for k in res.summary if k.endswith("_se")]
    # the same samples without the flag are read as a random record and get (spurious) standard errors
    bare = SampledSignal(dt=sig.dt, displacement=sig.displacement, velocity=sig.velocity,
                         acceleration=sig.acceleration, name="unflagged copy")
    res2 = simulate(paper_model(), bare, dur, settle=1.0, store=False)
    assert "mean_abs_eq11_power_W_se" in res2.summary
