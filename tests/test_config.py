"""TOML run configs (magspring.io.config): round trips against the Python API, schema errors, bad values."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import magspring as ms
from magspring.constants import G
from magspring.errors import ConfigError
from magspring.io.config import DEFAULT_DURATIONS, RunConfig, build_config, load_config, merge_config
from magspring.roads import iso8608_profile, write_profile

SINE = {"kind": "sine", "frequency": 2.0, "amplitude": 1.0}


def _write(tmp_path, text: str, name: str = "run.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _same(a: dict, b: dict) -> bool:
    if a.keys() != b.keys():
        return False
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            continue
        if x != y:
            return False
    return True


def test_round_trip_equals_the_python_api(tmp_path):
    p = _write(tmp_path, """
[system]
kind = "physical"
preset = "paper-n52"

[excitation]
kind = "sine"
frequency = "10Hz"
amplitude = "10 m/s2"

[run]
duration = "500ms"
method = "dp54"
""")
    cfg = load_config(p)
    assert isinstance(cfg, RunConfig)
    sys_ = ms.PhysicalModel.from_preset("paper-n52")
    exc = ms.Sinusoid(frequency=10.0, amplitude=10.0)
    assert cfg.system == sys_
    assert cfg.excitation == exc
    assert cfg.duration == 0.5 and cfg.options.method == "dp54"
    res = cfg.run()
    ref = ms.simulate(sys_, exc, 0.5, method="dp54")
    assert res.status == ref.status == "ok"
    assert _same(res.summary, ref.summary)
    np.testing.assert_array_equal(res["gap"], ref["gap"])
    assert cfg.provenance()["config_file"] == str(p)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.system = None  # type: ignore[misc]


def test_overrides_map_onto_the_dataclasses(tmp_path):
    p = _write(tmp_path, """
[system]
kind = "paper"
mass = "300kg"
damping_law = "tangent"

[system.spring]
travel = "450mm"
remanence = "1.4T"

[system.damping]
zeta_m = 0.1

[system.efficiency]
system = 0.3

