"""The reproduction report (magspring.report) on small synthetic datasets that follow the studies' schema.

:func:`synthetic_datasets` fabricates one dataset per study of :mod:`magspring.studies.paper` with the schema's
dimensions, variables, units and attributes (numbers are made up, small and deterministic), so the report can be
tested without running any simulation. tests/test_reproduce.py and tests/test_report_browser.py import it.
"""

from __future__ import annotations

import base64
import html
import io
import json
import re
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from magspring.report import build as B
from magspring.report import document as D
from magspring.report import figures as F
from magspring.report import paper_values as PV
from magspring.report import tables as T
from magspring.report.explain import findings
from magspring.report.numbers import VERDICTS, fmt_power, road_class_label
from magspring.studies.forensics import PAPER_SECTION32, PAPER_TABLE3

G = 9.80665
MODELS = ["paper", "physical"]


def _attrs(study: str, title: str, ref: str, choices: dict | None = None, **extra) -> dict:
    return {"study": study, "title": title, "paper_ref": ref,
            "choices": json.dumps(choices or {"model": "synthetic test data"}), "magspring_version": "0.1.0",
            **extra}


def _v(dims, data, units: str, long_name: str):
    return (dims, np.asarray(data), {"units": units, "long_name": long_name})


def synthetic_datasets(seed: int = 0) -> dict[str, xr.Dataset]:
    """One small dataset per study, following the schema of magspring.studies.paper (made-up numbers).

    Parameters
    ----------
    seed : int, optional
        Seed of the random parts [-].

    Returns
    -------
    dict of str to xarray.Dataset
    """
    rng = np.random.default_rng(seed)
    out: dict[str, xr.Dataset] = {}

    # fig3 -------------------------------------------------------------------------------------------------------
    x = np.linspace(-0.9, 0.9, 37)
    force = np.stack([x, x + 0.5 * x * np.abs(x), x + x**3, x / (1 - x**2) ** 1.5])
    out["fig3"] = xr.Dataset(
        {"force": _v(("spring", "x"), force, "-", "normalised restoring force")},
        coords={"spring": ["linear", "second_order", "duffing", "magnetic"],
                "x": ("x", x, {"units": "-", "long_name": "normalised displacement"})},
        attrs=_attrs("fig3", "Restoring force of the spring types", "Fig. 3, section 2.1"))

    # fig5 -------------------------------------------------------------------------------------------------------
    f = np.geomspace(0.1, 10.0, 5)
    a = np.geomspace(0.1, 100.0, 4)
    ff, aa = np.meshgrid(f, a, indexing="ij")
    acc = np.stack([0.01 * aa * ff**0.3, 0.02 * aa * ff**0.2])
    aw = np.stack([0.012 * aa, 0.015 * aa * ff**0.1])
    rec = np.stack([800.0 + 0 * aa, 0.5 * aa**2 / ff])
    ele = np.stack([rec[0] / 0.1125, rec[1] / 0.1125])
    status = np.full(acc.shape, "ok", dtype=object)
    status[1, -1, -1] = "contact"
    acc[1, -1, -1] = np.nan
    out["fig5"] = xr.Dataset(
        {"mean_abs_relative_acceleration": _v(("model", "frequency", "amplitude"), acc, "m/s^2",
                                              "mean |relative acceleration|"),
         "a_w": _v(("model", "frequency", "amplitude"), aw, "m/s^2", "ISO 2631-1 weighted body acceleration"),
         "recoverable_power": _v(("model", "frequency", "amplitude"), rec, "W", "recoverable power"),
         "electrical_power": _v(("model", "frequency", "amplitude"), ele, "W", "electrical power"),
         "status": (("model", "frequency", "amplitude"), status.astype(str))},
        coords={"model": MODELS, "frequency": ("frequency", f, {"units": "Hz"}),
                "amplitude": ("amplitude", a, {"units": "m/s^2"})},
        attrs=_attrs("fig5", "Sinusoidal excitation: comfort and recoverable power", "Fig. 5, section 3.2",
                     comfort_threshold_m_s2=0.315))

    # fig6 -------------------------------------------------------------------------------------------------------
    t = np.linspace(0.0, 1.0, 401)
    exc = 10.0 * np.cos(2 * np.pi * 10 * t)
    out["fig6"] = xr.Dataset(
        {"excitation": _v(("model", "time"), np.stack([exc, exc]), "m/s^2", "base acceleration"),
         "gap": _v(("model", "time"), np.stack([0.02 + 1e-3 * np.sin(20 * np.pi * t)] * 2), "m", "gap"),
         "relative_acceleration": _v(("model", "time"), np.stack([0.3 * exc, 0.2 * exc]), "m/s^2",
                                     "relative acceleration"),
         "recoverable_power": _v(("model", "time"), np.stack([-50 * exc * np.sin(20 * np.pi * t),
                                                              2.0 + np.sin(20 * np.pi * t) ** 2]), "W",
                                 "recoverable power"),
         "electrical_power": _v(("model", "time"), np.stack([np.full(t.size, 800.0), 20 + 5 * exc**2]), "W",
                                "electrical power")},
        coords={"model": MODELS, "time": ("time", t, {"units": "s"})},
        attrs=_attrs("fig6", "Time response to a 10 m/s^2, 10 Hz sinusoid", "Fig. 6, section 3.2",
                     frequency_Hz=10.0, amplitude_m_s2=10.0))

    # fig7 -------------------------------------------------------------------------------------------------------
    tz = np.linspace(0.0, 0.5, 501)
    tb = np.arange(0.0, 500.0, 5.0)
    noise = rng.normal(0, 9.0, (2, tz.size))
    env = np.abs(rng.normal(0, 30.0, (2, tb.size)))
    pw_env = np.abs(rng.normal(0, 1e3, (2, tb.size)))
    out["fig7"] = xr.Dataset(
        {"excitation": _v(("model", "time"), noise, "m/s^2", "base acceleration"),
         "relative_acceleration": _v(("model", "time"), 0.1 * noise, "m/s^2", "relative acceleration"),
         "recoverable_power": _v(("model", "time"), np.abs(noise) * 10, "W", "recoverable power"),
         "electrical_power": _v(("model", "time"), np.abs(noise) * 80, "W", "electrical power"),
         "excitation_min": _v(("model", "time_bin"), -env, "m/s^2", "min base acceleration per bin"),
         "excitation_max": _v(("model", "time_bin"), env, "m/s^2", "max base acceleration per bin"),
         "recoverable_power_min": _v(("model", "time_bin"), -pw_env, "W", "min recoverable power per bin"),
         "recoverable_power_max": _v(("model", "time_bin"), pw_env, "W", "max recoverable power per bin"),
         "mean_recoverable_power": _v("model", [812.5, 1.06], "W", "mean recoverable power"),
         "peak_recoverable_power": _v("model", [4.2e3, 35.0], "W", "peak recoverable power"),
         "mean_electrical_power": _v("model", [7222.0, 9.4], "W", "mean electrical power"),
         "peak_electrical_power": _v("model", [3.7e4, 311.0], "W", "peak electrical power")},
        coords={"model": MODELS, "time": ("time", tz, {"units": "s"}),
                "time_bin": ("time_bin", tb, {"units": "s", "long_name": "start of the 5 s bin"})},
        attrs=_attrs("fig7", "Band-limited white noise", "Fig. 7, section 3.2",
                     white_noise_bound_W=400 * PAPER_SECTION32["psd_g2_per_Hz"] * G**2 / 4,
                     psd_g2_per_Hz=9.8e-4, band_Hz=2000.0, duration_s=500.0))

    # fig8 -------------------------------------------------------------------------------------------------------
    n = 50
    iri = np.clip(rng.normal(2.4, 0.6, n), 0.8, None)
    iri[12], iri[33] = 19.95, 13.45
    start = np.arange(n) * 100.0
    out["fig8"] = xr.Dataset(
        {"start": _v("segment", start, "m", "segment start"), "end": _v("segment", start + 100.0, "m",
                                                                         "segment end"),
         "iri": _v("segment", iri, "m/km", "International Roughness Index")},
        coords={"segment": np.arange(n)},
        attrs=_attrs("fig8", "IRI of the road", "Fig. 8, section 3.3", mean_iri_m_per_km=float(iri.mean()),
                     synthetic=1))

    # fig9 -------------------------------------------------------------------------------------------------------
    sp = np.array([1.0, 10, 30, 50, 80, 100, 130])
    out["fig9"] = xr.Dataset(
        {"hit_frequency": _v(("definition", "speed"), np.stack([sp / 3.6 * 0.277, sp / 3.6 * 0.2]), "Hz",
                             "feature hit frequency")},
        coords={"definition": ["upcrossings", "peaks"], "speed": ("speed", sp, {"units": "km/h"})},
        attrs=_attrs("fig9", "Frequency of hitting a road feature", "Fig. 9, section 3.3"))

    # fig10 ------------------------------------------------------------------------------------------------------
    t10 = np.linspace(0.0, 60.0, 3001)
    e10 = rng.normal(0, 1.0, t10.size)
    e10[1500] = 40.0
    rel = np.stack([0.003 * e10, 0.01 * e10])
    body = np.stack([0.004 * e10, 0.05 * e10])
    p10 = np.stack([1e4 * (1 + np.abs(e10)), 30 * e10**2])
    out["fig10"] = xr.Dataset(
        {"excitation": _v(("model", "time"), np.stack([e10, e10]), "m/s^2", "base acceleration"),
         "relative_acceleration": _v(("model", "time"), rel, "m/s^2", "relative acceleration"),
         "body_acceleration": _v(("model", "time"), body, "m/s^2", "absolute body acceleration"),
         "power": _v(("model", "time"), p10, "W", "power")},
        coords={"model": MODELS, "time": ("time", t10, {"units": "s"})},
        attrs=_attrs("fig10", "The road at 50 km/h in the time domain", "Figs. 10 and 11, section 3.3",
                     speed_kmh=50.0, zoom_s=[28.0, 32.0],
                     paper_mean_abs_relative_acceleration_m_s2=float(np.mean(np.abs(rel[0]))),
                     physical_a_w_m_s2=0.04, paper_mean_recoverable_power_W=float(p10[0].mean()),
                     physical_mean_load_power_W=float(p10[1].mean())))

    # table3 -----------------------------------------------------------------------------------------------------
    from magspring.metrics.bound import propulsion_power, road_bound

    v = np.array(list(PAPER_TABLE3), dtype=float)
    pa = np.array([PAPER_TABLE3[s][0] for s in PAPER_TABLE3])
    pp = np.array([PAPER_TABLE3[s][1] * 1e3 for s in PAPER_TABLE3])
    rb = np.array([road_bound(gd0=64e-6, speed=s / 3.6, tyre_stiffness=200e3) for s in v])
    out["table3"] = xr.Dataset(
        {"paper_accel": _v("speed", pa, "m/s^2", "Table 3 as printed"),
         "paper_power": _v("speed", pp, "W", "Table 3 as printed (kW x 1e3)"),
         "paper_model_accel": _v("speed", pa * 1.7, "m/s^2", "paper model, best reading"),
         "paper_model_power": _v("speed", pp * 0.8, "W", "paper model, best reading"),
         "physical_a_w": _v("speed", 0.02 * v / 50, "m/s^2", "ISO a_w"),
         "physical_power": _v("speed", 0.3 * rb, "W", "load power"),
         "physical_dissipated": _v("speed", 0.95 * rb, "W", "dissipated power"),
         "road_bound": _v("speed", rb, "W", "road bound (Zuo & Zhang)"),
         "propulsion_power": _v("speed", [propulsion_power(s / 3.6) for s in v], "W", "propulsion power")},
        coords={"speed": ("speed", v, {"units": "km/h"})},
        attrs=_attrs("table3", "Average response and power against speed", "Table 3 and Fig. 12, section 3.3",
                     reading="feature-sine/eq11-base-abs/chain/mean-abs", mass_kg=400.0))

    # fig13 ------------------------------------------------------------------------------------------------------
    m = np.array([100.0, 200, 400, 800, 1600])
    s13 = np.array([50.0, 100.0])
    out["fig13"] = xr.Dataset(
        {"paper_model_accel": _v(("speed", "mass"), np.outer(s13 / 50, 0.005 * np.ones_like(m)), "m/s^2", "a"),
         "paper_model_power": _v(("speed", "mass"), np.outer(s13 / 50, 10 * m), "W", "P"),
         "physical_a_w": _v(("speed", "mass"), np.outer(s13 / 50, 0.05 / np.sqrt(m / 400)), "m/s^2", "a_w"),
         "physical_power": _v(("speed", "mass"), np.outer(s13 / 50, 20 + 0 * m), "W", "load power"),
         "road_bound": _v(("speed", "mass"), np.outer(s13 / 50, 35 + 0 * m), "W", "road bound")},
        coords={"speed": ("speed", s13, {"units": "km/h"}), "mass": ("mass", m, {"units": "kg"})},
        attrs=_attrs("fig13", "Average response against the mass", "Fig. 13, section 3.3"))

    # forensics --------------------------------------------------------------------------------------------------
    names = ["feature-sine/eq11-base-abs/chain/mean-abs", "iri-slope/electrical/chain/rms",
             "iri-elevation/eq13-gap/raw/mean-abs"]
    sp3 = np.array([20.0, 60.0, 120.0])
    pa3 = np.array([PAPER_TABLE3[int(s)][0] for s in sp3])
    pp3 = np.array([PAPER_TABLE3[int(s)][1] * 1e3 for s in sp3])
    acc3 = np.stack([pa3 * 30, pa3 * 0.5, pa3 * 100])
    pow3 = np.stack([pp3 * 1.1, pp3 * 1e-3, np.full(3, 800.0)])
    from magspring.studies.forensics import fit_exponent, paper_exponents

    pe = paper_exponents()
    out["forensics"] = xr.Dataset(
        {"accel": (("interpretation", "speed"), acc3, {"units": "m/s^2"}),
         "power": (("interpretation", "speed"), pow3, {"units": "W"}),
         "paper_accel": ("speed", pa3, {"units": "m/s^2"}), "paper_power": ("speed", pp3, {"units": "W"}),
         "ratio_accel": (("interpretation", "speed"), acc3 / pa3, {"units": "-"}),
         "ratio_power": (("interpretation", "speed"), pow3 / pp3, {"units": "-"}),
         "status": (("interpretation", "speed"), np.full((3, 3), "ok")),
         "accel_exponent": ("interpretation", [fit_exponent(sp3, r) for r in acc3], {"units": "-"}),
         "power_exponent": ("interpretation", [fit_exponent(sp3, r) for r in pow3], {"units": "-"})},
        coords={"interpretation": names, "speed": ("speed", sp3, {"units": "km/h"})},
        attrs=_attrs("forensics", "Table 3 forensics", "Table 3, section 3.3",
                     paper_accel_exponent=pe["accel"], paper_power_exponent=pe["power"], efficiency_chain=0.1125,
                     mass_kg=400.0))
    return out


