"""Design search with magnet grade, temperature and the demagnetisation constraint (issue 17, design part)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from magspring.errors import InputError
from magspring.physics.cylinder_field import cylinder_b_field
from magspring.physics.demag import demagnetisation, magnet_stack
from magspring.physics.demag_screen import axis_reverse_field
from magspring.physics.materials import get_grade
from magspring.physics.spring import MagneticSpring
from magspring.studies.design import CONSTRAINTS, optimise_design

KMH = 1 / 3.6
TINY = dict(speeds=(50 * KMH, 100 * KMH), duration=5.0, settle=1.0, popsize=3, maxiter=2, seed=3,
            baselines=False, confidence=0.5)
# 5 s records: the search judges the record's estimates themselves (confidence=0.5); the confidence bound is
# tested in tests/test_design_confidence.py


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


def test_bare_call_imposes_demagnetisation_among_the_table_grades():
    from magspring.physics.materials import GRADES
    from magspring.studies.design import search_grades

    bare = optimise_design(400.0, "C", **TINY)
    assert "demag_margin" in bare.constraints and bare.limits["demag_constraint"] is True
    offered, left_out = search_grades()
    assert bare.limits["grades_offered"] == list(offered) == [g["name"] for g in bare.optimiser["grades"]]
    assert bare.optimiser["variables"]["grade"].startswith("integer index")
    # every grade of the table is offered but those another grade matches in B_r and beats in H_cj
    assert set(offered) | set(left_out) == set(GRADES) and not set(offered) & set(left_out)
    for name in left_out:
        g = GRADES[name]
        assert any(o.br == g.br and o.alpha_br == g.alpha_br and o.mu_rec == g.mu_rec and o.hcj > g.hcj
                   and o.beta_hcj >= g.beta_hcj for o in GRADES.values())
    hcj = [GRADES[n].hcj for n in offered]
    assert hcj == sorted(hcj) and "N52" in offered and "N35EH" in offered
    assert set(bare.evaluations["grade"]) <= set(offered) and len(set(bare.evaluations["grade"])) >= 2
    # the chosen design survives, on the full face, independently of the search, at each grade's minimum B_r
    assert bare.feasible and bare.constraints["demag_margin"]["satisfied"]
    rep = _confirm(bare)
    assert rep.worst_margin >= 0.0 and bare.demag["margin"] == pytest.approx(rep.worst_margin, rel=1e-6)
    sp = bare.car.suspension_spring
    assert sp.grade == bare.limits["grade"] and sp.remanence == get_grade(sp.grade).br
    assert bare.verify()["constraints"]["demag_margin"]["satisfied"]
    assert "irreversible loss expected" not in bare.message


def test_no_demag_is_the_search_before_issue_17():
    old = optimise_design(400.0, "C", demag=False, **TINY)
    assert "demag_margin" not in old.constraints and old.limits["demag_constraint"] is False
    assert old.limits["grades_offered"] == ["N52"] and "grade" not in old.optimiser["variables"]
    assert old.car.suspension_spring.remanence == 1.45  # nominal N52, as before issue 17
    # the margin is reported all the same, and it is negative: the message says so
    assert old.demag["margin"] < 0.0 and not old.demag["constraint"]
    assert "irreversible loss expected" in old.message
    same = optimise_design(400.0, "C", demag=False, remanence=1.45, **TINY)
    assert same.params == old.params and same.mean_load_power_W == old.mean_load_power_W
    pd.testing.assert_frame_equal(same.evaluations, old.evaluations)
    # the same magnets with the constraint: nothing the tiny search finds survives at the stops
    imposed = optimise_design(400.0, "C", remanence=1.45, allow_infeasible=True, **TINY)
    assert imposed.limits["demag_constraint"] is True
    assert not imposed.feasible and "demagnetisation" in imposed.message
    with pytest.raises(InputError, match="demag must be True"):
        optimise_design(400.0, "C", demag=None, **TINY)


def test_one_grade_named_is_that_grade_alone():
    res = optimise_design(400.0, "C", grade="N52", allow_infeasible=True, **TINY)
    assert res.limits["grades_offered"] == ["N52"] and res.limits["demag_constraint"] is True
    assert set(res.evaluations["grade"]) == {"N52"}
    if res.feasible:
        assert _confirm(res).worst_margin >= 0.0
    else:
        assert "demagnetisation" in res.message


def test_temperature_input_checked():
    with pytest.raises(InputError, match="max_temperature"):
        optimise_design(400.0, "C", grade="N52", temperature=40.0, max_temperature=30.0, **TINY)
    with pytest.raises(InputError, match="unknown magnet grade"):
        optimise_design(400.0, "C", grade=["N52", "X1"], **TINY)
    with pytest.raises(InputError, match="temperature"):
        optimise_design(400.0, "C", grade="N52", max_temperature=400.0, **TINY)


# ---------------------------------------------------------------------------------------------------------------------
# coil="winding": the coil is a declared winding sized by the search
# ---------------------------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def wound():
    return optimise_design(400.0, "C", coil="winding", **TINY)


def test_winding_search_kt_is_the_field_integral_at_the_static_gap(wound):
    from magspring.physics.winding import COPPER_DENSITY, Winding

    res = wound
    assert res.feasible and res.coil["model"] == "winding" and res.optimiser["coil_model"] == "winding"
    c, p, sp = res.coil, res.params, res.car.suspension_spring
    y0 = res.statics["static_gap_m"]
    assert y0 == pytest.approx(sp.equilibrium(400.0, g=float(res.car.g)), abs=1e-7)  # a root of the force balance
    w = Winding(inner_radius=p["radius_m"] + 0.005, outer_radius=p["radius_m"] + 0.005 + p["coil_radial_build_m"],
                length=p["coil_length_m"], centre=y0 + p["thickness_m"] / 2, sections=2,
                wire_diameter=c["wire_diameter_m"], fill_factor=0.6)
    assert c["inner_radius_m"] == pytest.approx(w.inner_radius, rel=1e-12)
    assert c["centre_m"] == pytest.approx(w.centre, rel=1e-12)
    kt = float(w.coupling(sp, y0))
    assert c["k_t_static_N_per_A"] == pytest.approx(kt, rel=1e-9)
    assert res.car.coil.k_t == pytest.approx(kt, rel=1e-9) and p["k_t_N_per_A"] == pytest.approx(kt, rel=1e-9)
    assert res.car.coil.r_coil == pytest.approx(w.resistance, rel=1e-9) == c["resistance_ohm"]
    # the wire is sized for the 2 ohm target: off only by the whole number of turns
    assert abs(w.resistance / 2.0 - 1.0) <= 1.01 / w.turns_per_section and c["turns"] == w.turns
    # the length is a variable in magnet thicknesses, the build in metres, both within the bounds
    assert 0.5 <= p["coil_length_m"] / p["thickness_m"] <= 3.0 and 0.002 <= p["coil_radial_build_m"] <= 0.03
    # copper mass: density x mean turn x fill x cross-section, whatever the wire
    cu = COPPER_DENSITY * np.pi * (w.inner_radius + w.outer_radius) * 0.6 * p["coil_radial_build_m"] * w.length
    assert c["copper_mass_kg"] == pytest.approx(cu, rel=1e-6) == res.statics["copper_mass_kg"]
    # K_t over the stroke: symmetric two-section winding, largest at y0
    kts = np.array(c["k_t_stroke_N_per_A"])
    assert kts.max() == pytest.approx(kt, rel=1e-9) and np.all(kts <= kt * (1 + 1e-12))
    np.testing.assert_allclose(kts, w.coupling(sp, y0 + np.array(c["stroke_offsets_m"])), rtol=1e-9)
    assert "turns of" in res.message and "K_t(y0)" in res.message
    # the runs use K_t(y) of this winding on a gap table over [0, L]
    dev = res.car.device
    assert dev is not None and dev.gap[0] == 0.0 and dev.gap[-1] == pytest.approx(sp.travel)
    np.testing.assert_allclose(dev.k_t, w.coupling(sp, dev.gap), rtol=1e-9)


def test_winding_search_copper_limits_from_the_runs(wound):
    res = wound
    c = res.coil
    rc, rl = c["resistance_ohm"], res.params["r_load_ohm"]
    a_w = np.pi * c["wire_diameter_m"] ** 2 / 4
    pe = res.per_speed["mean_electrical_power_W"].to_numpy()
    i_rms = np.sqrt(pe / (rc + rl))
    assert c["current_density_worst_A_per_m2"] == pytest.approx(float(np.max(i_rms / a_w)), rel=1e-9)
    rise = pe * rc / (rc + rl) / (10.0 * 2 * np.pi * c["outer_radius_m"] * c["length_m"])
    assert c["coil_temperature_worst_C"] == pytest.approx(20.0 + float(rise.max()), rel=1e-9)
    for name in ("coil_current_density", "coil_temperature"):
        assert name in CONSTRAINTS and res.constraints[name]["satisfied"]
        assert f"g_{name}" in res.evaluations


def test_winding_copper_counts_in_the_budget():
    res = optimise_design(400.0, "C", coil="winding", max_magnet_mass=90.0, allow_infeasible=True, **TINY)
    ev = res.evaluations
    total = ev["magnet_mass_kg"] + ev["copper_mass_kg"]
    assert np.all(total[ev["feasible"]] <= 90.0)
    # designs whose magnets alone fit but whose magnets + copper do not are refused for the budget
    caught = (ev["magnet_mass_kg"] <= 90.0) & (total > 90.0)
    assert caught.any() and np.all(ev.loc[caught, "g_magnet_mass"] > 0) and not ev.loc[caught, "feasible"].any()
    if res.feasible:
        assert res.constraints["magnet_mass"]["value"] == pytest.approx(
            res.statics["magnet_mass_kg"] + res.coil["copper_mass_kg"], rel=1e-12)
        assert res.verify()["constraints"]["magnet_mass"]["value"] == pytest.approx(
            res.constraints["magnet_mass"]["value"], rel=1e-9)


def test_coil_name_checked_and_default_unchanged():
    with pytest.raises(InputError, match="coil must be one of"):
        optimise_design(400.0, "C", coil="solenoid", **TINY)
    bare = optimise_design(400.0, "C", **TINY)
    same = optimise_design(400.0, "C", coil="constant", **TINY)
    assert same.params == bare.params and same.mean_load_power_W == bare.mean_load_power_W
    assert bare.coil["model"] == "constant" and bare.coil["k_t_N_per_A"] == bare.params["k_t_N_per_A"]
    assert not any(n.startswith("coil_") for n in bare.constraints) and "coil_length_m" not in bare.params
    assert "copper_mass_kg" not in bare.evaluations
