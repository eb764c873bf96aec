"""Road profiles, ISO 8608 classes and synthesis (PSD against the target), at_speed, feature-hit frequency."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from magspring.errors import InputError
from magspring.excitation.signals import SampledSignal
from magspring.roads import (
    ISO8608_CLASSES,
    RoadProfile,
    SpeedProfile,
    estimate_iso8608,
    feature_density,
    feature_hit_frequency,
    iso8608_class,
    iso8608_gd,
    iso8608_gd0,
    iso8608_profile,
    load_brisbane_like_table,
    load_sorel_profile,
    profile_from_iri,
    profile_psd,
)

# ---- RoadProfile ---------------------------------------------------------------------------------------------------


def test_profile_refuses_bad_stations_and_elevations():
    with pytest.raises(InputError, match="duplicated"):
        RoadProfile(distance=[0, 1, 1, 2], elevation=[0, 0, 0, 0])
    with pytest.raises(InputError, match="non-monotonic"):
        RoadProfile(distance=[0, 2, 1, 3], elevation=[0, 0, 0, 0])
    with pytest.raises(InputError, match=r"non-finite.*index 2"):
        RoadProfile(distance=[0, 1, 2, 3], elevation=[0, 0, np.nan, 0])
    with pytest.raises(InputError, match="non-finite"):
        RoadProfile(distance=[0, 1, 2, 3], elevation=[0, np.inf, 0, 0])
    with pytest.raises(InputError, match="non-finite"):
        RoadProfile(distance=[0, np.nan, 2, 3], elevation=[0, 0, 0, 0])
    with pytest.raises(InputError, match="different lengths"):
        RoadProfile(distance=[0, 1, 2], elevation=[0, 0])
    with pytest.raises(InputError, match="at least 2"):
        RoadProfile(distance=[0], elevation=[0])
    with pytest.raises(InputError, match="1-D"):
        RoadProfile(distance=[[0, 1]], elevation=[[0, 1]])
    with pytest.raises(InputError, match="numbers"):
        RoadProfile(distance="0,1", elevation=[0, 1])


def test_irregular_sampling_is_refused_with_the_fix_and_resample_works():
    x = np.array([0.0, 0.25, 0.5, 0.8, 1.0, 1.25])
    p = RoadProfile(distance=x, elevation=x**2)
    assert not p.is_uniform()
    with pytest.raises(InputError, match=r"resample\(dx\)"):
        _ = p.dx
    r = p.resample(0.25)
    assert r.is_uniform() and r.dx == pytest.approx(0.25)
    assert r.end == pytest.approx(1.25)
    np.testing.assert_allclose(r.elevation, np.interp(r.distance, x, x**2))
    c = p.resample(0.05, method="cubic")
    assert c.n == 26
    with pytest.raises(InputError, match="longer than the profile"):
        p.resample(5.0)


def test_detrend_segment_rebase():
    x = np.arange(100.0, 200.001, 0.5)
    p = RoadProfile(distance=x, elevation=3.0 + 0.01 * x + 0.001 * np.sin(x))
    d = p.detrend("linear")
    assert abs(np.polyfit(d.distance, d.elevation, 1)[0]) < 1e-5
    assert p.detrend("mean").elevation.mean() == pytest.approx(0.0, abs=1e-12)
    s = p.segment(120.0, 130.0)
    assert s.start == 120.0 and s.end == 130.0 and s.n == 21
    b = p.rebase()
    assert b.start == 0.0 and b.meta["station_offset_m"] == 100.0
    with pytest.raises(InputError, match="fewer than 2"):
        p.segment(300.0, 400.0)
    with pytest.raises(InputError, match="greater than start"):
        p.segment(130.0, 120.0)


# ---- ISO 8608 ------------------------------------------------------------------------------------------------------


def test_iso8608_class_table_means_and_limits():
    assert [c.letter for c in ISO8608_CLASSES.values()] == list("ABCDEFGH")
    assert iso8608_gd0("A") == pytest.approx(16e-6)
    assert iso8608_gd0("c") == pytest.approx(256e-6)
    assert iso8608_gd0("H") == pytest.approx(262144e-6)
    assert ISO8608_CLASSES["B"].gd0_lower == pytest.approx(32e-6)
    assert ISO8608_CLASSES["B"].gd0_upper == pytest.approx(128e-6)
    for c in ISO8608_CLASSES.values():  # geometric mean of the limits
        if 0 < c.gd0_lower and math.isfinite(c.gd0_upper):
            assert c.gd0_mean == pytest.approx(math.sqrt(c.gd0_lower * c.gd0_upper))
    assert iso8608_class(31.9e-6) == "A"
    assert iso8608_class(32e-6) == "B"
    assert iso8608_class(1.0) == "H"
    with pytest.raises(InputError, match="A-H"):
        iso8608_gd0("Z")
    with pytest.raises(InputError, match="gd0"):
        iso8608_class(-1e-6)
    assert iso8608_gd(0.2, 1e-4) == pytest.approx(0.25e-4)


def test_iso8608_profile_is_seeded_and_validated():
    a = iso8608_profile("C", length=200.0, dx=0.1, seed=1)
    b = iso8608_profile("C", length=200.0, dx=0.1, seed=1)
    c = iso8608_profile("C", length=200.0, dx=0.1, seed=2)
    g = iso8608_profile("C", length=200.0, dx=0.1, seed=np.random.default_rng(1))
    np.testing.assert_array_equal(a.elevation, b.elevation)
    assert not np.allclose(a.elevation, c.elevation)
    assert g.n == a.n == 2001 and a.length == pytest.approx(200.0)
    assert a.meta["band_cycle_per_m"] == (0.011, 2.83)
    assert a.meta["gd0_m3"] == pytest.approx(256e-6)
    with pytest.raises(InputError, match="exactly one"):
        iso8608_profile("C", gd0=1e-4, length=100, dx=0.1, seed=1)
    with pytest.raises(InputError, match="exactly one"):
        iso8608_profile(length=100, dx=0.1, seed=1)
    with pytest.raises(InputError, match="seed"):
        iso8608_profile("C", length=100, dx=0.1, seed=1.5)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="Nyquist"):
        iso8608_profile("C", length=100, dx=0.25, seed=1, band=(0.011, 2.83))
    with pytest.raises(InputError, match="length"):
        iso8608_profile("C", length=-1, dx=0.1, seed=1)


def _octave_ratios(p: RoadProfile, seg: float) -> list[tuple[float, int, float]]:
    n, g = profile_psd(p, segment_length=seg)
    gd0 = p.meta["gd0_m3"]
    out = []
    for lo in 0.044 * 2.0 ** np.arange(6):
        m = (n >= lo) & (n < min(2 * lo, 2.83))
        out.append((lo, int(m.sum()), float(np.mean(g[m] / iso8608_gd(n[m], gd0)))))
    return out


def test_random_phase_psd_matches_the_class_level():
    """Welch PSD (250 m Hann segments, ~31 averages) over octaves 0.044-2.83 cycle/m. Random-phase synthesis has
    deterministic amplitudes, so only window leakage and finite-segment scatter remain: every octave within 10 %,
    the w = 2 level fit within 5 %."""
    p = iso8608_profile("C", length=4000.0, dx=0.05, seed=7)
    for lo, m, ratio in _octave_ratios(p, 250.0):
        assert m >= 5
        assert abs(ratio - 1.0) < 0.10, (lo, ratio)
    est = estimate_iso8608(p, segment_length=250.0)
    assert est.gd0 == pytest.approx(256e-6, rel=0.05)
    assert est.road_class == "C"
    assert est.waviness_fit == pytest.approx(2.0, abs=0.1)


def test_white_noise_psd_matches_the_level_statistically():
    """Filtered white noise: each FFT coefficient is complex Gaussian, so a Welch bin from K ~ L/seg independent
    FFT bins has relative s.d. ~ 1/sqrt(L/seg) = 0.25; the octave-weighted level fit has s.d. ~ 8 % per profile.
    The mean of 8 seeds is tested at 3 s.e. (3 x 8 % / sqrt(8) = 8.5 %)."""
    fits = [estimate_iso8608(iso8608_profile("B", length=4000.0, dx=0.05, seed=s, method="white_noise"),
                             segment_length=250.0).gd0 for s in range(8)]
    assert np.mean(fits) == pytest.approx(64e-6, rel=0.085)


def test_estimated_class_of_synthetic_profiles():
    for letter in "ACE":
        p = iso8608_profile(letter, length=1000.0, dx=0.1, seed=11)
        assert estimate_iso8608(p).road_class == letter


# ---- at_speed ------------------------------------------------------------------------------------------------------


def _sine(lam=4.0, amp=0.01, dx=0.05, length=200.0):
    x = np.arange(0.0, length + 1e-9, dx)
    return RoadProfile(distance=x, elevation=amp * np.sin(2 * np.pi * x / lam), name="sine")


def test_at_speed_sinusoid_gives_analytic_base_motion():
    lam, amp, V = 4.0, 0.01, 20.0
    s = _sine(lam, amp).at_speed(V, detrend="none")
    assert isinstance(s, SampledSignal)
    w = 2 * np.pi * V / lam
    t = s.time
    inner = (t > 1.0) & (t < s.duration - 1.0)  # away from the low-pass edge transients
    np.testing.assert_allclose(s.displacement[inner], amp * np.sin(w * t[inner]), atol=2e-4 * amp)
    np.testing.assert_allclose(s.velocity[inner], amp * w * np.cos(w * t[inner]), atol=2e-3 * amp * w)
    np.testing.assert_allclose(s.acceleration[inner], -amp * w * w * np.sin(w * t[inner]), atol=1e-2 * amp * w * w)


def test_at_speed_sample_rate_rule_units_and_meta():
    p = load_sorel_profile()
    s = p.at_speed(50, unit="km/h")
    V = 50 / 3.6
    assert s.meta["shortest_wavelength_m"] == pytest.approx(0.5)  # 2 dx for the 0.25 m profile
    assert s.meta["sample_rate_Hz"] == pytest.approx(8 * V / 0.5)
    assert s.dt == pytest.approx(0.5 / 8 / V)
    assert s.meta["speed_m_per_s"] == pytest.approx(V)
    assert s.meta["road"] == "sorel-profile-1"
    assert s.duration == pytest.approx(p.length / V, abs=s.dt)
    for key in ("envelope", "lowpass", "detrend", "repeat", "road_source"):
        assert key in s.meta
    same = p.at_speed(V)
    np.testing.assert_allclose(same.displacement, s.displacement)
    assert s.displacement.size == s.velocity.size == s.acceleration.size


def test_at_speed_derivatives_are_consistent():
    """Integrating acceleration (trapezoid) gives the velocity and velocity gives the displacement; the residual
    is the trapezoid rule's O(dt^2) error, so it falls 4x per doubling of the sample rate."""
    p = iso8608_profile("C", length=300.0, dx=0.05, seed=3)
    errs = []
    for ppw in (16, 32):
        s = p.at_speed(90, unit="km/h", points_per_wavelength=ppw)
        assert s.meta["lowpass"]["cutoff_cycle_per_m"] == pytest.approx(4.0)  # 0.25 m shortest wavelength
        d = s.displacement[0] + cumulative_trapezoid(s.velocity, dx=s.dt, initial=0.0)
        v = s.velocity[0] + cumulative_trapezoid(s.acceleration, dx=s.dt, initial=0.0)
        errs.append((np.max(np.abs(d - s.displacement)) / np.ptp(s.displacement),
                     np.max(np.abs(v - s.velocity)) / np.ptp(s.velocity)))
    assert errs[1][0] < 1e-4 and errs[1][1] < 1e-3
    assert errs[0][0] / errs[1][0] > 3.0 and errs[0][1] / errs[1][1] > 3.0