@pytest.fixture(scope="module")
def datasets():
    return synthetic_datasets()


@pytest.fixture(scope="module")
def rendered(tmp_path_factory, datasets):
    """The synthetic report's folder and its figures, rendered once (figure rendering is the slow part)."""
    out = tmp_path_factory.mktemp("report")
    return out, {n: B.render_figures(n, ds, out / "figures", rel_to=out) for n, ds in datasets.items()}


@pytest.fixture(scope="module")
def report(rendered, datasets):
    out, images = rendered
    t0 = time.perf_counter()
    files = B.build_report(out, datasets, figures=images, run_info={"options": "synthetic test"})
    return files, time.perf_counter() - t0


def _text(path: Path) -> str:
    return path.read_text(encoding="utf-8")


# ------------------------------------------------------------------------------------------------------------------
# the paper's numbers
# ------------------------------------------------------------------------------------------------------------------
def _paper_text() -> str | None:
    for root in (Path(__file__).resolve().parents[2] / "shared", Path("/work/shared")):
        files = sorted((root / "paper").glob("*.txt")) if (root / "paper").is_dir() else []
        if files:
            return files[0].read_text(encoding="utf-8")
    return None


def _normalise_latex(text: str) -> str:
    """The paper's LaTeX in the report's plain notation: 7.77 \\times 10^{-6} -> 7.77 × 10^-6, \\ddot{y} -> ÿ."""
    t = re.sub(r"\s*\\times\s*10\^\{(-?\d+)\}", r" × 10^\1", text)
    t = t.replace("\\ddot{y}", "ÿ").replace("$", "").replace("<sup>2</sup>", "^2")
    t = re.sub(r"\\text\{\s*([^}]*)\}", r"\1", t)
    return re.sub(r"\s+", " ", t)


