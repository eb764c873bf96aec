"""Demagnetisation check, stray field and ride height (physics/demag.py)."""

import dataclasses

import numpy as np
import pytest

from magspring.constants import MU_0, G
from magspring.errors import InputError
from magspring.physics.demag import (
    PACEMAKER_LIMIT,
    demagnetisation,
    magnet_stack,
    ride_height,
    stray_field,
)
from magspring.physics.magnets import magnet_force
from magspring.physics.spring import MagneticSpring
from magspring.presets import get_preset


def axis_b_over_mu0(z, radius, thickness, m, z0):
    """On-axis B_z / mu0 of a cylinder [A/m]: the two charged faces (elementary closed form)."""
    u, w = z - z0, z - z0 - thickness
    return 0.5 * m * (u / np.hypot(u, radius) - w / np.hypot(w, radius))


def thin(grade, remanence=None):
    kw = {} if remanence is None else {"remanence": remanence}
    return MagneticSpring(radius=0.01, thickness=0.003, travel=0.02, grade=grade, **kw)


def test_thin_n52_at_contact_is_flagged_and_n35eh_passes():
    hot = 100.0
    weak = demagnetisation(thin("N52"), 0.0, temperature=hot)
    assert weak.irreversible_loss and weak.worst_margin < 0.0
    strong = demagnetisation(thin("N35EH", remanence=1.19), 0.0, temperature=hot)
    assert not strong.irreversible_loss and strong.worst_margin > 0.0
    # same field model: the stronger magnet sees less reverse field only because its B_r is lower
    assert strong.worst_reverse_field == pytest.approx(weak.worst_reverse_field * 1.19 / 1.45, rel=1e-12)
    assert strong.hcj == pytest.approx(30e6 / (4 * np.pi) * (1 - 0.006 * 80), rel=1e-12)


def test_margin_crosses_zero_at_the_knee_as_it_warms():
    s = thin("N42SH", remanence=1.30)
    m = [demagnetisation(s, 0.0, temperature=t).worst_margin for t in (20.0, 80.0, 100.0, 120.0)]
    assert m == sorted(m, reverse=True)
    assert m[1] > 0.0 > m[2]


def test_reverse_field_on_axis_against_the_closed_form():
    # a case whose worst point is on the axis (face centre of the moving magnet): the three cylinders' on-axis
    # fields are elementary, so the report can be checked independently there
    s = get_preset("paper-n52").spring
    y0 = s.equilibrium(400.0)
    rep = demagnetisation(s, y0)
    w = rep.worst
    assert w["magnet"] == "moving" and w["r"] == 0.0  # at the static gap: the centre, not the rim
    stack = magnet_stack(s, y0)
    z = w["z"]
    b = sum(axis_b_over_mu0(z, rad, th, m, z0) for rad, th, z0, m in stack)
    m_moving = stack[1][3]
    h_rev = -(b - m_moving) * np.sign(m_moving)
    assert w["h_rev"] == pytest.approx(h_rev, rel=1e-9)
    assert w["margin"] == pytest.approx(1.0 - h_rev / s.material.coercivity(20.0), rel=1e-12)
    assert z == pytest.approx(y0)  # the face towards the bottom magnet, which carries the load


def test_report_shape_symmetry_and_spring_methods():
    s = MagneticSpring(radius=0.02, thickness=0.01, travel=0.04)
    rep = s.demagnetisation([0.0, 0.01, 0.03, 0.04])
    assert rep.h_rev.shape == (4, 3) and rep.margin.shape == (4, 3)
    # mirror symmetry of the stack: bottom at y = top at L - y, moving the same
    assert rep.h_rev[0, 0] == pytest.approx(rep.h_rev[3, 2], rel=1e-9)  # grid z rounding near the rim
    assert rep.h_rev[1, 1] == pytest.approx(rep.h_rev[2, 1], rel=1e-12)
    stops = s.demagnetisation_at_stops(temperature=60.0)
    assert np.array_equal(stops.y, [0.0, 0.04]) and stops.temperature == 60.0
    d = stops.as_dict()
    assert d["worst_margin"] == stops.worst_margin and d["irreversible_loss"] == stops.irreversible_loss
    with pytest.raises(InputError, match=r"y must lie in \[0, 0.04\]"):
        s.demagnetisation(0.05)


