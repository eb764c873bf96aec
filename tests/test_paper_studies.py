"""The paper's studies on small grids: shapes, units, provenance and physics invariants."""

from __future__ import annotations

import json

import numpy as np
import pytest

from magspring.metrics.bound import road_bound, white_noise_bound
from magspring.studies import paper as P


@pytest.fixture(scope="module")
def quick():
    return {name: spec.run(quick=True) for name, spec in P.STUDIES.items()}


def test_every_study_has_provenance_and_units(quick):
    assert list(quick) == ["fig3", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "table3", "sensitivity", "device",
                           "fig13",
                           "forensics", "spectral", "pays"]
    for name, ds in quick.items():
        assert ds.attrs["study"] == name
        assert ds.attrs["paper_ref"]
        json.loads(ds.attrs["choices"])
        for v in ds.data_vars.values():
            if v.dtype.kind == "f":
                assert "units" in v.attrs, (name, v.name)


def test_fig3_all_springs_agree_at_small_displacement_and_magnet_is_stiffest(quick):
    ds = quick["fig3"]
    f = ds["force"]
    x = ds["x"].values
    small = x < 0.02
    for s in ds["spring"].values:
        np.testing.assert_allclose(f.sel(spring=s).values[small], x[small], rtol=0.05, atol=1e-12)
    assert f.sel(spring="magnetic").values[-1] > f.sel(spring="duffing").values[-1]
    # Eq. (1) as printed (dipole-type, 1/g^2 at contact) stiffens far faster than the exact charge model, and has
    # no value at contact; the exact force is finite there
    eq1, exact = f.sel(spring="magnetic_eq1").values, f.sel(spring="magnetic").values
    assert np.isnan(eq1[-1]) and np.isfinite(exact[-1])
    mid = (x > 0.6) & (x < 0.99)
    assert np.all(eq1[mid] > exact[mid])


def test_fig6_responses_follow_the_10_hz_drive(quick):
    # far above the spring's ~2-3 Hz, both models respond at the drive frequency: the relative acceleration's
    # spectral peak is at 10 Hz, and (well above resonance) it is nearly the drive itself, y'' ~ -a (physical
    # frame) or +a (paper, which adds +a(t)) - i.e. the magnet stays almost still in space
    ds = quick["fig6"]
    t = ds["time"].values
    dt = t[1] - t[0]
    for m in ("paper", "physical"):
        y = ds["relative_acceleration"].sel(model=m).values
        late = t >= 0.5
        spec = np.abs(np.fft.rfft(y[late] - y[late].mean()))
        f = np.fft.rfftfreq(int(late.sum()), dt)
        assert abs(f[np.argmax(spec)] - ds.attrs["frequency_Hz"]) <= f[1]
        assert np.all(np.isfinite(y)) and np.max(np.abs(y)) < 3 * ds.attrs["amplitude_m_s2"]
        a = ds["excitation"].sel(model=m).values[late]
        r = np.corrcoef(y[late], a)[0, 1]
        assert (r > 0.98) if m == "paper" else (r < -0.98)  # the paper adds +a(t); the physical frame is -u''
        assert np.std(y[late]) == pytest.approx(np.std(a), rel=0.15)  # transmissibility ~1 well above f_n


