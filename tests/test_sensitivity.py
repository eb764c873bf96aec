"""The road-input sensitivity study (issue 16): computed, not typed; its closed form; its report section."""

from __future__ import annotations

import math

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.studies.paper_sensitivity import band_sensitivity, relative_acceleration_rms, speed_exponent

SMALL = {"length": 300.0, "dxs": (0.125,), "interpolations": {}, "law_speeds": (20.0, 80.0)}


@pytest.fixture(scope="module")
def ds():
    return band_sensitivity(band_edges=(1.0, 2.83), **SMALL)


def test_changing_the_band_changes_the_paper_model_power_much_more_than_the_physical(ds):
    narrow, base = "band 0.011-1 cycle/m, dx 0.125 m", ds.attrs["base_case"]
    p = ds["power"].sel(speed=50.0)
    r_paper = float(p.sel(case=base, model="paper") / p.sel(case=narrow, model="paper"))
    r_phys = float(p.sel(case=base, model="physical") / p.sel(case=narrow, model="physical"))
    assert r_paper > 2.0  # Eq. (11) with soft magnets scales with the road's short-wavelength limit
    assert abs(math.log(r_paper)) > 3 * abs(math.log(r_phys))
    # the realised band is recorded per case, from the profile's own meta
    assert float(ds["band_high"].sel(case=narrow)) == pytest.approx(1.0)
    assert float(ds["band_high"].sel(case=base)) == pytest.approx(2.83)
    assert ds.attrs["base_band_cycles_per_m"] == "0.011-2.83"
    # the band row at 2.83 cycle/m and dx 0.125 m is Table 3's road: same numbers as the base case
    same = "band 0.011-2.83 cycle/m, dx 0.125 m"
    np.testing.assert_allclose(ds["power"].sel(case=same).values, ds["power"].sel(case=base).values, rtol=1e-9)
    assert float(ds["power_ratio"].sel(case=base, model="paper", speed=50.0)) == 1.0


def test_a_different_list_of_band_edges_gives_a_different_table(ds):
    other = band_sensitivity(band_edges=(2.0,), **SMALL)
    assert list(other["case"].values) != list(ds["case"].values)
    assert "band 0.011-2 cycle/m, dx 0.125 m" in set(other["case"].values)
    p2 = float(other["power"].sel(case="band 0.011-2 cycle/m, dx 0.125 m", model="paper", speed=50.0))
    p1 = float(ds["power"].sel(case="band 0.011-1 cycle/m, dx 0.125 m", model="paper", speed=50.0))
    p283 = float(ds["power"].sel(case=ds.attrs["base_case"], model="paper", speed=50.0))
    assert p1 < p2 < p283


def test_an_edge_above_nyquist_is_skipped_and_nothing_left_is_an_error():
    with pytest.raises(InputError, match="no case"):
        band_sensitivity(band_edges=(5.66,), dxs=(0.125,), interpolations={}, length=300.0, law_speeds=(20.0, 80.0))


def test_the_soft_spring_closed_form_and_its_exponent():
    # H = 1: sigma^2 = v^4 (2 pi)^4 Gd0 n0^2 (n2^3 - n1^3) / 3 for w = 2
    v, n1, n2, gd0 = 13.9, 0.011, 2.83, 3.2e-6
    want = v**2 * (2 * math.pi) ** 2 * math.sqrt(gd0 * 0.1**2 * (n2**3 - n1**3) / 3)
    assert relative_acceleration_rms(v, (n1, n2), gd0=gd0) == pytest.approx(want, rel=1e-12)
    assert speed_exponent([2.0, 10.0, 40.0], (n1, n2)) == pytest.approx(2.0, abs=1e-12)
    assert speed_exponent([2.0, 10.0, 40.0], (n1, n2), waviness=2.5) == pytest.approx(2.0, abs=1e-12)
    # a very soft spring (fn far below v n1) tends to the same law; a very stiff one to v^4
    assert speed_exponent([5.0, 20.0], (n1, n2), natural_frequency=1e-4, damping_ratio=0.3) == pytest.approx(
        2.0, abs=1e-3)
    assert speed_exponent([5.0, 20.0], (n1, n2), natural_frequency=1e5, damping_ratio=0.3) == pytest.approx(
        4.0, abs=1e-3)
    # between the limits the resonance lowers the exponent below 2
    assert speed_exponent([2.8, 13.9, 36.1], (n1, n2), natural_frequency=2.88, damping_ratio=0.15) < 1.99


def test_the_linear_response_integral_against_a_quadrature_by_hand():
    v, fn, z, n1, n2 = 10.0, 3.0, 0.2, 0.05, 2.0
    n = np.linspace(n1, n2, 400_001)
    r2 = (v * n / fn) ** 2
    f = n**2 * r2**2 / ((1 - r2) ** 2 + 4 * z * z * r2)
    integral = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(n)))
    want = v**2 * (2 * math.pi) ** 2 * math.sqrt(0.1**2 * integral)
    got = relative_acceleration_rms(v, (n1, n2), natural_frequency=fn, damping_ratio=z)
    assert got == pytest.approx(want, rel=1e-6)


