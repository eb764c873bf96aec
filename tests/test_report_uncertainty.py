"""The report prints a time average from random input as value ± its batch-means standard error (issue 16 part 2).

The standard errors come from the datasets' ``<name>_se`` companions (tests/test_paper_se.py checks that the studies
write them); here: the numbers the report prints are those of the data, rounded as a measured value with its
uncertainty, and a value with no standard error prints alone.
"""

from __future__ import annotations

import pytest

from magspring.report import paper_values as PV
from magspring.report.numbers import fmt_pm, fmt_power
from magspring.report.ours import ours_for
from magspring.report.tables import _row, _table3_blocks
from test_report import synthetic_datasets


@pytest.mark.parametrize(("value", "se", "unit", "expected"), [
    (46.60, 3.8, "W", "46.6 ± 3.8 W"),
    (0.3360, 0.015, "m/s^2", "0.336 ± 0.015 m/s^2"),
    (9.711, 0.99, "W", "9.71 ± 0.99 W"),
    (1.626, 0.15, "", "1.63 ± 0.15"),
])
def test_a_value_is_rounded_to_the_decimal_place_of_its_two_digit_standard_error(value, se, unit, expected):
    assert fmt_pm(value, se, unit) == expected


def test_no_standard_error_prints_the_value_alone():
    assert "±" not in fmt_pm(3.0, 0.0, "W")
    assert "±" not in fmt_pm(3.0, float("nan"), "W")
    assert "±" not in fmt_power(3.0)
    assert fmt_power(0.5599, se=0.071) == "560 ± 71 mW"  # the SE in the value's reading unit


def _with_se(ds, names, frac=0.05):
    ds = ds.copy()
    for n in names:
        ds[f"{n}_se"] = ds[n] * frac
    return ds


def test_table3_rows_carry_the_standard_error_of_the_dataset():
    d = synthetic_datasets()
    d["table3"] = _with_se(d["table3"], ("paper_model_power", "physical_power", "physical_a_w", "paper_model_accel"))
    sp = float(d["table3"]["speed"].values[-1])
    pv = next(p for p in PV.values_for("table3", kinds=("result",)) if p.key == f"table3.power.{sp:g}")
    o = ours_for(pv, d)
    want = float(d["table3"]["physical_power_se"].sel(speed=sp))
    assert o.physical_se == pytest.approx(want)
    row = _row(pv, o)
    assert any("±" in c for c in row)
    # the row-by-row Table 3 of the report prints the dataset's value and SE, and without the companions none
    t3 = d["table3"]
    cells = [c for r in _table3_blocks(t3, d)[0].rows for c in r]
    v, se = float(t3["physical_power"].sel(speed=sp)), float(t3["physical_power_se"].sel(speed=sp))
    assert fmt_power(v, se=se) in cells
    plain = synthetic_datasets()
    cells = [c for r in _table3_blocks(plain["table3"], plain)[0].rows for c in r]
    assert not any("±" in c for c in cells)


def test_a_sinusoid_study_has_no_standard_error_in_the_report():
    d = synthetic_datasets()
    for pv in PV.values_for("fig5") + PV.values_for("fig6"):
        o = ours_for(pv, d)
        assert o.paper_se is None and o.physical_se is None