def test_stray_field_dipole_limit_and_magpylib():
    s = MagneticSpring(radius=0.01, thickness=0.01, travel=0.03)
    y = 0.012
    stack = magnet_stack(s, y)
    mom = sum(m * np.pi * rad**2 * th for rad, th, z0, m in stack)  # net moment M V (two up, one down) [A m^2]
    assert mom == pytest.approx(1.45 / MU_0 * np.pi * 0.01**2 * 0.01, rel=1e-12)
    zc = sum(m * (z0 + th / 2) for rad, th, z0, m in stack) / sum(m for *_, m in stack)  # moment centre
    z_top = stack[2][2] + stack[2][1]
    # 1000 and 2000 radii away: the stack's finite size changes the dipole field by ~0.2 (size/d)^2 (7e-5 here),
    # the closed form's rounding is ~1e-16 (d/R)^3 (~1e-6)
    d = np.array([10.0, 20.0])
    sf = stray_field(s, y, distances=d)
    da = z_top + d - zc
    assert sf.axial == pytest.approx(MU_0 * mom / (2 * np.pi * da**3), rel=1e-4)
    assert sf.radial == pytest.approx(MU_0 * mom / (4 * np.pi * (0.01 + d) ** 3), rel=1e-4)
    assert sf.axial[1] / sf.axial[0] == pytest.approx((da[0] / da[1]) ** 3, rel=1e-4)  # 1/r^3
    assert sf.radial[1] / sf.radial[0] == pytest.approx(((0.01 + d[0]) / (0.01 + d[1])) ** 3, rel=1e-4)
    assert not sf.exceeds and sf.limit == PACEMAKER_LIMIT
    magpy = pytest.importorskip("magpylib")
    near = stray_field(s, y, distances=(0.05,))
    mags = [magpy.magnet.Cylinder(polarization=(0, 0, magpy.mu_0 * m), dimension=(2 * rad, th),
                                  position=(0, 0, z0 + th / 2)) for rad, th, z0, m in stack]
    coll = magpy.Collection(*mags)
    zmid = 0.5 * (stack[0][2] + z_top)
    b_ax = coll.getB((0.0, 0.0, z_top + 0.05))
    b_rad = coll.getB((0.06, 0.0, zmid))
    assert float(near.axial[0]) == pytest.approx(float(np.linalg.norm(b_ax)), rel=1e-6)
    assert float(near.radial[0]) == pytest.approx(float(np.linalg.norm(b_rad)), rel=1e-6)


def test_ride_height_falls_as_it_warms_and_balances_the_weight():
    s = get_preset("paper-n52").spring
    temps = (-30.0, 20.0, 80.0)
    table = ride_height(s, [300.0, 400.0], temps)
    assert table.shape == (2, 3)
    assert np.all(np.diff(table, axis=1) < 0.0)  # warmer: weaker magnets, lower ride height
    assert np.all(np.diff(table, axis=0) < 0.0)  # heavier: lower
    assert table[1, 1] == s.equilibrium(400.0)
    # independent check: the magnets at that temperature carry the weight at the tabulated gap
    y0, br = table[1, 2], 1.45 * (1 - 0.0012 * 60)
    f = (magnet_force(y0, radius=0.12, thickness=0.12, remanence=br)
         - magnet_force(0.5 - y0, radius=0.12, thickness=0.12, remanence=br))
    assert float(f) == pytest.approx(400.0 * G, rel=1e-9)
    # a load the spring cannot carry when hot: nan, not an exception
    cap = dataclasses.replace(s, temperature=80.0).max_load / G
    t2 = ride_height(s, [cap * 1.001], (20.0, 80.0))
    assert np.isfinite(t2[0, 0]) and np.isnan(t2[0, 1])