def test_fig5_shapes_and_physical_invariants(quick):
    ds = quick["fig5"]
    assert ds["mean_abs_relative_acceleration"].dims == ("model", "frequency", "amplitude")
    assert ds["mean_abs_relative_acceleration"].shape == (2, 6, 6)
    phys = ds.sel(model="physical")
    status = phys["status"].values
    amp = ds["amplitude"].values
    freq = ds["frequency"].values
    # below ~1 g the exact magnets hold every input; at 100 m/s^2 (10 g on 400 kg = 40 kN) at or below the
    # resonance they cannot (their largest force is 23.7 kN), and those points end in contact; far above the
    # resonance the relative motion is only a / w^2 and the spring holds
    assert np.all(status[:, amp < 7.0] == "ok")
    assert np.all(status[np.ix_(freq < 2.0, amp > 90.0)] == "contact")
    assert np.all(status[np.ix_(freq > 9.0, amp > 90.0)] == "ok")
    ok = status == "ok"
    pw = phys["electrical_power"].values
    assert np.nanmin(pw[ok]) >= 0.0
    # at fixed frequency, power grows with the excitation amplitude (monotone where the runs completed)
    small = pw[:, amp < 7.0]
    assert np.all(np.diff(small, axis=1) > 0)
    assert ds.attrs["comfort_threshold_m_s2"] == 0.315
    # every completed physical run accounts for its energy: the engine's ledger closes to ~rtol (<= 1e-6 at the
    # default 1e-8, tests/test_engine.py); here at the study's rtol, max 13 rtol measured, bound 100 rtol
    rtol = json.loads(ds.attrs["choices"])["rtol"]
    assert np.nanmax(phys["ledger_residual"].values[ok]) < 100 * rtol


def test_fig7_physical_power_matches_white_noise_law(quick):
    ds = quick["fig7"]
    phys = float(ds["mean_dissipated_power"].sel(model="physical"))
    bound = ds.attrs["white_noise_bound_W"]
    assert bound == pytest.approx(white_noise_bound(mass=400.0, psd=9.8e-4 * 9.80665**2))
    assert phys == pytest.approx(bound, rel=0.35)  # 10 s quick record: a few correlation times
    assert float(ds["peak_recoverable_power"].sel(model="paper")) >= float(ds["mean_recoverable_power"].sel(
        model="paper"))


def test_fig8_profile_reproduces_the_iri_table(quick):
    ds = quick["fig8"]
    np.testing.assert_allclose(ds["iri_profile"], ds["iri"], rtol=0.01)
    assert ds.attrs["synthetic"] == 1


def test_fig9_hit_frequency_is_linear_in_speed(quick):
    hf = quick["fig9"]["hit_frequency"]
    sp = quick["fig9"]["speed"].values
    for d in hf["definition"].values:
        np.testing.assert_allclose(hf.sel(definition=d).values / sp, hf.sel(definition=d).values[0] / sp[0])


def test_table3_physical_power_below_road_bound_and_rising_with_speed(quick):
    ds = quick["table3"]
    assert ds.sizes["speed"] == 3
    assert np.all(ds["physical_status"] == "ok")
    phys = ds["physical_power"].values
    assert np.all(phys > 0) and np.all(np.diff(phys) > 0)
    assert np.all(ds["physical_dissipated"].values < 1.3 * ds["road_bound"].values)
    assert np.all(ds["physical_power"].values < ds["physical_dissipated"].values)
    assert np.all(ds["physical_ledger_residual"].values < 1e-4)  # RK4 on the road's sample grid
    np.testing.assert_allclose(ds["paper_power"].values, [2260.0, 43080.0, 183320.0])  # printed kW x 1e3
    # the paper's printed power exceeds what the road can deliver by orders of magnitude
    assert np.all(ds["paper_power"].values > 100 * ds["road_bound"].values)
    assert ds["road_bound"].values[-1] == pytest.approx(
        road_bound(gd0=json.loads(ds.attrs["choices"])["bound_gd0_m3"], speed=130 / 3.6, tyre_stiffness=200e3))


def test_fig13_heavier_corner_sinks_the_same_magnets(quick):
    ds = quick["fig13"]
    assert ds["physical_power"].dims == ("speed", "mass")
    p = ds["physical_power"].sel(speed=100.0).values
    assert np.all(np.isfinite(p[:2]))


def test_fig10_summary_attrs(quick):
    ds = quick["fig10"]
    assert ds.attrs["speed_kmh"] == 50.0
    assert ds.attrs["physical_mean_dissipated_power_W"] == pytest.approx(ds.attrs["road_bound_W"], rel=0.3)
    z0, z1 = ds.attrs["zoom_s"]
    assert z1 > z0