def test_the_speed_law_is_fitted_from_the_runs(ds):
    a = ds["law_paper_accel"].values
    v = ds["law_speed"].values
    want = math.log(a[1] / a[0]) / math.log(v[1] / v[0])
    assert ds.attrs["fitted_paper_accel_exponent"] == pytest.approx(want, rel=1e-9)
    assert ds.attrs["derived_road_accel_exponent"] == pytest.approx(2.0, abs=1e-9)
    # the road's acceleration at speed is v^2 z''(x): its simulated law is v^2 to the averaging
    assert ds.attrs["fitted_road_accel_exponent"] == pytest.approx(2.0, abs=0.05)
    assert "v^" in ds.attrs["speed_law_explanation"]


def test_report_blocks_carry_the_sentence_and_the_bands_of_the_dataset(ds):
    from magspring.report.blocks import _P, _Table
    from magspring.report.sensitivity import COLUMNS_ARE, sensitivity_blocks

    blocks = sensitivity_blocks(ds)
    text = " ".join(b.text for b in blocks if isinstance(b, _P))
    assert COLUMNS_ARE == "the paper's equations with magspring's road input"
    assert COLUMNS_ARE in text and "not a check of the paper" in text
    table = next(b for b in blocks if isinstance(b, _Table) and "Band [cycle/m]" in b.header)
    bands = {r[1] for r in table.rows}
    assert bands == {"0.011-1", "0.011-2.83"}
    # the ratio column is the dataset's, not typed
    i = table.header.index("Paper model power [W]")
    narrow = next(r for r in table.rows if r[0].startswith("band 0.011-1 "))
    from magspring.report.numbers import fmt_num

    assert narrow[i] == fmt_num(float(ds["power"].sel(case=narrow[0], model="paper", speed=50.0)))
    # a changed dataset changes the blocks
    ds2 = ds.copy(deep=True)
    ds2["band_high"] = ds2["band_high"] * 0 + 7.0
    bands2 = {r[1] for r in next(b for b in sensitivity_blocks(ds2) if isinstance(b, _Table)).rows}
    assert bands2 == {"0.011-7"}


def test_the_figure_renders(ds):
    from magspring.report.figures import plot_study

    figs = plot_study("sensitivity", ds)
    assert [f.get_label() for f in figs] == ["sensitivity"]
    ax = figs[0].axes[0]
    assert ax.get_yscale() == "log" and len(ax.lines) >= 2


def test_every_road_dataset_names_its_band():
    import json

    from magspring.studies.paper_road import fig8_road_iri

    ch = json.loads(fig8_road_iri(length=300.0).attrs["choices"])
    assert ch["profile_band_cycles_per_m"] == "0.011-2.83"


def test_every_paper_model_road_row_of_the_summary_names_the_band_of_its_dataset():
    import json

    from magspring.report import paper_values as PV
    from magspring.report.ours import ours_for
    from test_report import synthetic_datasets

    d = synthetic_datasets()
    for name in ("table3", "fig10", "fig13"):
        ch = json.loads(d[name].attrs.get("choices", "{}"))
        d[name].attrs["choices"] = json.dumps({**ch, "profile_band_cycles_per_m": "0.011-4.2"})
    rows = [pv for s in ("table3", "fig10", "fig13") for pv in PV.values_for(s) if pv.kind != "cited"]
    with_paper = [(pv, ours_for(pv, d)) for pv in rows]
    with_paper = [(pv, o) for pv, o in with_paper if o.paper is not None]
    assert len(with_paper) >= 10
    for pv, o in with_paper:
        assert "profile band 0.011-4.2 cycles/m" in o.note, pv.key
    # no band recorded: no band claimed
    plain = synthetic_datasets()
    for name in ("table3", "fig10", "fig13"):
        ch = json.loads(plain[name].attrs.get("choices", "{}"))
        ch.pop("profile_band_cycles_per_m", None)
        plain[name].attrs["choices"] = json.dumps(ch)
    assert not any("profile band" in ours_for(pv, plain).note for pv in rows)


def test_table3_gives_the_bound_of_the_realised_spectrum_beside_the_nominal_one():
    from magspring.report.tables import _table3_blocks
    from magspring.studies.paper_road import table3_speed_sweep

    t3 = table3_speed_sweep(length=500.0, speeds=(50.0,))
    nominal, realised = float(t3["road_bound"][0]), float(t3["road_bound_realised"][0])
    assert 0 < realised and 0.5 < realised / nominal < 2.0  # the same road, two estimates of its level
    table = _table3_blocks(t3, {"table3": t3})[0]
    assert "Road bound (realised spectrum)" in table.header
    from magspring.report.numbers import fmt_power

    row = next(r for r in table.rows if r[0] == "50")
    assert row[table.header.index("Road bound (realised spectrum)")] == fmt_power(realised)
