"""Issue 14 §2: one meaning for each input everywhere in the CLI (bare numbers are SI, speeds carry units,
seeds default to 1 and are printed), --version, and outputs that would overwrite an input are refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from magspring.cli import main
from magspring.errors import InputError
from magspring.units import MAX_BARE_SPEED, parse_quantity, parse_speed_list


def _err(capsys) -> str:
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("magspring: error: ")
    return lines[0]


def test_bare_speed_is_si_and_fast_bare_speeds_are_refused():
    assert parse_quantity("27.5", "speed") == 27.5
    assert parse_quantity(MAX_BARE_SPEED, "speed") == MAX_BARE_SPEED
    assert parse_quantity("100km/h", "speed") == pytest.approx(100 / 3.6)
    with pytest.raises(InputError, match=r"did you mean 100km/h\?"):
        parse_quantity("100", "speed")
    with pytest.raises(InputError, match="did you mean"):
        parse_quantity(130.0, "speed")  # a number from a TOML file follows the same rule


def test_speed_lists_accept_units_on_every_value():
    g = parse_speed_list("30km/h:130km/h:25km/h")
    assert [round(v * 3.6, 9) for v in g[0]] == [30, 55, 80, 105, 130]
    g = parse_speed_list("30km/h:60km/h,100km/h:130km/h")
    assert [[round(v * 3.6, 9) for v in x] for x in g] == [[30, 60], [100, 130]]
    assert parse_speed_list("10:20") == [[10.0, 20.0]]  # bare: m/s
    with pytest.raises(InputError, match="did you mean 130km/h"):
        parse_speed_list("30:130")


@pytest.mark.parametrize(("cmd", "hint"), [
    (["compare", "--iso", "C", "--speed", "100", "--duration", "1s"], "did you mean 100km/h"),
    (["simulate", "--system", "quarter-car", "--iso", "C", "--speed", "100", "--duration", "1"],
     "did you mean 100km/h"),
    (["design", "--mass", "400", "--feasibility", "--speeds", "30:130"], "did you mean 130km/h"),
])
def test_every_command_refuses_a_bare_speed_in_kmh(cmd, hint, capsys):
    assert main(cmd) == 2
    assert hint in _err(capsys)


def test_design_prints_the_speeds_it_will_run(capsys, monkeypatch):
    import magspring.studies.design as d

    class _Stop(RuntimeError):
        pass

    def stop(*a, **k):
        raise _Stop("stopped before the search")

    monkeypatch.setattr(d, "optimise_design", stop)
    with pytest.raises(_Stop):
        main(["design", "--mass", "400", "--speeds", "30km/h:130km/h:50km/h"])
    out = capsys.readouterr().out
    assert "speeds: 30 km/h, 80 km/h, 130 km/h" in out


def test_simulate_synthetic_road_needs_no_seed_and_reports_it(capsys):
    """The README's `magspring simulate --system quarter-car --iso C --speed 100km/h` failed: "--seed is required"."""
    args = ["simulate", "--system", "quarter-car", "--iso", "C", "--speed", "100km/h", "--duration", "1", "--json"]
    assert main(args) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["status"] == "ok" and rep["seed"] == 1
    assert main([*args[:-1], "--seed", "1", "--json"]) == 0
    rep1 = json.loads(capsys.readouterr().out)
    assert rep1["mean_load_power_W"] == rep["mean_load_power_W"]  # default seed == seed 1
    assert main([*args[:-1], "--seed", "2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["mean_load_power_W"] != rep["mean_load_power_W"]


def test_simulate_noise_defaults_to_seed_one(capsys):
    args = ["simulate", "--excitation", "noise", "--psd", "9.8e-4g2/Hz", "--band", "200", "--duration", "0.5"]
    assert main(args) == 0
    assert "seed 1" in capsys.readouterr().out


def test_version(capsys):
    from magspring import __version__

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"magspring {__version__}"


def test_simulate_refuses_to_overwrite_its_road_file(tmp_path, capsys):
    from magspring import roads
    from magspring.io.roads import write_profile

    road = tmp_path / "r.csv"
    write_profile(roads.iso8608_profile("C", length=100.0, dx=0.05, seed=1), road)
    before = road.read_bytes()
    code = main(["simulate", "--system", "quarter-car", "--road", str(road), "--speed", "20m/s", "--duration", "1",
                 "--out", str(road)])
    assert code == 2
    line = _err(capsys)
    assert "--out" in line and "overwrite the input" in line
    assert road.read_bytes() == before
    # the same file under another spelling (a relative path with '..') is recognised too
    other = tmp_path / "sub"
    other.mkdir()
    code = main(["simulate", "--system", "quarter-car", "--road", str(road), "--speed", "20m/s", "--duration", "1",
                 "--out", str(other / ".." / "r.csv")])
    assert code == 2 and "overwrite the input" in _err(capsys)
    assert road.read_bytes() == before


def test_simulate_takes_a_bundled_road_by_name(capsys):
    args = ["simulate", "--system", "quarter-car", "--road", "sorel", "--speed", "50km/h", "--duration", "1",
            "--json"]
    assert main(args) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["status"] == "ok" and "seed" not in rep  # a measured road has no seed
    assert main(["simulate", "--system", "quarter-car", "--road", "brisbane-like", "--speed", "50km/h"]) == 2
    assert "IRI table" in _err(capsys)


def test_python_compare_takes_si_speeds_and_refuses_a_bare_kmh_value():
    """compare() used to default to km/h; a bare number is m/s everywhere now, and 100 without a unit is refused."""
    from magspring import roads
    from magspring.studies.compare import compare

    car = __import__("magspring").QuarterCar.from_preset("medium-car")
    prof = roads.iso8608_profile("C", length=120.0, dx=0.05, seed=1)
    with pytest.raises(InputError, match=r"did you mean speed=100, unit='km/h'"):
        compare(car, prof, speed=100, duration=1.0, baselines=())
    a = compare(car, prof, speed=25.0, duration=1.0, baselines=())
    b = compare(car, prof, speed=90.0, unit="km/h", duration=1.0, baselines=())
    assert a.loc["magnetic", "mean_load_power_W"] == b.loc["magnetic", "mean_load_power_W"]  # 25 m/s == 90 km/h


@pytest.mark.parametrize("delay", [0.05, 0.15, 2.5])  # inside main: typer and the commands import for ~0.3 s
def test_ctrl_c_gives_one_line_never_a_traceback(tmp_path, delay):
    """A Ctrl-C while the command starts (typer and the commands importing) or while it computes: one readable line,
    exit 130. The child says when magspring.cli (which imports nothing heavy) is loaded; the signal follows."""
    import os
    import signal
    import subprocess
    import sys
    import time

    study = Path(__file__).resolve().parents[1] / "examples" / "fig5-grid.toml"
    code = ("import sys, magspring.cli as c; print('ready', flush=True); "
            f"sys.exit(c.main(['sweep', {str(study)!r}, '--out', {str(tmp_path / 's')!r}]))")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=tmp_path, env={**os.environ, "MPLBACKEND": "Agg"})
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _out, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the sweep finished before the signal")
    # 130, or killed by SIGINT at interpreter shutdown while worker threads join (-2; a shell shows 130 for both)
    assert proc.returncode in (130, -signal.SIGINT), err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    assert "magspring: error: interrupted" in err


def test_written_files_are_readable_like_any_new_file(tmp_path, capsys):
    """mkstemp creates 0600 files: the atomic writers must give the usual umask mode (0644 under umask 022)."""
    import os
    import stat

    old = os.umask(0o022)
    try:
        csv, png = tmp_path / "r.csv", tmp_path / "r.png"
        assert main(["road", "--iso", "C", "--length", "100m", "--out", str(csv)]) == 0
        assert main(["road", str(csv), "--plot", str(png)]) == 0
    finally:
        os.umask(old)
    capsys.readouterr()
    for f in (csv, png):
        assert stat.S_IMODE(f.stat().st_mode) == 0o644, (f, oct(f.stat().st_mode))


@pytest.mark.parametrize("cmd", [["compare", "--iso", "C", "--speed", "100km/h", "--duration", "1e9"],
                                 ["simulate", "--system", "quarter-car", "--iso", "C", "--speed", "100km/h",
                                  "--duration", "1e9"]])
def test_a_road_run_too_long_names_the_duration(cmd, capsys):
    assert main(cmd) == 2
    line = _err(capsys)
    assert "duration" in line and "1000 km" in line and "dx" not in line
