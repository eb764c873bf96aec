"""The "device" study (issue 17 section 4): computed by the physics functions, not typed; its report section."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from magspring.physics.demag import demagnetisation, ride_height, stray_field
from magspring.physics.guide import DEFAULT_GUIDE, lateral_stiffness, tilt_stiffness
from magspring.physics.materials import get_grade
from magspring.presets import MEDIUM_CAR_WINDING, get_preset


@pytest.fixture(scope="module")
def ds():
    from magspring.studies.paper import STUDIES

    return STUDIES["device"].run(quick=True)


@pytest.fixture(scope="module")
def spring():
    return get_preset("paper-n52").spring


def test_registered_after_sensitivity_with_provenance(ds):
    from magspring.report.build import STUDY_ORDER
    from magspring.studies.paper import STUDIES

    names = list(STUDIES)
    assert names.index("device") == names.index("sensitivity") + 1
    assert STUDY_ORDER.index("device") == STUDY_ORDER.index("sensitivity") + 1
    assert ds.attrs["study"] == "device"
    choices = json.loads(ds.attrs["choices"])
    assert {"magnets", "survivor", "stops", "road", "guide", "coil"} <= set(choices)
    assert list(ds["grade"].values) == ["N52", "N38UH"]


def test_demagnetisation_equals_direct_calls(ds, spring):
    c = float(ds.attrs["bump_stop_clearance_m"])
    assert c == get_preset("medium-car").bump_stop.clearance
    for grade in ("N52", "N38UH"):
        sp = spring if grade == "N52" else replace(spring, grade=grade, remanence=get_grade(grade).br)
        for t in (20.0, 80.0):
            hot = replace(sp, temperature=t)
            y0 = hot.equilibrium(400.0)
            rep = demagnetisation(hot, [y0, c, sp.travel - c, 0.0, sp.travel])
            sel = {"grade": grade, "temperature": t}
            np.testing.assert_allclose(ds["gap"].sel(**sel).values, rep.y, rtol=1e-12)
            np.testing.assert_allclose(ds["margin"].sel(**sel).values, rep.margin, rtol=1e-12)
            np.testing.assert_allclose(ds["h_rev"].sel(**sel).values, rep.h_rev, rtol=1e-12)
            np.testing.assert_allclose(ds["worst_margin"].sel(**sel).values, rep.margin.min(axis=1), rtol=1e-12)
            assert float(ds["hcj"].sel(**sel)) == pytest.approx(rep.hcj, rel=1e-12)
    # what the section says follows: N52 is negative at the stops (20 C) and everywhere at 80 C; N38UH holds
    n52 = ds["worst_margin"].sel(grade="N52")
    assert float(n52.sel(temperature=20.0, point="stop_bottom")) < 0
    assert float(n52.sel(temperature=80.0).max()) < 0
    assert float(ds["worst_margin"].sel(grade="N38UH").min()) > 0
    assert float(ds["survivor_static_gap"]) < float(ds["static_gap"])


def test_ride_stray_guide_and_coil_equal_direct_calls(ds, spring):
    y0 = spring.equilibrium(400.0)
    assert float(ds["static_gap"]) == pytest.approx(y0, rel=1e-12)
    rt = [float(t) for t in ds["ride_temperature"].values]
    np.testing.assert_allclose(ds["ride_height"].sel(grade="N52").values, ride_height(spring, [400.0], rt)[0],
                               rtol=1e-12)
    sf = stray_field(spring, y0, (0.5, 1.0))
    np.testing.assert_allclose(ds["stray_field"].sel(direction="axial").values, sf.axial, rtol=1e-12)
    np.testing.assert_allclose(ds["stray_field"].sel(direction="radial").values, sf.radial, rtol=1e-12)
    assert float(ds["lateral_stiffness"]) == pytest.approx(float(lateral_stiffness(spring, y0)), rel=1e-12)
    assert float(ds["tilt_stiffness"]) == pytest.approx(float(tilt_stiffness(spring, y0)), rel=1e-12)
    assert float(ds["guide_friction"]) == pytest.approx(float(DEFAULT_GUIDE.friction_force(spring, y0)), rel=1e-12)
    w = MEDIUM_CAR_WINDING
    assert int(ds["coil_turns"]) == w.turns
    assert float(ds["coil_resistance"]) == pytest.approx(w.resistance, rel=1e-12)
    assert float(ds["coil_inductance"]) == pytest.approx(w.inductance, rel=1e-12)
    assert float(ds["coil_copper_mass"]) == pytest.approx(w.copper_mass, rel=1e-12)
    np.testing.assert_allclose(ds["k_t"].values, w.coupling(spring, ds["kt_gap"].values), rtol=1e-12)
    assert float(ds["kt_gap"].max() - ds["kt_gap"].min()) == pytest.approx(0.12, rel=1e-12)
    assert float(ds["k_t_static"]) == pytest.approx(float(np.ravel(w.coupling(spring, y0))[0]), rel=1e-12)


def test_road_run_reports_the_margin_reached(ds, spring):
    # the run's worst margin is the whole-face check at its worst gap (the summary's axis screen agrees there)
    gap = float(ds["road_demag_worst_gap"])
    assert float(ds["road_min_gap"]) <= gap + 1e-4
    assert float(ds["road_demag_margin_min"]) == pytest.approx(demagnetisation(spring, gap).worst_margin, abs=1e-3)
    assert ("demagnetisation" in json.loads(ds.attrs["road_flags"])) == (float(ds["road_demag_margin_min"]) < 0)
    for v in ("road_coil_current_density", "road_coil_temperature_rise", "road_friction_power", "road_load_power"):
        assert np.isfinite(float(ds[v])) and float(ds[v]) > 0, v


def test_the_finding_reads_the_dataset_and_names_the_negative_margin(ds):
    from magspring.report.explain import findings
    from magspring.report.numbers import fmt_num

    f = next(f for f in findings({"device": ds}) if f.study == "device")
    assert f.cites == ("device",)
    m_stop = float(ds["worst_margin"].sel(grade="N52", temperature=20.0, point="stop_bottom"))
    assert m_stop < 0 and f"margin {fmt_num(m_stop, 2)}" in f.text and "-" in fmt_num(m_stop, 2)
    m_static = float(ds["worst_margin"].sel(grade="N52", temperature=20.0, point="static"))
    assert f"margin {fmt_num(m_static, 2)}" in f.text
    assert "N38UH survives" in f.text and fmt_num(float(ds["survivor_k_t_static"]), 3) in f.text
    # a changed dataset changes the sentence; without the study there is no finding
    ds2 = ds.copy(deep=True)
    ds2["worst_margin"].loc[{"grade": "N38UH"}] = -0.5
    f2 = next(f for f in findings({"device": ds2}) if f.study == "device")
    assert "N38UH does not survive" in f2.text and "-0.50" in f2.text
    assert not [f for f in findings({}) if f.study == "device"]


def test_the_section_renders_escaped(ds):
    from magspring.report.blocks import StudyInfo, _Table
    from magspring.report.device import device_blocks
    from magspring.report.document import report_blocks
    from magspring.report.html import render_html
    from magspring.report.markdown import render_markdown

    blocks = device_blocks(ds)
    table = next(b for b in blocks if isinstance(b, _Table) and "Margin" in b.header)
    assert len(table.rows) == 12  # 2 grades x 2 temperatures x (static, stop, contact)
    bad = ds.copy(deep=True)
    bad.attrs["road_status"] = "<script>alert(1)</script>"
    studies = {"device": StudyInfo("device", "The device as built", "issue 17, physical model")}
    doc = report_blocks({"device": bad}, {}, studies, {})
    page = render_html(doc)
    assert 'id="study-device"' in page and "The device as built" in page
    assert "<script>alert(1)" not in page and "&lt;script&gt;alert(1)" in page
    assert "K_t at the static gap" in render_markdown(doc)
    # without the dataset's axes the section says so instead of failing
    assert "not computed" in device_blocks(ds.drop_dims("point"))[0].text


def test_a_conductive_former_beside_the_coil_damping(ds, spring):
    """The eddy damping of a continuous 2 mm 6061 former equals the tube model's, and is of the order of the coil's
    c_e (why the former must be slit or non-conductive)."""
    from magspring.physics.eddy import ConductiveTube
    from magspring.presets import get_preset

    y0 = spring.equilibrium(400.0)
    tube = ConductiveTube(inner_radius=spring.radius + 1e-3, thickness=2e-3, bottom=-spring.thickness,
                          top=spring.travel + 2 * spring.thickness)
    assert float(ds["c_eddy_tube"]) == pytest.approx(float(np.ravel(tube.damping(spring, y0))[0]), rel=1e-12)
    coil = get_preset("medium-car").coil
    assert float(ds["c_e_static"]) == pytest.approx(coil.k_t ** 2 / (coil.r_coil + coil.r_load), rel=1e-9)
    assert 0.5 < float(ds["c_eddy_tube"]) / float(ds["c_e_static"]) < 2.0
