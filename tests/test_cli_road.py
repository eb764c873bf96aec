"""``magspring road`` through the real entry point."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest

from magspring.cli import main
from magspring.roads import iri, iri_segments, load_sorel_profile, read_profile

SOREL = str(resources.files("magspring").joinpath("data", "roads", "sorel-iri-profile", "profile_1.txt"))


def _json(capsys) -> dict:
    out = capsys.readouterr().out
    return json.loads(out)


def test_road_json_matches_the_api(capsys):
    assert main(["road", SOREL, "--json"]) == 0
    rep = _json(capsys)
    prof = read_profile(SOREL)
    assert rep["iri_m_per_km"] == pytest.approx(iri(prof), rel=1e-12)
    assert rep["iri_m_per_km"] == pytest.approx(iri(load_sorel_profile()), rel=1e-9)
    assert rep["length_m"] == pytest.approx(544.0) and rep["dx_m"] == pytest.approx(0.25)
    assert rep["n_points"] == 2177
    segs = iri_segments(prof, 100.0).rows()
    assert len(rep["segments"]) == len(segs) == 6
    for got, want in zip(rep["segments"], segs, strict=True):
        assert got == pytest.approx(want)
    assert set(rep["segments"][0]) == {"start_m", "end_m", "iri_m_per_km"}
    assert rep["iso8608"]["class"] in "ABCDEFGH"
    assert rep["road_types"] == ["New pavements", "Old pavements"]


def test_road_table_output_and_segment_option(capsys):
    assert main(["road", SOREL, "--segment", "0.2km", "--convention", "restarted"]) == 0
    out = capsys.readouterr().out
    assert "IRI (ASTM E1926)" in out and "ISO 8608 estimate" in out and "paper Table 2" in out
    assert "IRI per 200 m segment (restarted)" in out


def test_road_synthesis_writes_a_readable_profile(tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert main(["road", "--iso", "C", "--length", "1km", "--seed", "1", "--out", str(out), "--json"]) == 0
    rep = _json(capsys)
    prof = read_profile(out)
    assert prof.length == pytest.approx(1000.0)
    assert rep["out"] == str(out)
    assert rep["iri_m_per_km"] == pytest.approx(8.69, rel=0.05)  # C sqrt(256e-6)
    assert rep["iso8608"]["class"] == "C"
    assert rep["iri_m_per_km"] == pytest.approx(iri(prof), rel=1e-6)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.csv"]


def test_road_plot_is_written(tmp_path, capsys):
    png = tmp_path / "road.png"
    assert main(["road", SOREL, "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["road.png"]


@pytest.mark.parametrize(
    "args,msg",
    [
        (["road"], "give a profile FILE"),
        (["road", "/nonexistent/x.csv"], "file not found"),
        (["road", "--iso", "C"], "--length"),
        (["road", "--iso", "C", "--length", "1km", "--unit", "mm"], "synthesis"),
        (["road", SOREL, "--iso", "C"], "not both"),
        (["road", "--iso", "Q", "--length", "100m", "--seed", "1"], "A-H"),
        (["road", SOREL, "--segment", "-5m"], "segment_length"),
        (["road", SOREL, "--plot", "x.jpg"], ".png"),
        (["road", SOREL, "--seed", "3"], "synthesis"),
    ],
)
def test_road_errors_are_one_line_and_nonzero(args, msg, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("magspring: error:") and msg in err and err.count("\n") == 1


def test_road_mm_file_needs_unit(tmp_path, capsys):
    x = 0.25 * np.arange(200)
    f = tmp_path / "mm.csv"
    f.write_text("".join(f"{a},{3 * np.sin(a)}\n" for a in x))
    assert main(["road", str(f)]) == 2
    assert "--unit mm" in capsys.readouterr().err
    assert main(["road", str(f), "--unit", "mm", "--json"]) == 0
    assert _json(capsys)["meta"]["elevation_unit"] == "mm"


def test_a_failing_synthesis_writes_no_file(tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert main(["road", "--iso", "C", "--length", "5m", "--seed", "1", "--out", str(out)]) != 0
    assert "at least 11 m" in capsys.readouterr().err
    assert not out.exists()