def test_speed_profiles_distance_and_time_based():
    p = load_sorel_profile()
    # distance basis, speed linear in distance: t = L (ln v1 - ln v0) / (v1 - v0)
    sp = SpeedProfile(at=[0.0, p.length], speed=[10.0, 30.0])
    s = p.at_speed(sp, points_per_wavelength=32)
    assert s.duration == pytest.approx(p.length * math.log(3.0) / 20.0, abs=2 * s.dt)
    v = s.velocity[0] + cumulative_trapezoid(s.acceleration, dx=s.dt, initial=0.0)
    assert np.max(np.abs(v - s.velocity)) < 2e-3 * np.ptp(s.velocity)
    assert s.meta["speed_profile"]["basis"] == "distance"
    # time basis: accelerate from rest at 2 m/s^2 for 10 s, then 20 m/s; distance 100 + 20 (t - 10)
    st = SpeedProfile(at=[0.0, 10.0, 20.0], speed=[0.0, 20.0, 20.0], basis="time")
    s2 = p.at_speed(st)
    assert s2.duration == pytest.approx(20.0, abs=s2.dt)
    assert s2.meta["distance_driven_m"] == pytest.approx(300.0, rel=1e-3)
    kmh = SpeedProfile(at=[0.0, 10.0], speed=[36.0, 72.0], basis="time", unit="km/h")
    assert kmh.max_speed == pytest.approx(20.0)