def test_table3_printed_strings_match_forensics_values():
    PV.check_table3()
    assert list(PV.TABLE3_PRINTED) == list(PAPER_TABLE3)
    for s, (a, p) in PV.TABLE3_PRINTED.items():
        assert PV.parse_printed(a) == pytest.approx(PAPER_TABLE3[s][0], rel=1e-12)
        assert PV.parse_printed(p) == pytest.approx(PAPER_TABLE3[s][1], rel=1e-12)
    # printed exactly, not re-formatted from floats
    assert PV.TABLE3_PRINTED[110][1] == "111.20"
    assert PV.TABLE3_PRINTED[10][0] == "7.77 × 10^-6"
    assert PV.get("table3.power.130").si == pytest.approx(183.32e3)
    assert PV.get("sec32.mean_power").si == pytest.approx(3.7e3)


def test_every_printed_value_appears_in_the_paper_text():
    text = _paper_text()
    if text is None:
        pytest.skip("the paper's text (shared/paper/*.txt) is not beside this checkout")
    norm = _normalise_latex(text)
    missing = [f"{v.key}: {v.printed!r}" for v in PV.PAPER_VALUES if v.printed not in norm]
    assert not missing, missing
    for printed, label, _, _ in PV.TABLE1_ROWS:
        assert printed in norm and label in norm
    for iri, road, _ in PV.TABLE2_ROWS:
        assert f"{iri} {road}" in norm


