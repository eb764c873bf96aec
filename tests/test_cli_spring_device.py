"""``magspring spring`` device figures (issue 17): --grade, --temperature, demagnetisation margin, lateral and tilt
stiffness, ride height against temperature and payload, stray field and the declared coil.

Through the real entry point (``magspring.cli.main``, as tests/test_cli_spring.py), so errors are checked as the user
sees them: one line on stderr and a non-zero exit code.
"""

import json
import math
from dataclasses import replace

import numpy as np
import pytest

import magspring as ms
from magspring.cli import main
from magspring.physics.demag import RIDE_HEIGHT_TEMPERATURES, demagnetisation, stray_field
from magspring.physics.materials import GRADES, get_grade
from magspring.presets import BENCH_WINDING, MEDIUM_CAR_SOURCE, PAPER_N52_WINDING, get_preset, preset_winding
from magspring.units import parse_quantity, parse_temperature

NEW_KEYS = {
    "grade", "temperature_C", "remanence_origin", "effective_remanence_T", "hcj_A_per_m", "demagnetisation_static",
    "demagnetisation_stops", "irreversible_loss_expected", "ride_height", "stray_field", "coil",
    "lateral_stiffness_N_per_m", "tilt_stiffness_N_m_per_rad",
}


def _no_nan(text):
    raise AssertionError(f"non-finite number {text} in the JSON")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    assert err == ""
    return json.loads(out, parse_constant=_no_nan)  # one JSON object, NaN / Infinity refused


def test_grade_and_temperature_set_effective_remanence_and_static_gap(capsys):
    base = run_json(capsys, "spring", "--preset", "bench")
    s = get_preset("bench").spring
    assert base["grade"] == "N52" and base["temperature_C"] == 20.0
    assert base["effective_remanence_T"] == s.remanence == base["remanence_T"]
    assert base["remanence_origin"] == "preset value"
    # warmer magnets: B_r falls by the grade's coefficient, the spring softens, the mass sinks
    hot = run_json(capsys, "spring", "--preset", "bench", "--temperature", "80C")
    alpha = get_grade("N52").alpha_br
    assert hot["temperature_C"] == 80.0
    assert hot["effective_remanence_T"] == pytest.approx(s.remanence * (1 + alpha * 60.0), rel=1e-12)
    assert hot["effective_remanence_T"] < base["effective_remanence_T"]
    assert hot["equilibrium_gap_m"] < base["equilibrium_gap_m"]
    assert hot["equilibrium_gap_m"] == replace(s, temperature=80.0).equilibrium(0.5)
    cold = run_json(capsys, "spring", "--preset", "bench", "--temperature", "-30")
    assert cold["equilibrium_gap_m"] > base["equilibrium_gap_m"]
    # every spelling of 80 C is the same temperature
    for spelling in ("80", "80degC", "353.15K", "80 C"):
        rep = run_json(capsys, "spring", "--preset", "bench", "--temperature", spelling)
        assert rep["temperature_C"] == pytest.approx(80.0, abs=1e-12), spelling
        assert rep["equilibrium_gap_m"] == pytest.approx(hot["equilibrium_gap_m"], rel=1e-12), spelling
    # --grade: B_r(20 C) becomes the grade's minimum unless --remanence is given, and the output says which
    sh = run_json(capsys, "spring", "--preset", "bench", "--grade", "N42SH")
    g = GRADES["N42SH"]
    assert (sh["grade"], sh["remanence_T"], sh["effective_remanence_T"]) == ("N42SH", g.br, g.br)
    assert "N42SH" in sh["remanence_origin"] and "minimum" in sh["remanence_origin"]
    assert sh["equilibrium_gap_m"] < base["equilibrium_gap_m"]  # 1.28 T < 1.45 T: a weaker spring
    assert sh["hcj_A_per_m"] == g.hcj
    own = run_json(capsys, "spring", "--preset", "bench", "--grade", "N42SH", "--remanence", "1.3T",
                   "--temperature", "50C")
    assert own["remanence_T"] == 1.3 and own["remanence_origin"] == "--remanence"
    assert own["effective_remanence_T"] == pytest.approx(1.3 * (1 + g.alpha_br * 30.0), rel=1e-12)
    assert own["hcj_A_per_m"] == pytest.approx(g.coercivity(50.0), rel=1e-12)
    code, out, err = run(capsys, "spring", "--preset", "bench", "--grade", "N42SH")
    assert code == 0 and err == "" and "grade N42SH datasheet minimum" in out and "N42SH at 20 C" in out


