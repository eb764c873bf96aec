"""Regression tests for road input handling (issue 14): IRI units, capped quotes, text encodings, at_speed
coverage, OpenCRG offsets, bundled roads by name, output over input, default seeds."""

from __future__ import annotations

import json
import os
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import magspring as ms
from magspring._text import quote
from magspring.cli import main
from magspring.errors import InputError
from magspring.io.roads import IRI_UNITS, bundled_roads, resolve_road, road_file_kind
from magspring.roads import (
    IriTable,
    iri,
    iso8608_profile,
    load_brisbane_like_table,
    profile_from_iri,
    read_iri_table,
    read_opencrg,
    read_profile,
)

DATA = Path(str(resources.files("magspring").joinpath("data", "roads")))
SOREL = DATA / "sorel-iri-profile" / "profile_1.txt"
BRISBANE = DATA / "brisbane-like" / "brisbane_like_iri.csv"


def _profile_text(n: int = 80, dx: float = 0.25) -> str:
    x = dx * np.arange(n)
    return "".join(f"{a:.4f},{0.002 * np.sin(a):.6f}\n" for a in x)


def _inmi_table(header: str = "start_m,end_m,iri") -> str:
    vals = [95.0, 120.0, 152.0, 101.0, 133.0]
    rows = [f"{100 * i},{100 * (i + 1)},{v}" for i, v in enumerate(vals)]
    return header + "\n" + "\n".join(rows) + "\n"


# ---- 1. IRI units ----------------------------------------------------------------------------------------------------


def test_in_per_mile_factor():
    assert IRI_UNITS["in/mi"] == pytest.approx(0.0254 / 1.609344, rel=1e-15)
    assert IRI_UNITS["in/mi"] == pytest.approx(0.015783, abs=5e-7)
    assert 1.0 / IRI_UNITS["in/mi"] == pytest.approx(63.36)


def test_iri_values_impossible_in_m_per_km_are_refused_with_the_fix(tmp_path):
    f = tmp_path / "inmi.csv"
    f.write_text(_inmi_table())
    with pytest.raises(InputError, match="--iri-unit in/mi") as exc:
        read_iri_table(f)
    assert "iri_unit='in/mi'" in str(exc.value) and "median 120" in str(exc.value)
    t = read_iri_table(f, iri_unit="in/mi")
    np.testing.assert_allclose(t.iri, np.array([95.0, 120.0, 152.0, 101.0, 133.0]) * 0.0254 / 1.609344)
    assert t.iri.max() == pytest.approx(2.399, abs=1e-3)
    assert t.meta["iri_unit"] == "in/mi"
    # an explicit m/km is the user's call
    assert read_iri_table(f, iri_unit="m/km").iri.max() == 152.0
    # plausible m/km values pass without a unit and are recorded as assumed
    ok = read_iri_table(BRISBANE)
    assert ok.meta["iri_unit"] == "m/km (assumed)" and ok.mean_iri == pytest.approx(2.79)


def test_iri_header_unit_needs_confirmation(tmp_path):
    f = tmp_path / "hdr.csv"
    f.write_text("start_m,end_m,IRI (in/mi)\n0,100,60\n100,200,70\n")  # plausible numbers, but the header says in/mi
    with pytest.raises(InputError, match="iri_unit='in/mi'"):
        read_iri_table(f)
    t = read_iri_table(f, iri_unit="in/mi")
    assert t.iri[0] == pytest.approx(60 * 0.015783, rel=1e-4)