def test_paper_values_registry_is_complete_and_valid():
    keys = [v.key for v in PV.PAPER_VALUES]
    assert len(keys) == len(set(keys))
    for v in PV.PAPER_VALUES:
        assert v.kind in PV.KINDS and v.relation in PV.RELATIONS
        assert v.ref.strip() and v.quantity.strip() and v.printed.strip()
        if v.relation in ("=", "<", ">"):
            assert v.si is not None, v.key
    need = {"table3.accel.10", "table3.power.130", "sec32.mean_power", "sec32.peak_power", "sec32.psd",
            "sec32.band", "sec32.record", "fig10.mean_accel", "fig10.peaks", "fig10.max_accel", "fig10.mean_power",
            "fig10.car_power", "fig8.mean_iri", "fig8.spike1", "fig8.spike2", "abstract.power", "abstract.comfort",
            "sec4.speed_100kW", "sec4.efficiency", "table1.1", "table2.6"}
    assert need <= set(keys)
    assert len(PV.values_for("table3", kinds=("result",))) == 26
    with pytest.raises(Exception, match="unknown paper value"):
        PV.get("nope.nope")
    with pytest.raises(Exception, match="unknown kind"):
        PV.values_for(kinds=("bogus",))


@pytest.mark.parametrize("text, value", [("7.77 × 10^-6", 7.77e-6), ("111.20", 111.2), (">100", 100.0),
                                         ("9.8 × 10^-4", 9.8e-4), ("0.0052", 0.0052)])
def test_parse_printed(text, value):
    assert PV.parse_printed(text) == pytest.approx(value, rel=1e-12)


def test_parse_printed_rejects_prose():
    with pytest.raises(Exception, match="cannot read"):
        PV.parse_printed("10's of kW")


@pytest.mark.parametrize("x, text", [(0.0052134, "0.005213"), (10480.0, "10480"), (7.8123e-6, "7.812 × 10^-6"),
                                     (183320.0, "183320"), (0.0, "0"), (float("nan"), "not computed"),
                                     (None, "not computed"), (9.99996e-5, "1.000 × 10^-4")])
def test_fmt_num(x, text):
    assert B.fmt_num(x) == text


# ------------------------------------------------------------------------------------------------------------------
# the report
# ------------------------------------------------------------------------------------------------------------------
def _cells(page: str) -> list[str]:
    return [html.unescape(c) for c in re.findall(r"<td[^>]*>(.*?)</td>", page, flags=re.S)]


def test_report_has_every_table3_and_section32_number_as_printed(report):
    files, _ = report
    page, md = _text(files.html), _text(files.markdown)
    cells = _cells(page)
    md_cells = [c.strip() for line in md.splitlines() if line.startswith("|") for c in line.strip("|").split(" | ")]
    for a, p in PV.TABLE3_PRINTED.values():
        for want in (f"{a} m/s^2", f"{p} kW"):  # summary: printed number with its printed unit, as one cell
            assert want in cells, want
            assert want in md_cells, want
        assert a in cells and p in cells  # the Table 3 section: the bare printed numbers
    for want in ("3.7 kW", "15 kW", "9.8 × 10^-4 g^2/Hz", "0 Hz–2 kHz", "500 s", "0.0052 m/s^2", "10.48 kW",
                 "2.79 m/km", "19.95 m/km", "13.45 m/km", "in excess of 105 km/h", "11%"):
        assert want in cells, want
        assert want in md_cells, want