[excitation]
kind = "sine"
frequency = 2
displacement = "5mm"
phase = 0.5
""")
    cfg = load_config(p)
    pr = ms.get_preset("paper-n52")
    from dataclasses import replace

    want = ms.PaperModel.from_preset(
        "paper-n52", mass=300.0, damping_law="tangent",
        spring=replace(pr.spring, travel=0.45, remanence=1.4),
        damping=replace(pr.damping, zeta_m=0.1), efficiency=replace(pr.efficiency, system=0.3),
    )
    assert cfg.system == want
    assert cfg.excitation == ms.Sinusoid(frequency=2.0, displacement=0.005, phase=0.5)
    assert cfg.duration == DEFAULT_DURATIONS["sine"] == 20.0


def test_physical_explicit_damping_coil_and_bump_stop():
    cfg = build_config({
        "system": {"kind": "physical", "c_mech": 200.0, "coil": {"k_t": 75, "r_coil": "2ohm", "r_load": "4ohm"},
                   "bump_stop": {"stiffness": "500kN/m", "clearance": "20mm", "damping": 1000}},
        "excitation": SINE,
    })
    s = cfg.system
    assert s.c_mech == 200.0 and s.c_elec is None
    assert s.coil == ms.Coil(k_t=75.0, r_coil=2.0, r_load=4.0)
    assert s.bump_stop == ms.BumpStop(stiffness=5e5, clearance=0.02, damping=1000.0)
    # damping ratios fill what is not given explicitly, as PhysicalModel.from_preset does
    only_coil = build_config({"system": {"coil": {"k_t": 75, "r_coil": 2, "r_load": 2}}, "excitation": SINE}).system
    assert only_coil.c_mech == pytest.approx(ms.PhysicalModel.from_preset("paper-n52").c_mech, rel=1e-12)


def test_quarter_car_and_iso_road():
    cfg = build_config({
        "system": {"kind": "quarter-car", "tyre_stiffness": "250kN/m", "coil": {"r_load": "4ohm"}},
        "excitation": {"kind": "road", "iso": "C", "length": "300m", "seed": 3, "speed": "100 km/h"},
        "run": {"duration": "2s"},
    })
    from dataclasses import replace

    want = replace(ms.QuarterCar.from_preset("medium-car"), tyre_stiffness=250e3).with_load_resistance(4.0)
    assert cfg.system == want
    prof = iso8608_profile("C", length=300.0, dx=0.05, seed=3)
    np.testing.assert_array_equal(cfg.road.elevation, prof.elevation)
    assert cfg.excitation.meta["speed_m_per_s"] == pytest.approx(100 / 3.6)
    assert cfg.excitation.duration >= 2.0 and cfg.duration == 2.0
    # without a duration: the whole road
    whole = build_config({"system": {"kind": "quarter-car"},
                          "excitation": {"kind": "road", "iso": "B", "length": "100m", "seed": 1, "speed": "36km/h"}})
    assert whole.duration == pytest.approx(whole.excitation.duration) and whole.duration == pytest.approx(10, abs=0.01)


def test_one_synthetic_road_serves_every_speed_of_a_sweep():
    """Configs that differ only in speed share one synthesised road (and with it the road's spline and samples);
    another seed is another road, and an unhashable recipe still gets the builder's error, not a TypeError."""
    base = {"kind": "road", "iso": "C", "length": "400m", "seed": 5}
    a = build_config({"system": {"kind": "quarter-car"}, "excitation": {**base, "speed": "50 km/h"}})
    b = build_config({"system": {"kind": "quarter-car"}, "excitation": {**base, "speed": "90 km/h"}})
    c = build_config({"system": {"kind": "quarter-car"}, "excitation": {**base, "seed": 6, "speed": "90 km/h"}})
    assert a.road is b.road and c.road is not b.road
    np.testing.assert_array_equal(a.road.elevation, iso8608_profile("C", length=400.0, dx=0.05, seed=5).elevation)
    assert not np.array_equal(c.road.elevation, b.road.elevation)
    with pytest.raises(ConfigError, match="iso"):
        build_config({"system": {"kind": "quarter-car"}, "excitation": {**base, "iso": ["C"], "speed": "50 km/h"}})


def test_noise_psd_units_and_default_duration():
    cfg = build_config({"excitation": {"kind": "noise", "psd": "9.8e-4 g2/Hz", "band": "2kHz", "seed": 7}})
    assert cfg.excitation.psd == pytest.approx(9.8e-4 * G * G, rel=1e-14)
    assert cfg.excitation.band == 2000.0 and cfg.excitation.seed == 7
    assert cfg.duration == DEFAULT_DURATIONS["noise"]
    assert cfg.system_kind == "physical" and cfg.excitation_kind == "noise"


def test_road_file_is_relative_to_the_config(tmp_path, monkeypatch):
    sub = tmp_path / "cfg"
    sub.mkdir()
    write_profile(iso8608_profile("B", length=200.0, dx=0.1, seed=2), sub / "road.csv")
    p = _write(sub, """
[system]
kind = "quarter-car"
[excitation]
kind = "road"
file = "road.csv"
speed = "72km/h"
[run]
duration = 3
""")
    monkeypatch.chdir(tmp_path)
    cfg = load_config(p)
    assert cfg.road.length == pytest.approx(200.0)
    assert cfg.excitation.meta["speed_m_per_s"] == pytest.approx(20.0)


@pytest.mark.parametrize(
    ("data", "words"),
    [
        ({"system": {"masss": 3}, "excitation": SINE}, ["'masss'", "[system]", "valid keys", "mass", "did you mean"]),
        ({"system": {"sprung_mass": 3}, "excitation": SINE}, ["'sprung_mass'", "[system]", "quarter-car"]),
        ({"system": {"spring": {"radious": 1}}, "excitation": SINE}, ["'radious'", "[system.spring]", "radius"]),
        ({"system": {"kind": "paper", "coil": {"k_t": 1}}, "excitation": SINE}, ["[system.coil]", "paper",
                                                                                  "[system.damping]"]),
        ({"system": {"foo": {}}, "excitation": SINE}, ["[system.foo]", "valid tables"]),
        ({"excitation": {**SINE, "frequncy": 3}}, ["'frequncy'", "[excitation]", "frequency", "amplitude"]),
        ({"excitation": SINE, "run": {"durration": 3}}, ["'durration'", "[run]", "duration", "method"]),
        ({"excitation": SINE, "solver": {}}, ["'solver'", "top level", "[system]", "[run]"]),
        ({"excitation": SINE, "duration": 3}, ["'duration'", "[run]"]),
    ],
)
def test_unknown_keys_are_named(data, words):
    with pytest.raises(ConfigError) as ei:
        build_config(data)
    msg = str(ei.value)
    for w in words:
        assert w in msg, msg


@pytest.mark.parametrize(
    ("data", "words"),
    [
        ({"excitation": SINE, "run": {"duration": "-1s"}}, ["[run] duration", "> 0", "-1"]),
        ({"excitation": SINE, "run": {"duration": 0}}, ["[run] duration", "> 0"]),
        ({"excitation": {**SINE, "frequency": 0}}, ["[excitation] frequency", "> 0"]),
        ({"excitation": {**SINE, "frequency": "-3Hz"}}, ["[excitation] frequency", "> 0"]),
        ({"excitation": {"kind": "noise", "psd": 0, "band": 100, "seed": 1}}, ["[excitation] psd", "> 0"]),
        ({"excitation": {"kind": "noise", "psd": "-1 g2/Hz", "band": 100, "seed": 1}}, ["psd", "> 0"]),
        ({"excitation": {"kind": "noise", "psd": 1, "band": "2000Hz", "seed": 1}, "run": {"output_rate": 1000}},
         ["band", "Nyquist", "output_rate", "4000"]),
        ({"excitation": {"kind": "noise", "band": 100}}, ["psd", "required"]),
        ({"excitation": {"kind": "noise", "psd": 1, "band": 100, "seed": -2}}, ["seed", ">= 0"]),
        ({"excitation": SINE, "run": {"method": "rk45"}}, ["[run] method", "'rk45'", "dp54", "reference"]),
        ({"excitation": {**SINE, "kind": "square"}}, ["[excitation] kind", "'square'", "sine", "noise", "road"]),
        ({"system": {"kind": "2dof"}, "excitation": SINE}, ["[system] kind", "quarter-car"]),
        ({"system": {"preset": "nope"}, "excitation": SINE}, ["preset", "'nope'", "paper-n52"]),
        ({"system": {"kind": "quarter-car", "preset": "bench"}, "excitation": SINE}, ["bench", "quarter"]),
        ({"excitation": {**SINE, "displacement": 0.01}}, ["exactly one", "amplitude", "displacement"]),
        ({"excitation": {**SINE, "amplitude": "1 parsec"}}, ["[excitation] amplitude", "parsec", "m/s2"]),
        ({"system": {"c_mech": "__import__('os')"}, "excitation": SINE}, ["[system] c_mech", "plain number"]),
        ({"system": {"spring": {"radius": -0.1}}, "excitation": SINE}, ["[system.spring]", "radius", "> 0"]),
        ({"excitation": SINE, "run": {"settle": 30}}, ["settle", "shorter than the duration"]),
        ({"excitation": SINE, "run": {"store": "yes"}}, ["[run] store", "true or false"]),
        ({"system": {"kind": "quarter-car"}, "excitation": {"kind": "road", "iso": "C", "seed": 1}},
         ["speed", "required"]),
        ({"system": {"kind": "quarter-car"},
          "excitation": {"kind": "road", "iso": "C", "seed": 1, "speed": 20, "length": 100}, "run": {"duration": 60}},
         ["100 m", "repeat"]),
        ({"run": {"duration": 1}}, ["no [excitation] table"]),
    ],
)
def test_bad_values_name_the_key(data, words):
    with pytest.raises(ConfigError) as ei:
        build_config(data)
    msg = str(ei.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_file_errors(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "missing.toml")
    bad = _write(tmp_path, "[system\nkind = 1\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(bad)


def test_merge_and_labels():
    base = {"excitation": {"kind": "sine", "frequency": 2, "amplitude": 1}, "run": {"duration": 5}}
    merged = merge_config(base, {"run": {"duration": 1}, "excitation": {"frequency": 3}})
    assert merged["run"]["duration"] == 1 and merged["excitation"]["frequency"] == 3
    assert base["run"]["duration"] == 5  # inputs untouched
    with pytest.raises(ConfigError, match=r"^--frequency must be > 0"):
        build_config(merge_config(base, {"excitation": {"frequency": -1}}),
                     labels={("excitation", "frequency"): "--frequency"})


def test_seed_defaults_to_one_for_noise_and_synthetic_roads():
    """Issue 14: a seed is never required; the default is 1, the same road/noise as seed=1 given explicitly."""
    noise = build_config({"excitation": {"kind": "noise", "psd": 1e-3, "band": 100}})
    assert noise.excitation.seed == 1
    a = build_config({"system": {"kind": "quarter-car"},
                      "excitation": {"kind": "road", "iso": "C", "length": "200m", "speed": "72km/h"}})
    b = build_config({"system": {"kind": "quarter-car"},
                      "excitation": {"kind": "road", "iso": "C", "length": "200m", "speed": "72km/h", "seed": 1}})
    np.testing.assert_array_equal(a.road.elevation, b.road.elevation)