def test_speed_and_duration_errors():
    p = load_sorel_profile()
    with pytest.raises(InputError, match="speed must be > 0"):
        p.at_speed(-10, unit="km/h")
    with pytest.raises(InputError, match="speed must be > 0"):
        p.at_speed(0.0)
    with pytest.raises(InputError, match="unknown speed unit"):
        p.at_speed(10, unit="furlong/fortnight")
    with pytest.raises(InputError, match=r"544 m long.*1388.89 m"):
        p.at_speed(50, unit="km/h", duration=100)
    with pytest.raises(InputError, match="speed must be >= 0"):
        SpeedProfile(at=[0, 1], speed=[10, -1], basis="time")
    with pytest.raises(InputError, match="speed > 0 everywhere"):
        SpeedProfile(at=[0, 100], speed=[10, 0])
    with pytest.raises(InputError, match="strictly increasing"):
        SpeedProfile(at=[0, 10, 10], speed=[1, 2, 3])
    with pytest.raises(InputError, match="shortest_wavelength"):
        p.at_speed(10, shortest_wavelength=0.1)
    with pytest.raises(InputError, match="points_per_wavelength"):
        p.at_speed(10, points_per_wavelength=2)
    with pytest.raises(InputError, match="resample"):
        RoadProfile(distance=[0, 1, 3, 4], elevation=[0, 0, 0, 0]).at_speed(10)


