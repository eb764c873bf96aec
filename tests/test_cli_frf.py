"""``magspring frf`` through the real CLI entry point: modes, peaks, road response, plots and bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import magspring.cli.frf  # noqa: F401  (registers the command until cli/app.py's _register() imports it)
from magspring.cli import main
from magspring.dynamics.quarter_car import QuarterCar
from magspring.spectral import linearise


def _run(argv, capsys):
    code = main(argv)
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def _error_line(argv, capsys) -> str:
    code, _out, err = _run(argv, capsys)
    lines = err.strip().splitlines()
    assert code != 0, argv
    assert len(lines) == 1 and lines[0].startswith("magspring: error: "), err
    return lines[0]


def test_frf_prints_the_modal_table(capsys):
    code, out, _err = _run(["frf", "--preset", "medium-car"], capsys)
    assert code == 0
    assert "natural frequency [Hz]" in out and "damping ratio" in out and "dominant coordinate" in out
    for m in linearise(QuarterCar.from_preset("medium-car")).modes():
        assert f"{m['frequency_Hz']:.4g}" in out
        assert f"{m['damping_ratio']:.3f}" in out
        assert m["dominant"] in out
    assert "peaks of the transfer functions per unit road velocity" in out


def test_frf_json_modes_match_the_linear_model(capsys):
    code, out, _err = _run(["frf", "--preset", "medium-car", "--json"], capsys)
    assert code == 0
    obj = json.loads(out)
    want = linearise(QuarterCar.from_preset("medium-car")).modes()
    assert len(obj["modes"]) == len(want)
    for got, m in zip(obj["modes"], want, strict=True):
        assert got["frequency_Hz"] == pytest.approx(m["frequency_Hz"], rel=1e-12)
        assert got["damped_frequency_Hz"] == pytest.approx(m["damped_frequency_Hz"], rel=1e-12, abs=1e-12)
        assert got["damping_ratio"] == pytest.approx(m["damping_ratio"], rel=1e-12)
        assert got["eigenvalue_real"] == pytest.approx(m["eigenvalue"].real, rel=1e-12)
        assert got["dominant"] == m["dominant"]
    assert {p["output"] for p in obj["peaks"]} >= {"body_acceleration", "suspension_travel", "tyre_force"}
    assert "road" not in obj and obj["linearisation_kind"] == "tangent"


def test_frf_peak_of_the_one_dof_model_is_the_closed_form_transmissibility_peak(capsys):
    """A linear 1-DOF oscillator's absolute-acceleration transmissibility |(k + i w c) / (k - m w^2 + i w c)| peaks
    at w_n sqrt(sqrt(1 + 8 zeta^2) - 1) / (2 zeta) (Rao, Mechanical Vibrations, 3.6): the paper model linearised at
    its equilibrium is such an oscillator (base acceleration in)."""
    code, out, _err = _run(["frf", "--model", "paper", "--preset", "paper-n52", "--json"], capsys)
    assert code == 0
    obj = json.loads(out)
    meta = obj["linearisation"]
    k, c, m = meta["stiffness_N_per_m"], meta["damping_N_s_per_m"], meta["mass_kg"]
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    w_peak = wn * math.sqrt(math.sqrt(1 + 8 * zeta**2) - 1) / (2 * zeta)
    peak = [p for p in obj["peaks"] if p["output"] == "body_acceleration"]
    assert len(peak) == 1 and not peak[0]["edge"]
    assert peak[0]["frequency_Hz"] == pytest.approx(w_peak / (2 * math.pi), rel=5e-3)  # the grid's step is 0.46 %
    w = w_peak
    mag = abs((k + 1j * w * c) / (k - m * w**2 + 1j * w * c))
    assert peak[0]["magnitude"] == pytest.approx(mag, rel=1e-4)
    assert peak[0]["unit"] == "m/s^2/(m/s^2)"
    assert obj["modes"][0]["frequency_Hz"] == pytest.approx(wn / (2 * math.pi), rel=1e-12)
    assert obj["modes"][0]["damping_ratio"] == pytest.approx(zeta, rel=1e-12)


def test_frf_road_response_summary_and_the_road_bound(capsys):
    code, out, _err = _run(["frf", "--preset", "medium-car", "--road", "C", "--speed", "80km/h", "--json"], capsys)
    assert code == 0
    road = json.loads(out)["road"]
    s = road["summary"]
    assert road["speed_m_per_s"] == pytest.approx(80 / 3.6)
    # the w = 2 road bound pi^2 k_t Gd(n0) n0^2 V (Zuo & Zhang 2013), from the class's level, independently
    car = QuarterCar.from_preset("medium-car")
    bound = math.pi**2 * car.tyre_stiffness * 256e-6 * 0.1**2 * (80 / 3.6)
    assert s["bound_W"] == pytest.approx(bound, rel=1e-9)
    assert s["mean_total_dissipation_W"] == pytest.approx(bound, rel=1e-6)
    for key in ("a_w_m_s2", "rms_travel_m", "rms_dynamic_tyre_force_N", "mean_load_power_W"):
        assert s[key] > 0, key
    code, out, _err = _run(["frf", "--road", "C", "--speed", "80km/h", "--band", "0.011,2.83"], capsys)
    assert code == 0
    assert "band deficit" in out and "road bound" in out and "a_w (ISO 2631-1 W_k)" in out


def test_frf_equivalent_linearisation_prints_its_validity(capsys):
    pytest.importorskip("magspring.spectral.equivalent")
    code, out, _err = _run(["frf", "--road", "C", "--speed", "80km/h", "--equivalent"], capsys)
    assert code == 0
    assert "equivalent linearisation: valid" in out and "mean gap" in out
    code, out, _err = _run(["frf", "--road", "C", "--speed", "80km/h", "--equivalent", "--json"], capsys)
    obj = json.loads(out)
    eq = obj["equivalent"]
    assert obj["linearisation_kind"] == "equivalent"
    assert eq["valid"] is True and eq["validity"].startswith("valid")
    # the magnetic force is stiffer on compression than on extension: the mean gap rises above the static gap
    assert eq["mean_gap_shift_m"] > 0
    # the modes printed are the equivalent model's: the body mode moves with the equivalent stiffness
    tangent = linearise(QuarterCar.from_preset("medium-car")).modes()[0]["frequency_Hz"]
    body = obj["modes"][0]["frequency_Hz"]
    assert body != tangent and body == pytest.approx(tangent, rel=0.05)
    # on class E the Gaussian motion reaches the magnets and the tyre leaves the road: the validity check fires
    code, out, err = _run(["frf", "--road", "E", "--speed", "80km/h", "--equivalent"], capsys)
    assert code == 0
    assert "equivalent linearisation: NOT valid" in out and "magspring: warning:" in err


def test_frf_writes_the_bode_and_psd_figures_with_the_wk_overlay(tmp_path, capsys):
    svg = tmp_path / "bode.svg"
    code, out, _err = _run(["frf", "--road", "C", "--speed", "80km/h", "--plot", str(svg)], capsys)
    assert code == 0
    psd = tmp_path / "bode-psd.svg"
    assert svg.is_file() and psd.is_file()
    assert f"figure: {svg}" in out and f"figure: {psd}" in out
    text = svg.read_text(encoding="utf-8")
    assert "W_k weighting" in text and "|W_k H| (ISO 2631-1)" in text  # matplotlib names each text in the SVG
    assert "W_k-weighted (area a_w^2)" in psd.read_text(encoding="utf-8")
    assert not list(tmp_path.glob("*.tmp*"))  # written atomically: no temporary left behind
    png = tmp_path / "one_dof.png"
    assert main(["frf", "--model", "physical", "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_frf_half_car_has_two_body_and_two_wheel_modes(capsys):
    code, out, _err = _run(["frf", "--model", "half-car", "--vehicle", "compact-ev", "--json"], capsys)
    assert code == 0
    obj = json.loads(out)
    dom = [m["dominant"] for m in obj["modes"]]
    assert len(dom) == 4 and set(dom[:2]) == {"heave", "pitch"}
    assert all(d.startswith("wheel") for d in dom[2:])
    assert obj["inputs"] == ["front", "rear"]


@pytest.mark.parametrize("argv, words", [
    (["frf", "--model", "bogus"], "--model"),
    (["frf", "--model", "physical", "--preset", "medium-car"], "quarter-car preset"),
    (["frf", "--preset", "paper-n52"], "--model physical or paper for a 1-DOF one"),
    (["frf", "--road", "C"], "--road and --speed together"),
    (["frf", "--road", "C", "--speed", "-5km/h"], "--speed"),
    (["frf", "--road", "C", "--speed", "80km/h", "--band", "3,1"], "--band"),
    (["frf", "--equivalent"], "--equivalent needs --road"),
    (["frf", "--model", "half-car", "--preset", "medium-car"], "--vehicle"),
    (["frf", "--plot", "bode.xyz"], "bode.xyz"),
])
def test_frf_bad_input_gives_one_line_and_a_non_zero_exit(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert words in _error_line(argv, capsys)


def test_frf_refuses_to_overwrite_its_road_file(tmp_path, capsys):
    from magspring.roads import iso8608_profile, write_profile

    f = tmp_path / "road.csv"
    write_profile(iso8608_profile("C", length=300.0, dx=0.05, seed=1), f)
    before = f.read_bytes()
    line = _error_line(["frf", "--road", str(f), "--speed", "60km/h", "--plot", str(f)], capsys)
    assert "would overwrite the input" in line
    assert f.read_bytes() == before
    # the measured profile itself runs through its estimated PSD
    code, out, _err = _run(["frf", "--road", str(f), "--speed", "60km/h", "--json"], capsys)
    assert code == 0
    s = json.loads(out)["road"]["summary"]
    assert np.isfinite(s["a_w_m_s2"]) and s["a_w_m_s2"] > 0