def test_unknown_iri_unit_is_refused(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("start_m,end_m,iri\n0,100,2\n")
    with pytest.raises(InputError, match=r"unknown iri_unit 'furlong'.*in/mi"):
        read_iri_table(f, iri_unit="furlong")
    assert read_iri_table(f, iri_unit="mm/m").iri[0] == 2.0


def test_cli_road_iri_unit(tmp_path, capsys):
    f = tmp_path / "inmi.csv"
    f.write_text(_inmi_table())
    assert main(["road", str(f)]) == 2
    err = capsys.readouterr().err
    assert "--iri-unit in/mi" in err and err.count("\n") == 1
    assert main(["road", str(f), "--iri-unit", "in/mi", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["kind"] == "iri_table"
    assert rep["mean_iri_m_per_km"] == pytest.approx(120.2 * 0.0254 / 1.609344)
    assert rep["meta"]["iri_unit"] == "in/mi"


# ---- 2. capped quotes ------------------------------------------------------------------------------------------------


def test_quote_truncates_with_ellipsis_and_length():
    assert quote("abc") == "'abc'"
    assert quote("x" * 80) == repr("x" * 80)
    q = quote("y" * 1_000_000, limit=10)
    assert q == "'yyyyyyyyyy...' (1000000 characters)"
    assert quote(b"\x00" * 100, limit=2) == "b'\\x00\\x00...' (100 bytes)"
    assert quote(12345, limit=3) == "'123...' (5 characters)"
    for bad in (0, -1, 2.5, True):
        with pytest.raises(InputError, match="limit"):
            quote("abc", limit=bad)


def test_error_about_a_huge_line_is_short(tmp_path):
    n = 300_000
    f = tmp_path / "wide.csv"
    f.write_text("0,0\n" + ",".join(["1"] * n) + "\n")
    with pytest.raises(InputError, match=f"found {n}") as exc:
        read_profile(f)
    msg = str(exc.value)
    assert len(msg) < 1500 and "..." in msg and "characters)" in msg


def test_error_about_a_huge_token_or_header_is_short(tmp_path):
    big = "z" * 2_000_000
    f = tmp_path / "tok.csv"
    f.write_text(f"0,0\n1,{big}\n")
    with pytest.raises(InputError, match="not a number") as exc:
        read_profile(f)
    assert len(str(exc.value)) < 1000 and "(2000000 characters)" in str(exc.value)
    g = tmp_path / "hdr.csv"
    g.write_text(f"start,end,{big}\n0,100,2\n")
    with pytest.raises(InputError, match="cannot find the iri column") as exc:
        read_iri_table(g)
    assert len(str(exc.value)) < 1000
    with pytest.raises(InputError, match="not in the header") as exc:
        read_profile(g, columns=("start", "elevation"))
    assert len(str(exc.value)) < 1000


# ---- 3. encodings ----------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("codec,bom", [("utf-16", b""), ("utf-16-be", b"\xfe\xff"), ("utf-16-le", b"\xff\xfe"),
                                       ("utf-8", b"\xef\xbb\xbf"), ("utf-32", b""), ("utf-16-le", b"")])
def test_utf16_and_bom_text_is_read(tmp_path, codec, bom):
    text = "# profile, Šorel-style comment\ndistance_m,elevation_m\n" + _profile_text()
    f = tmp_path / "p.csv"
    f.write_bytes(bom + text.encode(codec))
    ref = tmp_path / "ref.csv"
    ref.write_text(text, encoding="utf-8")
    p, r = read_profile(f), read_profile(ref)
    np.testing.assert_array_equal(p.elevation, r.elevation)
    np.testing.assert_array_equal(p.distance, r.distance)
    assert p.meta["encoding"].startswith("utf-")


def test_utf16_iri_table_is_read(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("start_m,end_m,iri_m_per_km\n0,100,2.5\n100,200,3.5\n", encoding="utf-16")
    assert read_iri_table(f).mean_iri == pytest.approx(3.0)
    assert road_file_kind(f) == "iri_table"


def test_undecodable_text_names_the_encoding_tried(tmp_path):
    f = tmp_path / "bad16.csv"
    f.write_bytes(b"\xff\xfe" + "0,1\n1,2\n".encode("utf-16-le") + b"\x00")  # odd byte count: truncated UTF-16
    with pytest.raises(InputError, match="cannot be decoded as utf-16-le") as exc:
        read_profile(f)
    assert "byte-order mark" in str(exc.value)
    g = tmp_path / "latin.csv"
    g.write_bytes("# caf\u00e9\n0,0\n1,0.001\n".encode("latin-1"))
    with pytest.raises(InputError, match="cannot be decoded as utf-8"):
        read_profile(g, encoding="utf-8")
    assert read_profile(g).meta["encoding"].startswith("latin-1")
    with pytest.raises(InputError, match="unknown encoding 'klingon'"):
        read_profile(g, encoding="klingon")
    h = tmp_path / "bin.csv"
    h.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x01\x02")
    with pytest.raises(InputError, match="binary"):
        read_profile(h)


# ---- 4. at_speed covers the requested duration -------------------------------------------------------------------


@pytest.fixture(scope="module")
def road_c():
    return iso8608_profile("C", length=150.0, dx=0.05, seed=3)


@pytest.mark.parametrize("duration", [0.5, 1.3, 2.0, 3.0])
@pytest.mark.parametrize("speed,unit", [(10.0, "km/h"), (47.0, "km/h"), (25.0, "m/s")])
def test_at_speed_record_covers_the_duration(road_c, duration, speed, unit):
    sig = road_c.at_speed(speed, unit=unit, duration=duration)
    assert sig.duration >= duration * (1 - 1e-12)
    assert sig.duration < duration + sig.dt * (1 + 1e-9)  # rounded up by less than one step


@pytest.mark.parametrize("duration,speed", [(0.5, 10.0), (1.3, 47.0), (2.0, 90.0), (3.0, 33.0)])
def test_road_made_for_d_seconds_serves_a_d_second_run(road_c, duration, speed):
    model = ms.QuarterCar.from_preset("medium-car")
    sig = road_c.at_speed(speed, unit="km/h", duration=duration)
    res = ms.simulate(model, sig, duration)
    assert res.status == "ok"


def test_at_speed_duration_exactly_the_road_length_and_speed_profiles():
    p = iso8608_profile("B", length=20.0, dx=0.05, seed=2)
    v = 12.0
    d = p.length / v  # the whole road, exactly
    sig = p.at_speed(v, duration=d)
    assert sig.duration >= d * (1 - 1e-12)
    assert np.all(np.isfinite(sig.displacement))
    sp = ms.roads.SpeedProfile(at=[0.0, 1.0], speed=[10.0, 14.0], basis="time")
    for dur in (0.7, 1.1):
        assert p.at_speed(sp, duration=dur).duration >= dur * (1 - 1e-12)
    spd = ms.roads.SpeedProfile(at=[0.0, 10.0], speed=[10.0, 14.0], basis="distance")
    assert p.at_speed(spd, duration=0.9).duration >= 0.9 * (1 - 1e-12)
    # without a duration the drive still ends on the road
    full = p.at_speed(v)
    assert full.meta["distance_driven_m"] <= p.length + 1e-9


# ---- 5. OpenCRG lateral offset ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("v", ["left", "0.5", None, True, [0.0]])
def test_read_opencrg_refuses_a_non_numeric_offset(tmp_path, v):
    with pytest.raises(InputError, match="lateral offset") as exc:
        read_opencrg(tmp_path / "missing.crg", v=v)
    assert "v=0.0" in str(exc.value) and "v=-0.8" in str(exc.value) and "metres" in str(exc.value)
    if v == "left":
        assert "'left'" in str(exc.value)


def test_read_opencrg_refuses_a_non_finite_offset(tmp_path):
    with pytest.raises(InputError, match="finite lateral offset"):
        read_opencrg(tmp_path / "missing.crg", v=float("nan"))


# ---- 6. bundled roads by name ----------------------------------------------------------------------------------------


def test_bundled_roads_lists_every_data_folder():
    roads = bundled_roads()
    assert {"sorel", "brisbane-like"} <= set(roads)
    folders = {d.name for d in DATA.iterdir() if d.is_dir()}
    assert {r.path.parent.name for r in roads.values()} == folders
    for name, (path, desc) in roads.items():
        assert path.is_file() and desc, name
    assert roads["sorel"].path == SOREL and roads["brisbane-like"].path == BRISBANE
    assert "SYNTHETIC" in roads["brisbane-like"].description


@pytest.mark.parametrize("name", ["sorel", "SOREL", "sorel-iri-profile", "sorel-profile-1"])
def test_resolve_road_by_name(name):
    assert resolve_road(name) == SOREL


def test_resolve_road_keeps_existing_paths_and_lists_names_otherwise(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("sorel").write_text(_profile_text())  # a local file wins over the bundled name
    assert resolve_road("sorel") == Path("sorel")
    f = tmp_path / "x.csv"
    f.write_text(_profile_text())
    assert resolve_road(f) == f and resolve_road(str(f)) == f
    assert resolve_road("brisbane-like") == BRISBANE
    with pytest.raises(InputError, match=r"file not found: 'nowhere\.csv'") as exc:
        resolve_road("nowhere.csv")
    assert "sorel" in str(exc.value) and "brisbane-like" in str(exc.value)
    with pytest.raises(InputError, match="bundled road name"):
        resolve_road(3)  # type: ignore[arg-type]


def test_cli_road_accepts_bundled_names(capsys):
    assert main(["road", "sorel", "--json"]) == 0
    by_name = json.loads(capsys.readouterr().out)
    assert main(["road", str(SOREL), "--json"]) == 0
    by_path = json.loads(capsys.readouterr().out)
    assert by_name == by_path
    assert by_name["iri_m_per_km"] == pytest.approx(iri(read_profile(SOREL)))
    assert main(["road", "brisbane-like", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["kind"] == "iri_table" and rep["n_segments"] == 100
    assert rep["mean_iri_m_per_km"] == pytest.approx(load_brisbane_like_table().mean_iri)
    assert main(["road", "brisbane-like"]) == 0
    assert "mean IRI (length-weighted)" in capsys.readouterr().out


# ---- 7. output over input --------------------------------------------------------------------------------------------


def test_cli_road_refuses_to_overwrite_its_input(tmp_path, capsys, monkeypatch):
    f = tmp_path / "p.csv"
    f.write_text(_profile_text())
    before = f.read_bytes()
    monkeypatch.chdir(tmp_path)
    sub = tmp_path / "sub"
    sub.mkdir()
    link = tmp_path / "hard.csv"
    os.link(f, link)
    for out in (str(f), "p.csv", "./sub/../p.csv", str(link)):
        assert main(["road", str(f), "--out", out]) == 2, out
        err = capsys.readouterr().err
        assert "overwrite the input" in err and err.count("\n") == 1
        assert f.read_bytes() == before
    # a bundled road is protected too
    assert main(["road", "sorel", "--out", str(SOREL)]) == 2
    assert "overwrite" in capsys.readouterr().err
    # another output path still works
    assert main(["road", str(f), "--out", str(tmp_path / "copy.csv"), "--json"]) == 0
    assert f.read_bytes() == before and (tmp_path / "copy.csv").is_file()


# ---- 8. default seeds ------------------------------------------------------------------------------------------------


def test_synthetic_roads_default_to_seed_1():
    a = iso8608_profile("C", length=100.0, dx=0.1)
    b = iso8608_profile("C", length=100.0, dx=0.1, seed=1)
    np.testing.assert_array_equal(a.elevation, b.elevation)
    assert a.meta["seed"] == 1
    t = IriTable(start=[0.0, 100.0], end=[100.0, 200.0], iri=[2.0, 3.0])
    p = profile_from_iri(t)
    q = profile_from_iri(t, seed=1)
    np.testing.assert_array_equal(p.elevation, q.elevation)
    assert p.meta["seed"] == 1


def test_cli_synthesis_defaults_to_seed_1_and_prints_it(tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert main(["road", "--iso", "C", "--length", "200m", "--out", str(out), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["seed"] == 1 and rep["meta"]["seed"] == 1
    assert "# seed: 1" in out.read_text()
    ref = iso8608_profile("C", length=200.0, dx=0.05, seed=1)
    np.testing.assert_allclose(read_profile(out).elevation, ref.elevation, rtol=1e-8, atol=1e-15)
    assert main(["road", "--iso", "C", "--length", "200m"]) == 0
    text = capsys.readouterr().out
    assert "seed" in text and "1 (default)" in text
    assert main(["road", "--iso", "C", "--length", "200m", "--seed", "7", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["seed"] == 7


def test_sizes_in_messages_use_the_largest_unit_reached():
    from magspring._text import fmt_bytes

    assert [fmt_bytes(n) for n in (12.0, 1e6, 2.5e9, 4e9, 1.2e13)] == ["12 bytes", "1 MB", "2.5 GB", "4 GB", "12 TB"]