def test_summary_lists_every_published_number_as_printed(report):
    # every number the paper prints (PAPER_VALUES: Table 3, section 3.2 and Figs. 5-7, the captions, ...) is a row
    # of the summary in both report formats, exactly as printed with its printed unit
    files, _ = report
    cells = _cells(_text(files.html))
    md = _text(files.markdown)
    md_cells = [c.strip() for line in md.splitlines() if line.startswith("|") for c in line.strip("|").split(" | ")]
    md_cells = [html.unescape(c) for c in md_cells]
    missing = [pv.key for pv in PV.PAPER_VALUES if pv.display not in cells or pv.display not in md_cells]
    assert not missing, missing
    for key in ("sec32.zoom", "fig5.freq", "fig5.amp", "fig6.amp", "fig6.freq", "fig3.equivalent"):
        assert key in {pv.key for pv in PV.PAPER_VALUES}, key


def test_summary_shows_ours_and_the_ratio(report, datasets):
    files, _ = report
    md = _text(files.markdown)
    row = next(line for line in md.splitlines() if "| 183.32 kW |" in line)
    cols = [c.strip() for c in row.strip("|").split(" | ")]
    # synthetic: paper model = 0.8 x printed; physical = 0.3 x the road bound
    assert cols[3] == "146.7 kW" and cols[4] == "0.800" and cols[5] == "fails"
    phys = float(datasets["table3"]["physical_power"].values[-1])
    assert 1.0 <= phys < 1e3  # so the reader's unit is W, not kW
    assert cols[6] == f"{B.fmt_num(phys)} W"
    assert cols[7] == B.fmt_num(phys / 183.32e3, 3) and cols[8] == "fails"
    assert "road bound" in cols[9] and "propulsion" in cols[9]
    rb = float(datasets["table3"]["road_bound"].values[-1])
    assert f"road bound {fmt_power(rb)}" in cols[9] and " kW" not in fmt_power(rb)
    comfort = next(line for line in md.splitlines() if "| &lt;0.315 m/s^2 |" in line)
    ccols = [c.strip() for c in comfort.strip("|").split(" | ")]
    assert ccols[5] in ("holds", "fails") and ccols[8] in ("holds", "fails")
    # white-noise bound beside the 3.7 kW
    row = next(line for line in md.splitlines() if "| 3.7 kW |" in line)
    assert "m G/4 = 9.42 W" in row


