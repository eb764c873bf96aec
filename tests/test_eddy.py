"""Eddy damping of a conductive tube (physics/eddy.py): positivity, scaling, and an independent ring sum.

Truth used here, written independently of ``physics/eddy.py``: the power of an EMF in a ring of the wall,
``(2 pi rho B_r v)^2 / (2 pi rho / (sigma dA))``, summed over a fine midpoint grid of rings with magpylib's B_r
(the cylinder field of Caciagli et al. 2018), not the flux-derivative route the module takes; the skin-depth and
Reynolds-number limits by hand.
"""

import math

import numpy as np
import pytest

from magspring.constants import MU_0
from magspring.errors import InputError
from magspring.physics.eddy import ALUMINIUM_6061_T6_RESISTIVITY, COPPER_RESISTIVITY, ConductiveTube
from magspring.physics.spring import MagneticSpring

BR, A, H = 1.45, 0.01, 0.01


def spring_of():
    return MagneticSpring(radius=A, thickness=H, travel=0.05, remanence=BR)


def tube(**kw):
    base = dict(inner_radius=0.011, thickness=1e-3, bottom=-0.01, top=0.07)
    return ConductiveTube(**{**base, **kw})


def test_damping_is_positive_and_largest_with_the_magnet_inside():
    s, t = spring_of(), tube()
    y = np.linspace(0.0, 0.05, 11)
    c = t.damping(s, y)
    assert c.shape == y.shape and np.all(c > 0)
    outside = tube(bottom=0.2, top=0.3).damping(s, 0.025)  # the tube far above the magnet
    assert float(outside) < 1e-3 * float(c[5])


def test_damping_scales_with_conductivity():
    s, y = spring_of(), np.array([0.01, 0.03])
    c1 = tube(resistivity=ALUMINIUM_6061_T6_RESISTIVITY).damping(s, y)
    c2 = tube(resistivity=ALUMINIUM_6061_T6_RESISTIVITY / 2).damping(s, y)
    np.testing.assert_allclose(c2, 2 * c1, rtol=1e-12)
    cu = tube(resistivity=COPPER_RESISTIVITY).damping(s, y)
    np.testing.assert_allclose(cu / c1, ALUMINIUM_6061_T6_RESISTIVITY / COPPER_RESISTIVITY, rtol=1e-12)


def test_damping_is_proportional_to_a_thin_wall():
    # doubling a thin wall doubles c up to O(t / clearance) (B_r^2 falls across the wall): the defect shrinks
    # linearly with t (measured: -4.8e-3 at t = 10 um, -4.8e-4 at 1 um for a 1 mm clearance)
    s, y = spring_of(), 0.02
    defect = []
    for t in (1e-5, 1e-6):
        defect.append(float(tube(thickness=2 * t).damping(s, y)) / float(tube(thickness=t).damping(s, y)) - 2.0)
    assert -1e-2 < defect[0] < 0.0
    assert defect[1] / defect[0] == pytest.approx(0.1, rel=0.05)
    c1 = float(tube(thickness=1e-5).damping(s, y))
    assert float(tube(thickness=4e-3).damping(s, y)) < 400 * c1  # outer rings see a weaker B_r: sub-linear


def test_damping_matches_a_ring_sum_with_magpylib_radial_field():
    magpy = pytest.importorskip("magpylib")
    s, t = spring_of(), tube(inner_radius=0.0115, thickness=2e-3, bottom=0.0, top=0.05)
    for y in (0.012, 0.03):
        mag = magpy.magnet.Cylinder(polarization=(0, 0, -BR), dimension=(2 * A, H), position=(0, 0, y + H / 2))
        nr, nz = 16, 1000
        dr, dz = t.thickness / nr, (t.top - t.bottom) / nz
        rho = t.inner_radius + dr * (np.arange(nr) + 0.5)
        z = t.bottom + dz * (np.arange(nz) + 0.5)
        rr, zz = np.meshgrid(rho, z, indexing="ij")
        br = mag.getB(np.stack([rr.ravel(), 0 * rr.ravel(), zz.ravel()], axis=-1))[:, 0].reshape(rr.shape)
        emf_per_v = 2 * np.pi * rr * br  # the radial field cut by each ring [V s/m]
        ring_r = 2 * np.pi * rr * t.resistivity / (dr * dz)  # resistance of each ring [ohm]
        ref = float(np.sum(emf_per_v**2 / ring_r))
        assert float(t.damping(s, y)) == pytest.approx(ref, rel=2e-3)


def test_quasi_static_limits_by_hand():
    t = tube(thickness=2e-3, resistivity=ALUMINIUM_6061_T6_RESISTIVITY)
    assert t.skin_frequency == pytest.approx(3.99e-8 / (math.pi * MU_0 * 4e-6), rel=1e-12)
    assert 2400 < t.skin_frequency < 2600
    assert t.reynolds_velocity() == pytest.approx(3.99e-8 / (MU_0 * 2e-3), rel=1e-12)  # ~15.9 m/s
    assert t.conductivity == pytest.approx(1 / 3.99e-8, rel=1e-12)


def test_bad_tube_input():
    with pytest.raises(InputError, match="above its bottom"):
        tube(bottom=0.1, top=0.0)
    with pytest.raises(InputError):
        tube(thickness=0.0)
    with pytest.raises(InputError, match="exceed the moving magnet"):
        tube(inner_radius=0.009).damping(spring_of(), 0.02)