def test_json_has_the_device_keys_and_matches_the_physics(capsys):
    rep = run_json(capsys, "spring", "--preset", "paper-n52", "--temperature", "50C")
    assert set(rep) >= NEW_KEYS and None not in rep.values()
    s = replace(get_preset("paper-n52").spring, temperature=50.0)
    y0 = rep["equilibrium_gap_m"]
    d = demagnetisation(s, y0)
    st = rep["demagnetisation_static"]
    assert st["margin"] == d.worst_margin and st["worst_reverse_field_A_per_m"] == d.worst_reverse_field
    assert st["magnet"] == d.worst["magnet"]
    assert st["face"] in ("bottom face", "top face") or "inside" in st["face"]
    stops = demagnetisation(s, [0.0, s.travel])
    assert rep["demagnetisation_stops"]["margin"] == stops.worst_margin
    assert rep["irreversible_loss_expected"] == (d.irreversible_loss or stops.irreversible_loss)
    from magspring.physics.guide import lateral_stiffness, tilt_stiffness

    assert rep["lateral_stiffness_N_per_m"] == float(lateral_stiffness(s, y0)) < 0.0
    assert rep["tilt_stiffness_N_m_per_rad"] == float(tilt_stiffness(s, y0))
    # Earnshaw for the rigid charge model: k_lat = -k_axial / 2
    assert rep["lateral_stiffness_N_per_m"] == pytest.approx(-0.5 * rep["tangent_stiffness_N_per_m"], rel=1e-3)
    sf = stray_field(s, y0)
    assert rep["stray_field"]["axial_T"] == sf.axial.tolist() and rep["stray_field"]["radial_T"] == sf.radial.tolist()
    assert rep["stray_field"]["limit_T"] == 0.5e-3 and rep["stray_field"]["exceeds_limit"] == sf.exceeds
    # issue 17: paper-n52 declares a winding (presets.PAPER_N52_WINDING); magnets without a preset declare none
    assert rep["coil"]["declared"] is True and rep["coil"]["turns"] == preset_winding("paper-n52").turns
    plain = run_json(capsys, "spring", "--radius", "0.12", "--thickness", "0.12", "--travel", "0.5", "--mass", "400")
    assert plain["coil"] == {"declared": False, "note": "no coil declared"}
    code, out, _ = run(capsys, "spring", "--preset", "paper-n52")
    assert code == 0 and "coil turns" in out and "0.5 mT implant guidance" in out
    assert "lateral stiffness at y0" in out and "tilt stiffness at y0" in out


def test_ride_height_table_falls_with_temperature_and_payload(capsys):
    rep = run_json(capsys, "spring", "--preset", "paper-n52")
    r = rep["ride_height"]
    assert r["temperatures_C"] == list(RIDE_HEIGHT_TEMPERATURES) and r["payload_factors"] == [0.8, 1.0, 1.2]
    assert r["masses_kg"] == pytest.approx([320.0, 400.0, 480.0], rel=1e-15)
    t = np.array(r["static_gap_m"])
    assert t.shape == (3, 5) and np.all(np.isfinite(t))
    assert np.all(np.diff(t, axis=1) < 0.0)  # warmer: lower
    assert np.all(np.diff(t, axis=0) < 0.0)  # heavier: lower
    assert t[1, 2] == pytest.approx(rep["equilibrium_gap_m"], rel=1e-12)  # 1x at 20 C is the static gap
    assert r["levelling_range_temperature_m"] == pytest.approx(t[1, 0] - t[1, -1], rel=1e-12)
    assert r["levelling_range_m"] == pytest.approx(t[0, 0] - t[2, -1], rel=1e-12)
    assert "note" not in r
    code, out, _ = run(capsys, "spring", "--preset", "paper-n52")
    assert code == 0 and "ride height" in out and "levelling range needed" in out and "80 C" in out


def test_ride_height_that_bottoms_out_is_null_with_a_reason(capsys):
    # the bench spring carries at most 16.8 kg at 20 C: 1.2 x 14 kg = 16.8 kg does not levitate when warm
    rep = run_json(capsys, "spring", "--preset", "bench", "--mass", "14kg")
    r = rep["ride_height"]
    assert None in r["static_gap_m"][2] and "bottoms out" in r["note"]
    assert all(v is not None for v in r["static_gap_m"][0])
    code, out, _ = run(capsys, "spring", "--preset", "bench", "--mass", "14kg")
    assert code == 0 and "bottoms out" in out


def test_negative_margin_warns_and_a_high_hcj_grade_does_not(capsys):
    code, out, err = run(capsys, "spring", "--preset", "bench", "--temperature", "80C")
    assert code == 0 and err == ""
    assert "IRREVERSIBLE LOSS EXPECTED" in out and "thicker magnet" in out
    rep = run_json(capsys, "spring", "--preset", "bench", "--temperature", "80C")
    assert rep["irreversible_loss_expected"] is True and rep["demagnetisation_stops"]["margin"] < 0.0
    hint = rep["demagnetisation_hint_grades"]
    assert hint and f"--grade {hint[0]}" in out
    # the grade the hint names does survive at that temperature (remanence from the preset, as above)
    for grade in (hint[0], "N35EH"):
        rep = run_json(capsys, "spring", "--preset", "bench", "--temperature", "80C", "--grade", grade,
                       "--remanence", "1.45")
        assert rep["irreversible_loss_expected"] is False, grade
        assert min(rep["demagnetisation_static"]["margin"], rep["demagnetisation_stops"]["margin"]) >= 0.0
        code, out, _ = run(capsys, "spring", "--preset", "bench", "--temperature", "80C", "--grade", grade,
                           "--remanence", "1.45")
        assert code == 0 and "IRREVERSIBLE" not in out, grade