def test_every_figure_is_embedded_and_referenced(report):
    files, _ = report
    page, md = _text(files.html), _text(files.markdown)
    out = files.html.parent
    pngs = sorted((out / "figures").glob("*.png"))
    svgs = sorted((out / "figures").glob("*.svg"))
    assert len(pngs) == len(svgs) >= 13
    imgs = re.findall(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert len(imgs) == page.count("<img") == len(pngs)
    for b64 in imgs:
        assert base64.b64decode(b64).startswith(b"\x89PNG\r\n\x1a\n")
    refs = re.findall(r"!\[[^\]]*\]\((figures/[^)]+\.png)\)", md)
    assert sorted(refs) == sorted(f"figures/{p.name}" for p in pngs)
    for p in svgs:
        assert p.read_text(encoding="utf-8").lstrip().startswith(("<?xml", "<svg"))
    stems = {p.stem for p in pngs}
    assert {"fig3", "fig5a", "fig5b", "fig6", "fig7a", "fig7b", "fig8", "fig9", "fig10", "fig11", "fig12",
            "fig13", "forensics"} <= stems


def test_html_is_self_contained(report):
    files, _ = report
    page = _text(files.html)
    assert page.startswith("<!DOCTYPE html>")
    assert "<script" not in page.lower() and "<link" not in page.lower()
    assert not re.findall(r'(?:src|href)="(?!data:|#)', page)
    assert "http://" not in page and "https://" not in page


def test_build_is_fast(report, rendered, datasets):
    # the report itself (tables, text, embedding) from rendered figures; figures are rendered per study
    _, seconds = report
    assert seconds < 5.0
    out, images = rendered
    t0 = time.perf_counter()
    B.build_report(out, datasets, figures=images)
    assert time.perf_counter() - t0 < 5.0


def test_data_text_is_escaped(tmp_path, datasets):
    evil = '<script>alert("x")</script><img src=x onerror=alert(1)>'
    ds = {k: v.copy() for k, v in datasets.items() if k in ("fig8", "table3")}
    ds["fig8"].attrs["title"] = evil
    ds["fig8"].attrs["choices"] = json.dumps({"road": evil})
    ds["fig8"].attrs["note"] = evil
    ds["table3"]["road_bound"].attrs["long_name"] = evil
    files = B.build_report(tmp_path, ds)
    for text in (_text(files.html), _text(files.markdown)):
        assert "<script" not in text.lower()
        assert "onerror=alert(1)>" not in text
        assert "&lt;script&gt;alert" in text
    assert _text(files.html).count("<img") == len(list((tmp_path / "figures").glob("*.png")))


def test_missing_variables_say_not_computed(tmp_path, datasets):
    ds = {k: v.copy() for k, v in datasets.items()}
    ds["table3"] = ds["table3"].drop_vars(["physical_power", "road_bound", "paper_model_accel"])
    ds["fig7"] = ds["fig7"].drop_vars(["mean_recoverable_power", "recoverable_power_min"])
    ds["fig10"] = ds["fig10"].drop_vars(["power"])
    ds["fig10"].attrs.pop("paper_mean_recoverable_power_W")
    ds["fig5"] = ds["fig5"].drop_vars(["a_w"])
    del ds["fig13"]
    files = B.build_report(tmp_path, ds, figures={})  # figures: checked below without rendering
    md = _text(files.markdown)
    row = next(line for line in md.splitlines() if "| 183.32 kW |" in line)
    assert "not computed" in row
    row = next(line for line in md.splitlines() if "| 3.7 kW |" in line)
    assert row.split(" | ")[3] == "not computed" and row.split(" | ")[5] == "—"
    row = next(line for line in md.splitlines() if "| 10.48 kW |" in line)
    assert row.split(" | ")[3] == "not computed"
    assert "Study fig13: not computed (not run)." in md
    # the figures say so too
    for fig in F.plot_table3(ds["table3"]) + F.plot_fig7(ds["fig7"]) + F.plot_fig5(ds["fig5"]):
        texts = [t.get_text() for ax in fig.axes for t in ax.texts]
        if fig.get_label() in ("fig12", "fig7a", "fig5a"):
            assert any("not computed" in t for t in texts), fig.get_label()


@pytest.mark.parametrize("name", sorted(F.FIGURES))
def test_plot_functions_survive_an_empty_dataset(name):
    figs = F.FIGURES[name](xr.Dataset())
    assert figs and all(f.get_label() for f in figs)
    texts = [t.get_text() for f in figs for ax in f.axes for t in ax.texts]
    assert any("not computed" in t for t in texts)
    for f in figs:
        f.savefig(io.BytesIO(), format="png", dpi=40)


def test_plot_functions_on_the_schema(datasets):
    for name, ds in datasets.items():
        figs = F.plot_study(name, ds)
        assert figs, name
        texts = [t.get_text() for f in figs for ax in f.axes for t in ax.texts]
        assert not any("not computed" in t for t in texts), (name, texts)
    assert [f.get_label() for f in F.plot_fig10(datasets["fig10"])] == ["fig10", "fig11"]
    assert [f.get_label() for f in F.plot_fig5(datasets["fig5"])] == ["fig5a", "fig5b"]
    assert F.plot_study("unknown-study", datasets["fig9"])[0].get_label() == "unknown-study"


def test_explanations_state_the_measured_facts(datasets):
    from magspring.metrics.bound import propulsion_power

    t3 = B.explanation("table3", datasets)
    assert "v^3.01" in t3 and "v^4.02" in t3 and "83.64 kW" in t3 and "140 W" in t3
    assert f"{B.fmt_num(propulsion_power(100 / 3.6) / 1e3, 2)} kW" in t3
    assert "reactive" in t3 and "reproduces both columns" in t3 and "decades RMS from them" in t3
    f7 = B.explanation("fig7", datasets)
    assert "m G/4" in f7 and "9.4 W" in f7 and "3.7 kW" in f7
    f5 = B.explanation("fig5", datasets)
    assert "+2/(y+h)^2" in B.explanation("fig3", datasets)
    assert "Williams & Yates" in f5 and "800 W" in f5 and "radicand" in f5 and "minus the input power" in f5
    fo = B.explanation("forensics", datasets)
    assert "feature-sine/eq11-base-abs/chain/mean-abs" in fo and "decades" in fo
    assert "SYNTHETIC" in B.explanation("fig8", datasets)
    assert "Zuo & Zhang" in B.explanation("fig10", datasets)
    assert B.explanation("fig10", {}) and B.explanation("nope", datasets)


def test_sections_follow_the_paper_and_name_their_reference(report):
    files, _ = report
    page = _text(files.html)
    pos = [page.index(f'id="{D._anchor(n)}"') for n in B.STUDY_ORDER]
    assert pos == sorted(pos)
    assert page.index('id="summary"') < pos[0]
    for ref in ("Fig. 5, section 3.2", "Table 3 and Fig. 12, section 3.3", "Figs. 10 and 11, section 3.3"):
        assert html.escape(ref) in page


# ------------------------------------------------------------------------------------------------------------------
# a report that reads: findings, units, ratio and verdict, classes with their IRI
# ------------------------------------------------------------------------------------------------------------------
_UNIT_SI = {"MW": 1e6, "kW": 1e3, "W": 1.0, "mW": 1e-3, "µW": 1e-6, "%": 1e-2}
# references and formula text whose digits are not measured numbers
_NOT_NUMBERS = re.compile(r"Eqs?\. \(\d+\)|Figs?\. \d+(?:[-–]\d+)?|Tables? \d+|ISO \d+(?:-\d+)*|section [\d.]+"
                          r"|m G/4|w = 2|\^2|\^-?\d+|class [A-H]\b")
_NUMBER = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)(?: × 10\^(-?\d+))?(?:\s*(MW|kW|mW|µW|W|%)(?![\w/]))?")