def test_repeat_loops_continuously_and_envelope_filters():
    p = load_sorel_profile()
    s = p.at_speed(50, unit="km/h", duration=100.0, repeat=True)
    assert s.duration == pytest.approx(100.0, abs=s.dt)
    assert s.meta["repeat"]["copies"] == 3
    step = np.abs(np.diff(s.displacement))
    assert step.max() < 5 * np.percentile(step, 99.9)  # no jump at the joints
    raw = iso8608_profile("D", length=100.0, dx=0.01, seed=2, band=(0.011, 40.0))  # waves down to 25 mm
    plain = raw.at_speed(20.0, shortest_wavelength=0.05)
    env = raw.at_speed(20.0, shortest_wavelength=0.05, envelope="moving_average", contact_length=0.25)
    assert env.meta["envelope"]["samples"] == 25
    assert np.std(env.acceleration) < 0.5 * np.std(plain.acceleration)


# ---- roughness features ---------------------------------------------------------------------------------------------


def test_feature_density_matches_rice_formulas_for_iso_profiles():
    """For w = 2 on [n1, n2]: sqrt((n2^3 - n1^3) / (3 (n2 - n1))) crests/m and sqrt(n1 n2) up-crossings/m."""
    n1, n2 = 0.011, 2.83
    p = iso8608_profile("C", length=4000.0, dx=0.05, seed=3, method="white_noise")
    peaks = math.sqrt((n2**3 - n1**3) / (3 * (n2 - n1)))
    assert feature_density(p) == pytest.approx(peaks, rel=0.03)
    assert feature_density(p, definition="upcrossings") == pytest.approx(math.sqrt(n1 * n2), rel=0.1)
    assert feature_density(p, min_prominence=0.005) < 0.5 * feature_density(p)


