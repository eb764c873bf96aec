"""``magspring simulate`` and ``magspring info`` through the real entry point."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import magspring as ms
from magspring.cli import main
from magspring.io.results import read_result
from magspring.presets import preset_names, preset_source
from magspring.roads import iso8608_profile, write_profile
from magspring.units import parse_quantity

SINE = ["simulate", "--excitation", "sine", "--frequency", "10", "--amplitude", "10"]
POWER_KEYS = [f"{s}_{d}" for d in ("electrical_power_W", "eq11_power_W", "eq13_power_gap_W",
                                   "eq13_power_deviation_W") for s in ("mean", "peak")]
ACCEL_KEYS = [f"{s}_{d}_acceleration_m_s2" for d in ("relative", "body") for s in ("mean", "mean_abs", "rms")]
REQUIRED = ["status", "message", "flags", *POWER_KEYS, *ACCEL_KEYS,
            "mean_dissipated_power_W", "mean_recoverable_power_W", "ledger_residual_rel", "paper_comfort_band",
            "paper_comfort_bands", "iso_comfort_band", "iso_comfort_bands", "a_w_m_s2"]


def _json(capsys) -> dict:
    out = capsys.readouterr().out
    return json.loads(out)  # exactly one JSON object


def _err(capsys) -> str:
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("magspring: error: ")
    return lines[0]


def _agree(rep: dict, summary: dict) -> None:
    for k, v in summary.items():
        if v is None or (isinstance(v, float) and not np.isfinite(v)):
            assert k not in rep, k
        else:
            assert rep[k] == v, k


def test_sine_json_equals_the_api(capsys):
    assert main([*SINE, "--duration", "1", "--json"]) == 0
    rep = _json(capsys)
    for k in REQUIRED:
        assert k in rep, k
    res = ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.Sinusoid(frequency=10.0, amplitude=10.0), 1.0)
    _agree(rep, res.summary)
    assert rep["status"] == res.status == "ok" and rep["message"] == res.message
    assert rep["method"] == "dp54" and rep["system_kind"] == "physical"
    assert "contact_time_s" not in rep and "contact_speed_m_per_s" not in rep  # no contact: omitted, not null
    assert None not in rep.values()
    from magspring.metrics.comfort import comfort_band, paper_comfort_band

    assert rep["paper_comfort_band"] == paper_comfort_band(res.summary["mean_abs_relative_acceleration_m_s2"]).primary
    assert rep["a_w_m_s2"] > 0 and rep["iso_comfort_band"] == comfort_band(rep["a_w_m_s2"]).primary
    assert rep["trajectories_stored"] is True


def test_paper_noise_json_equals_the_api_and_stores_nothing(capsys):
    argv = ["simulate", "--model", "paper", "--excitation", "noise", "--psd", "9.8e-4g2/Hz", "--band", "2000",
            "--duration", "1", "--seed", "1", "--json"]
    assert main(argv) == 0
    rep = _json(capsys)
    noise = ms.WhiteNoise(psd=parse_quantity("9.8e-4g2/Hz", "accel_psd"), band=2000.0, seed=1)
    res = ms.simulate(ms.PaperModel.from_preset("paper-n52"), noise, 1.0, store=False)
    _agree(rep, res.summary)
    assert rep["method"] == "rk4" and rep["system_kind"] == "paper"
    assert rep["trajectories_stored"] is False and rep["iso_comfort_band"] == res.summary["iso_comfort_band"]
    from magspring.metrics.bound import white_noise_bound

    assert rep["white_noise_bound_W"] == pytest.approx(white_noise_bound(mass=400.0, psd=noise.psd), rel=1e-12)


def test_quarter_car_on_an_iso_road(capsys):
    argv = ["simulate", "--system", "quarter-car", "--iso", "C", "--length", "200m", "--speed", "100km/h",
            "--seed", "1", "--duration", "1.5", "--load-resistance", "4ohm", "--json"]
    assert main(argv) == 0
    rep = _json(capsys)
    car = ms.QuarterCar.from_preset("medium-car").with_load_resistance(4.0)
    from magspring.io.config import _ROAD_MARGIN_S

    sig = iso8608_profile("C", length=200.0, dx=0.05, seed=1).at_speed(100, unit="km/h", duration=1.5 + _ROAD_MARGIN_S)
    res = ms.simulate(car, sig, 1.5)
    _agree(rep, res.summary)
    assert rep["tyre_stiffness_N_per_m"] == car.tyre_stiffness
    assert rep["gd0_m3"] == pytest.approx(256e-6)
    from magspring.metrics.bound import road_bound

    assert rep["road_bound_W"] == pytest.approx(road_bound(gd0=256e-6, speed=100 / 3.6, tyre_stiffness=200e3))
    assert rep["excitation_kind"] == "road" and rep["preset"] == "medium-car"


def test_road_file_and_table_output(tmp_path, capsys):
    road = tmp_path / "road.csv"
    write_profile(iso8608_profile("B", length=150.0, dx=0.05, seed=4), road)
    assert main(["simulate", "--system", "quarter-car", "--road", str(road), "--speed", "90km/h",
                 "--duration", "1"]) == 0
    out = capsys.readouterr().out
    for text in ("magspring simulate", "status", "paper Eq. (11)", "electrical", "ISO 2631-1", "paper Table 1",
                 "ledger residual", "tyre stiffness"):
        assert text in out, text


def test_options_override_the_config_file(tmp_path, capsys):
    cfg = tmp_path / "run.toml"
    cfg.write_text('[excitation]\nkind = "sine"\nfrequency = "2Hz"\namplitude = 1\n[run]\nduration = 5\n')
    assert main(["simulate", str(cfg), "--duration", "0.5", "--frequency", "3", "--json"]) == 0
    rep = _json(capsys)
    assert rep["requested_duration_s"] == 0.5
    res = ms.simulate(ms.PhysicalModel.from_preset("paper-n52"), ms.Sinusoid(frequency=3.0, amplitude=1.0), 0.5)
    _agree(rep, res.summary)
    # switching the excitation kind drops the file's sine keys
    assert main(["simulate", str(cfg), "--excitation", "noise", "--psd", "0.01", "--band", "100", "--seed", "2",
                 "--duration", "0.5", "--json"]) == 0
    assert _json(capsys)["excitation_kind"] == "noise"


@pytest.mark.parametrize("ext", ["nc", "csv"])
def test_out_files_are_written_and_readable(tmp_path, capsys, ext):
    out = tmp_path / f"run.{ext}"
    assert main([*SINE, "--duration", "0.5", "--out", str(out), "--json"]) == 0
    rep = _json(capsys)
    assert rep["out"] == str(out)
    data = read_result(out)
    if ext == "nc":
        assert isinstance(data, xr.Dataset)
        assert data.attrs["mean_electrical_power_W"] == rep["mean_electrical_power_W"]
        assert json.loads(data.attrs["provenance_json"])["cli_options"]["--frequency"] == "10"
        assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]
    else:
        assert "gap [m]" in data.columns and data.attrs["status"] == "ok"
        assert rep["summary_file"] == str(tmp_path / "run.summary.json")
        assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv", "run.summary.json"]


def test_noise_with_out_stores_trajectories(tmp_path, capsys):
    out = tmp_path / "n.nc"
    assert main(["simulate", "--excitation", "noise", "--psd", "0.01", "--band", "100", "--seed", "1",
                 "--duration", "0.5", "--out", str(out), "--json"]) == 0
    rep = _json(capsys)
    assert rep["trajectories_stored"] is True
    assert read_result(out).sizes["time"] > 100


def test_plot_png(tmp_path, capsys):
    png = tmp_path / "run.png"
    assert main([*SINE, "--duration", "0.5", "--plot", str(png)]) == 0
    assert "written" in capsys.readouterr().out
    data = png.read_bytes()
    assert len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.png"]


def test_interrupted_write_leaves_no_file(tmp_path, capsys, monkeypatch):
    def broken(self, path, *args, **kwargs):
        with open(path, "wb") as fh:
            fh.write(b"partial")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    assert main([*SINE, "--duration", "0.2", "--out", str(tmp_path / "run.nc")]) != 0
    assert "disk full" in _err(capsys)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--frequency", "10", "--amplitude", "10", "--duration", "-1"], ["--duration", "> 0"]),
        (["--frequency", "10", "--amplitude", "10", "--duration", "0s"], ["--duration", "> 0"]),
        (["--frequency", "0", "--amplitude", "10"], ["--frequency", "> 0"]),
        (["--frequency", "-5Hz", "--amplitude", "10"], ["--frequency", "> 0"]),
        (["--frequency", "10", "--amplitude", "10", "--method", "rk45"], ["--method", "rk45", "dp54"]),
        (["--frequency", "10", "--amplitude", "10", "--model", "exact"], ["--model", "paper", "physical"]),
        (["--frequency", "10"], ["exactly one", "--amplitude"]),
        (["--excitation", "square"], ["--excitation", "square", "sine", "noise", "road"]),
        (["--excitation", "noise", "--psd", "0", "--band", "100", "--seed", "1"], ["--psd", "> 0"]),
        (["--excitation", "noise", "--psd", "-1g2/Hz", "--band", "100", "--seed", "1"], ["--psd", "> 0"]),
        (["--excitation", "noise", "--psd", "0.01", "--band", "2000", "--seed", "1", "--output-rate", "1000"],
         ["--band", "Nyquist", "--output-rate"]),
        (["--excitation", "noise", "--band", "100"], ["psd", "required"]),
        (["--excitation", "noise", "--psd", "0.01", "--band", "100", "--seed", "1", "--frequency", "3"],
         ["--frequency", "sine"]),
        (["--frequency", "10", "--amplitude", "10", "--out", "run.h5"], ["--out", ".nc", ".csv"]),
        (["--frequency", "10", "--amplitude", "10", "--plot", "run.jpg"], ["--plot", ".png"]),
        (["--system", "quarter-car", "--model", "paper", "--frequency", "1", "--amplitude", "1"], ["--model"]),
        (["--frequency", "1", "--amplitude", "1", "--load-resistance", "4ohm"], ["--load-resistance", "coil"]),
        (["--system", "quarter-car", "--iso", "C", "--seed", "1"], ["--speed", "required"]),
        ([], ["give an excitation"]),
    ],
)
def test_bad_input_gives_one_error_line(capsys, extra, words):
    assert main(["simulate", *extra]) == 2
    line = _err(capsys)
    for w in words:
        assert w in line, line
    assert capsys.readouterr().out == ""


def test_config_errors_through_the_cli(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text('[excitation]\nkind = "sine"\nfrequency = 2\namplitude = 1\nfrequncy = 3\n')
    assert main(["simulate", str(cfg)]) == 2
    line = _err(capsys)
    assert "'frequncy'" in line and "[excitation]" in line and "valid keys" in line
    d = tmp_path / "out.nc"
    d.mkdir()
    assert main([*SINE, "--out", str(d)]) == 2
    assert "directory" in _err(capsys)


def test_help_documents_the_defaults(capsys):
    assert main(["simulate", "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "20 s for a sine" in out and "500 s for noise" in out and "--psd" in out and "--load-resistance" in out


def test_info(capsys):
    assert main(["info", "--json"]) == 0
    rep = _json(capsys)
    assert rep["version"] == ms.__version__
    assert [p["name"] for p in rep["presets"]] == list(preset_names())
    for p in rep["presets"]:
        assert p["source"] == preset_source(p["name"])
    assert {f["name"] for f in rep["force_laws"]} == {"exact", "dipole", "paper"}
    assert [m["name"] for m in rep["integrators"]] == ["auto", "dp54", "dop853", "rk4", "reference"]
    assert isinstance(rep["numba_cache"]["writable"], bool) and rep["numba_cache"]["cache_dir"]
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "presets" in out and "numba cache" in out and "medium-car" in out


def test_quarter_car_json_has_total_dissipation_and_contact_events(capsys):
    argv = ["simulate", "--system", "quarter-car", "--iso", "C", "--speed", "100km/h", "--duration", "8",
            "--seed", "1", "--load-resistance", "4ohm", "--json"]
    assert main(argv) == 0
    out = _json(capsys)
    for key in ("road_bound_W", "mean_total_dissipation_W", "mean_electrical_power_W", "tyre_liftoff_events",
                "bump_stop_events", "ledger_residual_rel"):
        assert key in out, key
    assert 0 < out["mean_electrical_power_W"] < out["mean_total_dissipation_W"]