def _numbers_in(text: str) -> list[tuple[float, float, str]]:
    """(value in SI, half a unit of the last printed digit in SI, the matched text) for each number of ``text``."""
    out = []
    # the exponent of "× 10^-4" is part of its number: keep it, drop every other reference and formula digit
    keep = re.sub(r" × 10\^(-?\d+)", r" × 10@\1", text)
    keep = _NOT_NUMBERS.sub(" ", keep).replace(" × 10@", " × 10^")
    for m in _NUMBER.finditer(keep):
        digits, exp, unit = m.group(1), m.group(2), m.group(3)
        scale = _UNIT_SI.get(unit or "", 1.0) * (10.0 ** int(exp) if exp else 1.0)
        decimals = len(digits.split(".")[1]) if "." in digits else 0
        out.append((float(digits) * scale, 0.5 * 10.0 ** -decimals * scale * (1 + 1e-9), m.group(0)))
    return out


_MAX_CITABLE = 2000


def _candidates(cites, datasets) -> np.ndarray:
    """Every number the cited sources hold: dataset variables, coordinates, numeric attributes; the paper's printed
    numbers; the IRI of the ISO 8608 classes."""
    from magspring.excitation.iri_iso8608 import iri_from_gd
    from magspring.excitation.iso8608 import ISO8608_CLASSES

    vals: list[float] = []
    for c in cites:
        if c == "paper":
            for pv in PV.PAPER_VALUES:
                vals += [x for x in (pv.si, pv.si_high) if x is not None]
            vals += [float(s) for s in PV.TABLE3_PRINTED]
        elif c == "iso8608":
            vals += [iri_from_gd(k.gd0_mean) for k in ISO8608_CLASSES.values()]
        else:
            ds = datasets[c]
            for name in list(ds.variables):
                # a long record (a time series of noise) would hold almost any number: not a citable value
                if ds[name].dtype.kind in "iuf" and ds[name].size <= _MAX_CITABLE:
                    vals += list(np.asarray(ds[name].values, dtype=float).ravel())
            for v in ds.attrs.values():
                try:
                    vals += list(np.asarray(v, dtype=float).ravel())
                except (TypeError, ValueError):
                    pass
    a = np.asarray(vals, dtype=float)
    return a[np.isfinite(a)]


def _check_findings(datasets) -> list:
    fs = findings(datasets)
    for f in fs:
        cand = _candidates(f.cites, datasets)
        nums = _numbers_in(f.text)
        assert nums, f.text
        for value, tol, txt in nums:
            assert np.any(np.abs(cand - value) <= tol), f"{txt!r} of {f.text!r} is in none of {f.cites}"
    return fs


def test_numbers_in_parses_the_report_notation():
    got = _numbers_in("Table 3 prints 183.32 kW; Eq. (11) gives 745 W and 5.60 mW, 7.812 × 10^-6 m/s^2, "
                      "ISO 2631-1 a_w 0.548 m/s^2, m G/4 = 9.42 W, 57.1 %")
    assert [t for _, _, t in got] == ["183.32 kW", "745 W", "5.60 mW", "7.812 × 10^-6", "0.548", "9.42 W", "57.1 %"]
    assert got[0][0] == pytest.approx(183320.0) and got[0][1] == pytest.approx(5.0)
    assert got[2][0] == pytest.approx(5.6e-3) and got[3][0] == pytest.approx(7.812e-6)


def test_every_finding_number_is_in_the_data_it_cites(datasets):
    fs = _check_findings(datasets)
    assert 5 <= len(fs) <= 8
    assert {f.study for f in fs} <= set(datasets)
    # and the check can fail: a finding whose number is not in its data
    bad = {k: v.copy() for k, v in datasets.items()}
    bad["fig7"].attrs["white_noise_bound_W"] = 1.234567e7  # 12.3 MW: in none of the data
    f7 = next(f for f in findings(bad) if f.study == "fig7")
    cand = _candidates(("fig7", "paper"), datasets)  # the numbers of the unaltered data
    assert not all(np.any(np.abs(cand - v) <= t) for v, t, _ in _numbers_in(f7.text))


def test_findings_follow_the_data_and_skip_studies_that_did_not_run(datasets):
    d = {k: v.copy() for k, v in datasets.items()}
    d["table3"] = d["table3"].copy()
    d["table3"]["physical_power"] = d["table3"]["physical_power"] * 2.0
    f = next(f for f in _check_findings(d) if f.study == "table3" and "Table 3 prints" in f.text)
    sp = 100.0
    assert fmt_power(float(d["table3"]["physical_power"].sel(speed=sp))) in f.text
    fewer = findings({k: v for k, v in datasets.items() if k not in ("fig7", "fig13")})
    assert not {"fig7", "fig13"} & {x.study for x in fewer}


def test_findings_open_the_report_and_link_to_sections(report):
    files, _ = report
    page = _text(files.html)
    body = page[page.index("<body>") + len("<body>"):]
    assert body.lstrip().startswith("<header>")
    after = body[body.index("</header>") + len("</header>"):].lstrip()
    assert after.startswith('<section class="findings" id="findings">')
    sec = after[:after.index("</section>")]
    links = re.findall(r'<a href="#([^"]+)">', sec)
    assert 5 <= len(links) <= 8 and sec.count("<li>") == len(links)
    for a in links:
        assert f'id="{a}"' in page, a
    assert page.index('id="findings"') < page.index('id="summary"')
    md = _text(files.markdown)
    assert md.index("## Findings") < md.index("## Summary")
    assert re.search(r"^1\. .+\(\[[^\]]+\]\(#study-[a-z0-9-]+\)\)$", md, flags=re.M)
    for a in re.findall(r"\]\(#([^)]+)\)", md):
        assert f'<a id="{a}"></a>' in md, a