def test_feature_hit_frequency_is_linear_in_speed():
    p = load_sorel_profile()
    v = np.arange(1, 131)
    f = feature_hit_frequency(p, v)
    np.testing.assert_allclose(f, v / 3.6 * feature_density(p), rtol=1e-12)
    assert f[129] / f[49] == pytest.approx(130 / 50)
    with pytest.raises(InputError, match="speed must be > 0"):
        feature_hit_frequency(p, [10, -5])
    with pytest.raises(InputError, match="definition"):
        feature_density(p, definition="bumps")


def test_bundled_roads_hit_frequency_values():
    """The numbers quoted in the report (feature = crest of the 0.011-2.83 cycle/m band-passed profile)."""
    sorel = load_sorel_profile()
    f = feature_hit_frequency(sorel, [50, 130])
    assert f == pytest.approx([7.20, 18.72], rel=0.01)
    bris = profile_from_iri(load_brisbane_like_table(), seed=1)
    fb = feature_hit_frequency(bris, [50, 130])
    assert fb[1] / fb[0] == pytest.approx(2.6)
    assert 15.0 < fb[0] < 25.0


def test_negative_seeds_are_refused_clearly():
    import magspring as ms
    from magspring.cli import main

    with pytest.raises(InputError, match="seed must be >= 0"):
        iso8608_profile("C", length=100.0, dx=0.1, seed=-1)
    with pytest.raises(InputError, match="seed must be >= 0"):
        ms.WhiteNoise(psd=0.1, band=100.0, seed=-3)
    assert main(["road", "--iso", "C", "--length", "1km", "--seed", "-1"]) != 0


def test_at_speed_memo_changes_nothing_and_stays_out_of_pickles():
    """A profile keeps its spline and its samples at x0 + k h between at_speed calls (a sweep over speeds builds
    them once): every call must give exactly what a fresh profile gives, in any order of speeds and durations,
    and a pickled profile (sent to Dask workers) must not carry the memo."""
    import pickle

    def fresh():
        return iso8608_profile("C", length=1500.0, dx=0.05, seed=3)

    road = fresh()
    cases = [({}, 100), ({}, 30), ({"envelope": "moving_average"}, 30),
             ({"envelope": "moving_average", "contact_length": 0.26}, 30), ({"duration": 20.0}, 60),
             ({"duration": 90.0, "repeat": True}, 100), ({"duration": 5.0}, 100), ({"shortest_wavelength": 0.5}, 10),
             ({}, 130)]
    for kw, v in cases:
        a = road.at_speed(v, unit="km/h", **kw)
        b = fresh().at_speed(v, unit="km/h", **kw)
        assert a.time.size == b.time.size and a.dt == b.dt
        for f in ("displacement", "velocity", "acceleration"):
            assert np.array_equal(getattr(a, f), getattr(b, f)), (kw, v, f)
        assert a.meta == b.meta
    sig = road.at_speed(40, unit="km/h", envelope="moving_average")
    sig.meta["envelope"]["samples"] = -1  # a caller's edit of its signal's records must not reach the memo
    assert road.at_speed(40, unit="km/h", envelope="moving_average").meta["envelope"]["samples"] == 5
    assert len(road.__dict__["_distance_memo"]) >= 3  # the memo was used (and is bounded)
    assert len(road.__dict__["_distance_memo"]) <= 4
    back = pickle.loads(pickle.dumps(road))
    assert "_distance_memo" not in back.__dict__
    assert len(pickle.dumps(road)) == len(pickle.dumps(fresh()))
    assert np.array_equal(back.at_speed(50, unit="km/h").acceleration, fresh().at_speed(50, unit="km/h").acceleration)