@pytest.mark.parametrize(
    "argv, fragments",
    [
        (["--grade", "N99"], ["unknown", "N99", "N42SH"]),
        (["--temperature", "80F"], ["unknown temperature unit", "80F", "353.15K"]),
        (["--temperature", "hot"], ["cannot read 'hot' as a temperature"]),
        (["--temperature", "-300C"], ["absolute zero"]),
        (["--temperature", "nan"], ["cannot read 'nan'"]),
    ],
)
def test_bad_grade_or_temperature_is_one_readable_line(capsys, argv, fragments):
    code, out, err = run(capsys, "spring", "--preset", "bench", *argv)
    assert code == 2 and out == ""
    assert err.startswith("magspring: error: ") and err.count("\n") == 1 and "Traceback" not in err
    for f in fragments:
        assert f in err, (f, err)


def test_medium_car_coil_comes_from_its_declared_winding(capsys):
    car = ms.QuarterCar.from_preset("medium-car")
    w = preset_winding("medium-car")
    s = car.suspension_spring
    y0 = car.equilibrium_gap
    assert car.coil.k_t == float(w.coupling(s, y0))
    assert car.coil.r_coil == w.resistance and car.coil.inductance == w.inductance
    # the dynamics use the whole K_t(y) of the winding over the travel, tabulated
    yy = car.device.gap
    assert np.allclose(car.device.k_t, w.coupling(s, yy), rtol=0, atol=1e-12 * w.coupling(s, y0))
    assert w.sections == 2 and w.length == 0.36 and w.centre == pytest.approx(y0 + s.thickness / 2, abs=1e-8)
    assert w.turns == 444
    assert "derived from a declared coil" in MEDIUM_CAR_SOURCE
    assert preset_winding("paper-n52") is PAPER_N52_WINDING and preset_winding("bench") is BENCH_WINDING  # issue 17
    with pytest.raises(ms.InputError, match="unknown preset 'nope'"):
        preset_winding("nope")
    rep = run_json(capsys, "spring", "--preset", "medium-car")
    c = rep["coil"]
    assert c["declared"] is True and c["turns"] == w.turns
    assert c["k_t_static_N_per_A"] == car.coil.k_t
    assert (c["resistance_ohm"], c["inductance_H"], c["copper_mass_kg"]) == (w.resistance, w.inductance,
                                                                            w.copper_mass)
    over = c["k_t_over_stroke"]
    assert over["offset_m"] == [-0.06, -0.04, -0.02, 0.0, 0.02, 0.04, 0.06]
    assert over["k_t_N_per_A"] == pytest.approx(w.coupling(s, np.array(over["gap_m"])).tolist(), rel=1e-12)
    assert max(over["k_t_N_per_A"]) == pytest.approx(over["k_t_N_per_A"][3], rel=0.02)  # centred at y0
    # a warm magnet: lower B_r, and the body sinks off the coil's centre, so K_t(y0) falls
    hot = run_json(capsys, "spring", "--preset", "medium-car", "--temperature", "80C")
    sh = replace(s, temperature=80.0)
    assert hot["coil"]["k_t_static_N_per_A"] == float(w.coupling(sh, hot["equilibrium_gap_m"]))
    assert hot["coil"]["k_t_static_N_per_A"] < c["k_t_static_N_per_A"]
    assert hot["coil"]["resistance_at_magnet_temperature_ohm"] == pytest.approx(
        w.resistance * (1 + w.alpha_cu * 60.0), rel=1e-12)
    code, out, _ = run(capsys, "spring", "--preset", "medium-car")
    assert code == 0 and "coil turns" in out and "K_t over the stroke" in out and "444" in out


def test_parse_temperature():
    assert parse_temperature("80") == parse_temperature("80C") == parse_temperature("80degC") == 80.0
    assert parse_temperature("80\u00b0C") == 80.0 and parse_temperature(-30) == -30.0
    assert math.isclose(parse_temperature("353.15K"), 80.0, abs_tol=1e-12)
    assert parse_quantity("20C", "temperature") == 20.0
    for bad in ("80F", "", "K", "0K", "-273.15C", "1e999", True):
        with pytest.raises(ms.InputError):
            parse_temperature(bad)
