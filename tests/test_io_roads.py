"""Road readers/writers and bundled road data: formats, units, malformed input, provenance."""

from __future__ import annotations

import hashlib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.io.roads import _brisbane_like_iri
from magspring.roads import (
    BUNDLED_ROADS,
    iri,
    iso8608_profile,
    load_brisbane_like_table,
    load_sorel_profile,
    read_iri_table,
    read_opencrg,
    read_profile,
    write_iri_table,
    write_profile,
)

DATA = resources.files("magspring").joinpath("data", "roads")


def _w(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _profile_text(n=60, dx=0.25, sep=" ", header=None, scale=1.0) -> str:
    x = dx * np.arange(n)
    z = scale * 0.002 * np.sin(x)
    lines = [header] if header else []
    lines += [f"{a:.4f}{sep}{b:.6f}" for a, b in zip(x, z, strict=True)]
    return "\n".join(lines) + "\n"


# ---- bundled data --------------------------------------------------------------------------------------------------


def test_bundled_sorel_profile_is_the_unchanged_file_with_licence():
    f = DATA.joinpath("sorel-iri-profile", "profile_1.txt")
    digest = hashlib.sha256(f.read_bytes()).hexdigest()
    assert digest == "9be4a24c494109a6f00a3f8c245f7c6124208f0ef127bf648ccf2287f441080d"
    lic = DATA.joinpath("sorel-iri-profile", "LICENSE").read_text(encoding="utf-8")
    assert "MIT License" in lic and "Copyright (c) 2023 Michal Šorel, Filip Šroubek" in lic
    prov = DATA.joinpath("sorel-iri-profile", "PROVENANCE.md").read_text(encoding="utf-8")
    assert "michalsorel/iri" in prov and "MIT" in prov
    raw = load_sorel_profile(raw=True)
    assert raw.n == 2177 and raw.start == 478.0 and raw.end == 1022.0
    p = load_sorel_profile()
    assert p.start == 0.0 and p.length == pytest.approx(544.0) and p.dx == pytest.approx(0.25)
    assert abs(p.elevation.mean()) < 1e-9 and p.meta["elevation_offset_m"] == pytest.approx(583.0, abs=1.0)
    assert "MIT" in p.source
    assert iri(p) == pytest.approx(3.335, abs=0.005)  # magspring's value, quoted in PROVENANCE.md


def test_bundled_brisbane_like_table_is_synthetic_with_the_papers_statistics():
    t = load_brisbane_like_table()
    assert "SYNTHETIC" in t.name and t.meta["synthetic"] is True and "SYNTHETIC" in t.source
    prov = DATA.joinpath("brisbane-like", "PROVENANCE.md").read_text(encoding="utf-8")
    assert "SYNTHETIC" in prov and "not the paper's data" in prov
    assert t.n == 100 and np.all(t.lengths == 100.0) and t.is_contiguous
    assert t.mean_iri == pytest.approx(2.79, abs=1e-9)
    top = np.sort(t.iri)[::-1]
    assert top[0] == 19.95 and top[1] == 13.45 and top[2] < 6.0
    for i in (31, 72):  # isolated: ordinary neighbours
        assert t.iri[i - 1] < 6.0 and t.iri[i + 1] < 6.0
    recipe = _brisbane_like_iri()
    np.testing.assert_array_equal(recipe.iri, t.iri)
    np.testing.assert_array_equal(recipe.start, t.start)
    assert set(BUNDLED_ROADS) == {"sorel-profile-1", "brisbane-like"}


# ---- profile reader ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("sep", [" ", ",", ";", "\t"])
def test_read_profile_delimiters_header_and_comments(tmp_path, sep):
    text = "# a comment\n% another\n\n" + _profile_text(sep=sep, header=f"station_m{sep}elevation_m")
    p = read_profile(_w(tmp_path, "p.csv", text))
    assert p.n == 60 and p.dx == pytest.approx(0.25)
    assert p.meta["columns"] == ["station_m", "elevation_m"]
    q = read_profile(_w(tmp_path, "q.txt", _profile_text(sep=sep)))
    np.testing.assert_allclose(q.elevation, p.elevation)


def test_millimetres_are_detected_and_refused_without_a_unit(tmp_path):
    f = _w(tmp_path, "mm.csv", _profile_text(header="x_m,z_mm", sep=","))
    with pytest.raises(InputError, match="elevation_unit='mm'"):
        read_profile(f)
    g = _w(tmp_path, "mm2.txt", _profile_text(scale=1000.0))  # mm values, no header
    with pytest.raises(InputError, match="look like millimetres"):
        read_profile(g)
    p = read_profile(g, elevation_unit="mm")
    assert p.meta["elevation_unit"] == "mm"
    np.testing.assert_allclose(p.elevation, read_profile(_w(tmp_path, "m.txt", _profile_text())).elevation,
                               atol=1e-6)  # both files rounded to 6 decimals
    k = read_profile(_w(tmp_path, "km.txt", _profile_text(dx=0.001)), station_unit="km")
    assert k.dx == pytest.approx(1.0)


def test_read_profile_refuses_malformed_files(tmp_path):
    with pytest.raises(InputError, match="empty"):
        read_profile(_w(tmp_path, "e.csv", ""))
    with pytest.raises(InputError, match="empty"):
        read_profile(_w(tmp_path, "c.csv", "# only a comment\n\n"))
    with pytest.raises(InputError, match="no data rows"):
        read_profile(_w(tmp_path, "h.csv", "station,elevation\n"))
    with pytest.raises(InputError, match="line 3: expected 2 columns, found 3"):
        read_profile(_w(tmp_path, "w.csv", "0,0\n1,0\n2,0,5\n3,0\n"))
    with pytest.raises(InputError, match="expected 2 columns"):
        read_profile(_w(tmp_path, "w3.csv", "0,0,1\n1,0,1\n"))
    with pytest.raises(InputError, match="line 2: elevation is 'abc'"):
        read_profile(_w(tmp_path, "n.csv", "0,0\n1,abc\n2,0\n"))
    with pytest.raises(InputError, match="line 3: elevation is 'nan'"):
        read_profile(_w(tmp_path, "nan.csv", "0,0\n1,0\n2,nan\n"))
    with pytest.raises(InputError, match="line 2: elevation is 'inf'"):
        read_profile(_w(tmp_path, "inf.csv", "0,0\n1,inf\n2,0\n"))
    with pytest.raises(InputError, match="empty, not a number"):
        read_profile(_w(tmp_path, "blank.csv", "0,0\n1,\n2,0\n"))
    with pytest.raises(InputError, match="line 3: station 1 repeats"):
        read_profile(_w(tmp_path, "d.csv", "0,0\n1,0\n1,0\n2,0\n"))
    with pytest.raises(InputError, match=r"line 3: station 0\.5 decreases"):
        read_profile(_w(tmp_path, "m.csv", "0,0\n1,0\n0.5,0\n2,0\n"))
    with pytest.raises(InputError, match="at least 2"):
        read_profile(_w(tmp_path, "one.csv", "0,0\n"))
    with pytest.raises(InputError, match="not found"):
        read_profile(tmp_path / "missing.csv")
    b = tmp_path / "bin.csv"
    b.write_bytes(b"\x00\x01\x02")
    with pytest.raises(InputError, match="binary"):
        read_profile(b)
    with pytest.raises(InputError, match="unknown elevation unit"):
        read_profile(_w(tmp_path, "ok.csv", "0,0\n1,0\n"), elevation_unit="furlong")


def test_columns_selection_for_wide_files(tmp_path):
    text = "u_m,z_left_m,z_centre_m,z_right_m\n" + "".join(f"{0.01 * i:.2f},0.1,{0.001 * i},0.3\n" for i in range(50))
    f = _w(tmp_path, "wide.csv", text)
    with pytest.raises(InputError, match="found 4"):
        read_profile(f)
    p = read_profile(f, columns=("u_m", "z_centre_m"))
    assert p.elevation[-1] == pytest.approx(0.049)
    q = read_profile(f, columns=(0, 3))
    assert q.elevation[0] == pytest.approx(0.3)
    with pytest.raises(InputError, match="not in the header"):
        read_profile(f, columns=("u_m", "nope"))


def test_irregular_file_is_read_as_is_and_resampled_on_request(tmp_path):
    x = np.sort(np.concatenate([np.arange(0, 30, 0.25), [3.1, 7.3]]))
    f = _w(tmp_path, "irr.csv", "".join(f"{a},{0.001 * np.sin(a)}\n" for a in x))
    p = read_profile(f)
    assert p.n == x.size and not p.is_uniform()
    with pytest.raises(InputError, match="resample"):
        iri(p)
    r = read_profile(f, resample=0.25)
    assert r.is_uniform() and r.meta["resampled"]["dx_m"] == 0.25
    assert iri(r) >= 0.0


def test_write_profile_round_trip_is_atomic(tmp_path):
    p = load_sorel_profile()
    out = write_profile(p, tmp_path / "s.csv")
    q = read_profile(out)
    np.testing.assert_allclose(q.elevation, p.elevation, atol=1e-12)
    np.testing.assert_allclose(q.distance, p.distance)
    assert [f.name for f in tmp_path.iterdir()] == ["s.csv"]  # no temporary file left
    with pytest.raises(InputError, match="does not exist"):
        write_profile(p, tmp_path / "no" / "dir.csv")


# ---- IRI tables ----------------------------------------------------------------------------------------------------


def test_read_iri_table_common_layouts(tmp_path):
    a = read_iri_table(_w(tmp_path, "a.csv", "start_m,end_m,iri_m_per_km\n0,100,2.5\n100,200,3.0\n"))
    assert a.rows() == [{"start_m": 0.0, "end_m": 100.0, "iri_m_per_km": 2.5},
                        {"start_m": 100.0, "end_m": 200.0, "iri_m_per_km": 3.0}]
    b = read_iri_table(_w(tmp_path, "b.csv", "Road;From_km;To_km;MRI\nX;0.0;0.1;2\nX;0.1;0.2;4\n"))
    np.testing.assert_allclose(b.end, [100.0, 200.0])
    assert b.meta["distance_unit"] == "km"
    c = read_iri_table(_w(tmp_path, "c.csv", "start,end,IRI_LEFT_WHEEL_PATH,IRI_RIGHT_WHEEL_PATH\n0,152.4,1.0,1.2\n"))
    assert c.iri[0] == pytest.approx(1.1) and "mean" in c.meta["iri_from"]
    d = read_iri_table(_w(tmp_path, "d.txt", "0 100 2\n100 200 3\n"))
    assert d.n == 2
    e = read_iri_table(_w(tmp_path, "e.csv", "a,b,c\n0,528,63.36\n"), columns={"start": "a", "end": "b", "iri": 2},
                       iri_unit="in/mi")
    assert e.iri[0] == pytest.approx(1.0, rel=1e-6)
    t = load_brisbane_like_table()
    back = read_iri_table(write_iri_table(t, tmp_path / "t.csv"))
    np.testing.assert_allclose(back.iri, t.iri)


def test_read_iri_table_refuses_malformed_files(tmp_path):
    with pytest.raises(InputError, match="cannot find the iri"):
        read_iri_table(_w(tmp_path, "a.csv", "start,end,rough\n0,100,2\n"))
    with pytest.raises(InputError, match="line 3: end 100 is not after start 100"):
        read_iri_table(_w(tmp_path, "b.csv", "start,end,iri\n0,100,2\n100,100,2\n"))
    with pytest.raises(InputError, match="line 2: IRI -2 is negative"):
        read_iri_table(_w(tmp_path, "c.csv", "start,end,iri\n0,100,-2\n"))
    with pytest.raises(InputError, match="overlap"):
        read_iri_table(_w(tmp_path, "d.csv", "start,end,iri\n0,100,2\n50,150,2\n"))
    with pytest.raises(InputError, match="expected 3 columns"):
        read_iri_table(_w(tmp_path, "e.csv", "start,end,iri\n0,100,2\n100,200\n"))
    with pytest.raises(InputError, match="no header and 2 columns"):
        read_iri_table(_w(tmp_path, "f.csv", "0,100\n"))
    with pytest.raises(InputError, match="unknown iri_unit"):
        read_iri_table(_w(tmp_path, "g.csv", "start,end,iri\n0,100,2\n"), iri_unit="m/m")
    with pytest.raises(InputError, match="empty"):
        read_iri_table(_w(tmp_path, "h.csv", "\n"))
    with pytest.raises(InputError, match="line 2: IRI is 'NaN'"):
        read_iri_table(_w(tmp_path, "i.csv", "start,end,iri\n0,100,NaN\n"))


# ---- OpenCRG -------------------------------------------------------------------------------------------------------


def test_read_opencrg_one_wheel_track(tmp_path):
    pytest.importorskip("pyopencrg")
    from pyopencrg.generate import from_longitudinal_profile

    u = np.arange(0.0, 20.0001, 0.05)
    z = 0.01 * np.sin(2 * np.pi * u / 3.0)
    from_longitudinal_profile(u, z, width=1.0, v_inc=0.5).save(str(tmp_path / "t.crg"))
    p = read_opencrg(tmp_path / "t.crg", v=0.25)
    assert p.meta["format"] == "OpenCRG" and p.meta["v_m"] == 0.25
    assert p.dx == pytest.approx(0.05)
    np.testing.assert_allclose(p.elevation, np.interp(p.distance, u, z), atol=1e-6)
    with pytest.raises(InputError, match="lateral range"):
        read_opencrg(tmp_path / "t.crg", v=5.0)
    with pytest.raises(InputError, match="not found"):
        read_opencrg(tmp_path / "none.crg")


@pytest.mark.parametrize(("iso", "dx", "step_mm"), [("A", 0.05, 1.0), ("A", 0.1, 1.0), ("B", 0.025, 1.0),
                                                    ("C", 0.01, 0.1)])
def test_millimetres_rounded_to_the_recorder_step_are_refused(tmp_path, iso, dx, step_mm):
    # whole-millimetre (or 0.1 mm) records at fine spacing: most sample-to-sample differences are 0, so the slope
    # test looks over a ~1 m baseline; read as metres this would be a road 1000x too rough
    prof = iso8608_profile(iso, length=200.0, dx=dx, seed=4)
    mm = np.round(prof.elevation * 1e3 / step_mm) * step_mm
    f = tmp_path / "mm.txt"
    f.write_text("".join(f"{x:.4f} {z:g}\n" for x, z in zip(prof.distance, mm, strict=True)))
    with pytest.raises(InputError, match="look like millimetres"):
        read_profile(f)
    p = read_profile(f, elevation_unit="mm")
    assert np.max(np.abs(p.elevation - prof.elevation)) <= 0.5e-3 * step_mm + 1e-12
    # the same road in metres, with a steep 20 % grade, is read without complaint
    g = tmp_path / "m.txt"
    g.write_text("".join(f"{x:.4f} {z + 0.2 * x:.6f}\n" for x, z in zip(prof.distance, prof.elevation, strict=True)))
    assert read_profile(g).n == prof.n


@pytest.mark.parametrize(("header", "scale"), [("Start (m),End (m),IRI (m/km)", 1.0),
                                               ("Start Chainage (km),End Chainage (km),IRI", 1e-3),
                                               ("start [m];end [m];IRI [m/km]", 1.0)])
def test_read_iri_table_headers_with_bracketed_units_and_spaces(tmp_path, header, scale):
    sep = ";" if ";" in header else ","
    rows = [(0.0, 100.0, 2.5), (100.0, 200.0, 3.1)]
    f = tmp_path / "t.csv"
    f.write_text(header + "\n" + "".join(f"{a * scale:g}{sep}{b * scale:g}{sep}{i:g}\n" for a, b, i in rows))
    t = read_iri_table(f)
    np.testing.assert_allclose(t.start, [0.0, 100.0])
    np.testing.assert_allclose(t.end, [100.0, 200.0])
    np.testing.assert_allclose(t.iri, [2.5, 3.1])