def _summary_rows(md: str) -> list[list[str]]:
    header = "| " + " | ".join(T._SUMMARY_HEADER) + " |"
    lines = md.splitlines()
    rows = []
    for i, line in enumerate(lines):
        if line == header:
            for r in lines[i + 2:]:
                if not r.startswith("|"):
                    break
                rows.append([c.strip() for c in r.strip().strip("|").split(" | ")])
    return rows


def test_ratio_columns_hold_numbers_and_verdicts_their_own_column(report):
    files, _ = report
    rows = _summary_rows(_text(files.markdown))
    assert len(rows) > 60
    number = re.compile(r"^-?\d+(?:\.\d+)?(?: × 10\^-?\d+)?$")
    seen = set()
    for r in rows:
        assert len(r) == len(T._SUMMARY_HEADER), r
        for c in T.RATIO_COLUMNS:
            assert r[c] == "—" or number.match(r[c]), (r[c], r[:3])
        for c in T.VERDICT_COLUMNS:
            assert r[c] in VERDICTS, (r[c], r[:3])
            seen.add(r[c])
    assert {"holds", "fails", "within", "not comparable"} <= seen


def test_values_are_in_the_unit_a_reader_would_say():
    assert fmt_power(5.423e-1) == "542 mW" and fmt_power(5.599e-1, 4) == "559.9 mW"
    assert fmt_power(745.1) == "745 W" and fmt_power(999.4) == "999 W" and fmt_power(1000.0) == "1.00 kW"
    assert fmt_power(24300.0) == "24.3 kW" and fmt_power(2.5e6) == "2.50 MW" and fmt_power(None) == "not computed"
    pv = PV.get("sec32.mean_power")  # printed 3.7 kW
    from magspring.report.numbers import _fmt_value, _ratio, _verdict

    assert _fmt_value(0.5423, pv) == "542.3 mW" and _fmt_value(60.79, pv) == "60.79 W"
    assert _fmt_value(5423.0, pv) == "5.423 kW"
    assert _ratio(60.79, pv) == B.fmt_num(60.79 / 3.7e3, 3) and _verdict(60.79, pv) == "fails"
    assert _verdict(3.5e3, pv) == "within" and _verdict(None, pv) == "—" and _verdict("text", pv) == "not comparable"


def test_choices_are_key_value_tables_not_json(report):
    files, _ = report
    md = _text(files.markdown)
    blocks = md.split("**Interpretation choices**")[1:]
    assert blocks
    for b in blocks:
        table = b.split("\n\n", 2)[1]
        assert "{" not in table and '":' not in table, table[:300]


def test_no_reference_to_files_outside_the_repository(report):
    files, _ = report
    root = Path(__file__).resolve().parents[1]
    for text in (_text(files.html), _text(files.markdown)):
        assert "DESIGN.md" not in text
        for ref in set(re.findall(r"\b((?:docs|tests|data)/[\w/.-]+\.(?:md|py))\b", text)):
            assert (root / ref).is_file() or (root / "src" / "magspring" / ref).is_file(), ref


def test_every_class_name_carries_its_iri(report):
    files, _ = report
    from magspring.excitation.iri_iso8608 import iri_from_gd
    from magspring.excitation.iso8608 import iso8608_gd0

    assert road_class_label("C") == f"class C (IRI {B.fmt_num(iri_from_gd(iso8608_gd0('C')), 3)} m/km)"
    n = 0
    for text in (html.unescape(_text(files.html)), _text(files.markdown)):
        for m in re.finditer(r"\b[Cc]lass(?:es)? ([A-H])\b", text):
            n += 1
            want = road_class_label(m.group(1))
            got = text[m.start():m.start() + len(want)]
            assert got.lower() == want.lower(), text[max(0, m.start() - 80):m.end() + 60]
    assert n >= 2


def test_fig13_trend_words_follow_the_data(datasets):
    from magspring.report.lookup import _trend_word

    assert _trend_word(np.array([6.57, 6.57, 6.57])) == "constant"
    assert _trend_word(np.array([6.57, 6.571, 6.572])).startswith("constant within ")
    assert _trend_word(np.array([1.0, 2.0, 3.0])) == "increases"
    assert _trend_word(np.array([3.0, 2.0, 1.0])) == "decreases"
    assert _trend_word(np.array([1.0, 3.0, 2.0])) == "not monotone"
    t = B.explanation("fig13", datasets)  # synthetic road bound: the same at every mass
    assert "constant" in t and "increases (35" not in t


def test_fig3_and_fig9_texts_follow_the_data(datasets):
    t = B.explanation("fig3", datasets)
    # synthetic: the exact magnetic curve x / (1 - x^2)^1.5 reaches 10.9 at x = 0.9, the polynomials 1.31 and 1.63
    assert "reach 10.9 at the largest compression x = 0.9" in t and "stiffen more" in t
    weak = {k: v.copy() for k, v in datasets.items()}
    f = weak["fig3"]["force"].values.copy()
    f[3] = 0.5 * f[0]
    weak["fig3"]["force"] = (("spring", "x"), f)
    t2 = B.explanation("fig3", weak)
    assert "stiffen more" not in t2 and "belongs to the point-dipole approximation" in t2
    t9 = B.explanation("fig9", datasets)
    # synthetic: hit frequency = V x 0.277 and V x 0.2 per metre -> spacings 3.61 m and 5.00 m
    assert "upcrossings every 3.61 m" in t9 and "peaks every 5.00 m" in t9
    assert "2.78 m and 3.61 m" in t9
