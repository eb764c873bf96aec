"""Design search with magnet grade, temperature and the demagnetisation constraint (issue 17, design part)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.physics.cylinder_field import cylinder_b_field
from magspring.physics.demag import demagnetisation, magnet_stack
from magspring.physics.demag_screen import axis_reverse_field
from magspring.physics.materials import get_grade
from magspring.physics.spring import MagneticSpring
from magspring.studies.design import CONSTRAINTS, optimise_design

KMH = 1 / 3.6
TINY = dict(speeds=(50 * KMH, 100 * KMH), duration=5.0, settle=1.0, popsize=3, maxiter=2, seed=3, baselines=False)


# ---------------------------------------------------------------------------------------------------------------------
# the axis screen against the full-face check
# ---------------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("geom", [(0.12, 0.12, 0.5, "N52", 20.0), (0.08, 0.05, 0.3, "N38UH", 100.0),
                                  (0.15, 0.03, 0.6, "N42SH", 60.0), (0.06, 0.14, 0.4, "N35EH", 150.0)])
def test_screen_matches_full_check_on_the_axis(geom):
    R, h, L, grade, T = geom
    sp = MagneticSpring(radius=R, thickness=h, travel=L, remanence=get_grade(grade).br, grade=grade, temperature=T)
    ys = np.array([0.02, 0.37 * L, L - 0.02])
    scr = axis_reverse_field([R], [h], [L], ys[None, :], remanence=sp.effective_remanence)[0]
    full = demagnetisation(sp, ys)
    # independently: the field of the three cylinders summed at each face centre (the demag module's frame)
    for i, y in enumerate(ys):
        stack = magnet_stack(sp, float(y))
        for k, (_, thick, z0, mk) in enumerate(stack):
            z = np.array([z0, z0 + thick])
            bz = sum(cylinder_b_field(np.zeros(2), z, radius=a, thickness=t, magnetisation=m, z0=c)[1]
                     for a, t, c, m in stack)
            h_rev = float(np.max(-(bz / sp.mu0 - mk) * np.sign(mk)))
            assert scr[i, k] == pytest.approx(h_rev, rel=1e-9)
    # the full check samples the axis too: never below the screen, equal where it peaks on the axis
    assert np.all(full.h_rev >= scr * (1 - 1e-12))
    on_axis = full.r_peak == 0.0
    assert on_axis.sum() >= 3
    np.testing.assert_allclose(full.h_rev[on_axis], scr[on_axis], rtol=1e-9)


def test_screen_skips_nan_gaps_and_checks_input():
    out = axis_reverse_field([0.1, 0.1], [0.1, 0.1], [0.5, 0.5], [[0.1, np.nan], [np.nan, np.nan]], remanence=1.4)
    assert np.isfinite(out[0, 0]).all() and np.isnan(out[0, 1]).all() and np.isnan(out[1]).all()
    with pytest.raises(InputError, match=r"\[0, L\]"):
        axis_reverse_field([0.1], [0.1], [0.5], [[0.6]], remanence=1.4)


# ---------------------------------------------------------------------------------------------------------------------
# the search
# ---------------------------------------------------------------------------------------------------------------------
def _confirm(res):
    """Full-face demagnetisation of the chosen design at the maximum temperature, independently of the search."""
    hot = replace(res.car.suspension_spring, temperature=res.limits["max_temperature_C"])
    y0 = hot.equilibrium(float(res.car.sprung_mass), g=float(res.car.g))
    c = res.limits["bump_stop_clearance_m"]
    return demagnetisation(hot, [y0, c, hot.travel - c])


def test_n52_at_100c_is_refused_or_survives():
    res = optimise_design(400.0, "C", grade="N52", max_temperature=100.0, allow_infeasible=True, **TINY)
    assert "demag_margin" in CONSTRAINTS
    if res.feasible:
        rep = _confirm(res)
        assert rep.worst_margin >= 0.0
        assert res.demag["margin"] == pytest.approx(rep.worst_margin, rel=1e-6)
    else:
        assert "demagnetisation" in res.message


@pytest.mark.parametrize("grade", ["N38UH", "N35EH"])
def test_high_coercivity_grades_survive_100c(grade):
    res = optimise_design(400.0, "C", grade=grade, max_temperature=100.0, **TINY)
    assert res.feasible and res.limits["grade"] == grade
    rep = _confirm(res)
    assert rep.worst_margin >= 0.0
    assert res.demag["margin"] == pytest.approx(rep.worst_margin, rel=1e-6)
    assert res.demag["axis_margin"] >= res.demag["margin"] - 1e-12
    assert res.constraints["demag_margin"]["satisfied"]
    # the spring runs at the operating temperature with the grade's minimum B_r; the load margin is the hot one
    sp = res.car.suspension_spring
    assert sp.grade == grade and sp.remanence == get_grade(grade).br and sp.temperature == 20.0
    hot = replace(sp, temperature=100.0)
    assert res.statics["load_margin"] == pytest.approx(hot.max_load / (400.0 * res.car.g), rel=1e-6)
    assert res.statics["load_margin"] < sp.max_load / (400.0 * res.car.g)
    assert res.verify()["constraints"]["demag_margin"]["satisfied"]


def test_several_grades_are_one_integer_variable():
    res = optimise_design(400.0, "C", grade=["N52", "N35EH", "N38UH"], max_temperature=100.0,
                          allow_infeasible=True, **TINY)
    assert res.optimiser["variables"]["grade"].startswith("integer index")
    assert [g["name"] for g in res.optimiser["grades"]] == ["N52", "N38UH", "N35EH"]  # by rising H_cj
    assert set(res.evaluations["grade"]) <= {"N52", "N38UH", "N35EH"}
    assert len(set(res.evaluations["grade"])) >= 2
    n52 = res.evaluations[res.evaluations["grade"] == "N52"]
    assert not n52["feasible"].any()  # N52 at 100 C demagnetises at the stops for every geometry in the bounds
    if res.feasible:
        assert res.limits["grade"] in ("N38UH", "N35EH") and _confirm(res).worst_margin >= 0.0


def test_bare_call_is_todays_search_and_warns():
    bare = optimise_design(400.0, "C", **TINY)
    assert "demag_margin" not in bare.constraints and bare.limits["demag_constraint"] is False
    assert bare.car.suspension_spring.remanence == 1.45  # nominal N52, as before issue 17
    # the margin is reported all the same, and it is negative: the message says so
    assert bare.demag["margin"] < 0.0 and not bare.demag["constraint"]
    assert "irreversible loss expected" in bare.message
    same = optimise_design(400.0, "C", demag=False, **TINY)
    assert same.params == bare.params and same.mean_load_power_W == bare.mean_load_power_W
    imposed = optimise_design(400.0, "C", demag=True, allow_infeasible=True, **TINY)
    assert not imposed.feasible and "demagnetisation" in imposed.message


def test_temperature_input_checked():
    with pytest.raises(InputError, match="max_temperature"):
        optimise_design(400.0, "C", grade="N52", temperature=40.0, max_temperature=30.0, **TINY)
    with pytest.raises(InputError, match="unknown magnet grade"):
        optimise_design(400.0, "C", grade=["N52", "X1"], **TINY)
    with pytest.raises(InputError, match="temperature"):
        optimise_design(400.0, "C", grade="N52", max_temperature=400.0, **TINY)
