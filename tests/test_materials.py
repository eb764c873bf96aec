"""NdFeB grade table (physics/materials.py) and the spring's temperature-dependent remanence (physics/spring.py)."""

import dataclasses

import numpy as np
import pytest

from magspring.errors import InputError
from magspring.physics.magnets import magnet_force
from magspring.physics.materials import GRADES, SOURCES, get_grade
from magspring.physics.spring import MagneticSpring

KOE = 1e6 / (4 * np.pi)  # A/m per kOe


def test_required_grades_with_two_sources_each():
    for name in ("N35", "N42", "N52", "N42SH", "N45SH", "N38UH", "N35EH"):
        g = GRADES[name]
        assert g.name == name
        assert len(set(g.sources)) >= 2 and all(k in SOURCES for k in g.sources)
        assert 1.0 < g.br < 1.5 and 7e5 < g.hcj < 2.5e6
        assert g.mu_rec == pytest.approx(1.05)
        assert g.note


def test_conservative_values_kept_where_vendors_disagree():
    n52 = get_grade("N52")
    # H_cj >= 11 kOe (876 kA/m; K&J, Magnet Expert, Arnold), not the 955 kA/m of other tables
    assert n52.hcj == pytest.approx(11 * KOE, rel=1e-12)
    assert n52.hcj / 1e3 == pytest.approx(876, abs=1)
    assert n52.br == pytest.approx(1.42)  # the lowest datasheet minimum (1.42-1.45 T)
    assert get_grade("N45SH").hcj == pytest.approx(19 * KOE)  # K&J's 19 kOe, below the SH-series 20 kOe
    # coercivity classes in the order of their letters
    h = [get_grade(n).hcj for n in ("N52", "N42", "N42SH", "N38UH", "N35EH")]
    assert h == sorted(h)


def test_temperature_laws_against_the_cited_coefficients():
    n52 = get_grade("N52")
    # datasheets: alpha(B_r) = -0.12 %/C, alpha(H_cj) = -0.76 %/C (the conservative N-series value), from 20 C
    assert n52.remanence(80.0) == pytest.approx(1.42 * (1 - 0.0012 * 60), rel=1e-14)
    assert n52.coercivity(80.0) == pytest.approx(11 * KOE * (1 - 0.0076 * 60), rel=1e-14)
    assert n52.remanence(-30.0) == pytest.approx(1.42 * (1 + 0.0012 * 50), rel=1e-14)
    assert n52.remanence(20.0) == n52.br and n52.coercivity(20.0) == n52.hcj
    eh = get_grade("N35EH")
    assert eh.coercivity(150.0) == pytest.approx(30 * KOE * (1 - 0.0060 * 130), rel=1e-14)
    # a higher coercivity class keeps more of its H_cj per kelvin
    assert eh.beta_hcj > n52.beta_hcj


def test_unknown_grade_and_bad_temperature():
    with pytest.raises(InputError, match=r"unknown magnet grade 'N99'.*N35, N42, N52"):
        get_grade("N99")
    assert get_grade(" n42sh ") is GRADES["N42SH"]
    with pytest.raises(InputError, match="Celsius"):
        get_grade("N52").remanence(353.15)  # kelvin by mistake
    with pytest.raises(InputError, match="unknown magnet grade"):
        MagneticSpring(radius=0.01, thickness=0.01, travel=0.05, grade="N99")
    with pytest.raises(InputError, match="temperature"):
        MagneticSpring(radius=0.01, thickness=0.01, travel=0.05, temperature=400.0)


def test_spring_at_20C_is_unchanged_and_remanence_falls_with_temperature():
    kw = dict(radius=0.02, thickness=0.015, travel=0.06)
    s20 = MagneticSpring(**kw)
    y = np.linspace(0.0, 0.06, 7)
    ref = magnet_force(y, radius=0.02, thickness=0.015, remanence=1.45) - magnet_force(
        0.06 - y, radius=0.02, thickness=0.015, remanence=1.45)
    assert np.array_equal(s20.force(y), ref)  # bit for bit at 20 C
    s80 = MagneticSpring(**kw, temperature=80.0)
    br80 = 1.45 * (1 - 0.0012 * 60)
    assert s80.effective_remanence == pytest.approx(br80, rel=1e-15)
    ref80 = magnet_force(y, radius=0.02, thickness=0.015, remanence=br80) - magnet_force(
        0.06 - y, radius=0.02, thickness=0.015, remanence=br80)
    assert s80.force(y) == pytest.approx(ref80, rel=1e-13, abs=1e-12)
    # pair force ~ B_r^2
    assert float(s80.bottom_force(0.01)) == pytest.approx(float(s20.bottom_force(0.01)) * (br80 / 1.45) ** 2,
                                                          rel=1e-12)
    # unequal fixed magnets: fixed_remanence scales too
    su = MagneticSpring(**kw, fixed_remanence=1.3, temperature=80.0)
    assert su.effective_fixed_remanence == pytest.approx(1.3 * (1 - 0.0012 * 60))
    # the dipole law's closed-form potential uses the effective remanence as well
    d20, d80 = s20.with_model("dipole"), s80.with_model("dipole")
    assert d80.temperature == 80.0
    ratio = float(d80.potential_energy(0.01)) / float(d20.potential_energy(0.01))
    assert ratio == pytest.approx((br80 / 1.45) ** 2, rel=1e-12)


def test_spring_replace_hash_and_table_follow_temperature():
    s = MagneticSpring(radius=0.01, thickness=0.01, travel=0.05)
    hot = dataclasses.replace(s, temperature=80.0)
    assert hot != s and hash(hot) != hash(s)
    assert hash(dataclasses.replace(hot, temperature=20.0)) == hash(s)
    assert {s: 1, hot: 2}[dataclasses.replace(s)] == 1
    ratio = hot.table.f[:5] / s.table.f[:5]
    assert ratio == pytest.approx((1 - 0.0012 * 60) ** 2, rel=1e-12)
    assert hot.equilibrium(0.5) < s.equilibrium(0.5)
    assert dataclasses.replace(s, grade="N35EH").material is GRADES["N35EH"]
